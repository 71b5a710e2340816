"""Geometric constraint equations of closed loops and their solution [cgel] (guide §1.5, §2.2.2).

A loop is cut at joint k; frame k+B is fixed on the other link and aligned with frame k, so
going round the loop gives the identity (guide eq. 1.7)::

    k+BTj ... iTk = I4          i.e.   k+BTk(q) = I4

(:func:`loop_constraints`).  These equations fix the passive and cut joint variables as
functions of the active ones:

- :class:`LoopResidual` evaluates them in numbers (compiled once), :func:`solve_loops` solves
  them numerically (damped Gauss–Newton from a start point) for
  any loop;
- :func:`loop_solution` gives them in closed form for planar loops (all joint axes
  parallel) with three unknown revolute joints — a parallelogram (SR400) gives linear
  relations, any other planar loop the two assembly modes of a triangle (AKR-3000).
"""

from __future__ import annotations

import dataclasses
from typing import Any, Iterable, Mapping, Sequence

import numpy as np
import sympy

from symoro.core.equations import EquationSystem, new_system
from symoro.core.frames import path_steps
from symoro.core.model import Model
from symoro.geometry.transforms import compose, transform_outputs
from symoro.robot import Robot
from symoro.runtime.result import ResultFunction
from symoro.runtime.solve import levenberg_marquardt
from symoro.runtime.values import MissingValueError

__all__ = ["loop_constraints", "loop_solution", "solve_loops", "LoopError",
           "LoopResidual", "unknown_names", "planar_loop"]


class LoopError(ValueError):
    """The loops could not be closed (no solution found, or none in closed form).

    Examples
    --------
    >>> issubclass(LoopError, ValueError)  # a bad input, caught as one
    True
    """


def _check_loops(robot: Robot) -> None:
    if not robot.loops:
        raise ValueError(f"{robot.name}: no closed loop, so no loop constraint equations")


def loop_constraints(robot: Robot) -> Model:
    """The geometric constraint equations of every loop, ``k+BTk = I4`` [cgel] (eq. 1.7).

    Returns
    -------
    Model
        ``result`` stacks, for each loop (k, k+B) of ``robot.loops``, the 4 × 4 matrix
        ``k+BTk`` computed along the tree (fast form, intermediate variables named); the
        constraint equations are ``result == I4`` block by block (guide eq. 1.8: at most six
        independent equations for a spatial loop, three for a planar one).

    Examples
    --------
    >>> import symoro as sm
    >>> cgel = sm.loop_constraints(sm.robots.load("sr400"))
    >>> cgel.result.shape
    (4, 4)
    """
    _check_loops(robot)
    es = new_system(robot)
    blocks = []
    for k, kb in robot.loops:
        T = compose(robot, es, kb, k, customise=True)
        blocks.append(transform_outputs(es, f"T{kb}_{k}_", T))
    return es.model("cgel", sympy.Matrix.vstack(*blocks), robot=robot,
                    title=f"Geometric constraint equations of the loops of {robot.name}: "
                          "k+BTk = I4").pruned()




def unknown_names(robot: Robot) -> tuple[str, ...]:
    """The variables the loop equations solve for: passive and cut joints, in joint order."""
    return tuple(q.name for j in robot.passive_joints if (q := robot.frame(j).q) is not None)


class LoopResidual:
    """``k+BTk - I4`` of every loop, rows 1 to 3 flattened: 12 numbers per loop (eq. 1.7).

    Parameters
    ----------
    robot : Robot
    constants : mapping, optional
        Values bound once (parameters, and the joint values that stay fixed).
    variables : iterable of str, optional
        The names given at each call (see :class:`~symoro.runtime.result.ResultFunction`).
    model : Model, optional
        ``loop_constraints(robot)``, when already built.

    Calling it with joint values (arrays broadcast) gives an array of shape
    ``broadcast + (12 · number of loops,)``, zero where every loop is closed.
    """

    def __init__(self, robot: Robot, constants: Mapping[Any, Any] | None = None, *,
                 variables: Iterable[str] | None = None, model: Model | None = None) -> None:
        self.model = model or loop_constraints(robot)
        self.loops = len(robot.loops)
        self.function = ResultFunction(self.model, constants, variables=variables,
                                       where=f"{robot.name}: loop equations")

    @property
    def variables(self) -> tuple[str, ...]:
        return self.function.variables

    def __call__(self, values: Mapping[str, Any]) -> np.ndarray:
        T = self.function(values)
        shape = T.shape[:-2]
        blocks = T.reshape(shape + (self.loops, 4, 4))[..., :3, :] - np.eye(4)[:3]
        return blocks.reshape(shape + (12 * self.loops,))

    def error(self, values: Mapping[str, Any]) -> float:
        """The largest entry of ``|k+BTk - I4|`` over the loops (nan if not finite)."""
        return float(np.max(np.abs(self(values))))


def solve_loops(robot: Robot, active_values: Mapping[str, float],
                start: Mapping[str, float] | None = None, *, tol: float = 1e-12,
                max_iterations: int = 100, model: Model | None = None) -> dict[str, float]:
    """The passive and cut joint variables closing every loop, numerically.

    Damped Gauss–Newton (Levenberg–Marquardt) on the twelve equations ``k+BTk - I4 = 0``
    of each loop, with a finite-difference Jacobian; it converges to the assembly mode
    nearest to ``start`` (default: every unknown at zero).  This is the Newton stage of
    :class:`symoro.numeric.loops.LoopSolver`, which also tries the closed form and falls
    back on the nearest least-squares configuration for the viewer.

    Parameters
    ----------
    robot : Robot
    active_values : mapping
        Name -> value of the active joint variables and of every symbolic parameter the
        loops involve.
    start : mapping, optional
        Initial values of the unknown joint variables, by name.
    model : Model, optional
        ``loop_constraints(robot)``, when already built (it is compiled once).

    Returns
    -------
    dict
        Name -> value of each passive and cut joint variable (angles not wrapped).

    Raises
    ------
    LoopError
        When the equations are not satisfied to ``tol`` after ``max_iterations``.
    KeyError
        Naming the inputs of the loop equations without a value.

    Examples
    --------
    >>> import symoro as sm
    >>> robot = sm.robots.load("sr400").subs(sm.robots.values("sr400"))
    >>> solved = solve_loops(robot, {"th2": 0.3, "th7": 1.2},
    ...                      start={"th3": 2.0, "th8": -1.0, "th9": 4.0})
    >>> round(solved["th8"], 9), round(solved["th3"] - (1.2 - 0.3 + 3.14159265358979/2), 9)
    (-0.9, 0.0)
    """
    _check_loops(robot)
    model = model or loop_constraints(robot)
    names = unknown_names(robot)
    start = dict(start or {})
    values = {s.name: float(active_values[s.name]) for s in model.inputs
              if s.name not in names and s.name in active_values}
    missing = [s.name for s in model.inputs if s.name not in names and s.name not in values]
    if missing:
        raise MissingValueError(f"{robot.name}: solve_loops needs value(s) for "
                                f"{', '.join(missing)}")
    equations = LoopResidual(robot, values, variables=names, model=model)
    x, norm, outcome = levenberg_marquardt(
        lambda x: equations(dict(zip(names, (float(v) for v in x), strict=True))),
        [float(start.get(name, 0.0)) for name in names], tol=tol,
        max_iterations=max_iterations)
    if outcome == "stuck":
        raise LoopError(f"{robot.name}: the loops do not close from this start "
                        f"(residual {norm:.3g})")
    if outcome != "closed":
        raise LoopError(f"{robot.name}: the loops did not close in {max_iterations} "
                        f"iterations (residual {norm:.3g})")
    return {name: float(v) for name, v in zip(names, x, strict=True)}


# -- closed form for planar loops ---------------------------------------------------------

def _cycle_ops(robot: Robot, k: int, kb: int) -> list[tuple[str, sympy.Expr]]:
    """The elementary transforms whose product is ``k+BTk`` (= I4 when the loop is closed)."""
    return [op for _, ops in path_steps(robot, kb, k) for op in ops]


@dataclasses.dataclass(frozen=True)
class PlanarLoop:
    """A planar loop as a closed polygon in the plane of its joint axes.

    Going round the loop from frame k+B, every translation in the plane is a side
    ``length · (cos angle, sin angle)``; the angles are sums of joint angles and constants.
    The loop closes when ``Σ sides = 0`` and ``total`` (the rotation about the common axis
    accumulated round the loop) is ``0 mod 2π``.
    """

    sides: tuple[tuple[sympy.Expr, sympy.Expr], ...]
    total: sympy.Expr


@dataclasses.dataclass
class _PlaneWalk:
    """The state of :func:`planar_loop` going round the loop, one elementary transform at
    a time: the current frame is ``Rz(phi)·Rx(quarter·π/2)`` in the loop's frame, ``height``
    the distance travelled along the loop's axis, ``sides`` the translations in the plane."""

    phi: sympy.Expr = sympy.Integer(0)
    quarter: int = 0
    height: sympy.Expr = sympy.Integer(0)
    sides: list[tuple[sympy.Expr, sympy.Expr]] = dataclasses.field(default_factory=list)

    def step(self, kind: str, value: sympy.Expr) -> bool:
        """Take one transform (``Rz``, ``Rx``, ``Tx`` or ``Tz``); False if it leaves the plane."""
        if kind == "Rz":
            if self.quarter in (0, 2):
                self.phi += value if self.quarter == 0 else -value
            elif value != 0:
                return False
        elif kind == "Rx":
            turns = _whole(value / (sympy.pi / 2))
            if turns is None:
                return False
            self.quarter = (self.quarter + turns) % 4
        elif kind == "Tx":
            self.sides.append((value, self.phi))
        else:  # Tz: out of the plane when z is the loop's axis, else in it
            if self.quarter == 0:
                self.height += value
            elif self.quarter == 2:
                self.height -= value
            else:
                self.sides.append((value, self.phi - sympy.pi / 2 if self.quarter == 1
                                   else self.phi + sympy.pi / 2))
        return True


def planar_loop(robot: Robot, k: int, kb: int) -> PlanarLoop | None:
    """The polygon of the loop cut at joint k, or None if the loop is not planar.

    Planar: every revolute joint axis parallel to ``z_k``, every prismatic axis in the
    plane; the elementary rotations about x are multiples of π/2 (guide §2.6 remark 3).
    """
    walk = _PlaneWalk()
    for kind, value in _cycle_ops(robot, k, kb):
        if not walk.step(kind, value):
            return None
    if walk.quarter != 0 or sympy.expand(walk.height) != 0:
        return None
    return PlanarLoop(tuple((sympy.expand(d), sympy.expand(a)) for d, a in walk.sides if d != 0),
                      sympy.expand(walk.phi))


#: Angles given as decimals (``1.57079632679``) count as multiples of π/2 within this.
ANGLE_TOLERANCE = 1e-9


def _whole(turns: sympy.Expr) -> int | None:
    """``turns`` as an integer when it is one, exactly or as a number within the tolerance."""
    turns = sympy.expand(turns)
    if turns.is_Integer:
        return int(turns)
    if not turns.free_symbols:  # a constant such as 3.14159265359/pi
        nearest = round(float(turns))
        if abs(float(turns) - nearest) <= ANGLE_TOLERANCE:
            return nearest
    return None


def _parallel(a: sympy.Expr, b: sympy.Expr) -> int | None:
    """0 if angles a and b are equal mod 2π, 1 if opposite, None if not structurally so."""
    turns = _whole((a - b) / sympy.pi)
    return None if turns is None else turns % 2


def _merge(sides: Sequence[tuple[sympy.Expr, sympy.Expr]]) -> list[tuple[sympy.Expr, sympy.Expr]]:
    """Consecutive sides along the same line summed (cyclically), zero sides dropped."""
    merged: list[tuple[sympy.Expr, sympy.Expr]] = []
    for d, a in sides:
        if merged:
            flip = _parallel(merged[-1][1], a)
            if flip is not None:
                d0, a0 = merged.pop()
                total = sympy.expand(d0 + (-d if flip else d))
                if total != 0:
                    merged.append((total, a0))
                continue
        merged.append((d, a))
    while len(merged) > 1:
        flip = _parallel(merged[-1][1], merged[0][1])
        if flip is None:
            break
        d_last, _ = merged.pop()
        d0, a0 = merged[0]
        total = sympy.expand(d0 + (-d_last if flip else d_last))
        merged[0] = (total, a0)
        if total == 0:
            merged.pop(0)
    return merged


def _parallelogram(loop: PlanarLoop, sides: list[tuple[sympy.Expr, sympy.Expr]],
                   unknowns: list[sympy.Symbol]) -> dict[sympy.Symbol, sympy.Expr] | None:
    """Linear solution when the polygon is a parallelogram (guide §2.2.2 remark)."""
    if len(sides) != 4:
        return None
    equations = [loop.total]
    for m in (0, 1):
        (d1, a1), (d3, a3) = sides[m], sides[m + 2]
        if sympy.expand(d1 ** 2 - d3 ** 2) != 0:
            return None
        # opposite sides are opposite vectors: same length -> directions differ by π
        offset = sympy.pi if sympy.expand(d1 - d3) == 0 else sympy.Integer(0)
        equations.append(a3 - a1 - offset)
    solution = sympy.linsolve(equations, unknowns)
    if not isinstance(solution, sympy.FiniteSet) or len(solution) != 1:
        return None
    values = next(iter(solution))
    if any(v.free_symbols & set(unknowns) for v in values):
        return None
    return {q: _wrap_constant(v) for q, v in zip(unknowns, values, strict=True)}


def _wrap_constant(expr: sympy.Expr) -> sympy.Expr:
    """The constant multiple of π of a linear expression brought into (-π, π]."""
    constant = sum((t for t in sympy.Add.make_args(expr) if not t.free_symbols),
                   sympy.Integer(0))
    turns = constant / sympy.pi
    if not turns.is_Rational:
        return expr
    wrapped = turns - 2 * sympy.ceiling((turns - 1) / 2)  # into (-1, 1]
    return expr - constant + wrapped * sympy.pi


def _triangle(es: EquationSystem, loop: PlanarLoop, sides: list[tuple[sympy.Expr, sympy.Expr]],
              unknowns: list[sympy.Symbol], branch: int, tag: str,
              ) -> dict[sympy.Symbol, sympy.Expr]:
    """The general planar solution: ``e(x)V1 + e(y)V2 + V0 = 0`` (a triangle, 2 modes).

    x and y are the rotations after the first and the second unknown joint; the squared
    norm of ``e(y)V2`` gives ``X sin x + Y cos x = Z`` (Paul's type 2, guide table 2.1).
    """
    groups, (qa, sa), (qb, sb) = _triangle_groups(sides, unknowns)
    (qc,) = set(unknowns) - {qa, qb}
    sc = sympy.diff(loop.total, qc)
    x_part, y_part = sa * qa, sa * qa + sb * qb
    full = frozenset(unknowns)
    V1 = _side_sum(es, sides, groups[frozenset({qa})], x_part)
    V2 = _side_sum(es, sides, groups[frozenset({qa, qb})], y_part)
    V0 = _side_sum(es, sides, groups.get(frozenset(), []), sympy.Integer(0))
    V0 += _side_sum(es, sides, groups.get(full, []), loop.total)
    if any(len(key) not in (0, 1, 2, 3) for key in groups) or not V1.norm() or not V2.norm():
        raise LoopError("degenerate planar loop")
    x, y = _triangle_angles(es, V1, V2, V0, branch, tag)
    rest = sympy.expand(loop.total - sa * qa - sb * qb - sc * qc)  # the known part
    return {qa: sa * x, qb: sb * (y - x), qc: sc * (-rest - y)}


def _triangle_groups(sides: list[tuple[sympy.Expr, sympy.Expr]], unknowns: list[sympy.Symbol],
                     ) -> tuple[dict[frozenset, list[int]], tuple[sympy.Symbol, sympy.Expr],
                                tuple[sympy.Symbol, sympy.Expr]]:
    """The sides grouped by the unknown joints their angles depend on, and the first two
    unknowns with their signs: ``qa`` alone turns the sides of V1, ``qa`` and ``qb`` those
    of V2 (the third unknown turns the rest, V0, with the whole loop)."""
    coefficient = {q: [sympy.diff(a, q) for _, a in sides] for q in unknowns}
    groups: dict[frozenset, list[int]] = {}
    for n in range(len(sides)):
        key = frozenset(q for q in unknowns if coefficient[q][n] != 0)
        groups.setdefault(key, []).append(n)
    singles = [key for key in groups if len(key) == 1]
    doubles = [key for key in groups if len(key) == 2]
    if len(singles) != 1 or len(doubles) != 1 or not singles[0] < doubles[0]:
        raise LoopError("the loop's unknown joints do not split it into a triangle")
    (qa,) = singles[0]
    (qb,) = doubles[0] - singles[0]
    sa = coefficient[qa][groups[singles[0]][0]]
    sb = coefficient[qb][groups[doubles[0]][0]]
    return groups, (qa, sa), (qb, sb)


def _side_sum(es: EquationSystem, sides: list[tuple[sympy.Expr, sympy.Expr]],
              indices: list[int], shift: sympy.Expr) -> sympy.Matrix:
    """The sum of the sides ``indices`` as a plane vector, their angles less ``shift``."""
    total = sympy.zeros(2, 1)
    for n in indices:
        d, a = sides[n]
        angle = sympy.expand(a - shift)
        total += d * sympy.Matrix([es.cos(angle), es.sin(angle)])
    return total


def _triangle_angles(es: EquationSystem, V1: sympy.Matrix, V2: sympy.Matrix, V0: sympy.Matrix,
                     branch: int, tag: str) -> tuple[sympy.Expr, sympy.Expr]:
    """The angles x and y of ``e(x)V1 + e(y)V2 + V0 = 0``: x by Paul's type 2 (the sign
    ``branch`` of its square root), then y by an ``atan2``, intermediate variables named."""
    name = lambda base: f"{base}L{tag}"  # noqa: E731 - short local namer
    A = sympy.Matrix([es.assign(name("AX"), V1[0]), es.assign(name("AY"), V1[1])])
    B = sympy.Matrix([es.assign(name("BX"), V2[0]), es.assign(name("BY"), V2[1])])
    C = sympy.Matrix([es.assign(name("CX"), V0[0]), es.assign(name("CY"), V0[1])])
    X = es.assign(name("X"), A[0] * C[1] - A[1] * C[0])
    Y = es.assign(name("Y"), A[0] * C[0] + A[1] * C[1])
    Z = es.assign(name("Z"), (B[0] ** 2 + B[1] ** 2 - A[0] ** 2 - A[1] ** 2
                              - C[0] ** 2 - C[1] ** 2) / 2)
    D = es.assign(name("D"), X ** 2 + Y ** 2)
    R = es.assign(name("RT"), sympy.sqrt(D - Z ** 2))
    s_x = es.assign(name("SX"), (X * Z + branch * Y * R) / D)
    c_x = es.assign(name("CX"), (Y * Z - branch * X * R) / D)
    x = es.assign(name("XA"), sympy.atan2(s_x, c_x))
    E = sympy.Matrix([es.assign(name("EX"), -(c_x * A[0] - s_x * A[1] + C[0])),
                      es.assign(name("EY"), -(s_x * A[0] + c_x * A[1] + C[1]))])
    y = es.assign(name("YA"), sympy.atan2(B[0] * E[1] - B[1] * E[0],
                                          B[0] * E[0] + B[1] * E[1]))
    return x, y


def _branches(robot: Robot, branch: int | Sequence[int]) -> list[int]:
    values = [branch] * len(robot.loops) if isinstance(branch, int) else list(branch)
    if len(values) != len(robot.loops) or any(b not in (1, -1) for b in values):
        raise ValueError(f"{robot.name}: branch must be 1 or -1, or one of them per loop "
                         f"({len(robot.loops)} loop(s)), got {branch!r}")
    return values


def loop_solution(robot: Robot, branch: int | Sequence[int] = 1, *,
                  parallelogram: bool = True) -> Model:
    """The passive and cut joint variables as closed-form functions of the active ones [cgel].

    Planar loops (guide §2.6 remark 3) with three unknown revolute joints are solved one
    after the other (a loop whose other joints are known, the solved ones included):

    - a parallelogram (equal opposite sides, e.g. SR400, guide §2.2.2 remark) gives
      linear relations, opposite links staying parallel;
    - any other planar loop is a triangle between the three unknown joint axes: an equation
      ``X sin x + Y cos x = Z`` (Paul's type 2) whose two solutions are the two assembly
      modes, chosen by ``branch`` (1 or -1, one value or one per loop).

    Parameters
    ----------
    robot : Robot
    branch : int or sequence of int
        The sign ε of the square root for the triangle solutions.
    parallelogram : bool
        Use the linear parallelogram solution when it applies (else the triangle).

    Returns
    -------
    Model
        Outputs named by the joint variables (``th3``…), ``result`` the column of them in
        the order of ``robot.passive_joints``.

    Raises
    ------
    LoopError
        When a loop is not planar or does not have three unknown revolute joints: use
        :func:`solve_loops` (numeric) instead.

    Examples
    --------
    >>> import symoro as sm
    >>> solution = loop_solution(sm.robots.load("sr400"))
    >>> [(str(s), str(e)) for s, e in solution.equations]
    [('th3', '-th2 + th7 + pi/2'), ('th8', 'th2 - th7'), ('th9', '-th2 + th7 + pi')]
    """
    _check_loops(robot)
    branches = _branches(robot, branch)
    unknown_all = {robot.variable(j): j for j in robot.passive_joints}
    es = new_system(robot, outputs=[q.name for q in unknown_all])
    solved: dict[sympy.Symbol, sympy.Expr] = {}
    pending = list(enumerate(robot.loops))
    while pending:
        progress = False
        for entry in list(pending):
            n, (k, kb) = entry
            loop = _planar(robot, k, kb)
            unknown = _unknowns(loop, unknown_all, solved)
            if not unknown:
                pending.remove(entry)
                continue
            values = _closed_form(es, loop, unknown, branches[n], str(n + 1), parallelogram)
            if values is None:
                continue
            for q in unknown:
                solved[q] = es.output(q.name, values[q])
            pending.remove(entry)
            progress = True
        if not progress and pending:
            loops = ", ".join(str(robot.loops[n][0]) for n, _ in pending)
            raise LoopError(f"{robot.name}: no closed form for the loop(s) cut at joint(s) "
                            f"{loops} (a planar loop needs exactly three unknown revolute "
                            "joints once the others are known): use solve_loops (numeric)")
    return _solution_model(robot, es, unknown_all, solved)


def _solution_model(robot: Robot, es: EquationSystem, unknown_all: Mapping[sympy.Symbol, int],
                    solved: Mapping[sympy.Symbol, sympy.Expr]) -> Model:
    """The model of :func:`loop_solution`, once every loop is solved; LoopError if a passive
    joint is on no loop."""
    order = [q for q in unknown_all if q in solved]
    missing = [q.name for q in unknown_all if q not in solved]
    if missing:
        raise LoopError(f"{robot.name}: the loops do not involve {', '.join(missing)}")
    return es.model("cgel", sympy.Matrix([solved[q] for q in order]), robot=robot,
                    title=f"Closed-form solution of the loops of {robot.name}").pruned()


def _planar(robot: Robot, k: int, kb: int) -> PlanarLoop:
    """The polygon of the loop cut at joint k; LoopError if it is not planar."""
    loop = planar_loop(robot, k, kb)
    if loop is None:
        raise LoopError(f"{robot.name}: the loop cut at joint {k} is not planar: no "
                        "closed form here, use solve_loops (numeric)")
    return loop


def _unknowns(loop: PlanarLoop, unknown_all: Mapping[sympy.Symbol, int],
              solved: Mapping[sympy.Symbol, sympy.Expr]) -> list[sympy.Symbol]:
    """The variables of the loop still unknown (passive, not yet solved), in joint order."""
    involved = set(loop.total.free_symbols)
    for d, a in loop.sides:
        involved |= d.free_symbols | a.free_symbols
    return sorted((q for q in involved if q in unknown_all and q not in solved),
                  key=lambda q: unknown_all[q])


def _closed_form(es: EquationSystem, loop: PlanarLoop, unknown: list[sympy.Symbol],
                 branch: int, tag: str, parallelogram: bool,
                 ) -> dict[sympy.Symbol, sympy.Expr] | None:
    """The three unknowns of one planar loop (parallelogram or triangle), or None while the
    loop cannot be solved yet (not three unknowns, or one in the length of a side)."""
    lengths = set().union(*(d.free_symbols for d, _ in loop.sides)) \
        if loop.sides else set()
    if len(unknown) != 3 or lengths & set(unknown):
        return None
    sides = _merge(loop.sides)
    values = _parallelogram(loop, sides, unknown) if parallelogram else None
    if values is None:
        values = _triangle(es, loop, sides, unknown, branch, tag)
    return values
