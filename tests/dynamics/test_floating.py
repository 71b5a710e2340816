"""Floating base (seed §IV-D): Pinocchio's free-flyer ``aba`` and ``rnea``, momentum conserved.

The free-flyer twin and the mapping of the base motion are the tests' own
(``moving_reference.py``).  Each random tree gets a random base orientation in the world, a
random world gravity (symoro's ``G`` is its value in frame 0) and a random base twist.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
import sympy
from dyn_reference import relative_error
from mdh_reference import random_state
from moving_reference import FreeFlyer, random_floating_robot, rotation

import symoro as sm
from symoro.dynamics.floating import (
    base_wrench,
    floating_ccg,
    floating_ddm,
    floating_idm,
    floating_inertia_matrix,
)

N_TREES = 30
BASE = ["VPB1", "VPB2", "VPB3", "WPB1", "WPB2", "WPB3"]
_CACHE: dict = {}


def trees() -> list:
    """30 random floating robots (seeded): 1..4 frames (5 and 6 for two of them), chains and
    trees, fixed frames."""
    if "trees" not in _CACHE:
        rng = np.random.default_rng(20261216)
        sizes = [int(rng.integers(1, 5)) for _ in range(N_TREES - 2)] + [5, 6]
        _CACHE["trees"] = [random_floating_robot(rng, sizes[k], tree=k % 2 == 1,
                                                 fixed_frames=k % 4 == 3 or k >= N_TREES - 2,
                                                 name=f"float{k}")
                           for k in range(N_TREES)]
    return _CACHE["trees"]


def compiled(kind: str, k: int):
    key = (kind, k)
    if key not in _CACHE:
        builder = {"idm": floating_idm, "ddm": floating_ddm, "wrench": base_wrench,
                   "inm": floating_inertia_matrix, "ccg": floating_ccg}[kind]
        model = builder(trees()[k])
        _CACHE[key] = (model, model.compile())
    return _CACHE[key]


def floating_state(rng: np.random.Generator, robot: sm.Robot):
    """Joint state, base twist, base placement (R, p) and gravity: symoro values and the
    Pinocchio configuration and velocity."""
    values = random_state(rng, robot)
    R, p, g = rotation(rng), rng.normal(size=3), rng.uniform(-10, 10, 3)
    G0 = R.T @ g
    twist = rng.uniform(-1.5, 1.5, 6)
    values.update(zip(["VX", "VY", "VZ", "WX", "WY", "WZ"], twist, strict=True))
    values.update(G1=G0[0], G2=G0[1], G3=G0[2])
    return values, R, p, G0


def _pin(ff: FreeFlyer, values: dict, R, p, G0):
    ff.set_gravity(R, G0)
    q = ff.configuration(values, R, p)
    v = np.array([values[k] for k in ("VX", "VY", "VZ", "WX", "WY", "WZ")])
    return q, np.concatenate([v, ff.joint_vector(values, "QP")])


def _twist(values: dict) -> tuple[np.ndarray, np.ndarray]:
    return (np.array([values["VX"], values["VY"], values["VZ"]]),
            np.array([values["WX"], values["WY"], values["WZ"]]))


def test_the_random_trees_cover_the_cases():
    robots = trees()
    assert len(robots) >= 30
    assert any(r.structure == sm.Structure.TREE for r in robots)
    assert any(any(f.sigma == 1 for f in r.frames) for r in robots)
    assert any(any(f.sigma == 2 for f in r.frames) for r in robots)
    assert any(r.link(0).FX != 0 or r.link(0).CZ != 0 for r in robots)


@pytest.mark.parametrize("chunk", range(2))
def test_floating_ddm_equals_free_flyer_aba(chunk):
    """q̈ and the base acceleration from Γ equal ``aba`` with zero torque on the free flyer."""
    for k in range(chunk, N_TREES, 2):
        robot = trees()[k]
        model, f = compiled("ddm", k)
        ff = FreeFlyer(robot)
        rng = np.random.default_rng(100 + k)
        for _ in range(2):
            values, R, p, G0 = floating_state(rng, robot)
            q, v = _pin(ff, values, R, p, G0)
            tau = np.concatenate([np.zeros(6), ff.joint_vector(values, "GAM")
                                  - ff.friction(values)])
            a = pin.aba(ff.model, ff.data, q, v, tau, ff.fext())
            vel, w = _twist(values)
            expected = np.concatenate([a[:3] + np.cross(w, vel), a[3:]])
            out = f(**{s.name: values[s.name] for s in model.inputs})
            got = np.array([out[n] for n in BASE] + [out[f"QDP{j}"] for j in ff.joints])
            assert relative_error(got, expected) < 1e-9, robot.name


@pytest.mark.parametrize("chunk", range(2))
def test_floating_idm_equals_rnea_with_a_zero_base_wrench(chunk):
    """Γ and the base acceleration from (q, q̇, q̈): ``rnea`` gives back Γ and a zero wrench."""
    for k in range(chunk, N_TREES, 2):
        robot = trees()[k]
        model, f = compiled("idm", k)
        ff = FreeFlyer(robot)
        rng = np.random.default_rng(200 + k)
        for _ in range(2):
            values, R, p, G0 = floating_state(rng, robot)
            q, v = _pin(ff, values, R, p, G0)
            out = f(**{s.name: values[s.name] for s in model.inputs})
            vel, w = _twist(values)
            base = np.array([out[n] for n in BASE])
            a = np.concatenate([base[:3] - np.cross(w, vel), base[3:],
                                ff.joint_vector(values, "QDP")])
            tau = pin.rnea(ff.model, ff.data, q, v, a, ff.fext())
            scale = max(1.0, float(np.max(np.abs(tau))))
            assert np.max(np.abs(tau[:6])) / scale < 1e-9, robot.name
            gam = np.array([out[f"GAM{j}"] for j in ff.joints])
            assert relative_error(gam, tau[6:] + ff.friction(values)) < 1e-9, robot.name


def test_base_wrench_for_a_given_base_acceleration_equals_rnea():
    for k in range(0, N_TREES, 3):
        robot = trees()[k]
        model, f = compiled("wrench", k)
        ff = FreeFlyer(robot)
        rng = np.random.default_rng(300 + k)
        values, R, p, G0 = floating_state(rng, robot)
        accel = rng.uniform(-2, 2, 6)
        values.update(zip(["VPX", "VPY", "VPZ", "WPX", "WPY", "WPZ"], accel, strict=True))
        q, v = _pin(ff, values, R, p, G0)
        vel, w = _twist(values)
        a = np.concatenate([accel[:3] - np.cross(w, vel), accel[3:],
                            ff.joint_vector(values, "QDP")])
        tau = pin.rnea(ff.model, ff.data, q, v, a, ff.fext())
        out = f(**{s.name: values[s.name] for s in model.inputs})
        got = np.array([out[n] for n in sm.dynamics.floating.BASE_WRENCH]
                       + [out[f"GAM{j}"] for j in ff.joints])
        expected = np.concatenate([tau[:6], tau[6:] + ff.friction(values)])
        assert relative_error(got, expected) < 1e-9, robot.name


def test_inertia_matrix_and_h_of_eq_30():
    """A of eq. (30) column by column from ``rnea`` (gravity and velocities zero), and H as
    the wrench and torques at zero true accelerations."""
    for k in range(1, N_TREES, 3):
        robot = trees()[k]
        inm, f_inm = compiled("inm", k)
        ccg, f_ccg = compiled("ccg", k)
        ff = FreeFlyer(robot)
        rng = np.random.default_rng(400 + k)
        values, R, p, G0 = floating_state(rng, robot)
        q, v = _pin(ff, values, R, p, G0)
        A = inm.numeric({s.name: values[s.name] for s in inm.inputs})
        zero_fext = [pin.Force.Zero() for _ in range(ff.model.njoints)]
        gravity = pin.Motion(ff.model.gravity)  # a copy: the attribute is a reference
        ff.model.gravity = pin.Motion.Zero()
        columns = [pin.rnea(ff.model, ff.data, q, np.zeros(ff.model.nv), e, zero_fext)
                   for e in np.eye(ff.model.nv)]
        ff.model.gravity = gravity
        assert relative_error(A, np.array(columns).T) < 1e-9, robot.name
        vel, w = _twist(values)
        a = np.concatenate([-np.cross(w, vel), np.zeros(3), np.zeros(len(ff.joints))])
        tau = pin.rnea(ff.model, ff.data, q, v, a, ff.fext())
        H = ccg.numeric({s.name: values[s.name] for s in ccg.inputs})[:, 0]
        expected = np.concatenate([tau[:6], tau[6:] + ff.friction(values)])
        assert relative_error(H, expected) < 1e-9, robot.name


def _simulate_free(robot: sm.Robot, values: dict, steps: int, dt: float):
    """RK4 of the floating DDM with Γ = 0, no gravity, no friction: returns the Pinocchio
    centroidal momentum (linear, angular about the centre of mass, world axes) at each step."""
    model = floating_ddm(robot, world=False)
    f = model.compile()
    ff = FreeFlyer(robot)
    ff.set_gravity(np.eye(3), np.zeros(3))
    joints = ff.joints
    qn = [robot.frame(j).q.name for j in joints]
    qpn = [robot.joint(j).QP.name for j in joints]
    fixed = {s.name: values[s.name] for s in model.inputs if s.name in values}

    def derivative(state):
        R = state["R"]
        args = dict(fixed)
        args.update(zip(qn, state["q"], strict=True))
        args.update(zip(qpn, state["qd"], strict=True))
        args.update(zip(["VX", "VY", "VZ"], state["v"], strict=True))
        args.update(zip(["WX", "WY", "WZ"], state["w"], strict=True))
        out = f(**{s.name: args[s.name] for s in model.inputs})
        acc = np.array([out[n] for n in BASE])
        return {"p": R @ state["v"], "R": R @ _skew(state["w"]),
                "v": acc[:3] - np.cross(state["w"], state["v"]), "w": acc[3:],
                "q": state["qd"], "qd": np.array([out[f"QDP{j}"] for j in joints])}

    def step(state, h):
        k1 = derivative(state)
        k2 = derivative(_axpy(state, k1, h / 2))
        k3 = derivative(_axpy(state, k2, h / 2))
        k4 = derivative(_axpy(state, k3, h))
        return {key: state[key] + h / 6 * (k1[key] + 2 * k2[key] + 2 * k3[key] + k4[key])
                for key in state}

    rng = np.random.default_rng(9)
    state = {"p": np.zeros(3), "R": rotation(rng), "v": rng.uniform(-0.5, 0.5, 3),
             "w": rng.uniform(-0.5, 0.5, 3), "q": rng.uniform(-1, 1, len(joints)),
             "qd": rng.uniform(-1, 1, len(joints))}
    momenta = []
    for _ in range(steps):
        config = {name: x for name, x in zip(qn, state["q"], strict=True)}
        U, _, Vt = np.linalg.svd(state["R"])
        q = ff.configuration(config, U @ Vt, state["p"])
        v = np.concatenate([state["v"], state["w"], state["qd"]])
        hg = pin.computeCentroidalMomentum(ff.model, ff.data, q, v)
        momenta.append(np.concatenate([hg.linear, hg.angular]))
        state = step(state, dt)
    return np.array(momenta)


def _skew(w):
    return np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])


def _axpy(state, k, h):
    return {key: state[key] + h * k[key] for key in state}


@pytest.mark.parametrize("name", ["satellite", "biped"])
def test_momentum_is_conserved_without_torques_and_gravity(name):
    robot = sm.robots.load(name)
    values = sm.robots.values(name) | {"G1": 0.0, "G2": 0.0, "G3": 0.0}
    robot = robot.subs(values)
    for j in robot.moving_joints:
        robot = robot.replace_link(j, FS=0, FV=0).replace_joint(j, GAM=0)
    momenta = _simulate_free(robot, {}, steps=150, dt=2e-3)
    drift = np.max(np.abs(momenta - momenta[0]), axis=0)
    scale = np.max(np.abs(momenta))
    assert scale > 1.0                                     # it does move
    assert np.max(drift) / scale < 1e-8, drift


def test_world_frame_acceleration_is_eq_40():
    robot = sm.robots.load("satellite")
    theta = sympy.Symbol("psi", real=True)
    c, s = sympy.cos(theta), sympy.sin(theta)
    Z = tuple(sympy.sympify(x) for x in (c, -s, 0, 1, s, c, 0, 2, 0, 0, 1, 3, 0, 0, 0, 1))
    model = floating_idm(robot.replace(Z=Z))
    rng = np.random.default_rng(3)
    values = {s.name: float(rng.uniform(-1, 1)) for s in model.inputs}
    out = model.evaluate(values)
    R = np.array([[np.cos(values["psi"]), -np.sin(values["psi"]), 0],
                  [np.sin(values["psi"]), np.cos(values["psi"]), 0], [0, 0, 1]])
    for kind in ("VP", "WP"):
        local = np.array([out[f"{kind}B{c}"] for c in (1, 2, 3)])
        world = np.array([out[f"{kind}W{c}"] for c in (1, 2, 3)])
        np.testing.assert_allclose(world, R @ local, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("name", ["satellite", "biped"])
def test_sample_robots_with_their_numbers(name):
    robot = sm.robots.load(name).subs(sm.robots.values(name))
    ff = FreeFlyer(robot)
    idm, ddm = sm.idm(robot), sm.ddm(robot)
    assert idm == floating_idm(robot) and ddm == floating_ddm(robot)
    rng = np.random.default_rng(5)
    values, R, p, G0 = floating_state(rng, robot)
    G0 = np.array([float(g) for g in robot.G])
    q, v = _pin(ff, values, R, p, G0)
    out = ddm.evaluate({s.name: values[s.name] for s in ddm.inputs})
    tau = np.concatenate([np.zeros(6), ff.joint_vector(values, "GAM") - ff.friction(values)])
    a = pin.aba(ff.model, ff.data, q, v, tau, ff.fext())
    vel, w = _twist(values)
    got = np.array([out[n] for n in BASE] + [out[f"QDP{j}"] for j in ff.joints])
    assert relative_error(got, np.concatenate([a[:3] + np.cross(w, vel), a[3:]])) < 1e-9
    # the inverse model gives the torques back with these accelerations
    values.update({f"QDP{j}": out[f"QDP{j}"] for j in ff.joints})
    back = idm.evaluate({s.name: values[s.name] for s in idm.inputs})
    got = np.array([back[f"GAM{j}"] for j in ff.joints] + [back[n] for n in BASE])
    expected = np.array([values[f"GAM{j}"] for j in ff.joints] + [out[n] for n in BASE])
    assert relative_error(got, expected) < 1e-9


def test_the_6x6_solve_is_symbolic_and_the_model_customised():
    model = floating_idm(sm.robots.load("satellite"))
    names = {s.name for s in model.inputs}
    assert not names & {"VPX", "VPY", "VPZ", "WPX", "WPY", "WPZ", "VX", "VY", "VZ"}
    assert {"WX", "WY", "WZ", "QDP1", "QDP2"} <= names
    # the composite link 0 and the 3×3 solve of its inertia about the centre of mass
    defined = {s.name for s, _ in model.equations}
    assert {"MP0", "VB1M"} <= defined
    assert all(not rhs.has(sympy.Matrix) for _, rhs in model.equations)


def test_refusals_name_the_model():
    with pytest.raises(ValueError, match="floating_idm is the model of a floating base"):
        floating_idm(sm.robots.load("rx90"))
    with pytest.raises(ValueError, match="base_wrench is the model of a floating or mobile"):
        base_wrench(sm.robots.load("rx90"))
