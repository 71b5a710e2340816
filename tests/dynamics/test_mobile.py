"""Wheeled mobile robots (seed §IV-E): constraints, projection, no slip, a straight path.

References are the tests' own: the wheels' contact velocities and accelerations from
Pinocchio's kinematics of the free-flyer twin restricted to a planar motion, the constraint
matrix W from its joint Jacobians, G by finite differences of the least-squares solution of
``W q̇ = 0`` for the dependent velocities, and the tree's generalised forces from ``rnea``.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
import sympy
from dyn_reference import relative_error
from moving_reference import (
    FreeFlyer,
    constraint_matrix,
    contact_accelerations,
    contact_velocities,
    planar_columns,
    planar_state,
)

import symoro as sm
from symoro.dynamics.floating import base_wrench
from symoro.dynamics.mobile import mobile_ccg, mobile_ddm, mobile_idm, mobile_inertia_matrix

NAMES = ["mobile", "mobilearm"]
_CACHE: dict = {}


def setup(name: str):
    """The numeric robot, its Pinocchio twin, wheel radii, and compiled models."""
    if name not in _CACHE:
        values = sm.robots.values(name)
        robot = sm.robots.load(name).subs(values)
        models = {kind: builder(robot) for kind, builder in (
            ("jac", sm.mobile_jacobian), ("idm", mobile_idm), ("ddm", mobile_ddm),
            ("inm", mobile_inertia_matrix), ("ccg", mobile_ccg),
            ("posture", sm.posture_kinematics))}
        compiled = {kind: (m, m.compile()) for kind, m in models.items()}
        wheels = {w.joint: float(w.radius) for w in sm.wheels(robot)}
        ff = FreeFlyer(robot)
        ff.model.gravity = pin.Motion(np.array([float(g) for g in robot.G]), np.zeros(3))
        _CACHE[name] = (robot, ff, wheels, compiled, float(values["RW"]))
    return _CACHE[name]


def call(compiled, kind: str, values: dict) -> dict:
    model, f = compiled[kind]
    out = f(**{s.name: values[s.name] for s in model.inputs})
    return {k: float(np.asarray(v)) for k, v in out.items()}


def random_values(rng, robot: sm.Robot) -> dict:
    values = {robot.frame(j).q.name: float(rng.uniform(-np.pi, np.pi))
              for j in robot.moving_joints}
    for a in robot.active_joints:
        joint = robot.joint(a)
        values[joint.QP.name] = float(rng.uniform(-2, 2))
        values[joint.QDP.name] = float(rng.uniform(-2, 2))
        values[joint.GAM.name] = float(rng.uniform(-2, 2))
    return values


def full_state(robot, compiled, values: dict) -> dict:
    """The dependent velocities and accelerations added (symoro's mobile_jacobian)."""
    out = call(compiled, "jac", values)
    state = dict(values)
    for key in ("VX", "VY", "WZ", "VPX", "VPY", "WPZ"):
        state[key] = out.get(key, 0.0)
    for j in robot.moving_joints:
        joint = robot.joint(j)
        for symbol in (joint.QP, joint.QDP):
            state.setdefault(symbol.name, out.get(symbol.name, 0.0))
    return state


def test_the_wheels_of_the_samples():
    wheels = sm.wheels(sm.robots.load("mobile"))
    assert [(w.joint, w.kind, w.steering) for w in wheels] == [
        (2, "fixed", None), (3, "fixed", None), (4, "castor", 1)]
    assert all(w.radius == sympy.Symbol("RW", real=True) for w in wheels)
    arm = sm.wheels(sm.robots.load("mobilearm"))
    assert [(w.joint, w.kind, w.steering) for w in arm] == [
        (1, "fixed", None), (2, "fixed", None), (4, "castor", 3)]   # the arm is no wheel


@pytest.mark.parametrize("name", NAMES)
def test_the_contact_points_do_not_move(name):
    """Velocities (no sliding, no slipping) and their derivative along the motion."""
    robot, ff, wheels, compiled, height = setup(name)
    rng = np.random.default_rng(1)
    for _ in range(4):
        state = full_state(robot, compiled, random_values(rng, robot))
        posture = tuple(rng.uniform(-2, 2, 3))
        q, v = planar_state(ff, state, posture, height)
        np.testing.assert_allclose(contact_velocities(ff, q, v, wheels), 0, atol=1e-12)
        w, vel = np.array([0, 0, state["WZ"]]), np.array([state["VX"], state["VY"], 0])
        base = np.concatenate([[state["VPX"], state["VPY"], 0] - np.cross(w, vel),
                               [0, 0, state["WPZ"]]])
        a = np.concatenate([base, ff.joint_vector(state, "QDP")])
        udot = contact_accelerations(ff, q, v, a, wheels)
        np.testing.assert_allclose(udot[:, :2], 0, atol=1e-11)


def _numeric_g(ff: FreeFlyer, robot: sm.Robot, q, wheels) -> np.ndarray:
    """G = ∂q̇/∂q̇a by finite differences of the least-squares solution of W q̇ = 0."""
    W = constraint_matrix(ff, q, wheels)
    coordinates = ["VX", "VY", "WZ", *robot.moving_joints]
    active = [coordinates.index(a) for a in robot.active_joints]
    dependent = [c for c in range(len(coordinates)) if c not in active]

    def solve(qa: np.ndarray) -> np.ndarray:
        x, *_ = np.linalg.lstsq(W[:, dependent], -W[:, active] @ qa, rcond=None)
        full = np.zeros(len(coordinates))
        full[dependent], full[active] = x, qa
        return full

    h = 1e-6
    zero = solve(np.zeros(len(active)))
    return np.array([(solve(h * e) - zero) / h for e in np.eye(len(active))]).T


@pytest.mark.parametrize("name", NAMES)
def test_projected_torques_equal_the_virtual_work(name):
    """Γa = Gᵀ Γ with G from finite differences and Γ the tree's generalised forces (rnea,
    the base wrench along VX, VY, WZ, friction added)."""
    robot, ff, wheels, compiled, height = setup(name)
    rng = np.random.default_rng(2)
    for _ in range(4):
        values = random_values(rng, robot)
        state = full_state(robot, compiled, values)
        q, v = planar_state(ff, state, tuple(rng.uniform(-2, 2, 3)), height)
        w, vel = np.array([0, 0, state["WZ"]]), np.array([state["VX"], state["VY"], 0])
        base = np.concatenate([[state["VPX"], state["VPY"], 0] - np.cross(w, vel),
                               [0, 0, state["WPZ"]]])
        a = np.concatenate([base, ff.joint_vector(state, "QDP")])
        tau = pin.rnea(ff.model, ff.data, q, v, a, ff.fext())[planar_columns(ff)]
        tau[3:] += ff.friction(state)
        G = _numeric_g(ff, robot, q, wheels)
        expected = G.T @ tau
        out = call(compiled, "idm", values)
        got = [out[f"GAM{a}"] for a in robot.active_joints]
        assert relative_error(got, expected) < 1e-7
        # and the symbolic G is that matrix
        jac = compiled["jac"][0]
        numeric = jac.numeric({s.name: values[s.name] for s in jac.inputs})
        np.testing.assert_allclose(numeric, G, atol=1e-7)


@pytest.mark.parametrize("name", NAMES)
def test_ddm_inverts_idm_and_a_qdd_plus_h(name):
    robot, ff, wheels, compiled, height = setup(name)
    rng = np.random.default_rng(3)
    active = robot.active_joints
    for _ in range(3):
        values = random_values(rng, robot)
        qdd = call(compiled, "ddm", values)
        values.update({f"QDP{a}": qdd[f"QDP{a}"] for a in active})
        gam = call(compiled, "idm", values)
        assert relative_error([gam[f"GAM{a}"] for a in active],
                              [values[f"GAM{a}"] for a in active]) < 1e-9
        A = compiled["inm"][0].numeric({s.name: values[s.name] for s in compiled["inm"][0].inputs})
        H = call(compiled, "ccg", values)
        x = np.array([values[f"QDP{a}"] for a in active])
        assert relative_error(A @ x + [H[f"H{a}"] for a in active],
                              [values[f"GAM{a}"] for a in active]) < 1e-9
        assert np.all(np.linalg.eigvalsh(A) > 0)


def simulate(name: str, torques, steps: int, dt: float, start: dict | None = None):
    """RK4 of the mobile DDM: posture (x, y, θ), every joint position, the actuated velocities.
    Returns the states (dicts) visited."""
    robot, ff, wheels, compiled, height = setup(name)
    active = list(robot.active_joints)
    joints = list(robot.moving_joints)
    qn = {j: robot.frame(j).q.name for j in joints}

    def rates(s):
        values = {qn[j]: s["q"][n] for n, j in enumerate(joints)}
        values.update({f"QP{a}": s["qa"][n] for n, a in enumerate(active)})
        values.update({f"GAM{a}": g for a, g in zip(active, torques(s), strict=True)})
        values["TH0"] = s["xi"][2]
        jac = call(compiled, "jac", values | {f"QDP{a}": 0.0 for a in active})
        qd = np.array([values.get(f"QP{j}", jac.get(f"QP{j}", 0.0)) for j in joints])
        xi = call(compiled, "posture", values)
        qdd = call(compiled, "ddm", values)
        return {"xi": np.array([xi["XP0"], xi["YP0"], xi["THP0"]]), "q": qd,
                "qa": np.array([qdd[f"QDP{a}"] for a in active])}

    state = {"xi": np.zeros(3), "q": np.zeros(len(joints)), "qa": np.zeros(len(active))}
    for key, value in (start or {}).items():
        state[key] = np.array(value, dtype=float)
    visited = [state]
    for _ in range(steps):
        k1 = rates(state)
        k2 = rates({k: state[k] + dt / 2 * k1[k] for k in state})
        k3 = rates({k: state[k] + dt / 2 * k2[k] for k in state})
        k4 = rates({k: state[k] + dt * k3[k] for k in state})
        state = {k: state[k] + dt / 6 * (k1[k] + 2 * k2[k] + 2 * k3[k] + k4[k]) for k in state}
        visited.append(state)
    return visited


def test_no_slip_along_a_simulated_path():
    """Turning under unequal torques: at every visited state the contacts do not move, and
    the posture's rates are the world velocity of O0."""
    name = "mobile"
    robot, ff, wheels, compiled, height = setup(name)
    castor = robot.joints[0]
    assert castor.j == 1
    path = simulate(name, lambda s: (0.6, 0.2), steps=60, dt=0.02,
                    start={"q": [np.pi, 0, 0, 0]})
    joints = list(robot.moving_joints)
    for s in path[::6]:
        values = {robot.frame(j).q.name: s["q"][n] for n, j in enumerate(joints)}
        values.update({f"QP{a}": s["qa"][n] for n, a in enumerate(robot.active_joints)})
        values.update({f"QDP{a}": 0.0 for a in robot.active_joints})
        state = full_state(robot, compiled, values)
        q, v = planar_state(ff, state, tuple(s["xi"]), height)
        np.testing.assert_allclose(contact_velocities(ff, q, v, wheels), 0, atol=1e-10)
        # posture kinematics: (ẋ, ẏ) is the world velocity of O0, θ̇ = WZ
        xi = call(compiled, "posture", values | {"TH0": s["xi"][2]})
        pin.forwardKinematics(ff.model, ff.data, q, v)
        world = ff.data.oMi[ff.joint_of[0]].rotation @ v[:3]
        np.testing.assert_allclose([xi["XP0"], xi["YP0"]], world[:2], atol=1e-12)
        assert xi["THP0"] == pytest.approx(state["WZ"])
    assert abs(path[-1]["xi"][2]) > 0.03                            # it turned
    assert np.hypot(*path[-1]["xi"][:2]) > 0.05                     # and moved


def _symmetric(name: str) -> None:
    """Make the sample mirror-symmetric about the plane x0 z0 (in place of the cache)."""
    robot, ff, wheels, compiled, height = setup(name)
    values = dict(sm.robots.values(name))
    for key in ("XY0", "YZ0", "MY0"):
        values[key] = 0.0
    values["XY1"] = values["YZ1"] = values["MY1"] = 0.0    # the castor's fork: about x1 z1
    values["XZ4"] = values["YZ4"] = values["MZ4"] = 0.0    # its wheel: about its mid-plane
    # no Coulomb friction on the castor's steering: sign() of a rate that is zero up to
    # rounding would push it one way or the other
    values["FS1"] = 0.0
    for key in ("XX", "XY", "XZ", "YY", "YZ", "ZZ", "MX", "MY", "MZ", "M", "IA", "FS", "FV"):
        values[f"{key}3"] = values[f"{key}2"]
    for j in (2, 3):                      # wheels: a disc about their axis z
        values[f"XY{j}"] = values[f"XZ{j}"] = values[f"YZ{j}"] = 0.0
        values[f"XX{j}"] = values[f"YY{j}"]
        values[f"MX{j}"] = values[f"MY{j}"] = values[f"MZ{j}"] = 0.0
    symmetric = sm.robots.load(name).subs(values)
    models = {kind: builder(symmetric) for kind, builder in (
        ("jac", sm.mobile_jacobian), ("ddm", mobile_ddm),
        ("posture", sm.posture_kinematics))}
    compiled = {kind: (m, m.compile()) for kind, m in models.items()}
    _CACHE["symmetric"] = (symmetric, FreeFlyer(symmetric), wheels, compiled, height)


def test_a_straight_path_with_symmetric_torques_stays_straight():
    _symmetric("mobile")
    path = simulate("symmetric", lambda s: (0.5, 0.5), steps=40, dt=0.025,
                    start={"q": [np.pi, 0, 0, 0]})          # castor trailing
    end = path[-1]
    assert end["xi"][0] > 0.05                                  # it went forward
    assert abs(end["xi"][1]) < 1e-12 and abs(end["xi"][2]) < 1e-12
    assert end["q"][0] == pytest.approx(np.pi, abs=1e-12)      # the castor stays aligned
    assert end["qa"][0] == pytest.approx(end["qa"][1], rel=1e-12)


def test_generic_models_dispatch_to_the_mobile_ones():
    robot = sm.robots.load("mobile")
    assert sm.idm(robot) == mobile_idm(robot)
    assert sm.ddm(robot) == mobile_ddm(robot)
    assert sm.idm(robot, tree=True) == base_wrench(robot)
    assert [s.name for s in sm.inertia_matrix(robot).outputs] == ["A22", "A23", "A33"]


def test_the_actuation_must_determine_the_motion():
    robot = sm.robots.load("mobilearm")
    with pytest.raises(ValueError, match="joint.s. 5 are passive"):
        mobile_idm(robot.replace_frame(5, mu=0))
    with pytest.raises(ValueError, match="over-determine the motion"):
        mobile_idm(robot.replace_frame(3, mu=1))          # the castor steered as well
    with pytest.raises(ValueError, match="do not determine the motion"):
        mobile_idm(robot.replace_frame(2, mu=0))          # one motorised wheel only
    flat = robot.replace(Z=tuple(sympy.Integer(v) for v in np.eye(4).ravel()))
    with pytest.raises(ValueError, match="centre on the ground"):
        sm.wheels(flat)
    with pytest.raises(ValueError, match="wheeled mobile robot"):
        mobile_idm(sm.robots.load("satellite"))
    with pytest.raises(ValueError, match="not a wheel"):
        sm.wheels(robot, joints=[6])


def tricycle() -> sm.Robot:
    """Two passive rear wheels on an axle and a front wheel steered (centred) and driven:
    the steered-wheel case (joint 3 steers, joint 4 drives), with numbers."""
    pi2 = sympy.pi / 2
    rng = np.random.default_rng(21)
    dynamics = {k: [] for k in ("XX", "XY", "XZ", "YY", "YZ", "ZZ", "MX", "MY", "MZ", "M",
                                "IA", "FS", "FV", "FX", "FY", "FZ", "CX", "CY", "CZ")}
    for j in range(5):
        mass = [20.0, 1.0, 1.0, 0.5, 1.2][j]
        for key in dynamics:
            dynamics[key].append(0.0)
        dynamics["M"][j] = mass
        for key, value in zip(("XX", "YY", "ZZ"), rng.uniform(0.01, 0.05, 3) * mass,
                              strict=True):
            dynamics[key][j] = float(value)
        dynamics["MX"][j] = float(rng.uniform(-0.05, 0.05)) * mass
        dynamics["FV"][j] = 0.0 if j == 0 else 0.05
    sym = lambda s: sympy.Symbol(s, real=True)  # noqa: E731
    return sm.Robot.from_table(
        "tricycle", ant=[0, 0, 0, 3], sigma=[0, 0, 0, 0], mu=[0, 0, 1, 1],
        gamma=[sympy.pi, sympy.pi, 0, 0], alpha=[pi2, pi2, 0, pi2], d=[0, 0, 0.6, 0],
        r=[0.3, -0.3, 0, 0], structure=1, is_mobile=True, dynamics=dynamics,
        W0=(0, 0, sym("WZ")), V0=(sym("VX"), sym("VY"), 0), WP0=(0, 0, sym("WPZ")),
        VP0=(sym("VPX"), sym("VPY"), 0), G=(0, 0, -9.81),
        Z=(1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0.15, 0, 0, 0, 1))


def test_a_steered_wheel():
    robot = tricycle()
    wheels = sm.wheels(robot)
    assert [(w.joint, w.kind, w.steering) for w in wheels] == [
        (1, "fixed", None), (2, "fixed", None), (4, "steered", 3)]
    assert all(float(w.radius) == pytest.approx(0.15) for w in wheels)
    radii = {w.joint: float(w.radius) for w in wheels}
    ff = FreeFlyer(robot)
    ff.model.gravity = pin.Motion(np.array([0, 0, -9.81]), np.zeros(3))
    compiled = {kind: (m, m.compile()) for kind, m in (
        ("jac", sm.mobile_jacobian(robot)), ("idm", mobile_idm(robot)))}
    rng = np.random.default_rng(5)
    for _ in range(3):
        values = random_values(rng, robot)
        state = full_state(robot, compiled, values)
        q, v = planar_state(ff, state, tuple(rng.uniform(-1, 1, 3)), 0.15)
        np.testing.assert_allclose(contact_velocities(ff, q, v, radii), 0, atol=1e-12)
        w, vel = np.array([0, 0, state["WZ"]]), np.array([state["VX"], state["VY"], 0])
        base = np.concatenate([[state["VPX"], state["VPY"], 0] - np.cross(w, vel),
                               [0, 0, state["WPZ"]]])
        a = np.concatenate([base, ff.joint_vector(state, "QDP")])
        np.testing.assert_allclose(contact_accelerations(ff, q, v, a, radii)[:, :2], 0,
                                   atol=1e-11)
        tau = pin.rnea(ff.model, ff.data, q, v, a, ff.fext())[planar_columns(ff)]
        tau[3:] += ff.friction(state)
        expected = _numeric_g(ff, robot, q, radii).T @ tau
        out = call(compiled, "idm", values)
        assert relative_error([out["GAM3"], out["GAM4"]], expected) < 1e-7
