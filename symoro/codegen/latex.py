r"""LaTeX printer: a model's equations as an ``align*`` (or ``aligned``) block.

Built on SymPy's :class:`~sympy.printing.latex.LatexPrinter`; only the symbol names get a
rendering of their own (:func:`latex_name`), readable to someone who knows the guide's
notation:

=============  ==========================  ===========================================
name           LaTeX                       meaning
=============  ==========================  ===========================================
``th1``        ``\theta_{1}``              joint angle θ1 (Greek names likewise)
``C23``        ``C_{23}``                  cos(θ2 + θ3); ``S1``, ``D3`` alike
``W32``        ``\omega_{32}``             ω, component 3, link 2 (``WP`` → ω̇)
``QP1``        ``\dot{q}_{1}``             joint velocity (``QDP`` → q̈, ``GAM`` → Γ)
``T0_6_11``    ``{}^{0}T_{6,11}``          element (1,1) of ⁰T₆
``W3_12``      ``\omega_{3,12}``           names of robots with ten frames or more
``XX1``        ``\mathit{XX}_{1}``         other multi-letter prefixes
=============  ==========================  ===========================================

Two different names never share a rendering in one model: if they would, both are written
verbatim in ``\mathrm{}``.

Examples
--------
>>> latex_name("th1"), latex_name("C23"), latex_name("T0_6_11")
('\\theta_{1}', 'C_{23}', '{}^{0}T_{6,11}')
>>> from symoro.robot import Robot
>>> from symoro.geometry.transforms import transform
>>> print(transform(Robot.serial(2), 0, 2).to_latex(max_equations=2))
\begin{align*}
C_{12} &= \cos{\left(\theta_{1} + \theta_{2} \right)} \\
S_{12} &= \sin{\left(\theta_{1} + \theta_{2} \right)} \\
&\vdots \quad \text{(4 more equations)}
\end{align*}
"""

from __future__ import annotations

import re
from typing import TYPE_CHECKING, Iterable

import sympy
from sympy.printing.latex import LatexPrinter

if TYPE_CHECKING:
    from symoro.core.model import Model

__all__ = ["print_model", "latex_matrix", "latex_name", "symbol_names"]

_GREEK = {"alpha", "beta", "gamma", "delta", "epsilon", "zeta", "eta", "theta", "iota",
          "kappa", "lambda", "mu", "nu", "xi", "pi", "rho", "sigma", "tau", "upsilon",
          "phi", "chi", "psi", "omega"}
_CAPITAL_GREEK = {"Gamma", "Delta", "Theta", "Lambda", "Xi", "Pi", "Sigma", "Upsilon",
                  "Phi", "Psi", "Omega"}
#: SYMORO prefixes with a conventional symbol (guide §1, §3: QP = q̇, W = ω…).
_PREFIXES = {"th": r"\theta", "QP": r"\dot{q}", "QDP": r"\ddot{q}", "GAM": r"\Gamma",
             "W": r"\omega", "WP": r"\dot{\omega}", "VP": r"\dot{V}"}

_TRANSFORM = re.compile(r"^T(w|\d+)_(\d+)_(\d+)$")
_INDEXED = re.compile(r"^([A-Za-z]+)(\d+(?:_\d+)*)$")
_PLAIN = re.compile(r"^[A-Za-z]+$")


def _prefix(letters: str) -> str:
    if letters in _PREFIXES:
        return _PREFIXES[letters]
    if letters in _GREEK or letters in _CAPITAL_GREEK:
        return "\\" + letters
    if len(letters) == 1:
        return letters
    return rf"\mathit{{{letters}}}"


def _verbatim(name: str) -> str:
    return r"\mathrm{" + name.replace("_", r"\_") + "}"


def latex_name(name: str) -> str:
    """The LaTeX of one symbol name (see the module's table)."""
    match = _TRANSFORM.match(name)
    if match:
        i, j, rc = match.groups()
        return rf"{{}}^{{{i}}}T_{{{j},{rc}}}"
    match = _INDEXED.match(name)
    if match:
        letters, indices = match.groups()
        return f"{_prefix(letters)}_{{{','.join(indices.split('_'))}}}"
    if _PLAIN.match(name):
        return _prefix(name)
    return _verbatim(name)


def symbol_names(symbols: Iterable[sympy.Symbol]) -> dict[sympy.Symbol, str]:
    r"""LaTeX names for ``symbols``, verbatim where two names would look the same.

    >>> a, b = sympy.Symbol("W32"), sympy.Symbol("omega32")
    >>> sorted(symbol_names([a, b]).values())
    ['\\mathrm{W32}', '\\mathrm{omega32}']
    """
    symbols = sorted(set(symbols), key=lambda s: s.name)
    wanted = {s: latex_name(s.name) for s in symbols}
    users: dict[str, set[str]] = {}
    for s, text in wanted.items():
        users.setdefault(text, set()).add(s.name)
    return {s: (text if len(users[text]) == 1 else _verbatim(s.name))
            for s, text in wanted.items()}


def _printer(symbols: Iterable[sympy.Symbol]) -> LatexPrinter:
    return LatexPrinter({"symbol_names": symbol_names(symbols)})


def _model_symbols(model: "Model") -> set[sympy.Symbol]:
    return set(model.inputs) | set(model.defined) | set(model.result.free_symbols)


def print_model(model: "Model", *, environment: str = "align*",
                max_equations: int | None = None) -> str:
    r"""The equations as ``name &= expression \\`` lines of a LaTeX environment.

    Parameters
    ----------
    model : Model
    environment : str
        ``"align*"`` (a display of its own, for documents) or ``"aligned"`` (to put inside
        ``$$ … $$``, as notebooks do).
    max_equations : int, optional
        Print only the first ones, then a ``\vdots`` line saying how many were left out.
    """
    if environment not in ("align*", "aligned", "align"):
        raise ValueError(f"environment must be 'align*', 'align' or 'aligned', "
                         f"got {environment!r}")
    if max_equations is not None and max_equations < 0:
        raise ValueError(f"max_equations must be >= 0, got {max_equations}")
    printer = _printer(_model_symbols(model))
    shown = model.equations if max_equations is None else model.equations[:max_equations]
    lines = [f"{printer.doprint(symbol)} &= {printer.doprint(rhs)}" for symbol, rhs in shown]
    left_out = len(model.equations) - len(shown)
    if left_out:
        plural = "equation" if left_out == 1 else "equations"
        lines.append(rf"&\vdots \quad \text{{({left_out} more {plural})}}")
    if not lines:
        lines.append(r"&\text{(no equations)}")
    body = " \\\\\n".join(lines)
    return f"\\begin{{{environment}}}\n{body}\n\\end{{{environment}}}"


def latex_matrix(model: "Model") -> str:
    r"""The LaTeX of ``model.result`` (a ``\left[\begin{matrix}…`` block).

    >>> from symoro.robot import Robot
    >>> from symoro.geometry.transforms import transform
    >>> latex_matrix(transform(Robot.serial(1), 0, 1)).splitlines()[0][:40]
    '\\left[\\begin{matrix}{}^{0}T_{1,11} & {}^'
    """
    return _printer(_model_symbols(model)).doprint(model.result)
