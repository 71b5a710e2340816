"""The rules of closed loops (guide §4.5): cut joints and parallelograms.

At a cut joint the two aligned frames give relations between the energy functions of the
links on each side (guide §4.5.1, eqs. 4.50–4.52), each grouping a parameter of the link of
largest index.  When every passive joint is linear in the active ones (a parallelogram,
§4.5.2), links that keep a constant relative orientation share their inertia tensors (eqs.
4.53–4.56) and the friction of joints whose velocities are proportional is grouped (eq. 4.40).

Examples
--------
>>> import symoro as sm
>>> from symoro.parameters.loop_rules import _linear_loops
>>> loops = _linear_loops(sm.robots.load("sr400"))     # a parallelogram: links 2, 3, 7, 8
>>> sorted(loops.links), {b: a for b, (a, _) in loops.parallel.items()}
([1, 2, 3, 7, 8], {7: 3, 8: 2})
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping, Sequence

import numpy as np
import sympy

from symoro.core.equations import as_basic
from symoro.core.frames import elementary_matrix, numeric_transform, step_ops, tree_steps
from symoro.core.reference import ReferencePoint
from symoro.geometry.loops import LoopError, loop_solution
from symoro.kinematics.constraints import loop_branches
from symoro.parameters.dependencies import PolynomialForms
from symoro.parameters.grouping import (
    INERTIA_FIELDS,
    body_matrix,
    clean,
    frame_position,
    frame_rotation,
    is_zero,
)
from symoro.parameters.slots import Slot, _Slots
from symoro.parameters.standard import INERTIAL
from symoro.robot import Robot

__all__: list[str] = []

_ZERO = sympy.Integer(0)


@dataclass
class _Loops:
    """Loops whose closure is linear in the joint angles (parallelograms, guide §4.5.2)."""

    angles: dict[sympy.Symbol, sympy.Expr]        # q of a passive or cut joint -> of qa
    velocities: dict[sympy.Symbol, sympy.Expr]    # QPp -> Σ coefficient · QPa
    coefficients: dict[int, dict[int, sympy.Expr]]  # joint p -> {active a: ∂qp/∂qa}
    links: set[int]
    parallel: dict[int, tuple[int, sympy.Matrix]]  # link b -> (link a, aRb constant)


def _linear_loops(robot: Robot) -> _Loops | None:
    """The loops' solution when every passive and cut joint is linear in the active ones.

    That is what a parallelogram gives (:func:`symoro.loop_solution`: opposite links stay
    parallel); None for other loops, whose parameters are those of the equivalent tree.
    """
    if not robot.n_loops:
        return None
    try:
        solution = loop_solution(robot)
    except LoopError:
        return None
    if any(s not in set(solution.outputs) for s, _ in solution.equations):
        return None  # intermediate variables: not a linear solution
    active = {robot.frame(a).q: a for a in robot.active_joints}
    linear = _linear_equations(robot, solution.equations, active)
    if linear is None:
        return None
    loops = _Loops(*linear, _loop_links(robot), {})
    ordered = sorted(loops.links)
    for b in ordered:
        for a in ordered:
            if a >= b:
                break
            R = _relative_rotation(robot, a, b, loops.angles, list(active))
            if R is not None:
                loops.parallel[b] = (a, R)
                break
    return loops


def _linear_equations(robot: Robot, equations: Sequence[tuple[sympy.Symbol, sympy.Expr]],
                      active: Mapping[sympy.Symbol, int]
                      ) -> tuple[dict[sympy.Symbol, sympy.Expr], dict[sympy.Symbol, sympy.Expr],
                                 dict[int, dict[int, sympy.Expr]]] | None:
    """The angles, velocities and coefficients of ``_Loops`` from the loops' solution
    ``qp = f(qa)``, or None when a passive joint is prismatic or not linear in the active
    angles ``active`` (symbol -> joint)."""
    by_symbol = {robot.frame(j).q: j for j in robot.passive_joints}
    angles, velocities, coefficients = {}, {}, {}
    for symbol, expr in equations:
        if robot.frame(by_symbol[symbol]).sigma != 0:
            return None
        try:
            poly = sympy.Poly(expr, *active)
        except sympy.PolynomialError:
            return None
        if poly.total_degree() > 1 or any(c.free_symbols & set(active)
                                          for c in poly.coeffs()):
            return None
        j = by_symbol[symbol]
        coefficients[j] = {a: sympy.diff(expr, q) for q, a in active.items()
                           if sympy.diff(expr, q) != 0}
        angles[symbol] = expr
        velocities[robot.joint(j).QP] = sum((c * robot.joint(a).QP
                                             for a, c in coefficients[j].items()), _ZERO)
    return angles, velocities, coefficients


def _loop_links(robot: Robot) -> set[int]:
    """The links on the loops: both branches from each loop's root (the root included)."""
    links: set[int] = set()
    for k, kb in robot.loops:
        root, one, other = loop_branches(robot, k, kb)
        links |= {f for f in (root, *one, *other) if 1 <= f <= robot.nl}
    return links


def _relative_rotation(robot: Robot, a: int, b: int, angles: Mapping[sympy.Symbol, sympy.Expr],
                       active: Sequence[sympy.Symbol]) -> sympy.Matrix | None:
    """``aRb`` when it is constant once the loops are closed (eq. 4.53), else None."""
    ops = [(kind, as_basic(value).xreplace(dict(angles)))
           for origin, to, downward in tree_steps(robot, a, b)
           for kind, value in step_ops(robot, origin, to, downward) if kind in ("Rz", "Rx")]
    draw = ReferencePoint(len(active), 0.5, 1.5)  # two configurations: a quick test first
    free = set().union(*(value.free_symbols for _, value in ops)) - set(active) if ops \
        else set()
    constants = draw.values(free)
    numbers = []
    for _ in range(2):
        point = {**draw.angles(active), **constants}
        numbers.append(numeric_transform([(k, float(v.xreplace(point))) for k, v in ops]))
    if np.max(np.abs(numbers[0] - numbers[1])) > 1e-9:
        return None
    R = sympy.eye(3)
    for kind, value in ops:
        R = R * elementary_matrix(kind, value)[:3, :3]
    forms = PolynomialForms((), active, ())  # the numbers said constant: check it exactly
    forms.prepare(list(R))
    if any(forms.canonical(entry) for entry in R):
        return None
    zero = {q: _ZERO for q in active}
    return R.xreplace(zero).applyfunc(lambda e: clean(sympy.expand_trig(e)))


def _loop_rules(robot: Robot, slots: _Slots, loops: _Loops, j: int) -> None:
    """Links of a parallelogram with constant relative orientation (eqs. 4.53–4.56)."""
    if j not in loops.parallel:
        return
    a, R = loops.parallel[j]
    slots.move_body(f"parallelogram loop: links {a} and {j} stay parallel, J{j} into link {a} "
                    f"(eqs. 4.55, 4.56)", j, a, INERTIA_FIELDS, R, sympy.zeros(3, 1))


#: The slots of a link, last first: the guide groups the parameter of largest index (§4.5.1).
_PIVOT_ORDER = tuple(reversed(INERTIAL))


def _cut_joint_rules(robot: Robot, slots: _Slots, m: int) -> None:
    """General loops (guide §4.5.1, eqs. 4.50–4.52), at link m of largest index.

    Frames k (cut joint, on link i = a(k)) and k+B (on link j = a(k+B)) are aligned: a body
    fixed to frame k that does not see the rotation (or translation) of joint k has the same
    energy carried by link i or by link j.  For a revolute k these bodies are those of
    Theorem 1 (``diag(1, 1, 0)``, ``MZ`` along zk, a mass): three relations
    ``hj jλ(k+B) = hi iλk`` (eq. 4.51); for a prismatic k, the six unit inertias (eq. 4.52).
    Each relation groups one slot of link m — one the tree's rules will not move.
    """
    for k, kb in robot.loops:
        frame, closing = robot.frame(k), robot.frame(kb)
        i, j = frame.ant, closing.ant
        if max(i, j) != m or frame.sigma == 2:
            continue
        bodies = ("XX", "MZ", "M") if frame.sigma == 0 else INERTIA_FIELDS
        scale = {"XX": {"XX": sympy.Integer(1), "YY": sympy.Integer(1)}}
        seen_i = body_matrix(frame_rotation(frame, _ZERO), frame_position(
            frame, {frame.q: 0} if frame.q is not None else None), ["XX", "YY", *bodies])
        seen_j = body_matrix(frame_rotation(closing), frame_position(closing),
                             ["XX", "YY", *bodies])
        rows = []
        for body in bodies:
            row: dict[Slot, sympy.Expr] = {}
            for link, seen, sign in ((j, seen_j, 1), (i, seen_i, -1)):
                if link == 0:
                    continue  # the base: a constant energy
                for unit, c in scale.get(body, {body: sympy.Integer(1)}).items():
                    for target, value in seen[unit].items():
                        row[(link, target)] = row.get((link, target), _ZERO) + sign * c * value
            rows.append({s: clean(v) for s, v in row.items() if not is_zero(v)})
        _apply_relations(robot, slots, m, rows, f"cut joint {k}: frames {k} and {kb} aligned, "
                                                f"links {i} and {j} (eq. 4.51)")


def _apply_relations(robot: Robot, slots: _Slots, m: int, rows: list[dict[Slot, sympy.Expr]],
                     rule: str) -> None:
    """``Σ c_s h_s = 0`` for each row: group one slot of link m per independent row."""
    frame = robot.frame(m)
    moved = {0: ("YY", "MZ", "M"), 1: INERTIA_FIELDS, 2: INERTIAL}[frame.sigma]
    allowed = [(m, f) for f in _PIVOT_ORDER if f not in moved]
    pending = [dict(r) for r in rows if r]
    while pending:
        row = pending.pop(0)
        pivot = next((p for p in allowed if p in row and slots.has(*p)), None)
        if pivot is None:
            continue
        c = row[pivot]
        slots.regroup(rule, [pivot], {s: {pivot: clean(-v / c)} for s, v in row.items()
                                      if s != pivot})
        allowed.remove(pivot)
        for other in pending:  # eliminate the pivot from the relations left
            _eliminate_pivot(other, row, pivot)


def _eliminate_pivot(other: dict[Slot, sympy.Expr], row: Mapping[Slot, sympy.Expr],
                     pivot: Slot) -> None:
    """``other −= (other[pivot] / row[pivot]) · row``, in place, its zeros dropped."""
    factor = other.pop(pivot, None)
    if factor is None:
        return
    c = row[pivot]
    for s, v in row.items():
        if s != pivot:
            other[s] = clean(other.get(s, _ZERO) - factor / c * v)
    for s in [s for s, v in other.items() if v == 0]:
        del other[s]


def _loop_friction(robot: Robot, slots: _Slots, loops: _Loops) -> None:
    """Friction of a passive joint whose velocity is proportional to another joint's.

    ``q̇p = λ q̇k`` gives the columns ``FVp → λ² FVk`` and ``FSp → |λ| FSk`` of the model
    projected on the active joints (eq. 4.40).
    """
    vectors = {a: {a: sympy.Integer(1)} for a in robot.active_joints}
    vectors.update(loops.coefficients)
    for p in sorted(loops.coefficients):
        for k in sorted(vectors):
            if k >= p and k not in robot.active_joints:
                continue
            if k == p:
                continue
            ratio = _ratio(vectors[p], vectors[k])
            if ratio is None:
                continue
            rule = (f"parallelogram loop: the velocity of joint {p} is {ratio} times that of "
                    f"joint {k} (eq. 4.40)")
            slots.regroup(rule, [(p, "FV")], {(k, "FV"): {(p, "FV"): ratio ** 2}})
            slots.regroup(rule, [(p, "FS")], {(k, "FS"): {(p, "FS"): abs(ratio)}})
            break


def _ratio(u: Mapping[int, sympy.Expr], v: Mapping[int, sympy.Expr]) -> sympy.Expr | None:
    if set(u) != set(v) or not u:
        return None
    keys = sorted(u)
    ratio = sympy.nsimplify(u[keys[0]] / v[keys[0]])
    if all(is_zero(u[k] - ratio * v[k]) for k in keys):
        return ratio
    return None
