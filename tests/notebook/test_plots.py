"""Plots return Figures; the numeric energies obey the power balance of the IDM."""

import numpy as np
import pytest
from matplotlib.figure import Figure

import symoro as sm
from symoro.notebook.plots import (energies, evaluate_along, plot_energy, plot_joints,
                                   plot_torques, plot_workspace, quintic)


def _trajectory(robot, t, end):
    names = [q.name for q in robot.joint_variables]
    q, qd, qdd = quintic([0.1] * len(names), end, t)
    return names, q, qd, qdd


def test_quintic_rests_at_both_ends():
    t = np.linspace(0.0, 2.0, 401)
    q, qd, qdd = quintic([0.0, 1.0], [1.0, -1.0], t)
    assert np.allclose(q[:, 0], [0, 1]) and np.allclose(q[:, -1], [1, -1])
    assert np.allclose(qd[:, [0, -1]], 0) and np.allclose(qdd[:, [0, -1]], 0)
    assert np.allclose(np.gradient(q, t, axis=1)[:, 1:-1], qd[:, 1:-1], atol=1e-4)


def test_plots_are_figures():
    t = np.linspace(0, 1, 21)
    q, qd, qdd = quintic([0, 0], [1, 2], t)
    assert isinstance(plot_joints(t, q, qd, qdd, names=["a", "b"]), Figure)
    assert len(plot_joints(t, q).axes) == 1
    assert isinstance(plot_torques(t, {"GAM1": q[0], "GAM2": q[1]}), Figure)
    assert isinstance(plot_energy(t, q[0], q[1]), Figure)
    figure = plot_torques(t, q)
    assert [line.get_label() for line in figure.axes[0].lines] == ["GAM1", "GAM2"]


def test_workspace_slice_of_a_planar_arm_is_an_annulus():
    robot = sm.Robot.serial(3, d=[0, 0.5, 0.3])  # frame 3 at the end of link 2
    figure = plot_workspace(robot, joints=["th1", "th2"], frame=3, plane="xy", samples=40)
    points = figure.axes[0].collections[0].get_offsets()
    radius = np.hypot(points[:, 0], points[:, 1])
    assert len(points) == 1600
    assert radius.max() == pytest.approx(0.8, abs=1e-3) and radius.min() >= 0.2 - 1e-9
    assert radius.min() == pytest.approx(0.2, abs=5e-3)


def test_energies_match_the_power_of_the_torques():
    """d(E + U)/dt = Σ Γj q̇j − friction power, with Γ from the symbolic IDM."""
    idm = pytest.importorskip("symoro.dynamics.newton_euler").idm
    robot, values = sm.robots.load("rx90"), sm.robots.values("rx90")
    t = np.linspace(0.0, 1.0, 401)
    names, q, qd, qdd = _trajectory(robot, t, [1.0, -0.5, 0.8, 0.3, 0.6, 1.0])
    E, U = energies(robot, values, dict(zip(names, q)), dict(zip(names, qd)))
    model = idm(robot.subs(values))
    arrays = {**dict(zip(names, q)), **{f"QP{k + 1}": qd[k] for k in range(6)},
              **{f"QDP{k + 1}": qdd[k] for k in range(6)}}
    tau = evaluate_along(model, arrays)
    power = sum(tau[f"GAM{k + 1}"] * qd[k] for k in range(6))
    friction = sum((values[f"FS{k + 1}"] * np.sign(qd[k]) + values[f"FV{k + 1}"] * qd[k]) * qd[k]
                   for k in range(6))
    dH = np.gradient(E + U, t)
    inner = slice(3, -3)
    assert np.max(np.abs(power - friction - dH)[inner]) < 2e-3 * np.max(np.abs(power))
    assert E[0] == pytest.approx(0.0, abs=1e-9) and E.max() > 1.0
    assert isinstance(plot_torques(t, tau), Figure)
    assert isinstance(plot_energy(t, E, U), Figure)


def test_free_motion_from_the_ddm_conserves_energy():
    """No torque, no friction: E + U is constant along the DDM's motion (guide §3.6.1)."""
    robot = sm.robots.load("rx90")
    values = dict(sm.robots.values("rx90"))
    values.update({f"{k}{j}": 0.0 for k in ("FS", "FV") for j in range(1, 7)})
    from symoro.notebook.plots import simulate

    model = sm.ddm(robot.subs(values))
    t = np.linspace(0.0, 0.6, 121)
    q0, qd0 = [0.1, 0.4, -0.3, 0.2, 0.5, -0.1], [0.5, -0.2, 0.3, 1.0, -0.5, 0.8]
    q, qd = simulate(model, q0, qd0, t, substeps=2)
    names = [s.name for s in robot.joint_variables]
    E, U = energies(robot, values, dict(zip(names, q)), dict(zip(names, qd)))
    total = E + U
    assert np.ptp(U) > 1.0  # it really moved under gravity
    assert np.max(np.abs(total - total[0])) < 1e-6 * np.max(np.abs(U))
    figure = plot_joints(t, q, qd, names=names)
    assert isinstance(figure, Figure) and len(figure.axes) == 2


def test_simulation_follows_the_idm():
    """Torques from the IDM along a trajectory, fed to the DDM, give the trajectory back."""
    robot, values = sm.robots.load("rx90"), dict(sm.robots.values("rx90"))
    values.update({f"FS{j}": 0.0 for j in range(1, 7)})  # sign(0) jumps: keep viscous only
    from symoro.notebook.plots import simulate

    numeric = robot.subs(values)
    t = np.linspace(0.0, 0.5, 101)
    names, q, qd, qdd = _trajectory(robot, t, [0.6, -0.4, 0.5, 0.3, 0.4, 0.9])
    end = [0.6, -0.4, 0.5, 0.3, 0.4, 0.9]
    idm = sm.idm(numeric)
    inverse = idm.compile()  # once: the callback runs four times per step

    def torque(time, _q, _qd):  # Γ = IDM(q(t), q̇(t), q̈(t)) on the planned motion
        pq, pqd, pqdd = (a[:, 1] for a in quintic([0.1] * 6, end, np.array([0.0, time, 0.5])))
        state = {**dict(zip(names, pq)), **{f"QP{k + 1}": pqd[k] for k in range(6)},
                 **{f"QDP{k + 1}": pqdd[k] for k in range(6)}}
        tau = inverse(**{s.name: state[s.name] for s in idm.inputs})
        return [float(tau[f"GAM{k + 1}"]) for k in range(6)]

    q_sim, _ = simulate(sm.ddm(numeric), q[:, 0], qd[:, 0], t, torque, substeps=1)
    assert np.max(np.abs(q_sim - q)) < 1e-6
