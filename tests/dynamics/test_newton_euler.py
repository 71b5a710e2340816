"""The inverse dynamic model (customised Newton–Euler) against Pinocchio and on its own."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
import sympy
from dyn_reference import N_ROBOTS, PinRobot, call, model_of, relative_error, robots, state, states
from mdh_reference import pin_configuration, random_robot, random_state

import symoro as sm
from symoro.dynamics.floating import floating_idm

STATES = 5


@pytest.mark.parametrize("chunk", range(4))
def test_idm_equals_pinocchio_rnea(chunk):
    """100 random robots (serial, tree, prismatic, γ/b/θ0/r0 offsets, σ = 2 frames, external
    wrenches, friction, rotor inertia), 5 states each, to 1e-9 relative."""
    checked = 0
    for k in range(chunk, N_ROBOTS, 4):
        robot = robots()[k]
        model, f = model_of("idm", k)
        reference = PinRobot(robot)
        values = states(robot, STATES, seed=k)
        got = call(f, model, values)
        for i in range(STATES):
            expected = reference.rnea(state(values, i))
            assert relative_error(got[:, i], expected) < 1e-9, (robot.name, robot.frames)
            checked += 1
    assert checked == STATES * N_ROBOTS // 4


def test_the_random_robots_cover_the_cases():
    frames = [f for robot in robots() for f in robot.frames]
    assert sum(f.sigma == 1 for f in frames) > 50
    assert sum(f.sigma == 2 for f in frames) > 5
    assert sum(f.gamma != 0 for f in frames) > 50 and sum(f.b != 0 for f in frames) > 50
    assert sum(f.ant != f.j - 1 for f in frames) > 50
    links = [link for robot in robots() for link in robot.links]
    assert sum(link.FX != 0 for link in links) > 50


def _free_flyer_torques(robot, values, W0, WP0, V0, VP0):
    """The joint torques of ``robot`` on a base moving with (W0, WP0, V0, VP0), by Pinocchio:
    a massless free-flyer root at the identity, whose spatial acceleration is
    ``(VP0 − W0 × V0, WP0)`` (classical to spatial acceleration)."""
    from mdh_reference import pinocchio_model

    fixed, joint_of, offset = pinocchio_model(robot)
    model = pin.Model()
    model.gravity = fixed.gravity
    root = model.addJoint(0, pin.JointModelFreeFlyer(), pin.SE3.Identity(), "base")
    for i in range(1, fixed.njoints):
        parent = fixed.parents[i]
        model.addJoint(root if parent == 0 else parent + 1, fixed.joints[i].extract(),
                       fixed.jointPlacements[i], fixed.names[i])
        model.appendBodyToJoint(i + 1, fixed.inertias[i], pin.SE3.Identity())
    model.armature = np.concatenate([np.zeros(6),
                                     [float(robot.link(j).IA) for j in robot.moving_joints]])
    data = model.createData()
    q = np.concatenate([[0, 0, 0, 0, 0, 0, 1], pin_configuration(robot, values, "q")])
    v = np.concatenate([V0, W0, pin_configuration(robot, values, "QP")])
    a = np.concatenate([VP0 - np.cross(W0, V0), WP0, pin_configuration(robot, values, "QDP")])
    tau = pin.rnea(model, data, q, v, a)[6:]
    qd = pin_configuration(robot, values, "QP")
    FS = np.array([float(robot.link(j).FS) for j in robot.moving_joints])
    FV = np.array([float(robot.link(j).FV) for j in robot.moving_joints])
    return tau + FS * np.sign(qd) + FV * qd


def test_base_velocity_and_acceleration():
    """W0, WP0, VP0 non-zero (V0 does not enter a fixed-base model) against a free-flyer."""
    rng = np.random.default_rng(11)
    for k in range(8):
        robot = random_robot(rng, int(rng.integers(2, 6)), tree=k % 2 == 1, wrench=False,
                             fixed_frames=k % 3 == 2)
        W0, WP0, V0, VP0 = (rng.uniform(-1, 1, 3) for _ in range(4))
        moving = robot.replace(**{name: tuple(sympy.Float(float(x)) for x in value)
                                  for name, value in (("W0", W0), ("WP0", WP0), ("V0", V0),
                                                      ("VP0", VP0))})
        model = sm.idm(moving)
        for _ in range(3):
            values = random_state(rng, moving)
            got = model.numeric(values)[:, 0]
            expected = _free_flyer_torques(moving, values, W0, WP0, V0, VP0)
            assert relative_error(got, expected) < 1e-9


def test_ccg_equals_nonlinear_effects_plus_friction():
    """H = nonLinearEffects + friction without wrench; with it, H = rnea(q, q̇, 0, fext) + f."""
    for k in range(0, N_ROBOTS, 3):
        robot = robots()[k]
        model, f = model_of("ccg", k)
        reference = PinRobot(robot)
        values = states(robot, 3, seed=100 + k)
        got = call(f, model, values)
        for i in range(3):
            v = state(values, i)
            expected = reference.rnea(v, qdd=np.zeros(reference.model.nv))
            assert relative_error(got[:, i], expected) < 1e-9
    for k in range(0, N_ROBOTS, 10):  # without external wrench: Pinocchio's own H
        robot = robots()[k]
        for j in range(1, robot.nl + 1):
            robot = robot.replace_link(j, FX=0, FY=0, FZ=0, CX=0, CY=0, CZ=0)
        reference = PinRobot(robot)
        v = state(states(robot, 1, seed=k), 0)
        assert relative_error(sm.ccg(robot).numeric(v)[:, 0],
                              reference.nle(v) + reference.friction(v)) < 1e-9


def _rx90(tip_only: bool = True):
    robot = sm.robots.load("rx90")
    if tip_only:
        for j in range(1, 6):
            robot = robot.replace_link(j, FX=0, FY=0, FZ=0, CX=0, CY=0, CZ=0)
    return robot


def test_rx90_idm_is_customised():
    model = sm.idm(_rx90())
    names = {s.name for s, _ in model.equations}
    # gravity along z0 and ω0 = 0: joint 1's angle never enters, link 1 needs only ZZ1
    assert not {"C1", "S1"} & names
    assert {s.name for s in model.inputs} >= {"ZZ1", "IA1", "FX6", "CZ6", "G3"}
    assert not {"XX1", "MX1", "M1", "FX5"} & {s.name for s in model.inputs}
    assert [s.name for s in model.outputs] == [f"GAM{j}" for j in range(1, 7)]
    ops = model.ops()
    # below OpenSYMORO's 349 multiplications and SymPyBotics' 374 for the same model
    assert ops.mul <= 330 and ops.add <= 310, ops


def test_zero_velocities_customise_the_model():
    robot = _rx90()
    for j in range(1, 7):
        robot = robot.replace_joint(j, QP=0)
    model = sm.idm(robot)
    assert not any(s.name.startswith(("DV", "WI")) for s, _ in model.equations)
    assert "sign" not in str([rhs for _, rhs in model.equations])


def test_names_stay_unambiguous_past_nine_frames():
    robot = sm.Robot.serial(12, alpha=[0] + [sympy.pi / 2] * 11,
                            d=[0] + [sympy.Symbol(f"D{j}", real=True) for j in range(2, 13)])
    model = sm.idm(robot)
    names = [s.name for s, _ in model.equations]
    assert len(names) == len(set(names))
    assert "W3_12" in names and "GAM12" in names and "GAM1" in names
    values = {s.name: 0.1 * (i + 1) for i, s in enumerate(model.inputs)}
    assert np.all(np.isfinite(model.numeric(values)))


def test_a_floating_base_gets_its_own_model():
    """What used to be refused is the floating-base model (tests/dynamics/test_floating.py)."""
    robot = sm.robots.load("satellite")
    model = sm.idm(robot)
    assert [s.name for s in model.outputs][:6] == ["VPB1", "VPB2", "VPB3", "WPB1", "WPB2",
                                                   "WPB3"]
    assert model == floating_idm(robot)
