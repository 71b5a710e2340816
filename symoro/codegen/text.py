"""Text listing of a model, in the spirit of SYMORO+'s output files (guide §5.5, §5.9).

The listing has three parts:

1. a header: the model's title, the robot's name and structure, the outputs, and (option
   ``tables``) the robot's parameter tables as aligned plain text — the geometric table
   (guide tables 1.1–1.6 columns j, a(j), σ, μ, γ, b, α, d, θ, r) and, for dynamic models,
   the inertial, external-wrench and joint tables;
2. the equations in evaluation order, one ``name = expression`` per line;
3. a footer with the operation count by the rule of the docs' Theory page (counting operations).

Nothing in it depends on the date or the machine, so listings can be compared as text.

Examples
--------
>>> import sympy
>>> from symoro.robot import Robot
>>> from symoro.geometry.transforms import transform
>>> listing = transform(Robot.serial(2), 0, 2).to_text()
>>> print(listing.splitlines()[0])
Transformation matrix 0T2 of serial2
>>> print(geometric_table(Robot.serial(2)))
j  a(j)  sigma  mu  gamma  b  alpha  d  theta  r
1  0     0      1   0      0  0      0  th1    0
2  1     0      1   0      0  0      0  th2    0
>>> listing.splitlines()[-1]
'Number of operations: 0 multiplications, 2 additions, 2 functions'
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Iterable, Sequence

import sympy
from sympy.printing.str import StrPrinter

from symoro import services
from symoro.codegen.names import float_literal
from symoro.deprecation import module_getattr
from symoro.robot import (
    BASE_MOTION_FIELDS,
    DRIVE_FIELDS,
    INERTIAL_FIELDS,
    JOINT_FIELDS,
    JOINT_STATE_FIELDS,
    WRENCH_FIELDS,
    Robot,
)

if TYPE_CHECKING:
    from symoro.core.model import Model

__all__ = ["print_model", "format_table", "geometric_table", "dynamic_table"]


_INERTIAL = (*INERTIAL_FIELDS, *DRIVE_FIELDS)
_WRENCH = WRENCH_FIELDS
_JOINT = JOINT_FIELDS
_STRUCTURE = {0: "simple", 1: "tree", 2: "closed loop"}


class _Printer(StrPrinter):
    """SymPy's str printer with floats written to full double precision."""

    def _print_Float(self, expr: sympy.Float) -> str:
        return float_literal(expr)


def _str(value: object, printer: StrPrinter | None = None) -> str:
    if isinstance(value, sympy.Basic):
        return (printer or _Printer()).doprint(value)
    return str(value)


def format_table(headers: Sequence[str], rows: Iterable[Sequence[object]]) -> str:
    """Columns aligned on the left, two spaces apart, no trailing blanks.

    >>> print(format_table(["j", "theta"], [[1, "th1"], [10, 0]]))
    j   theta
    1   th1
    10  0
    """
    cells = [list(headers)] + [[_str(v) for v in row] for row in rows]
    widths = [max(len(row[k]) for row in cells) for k in range(len(headers))]
    return "\n".join("  ".join(cell.ljust(w) for cell, w in zip(row, widths, strict=True)).rstrip()
                     for row in cells)


def geometric_table(robot: "Robot") -> str:
    """The geometric parameters, one frame a row (guide §1.3–1.5)."""
    headers = ["j", "a(j)", "sigma", "mu", "gamma", "b", "alpha", "d", "theta", "r"]
    rows = [[f.j, f.ant, f.sigma, f.mu, f.gamma, f.b, f.alpha, f.d, f.theta, f.r]
            for f in robot.frames]
    return format_table(headers, rows)


def dynamic_table(robot: "Robot") -> str:
    """Inertial parameters and friction, external wrenches, joint data and the base vectors."""
    parts = [
        "Inertial parameters and friction\n" + format_table(
            ["j", *_INERTIAL],
            [[link.j, *(getattr(link, k) for k in _INERTIAL)] for link in robot.links]),
        "External wrenches (exerted by link j on the environment)\n" + format_table(
            ["j", *_WRENCH],
            [[link.j, *(getattr(link, k) for k in _WRENCH)] for link in robot.links]),
        "Joints\n" + format_table(
            ["j", *_JOINT],
            [[jt.j, *(getattr(jt, k) for k in _JOINT)] for jt in robot.joints]),
        "Base and gravity\n" + "\n".join(
            f"{key} = ({', '.join(_str(v) for v in getattr(robot, key))})"
            for key in ("G", *BASE_MOTION_FIELDS, "Z")),
    ]
    return "\n\n".join(parts)


def _dynamic_symbols(robot: "Robot") -> set[sympy.Symbol]:
    found: set[sympy.Symbol] = set()
    for link in robot.links:
        for key in (*_INERTIAL, *_WRENCH):
            found |= getattr(link, key).free_symbols
    for joint in robot.joints:
        for key in JOINT_STATE_FIELDS:
            found |= getattr(joint, key).free_symbols
    return found


def _is_dynamic(model: "Model") -> bool:
    # the registry, above the printers, says which models are dynamic (symoro.services)
    if model.name in services.lookup("models.dynamic")():
        return True
    return bool(set(model.inputs) & _dynamic_symbols(model.robot))


def _header(model: "Model", tables: bool) -> list[str]:
    robot = model.robot
    lines = [model.title]
    if robot is not None:
        kind = _STRUCTURE.get(int(robot.structure), str(robot.structure))
        extras = "".join([", floating base" if robot.is_floating else "",
                          ", mobile base" if robot.is_mobile else ""])
        lines.append(f"Robot: {robot.name} ({kind}{extras}, NL = {robot.nl}, "
                     f"NJ = {robot.nj}, NF = {robot.nf})")
    lines.append("Generated by symoro")
    lines.append(f"Inputs: {', '.join(s.name for s in model.inputs) or 'none'}")
    lines.append(f"Outputs: {', '.join(s.name for s in model.outputs) or 'none'}")
    if tables and robot is not None:
        lines += ["", "Geometric parameters", geometric_table(robot)]
        if _is_dynamic(model):
            lines += ["", dynamic_table(robot)]
    return lines


def print_model(model: "Model", *, tables: bool = True) -> str:
    """The model as a plain-text listing.

    Parameters
    ----------
    model : Model
    tables : bool
        Include the robot's parameter tables in the header (the dynamic ones only for
        dynamic models: a name of :func:`symoro.models.dynamic_model_names` or inputs among
        the robot's
        dynamic parameters).

    Returns
    -------
    str
        Header, ``Equations`` section, and the last line
        ``Number of operations: N multiplications, M additions, K functions``.
    """
    printer = _Printer()
    lines = _header(model, tables)
    lines += ["", "Equations"]
    lines += [f"{symbol.name} = {printer.doprint(rhs)}" for symbol, rhs in model.equations]
    lines += ["", f"Number of operations: {model.ops()}"]
    return "\n".join(lines) + "\n"


# deprecated: the registry holds the list of dynamic models
__getattr__ = module_getattr("symoro.codegen.text", {
    "DYNAMIC_MODELS": (lambda: services.lookup("models.dynamic")(),
                       "symoro.models.dynamic_model_names()")})
