"""The base inertial parameters as a result: :class:`BaseParameters`, the :class:`Step` of each
rule, and their text, LaTeX and HTML views (SYMORO+'s listing and ``.regp`` file).

>>> import symoro as sm
>>> base = sm.base_parameters(sm.Robot.serial(1), friction=False)
>>> print(base_text(base))
Base inertial parameters of serial1: 1 (11 standard parameters studied)
ZZR1 = IA1 + ZZ1
    revolute joint 1 on a link that does not turn (Theorem 4)
No effect: XX1, XY1, XZ1, YY1, YZ1, MX1, MY1, MZ1, M1
Grouped: IA1
>>> print(base_latex(base))
\\begin{aligned}
\\mathit{ZZR}_{1} &= \\mathit{IA}_{1} + \\mathit{ZZ}_{1}
\\end{aligned}
"""

from __future__ import annotations

import html
from dataclasses import dataclass, field
from typing import Any, Mapping

import sympy
from sympy.printing.latex import LatexPrinter

from symoro.codegen.latex import symbol_names
from symoro.parameters.standard import Parameter
from symoro.robot import Robot
from symoro.runtime.values import MissingValueError

__all__ = ["BaseParameters", "Step", "base_text", "base_latex", "base_html"]


@dataclass(frozen=True)
class Step:
    """One rule applied: the slots ``moved`` were grouped into ``into`` (empty: no effect)."""

    rule: str
    moved: tuple[str, ...]
    into: tuple[str, ...] = ()

    def __str__(self) -> str:
        where = f" -> {', '.join(self.into)}" if self.into else ": no effect"
        return f"{', '.join(self.moved)}{where}  [{self.rule}]"


@dataclass(frozen=True)
class BaseParameters:
    """The base inertial parameters of a robot (guide §3.5.2, §5.8.1).

    Attributes
    ----------
    robot : Robot
        The robot of base parameters (SYMORO+'s "base .par"): its dynamic table holds the
        base parameters (``XXR2`` where grouped, a number when the value is one) and zeros
        for the others; the rest of the description is unchanged.
    parameters : tuple of Parameter
        The base parameters, link by link: their names (``XXR2``, ``XY2``…) and values in
        terms of the robot's table (the regrouping relation for a grouped one).
    standard : tuple of Parameter
        The standard parameters studied (the table's non-zero entries).
    relations : dict
        ``{XXR2: XX2 - YY2 + …}`` for the grouped parameters, in the table's own entries.
    no_effect : tuple of str
        Standard parameters that have no effect at all (guide eq. 3.61).
    grouped : tuple of str
        Standard parameters grouped into others (eq. 3.63).
    steps : tuple of Step
        The rules applied, in order.

    Examples
    --------
    >>> import symoro as sm
    >>> result = sm.base_parameters(sm.robots.load("planar2r"))
    >>> result.relations                    # the grouped parameters, in the table's own entries
    {ZZR1: IA1 + L1**2*M2 + ZZ1, MXR1: L1*M2 + MX1}
    >>> result.grouped, result.robot.link(1).ZZ
    (('IA1', 'M2'), ZZR1)
    """

    robot: Robot
    parameters: tuple[Parameter, ...]
    standard: tuple[Parameter, ...]
    relations: dict[sympy.Symbol, sympy.Expr] = field(repr=False)
    no_effect: tuple[str, ...] = ()
    grouped: tuple[str, ...] = ()
    steps: tuple[Step, ...] = field(default=(), repr=False)
    rules_of: dict[str, tuple[str, ...]] = field(default_factory=dict, repr=False)

    @property
    def symbols(self) -> tuple[sympy.Symbol, ...]:
        return tuple(p.symbol for p in self.parameters)

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(p.name for p in self.parameters)

    def __len__(self) -> int:
        return len(self.parameters)

    def rules(self, name: str) -> tuple[str, ...]:
        """The rules that made the base parameter ``name`` (empty: a standard one, kept)."""
        return self.rules_of.get(name, ())

    def values(self, standard_values: Mapping[Any, float]) -> dict[str, float]:
        """Numbers for the base parameters from numbers for the table's symbols."""
        given = {k if isinstance(k, str) else k.name: float(v)
                 for k, v in standard_values.items()}
        out = {}
        for p in self.parameters:
            free = p.value.free_symbols
            missing = sorted(s.name for s in free if s.name not in given)
            if missing:
                raise MissingValueError(f"{p.name}: no numeric value for {', '.join(missing)}")
            out[p.name] = float(p.value.xreplace({s: sympy.Float(given[s.name])
                                                  for s in free}))
        return out

    def to_text(self) -> str:
        return base_text(self)

    def to_latex(self) -> str:
        return base_latex(self)

    def _repr_html_(self) -> str:
        return base_html(self)

    def _repr_latex_(self) -> str:
        return f"$\\displaystyle {self.to_latex()}$"

    def __repr__(self) -> str:
        return (f"<BaseParameters of {self.robot.name!r}: {len(self.parameters)} base "
                f"parameters, {len(self.grouped)} grouped, {len(self.no_effect)} without "
                f"effect>")


def base_text(base: BaseParameters) -> str:
    """One line per base parameter (its relation when grouped) and the rules that made it."""
    lines = [f"Base inertial parameters of {base.robot.name}: {len(base.parameters)} "
             f"({len(base.standard)} standard parameters studied)"]
    for p in base.parameters:
        grouped = p.symbol in base.relations
        lines.append(f"{p.name} = {p.value}" if grouped or p.value != p.symbol
                     else p.name)
        for rule in dict.fromkeys(base.rules(p.name)):
            lines.append(f"    {rule}")
    if base.no_effect:
        lines.append(f"No effect: {', '.join(base.no_effect)}")
    if base.grouped:
        lines.append(f"Grouped: {', '.join(base.grouped)}")
    return "\n".join(lines)


def _printer(base: BaseParameters) -> LatexPrinter:
    symbols: set[sympy.Symbol] = set()
    for p in base.parameters:
        symbols |= {p.symbol} | p.value.free_symbols
    return LatexPrinter({"symbol_names": symbol_names(symbols)})


def base_latex(base: BaseParameters, environment: str = "aligned") -> str:
    """The regrouping relations as a LaTeX ``aligned`` (or ``align*``) block."""
    printer = _printer(base)
    rows = [f"{printer.doprint(p.symbol)} &= {printer.doprint(p.value)}"
            for p in base.parameters if p.symbol in base.relations]
    kept = [printer.doprint(p.symbol) for p in base.parameters
            if p.symbol not in base.relations]
    if kept:
        rows.append(r"&\text{and } " + ", ".join(kept))
    body = " \\\\\n".join(rows) if rows else r"&\text{(no base parameter)}"
    return f"\\begin{{{environment}}}\n{body}\n\\end{{{environment}}}"


def base_html(base: BaseParameters) -> str:
    """A table: base parameter, value or regrouping relation, rules."""
    rows = []
    for p in base.parameters:
        rules = "<br>".join(html.escape(r) for r in dict.fromkeys(base.rules(p.name)))
        rows.append(f"<tr><td>{html.escape(p.name)}</td><td>{html.escape(str(p.value))}"
                    f"</td><td style='text-align: left'>{rules or 'standard parameter'}"
                    f"</td></tr>")
    caption = (f"Base inertial parameters of {html.escape(base.robot.name)}: "
               f"{len(base.parameters)} of {len(base.standard)}")
    extra = ""
    if base.no_effect:
        extra += f"<p>No effect: {html.escape(', '.join(base.no_effect))}</p>"
    if base.grouped:
        extra += f"<p>Grouped: {html.escape(', '.join(base.grouped))}</p>"
    return ("<div class='symoro-base'><table><caption style='text-align: left; "
            f"font-weight: bold'>{caption}</caption><thead><tr><th>parameter</th>"
            "<th>value</th><th>rule</th></tr></thead><tbody>" + "".join(rows)
            + f"</tbody></table>{extra}</div>")
