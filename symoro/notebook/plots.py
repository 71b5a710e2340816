"""matplotlib plots where people would rather look than read equations (SPEC §6).

* :func:`plot_joints` — joint positions, velocities and accelerations along a trajectory,
  e.g. the motion :func:`simulate` integrates from the direct dynamic model;
* :func:`plot_torques` — joint torques along a trajectory, e.g. the inverse dynamic model
  evaluated by :func:`evaluate_along`;
* :func:`plot_energy` — kinetic, potential and total energy, e.g. from :func:`energies`
  (the kinetic and potential energy of guide §3.3, computed numerically from the frames);
* :func:`plot_workspace` — a slice of the workspace: where a frame's origin goes when two
  joints sweep their range, the other joints fixed.

Every function returns a :class:`matplotlib.figure.Figure` (closed in pyplot, so that a
notebook shows it once, as the cell's value).  :func:`quintic` makes the smooth
point-to-point trajectories the examples use.

Examples
--------
>>> import numpy as np
>>> t = np.linspace(0.0, 1.0, 51)
>>> q, qd, qdd = quintic([0.0, 0.0], [1.0, -0.5], t)
>>> figure = plot_joints(t, q, qd, qdd, names=["th1", "th2"])
>>> type(figure).__name__, len(figure.axes)
('Figure', 3)
"""

from __future__ import annotations

from typing import Any, Mapping, Sequence

import matplotlib.pyplot as plt
import numpy as np

from symoro.robot import Robot

__all__ = ["quintic", "evaluate_along", "simulate", "energies", "plot_joints",
           "plot_torques", "plot_energy", "plot_workspace"]

Array = np.ndarray


def quintic(q0: Sequence[float], q1: Sequence[float], t: Array,
            ) -> tuple[Array, Array, Array]:
    """A fifth-degree point-to-point motion, at rest at both ends (guide §6, trajectories).

    Returns ``(q, qd, qdd)``, each of shape ``(len(q0), len(t))``.

    >>> q, qd, qdd = quintic([0.0], [2.0], np.array([0.0, 0.5, 1.0]))
    >>> q.round(6).tolist(), qd[0, [0, -1]].tolist()
    ([[0.0, 1.0, 2.0]], [0.0, 0.0])
    """
    t = np.asarray(t, dtype=float)
    duration = t[-1] - t[0]
    s = (t - t[0]) / duration
    r = 10 * s**3 - 15 * s**4 + 6 * s**5
    rd = (30 * s**2 - 60 * s**3 + 30 * s**4) / duration
    rdd = (60 * s - 180 * s**2 + 120 * s**3) / duration**2
    delta = (np.asarray(q1, dtype=float) - np.asarray(q0, dtype=float))[:, None]
    return (np.asarray(q0, dtype=float)[:, None] + delta * r, delta * rd, delta * rdd)


def evaluate_along(model: Any, values: Mapping[str, Any]) -> dict[str, Array]:
    """The outputs of a model along a trajectory: arrays in ``values`` broadcast.

    ``values`` holds every input of the model (parameters as numbers, joint variables and
    their derivatives as arrays); the model is compiled once.

    >>> import symoro as sm
    >>> model = sm.transform(sm.Robot.serial(1, d=[1.0]), 0, 1)
    >>> evaluate_along(model, {"th1": np.array([0.0, np.pi / 2])})["T0_1_11"].round(6)
    array([1., 0.])
    """
    function = model.compile()
    names = [s.name for s in model.inputs]
    missing = [n for n in names if n not in values]
    if missing:
        raise KeyError(f"{model.name}: missing value(s) for {', '.join(missing)}")
    outputs = function(**{n: values[n] for n in names})
    shape = np.broadcast(*[np.asarray(values[n]) for n in names]).shape if names else ()
    return {k: np.broadcast_to(np.asarray(v, dtype=float), shape) for k, v in outputs.items()}


def simulate(model: Any, q0: Sequence[float], qd0: Sequence[float], t: Array,
             torque: Any = None, values: Mapping[str, float] | None = None,
             substeps: int = 1) -> tuple[Array, Array]:
    """Integrate a direct dynamic model (outputs ``QDPj``, e.g. :func:`symoro.ddm`) in time.

    Classical fourth-order Runge–Kutta on the state (q, q̇), ``substeps`` steps per interval
    of ``t``; the model is compiled once.  ``torque(t, q, qd)`` returns the torques Γ as a
    sequence (one per moving joint; default: zero), ``values`` any other input of the model.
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
    from symoro.robot import indexed_name

    robot = model.robot
    function = model.compile()
    joints = robot.moving_joints
    q_names = [robot.frame(j).q.name for j in joints]
    qp_names = [indexed_name("QP", j, wide=robot.wide) for j in joints]
    gam_names = [indexed_name("GAM", j, wide=robot.wide) for j in joints]
    qdd_names = [indexed_name("QDP", j, wide=robot.wide) for j in joints]
    inputs = [s.name for s in model.inputs]
    fixed = dict(values or {})
    unknown = [n for n in inputs if n not in fixed and n not in q_names + qp_names + gam_names]
    if unknown:
        raise KeyError(f"simulate: no value for {', '.join(unknown)}")

    def acceleration(time_: float, q: Array, qd: Array) -> Array:
        gam = np.zeros(len(joints)) if torque is None else np.asarray(torque(time_, q, qd),
                                                                      dtype=float)
        given = dict(fixed)
        given.update(zip(q_names, q))
        given.update(zip(qp_names, qd))
        given.update(zip(gam_names, gam))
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
    from symoro.notebook.viewer import FrameKinematics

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
        from symoro.notebook.viewer import _float

        return _float(expr, values, "energies")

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
        qname = robot.frame(j).q.name if robot.frame(j).q is not None else None
        if qname is not None and qname in qd:
            kinetic += 0.5 * number(link.IA) * np.asarray(qd[qname]) ** 2
        potential -= M * (p @ G) + (R @ MS) @ G
    return kinetic, potential


def _names(count: int, names: Sequence[str] | None, prefix: str) -> list[str]:
    return list(names) if names is not None else [f"{prefix}{k + 1}" for k in range(count)]


def _finish(figure: Any) -> Any:
    figure.tight_layout()
    plt.close(figure)  # shown once, as the value of the cell, not again by pyplot
    return figure


def plot_joints(t: Array, q: Array, qd: Array | None = None, qdd: Array | None = None,
                names: Sequence[str] | None = None, title: str | None = None) -> Any:
    """Joint positions (and velocities, accelerations) against time: one axis each.

    ``q``, ``qd``, ``qdd`` have shape ``(n_joints, len(t))``.
    """
    series = [(q, "q"), (qd, "q̇"), (qdd, "q̈")]
    series = [(np.atleast_2d(s), label) for s, label in series if s is not None]
    labels = _names(series[0][0].shape[0], names, "q")
    figure, axes = plt.subplots(len(series), 1, sharex=True,
                                figsize=(7, 2.2 * len(series) + 0.6), squeeze=False)
    for ax, (data, label) in zip(axes[:, 0], series):
        for row, name in zip(data, labels):
            ax.plot(t, row, label=name)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[0, 0].legend(loc="best", fontsize="small", ncol=min(len(labels), 6))
    axes[-1, 0].set_xlabel("t [s]")
    if title:
        axes[0, 0].set_title(title)
    return _finish(figure)


def plot_torques(t: Array, torques: Array | Mapping[str, Array],
                 names: Sequence[str] | None = None, title: str = "Joint torques") -> Any:
    """Joint torques (or forces) against time; ``torques`` is an array (n, len(t)) or a
    mapping name -> array (e.g. the result of :func:`evaluate_along` on an IDM)."""
    if isinstance(torques, Mapping):
        names = list(torques) if names is None else names
        data = np.array([np.broadcast_to(torques[n], np.shape(t)) for n in names])
    else:
        data = np.atleast_2d(np.asarray(torques, dtype=float))
    labels = _names(data.shape[0], names, "GAM")
    figure, ax = plt.subplots(figsize=(7, 3.4))
    for row, name in zip(data, labels):
        ax.plot(t, row, label=name)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("Γ [N·m or N]")
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize="small", ncol=min(len(labels), 6))
    return _finish(figure)


def plot_energy(t: Array, kinetic: Array | None = None, potential: Array | None = None,
                title: str = "Energy") -> Any:
    """Kinetic, potential and (when both are given) total energy against time."""
    figure, ax = plt.subplots(figsize=(7, 3.2))
    if kinetic is not None:
        ax.plot(t, kinetic, label="kinetic E")
    if potential is not None:
        ax.plot(t, potential, label="potential U")
    if kinetic is not None and potential is not None:
        ax.plot(t, np.asarray(kinetic) + np.asarray(potential), "k--", label="E + U")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("J")
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize="small")
    return _finish(figure)


_PLANES = {"xy": (0, 1), "xz": (0, 2), "yz": (1, 2)}


def plot_workspace(robot: Robot, values: Mapping[str, float] | None = None,
                   joints: Sequence[str] | None = None, *, frame: int | None = None,
                   plane: str = "xz", q: Mapping[str, float] | None = None,
                   ranges: Mapping[str, tuple[float, float]] | None = None,
                   samples: int = 80, title: str | None = None) -> Any:
    """A workspace slice: the origin of ``frame`` as two joints sweep their range.

    Parameters
    ----------
    robot, values
        The robot and numbers for its geometric parameters.
    joints
        The two joint variables that move (default: the first two).
    frame
        The frame whose origin is drawn (default: the first terminal frame).
    plane
        ``"xz"``, ``"xy"`` or ``"yz"`` of the world frame.
    q
        Values of the other joint variables (default 0).
    ranges
        ``{name: (low, high)}``; default ±π for revolute joints, ±1 for prismatic ones.
    """
    from symoro.notebook.viewer import FrameKinematics

    kin = FrameKinematics(robot, values or {})
    joints = list(joints or kin.joint_names[:2])
    if len(joints) != 2:
        raise ValueError(f"plot_workspace: choose two joint variables, got {joints}")
    frame = frame if frame is not None else robot.terminal_frames[0]
    if plane not in _PLANES:
        raise ValueError(f"plane must be one of {', '.join(_PLANES)}, got {plane!r}")
    kinds = {f.q.name: f.sigma for f in robot.frames if f.q is not None}
    grids = []
    for name in joints:
        low, high = (ranges or {}).get(name, (-np.pi, np.pi) if kinds.get(name) == 0
                                       else (-1.0, 1.0))
        grids.append(np.linspace(low, high, samples))
    A, B = np.meshgrid(*grids, indexing="ij")
    values_q = {n: 0.0 for n in kin.joint_names}
    values_q.update(q or {})
    values_q[joints[0]], values_q[joints[1]] = A.ravel(), B.ravel()
    points = kin.world(values_q)[..., frame, :3, 3]
    a, b = _PLANES[plane]
    figure, ax = plt.subplots(figsize=(5.5, 5))
    ax.scatter(points[:, a], points[:, b], s=2, c=A.ravel(), cmap="viridis", alpha=0.6)
    base = kin.world({n: np.asarray(v).ravel()[0] if np.ndim(v) else v
                      for n, v in {**values_q, joints[0]: 0.0, joints[1]: 0.0}.items()})
    chain = [0] + list(robot.chain(frame))
    ax.plot(base[chain, a, 3], base[chain, b, 3], "o-", color="0.2", lw=2,
            label=f"frames 0..{frame} at {joints[0]} = {joints[1]} = 0")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel(f"{plane[0]} [m]")
    ax.set_ylabel(f"{plane[1]} [m]")
    ax.set_title(title or f"{robot.name}: origin of frame {frame}, {joints[0]} and "
                          f"{joints[1]} swept")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize="small")
    return _finish(figure)
