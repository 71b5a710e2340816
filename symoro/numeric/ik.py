"""Numbers from the inverse geometric model: its solutions for numeric poses (guide §2.3, §2.9).

:meth:`IGMModel.solutions <symoro.geometry.igm.IGMModel.solutions>` and :meth:`~symoro.
geometry.igm.IGMModel.solver` are computed here, above the model packages:

- for the closed forms (Paul's and Pieper's methods), every solution branch of the model
  evaluated at once for a stack of poses (the model compiled once);
- for the numeric method, damped least squares ``q += Jᵀ(JJᵀ + λ²I)⁻¹ e`` on the fast DGM
  and its Jacobian (guide §2.9.3, eq. 2.48 with Z = 0), from each start point;

then each candidate is checked against the DGM on the used columns of the pose, the revolute
joints wrapped to (-π, π] and the duplicates removed.

Examples
--------
>>> import numpy as np
>>> import symoro as sm
>>> robot = sm.robots.load("rx90").subs(sm.robots.values("rx90"))
>>> q = np.array([0.3, -0.5, 0.8, 0.4, -0.6, 1.2])
>>> T = sm.fast_dgm(robot).numeric({f"th{k + 1}": q[k] for k in range(6)})
>>> solutions = sm.igm(robot).solutions(T)            # Pieper's method: eight branches
>>> solutions.shape, bool(np.min(np.abs(solutions - q).max(axis=1)) < 1e-9)
((8, 6), True)
"""

from __future__ import annotations

import warnings
from typing import Any, Callable, Mapping, Sequence

import numpy as np

from symoro import services
from symoro.geometry.igm import POSE_NAMES, IGMModel
from symoro.geometry.transforms import fast_dgm
from symoro.kinematics.jacobian import jacobian
from symoro.robot import Robot
from symoro.runtime.result import ResultFunction
from symoro.runtime.values import MissingValueError

__all__ = ["igm_solver"]


def _joint_name(robot: Robot, j: int) -> str:
    q = robot.frame(j).q
    if q is None:  # the chain's joints are moving ones: never a fixed frame here
        raise AssertionError(f"{robot.name}: frame {j} has no joint variable")
    return q.name


@services.provide("igm.solver")
def igm_solver(model: IGMModel, values: Mapping[str, float] | None = None, *,
               start: Any = None, tol: float = 1e-9) -> Callable[[Any], Any]:
    """The function ``T -> solutions`` of :meth:`IGMModel.solver
    <symoro.geometry.igm.IGMModel.solver>`, with the generated code compiled once.

    Parameters
    ----------
    model : IGMModel
    values : mapping, optional
        Numbers for the robot's symbolic parameters.
    start : array_like, optional
        Start point(s) of the numeric method, one row per start (default zeros).
    tol : float
        Of the check against the DGM (error below ``1e3·tol``, relative to the position).

    Examples
    --------
    >>> import symoro as sm
    >>> import numpy as np
    >>> robot = sm.robots.load("rx90").subs(sm.robots.values("rx90"))
    >>> q = np.array([0.3, -0.5, 0.8, 0.4, -0.6, 1.2])
    >>> T = sm.fast_dgm(robot).numeric({f"th{k + 1}": q[k] for k in range(6)})
    >>> solve = igm_solver(sm.igm(robot, "numeric"), start=q + 0.05)
    >>> bool(np.abs(solve(T) - q).max() < 1e-9)
    True
    """
    values = dict(values or {})
    dgm = _DGM(model.robot, model.frame, model.joints, values)
    revolute = np.array([model.robot.frame(j).is_revolute for j in model.joints])
    columns = ["snaP".index(ch) for ch in model.use]
    if model.method == "numeric":
        differential = _Jacobian(model, values)
    else:
        missing = [s.name for s in model.inputs
                   if s.name not in values and s.name not in _POSE_SET]
        if missing:
            raise MissingValueError(f"igm: missing value(s) for {', '.join(missing)}")
        table = ResultFunction(model, values, variables=_POSE_SET)  # (…, m, n)

    def solve(T: Any) -> Any:
        poses = np.asarray(T, dtype=float)
        single = poses.ndim == 2
        poses = poses.reshape((-1,) + poses.shape[-2:])
        if poses.shape[1:] not in ((4, 4), (3, 4)):
            raise ValueError(f"expected 4 x 4 pose matrices, got shape {np.shape(T)}")
        if model.method == "numeric":
            candidates = [np.array(_damped_least_squares(dgm, differential, pose, model.use,
                                                         start, len(model.joints), tol))
                          for pose in poses]
        else:
            pose = {POSE_NAMES[r][c]: poses[:, r, c] for r in range(3) for c in range(4)}
            with np.errstate(all="ignore"), warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)
                candidates = list(np.broadcast_to(table(pose),
                                                  (len(poses),) + table.shape))
        results = [_clean(rows, pose, dgm, revolute, columns, tol)
                   for rows, pose in zip(candidates, poses, strict=True)]
        return results[0] if single else results

    return solve


_POSE_SET = frozenset(name for row in POSE_NAMES for name in row)


class _DGM:
    """0Tn of the chain, numerically (vectorised over configurations)."""

    def __init__(self, robot: Robot, frame: int, joints: Sequence[int],
                 values: Mapping[str, float]):
        self.model = fast_dgm(robot, 0, frame)
        self.names = [_joint_name(robot, j) for j in joints]
        missing = [s.name for s in self.model.inputs
                   if s.name not in values and s.name not in self.names]
        if missing:
            raise MissingValueError(f"igm: missing value(s) for {', '.join(missing)}")
        self.function = ResultFunction(self.model, values, variables=self.names)

    def __call__(self, Q: np.ndarray) -> np.ndarray:
        """(N, n) joint values -> (N, 4, 4) poses."""
        Q = np.atleast_2d(np.asarray(Q, dtype=float))
        T = self.function({n: Q[:, k] for k, n in enumerate(self.names)})
        return np.broadcast_to(T, (len(Q), 4, 4))


def _clean(rows: np.ndarray, target: np.ndarray, dgm: _DGM, revolute: np.ndarray,
           columns: list[int], tol: float) -> np.ndarray:
    rows = np.asarray(rows, dtype=float).reshape(-1, len(revolute))
    rows = rows[np.all(np.isfinite(rows), axis=1)]
    n = len(revolute)
    if not len(rows):
        return np.zeros((0, n))
    rows[:, revolute] = np.mod(rows[:, revolute] + np.pi, 2 * np.pi) - np.pi
    scale = max(1.0, float(np.abs(target[:3, 3]).max()))
    errors = np.abs(dgm(rows)[:, :3, columns] - target[:3, columns]).max(axis=(1, 2)) / scale
    kept: list[np.ndarray] = []
    for row, error in zip(rows, errors, strict=True):
        if not error < 1e3 * tol:
            continue
        if any(np.all(np.abs(_wrapped(row - other, revolute)) < 1e-7) for other in kept):
            continue
        kept.append(row)
    return np.array(kept, dtype=float).reshape(len(kept), n)


def _wrapped(delta: np.ndarray, revolute: np.ndarray) -> np.ndarray:
    out = delta.copy()
    out[revolute] = np.mod(out[revolute] + np.pi, 2 * np.pi) - np.pi
    return out


# -- the numeric method -----------------------------------------------------------------

class _Jacobian:
    """0Jn of the chain's joints, numerically."""

    def __init__(self, model: IGMModel, values: Mapping[str, float]):
        self.columns = [j - 1 for j in model.joints]
        self.names = [_joint_name(model.robot, j) for j in model.joints]
        jacobian_model = jacobian(model.robot, model.frame, 0, model.frame)
        self.function = ResultFunction(jacobian_model, values, variables=self.names)

    def __call__(self, q: np.ndarray) -> np.ndarray:
        values = {n: float(x) for n, x in zip(self.names, q, strict=True)}
        return self.function(values)[:, self.columns]


def _damped_least_squares(dgm: _DGM, jacobian: _Jacobian, target: np.ndarray, use: str,
                          start: Any, n: int, tol: float) -> list[np.ndarray]:
    """``q += Jᵀ(JJᵀ + λ²I)⁻¹ e`` from each start point (guide §2.9.3, eq. 2.48 with Z = 0)."""
    starts = np.zeros((1, n)) if start is None else np.atleast_2d(np.asarray(start, float))
    if starts.shape[1] != n:
        raise ValueError(f"start: expected {n} joint values per row, got {starts.shape[1]}")
    rows = _error_rows(use)
    out = []
    for q in starts:
        q = q.copy()
        for _ in range(200):
            error = _pose_error(dgm(q)[0], target, use)
            if np.abs(error).max() < 1e-3 * tol:
                break
            J = jacobian(q)[rows]
            damping = 1e-6 + 1e-2 * min(1.0, float(np.linalg.norm(error)))
            q = q + J.T @ np.linalg.solve(J @ J.T + damping ** 2 * np.eye(len(J)), error)
        out.append(q)
    return out


def _error_rows(use: str) -> list[int]:
    """Rows of the Jacobian (V then ω) that the used columns of U0 constrain."""
    return ([0, 1, 2] if "P" in use else []) + ([3, 4, 5] if set("sna") & set(use) else [])


def _pose_error(T: np.ndarray, target: np.ndarray, use: str) -> np.ndarray:
    """Position error and orientation error ``½ Σ (x × xd)`` over the used axes, frame 0."""
    parts = []
    if "P" in use:
        parts.append(target[:3, 3] - T[:3, 3])
    axes = ["snaP".index(ch) for ch in use if ch != "P"]
    if axes:
        parts.append(0.5 * sum(np.cross(T[:3, c], target[:3, c]) for c in axes))
    return np.concatenate(parts)
