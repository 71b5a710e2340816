"""Exciting trajectories: finite Fourier series (Swevers et al., 1997), optimised numerically.

The choice of the trajectory decides how well the parameters are identified (guide §3.6.3.1,
remark c): the observation matrix must be well conditioned.  Each joint follows a periodic
motion of fundamental pulsation ``ωf = 2π f`` with N harmonics::

    qj(t)  = qj0 + Σl [ ajl / (ωf l) sin(ωf l t) − bjl / (ωf l) cos(ωf l t) ]
    q̇j(t)  = Σl [ ajl cos(ωf l t) + bjl sin(ωf l t) ]
    q̈j(t)  = Σl ωf l [ −ajl sin(ωf l t) + bjl cos(ωf l t) ]

periodic (the data can be averaged over periods) and with analytic derivatives.
:func:`optimize` searches the coefficients (seeded random search, NumPy only) that lower the
condition number of the observation matrix with unit columns, within bounds on the
amplitudes of q − q0, q̇ and q̈.

Examples
--------
>>> import numpy as np
>>> import symoro as sm
>>> trajectory = fourier(sm.robots.load("rx90"), harmonics=3, frequency=0.2, seed=1)
>>> q, qd, qdd = trajectory.evaluate(np.linspace(0.0, 5.0, 11))
>>> q.shape, bool(np.allclose(q[:, 0], q[:, -1]))     # one period: back to the start
((6, 11), True)
>>> sorted(trajectory.samples(np.zeros(2)))[:3]
['QDP1', 'QDP2', 'QDP3']
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any, Mapping, Sequence

import numpy as np

from symoro.robot import Robot
from symoro.runtime.result import ResultFunction

__all__ = ["FourierTrajectory", "fourier", "optimize", "condition_number"]

Array = np.ndarray


@dataclass(frozen=True)
class FourierTrajectory:
    """A finite Fourier series per joint (see the module).

    Attributes
    ----------
    frequency : float
        The fundamental frequency f in Hz (period 1/f).
    a, b : ndarray
        ``(joints, harmonics)`` coefficients (velocity amplitudes, rad/s or m/s).
    offset : ndarray
        ``q0`` of each joint.
    names : tuple of tuple of str
        Per joint: the names of q, q̇, q̈ in the robot (``th1``, ``QP1``, ``QDP1``).
    """

    frequency: float
    a: Array
    b: Array
    offset: Array
    names: tuple[tuple[str, str, str], ...]

    @property
    def period(self) -> float:
        return 1.0 / self.frequency

    def evaluate(self, t: Any) -> tuple[Array, Array, Array]:
        """``(q, q̇, q̈)``, each ``(joints, len(t))``."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        wf = 2 * np.pi * self.frequency
        harmonics = np.arange(1, self.a.shape[1] + 1)
        phase = wf * harmonics[:, None] * t[None, :]          # (N, T)
        s, c = np.sin(phase), np.cos(phase)
        scale = 1.0 / (wf * harmonics)                          # (N,)
        q = self.offset[:, None] + (self.a * scale) @ s - (self.b * scale) @ c
        qd = self.a @ c + self.b @ s
        qdd = (self.a * wf * harmonics) @ (-s) + (self.b * wf * harmonics) @ c
        return q, qd, qdd

    def samples(self, t: Any) -> dict[str, Array]:
        """The states along the trajectory by the robot's names: q, q̇, q̈ of every joint."""
        q, qd, qdd = self.evaluate(t)
        out = {}
        for k, (nq, nqd, nqdd) in enumerate(self.names):
            out[nq], out[nqd], out[nqdd] = q[k], qd[k], qdd[k]
        return out

    def amplitudes(self, points: int = 400) -> tuple[Array, Array, Array]:
        """Max of ``|q − q0|``, ``|q̇|``, ``|q̈|`` over one period, per joint."""
        q, qd, qdd = self.evaluate(np.linspace(0.0, self.period, points, endpoint=False))
        return (np.max(np.abs(q - self.offset[:, None]), axis=1),
                np.max(np.abs(qd), axis=1), np.max(np.abs(qdd), axis=1))


def _names(robot: Robot) -> tuple[tuple[str, str, str], ...]:
    joints = robot.active_joints if robot.n_loops else robot.moving_joints
    out = []
    for j in joints:
        joint, q = robot.joint(j), robot.frame(j).q
        assert q is not None  # a moving joint
        out.append((q.name, str(joint.QP), str(joint.QDP)))
    return tuple(out)


def fourier(robot: Robot, harmonics: int = 5, frequency: float = 0.1, *,
            amplitude: float = 1.0, offset: Sequence[float] | None = None, seed: int = 0,
            a: Array | None = None, b: Array | None = None) -> FourierTrajectory:
    """A finite Fourier trajectory of the moving (or, for loops, active) joints of ``robot``.

    ``a``, ``b`` given, or drawn at random (seeded) and scaled so that each joint's
    position amplitude ``max |q − q0|`` is ``amplitude``.
    """
    names = _names(robot)
    n = len(names)
    if harmonics < 1 or frequency <= 0:
        raise ValueError("harmonics >= 1 and frequency > 0 are required")
    rng = np.random.default_rng(seed)
    a = rng.normal(size=(n, harmonics)) if a is None else np.asarray(a, dtype=float)
    b = rng.normal(size=(n, harmonics)) if b is None else np.asarray(b, dtype=float)
    if a.shape != (n, harmonics) or b.shape != (n, harmonics):
        raise ValueError(f"a and b must be {(n, harmonics)} (joints × harmonics)")
    q0 = np.zeros(n) if offset is None else np.asarray(offset, dtype=float)
    trajectory = FourierTrajectory(frequency, a, b, q0, names)
    return _scaled(trajectory, np.full(n, amplitude), None, None)


def _scaled(trajectory: FourierTrajectory, position: Array | None, velocity: Array | None,
            acceleration: Array | None) -> FourierTrajectory:
    """The trajectory with each joint's coefficients scaled to meet every bound."""
    q, qd, qdd = trajectory.amplitudes()
    factor = np.full(len(q), np.inf)
    for bound, value in ((position, q), (velocity, qd), (acceleration, qdd)):
        if bound is not None:
            factor = np.minimum(factor, np.asarray(bound) / np.maximum(value, 1e-12))
    factor = np.where(np.isfinite(factor), factor, 1.0)
    return replace(trajectory, a=trajectory.a * factor[:, None],
                   b=trajectory.b * factor[:, None])


def condition_number(model: Any, trajectory: FourierTrajectory, t: Array,
                     values: Mapping[str, float] | None = None, function: Any = None) -> float:
    """The condition number, columns scaled to unit norm, of W stacked along ``t``."""
    f = function or ResultFunction(model, values)
    W = f(trajectory.samples(t)).reshape(-1, model.result.shape[1])
    norms = np.linalg.norm(W, axis=0)
    if np.any(norms == 0):
        return float("inf")
    s = np.linalg.svd(W / norms, compute_uv=False)
    return float(s[0] / s[-1]) if s[-1] > 0 else float("inf")


def optimize(model: Any, trajectory: FourierTrajectory, *, iterations: int = 200,
             points: int = 200, seed: int = 0, step: float = 0.3,
             position: float | Sequence[float] | None = None,
             velocity: float | Sequence[float] | None = None,
             acceleration: float | Sequence[float] | None = None,
             values: Mapping[str, float] | None = None) -> FourierTrajectory:
    """A trajectory of lower condition number (seeded random search, NumPy only).

    Starting from ``trajectory``, each iteration perturbs all the coefficients by a relative
    Gaussian step, rescales them to the bounds (default: the starting amplitudes), and keeps
    the proposal when the condition number of the observation matrix of ``model`` (e.g.
    :func:`symoro.dim`, base parameters) on ``points`` instants of one period decreases;
    the step shrinks when proposals keep failing.
    """
    n = trajectory.a.shape[0]
    start = trajectory.amplitudes()
    bounds = []
    for given, default in ((position, start[0]), (velocity, None), (acceleration, None)):
        bounds.append(None if given is None and default is None else
                      np.broadcast_to(np.asarray(default if given is None else given,
                                                 dtype=float), (n,)))
    t = np.linspace(0.0, trajectory.period, points, endpoint=False)
    f = ResultFunction(model, values)
    best = _scaled(trajectory, *bounds)
    best_value = condition_number(model, best, t, function=f)
    rng = np.random.default_rng(seed)
    failures = 0
    for _ in range(iterations):
        scale = step * (np.abs(best.a).mean() + np.abs(best.b).mean()) / 2
        proposal = replace(best, a=best.a + scale * rng.normal(size=best.a.shape),
                           b=best.b + scale * rng.normal(size=best.b.shape))
        proposal = _scaled(proposal, *bounds)
        value = condition_number(model, proposal, t, function=f)
        if value < best_value:
            best, best_value, failures = proposal, value, 0
        else:
            failures += 1
            if failures >= 20:
                step, failures = step / 2, 0
    return best
