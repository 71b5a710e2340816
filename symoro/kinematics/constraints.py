"""Kinematic constraint equations of closed loops [ckel] (guide §2.6–2.7, §4.3.3, §4.3.5).

Each loop is cut at joint k, frame k+B being fixed on the other link and aligned with
frame k (guide §1.5).  Going from the root of the loop (the common ancestor of k and k+B)
down both branches, the velocity of frame k must equal that of frame k+B (eq. 2.33)::

    kJk q̇1 - k+BJk+B q̇2 = 0                                   (eq. 2.35)

where q̇1, q̇2 are the velocities of the joints of each branch (the joints below the root:
the motion of the root itself is common to both sides and cancels).  Rows that are zero
whatever the configuration (e.g. three rows of a planar loop) are dropped and, if the loops
give more rows than unknowns, independent rows are kept.  Gathering every loop gives
eq. 2.36, ``Wa q̇a + Wp q̇p + Wc q̇c = 0``, and with q̇d = (q̇p, q̇c) the dependent (passive
and cut) joint velocities::

    q̇d = W q̇a,   W = -[Wp Wc]^-1 Wa                                 (eq. 2.38–2.39)

The accelerations follow from eq. 2.40: with the same matrix,
``[Wp Wc] q̈d = -Wa q̈a - (kJ̇k q̇1 - k+BJ̇k+B q̇2)``, the velocity-product terms coming from
the acceleration recursion with q̈ = 0 relative to the root (guide §2.7).

The inverse of ``[Wp Wc]`` is never formed: a Gauss–Jordan elimination in customised form
(every new element named) gives W; its pivots are exact numbers when the loop offers them
(planar loops: the ω rows) and otherwise the largest elements at a reference configuration.

API for the closed-loop dynamic model (guide §4.3.4, Γa = Gᵀ Γ with G = ∂q̇/∂q̇a):

- :func:`kinematic_constraints` — the Model; ``result`` is W (rows:
  ``robot.passive_joints``, the passive and cut joints, columns: ``robot.active_joints``),
  outputs ``W_p_a`` (= ∂q̇p/∂q̇a), and also
  ``QPp`` and ``QDPp`` of every dependent joint p as functions of the active ``QPa, QDPa``;
- :func:`g_matrix` — the symbolic NJ × N matrix G (identity rows for active joints, W rows
  for dependent ones, zero rows for fixed frames);
- :func:`g_numeric` — G as a NumPy array for given joint positions and parameters.

Examples
--------
>>> import symoro as sm
>>> robot = sm.robots.load("sr400")
>>> ckel = sm.kinematic_constraints(robot)
>>> ckel.result.shape, robot.passive_joints, robot.active_joints
((3, 6), (3, 8, 9), (1, 2, 4, 5, 6, 7))
>>> ckel.result[:, 0].T            # joint 1 is not in the loop
Matrix([[0, 0, 0]])
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping, Sequence

import numpy as np
import sympy

from symoro.core.equations import EquationSystem, new_system
from symoro.core.model import Model
from symoro.core.reference import ReferencePoint
from symoro.geometry.loops import LoopError, solve_loops
from symoro.kinematics.jacobian import jacobian_columns
from symoro.kinematics.recursion import LinkRecursion, Names
from symoro.robot import Robot
from symoro.runtime.result import ResultFunction

__all__ = ["kinematic_constraints", "velocity_constraints", "g_matrix",
           "g_numeric", "loop_branches"]


def loop_branches(robot: Robot, k: int, kb: int) -> tuple[int, tuple[int, ...], tuple[int, ...]]:
    """``(root, frames root→k, frames root→k+B)`` of the loop cut at joint k."""
    root = robot.common_ancestor(k, kb)
    return root, robot.chain(k, root), robot.chain(kb, root)


def _loop_joints(robot: Robot) -> list[int]:
    joints: set[int] = set()
    for k, kb in robot.loops:
        _, a, b = loop_branches(robot, k, kb)
        joints |= {f for f in a + b if not robot.frame(f).is_fixed}
    return sorted(joints)


def _check(robot: Robot) -> None:
    if not robot.loops:
        raise ValueError(f"{robot.name}: no closed loop, so no loop constraint equations")
    in_loops = set(_loop_joints(robot))
    free = [p for p in robot.passive_joints if p not in in_loops]
    if free:
        raise ValueError(f"{robot.name}: passive joint(s) {', '.join(map(str, free))} belong "
                         "to no loop: their velocities are not determined by the constraints")


def _loop_rows(robot: Robot, es: EquationSystem) -> tuple[list[list[sympy.Expr]], list[int]]:
    """The non-trivial rows of eq. 2.35 for every loop, 6 per loop at most (NJ columns),
    and the index of each in the full list of six rows per loop."""
    rows, kept = [], []
    for n, (k, kb) in enumerate(robot.loops):
        _, a, b = loop_branches(robot, k, kb)
        Jk = jacobian_columns(robot, es, k, k, k, joints=a)
        Jkb = jacobian_columns(robot, es, kb, kb, kb, joints=b)
        D = Jk - Jkb
        for r in range(6):
            if any(x != 0 for x in D[r, :]):
                rows.append(list(D[r, :]))
                kept.append(6 * n + r)
    return rows, kept


# -- a reference configuration for pivoting ----------------------------------------------

def _reference(robot: Robot, symbols: set[sympy.Symbol],
               seed: int = 7) -> dict[sympy.Symbol, float]:
    """Values for ``symbols``: a closed configuration of the loops when one is found.

    Parameters get values in [0.4, 1.2]; joints random angles; then the passive joints are
    solved numerically (:func:`symoro.geometry.loops.solve_loops`) when the loops close.
    """
    point = ReferencePoint(seed, 0.4, 1.2)
    joint_symbols = [q for q in robot.joint_variables if q is not None]
    parameters = point.values(s for s in symbols if s not in joint_symbols)
    for _ in range(5):
        values = dict(parameters)
        values.update(point.angles(joint_symbols))
        given = {s.name: v for s, v in values.items()}
        passive = {robot.variable(p).name for p in robot.passive_joints}
        try:
            solved = solve_loops(robot, {n: v for n, v in given.items() if n not in passive},
                                 start={n: given[n] for n in passive})
        except (LoopError, KeyError, ValueError):
            continue
        given.update(solved)
        return {s: given[s.name] for s in values}
    return values  # the loops did not close: a generic configuration is still a fair guess


def _number(expr: sympy.Expr, reference: Mapping[sympy.Symbol, float]) -> float:
    value = expr.xreplace({s: sympy.Float(reference[s]) for s in expr.free_symbols
                           if s in reference})
    try:
        return float(value)
    except TypeError:
        return float("nan")


# -- customised Gauss–Jordan elimination -------------------------------------------------

@dataclass
class _Elimination:
    """``M X = B`` solved by Gauss–Jordan; the steps are kept to solve for other B."""

    es: EquationSystem
    pivots: list[tuple[int, int, sympy.Expr]]      # (row, unknown, pivot value)
    steps: list[tuple[int, int, sympy.Expr]]       # row r2 -= factor * row r

    def solve(self, B: sympy.Matrix, name: str) -> sympy.Matrix:
        """X for a right-hand side B (rows of M), unknowns in the order of M's columns."""
        es = self.es
        B = B.copy()
        for r2, r, factor in self.steps:
            B[r2, :] = sympy.Matrix([[es.assign(f"{name}{r2 + 1}_{c + 1}",
                                                B[r2, c] - factor * B[r, c])
                                      for c in range(B.cols)]])
        X = sympy.zeros(len(self.pivots), B.cols)
        for r, unknown, pivot in self.pivots:
            for c in range(B.cols):
                X[unknown, c] = B[r, c] / pivot
        return X


def _sync(es: EquationSystem, reference: dict[sympy.Symbol, float]) -> None:
    """Numeric values, at the reference configuration, of the variables named so far."""
    for symbol, rhs in es.equations:
        if symbol not in reference:
            reference[symbol] = _number(rhs, reference)


def _pivot(M: sympy.Matrix, free_rows: set[int], free_cols: set[int],
           reference: dict[sympy.Symbol, float]) -> tuple[int, int] | None:
    """The next pivot (row, column) among the free ones, or None if every entry vanishes at
    the reference point: exact numbers first (no division to fear); then, among the entries
    large in their row, the least fill-in (Markowitz); then the largest."""
    best, score = None, None
    in_row = {r: sum(M[r, c] != 0 for c in free_cols) for r in free_rows}
    in_col = {c: sum(M[r, c] != 0 for r in free_rows) for c in free_cols}
    for r in sorted(free_rows):
        size = max((abs(_number(M[r, c], reference)) for c in free_cols), default=0.0)
        for c in sorted(free_cols):
            entry = M[r, c]
            if entry == 0:
                continue
            value = abs(_number(entry, reference))
            if not value > 1e-9 * max(size, 1e-300) or not np.isfinite(value):
                continue
            relative = value / size if size else 0.0
            candidate = (entry.is_Number, relative >= 0.25,
                         -(in_row[r] - 1) * (in_col[c] - 1), relative)
            if score is None or candidate > score:
                best, score = (r, c), candidate
    return best


def _eliminate(es: EquationSystem, M: sympy.Matrix,
               reference: dict[sympy.Symbol, float]) -> _Elimination:
    M = M.copy()
    rows, cols = M.shape
    free_rows, free_cols = set(range(rows)), set(range(cols))
    pivots: list[tuple[int, int, sympy.Expr]] = []
    steps: list[tuple[int, int, sympy.Expr]] = []
    while free_cols:
        _sync(es, reference)
        best = _pivot(M, free_rows, free_cols, reference)
        if best is None:
            raise ValueError("the loop constraint equations are singular at every "
                             "configuration tried: the loops do not determine the passive "
                             "joints (check the μ of the joints)")
        r, c = best
        pivot = M[r, c]
        free_rows.discard(r)
        free_cols.discard(c)
        pivots.append((r, c, pivot))
        for r2 in range(rows):
            if r2 == r or M[r2, c] == 0:
                continue
            factor = es.assign(f"FK{r2 + 1}_{r + 1}", M[r2, c] / pivot)
            steps.append((r2, r, factor))
            for c2 in sorted(free_cols):
                M[r2, c2] = es.assign(f"MK{r2 + 1}_{c2 + 1}", M[r2, c2] - factor * M[r, c2])
            M[r2, c] = 0
    return _Elimination(es, pivots, steps)


def _independent_rows(rows: list[list[sympy.Expr]], columns: list[int], needed: int,
                      reference: Mapping[sympy.Symbol, float]) -> list[int]:
    """Greedy choice of ``needed`` rows independent in the unknown columns."""
    chosen: list[int] = []
    basis = np.zeros((0, len(columns)))
    for r, row in enumerate(rows):
        vector = np.array([_number(row[c - 1], reference) for c in columns])
        trial = np.vstack([basis, vector])
        if np.linalg.matrix_rank(trial, tol=1e-8) > len(chosen):
            chosen.append(r)
            basis = trial
        if len(chosen) == needed:
            return chosen
    raise ValueError(f"the loop constraints give {len(chosen)} independent equation(s) for "
                     f"{needed} passive and cut joint velocities: they do not determine them "
                     "(check the μ of the joints and the loop description)")


def _qp_name(robot: Robot, j: int, field: str) -> str:
    value = getattr(robot.joint(j), field)
    return value.name if isinstance(value, sympy.Symbol) else f"{field}{j}"


def _build(robot: Robot, accelerations: bool) -> tuple[EquationSystem, sympy.Matrix]:
    _check(robot)
    dependent = list(robot.passive_joints)
    es = new_system(robot, outputs=[_qp_name(robot, p, field) for p in dependent
                                    for field in ("QP", "QDP")])
    rows, kept = _loop_rows(robot, es)
    active = list(robot.active_joints)
    reference = _reference_point(robot, es, rows)
    chosen = _independent_rows(rows, dependent, len(dependent), reference)
    M = sympy.Matrix([[rows[r][p - 1] for p in dependent] for r in chosen])
    Wa = sympy.Matrix([[rows[r][a - 1] for a in active] for r in chosen])
    elimination = _eliminate(es, M, reference)
    X = elimination.solve(-Wa, "BK")
    W = sympy.Matrix(len(dependent), len(active), [
        es.output(f"W_{p}_{a}", X[r, c]) for r, p in enumerate(dependent)
        for c, a in enumerate(active)])
    qp = _joint_outputs(es, robot, W, "QP")
    if accelerations:
        b = sympy.Matrix([-e for e in _acceleration_terms(es, robot, qp,
                                                          [kept[r] for r in chosen])])
        _joint_outputs(es, robot, W, "QDP", elimination.solve(b, "BPK"))
    return es, W


def _joint_outputs(es: EquationSystem, robot: Robot, W: sympy.Matrix, field: str,
                   bias: sympy.Matrix | None = None) -> dict[int, sympy.Expr]:
    """``QPp = Σ Wpa QPa`` (or ``QDPp = Σ Wpa QDPa + bias``) of each passive joint p."""
    active = list(robot.active_joints)
    given = [getattr(robot.joint(a), field) for a in active]
    out = {}
    for r, p in enumerate(robot.passive_joints):
        value = sum((W[r, c] * given[c] for c in range(len(active))), sympy.Integer(0))
        out[p] = es.output(_qp_name(robot, p, field),
                           value + bias[r, 0] if bias is not None else value)
    return out


def _reference_point(robot: Robot, es: EquationSystem,
                     rows: Sequence[Sequence[sympy.Expr]]) -> dict[sympy.Symbol, float]:
    """The reference configuration of the pivots: values of the robot's symbols the rows
    depend on (through the intermediate variables of ``es``), and of those variables."""
    symbols: set[sympy.Symbol] = set()
    for row in rows:
        for x in row:
            symbols |= x.free_symbols
    definitions = dict(es.equations)

    def expand(expr: sympy.Expr) -> sympy.Expr:  # back to the robot's own symbols
        while True:
            inner = expr.free_symbols & definitions.keys()
            if not inner:
                return expr
            expr = expr.xreplace({s: definitions[s] for s in inner})

    reference_symbols: set[sympy.Symbol] = set()
    for s in symbols:
        reference_symbols |= expand(s).free_symbols
    reference = dict(_reference(robot, reference_symbols))
    _sync(es, reference)  # values of the intermediate variables too
    return reference


def _acceleration_terms(es: EquationSystem, robot: Robot, qp: dict[int, sympy.Expr],
                        rows: Sequence[int]) -> list[sympy.Expr]:
    """Ψ of the acceleration constraints: each loop's closure difference of (V̇, ω̇) at zero
    joint accelerations, the velocities known, on the rows kept for the velocities."""
    psi = []
    for k, kb in robot.loops:
        root, a, b = loop_branches(robot, k, kb)
        frames = list(a) + [f for f in b if f not in a]
        state = LinkRecursion(es, robot, links=frames, root=root, qp=qp,
                              qdp={f: sympy.Integer(0) for f in frames},
                              names=Names.suffixed("R")).run()
        diff = (sympy.Matrix.vstack(state[k].vp, state[k].wp)
                - sympy.Matrix.vstack(state[kb].vp, state[kb].wp))
        psi.append(diff)
    # the same rows as the velocity constraints (trivial rows are zero here too)
    full: list[sympy.Expr] = []
    for diff in psi:
        full.extend(diff[r] for r in range(6))
    return [full[r] for r in rows]


def kinematic_constraints(robot: Robot) -> Model:
    """Passive and cut joint velocities and accelerations from the active ones [ckel].

    Returns
    -------
    Model
        ``result`` is W, ``len(robot.passive_joints)`` × ``len(robot.active_joints)``:
        ``q̇d = W q̇a`` (guide eq. 2.38).  Outputs: ``W_p_a`` (the elements of W, named by
        joint numbers), then ``QPp = Σa W_p_a QPa`` and ``QDPp = Σa W_p_a QDPa + …``
        (eq. 2.40) for each dependent joint p.  Inputs: the joint positions of the loops
        (a closed configuration), the active ``QPa, QDPa`` and the geometric parameters.

    Raises
    ------
    ValueError
        If the robot has no loop, or the loops do not determine the passive joints.

    Examples
    --------
    >>> import symoro as sm
    >>> robot = sm.robots.load("sr400")
    >>> robot.passive_joints, robot.active_joints
    ((3, 8, 9), (1, 2, 4, 5, 6, 7))
    >>> model = sm.kinematic_constraints(robot)
    >>> model.result.shape, model.outputs[:2]       # W: three passive joints by six active ones
    ((3, 6), (W_3_2, W_3_7))
    """
    es, W = _build(robot, accelerations=True)
    return es.model("ckel", W, robot=robot,
                    title=f"Kinematic constraint equations of the loops of {robot.name}"
                    ).pruned()


def velocity_constraints(robot: Robot) -> Model:
    """The velocity constraint equations themselves, eq. 2.36: ``C q̇ = 0`` (rows: the
    non-trivial rows of eq. 2.35 of every loop, columns: joints 1..NJ); outputs ``CK{r}_{c}``."""
    _check(robot)
    es = new_system(robot)
    rows, _ = _loop_rows(robot, es)
    C = sympy.Matrix(len(rows), robot.nj, [es.output(f"CK{r + 1}_{c + 1}", x)
                                          for r, row in enumerate(rows)
                                          for c, x in enumerate(row)])
    return es.model("ckel_rows", C, robot=robot,
                    title=f"Velocity constraint equations of the loops of {robot.name}").pruned()


def g_matrix(robot: Robot, model: Model | None = None) -> sympy.Matrix:
    """G = ∂q̇/∂q̇a (NJ × N, guide eq. 4.40): rows of joints 1..NJ, columns the active joints.

    Active rows are rows of the identity, dependent rows the symbols ``W_p_a`` of
    :func:`kinematic_constraints` (pass ``model`` to reuse one), fixed frames zero rows.
    """
    model = model or kinematic_constraints(robot)
    active = list(robot.active_joints)
    dependent = list(robot.passive_joints)
    G = sympy.zeros(robot.nj, len(active))
    for c, a in enumerate(active):
        G[a - 1, c] = 1
    for r, p in enumerate(dependent):
        G[p - 1, :] = model.result[r, :]
    return G


def g_numeric(robot: Robot, values: Mapping[str, float], model: Model | None = None,
              ) -> np.ndarray:
    """G for numeric joint positions (a closed configuration) and parameters, NJ × N."""
    model = model or kinematic_constraints(robot)
    # W does not depend on the joint velocities and accelerations the model also takes
    rates = {s.name: 0.0 for s in model.inputs if s.name.startswith(("QP", "QDP"))}
    W = ResultFunction(model, {**rates, **values}, variables=(),
                       where=f"{robot.name}: g_numeric")({})
    G = np.zeros((robot.nj, len(robot.active_joints)))
    for c, a in enumerate(robot.active_joints):
        G[a - 1, c] = 1.0
    for r, p in enumerate(robot.passive_joints):
        G[p - 1, :] = W[r, :]
    return G
