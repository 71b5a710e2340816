"""The standard dynamic parameters of a robot, as the identification models see them.

The dynamic model is linear in the inertial parameters of every link (guide eq. 3.59, §3.5.2.1)::

    Kj = [XXj XYj XZj YYj YZj ZZj MXj MYj MZj Mj]        (eq. 3.71)

and in the rotor inertia ``IAj`` and the friction coefficients ``FSj``, ``FVj`` of the joint
(eq. 3.55).  The external wrench ``FX..CZ`` is not a parameter: it is a known input of the
inverse dynamic model, absent from the identification models.

A parameter whose value in the robot's table is exactly zero is *absent* (the link has no
rotor, the joint no friction…): it has no column in a regressor.  Every other value — a
symbol, an expression or a number — is a parameter: numbers are the values a simulation
uses, never constants removed from the model.

Examples
--------
>>> import symoro as sm
>>> params = standard_parameters(sm.robots.load("rx90"))
>>> len(params), params[0].name, params[-1].name
(78, 'XX1', 'FV6')
>>> [p.name for p in standard_parameters(sm.Robot.serial(1), friction=False)][-2:]
['M1', 'IA1']
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable, Mapping, Sequence

import sympy

from symoro.robot import DRIVE_FIELDS, INERTIAL_FIELDS, WRENCH_FIELDS, Robot, indexed_name
from symoro.runtime.values import MissingValueError

__all__ = ["INERTIAL", "JOINT_PARAMETERS", "Parameter", "standard_parameters",
           "parameter_robot", "without_wrench", "check_identifiable_robot"]

#: The inertial parameters of a link, in the order of guide eq. (3.71).
INERTIAL = INERTIAL_FIELDS
#: The joint parameters: rotor inertia and friction (guide eq. 3.55).
JOINT_PARAMETERS = DRIVE_FIELDS

_WRENCH = WRENCH_FIELDS


@dataclass(frozen=True)
class Parameter:
    """One dynamic parameter: the slot ``field`` of link ``link``.

    Attributes
    ----------
    link : int
    field : str
        ``"XX"`` … ``"M"``, ``"IA"``, ``"FS"`` or ``"FV"``.
    symbol : sympy.Symbol
        The name of its column (``XX2``, or ``XXR2`` for a grouped base parameter).
    value : sympy.Expr
        Its value in terms of the robot's table: the table's entry, or for a base
        parameter the regrouping relation.

    Examples
    --------
    >>> import symoro as sm
    >>> standard_parameters(sm.robots.load("planar2r"))[0]
    Parameter(link=1, field='XX', symbol=XX1, value=XX1)
    """

    link: int
    field: str
    symbol: sympy.Symbol
    value: sympy.Expr

    @property
    def name(self) -> str:
        return self.symbol.name


def _symbol(name: str) -> sympy.Symbol:
    return sympy.Symbol(name, real=True)


def check_identifiable_robot(robot: Robot, what: str) -> None:
    """Refuse a floating or mobile base: these models are those of a fixed base."""
    if robot.has_moving_base:
        kind = "floating" if robot.is_floating else "mobile"
        raise ValueError(f"{robot.name}: {what} is defined for a fixed base; this robot has "
                         f"a {kind} base")


def _moving(robot: Robot, j: int) -> bool:
    return robot.frame(j).sigma != 2


def standard_parameters(robot: Robot, *, friction: bool = True,
                        rotor: bool = True) -> list[Parameter]:
    """The parameters of the links 1..NL that are not zero in the table, link by link.

    Per link: the ten inertial parameters (eq. 3.71), then ``IA``, ``FS``, ``FV`` of its joint
    (``rotor``/``friction`` False leave them out).  A link on a fixed frame (σ = 2) has no
    joint, hence no ``IA``, ``FS``, ``FV``.  Columns are named by the default names
    (``XX1``, ``MX3``…) whatever the table holds.

    Examples
    --------
    >>> import symoro as sm
    >>> [p.symbol for p in standard_parameters(sm.robots.load("planar2r"))][:4]
    [XX1, XY1, XZ1, YY1]
    """
    fields = INERTIAL + (("IA",) if rotor else ()) + (("FS", "FV") if friction else ())
    out = []
    for j in range(1, robot.nl + 1):
        link = robot.link(j)
        for key in fields:
            value = getattr(link, key)
            if value == 0 or (key in JOINT_PARAMETERS and not _moving(robot, j)):
                continue
            out.append(Parameter(j, key, _symbol(indexed_name(key, j, wide=robot.wide)),
                                 value))
    return out


def without_wrench(robot: Robot) -> Robot:
    """The robot with no external wrench (``FX..CZ`` zero on every link)."""
    for link in robot.links:
        if any(getattr(link, key) != 0 for key in _WRENCH):
            robot = robot.replace_link(link.j, **{key: 0 for key in _WRENCH})
    return robot


def parameter_robot(robot: Robot, parameters: Iterable[Parameter]) -> Robot:
    """The robot whose dynamic table holds the parameters' symbols, zero elsewhere.

    Every slot of ``XX..M``, ``IA``, ``FS``, ``FV`` not among ``parameters`` is set to zero
    and the external wrench is removed: the inverse dynamic model of this robot is ``D K``
    exactly (guide eq. 3.59), the torque it gives is linear in the symbols.
    """
    given: dict[int, dict[str, sympy.Expr]] = {}
    for p in parameters:
        given.setdefault(p.link, {})[p.field] = p.symbol
    for j in range(1, robot.nl + 1):
        row = {key: given.get(j, {}).get(key, sympy.Integer(0))
               for key in INERTIAL + JOINT_PARAMETERS}
        robot = robot.replace_link(j, **row)
    return without_wrench(robot)


def values_by_name(parameters: Sequence[Parameter]) -> dict[str, sympy.Expr]:
    """``{column name: value}`` of a list of parameters."""
    return {p.name: p.value for p in parameters}


def numeric_values(parameters: Sequence[Parameter],
                   values: Mapping[str, float] | None = None) -> list[float]:
    """The parameters' values as floats, the table's symbols replaced by ``values``.

    Raises ``KeyError`` naming the parameter and the symbols that have no value.
    """
    given = {k if isinstance(k, str) else k.name: v for k, v in (values or {}).items()}
    out = []
    for p in parameters:
        expr = p.value
        free = expr.free_symbols
        if free:
            missing = sorted(s.name for s in free if s.name not in given)
            if missing:
                raise MissingValueError(f"{p.name}: no numeric value for {', '.join(missing)}")
            expr = expr.xreplace({s: sympy.Float(float(given[s.name])) for s in free})
        out.append(float(expr))
    return out
