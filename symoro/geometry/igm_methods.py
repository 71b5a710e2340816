"""The stages of Paul's and Pieper's methods for the inverse geometric model [pau, pie].

**Paul's method** (guide §2.3.3) is one stage: the forward equations of ``U0 = 0Tn``
(eq. 2.11), with the backward ones too when those fail and all of U0 is used; fixed frames
after the last joint (an end effector, eq. 2.7) are moved to the left-hand side.  Robots
with fewer than six joints use some columns of U0 only (guide §2.3.5).

**Pieper's method** (guide §2.3.6) is two stages: with a spherical wrist, the position of
the wrist centre (q1, q2, q3, eq. 2.12) and then the orientation (q4, q5, q6, eq. 2.13);
with three prismatic joints, the orientation and then the position.

Both stages are solved by the equation types of :mod:`symoro.geometry.igm_types`, on the
equations of :mod:`symoro.geometry.igm_equations`, with a reference configuration (random
parameters and joints, and the pose they give) to reject degenerate formulas.  A joint that
none of the used elements of U0 depends on stays free, an input (guide §2.3.4).

Examples
--------
>>> import symoro as sm
>>> from symoro.geometry.igm_methods import _chain
>>> frames, variables = _chain(sm.robots.load("planar2r"), 2)
>>> frames, [v.q for v in variables]
([1, 2], [th1, th2])
"""

from __future__ import annotations

import numpy as np
import sympy

from symoro.core.budget import Budget
from symoro.core.frames import product
from symoro.core.reference import ReferencePoint
from symoro.geometry.igm_equations import (
    POSE_NAMES,
    _Equation,
    _frame_matrix,
    _inverse,
    _paul_pool,
    _pose_matrix,
    _Registry,
    _Var,
)
from symoro.geometry.igm_types import IGMError, _Solver, _Step
from symoro.robot import Robot

__all__: list[str] = []

_COLUMNS = {"s": 0, "n": 1, "a": 2, "P": 3}


# -- the chain, its reference configuration, its wrist ----------------------------------

def _chain(robot: Robot, n: int) -> tuple[list[int], list[_Var]]:
    frames = list(robot.chain(n))
    variables = []
    for j in frames:
        frame = robot.frame(j)
        if frame.is_fixed:
            continue
        if frame.is_revolute:
            variables.append(_Var(j, frame.q, True, sympy.Symbol(f"_C{j}", real=True),
                                  sympy.Symbol(f"_S{j}", real=True)))
        else:
            variables.append(_Var(j, frame.q, False))
    return frames, variables


def _reference(robot: Robot, frames: list[int], variables: list[_Var], mats: list[sympy.Matrix],
               seed: int = 5) -> dict[sympy.Symbol, float]:
    point = ReferencePoint(seed, 0.3, 1.0)
    free: set[sympy.Symbol] = set()
    for M in mats:
        free |= M.free_symbols
    internal = {s for v in variables for s in v.symbols} | {v.q for v in variables}
    values = point.values(free - internal)
    for v in variables:
        if v.revolute:
            angle = point.angle()
            values[v.C], values[v.S], values[v.q] = np.cos(angle), np.sin(angle), angle
        else:
            values[v.q] = point.length()
    T = np.eye(4)
    for M in mats:
        T = T @ np.array(M.xreplace({s: sympy.Float(values[s]) for s in M.free_symbols}),
                         dtype=float)
    for r in range(3):
        for c in range(4):
            values[sympy.Symbol(POSE_NAMES[r][c], real=True)] = float(T[r, c])
    return values


def _spherical_wrist(robot: Robot, frames: list[int], variables: list[_Var],
                     mats: list[sympy.Matrix]) -> bool:
    if len(variables) != 6 or not all(v.revolute for v in variables[3:]):
        return False
    index = {j: k for k, j in enumerate(frames)}
    w1, w3 = index[variables[3].j], index[variables[5].j]
    between = product(mats[w1 + 1: w3 + 1])   # w1 T w3: its origin must be O_w1
    return all(sympy.expand(between[r, 3]) == 0 for r in range(3))


# -- the stages -------------------------------------------------------------------------

def _stages(method: str, robot: Robot, frames: list[int], variables: list[_Var],
            mats: list[sympy.Matrix], use: str, registry: _Registry, backward: bool,
            ) -> list[tuple[list[_Equation], list[_Var]]]:
    """The equation pools of each stage and the joints each solves for (forward
    equations only, or with the backward ones too, as SYMORO does when the first fail)."""
    U = _pose_matrix()
    movable = [not robot.frame(j).is_fixed for j in frames]
    has = {v.j for v in variables}
    joints = [frozenset({j}) if j in has else frozenset() for j in frames]
    everything = use == "snaP"
    backward = backward and everything  # fewer than six columns: forward only (§5.5.6)
    columns = [_COLUMNS[ch] for ch in use]
    if method == "paul":
        U, mats, movable, joints = _to_last_joint(U, mats, movable, joints, everything)
        return [(_paul_pool(mats, movable, joints, U, range(3), columns, backward,
                            registry), variables)]
    if not everything or len(variables) != 6:
        raise IGMError(f"{robot.name}: Pieper's method is for six joints and a full pose "
                       "(guide §2.3.6)")
    if _spherical_wrist(robot, frames, variables, mats):
        return _wrist_stages(frames, variables, mats, movable, joints, U, backward, registry)
    prismatic = [v for v in variables if not v.revolute]
    if len(prismatic) == 3:
        return _prismatic_stages(variables, mats, movable, joints, U, backward, registry)
    raise IGMError(f"{robot.name}: Pieper's method needs a spherical wrist (the axes of the "
                   "last three joints meeting at a point) or three prismatic joints "
                   "(guide §2.3.6); use method='paul' or 'numeric'")


def _to_last_joint(U: sympy.Matrix, mats: list[sympy.Matrix], movable: list[bool],
                   joints: list[frozenset[int]], everything: bool,
                   ) -> tuple[sympy.Matrix, list[sympy.Matrix], list[bool], list[frozenset[int]]]:
    """Paul's method with the fixed frames after the last joint (an end effector E) moved to
    the left: ``U0 E^-1 = 0T(last)`` (eq. 2.7), so that the equations reach the last joint's
    frame.  Only with all of U0 used; else the chain is returned as it is."""
    last = max(k for k, m in enumerate(movable) if m)
    if everything and last < len(mats) - 1:
        U = (U * _inverse(product(mats[last + 1:]))).applyfunc(sympy.expand)
        mats, movable, joints = mats[: last + 1], movable[: last + 1], joints[: last + 1]
    return U, mats, movable, joints


def _wrist_stages(frames: list[int], variables: list[_Var], mats: list[sympy.Matrix],
                  movable: list[bool], joints: list[frozenset[int]], U: sympy.Matrix,
                  backward: bool, registry: _Registry,
                  ) -> list[tuple[list[_Equation], list[_Var]]]:
    """Pieper's method with a spherical wrist (joints 4 to 6): the position of the wrist
    centre gives q1, q2, q3 (eq. 2.12), then the orientation q4, q5, q6 (eq. 2.13)."""
    index = {j: k for k, j in enumerate(frames)}
    w1, w3 = index[variables[3].j], index[variables[5].j]
    tail = product(mats[w3 + 1:])                         # w3 T n, constant
    U_w = (U * _inverse(tail)).applyfunc(sympy.expand)   # 0T(w3) wanted
    # the arm's equations: the wrist centre O_w1 = O_w3 is the position of U_w
    position = _paul_pool(mats[: w1 + 1], movable[: w1 + 1], joints[: w1 + 1], U_w,
                          range(3), [3], False, registry)
    orientation = _paul_pool(mats[: w3 + 1], movable[: w3 + 1], joints[: w3 + 1], U_w,
                             range(3), [0, 1, 2], backward, registry)
    return [(position, variables[:3]), (orientation, variables[3:])]


def _prismatic_stages(variables: list[_Var], mats: list[sympy.Matrix], movable: list[bool],
                      joints: list[frozenset[int]], U: sympy.Matrix, backward: bool,
                      registry: _Registry) -> list[tuple[list[_Equation], list[_Var]]]:
    """Pieper's method with three prismatic joints: the orientation (columns s, n, a) gives
    the three revolute joints, then the position the prismatic ones."""
    prismatic = [v for v in variables if not v.revolute]
    revolute = [v for v in variables if v.revolute]
    orientation = _paul_pool(mats, movable, joints, U, range(3), [0, 1, 2], backward,
                             registry)
    position = _paul_pool(mats, movable, joints, U, range(3), [3], backward, registry)
    return [(orientation, revolute), (position, prismatic)]


def _solve_paul(robot: Robot, method: str, frames: list[int], variables: list[_Var],
                use: str, budget: Budget) -> tuple[_Solver, _Registry]:
    """Solve the stages of Paul's (or Pieper's) method, forwards then, if that fails with
    all of U0 used, backwards."""
    what = f"{robot.name}: the inverse geometric model"
    mats = [_frame_matrix(robot, j, next((v for v in variables if v.j == j), None), budget)
            for j in frames]
    reference = _reference(robot, frames, variables, mats)
    for backward in (False, True):
        budget.check_time(what)
        registry = _Registry()
        stages = _stages(method, robot, frames, variables, mats, use, registry, backward)
        solver = _Solver(variables, dict(reference))
        for P, definition in registry.definition.items():
            solver.reference[P] = solver.number(definition)
        # a joint no used element of U0 depends on stays free: an input (guide §2.3.4)
        present: set[sympy.Symbol] = set()
        for pool, _ in stages:
            for eq in pool:
                present |= eq.symbols("full")
        for var in variables:
            if not var.symbols & present:
                solver.steps.append(_Step(var, "free", (), "free (no equation)", ""))
                solver.known.add(var.j)
        try:
            for pool, targets in stages:
                solver.solve(pool, targets, budget, what)
            return solver, registry
        except IGMError:
            if backward or use != "snaP":
                raise
    raise AssertionError("unreachable: the backward pass returns or raises")
