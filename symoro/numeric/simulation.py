"""Simulation: the direct dynamic model integrated in time, and the energies along a motion.

* :func:`simulate` — classical fourth-order Runge–Kutta on the state (q, q̇) of a direct
  dynamic model (guide §3.6.1: the DDM is what a simulation integrates);
* :func:`energies` — the kinetic and potential energy of every link along a trajectory (guide
  §3.3), computed from the numeric frames only, so that it checks the symbolic models from
  outside (``E = ½ q̇ᵀ A q̇``, ``d(E + U)/dt = Σ Γj q̇j`` minus friction).

Examples
--------
>>> import numpy as np
>>> import symoro as sm
>>> arm = sm.Robot.serial(1, d=[0]).subs({"M1": 2.0, "MX1": 1.0, "MY1": 0.0, "MZ1": 0.0,
...     "XX1": 0.0, "XY1": 0.0, "XZ1": 0.0, "YY1": 0.0, "YZ1": 0.0, "ZZ1": 1.0, "IA1": 0.0})
>>> E, U = energies(arm, {"G1": 0.0, "G2": 0.0, "G3": -9.81}, {"th1": np.zeros(3)},
...                 {"th1": np.array([0.0, 1.0, 2.0])})
>>> E.round(9).tolist(), U.tolist()      # ½ ZZ1 q̇²; turning about the vertical: U = 0
([0.0, 0.5, 2.0], [0.0, 0.0, 0.0])
"""

from __future__ import annotations

from typing import Any, Mapping, Sequence

import numpy as np

from symoro.core.model import Model
from symoro.numeric.kinematics import FrameKinematics
from symoro.robot import Robot, indexed_name
from symoro.runtime.values import MissingValueError
from symoro.runtime.values import number as as_number

__all__ = ["simulate", "energies"]

Array = np.ndarray


def simulate(model: Model, q0: Sequence[float], qd0: Sequence[float], t: Array,
             torque: Any = None, values: Mapping[str, float] | None = None,
             substeps: int = 1, backend: str = "numpy") -> tuple[Array, Array]:
    """Integrate a direct dynamic model (outputs ``QDPj``, e.g. :func:`symoro.ddm`) in time.

    Classical fourth-order Runge–Kutta on the state (q, q̇), ``substeps`` steps per interval
    of ``t``; the model is compiled once, by ``backend`` (:meth:`symoro.Model.compile`:
    ``"numpy"``, or ``"c"`` for the C batch library, faster per step).  ``torque(t, q, qd)``
    returns the torques Γ as a sequence (one per moving joint; default: zero), ``values``
    any other input of the model.
    Returns ``(q, qd)`` of shape ``(n, len(t))`` (guide §3.6.1: simulation).

    >>> import symoro as sm
    >>> pendulum = sm.Robot.serial(1, d=[0]).subs({"M1": 1.0, "MX1": 1.0, "MY1": 0.0,
    ...     "MZ1": 0.0, "ZZ1": 1.0, "IA1": 0.0, "FS1": 0.0, "FV1": 0.0, "CZ1": 0.0,
    ...     "G3": 0.0, "XX1": 0.0, "XY1": 0.0, "XZ1": 0.0, "YY1": 0.0, "YZ1": 0.0,
    ...     "FX1": 0.0, "FY1": 0.0, "FZ1": 0.0, "CX1": 0.0, "CY1": 0.0})
    >>> q, qd = simulate(sm.ddm(pendulum), [0.0], [1.0], np.linspace(0.0, 2.0, 11))
    >>> round(float(q[0, -1]), 9), round(float(qd[0, -1]), 9)   # free rotation at 1 rad/s
    (2.0, 1.0)
    """
    robot = model.robot
    function = model.compile(backend=backend)  # type: ignore[call-overload]
    joints = robot.moving_joints
    q_names = [robot.frame(j).q.name for j in joints]
    qp_names = [indexed_name("QP", j, wide=robot.wide) for j in joints]
    gam_names = [indexed_name("GAM", j, wide=robot.wide) for j in joints]
    qdd_names = [indexed_name("QDP", j, wide=robot.wide) for j in joints]
    inputs = [s.name for s in model.inputs]
    fixed = dict(values or {})
    unknown = [n for n in inputs if n not in fixed and n not in q_names + qp_names + gam_names]
    if unknown:
        raise MissingValueError(f"simulate: no value for {', '.join(unknown)}")

    def acceleration(time_: float, q: Array, qd: Array) -> Array:
        gam = np.zeros(len(joints)) if torque is None else np.asarray(torque(time_, q, qd),
                                                                      dtype=float)
        if gam.shape != (len(joints),):
            raise ValueError(f"simulate: torque(t, q, qd) must give {len(joints)} values, "
                             f"got shape {gam.shape}")
        given = dict(fixed)
        given.update(zip(q_names, q, strict=True))
        given.update(zip(qp_names, qd, strict=True))
        given.update(zip(gam_names, gam, strict=True))
        out = function(**{n: given[n] for n in inputs})
        return np.array([float(out[n]) if n in out else 0.0 for n in qdd_names])

    t = np.asarray(t, dtype=float)
    q = np.zeros((len(joints), len(t)))
    qd = np.zeros_like(q)
    q[:, 0], qd[:, 0] = q0, qd0
    x, v = q[:, 0].copy(), qd[:, 0].copy()
    for k in range(1, len(t)):
        h = (t[k] - t[k - 1]) / substeps
        time_ = t[k - 1]
        for _ in range(substeps):
            a1 = acceleration(time_, x, v)
            a2 = acceleration(time_ + h / 2, x + h / 2 * v, v + h / 2 * a1)
            a3 = acceleration(time_ + h / 2, x + h / 2 * (v + h / 2 * a1), v + h / 2 * a2)
            a4 = acceleration(time_ + h, x + h * (v + h / 2 * a2), v + h * a3)
            x = x + h * v + h * h / 6 * (a1 + a2 + a3)
            v = v + h / 6 * (a1 + 2 * a2 + 2 * a3 + a4)
            time_ += h
        q[:, k], qd[:, k] = x, v
    return q, qd


def _skew_vee(M: Array) -> Array:
    return 0.5 * np.stack([M[..., 2, 1] - M[..., 1, 2], M[..., 0, 2] - M[..., 2, 0],
                           M[..., 1, 0] - M[..., 0, 1]], axis=-1)


def energies(robot: Robot, values: Mapping[str, float], q: Mapping[str, Array],
             qd: Mapping[str, Array], step: float = 1e-6) -> tuple[Array, Array]:
    """Kinetic and potential energy of a fixed-base robot along a trajectory (guide §3.3).

    For link j, with velocities in frame j (``jVj`` of the origin, ``jωj``) and the
    parameters about Oj: ``E_j = ½ M V² + V·(ω × MS) + ½ ωᵀ J ω`` plus the rotor
    ``½ IA q̇j²``; ``U_j = -Gᵀ (M 0Pj + 0Rj MS)``.  The frame velocities come from the
    compiled transforms by a central difference along q̇ (a check independent of the
    symbolic models: ``E = ½ q̇ᵀ A q̇``).

    ``q`` and ``qd`` map joint names to arrays (all the same shape); ``values`` gives the
    dynamic parameters and the gravity.  Returns ``(kinetic, potential)``.
    """
    if robot.has_moving_base:
        raise ValueError("energies: fixed-base robots only (link 0 does not move here)")
    kin = FrameKinematics(robot, values)
    Zi = np.linalg.inv(kin.Z)

    def base_frames(offset: float) -> Array:
        moved = {n: np.asarray(q[n]) + offset * np.asarray(qd.get(n, 0.0)) for n in q}
        return Zi @ kin.world(moved)

    T, Tp, Tm = base_frames(0.0), base_frames(step), base_frames(-step)
    Td = (Tp - Tm) / (2 * step)

    def number(expr: Any) -> float:
        return as_number(expr, values, "energies")

    G = np.array([number(g) for g in robot.G])
    shape = T.shape[:-3]
    kinetic, potential = np.zeros(shape), np.zeros(shape)
    for link in robot.links:
        j = link.j
        R, p = T[..., j, :3, :3], T[..., j, :3, 3]
        Rt = np.swapaxes(R, -1, -2)
        w = _skew_vee(Rt @ Td[..., j, :3, :3])
        v = (Rt @ Td[..., j, :3, 3][..., None])[..., 0]
        M = number(link.M)
        MS = np.array([number(link.MX), number(link.MY), number(link.MZ)])
        J = np.array([[number(link.XX), number(link.XY), number(link.XZ)],
                      [number(link.XY), number(link.YY), number(link.YZ)],
                      [number(link.XZ), number(link.YZ), number(link.ZZ)]])
        kinetic += (0.5 * M * np.sum(v * v, axis=-1) + np.sum(v * np.cross(w, MS), axis=-1)
                    + 0.5 * np.einsum("...i,ij,...j->...", w, J, w))
        joint = robot.frame(j).q
        if joint is not None and joint.name in qd:
            kinetic += 0.5 * number(link.IA) * np.asarray(qd[joint.name]) ** 2
        potential -= M * (p @ G) + (R @ MS) @ G
    return kinetic, potential
