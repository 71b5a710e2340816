"""Base inertial parameters by the numerical method: QR of the regressor (guide Appendix 4.3).

The regressor W of the standard parameters (:func:`symoro.dim` with ``base=False``) is
evaluated at ``samples`` random states and stacked into an ``(r × c)`` observation matrix.
Its QR decomposition ``W = Q R`` (guide eq. A3-4) gives, without pivoting, the first
independent columns — the guide's choice (Appendix 4.3 b): ``|Rii|`` is the norm of the part
of column i orthogonal to the columns before it, so column i depends on the previous ones
when ``|Rii| < τ``, with the guide's tolerance (eq. A3-5)::

    τ = r ε max |Rii|

The rank b is the number of independent columns; with ``W P = [W1 W2]`` (eq. A3-6),
``W2 = W1 β``, ``β = R1⁻¹ R2`` (eq. A3-8), and the base parameters are (eq. A3-11)::

    KB = K1 + β K2

For a closed-loop robot the states are closed configurations: the active joints are drawn at
random and the loops solved (guide Appendix 4.3, remark 2), and W is the regressor of the
model projected on the active joints.

Examples
--------
>>> import symoro as sm
>>> result = numeric_base_parameters(sm.robots.load("rx90"), friction=False)
>>> result.rank, result.independent[:3]
(40, ('ZZ1', 'XX2', 'XY2'))
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Mapping

import numpy as np
import sympy

from symoro.core.model import Model
from symoro.geometry.loops import LoopError, loop_solution, solve_loops
from symoro.identification.regressor import RegressorModel, dim
from symoro.identification.states import random_states
from symoro.parameters.standard import check_identifiable_robot
from symoro.robot import Robot
from symoro.runtime.result import ResultFunction

__all__ = ["NumericBaseParameters", "numeric_base_parameters", "closed_states",
           "geometry_values"]


@dataclass(frozen=True)
class NumericBaseParameters:
    """The result of the numerical method (guide Appendix 4.3).

    Attributes
    ----------
    standard : tuple of str
        The columns of W: every standard parameter not zero in the table.
    rank : int
        b, the number of base parameters.
    independent, dependent : tuple of str
        The first b independent columns (the base parameters ``K1``) and the others (``K2``).
    beta : ndarray
        ``(b, c − b)``: ``KB = K1 + beta @ K2`` (eq. A3-11); a zero column is a parameter with
        no effect.
    diagonal : ndarray
        ``|Rii|`` of every column, in the order of ``standard``.
    tolerance : float
        τ of eq. (A3-5).
    values : dict
        The numbers used for the symbols of the geometry and the gravity.
    samples : int
    """

    standard: tuple[str, ...]
    rank: int
    independent: tuple[str, ...]
    dependent: tuple[str, ...]
    beta: np.ndarray = field(repr=False)
    diagonal: np.ndarray = field(repr=False)
    tolerance: float
    values: dict[str, float] = field(repr=False)
    samples: int

    @property
    def gap(self) -> float:
        """Smallest ``|Rii|`` kept over the largest dropped (∞ when none is dropped): how
        clearly the rank is defined."""
        pairs = list(zip(self.diagonal, self.standard, strict=True))
        kept = [d for d, n in pairs if n in self.independent]
        dropped = [d for d, n in pairs if n in self.dependent]
        if not dropped:
            return float("inf")
        return float(min(kept) / max(max(dropped), np.finfo(float).tiny)) if kept else 0.0

    def relations(self, digits: int = 12) -> dict[str, dict[str, float]]:
        """``{base parameter: {standard parameter: coefficient}}`` (the coefficient 1 of the
        parameter itself included), coefficients rounded to ``digits``."""
        out = {}
        for i, name in enumerate(self.independent):
            row = {name: 1.0}
            for k, other in enumerate(self.dependent):
                value = round(float(self.beta[i, k]), digits)
                if value != 0:
                    row[other] = value
            out[name] = row
        return out

    def no_effect(self, tol: float = 1e-9) -> tuple[str, ...]:
        """Dependent parameters whose column is zero: they have no effect (guide eq. 3.61)."""
        return tuple(n for k, n in enumerate(self.dependent)
                     if not np.any(np.abs(self.beta[:, k]) > tol))

    def base_values(self, standard_values: Mapping[str, float]) -> dict[str, float]:
        """The base parameters from numbers for the standard ones (eq. A3-11)."""
        k1 = np.array([float(standard_values[n]) for n in self.independent])
        k2 = np.array([float(standard_values[n]) for n in self.dependent])
        return dict(zip(self.independent, k1 + (self.beta @ k2 if len(k2) else 0.0), strict=False))


def geometry_values(robot: Robot, model: RegressorModel, values: Mapping[str, float] | None,
                    rng: np.random.Generator) -> dict[str, float]:
    """Numbers for every input of ``model`` that is neither a state nor a parameter.

    Taken from ``values``; the others (lengths, gravity) are drawn at random in (0.2, 1)
    (G in (−10, 10)), so that the numerical method sees a generic robot.
    """
    state = {s.name for s in robot.state_symbols()}
    params = {p.name for p in model.parameters}
    given = {k if isinstance(k, str) else k.name: float(v) for k, v in (values or {}).items()}
    out = {}
    for s in model.inputs:
        if s.name in state or s.name in params:
            continue
        if s.name in given:
            out[s.name] = given[s.name]
        elif s.name.startswith("G"):
            out[s.name] = float(rng.uniform(-10.0, 10.0))
        else:
            out[s.name] = float(rng.uniform(0.2, 1.0))
    return out


def closed_states(robot: Robot, count: int, rng: np.random.Generator,
                  values: Mapping[str, float]) -> dict[str, np.ndarray]:
    """``count`` random states of a closed-loop robot, its loops closed.

    The active joints are random; the passive and cut joints come from the closed form of
    :func:`symoro.loop_solution` when it exists, else from :func:`symoro.solve_loops`.
    """
    try:
        solution = loop_solution(robot)
    except LoopError:
        solution = None
    if solution is None:
        return _solved_states(robot, count, rng, values)
    return _closed_form_states(robot, solution, count, rng, values)


def _closed_form_states(robot: Robot, solution: Model, count: int, rng: np.random.Generator,
                        values: Mapping[str, float]) -> dict[str, np.ndarray]:
    """The states of the closed form: random active joints, those where it is real kept."""
    closed = ResultFunction(solution, values)
    names = [s.name for s in solution.result]
    kept: list[dict[str, np.ndarray]] = []
    total = 0
    for _ in range(50):  # active values for which the loops do not close are dropped
        states = random_states(robot, count, rng)
        with np.errstate(invalid="ignore"):
            solved = closed(states)[:, :, 0]
        ok = np.all(np.isfinite(solved), axis=1)
        for k, name in enumerate(names):
            states[name] = solved[:, k]
        kept.append({n: v[ok] for n, v in states.items()})
        total += int(ok.sum())
        if total >= count:
            break
    if total < count:
        raise ValueError(f"{robot.name}: random active joint values close the loops too "
                         "rarely; give the states yourself")
    return {n: np.concatenate([part[n] for part in kept])[:count] for n in kept[0]}


def _solved_states(robot: Robot, count: int, rng: np.random.Generator,
                   values: Mapping[str, float]) -> dict[str, np.ndarray]:
    """The states of the numeric loop solve, each started from the last one closed."""
    unknown = [str(robot.frame(j).q) for j in robot.passive_joints]
    numeric = robot.subs({sympy.Symbol(k, real=True): v for k, v in values.items()
                          if not any(k == q.name for q in robot.joint_variables if q)})
    rows: dict[str, list[float]] = {}
    start: dict[str, float] | None = None
    tries = 0
    while len(rows.get(unknown[0], [])) < count and tries < 50 * count:
        tries += 1
        draw = random_states(robot, 1, rng)
        active = {n: float(v[0]) for n, v in draw.items()}
        try:
            start = solve_loops(numeric, active, start=start)
        except LoopError:
            start = None
            continue
        for n, v in {**active, **{u: start[u] for u in unknown}}.items():
            rows.setdefault(n, []).append(v)
    if len(rows.get(unknown[0], [])) < count:
        raise ValueError(f"{robot.name}: the loops could not be closed at {count} random "
                         "states")
    return {n: np.array(v) for n, v in rows.items()}


def _qr_columns(W: np.ndarray) -> tuple[list[int], list[int], np.ndarray, np.ndarray, float]:
    """The columns of W that the QR decomposition keeps (|Rii| above the tolerance) and
    drops, the dependent ones as combinations of the kept ones (β), |diag R|, the tolerance
    (guide Appendix 3, the numerical method)."""
    cols = W.shape[1]
    R = np.asarray(np.linalg.qr(W, mode="r")) if cols else np.zeros((0, 0))
    diagonal = np.abs(np.diag(R)) if cols else np.zeros(0)
    top = float(diagonal.max()) if cols else 0.0
    tolerance = W.shape[0] * np.finfo(float).eps * top
    keep = [i for i in range(cols) if diagonal[i] > tolerance]
    drop = [i for i in range(cols) if diagonal[i] <= tolerance]
    if keep and drop:
        beta = np.linalg.lstsq(R[:, keep], R[:, drop], rcond=None)[0]
    else:
        beta = np.zeros((len(keep), len(drop)))
    return keep, drop, beta, diagonal, tolerance


def numeric_base_parameters(robot: Robot, values: Mapping[str, float] | None = None,
                            samples: int | None = None, *, friction: bool = True,
                            rotor: bool = True, seed: int = 0,
                            model: RegressorModel | None = None) -> NumericBaseParameters:
    """The base parameters by QR of the regressor stacked over random states (App. 4.3).

    Parameters
    ----------
    robot : Robot
        A fixed-base robot (serial, tree or closed loop).
    values : mapping, optional
        Numbers for the symbols of the geometry and of the gravity (e.g.
        :func:`symoro.robots.values`); symbols without a value get random ones (a generic
        robot of the same structure).
    samples : int, optional
        The number of random states (default: enough for four times as many rows as
        columns).
    friction, rotor : bool
        Include ``FS``, ``FV`` and ``IA``.
    seed : int
        Seed of the random states.
    model : RegressorModel, optional
        ``dim(robot, base=False, …)`` when already built.

    Returns
    -------
    NumericBaseParameters

    Examples
    --------
    >>> import symoro as sm
    >>> robot = sm.robots.load("planar2r")
    >>> result = numeric_base_parameters(robot, values=sm.robots.values("planar2r"))
    >>> result.rank, result.independent[:5]     # 11, as sm.base_parameters finds
    (11, ('ZZ1', 'MX1', 'MY1', 'FS1', 'FV1'))
    """
    check_identifiable_robot(robot, "numeric_base_parameters")
    rng = np.random.default_rng(seed)
    model = model or dim(robot, base=False, friction=friction, rotor=rotor)
    constants = geometry_values(robot, model, values, rng)
    rows, cols = model.result.shape
    count = samples or max(10, (4 * cols) // max(rows, 1) + 1)
    if robot.n_loops:
        states: Mapping[str, Any] = closed_states(robot, count, rng, constants)
    else:
        states = random_states(robot, count, rng)
    W = ResultFunction(model, constants)(states).reshape(count * rows, cols)
    keep, drop, beta, diagonal, tolerance = _qr_columns(W)
    names = tuple(p.name for p in model.parameters)
    return NumericBaseParameters(
        standard=names, rank=len(keep), independent=tuple(names[i] for i in keep),
        dependent=tuple(names[i] for i in drop), beta=beta, diagonal=diagonal,
        tolerance=tolerance, values=constants, samples=count)
