"""matplotlib plots where people would rather look than read equations.

The documentation's Tutorials show them.

* :func:`plot_joints` — joint positions, velocities and accelerations along a trajectory,
  e.g. the motion :func:`~symoro.numeric.simulation.simulate` integrates from the direct
  dynamic model;
* :func:`plot_torques` — joint torques along a trajectory, e.g. the inverse dynamic model
  evaluated by :func:`~symoro.numeric.trajectories.evaluate_along`;
* :func:`plot_energy` — kinetic, potential and total energy, e.g. from
  :func:`~symoro.numeric.simulation.energies` (guide §3.3);
* :func:`plot_workspace` — a slice of the workspace: where a frame's origin goes when two
  joints sweep their range, the other joints fixed.

Every function returns a :class:`matplotlib.figure.Figure` (closed in pyplot, so that a
notebook shows it once, as the cell's value).  The numbers come from :mod:`symoro.numeric`;
its trajectory and simulation helpers (``quintic``, ``evaluate_along``, ``simulate``,
``energies``) can still be imported from here, as the tutorials do.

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

from symoro.numeric.kinematics import FrameKinematics
from symoro.numeric.simulation import energies, simulate
from symoro.numeric.trajectories import evaluate_along, quintic
from symoro.robot import Robot

__all__ = ["plot_joints", "plot_torques", "plot_energy", "plot_workspace",
           # computed by symoro.numeric, importable from here for the tutorials
           "quintic", "evaluate_along", "simulate", "energies"]

Array = np.ndarray


def _names(count: int, names: Sequence[str] | None, prefix: str) -> list[str]:
    return list(names) if names is not None else [f"{prefix}{k + 1}" for k in range(count)]


def _finish(figure: Any) -> Any:
    figure.tight_layout()
    plt.close(figure)  # shown once, as the value of the cell, not again by pyplot
    return figure


def _unit_labels(units: str | Sequence[str] | None) -> tuple[str, str, str]:
    """The axis labels of q, q̇, q̈ with the units of the joints' positions (``"rad"``, ``"m"``,
    one for all or one per joint)."""
    if units is None:
        return "q", "q̇", "q̈"
    kinds = [units] if isinstance(units, str) else list(dict.fromkeys(units))

    def label(symbol: str, per: str) -> str:
        return f"{symbol} [{', '.join(unit + per for unit in kinds)}]"

    return label("q", ""), label("q̇", "/s"), label("q̈", "/s²")


def plot_joints(t: Array, q: Array, qd: Array | None = None, qdd: Array | None = None,
                names: Sequence[str] | None = None, title: str | None = None,
                units: str | Sequence[str] | None = None) -> Any:
    """Joint positions (and velocities, accelerations) against time: one axis each.

    ``q``, ``qd``, ``qdd`` have shape ``(n_joints, len(t))``; ``units`` is the unit of the
    positions, ``"rad"`` or ``"m"``, or one per joint (the velocities and accelerations get
    theirs per second).

    Examples
    --------
    >>> import numpy as np
    >>> t = np.linspace(0, 1, 5)
    >>> figure = plot_joints(t, np.zeros((2, 5)), np.zeros((2, 5)), units=["rad", "m"])
    >>> [ax.get_ylabel() for ax in figure.axes]
    ['q [rad, m]', 'q̇ [rad/s, m/s]']
    """
    symbols = _unit_labels(units)
    series = [(np.atleast_2d(s), label)
              for s, label in zip((q, qd, qdd), symbols, strict=True) if s is not None]
    labels = _names(series[0][0].shape[0], names, "q")
    figure, axes = plt.subplots(len(series), 1, sharex=True,
                                figsize=(7, 2.2 * len(series) + 0.6), squeeze=False)
    for ax, (data, label) in zip(axes[:, 0], series, strict=True):
        for row, name in zip(data, labels, strict=True):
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
    for row, name in zip(data, labels, strict=True):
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


def _grids(robot: Robot, joints: Sequence[str], ranges: Mapping[str, tuple[float, float]] | None,
           samples: int) -> list[np.ndarray]:
    """The values swept for each joint: its range, by default ±π (revolute), ±1 (prismatic)."""
    kinds = {f.q.name: f.sigma for f in robot.frames if f.q is not None}
    grids = []
    for name in joints:
        low, high = (ranges or {}).get(name, (-np.pi, np.pi) if kinds.get(name) == 0
                                       else (-1.0, 1.0))
        grids.append(np.linspace(low, high, samples))
    return grids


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
    kin = FrameKinematics(robot, values or {})
    joints = list(joints or kin.joint_names[:2])
    if len(joints) != 2:
        raise ValueError(f"plot_workspace: choose two joint variables, got {joints}")
    frame = frame if frame is not None else robot.terminal_frames[0]
    if plane not in _PLANES:
        raise ValueError(f"plane must be one of {', '.join(_PLANES)}, got {plane!r}")
    A, B = np.meshgrid(*_grids(robot, joints, ranges, samples), indexing="ij")
    values_q: dict[str, float | np.ndarray] = {n: 0.0 for n in kin.joint_names}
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
