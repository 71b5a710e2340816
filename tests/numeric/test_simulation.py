"""Trajectories and simulation: quintic motions, models along them, the DDM integrated, energies.

The energies come from the numeric frames only, so they check the symbolic dynamic models from
outside: the power balance of the IDM and the energy conservation of a free DDM motion.
"""

import numpy as np
import pytest

import symoro as sm
from symoro.numeric import energies, evaluate_along, quintic, simulate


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


def test_evaluate_along_broadcasts_and_names_missing_inputs():
    model = sm.fast_dgm(sm.robots.load("planar2r"))
    values = sm.robots.values("planar2r")
    th = np.linspace(0, 1, 6)
    out = evaluate_along(model, {**values, "th1": th, "th2": 0.2})
    assert all(np.shape(v) == (6,) for v in out.values())
    for k in (0, 5):
        one = model.evaluate({**values, "th1": th[k], "th2": 0.2})
        assert {n: float(v[k]) for n, v in out.items()} == pytest.approx(one, abs=1e-15)
    with pytest.raises(KeyError, match="missing input value.*th2"):
        evaluate_along(model, {**values, "th1": th})


def test_energies_match_the_power_of_the_torques():
    """d(E + U)/dt = Σ Γj q̇j − friction power, with Γ from the symbolic IDM."""
    robot, values = sm.robots.load("rx90"), sm.robots.values("rx90")
    t = np.linspace(0.0, 1.0, 401)
    names, q, qd, qdd = _trajectory(robot, t, [1.0, -0.5, 0.8, 0.3, 0.6, 1.0])
    E, U = energies(robot, values, dict(zip(names, q, strict=True)),
                    dict(zip(names, qd, strict=True)))
    model = sm.idm(robot.subs(values))
    arrays = {**dict(zip(names, q, strict=True)), **{f"QP{k + 1}": qd[k] for k in range(6)},
              **{f"QDP{k + 1}": qdd[k] for k in range(6)}}
    tau = evaluate_along(model, arrays)
    power = sum(tau[f"GAM{k + 1}"] * qd[k] for k in range(6))
    friction = sum((values[f"FS{k + 1}"] * np.sign(qd[k]) + values[f"FV{k + 1}"] * qd[k]) * qd[k]
                   for k in range(6))
    dH = np.gradient(E + U, t)
    inner = slice(3, -3)
    assert np.max(np.abs(power - friction - dH)[inner]) < 2e-3 * np.max(np.abs(power))
    assert E[0] == pytest.approx(0.0, abs=1e-9) and E.max() > 1.0


def test_kinetic_energy_is_half_qdot_a_qdot():
    """E = ½ q̇ᵀ A q̇ with A the symbolic inertia matrix (composite links)."""
    robot, values = sm.robots.load("rx90"), sm.robots.values("rx90")
    rng = np.random.default_rng(8)
    names = [q.name for q in robot.joint_variables]
    q, qd = rng.uniform(-1, 1, 6), rng.uniform(-1, 1, 6)
    E, _ = energies(robot, values, dict(zip(names, q, strict=True)),
                    dict(zip(names, qd, strict=True)))
    A = sm.inertia_matrix(robot).numeric({**values, **dict(zip(names, q, strict=True))})
    assert float(E) == pytest.approx(0.5 * qd @ A @ qd, rel=1e-7)


def test_free_motion_from_the_ddm_conserves_energy():
    """No torque, no friction: E + U is constant along the DDM's motion (guide §3.6.1)."""
    robot = sm.robots.load("rx90")
    values = dict(sm.robots.values("rx90"))
    values.update({f"{k}{j}": 0.0 for k in ("FS", "FV") for j in range(1, 7)})
    model = sm.ddm(robot.subs(values))
    t = np.linspace(0.0, 0.6, 121)
    q0, qd0 = [0.1, 0.4, -0.3, 0.2, 0.5, -0.1], [0.5, -0.2, 0.3, 1.0, -0.5, 0.8]
    q, qd = simulate(model, q0, qd0, t, substeps=2)
    names = [s.name for s in robot.joint_variables]
    E, U = energies(robot, values, dict(zip(names, q, strict=True)),
                    dict(zip(names, qd, strict=True)))
    total = E + U
    assert np.ptp(U) > 1.0  # it really moved under gravity
    assert np.max(np.abs(total - total[0])) < 1e-6 * np.max(np.abs(U))


def test_simulation_follows_the_idm():
    """Torques from the IDM along a trajectory, fed to the DDM, give the trajectory back."""
    robot, values = sm.robots.load("rx90"), dict(sm.robots.values("rx90"))
    values.update({f"FS{j}": 0.0 for j in range(1, 7)})  # sign(0) jumps: keep viscous only
    numeric = robot.subs(values)
    t = np.linspace(0.0, 0.5, 101)
    end = [0.6, -0.4, 0.5, 0.3, 0.4, 0.9]
    names, q, qd, qdd = _trajectory(robot, t, end)
    idm = sm.idm(numeric)
    inverse = idm.compile()  # once: the callback runs four times per step

    def torque(time, _q, _qd):  # Γ = IDM(q(t), q̇(t), q̈(t)) on the planned motion
        pq, pqd, pqdd = (a[:, 1] for a in quintic([0.1] * 6, end, np.array([0.0, time, 0.5])))
        state = {**dict(zip(names, pq, strict=True)), **{f"QP{k + 1}": pqd[k] for k in range(6)},
                 **{f"QDP{k + 1}": pqdd[k] for k in range(6)}}
        tau = inverse(**{s.name: state[s.name] for s in idm.inputs})
        return [float(tau[f"GAM{k + 1}"]) for k in range(6)]

    q_sim, _ = simulate(sm.ddm(numeric), q[:, 0], qd[:, 0], t, torque, substeps=1)
    assert np.max(np.abs(q_sim - q)) < 1e-6


def test_simulate_names_a_missing_parameter():
    with pytest.raises(KeyError, match="^simulate: no value for CZ1, FS1, FV1, IA1, ZZ1$"):
        simulate(sm.ddm(sm.Robot.serial(1)), [0.0], [0.0], np.linspace(0, 1, 3))


def test_simulate_checks_the_torques_it_is_given():
    model = sm.ddm(sm.Robot.serial(2, d=[0, 1]))
    state = {"th1", "th2", "QP1", "QP2", "GAM1", "GAM2"}
    values = {s.name: 1.0 for s in model.inputs if s.name not in state}
    with pytest.raises(ValueError, match="torque\\(t, q, qd\\) must give 2 values, got shape"):
        simulate(model, [0.0, 0.0], [0.0, 0.0], np.linspace(0, 1, 3), values=values,
                 torque=lambda t, q, qd: [1.0])


def test_the_c_backend_integrates_the_same_motion(c_compiler):
    robot = sm.robots.load("rx90").subs(sm.robots.values("rx90"))
    for j in range(1, 7):
        robot = robot.replace_link(j, FS=0, FV=0, FX=0, FY=0, FZ=0, CX=0, CY=0, CZ=0)
    ddm = sm.ddm(robot)
    t = np.linspace(0.0, 0.2, 11)
    q0 = [0.3, -0.5, 0.8, 0.2, 0.6, -0.4]
    by_numpy = simulate(ddm, q0, [0.0] * 6, t, substeps=2)
    by_c = simulate(ddm, q0, [0.0] * 6, t, substeps=2, backend="c")
    for a, b in zip(by_numpy, by_c, strict=True):
        assert np.abs(b - a).max() <= 1e-12 * max(1.0, np.abs(a).max())
    assert np.abs(by_c[0][:, -1] - q0).max() > 1e-3  # it fell: not a motion of rest
