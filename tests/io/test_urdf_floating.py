"""Floating bases from URDF: ``read_urdf(..., floating=True)`` against Pinocchio's free flyer.

The reference is Pinocchio's own model of the same text with a ``JointModelFreeFlyer`` root
(``buildModelFromXML(text, JointModelFreeFlyer())``); the base state goes to symoro through
:func:`symoro.interop.pinocchio.free_flyer_values`, whose convention (base-frame twist,
``VP0 = v̇ + ω × v``, gravity in frame 0) the comparisons check, since ``rnea`` and ``aba``
know nothing of symoro.  Legged robots and humanoids of example-robot-data, and random
URDF trees generated here (they need no extra).
"""

from __future__ import annotations

import warnings

import numpy as np
import pinocchio as pin
import pytest
from urdf_reference import (
    FLOATING_ROBOTS,
    assert_same_robot,
    compare_floating,
    compare_kinematics,
    floating_robot,
    random_urdf,
)

import symoro as sm
from symoro.interop.pinocchio import free_flyer_acceleration, free_flyer_values
from symoro.io.urdf_mdh import UrdfWarning

TOL = 1e-9


@pytest.mark.parametrize("name", sorted(FLOATING_ROBOTS))
def test_floating_models_equal_the_free_flyer(name):
    """IDM, DDM (‖A a + h − τ‖) and base wrench equal Pinocchio's free flyer."""
    mapping = floating_robot(name)
    assert mapping.robot.is_floating and float(mapping.robot.link(0).M) > 0
    errors = compare_floating(mapping, np.random.default_rng(sum(map(ord, name))), count=2)
    assert max(errors.values()) < TOL, errors


@pytest.mark.parametrize("name", ["solo12", "icub"])
def test_floating_link_poses_in_the_base_frame(name):
    """Frame 0 is the root link's frame: every link pose equals Pinocchio's at the neutral
    base."""
    mapping = floating_robot(name)
    assert np.array_equal(np.array(mapping.robot.Z, dtype=float).reshape(4, 4), np.eye(4))
    assert compare_kinematics(mapping, np.random.default_rng(3), count=4) < 1e-10


def _random_floating(seed: int) -> sm.UrdfMapping:
    rng = np.random.default_rng(seed)
    text = random_urdf(rng, int(rng.integers(2, 7)), tree=seed % 2 == 0, base_inertia=True,
                       massless=0.0, name=f"floating{seed}")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UrdfWarning)
        return sm.read_urdf(text, floating=True)


@pytest.mark.parametrize("seed", range(8))
def test_random_floating_urdf_equals_the_free_flyer(seed):
    mapping = _random_floating(seed)
    errors = compare_floating(mapping, np.random.default_rng(seed), count=2)
    assert max(errors.values()) < TOL, errors


def test_the_base_link_and_the_links_welded_to_it_are_link_0():
    text = """<robot name="trunk">
      <link name="base"/>
      <link name="body"><inertial><origin xyz="0.1 0 0"/><mass value="3"/>
        <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.3"/></inertial></link>
      <link name="leg"><inertial><mass value="1"/>
        <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
      <joint name="weld" type="fixed"><parent link="base"/><child link="body"/>
        <origin xyz="0 0 0.2"/></joint>
      <joint name="hip" type="continuous"><parent link="body"/><child link="leg"/>
        <origin xyz="0 0.1 0"/><axis xyz="0 1 0"/></joint></robot>"""
    fixed, floating = sm.read_urdf(text), sm.read_urdf(text, floating=True)
    link0 = floating.robot.link(0)
    assert float(link0.M) == 3.0 and fixed.robot.link(1).M == 1.0
    # the body's centre of mass at (0.1, 0, 0.2) in the base link frame, frame 0
    assert [float(v) for v in (link0.MX, link0.MY, link0.MZ)] == pytest.approx([0.3, 0, 0.6])
    robot = floating.robot
    assert [s.name for s in (*robot.V0, *robot.W0, *robot.G)] == [
        "VX", "VY", "VZ", "WX", "WY", "WZ", "G1", "G2", "G3"]
    assert floating.links["body"].frame == 0 and floating.links["leg"].frame == 1


def test_save_and_read_a_floating_robot():
    """save_urdf writes the base as the root link with its inertia; reading it back with
    ``floating=True`` gives the same table, and Pinocchio's free flyer on the saved file
    the same models."""
    for seed in (1, 4):
        mapping = _random_floating(seed)
        text = sm.save_urdf(mapping.robot, mapping.values, limits=mapping.limits)
        assert "world" not in text
        again = sm.read_urdf(text, floating=True)
        assert_same_robot(again.robot, mapping.robot)
        errors = compare_floating(again, np.random.default_rng(seed), count=1)
        assert max(errors.values()) < TOL, errors


@pytest.mark.parametrize("name", ["biped", "satellite"])
def test_sample_floating_robots_through_urdf(name):
    """The sample floating robots, written and read back: the same floating IDM."""
    robot = sm.robots.load(name)
    values = {k: v for k, v in sm.robots.values(name).items()
              if k not in {s.name for s in (*robot.G, *robot.V0, *robot.W0)}}
    numeric = robot.subs(values)
    mapping = sm.read_urdf(sm.save_urdf(numeric), floating=True)
    rng = np.random.default_rng(5)
    original, again = sm.idm(numeric, world=False), sm.idm(mapping.robot, world=False)
    state = {s.name: float(rng.uniform(-1, 1)) for s in original.inputs}
    renamed = dict(state)
    for j in numeric.moving_joints:
        k = mapping.joints[f"joint{j}"]
        for old, new in ((numeric.frame(j).q, mapping.robot.frame(k).q),
                         (numeric.joint(j).QP, mapping.robot.joint(k).QP),
                         (numeric.joint(j).QDP, mapping.robot.joint(k).QDP)):
            renamed[new.name] = state[old.name]
    ours = original.evaluate(state)
    theirs = again.evaluate(renamed)
    for key in ("VPB1", "VPB2", "VPB3", "WPB1", "WPB2", "WPB3"):
        assert theirs[key] == pytest.approx(ours[key], rel=1e-9, abs=1e-9), key
    for j in numeric.moving_joints:
        k = mapping.joints[f"joint{j}"]
        assert theirs[f"GAM{k}"] == pytest.approx(ours[f"GAM{j}"], rel=1e-9, abs=1e-9)


def test_free_flyer_values_follow_pinocchio():
    """The base quantities from a free-flyer state: the twist as it is, VP0 = v̇ + ω × v,
    gravity turned into the base frame; and back."""
    robot = _random_floating(2).robot
    rng = np.random.default_rng(0)
    quaternion = rng.normal(size=4)
    quaternion /= np.linalg.norm(quaternion)
    q = np.concatenate([rng.normal(size=3), quaternion])
    v, a = rng.normal(size=6), rng.normal(size=6)
    values = free_flyer_values(robot, q, v, a, gravity=(0.0, 0.0, -9.81))
    R = pin.Quaternion(quaternion[3], *quaternion[:3]).toRotationMatrix()
    assert [values[k] for k in ("G1", "G2", "G3")] == pytest.approx(R.T @ [0, 0, -9.81])
    assert [values[k] for k in ("VX", "VY", "VZ", "WX", "WY", "WZ")] == pytest.approx(v)
    vp = [values[k] for k in ("VPX", "VPY", "VPZ")]
    assert vp == pytest.approx(a[:3] + np.cross(v[3:], v[:3]))
    wp = [values[k] for k in ("WPX", "WPY", "WPZ")]
    assert free_flyer_acceleration(v, vp, wp) == pytest.approx(a)
    assert "VPX" not in free_flyer_values(robot, q, v)
    with pytest.raises(ValueError, match="not a floating robot"):
        free_flyer_values(sm.robots.load("rx90"), q, v)
    with pytest.raises(ValueError, match="not a rotation"):
        free_flyer_values(robot, np.zeros(7), v)
