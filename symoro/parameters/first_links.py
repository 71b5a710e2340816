"""The rules of the first links: what the joints near the base cannot reveal (guide §3.5.2.3).

With r1 the first revolute joint from the base and r2 the first one not parallel to it (for
each branch of a tree), every link is classified (guide Theorem 3, §4.2.3): it only
translates (C0), turns about the axis of r1 (C1), or moves in general (C2).  Rules 3–7 of
§3.5.2.3, Table 4.1 and eq. 4.18 (§4.5.3), Theorem 4 for the rotor inertias and, without
gravity, eq. 3.97 for a link turning about a fixed point apply to them; what is left on
these links is compared in exact canonical form (eqs. 3.69–3.70,
:mod:`symoro.parameters.dependencies`).

Examples
--------
>>> import symoro as sm
>>> from symoro.parameters.first_links import _classify
>>> info = _classify(sm.robots.load("rx90"))
>>> [info[j].kind for j in range(1, 7)]
['C1', 'C2', 'C2', 'C2', 'C2', 'C2']
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping, Sequence

import sympy

from symoro.core.equations import new_system
from symoro.parameters.dependencies import PolynomialForms, relations
from symoro.parameters.energy import EnergyTerms
from symoro.parameters.grouping import (
    INERTIA_FIELDS,
    clean,
    frame_position,
    frame_rotation,
    is_zero,
)
from symoro.parameters.slots import _Slots
from symoro.parameters.standard import INERTIAL
from symoro.robot import MOMENT_FIELDS, Frame, Robot

__all__: list[str] = []

_ZERO = sympy.Integer(0)
_EZ = sympy.Matrix([0, 0, 1])


@dataclass
class _LinkInfo:
    """Where link j is with respect to the rules of the first links."""

    kind: str                          # "C0" translates, "C1" turns about u, "C2" general
    u: sympy.Matrix | None = None      # the axis of r1 in frame j (C1)
    u0: sympy.Matrix | None = None     # the axis of r1 in frame 0 (C1)
    R0: sympy.Matrix | None = None     # 0Rj (C0: constant)
    still: bool = False                # no moving joint from the base to j
    on_axis: bool = False              # C1: Oj never leaves the axis of r1
    along: bool = True                 # every prismatic joint so far along u (or none)


def _parallel(a: sympy.Matrix, b: sympy.Matrix) -> bool:
    return all(is_zero(c) for c in a.cross(b))


def _perpendicular_part(P: sympy.Matrix, u: sympy.Matrix) -> sympy.Matrix:
    return (P - P.dot(u) * u).applyfunc(clean)


def _classify(robot: Robot) -> dict[int, _LinkInfo]:
    """The class of every link 1..NL (guide Theorem 3, §4.2.3 rules)."""
    info: dict[int, _LinkInfo] = {0: _LinkInfo("C0", R0=sympy.eye(3), still=True)}
    for j in range(1, robot.nl + 1):
        frame = robot.frame(j)
        parent = info[frame.ant]
        if parent.kind == "C2":
            info[j] = _LinkInfo("C2")
        elif parent.kind == "C0":
            info[j] = _after_translating(robot, info, j)
        else:
            info[j] = _after_turning(frame, parent)
    del info[0]
    return info


def _after_translating(robot: Robot, info: dict[int, _LinkInfo], j: int) -> _LinkInfo:
    """Link j on a link that only translates (C0): r1 when joint j is revolute."""
    frame = robot.frame(j)
    parent = info[frame.ant]
    if frame.sigma == 0:  # r1: the first revolute joint of this branch
        u0 = (parent.R0 * frame_rotation(frame, _ZERO) * _EZ).applyfunc(clean)
        along = all(_parallel(a, u0) for a in _c0_axes(robot, info, j))
        return _LinkInfo("C1", u=_EZ, u0=u0, on_axis=True, along=along)
    R0 = (parent.R0 * frame_rotation(frame)).applyfunc(clean)
    return _LinkInfo("C0", R0=R0, still=parent.still and frame.sigma == 2)


def _after_turning(frame: Frame, parent: _LinkInfo) -> _LinkInfo:
    """Link j on a link that turns about the axis u of r1 (C1): r2 when joint j is revolute
    and not parallel to u."""
    u_parent = parent.u
    if frame.sigma == 0:
        u = (frame_rotation(frame, _ZERO).T * u_parent).applyfunc(clean)
        if not (is_zero(u[0]) and is_zero(u[1])):
            return _LinkInfo("C2", u=u)  # r2: the axis of r1 in frame j (Theorem 4)
        offset = _perpendicular_part(frame_position(frame), u_parent)
        return _LinkInfo("C1", u=sympy.Matrix([0, 0, sympy.sign(u[2])]),
                         u0=parent.u0, along=parent.along,
                         on_axis=parent.on_axis and all(is_zero(c) for c in offset))
    u = (frame_rotation(frame).T * u_parent).applyfunc(clean)
    q = frame.q
    P = frame_position(frame, {q: 0} if q is not None else None)
    offset = _perpendicular_part(P, u_parent)
    along = frame.sigma == 2 or (is_zero(u[0]) and is_zero(u[1]))
    return _LinkInfo("C1", u=u, u0=parent.u0, along=parent.along and along,
                     on_axis=parent.on_axis and along and all(is_zero(c) for c in offset))


def _c0_axes(robot: Robot, info: dict[int, _LinkInfo], j: int) -> list[sympy.Matrix]:
    """The base-frame axes of the prismatic joints from the base to link j (excluded)."""
    axes = []
    for k in robot.chain(j)[:-1]:
        if robot.frame(k).sigma == 1:
            axes.append((info[k].R0 * _EZ).applyfunc(clean))
    return axes


def _on_line(X: sympy.Matrix, p: sympy.Matrix, v: sympy.Matrix) -> bool:
    return _parallel(X - p, v) if any(not is_zero(c) for c in X - p) else True


def _fixed_points(robot: Robot) -> dict[int, sympy.Matrix]:
    """Without gravity: the point of each link that never moves, in the link's frame.

    A link turning about a fixed point F (every revolute axis from the base through F, no
    prismatic joint) has the kinetic energy ``½ ωᵀ JF ω`` only: its first moments act
    through ``JF`` alone (the inertia about F, eq. 3.97).  With gravity they do not.
    """
    if not all(is_zero(g) for g in robot.G):
        return {}
    still: dict[int, Any] = {0: "all"}  # "all", ("line", p, v), ("point", F) or None
    out = {}
    for j in range(1, robot.nl + 1):
        frame = robot.frame(j)
        here = _still_part(frame, still.get(frame.ant))
        still[j] = here
        if isinstance(here, tuple) and here[0] == "point":
            out[j] = here[1]
    return out


def _still_part(frame: Frame, S: Any) -> Any:
    """What of link j never moves, given ``S``, what of its antecedent never moves:
    ``"all"``, a line ``("line", p, v)``, a point ``("point", F)`` (in frame j) or None."""
    R = frame_rotation(frame, _ZERO) if frame.sigma == 0 else frame_rotation(frame)
    P = frame_position(frame)
    if S == "all":
        return "all" if frame.sigma == 2 else (("line", sympy.zeros(3, 1), _EZ)
                                               if frame.sigma == 0 else None)
    if S is None or frame.sigma == 1:
        return None
    if frame.sigma == 2:  # carried along: the same point or line, seen from frame j
        if S[0] == "point":
            return "point", (R.T * (S[1] - P)).applyfunc(clean)
        return "line", (R.T * (S[1] - P)).applyfunc(clean), (R.T * S[2]).applyfunc(clean)
    return _still_after_turn(S, R, P, (R * _EZ).applyfunc(clean))


def _still_after_turn(S: Any, R: sympy.Matrix, P: sympy.Matrix, z: sympy.Matrix) -> Any:
    """What stays still after a revolute joint of axis z through P (frame j: ``R``, ``P``)
    on a link whose still part is the point or line ``S``."""
    if S[0] == "point":
        return ("point", (R.T * (S[1] - P)).applyfunc(clean)) if _on_line(S[1], P, z) \
            else None
    p, v = S[1], S[2]
    if _parallel(v, z):
        return ("line", sympy.zeros(3, 1), _EZ) if _on_line(p, P, z) else None
    n = v.cross(z)
    if not is_zero((P - p).dot(n)):
        return None
    a = clean(((P - p).cross(z)).dot(n) / n.dot(n))  # the two axes meet at X
    X = (p + a * v).applyfunc(clean)
    return "point", (R.T * (X - P)).applyfunc(clean)


def _first_link_rules(robot: Robot, slots: _Slots, info: dict[int, _LinkInfo],
                      j: int, fixed: Mapping[int, sympy.Matrix]) -> None:
    """Rules 3–7 of guide §3.5.2.3 / §4.5.3 and Theorem 4 for link j, by its class."""
    frame = robot.frame(j)
    link = info[j]
    g = sympy.Matrix(robot.G)
    if link.kind == "C0":
        _translating_rules(slots, info, frame, g)
    elif link.kind == "C1" and frame.sigma == 0:
        _parallel_revolute_rules(slots, info, frame, g)
    elif link.kind == "C1":  # prismatic (or fixed) between r1 and r2
        if frame.sigma == 1:
            _prismatic_between_rules(slots, link, frame)
    else:
        _general_link_rules(slots, info, frame, fixed)


def _translating_rules(slots: _Slots, info: dict[int, _LinkInfo], frame: Frame,
                       g: sympy.Matrix) -> None:
    """Link j before r1 (C0): rule 7, and Theorem 4 for a prismatic joint."""
    j, i, link = frame.j, frame.ant, info[frame.j]
    slots.eliminate(f"link {j} only translates (rule 7, omega = 0)", j,
                    MOMENT_FIELDS)
    if frame.sigma == 1 and info.get(i, _LinkInfo("C0", still=True)).still \
            and is_zero(g.dot(link.R0 * _EZ)):
        slots.move(f"prismatic joint {j} on a still link, perpendicular to gravity "
                   f"(Theorem 4)", j, {"M": {"IA": sympy.Integer(1)}}, ["IA"])


def _parallel_revolute_rules(slots: _Slots, info: dict[int, _LinkInfo], frame: Frame,
                             g: sympy.Matrix) -> None:
    """A revolute link j parallel to r1 (C1): rules 5 and 6, and Theorem 4."""
    j, i, link = frame.j, frame.ant, info[frame.j]
    slots.eliminate(f"revolute link {j} parallel to r1 (rule 5)", j,
                    ("XX", "XY", "XZ", "YZ"))
    if link.on_axis and link.along and _parallel(g, link.u0):
        slots.eliminate(f"link {j} turns about the vertical axis of r1 (rule 6)", j,
                        ("MX", "MY"))
    if info.get(i) is None or info[i].kind == "C0":
        slots.move(f"revolute joint {j} on a link that does not turn (Theorem 4)", j,
                   {"ZZ": {"IA": sympy.Integer(1)}}, ["IA"])


def _prismatic_between_rules(slots: _Slots, link: _LinkInfo, frame: Frame) -> None:
    """A prismatic link j between r1 and r2 (C1): rule 3 and eq. 4.18, or Table 4.1."""
    j, i = frame.j, frame.ant
    u = link.u
    assert u is not None  # every link between r1 and r2 knows the axis of r1
    if is_zero(u[0]) and is_zero(u[1]):
        slots.eliminate(f"prismatic joint {j} along the axis of r1 (rule 3, eq. 4.18)",
                        j, ("MZ",))
        R, P = frame_rotation(frame), frame_position(frame, {frame.q: 0})
        slots.move_body(f"prismatic joint {j} along the axis of r1 (eq. 4.18): link "
                        f"{j} into link {i}", j, i, ("MX", "MY"), R, P)
    else:
        _table_4_1(slots, j, u)


def _general_link_rules(slots: _Slots, info: dict[int, _LinkInfo], frame: Frame,
                        fixed: Mapping[int, sympy.Matrix]) -> None:
    """A link j that moves in general (C2): eq. 3.97 without gravity, and Theorem 4."""
    j, i, link = frame.j, frame.ant, info[frame.j]
    # without gravity: a link turning about a fixed point F has the energy ½ ωᵀ JF ω
    if j in fixed and frame.sigma == 0:
        slots.move_body(f"no gravity, link {j} turns about a fixed point: its first moments "
                        f"act through its inertia about that point (eq. 3.97)", j, j,
                        ("MX", "MY", "MZ", "M"), sympy.eye(3), -fixed[j],
                        targets=INERTIA_FIELDS)
    # the joint just after r1, perpendicular to it (Theorem 4)
    if frame.sigma == 0 and info.get(i) is not None and info[i].kind == "C1" \
            and link.u is not None and is_zero(link.u[2]):
        slots.move(f"revolute joint {j} perpendicular to the axis of r1 (Theorem 4)", j,
                   {"ZZ": {"IA": sympy.Integer(1)}}, ["IA"])


def _table_4_1(slots: _Slots, j: int, u: sympy.Matrix) -> None:
    """The first moment of j along the axis of r1 has no effect (guide Table 4.1)."""
    rule = f"prismatic joint {j} not along the axis of r1 (Table 4.1)"
    ux, uy, uz = u
    if not is_zero(uz):
        slots.move(rule, j, {"MX": {"MZ": -ux / uz}, "MY": {"MZ": -uy / uz}}, ["MZ"])
    elif not is_zero(uy):
        slots.move(rule, j, {"MX": {"MY": -ux / uy}}, ["MY"])
    else:
        slots.eliminate(rule, j, ("MX",))


def _exact_analysis(robot: Robot, slots: _Slots, links: Sequence[int],
                    constraints: Mapping[sympy.Symbol, sympy.Expr] | None = None,
                    rotor: bool = True) -> None:
    """Rule 6 of the module: exact relations between the remaining energy functions."""
    keys = INERTIAL + (("IA",) if rotor else ())
    candidates = [(j, k) for j in sorted(links) for k in keys if slots.has(j, k)]
    if not candidates:
        return
    needed: set[int] = set()
    for j in links:
        needed |= set(robot.chain(j))
    es = new_system(robot)
    terms = EnergyTerms(es, robot, sorted(needed))
    extra = dict(constraints or {})
    angles, variables = _joint_variables(robot, sorted(needed), extra)
    functions = [terms.coefficients(j).get(k, _ZERO) for j, k in candidates]
    forms = PolynomialForms(es.equations, angles, variables, extra)
    forms.prepare(functions)
    columns = [forms.canonical(h) for h in functions]
    for q, combination in relations(columns):
        target = candidates[q]
        moves = {candidates[p]: {target: t} for p, t in combination.items()}
        if combination:
            rule = ("energy of the first links: h of " + slots.name(*target)
                    + " is a combination of the others (eq. 3.70)")
        else:
            rule = "energy of the first links: constant h (eq. 3.69)"
        slots.regroup(rule, [target], moves)


def _joint_variables(robot: Robot, links: Sequence[int],
                     constraints: Mapping[sympy.Symbol, sympy.Expr]
                     ) -> tuple[set[sympy.Symbol], set[sympy.Symbol]]:
    """The angles of the revolute joints up to ``links`` and the other variables (the
    prismatic ones and every joint velocity), less those ``constraints`` give."""
    angles, variables = set(), set()
    for k in links:
        frame = robot.frame(k)
        if frame.sigma == 0:
            angles.add(frame.q)
        elif frame.sigma == 1:
            variables.add(frame.q)
        if frame.sigma != 2:
            variables.add(robot.joint(k).QP)
    for s in list(constraints):
        angles.discard(s)
        variables.discard(s)
    return angles, variables
