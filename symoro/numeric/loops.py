"""The numeric solution of the loop equations of closed chains (guide §1.5, eq. 1.7–1.8).

Going round a loop cut at joint k from its closing frame k+B gives the identity,
``k+BTk(q) = I4`` (:func:`symoro.geometry.loops.loop_constraints`): twelve equations per loop
(three rotation rows and the position) that fix the passive and cut joint variables once the
active ones are known.  This module solves them with numbers, in one place:

* :class:`~symoro.geometry.loops.LoopResidual` — ``k+BTk - I4`` (rows 1 to 3 of each loop)
  from the compiled constraint model, with the parameters bound once; it broadcasts over
  arrays;
* :func:`~symoro.runtime.solve.levenberg_marquardt` — damped Gauss–Newton with a
  central-difference Jacobian, which either closes the loops (``"closed"``) or stops at a
  least-squares minimum;
* :class:`LoopSolver` — what the viewer and the users of many configurations want: the
  closed form of :func:`symoro.geometry.loops.loop_solution` when it applies (the assembly
  branch nearest to the previous solution), else Levenberg–Marquardt from the previous
  solution, else the least-squares configuration nearest to closed (:attr:`LoopSolver.
  residual` then says how far).

:func:`symoro.solve_loops` is the Levenberg–Marquardt stage alone, raising
:class:`~symoro.geometry.loops.LoopError` when the loops do not close.

Examples
--------
>>> import math
>>> from symoro import robots
>>> solver = LoopSolver(robots.load("sr400"), robots.values("sr400"))
>>> q = solver.solve({"th2": 0.3, "th7": -0.2})
>>> abs(q["th3"] - (math.pi / 2 - 0.3 - 0.2)) < 1e-9, abs(q["th8"] - 0.5) < 1e-9
(True, True)
>>> solver.method, solver.residual < 1e-12
('closed form', True)
"""

from __future__ import annotations

import itertools
from typing import Any, Mapping, Sequence

import numpy as np

from symoro.geometry.loops import LoopError, LoopResidual, loop_solution, unknown_names
from symoro.robot import Robot
from symoro.runtime.result import ResultFunction
from symoro.runtime.solve import levenberg_marquardt
from symoro.runtime.values import names_to_values

__all__ = ["LoopSolver"]

#: How far (max |k+BTk - I4| entry) a solution may be from closed and still count as closed.
CLOSED = 1e-8


class LoopSolver:
    """Passive and cut joint variables that close every loop, from the active ones.

    Parameters
    ----------
    robot : Robot
    values : mapping, optional
        Numbers for the parameters the loops involve (e.g. :func:`symoro.robots.values`).
    closed_form : bool
        Try :func:`~symoro.geometry.loops.loop_solution` first (planar loops with three
        unknown revolute joints: SR400, AKR-3000), compiled once per assembly branch; the
        branch nearest to the previous solution is kept, so that a slider follows one mode.
    newton : bool
        Then Levenberg–Marquardt (:func:`levenberg_marquardt`, as :func:`symoro.solve_loops`)
        from the previous solution.
    tolerance, max_iterations
        Of the last stage, least squares from the previous solution, which stops at the
        configuration nearest to closed when the loops cannot close (active values out of
        reach): the solver always answers, and :attr:`residual` says how far from closed.

    Attributes
    ----------
    passive : tuple of str
        The unknowns, in joint order (empty for a robot without loops).
    method : str
        Which stage gave the last solution: ``"closed form"``, ``"solve_loops"``,
        ``"least squares"`` (``"none"`` before the first).
    residual : float
        The largest entry of ``|k+BTk - I4|`` at the last solution.
    last : dict
        The last solution of the unknowns: the start of the next one.
    """

    def __init__(self, robot: Robot, values: Mapping[Any, float] | None = None, *,
                 closed_form: bool = True, newton: bool = True, tolerance: float = 1e-11,
                 max_iterations: int = 60) -> None:
        self.robot = robot
        self.values = names_to_values(values)
        self.loops = robot.loops
        self.passive = unknown_names(robot) if self.loops else ()
        self.tolerance, self.max_iterations = tolerance, max_iterations
        self.newton = newton
        self.last: dict[str, float] = {}
        self.residual = 0.0
        self.method = "none"
        self._joints = tuple(q.name for q in robot.joint_variables if q is not None)
        self._residual = (LoopResidual(robot, self.values, variables=self._joints)
                          if self.loops else None)
        self._revolute = {q.name: robot.frame(j).is_revolute for j in robot.passive_joints
                          if (q := robot.frame(j).q) is not None}
        self._closed = self._closed_forms() if self.loops and closed_form else []

    def _closed_forms(self) -> list[ResultFunction]:
        out: list[ResultFunction] = []
        for branch in itertools.product((1, -1), repeat=len(self.loops)):
            try:
                model = loop_solution(self.robot, list(branch))
            except (LoopError, ValueError, NotImplementedError):
                return []  # no closed form for this robot
            if {s.name for s in model.outputs} != set(self.passive):
                return []
            out.append(ResultFunction(model, self.values, variables=self._joints))
        return out

    # -- residual -------------------------------------------------------------------------
    def residuals(self, q: Mapping[str, Any]) -> np.ndarray:
        """``k+BTk - I4`` of every loop (12 numbers each) for joint values ``q``."""
        assert self._residual is not None, "a robot without loops has no loop residual"
        return self._residual(q)

    def error(self, q: Mapping[str, Any]) -> float:
        """How far ``q`` is from closing the loops (0 for a robot without loops)."""
        return self._residual.error(q) if self._residual is not None else 0.0

    def _distance(self, candidate: Mapping[str, float], start: Mapping[str, float]) -> float:
        # revolute angles compared modulo 2π: a branch is "near" whatever the turn count
        gaps = [np.angle(np.exp(1j * (candidate[n] - start[n]))) if self._revolute[n]
                else candidate[n] - start[n] for n in self.passive if n in start]
        return float(np.sum(np.square(gaps))) if gaps else 0.0

    # -- the three stages -----------------------------------------------------------------
    def _from_closed_form(self, full: dict[str, float], start: Mapping[str, float],
                          ) -> dict[str, float] | None:
        best, best_distance = None, np.inf
        for function in self._closed:
            if any(n not in full for n in function.variables):
                return None
            with np.errstate(invalid="ignore"):  # no assembly: sqrt of a negative number
                out = function(full)[:, 0]
            candidate = dict(full)
            candidate.update({n: float(v) for n, v in zip(self.passive, out, strict=True)})
            if not np.all(np.isfinite(out)) or self.error(candidate) > CLOSED:
                continue
            distance = self._distance(candidate, start)
            if distance < best_distance:
                best, best_distance = candidate, distance
        return best

    def _minimise(self, full: Mapping[str, float], start: Mapping[str, float],
                  names: Sequence[str], tol: float, max_iterations: int,
                  ) -> tuple[dict[str, float], str]:
        x0 = [float(start.get(n, full.get(n, 0.0))) for n in names]
        fixed = dict(full)

        def residual(x: np.ndarray) -> np.ndarray:
            fixed.update(zip(names, (float(v) for v in x), strict=True))
            return self.residuals(fixed)

        x, _, outcome = levenberg_marquardt(residual, x0, tol=tol,
                                            max_iterations=max_iterations)
        candidate = dict(full)
        candidate.update({n: float(v) for n, v in zip(names, x, strict=True)})
        return candidate, outcome

    def _from_newton(self, full: dict[str, float], start: Mapping[str, float],
                     ) -> dict[str, float] | None:
        try:
            candidate, _ = self._minimise(full, start, self.passive, 1e-12, 40)
        except np.linalg.LinAlgError:
            return None
        return candidate if self.error(candidate) < CLOSED else None

    def _least_squares(self, full: dict[str, float], start: Mapping[str, float],
                       names: Sequence[str] | None = None) -> dict[str, float]:
        try:
            candidate, _ = self._minimise(full, start, names or self.passive, self.tolerance,
                                          self.max_iterations)
        except np.linalg.LinAlgError:  # a singular step: stay at the start
            candidate = dict(full)
            candidate.update({n: float(start.get(n, full.get(n, 0.0)))
                              for n in names or self.passive})
        return candidate

    def solve(self, q: Mapping[str, float], guess: Mapping[str, float] | None = None,
              ) -> dict[str, float]:
        """All joint values: ``q`` (the others) plus the unknowns solved.

        ``guess`` overrides the previous solution as the start; :attr:`method`,
        :attr:`residual` and :attr:`last` are updated.
        """
        full = {n: float(v) for n, v in names_to_values(q).items()}
        if not self.passive:
            return full
        start = dict(self.last)
        start.update(guess or {})
        solved = None
        if self._closed:
            solved, self.method = self._from_closed_form(full, start), "closed form"
        if solved is None and self.newton:
            solved, self.method = self._from_newton(full, start), "solve_loops"
        if solved is None:
            solved, self.method = self._least_squares(full, start), "least squares"
        self.residual = self.error(solved)
        self.last = {n: solved[n] for n in self.passive}
        return solved

    # -- finding an assembly ---------------------------------------------------------------
    def feasible_start(self, q: Mapping[str, float], free: Mapping[str, tuple[float, float]],
                       samples: int = 25) -> dict[str, float] | None:
        """Values of the ``free`` joints (name -> range) well inside the assembly region.

        With a closed-form solution, every point of a grid over (at most three of) the ranges
        is solved at once (the compiled solution broadcasts); among the points where the loops
        close, the one farthest from any point where they do not is chosen, so that sliders
        start away from the edge of the workspace.  None without a closed form or when no
        grid point closes the loops.
        """
        inputs = set().union(*(set(f.variables) for f in self._closed))
        names = [n for n in free if n in inputs][:3]
        if not names:
            return None
        axes = [np.linspace(*free[n], samples) for n in names]
        grid = np.meshgrid(*axes, indexing="ij")
        values: dict[str, Any] = {n: float(v) for n, v in q.items()}
        values.update({n: g.ravel() for n, g in zip(names, grid, strict=True)})
        closes = np.zeros(grid[0].size, dtype=bool)
        for function in self._closed:
            with np.errstate(invalid="ignore"):
                out = function(values)[..., 0]  # (points, unknowns)
                trial = dict(values)
                trial.update({n: np.broadcast_to(out[..., k], grid[0].size)
                              for k, n in enumerate(self.passive)})
                error = np.max(np.abs(self.residuals(trial)), axis=-1)
            closes |= np.nan_to_num(error, nan=np.inf) < CLOSED
        if not closes.any():
            return None
        index = np.stack([g.ravel() for g in np.meshgrid(*[np.arange(samples)] * len(names),
                                                         indexing="ij")], axis=-1)
        if closes.all():
            best = int(np.argmin(np.sum((index - (samples - 1) / 2) ** 2, axis=-1)))
        else:
            gaps = np.min(np.sum((index[closes][:, None, :] - index[~closes][None]) ** 2,
                                 axis=-1), axis=1)
            best = int(np.flatnonzero(closes)[np.argmax(gaps)])
        chosen = index[best]
        return {n: float(axis[chosen[k]]) for k, (n, axis) in enumerate(zip(names, axes,
                                                                              strict=True))}

    def assemble(self, q: Mapping[str, float], free: Sequence[str]) -> dict[str, float]:
        """An assembled configuration near ``q``, moving the ``free`` joints as well.

        For a start where the loops cannot close (the AKR-3000's actuators at zero length),
        the least squares run over the unknowns *and* the free joints; the damped steps leave
        the joints the loops do not depend on where they are.
        """
        names = tuple(self.passive) + tuple(n for n in free if n not in self.passive)
        full = {n: float(v) for n, v in q.items()}
        solved = self._least_squares(full, {**full, **self.last}, names)
        self.last = {n: solved[n] for n in self.passive}
        return self.solve({n: v for n, v in solved.items() if n not in self.passive})
