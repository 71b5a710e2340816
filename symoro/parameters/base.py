"""Base inertial parameters by the symbolic method (guide §3.5.2, §4.2.3, §4.5).

The base (minimum) parameters are the standard ones less those that have no effect on the
dynamic model and with others grouped (guide eqs. 3.61–3.63).  The rules work on the energy
functions h (eqs. 3.68–3.70) and are applied from the last link to the first (guide §3.5.2.3,
§4.5.3), each one moving the part of a link's parameters that the joints cannot reveal to
the links whose motion it shares (:mod:`symoro.parameters.grouping`):

1. **revolute joint j** (Theorem 1, eqs. 3.86, 4.14): ``XXRj = XXj − YYj``; YYj, MZj, Mj go to
   a(j).  The guide's printed ZZR term of eq. 4.14 has ``SSαi`` where the transfer gives
   ``SSαj`` (the ``1 − CC…SSα`` terms use αj too): the relation here is computed, not typed;
2. **prismatic joint j** (Theorem 2, eqs. 3.89, 4.16): the inertia tensor ``Jj`` goes to a(j);
3. **fixed frame** (σj = 2): the whole link goes to a(j);
4. **the first links** (Theorem 3, rules 3–7 of §3.5.2.3, Table 4.1, eq. 4.18), with r1 the
   first revolute joint from the base and r2 the first one not parallel to it (for each
   branch of a tree):

   - a link before r1 only translates: its MX, MY, MZ have no effect;
   - a revolute link j parallel to r1 (r1 ≤ j < r2): XX, XY, XZ, YZ have no effect; MX, MY
     too when Oj stays on the axis of r1 and the axes are along the gravity;
   - a prismatic link j between r1 and r2, along the axis of r1: MZj has no effect, MXj and
     MYj move to a(j) (eq. 4.18, whose ZZRs term appears when a(j)'s inertia reaches the
     revolute link s);  not along it: the component of MSj along the axis of r1 has no
     effect (Table 4.1);
5. **rotor inertias** (Theorem 4): ``ZZRj = ZZj + IAj`` when the antecedent's angular velocity
   is always perpendicular to the revolute axis j (the first revolute joints, and the joint
   after r1 when it is perpendicular to it); ``MRj = Mj + IAj`` for a prismatic joint on a
   still antecedent, perpendicular to the gravity;
6. **what is left on the first links** (those of rule 4, and the links of parallelogram
   loops): the energy functions of their remaining parameters are compared term by term
   in an exact canonical form (:mod:`symoro.parameters.dependencies`, eqs. 3.69–3.70):
   relations the rules above do not state (masses of prismatic chains, rotor inertias of
   prismatic joints, offsets) are found there;
7. **closed loops** (§4.5): at a cut joint the two aligned frames give three relations
   between the energy functions of the links on each side (six for a prismatic cut joint,
   eqs. 4.50–4.52), each grouping a parameter of the link of largest index; in a
   parallelogram (§4.5.2, eqs. 4.53–4.56) links that keep a constant relative orientation
   share their inertia tensors, the friction of passive joints whose velocities are
   proportional is grouped, and the exact analysis of rule 6 runs on the links of the loop
   with its (linear) closure substituted.

Examples
--------
>>> import symoro as sm
>>> base = sm.base_parameters(sm.robots.load("rx90"), friction=False)
>>> len(base.parameters), [p.name for p in base.parameters[:4]]
(40, ['ZZR1', 'XXR2', 'XY2', 'XZR2'])
>>> base.relations[sympy.Symbol("MYR5", real=True)]
MY5 + MZ6
"""

from __future__ import annotations

import dataclasses
import warnings
from dataclasses import dataclass
from typing import Any, Mapping, Sequence

import numpy as np
import sympy

from symoro.core.equations import as_basic, new_system
from symoro.core.frames import elementary_matrix, numeric_transform, step_ops, tree_steps
from symoro.core.reference import ReferencePoint
from symoro.geometry.loops import LoopError, loop_solution
from symoro.kinematics.constraints import loop_branches
from symoro.parameters.dependencies import PolynomialForms, relations
from symoro.parameters.energy import EnergyTerms
from symoro.parameters.grouping import (
    INERTIA_FIELDS,
    body_matrix,
    clean,
    frame_position,
    frame_rotation,
    is_zero,
)
from symoro.parameters.report import BaseParameters, Step
from symoro.parameters.standard import (
    INERTIAL,
    Parameter,
    check_identifiable_robot,
    standard_parameters,
)
from symoro.robot import MOMENT_FIELDS, Robot, RobotWarning, indexed_name

__all__ = ["base_parameters", "base_robot"]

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
            continue
        if parent.kind == "C0":
            if frame.sigma == 0:  # r1: the first revolute joint of this branch
                u0 = (parent.R0 * frame_rotation(frame, _ZERO) * _EZ).applyfunc(clean)
                along = all(_parallel(a, u0) for a in _c0_axes(robot, info, j))
                info[j] = _LinkInfo("C1", u=_EZ, u0=u0, on_axis=True, along=along)
            else:
                R0 = (parent.R0 * frame_rotation(frame)).applyfunc(clean)
                info[j] = _LinkInfo("C0", R0=R0, still=parent.still and frame.sigma == 2)
            continue
        # parent turns about u (C1)
        u_parent = parent.u
        if frame.sigma == 0:
            u = (frame_rotation(frame, _ZERO).T * u_parent).applyfunc(clean)
            if is_zero(u[0]) and is_zero(u[1]):
                offset = _perpendicular_part(frame_position(frame), u_parent)
                info[j] = _LinkInfo("C1", u=sympy.Matrix([0, 0, sympy.sign(u[2])]),
                                    u0=parent.u0, along=parent.along,
                                    on_axis=parent.on_axis and all(is_zero(c) for c in offset))
            else:
                info[j] = _LinkInfo("C2", u=u)  # r2: the axis of r1 in frame j (Theorem 4)
        else:
            u = (frame_rotation(frame).T * u_parent).applyfunc(clean)
            q = frame.q
            P = frame_position(frame, {q: 0} if q is not None else None)
            offset = _perpendicular_part(P, u_parent)
            along = frame.sigma == 2 or (is_zero(u[0]) and is_zero(u[1]))
            info[j] = _LinkInfo("C1", u=u, u0=parent.u0, along=parent.along and along,
                                on_axis=parent.on_axis and along
                                and all(is_zero(c) for c in offset))
    del info[0]
    return info


def _c0_axes(robot: Robot, info: dict[int, _LinkInfo], j: int) -> list[sympy.Matrix]:
    """The base-frame axes of the prismatic joints from the base to link j (excluded)."""
    axes = []
    for k in robot.chain(j)[:-1]:
        if robot.frame(k).sigma == 1:
            axes.append((info[k].R0 * _EZ).applyfunc(clean))
    return axes


Slot = tuple[int, str]
Form = dict[sympy.Symbol, sympy.Expr]   # a linear form of the standard parameters


class _Slots:
    """The grouped parameters of every link, as linear forms of the standard ones.

    Slot ``(j, "XX")`` holds ``{XX2: 1, YY2: -1, M3: D3**2, …}``: the grouped parameter
    that multiplies the energy function of the slot.  Every rule is a :meth:`regroup`:
    some slots emptied into others with coefficients that depend on the geometry only.
    """

    def __init__(self, robot: Robot, parameters: Sequence[Parameter]) -> None:
        self.robot = robot
        self.forms: dict[Slot, Form] = {}
        self.symbol: dict[Slot, sympy.Symbol] = {}
        for p in parameters:
            self.forms[(p.link, p.field)] = {p.symbol: sympy.Integer(1)}
            self.symbol[(p.link, p.field)] = p.symbol
        self.steps: list[Step] = []
        self.changed: dict[Slot, list[int]] = {}

    def name(self, j: int, key: str) -> str:
        return indexed_name(key, j, wide=self.robot.wide)

    def form(self, j: int, key: str) -> Form:
        return self.forms.get((j, key), {})

    def has(self, j: int, key: str) -> bool:
        return bool(self.forms.get((j, key)))

    def get(self, j: int, key: str) -> sympy.Expr:
        """The slot as an expression of the standard parameters."""
        return sympy.Add(*[c * s for s, c in self.form(j, key).items()])

    def regroup(self, rule: str, moved: Sequence[Slot],
                moves: Mapping[Slot, Mapping[Slot, sympy.Expr]]) -> None:
        """``target += Σ coefficient · source`` for each target, then ``moved`` emptied.

        Link 0 (the base) absorbs what reaches it: those parameters have no effect.
        """
        moved = [m for m in moved if self.has(*m)]
        if not moved:
            return
        into = []
        for target, sources in moves.items():
            if target[0] == 0:
                continue
            acc = dict(self.form(*target))
            touched = False
            for source, coefficient in sources.items():
                coefficient = clean(coefficient)
                if coefficient == 0:
                    continue
                for symbol, c in self.form(*source).items():
                    acc[symbol] = acc.get(symbol, _ZERO) + coefficient * c
                    touched = True
            if touched:
                self.forms[target] = {k: v for k, v in ((k, clean(v)) for k, v in acc.items())
                                      if v != 0}
                into.append(target)
        for m in moved:
            if m not in moves:
                self.forms.pop(m, None)
        index = len(self.steps)
        for slot in list(moved) + into:
            self.changed.setdefault(slot, []).append(index)
        self.steps.append(Step(rule, tuple(self.name(*m) for m in moved),
                               tuple(self.name(*t) for t in into)))

    def eliminate(self, rule: str, j: int, keys: Sequence[str]) -> None:
        self.regroup(rule, [(j, k) for k in keys], {})

    def move(self, rule: str, j: int, into: Mapping[str, Mapping[str, sympy.Expr]],
             moved: Sequence[str]) -> None:
        """Within link j: ``into = {target field: {source field: coefficient}}``."""
        self.regroup(rule, [(j, k) for k in moved],
                     {(j, t): {(j, f): c for f, c in row.items()} for t, row in into.items()})

    def move_body(self, rule: str, j: int, i: int, keys: Sequence[str],
                  R: sympy.Matrix, P: sympy.Matrix, *,
                  scale: Mapping[str, Mapping[str, sympy.Expr]] | None = None,
                  keep: Mapping[str, Mapping[str, sympy.Expr]] | None = None,
                  targets: Sequence[str] | None = None) -> None:
        """The slots ``keys`` of link j carried to link i by ``iλj`` (``R``, ``P``).

        ``scale`` maps a unit body to the slots that make it (Theorem 1's body is
        ``YYj diag(1, 1, 0)``: ``{"XX": {"YY": 1}, "YY": {"YY": 1}}``); ``keep`` adds to
        link j's own slots; ``targets`` restricts the slots of link i that receive.
        """
        moved = [(j, k) for k in keys if self.has(j, k)]
        if not moved:
            return
        scale = scale or {k: {k: sympy.Integer(1)} for k in keys}
        columns = body_matrix(R, P, list(scale))
        moves: dict[Slot, dict[Slot, sympy.Expr]] = {}
        for unit, makers in scale.items():
            for target, coefficient in columns[unit].items():
                if targets is not None and target not in targets:
                    continue
                row = moves.setdefault((i, target), {})
                for source, c in makers.items():
                    row[(j, source)] = row.get((j, source), _ZERO) + coefficient * c
        for field_name, own in (keep or {}).items():
            slot_row = moves.setdefault((j, field_name), {})
            for source, c in own.items():
                slot_row[(j, source)] = slot_row.get((j, source), _ZERO) + c
        self.regroup(rule, moved, moves)


def _general_rules(robot: Robot, slots: _Slots, j: int) -> None:
    """Theorems 1 and 2 and the fixed frames (guide eqs. 3.86–3.91, 4.14–4.16)."""
    frame = robot.frame(j)
    i = frame.ant
    where = f"link {j} into link {i}" if i else f"link {j}: grouped into the base"
    one = sympy.Integer(1)
    if frame.sigma == 0:
        # the body YYj diag(1, 1, 0) + MZj zj + Mj does not see the rotation about zj
        R, P = frame_rotation(frame, _ZERO), frame_position(frame)
        slots.move_body(f"revolute joint {j}, Theorem 1 (eq. 4.14): {where}", j, i,
                        ("YY", "MZ", "M"), R, P,
                        scale={"XX": {"YY": one}, "YY": {"YY": one}, "MZ": {"MZ": one},
                               "M": {"M": one}},
                        keep={"XX": {"YY": -one}})
    elif frame.sigma == 1:
        q = frame.q
        R, P = frame_rotation(frame), frame_position(frame, {q: 0})
        slots.move_body(f"prismatic joint {j}, Theorem 2 (eq. 4.16): {where}", j, i,
                        INERTIA_FIELDS, R, P)
    else:
        R, P = frame_rotation(frame), frame_position(frame)
        slots.move_body(f"fixed frame {j} (sigma = 2): {where}", j, i, INERTIAL, R, P)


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
        S = still.get(frame.ant)
        R = frame_rotation(frame, _ZERO) if frame.sigma == 0 else frame_rotation(frame)
        P = frame_position(frame)
        z = (R * _EZ).applyfunc(clean)
        here: Any = None
        if S == "all":
            here = "all" if frame.sigma == 2 else (("line", sympy.zeros(3, 1), _EZ)
                                                  if frame.sigma == 0 else None)
        elif S is not None and frame.sigma != 1:
            kind = S[0]
            if frame.sigma == 2:
                if kind == "point":
                    here = ("point", (R.T * (S[1] - P)).applyfunc(clean))
                else:
                    here = ("line", (R.T * (S[1] - P)).applyfunc(clean),
                            (R.T * S[2]).applyfunc(clean))
            elif kind == "point":
                if _on_line(S[1], P, z):
                    here = ("point", (R.T * (S[1] - P)).applyfunc(clean))
            else:
                p, v = S[1], S[2]
                if _parallel(v, z):
                    here = ("line", sympy.zeros(3, 1), _EZ) if _on_line(p, P, z) else None
                else:
                    n = v.cross(z)
                    if is_zero((P - p).dot(n)):  # the two axes meet
                        a = clean(((P - p).cross(z)).dot(n) / n.dot(n))
                        X = (p + a * v).applyfunc(clean)
                        here = ("point", (R.T * (X - P)).applyfunc(clean))
        still[j] = here
        if isinstance(here, tuple) and here[0] == "point":
            out[j] = here[1]
    return out


def _first_link_rules(robot: Robot, slots: _Slots, info: dict[int, _LinkInfo],
                      j: int, fixed: Mapping[int, sympy.Matrix]) -> None:
    """Rules 3–7 of guide §3.5.2.3 / §4.5.3 and Theorem 4 for link j."""
    frame = robot.frame(j)
    link = info[j]
    i = frame.ant
    g = sympy.Matrix(robot.G)
    if link.kind == "C0":
        slots.eliminate(f"link {j} only translates (rule 7, omega = 0)", j,
                        MOMENT_FIELDS)
        if frame.sigma == 1 and info.get(i, _LinkInfo("C0", still=True)).still \
                and is_zero(g.dot(link.R0 * _EZ)):
            slots.move(f"prismatic joint {j} on a still link, perpendicular to gravity "
                       f"(Theorem 4)", j, {"M": {"IA": sympy.Integer(1)}}, ["IA"])
        return
    if link.kind == "C1" and frame.sigma == 0:
        slots.eliminate(f"revolute link {j} parallel to r1 (rule 5)", j,
                        ("XX", "XY", "XZ", "YZ"))
        if link.on_axis and link.along and _parallel(g, link.u0):
            slots.eliminate(f"link {j} turns about the vertical axis of r1 (rule 6)", j,
                            ("MX", "MY"))
        if info.get(i) is None or info[i].kind == "C0":
            slots.move(f"revolute joint {j} on a link that does not turn (Theorem 4)", j,
                       {"ZZ": {"IA": sympy.Integer(1)}}, ["IA"])
        return
    if link.kind == "C1":  # prismatic (or fixed) between r1 and r2
        if frame.sigma != 1:
            return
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
        return
    # C2 without gravity: a link turning about a fixed point F has the energy ½ ωᵀ JF ω
    if j in fixed and frame.sigma == 0:
        slots.move_body(f"no gravity, link {j} turns about a fixed point: its first moments "
                        f"act through its inertia about that point (eq. 3.97)", j, j,
                        ("MX", "MY", "MZ", "M"), sympy.eye(3), -fixed[j],
                        targets=INERTIA_FIELDS)
    # C2: the joint just after r1, perpendicular to it (Theorem 4)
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
    angles, variables = set(), set()
    for k in sorted(needed):
        frame = robot.frame(k)
        if frame.sigma == 0:
            angles.add(frame.q)
        elif frame.sigma == 1:
            variables.add(frame.q)
        if frame.sigma != 2:
            variables.add(robot.joint(k).QP)
    for s in list(extra):
        angles.discard(s)
        variables.discard(s)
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
    by_symbol = {robot.frame(j).q: j for j in robot.passive_joints}
    angles, velocities, coefficients = {}, {}, {}
    for symbol, expr in solution.equations:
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
    loops = _Loops(angles, velocities, coefficients, _loop_links(robot), {})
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
            factor = other.pop(pivot, None)
            if factor is None:
                continue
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


def _fresh(taken: set[str], name: str) -> str:
    candidate, k = name, 1
    while candidate in taken:
        k += 1
        candidate = f"{name}_{k}"
    taken.add(candidate)
    return candidate


def _finish(robot: Robot, slots: _Slots, standard: Sequence[Parameter],
            fields: Sequence[str]) -> BaseParameters:
    entry = {p.symbol: p.value for p in standard}
    plain = all(v == k for k, v in entry.items())  # the table holds the default symbols
    taken = set(robot.symbol_names())
    parameters, relations, rules_of = [], {}, {}
    table: dict[int, dict[str, sympy.Expr]] = {}
    for j in range(1, robot.nl + 1):
        row = {}
        for key in fields:
            form = slots.form(j, key)
            own = slots.symbol.get((j, key))
            if not form:
                row[key] = _ZERO
                continue
            if plain:  # coefficients already expanded by the rules
                actual = sympy.Add(*[c * s for s, c in form.items()])
            else:
                actual = clean(sympy.Add(*[c * entry[s] for s, c in form.items()]))
            if actual == 0:
                row[key] = _ZERO
                continue
            if own is not None and form == {own: 1}:
                symbol = own
                row[key] = entry[own]
            else:
                symbol = sympy.Symbol(_fresh(taken, indexed_name(f"{key}R", j,
                                                                 wide=robot.wide)),
                                      real=True)
                relations[symbol] = actual
                row[key] = actual if actual.is_Number else symbol
            parameters.append(Parameter(j, key, symbol, actual))
            rules_of[symbol.name] = tuple(slots.steps[i].rule
                                          for i in slots.changed.get((j, key), []))
        table[j] = row
    links = tuple(dataclasses.replace(link, **table[link.j]) if link.j in table else link
                  for link in robot.links)
    with warnings.catch_warnings():
        # regrouped inertias (XXR2 = XX2 - YY2 ...) are often negative: not a mistake here
        warnings.simplefilter("ignore", RobotWarning)
        base_robot = robot.replace(links=links)
    kept = {(p.link, p.field) for p in parameters}
    present: set[sympy.Symbol] = set()
    for p in parameters:
        present |= set(slots.form(p.link, p.field))
    no_effect: list[str] = []
    grouped: list[str] = []
    for p in standard:
        if (p.link, p.field) in kept:
            continue
        (grouped if p.symbol in present else no_effect).append(p.name)
    return BaseParameters(robot=base_robot, parameters=tuple(parameters),
                          standard=tuple(standard), relations=relations,
                          no_effect=tuple(no_effect), grouped=tuple(grouped),
                          steps=tuple(slots.steps), rules_of=rules_of)


def base_parameters(robot: Robot, *, friction: bool = True, rotor: bool = True,
                    ) -> BaseParameters:
    """The base inertial parameters by the symbolic method (guide §3.5.2.3, §4.5.3).

    Parameters
    ----------
    robot : Robot
        A fixed-base robot: serial, tree or closed loop.  For general loops the guide's
        rules give most base parameters (§4.5.1): check them with
        :func:`symoro.numeric_base_parameters` (SR400 and AKR-3000: complete).
    friction, rotor : bool
        Study ``FS``, ``FV`` and ``IA`` (when False they are left as they are in the table).

    Returns
    -------
    BaseParameters
        ``robot`` is the robot of base parameters; ``relations`` the regrouping relations.

    Examples
    --------
    >>> import symoro as sm
    >>> result = sm.base_parameters(sm.robots.load("planar2r"))
    >>> [p.name for p in result.parameters]
    ['ZZR1', 'MXR1', 'MY1', 'FS1', 'FV1', 'ZZ2', 'MX2', 'MY2', 'IA2', 'FS2', 'FV2']
    >>> len(result.standard), len(result.no_effect), result.grouped     # 26 = 11 + 13 + 2
    (26, 13, ('IA1', 'M2'))
    """
    check_identifiable_robot(robot, "base_parameters")
    standard = standard_parameters(robot, friction=friction, rotor=rotor)
    slots = _Slots(robot, standard)
    info = _classify(robot)
    fixed = _fixed_points(robot)
    loops = _linear_loops(robot)
    for j in range(robot.nl, 0, -1):
        if robot.n_loops:
            _cut_joint_rules(robot, slots, j)
        if loops is not None:
            _loop_rules(robot, slots, loops, j)
        _general_rules(robot, slots, j)
        _first_link_rules(robot, slots, info, j, fixed)
    first = {j for j in range(1, robot.nl + 1) if info[j].kind != "C2"}
    if loops is not None:
        if friction:
            _loop_friction(robot, slots, loops)
        first |= loops.links
        constraints = {**loops.angles, **loops.velocities}
    else:
        constraints = {}
    _exact_analysis(robot, slots, sorted(first), constraints, rotor=rotor)
    fields = INERTIAL + (("IA",) if rotor else ()) + (("FS", "FV") if friction else ())
    return _finish(robot, slots, standard, fields)


def base_robot(robot: Robot, *, tree: bool = False) -> Robot:
    """The robot of base parameters, for the dynamic models (``sm.idm(robot, base=True)``).

    A closed loop's base parameters hold on its closed configurations only: the model of
    the equivalent tree (``tree=True``) cannot use them.

    >>> import symoro as sm
    >>> base_robot(sm.robots.load("rx90")).link(2).XX
    XXR2
    """
    if tree and robot.n_loops:
        raise ValueError(f"{robot.name}: the base parameters of a closed loop do not hold on "
                         "its equivalent tree (tree=True): use the model of the loops")
    return base_parameters(robot).robot
