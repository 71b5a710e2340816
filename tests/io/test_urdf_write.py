"""URDF out: every robot that a URDF can hold → URDF → Robot gives the same models.

A robot written by ``save_urdf`` and read back may get another MDH table (the reader lays
its frames by its own rules, fixed frames last), so the models are compared numerically
through the link names: frame j of the robot written is link ``link{j}`` of the file, joint j
its joint ``joint{j}``.  Closed loops, flexible joints and moving bases are refused.
"""

from __future__ import annotations

import numpy as np
import pytest
import sympy
from mdh_reference import random_robot
from urdf_reference import assert_same_robot, random_configurations, random_urdf, world_poses

import symoro as sm
from symoro.io.urdf import SYMORO_NAMESPACE, parse_urdf
from symoro.io.urdf_mdh import JointLimit


def _rename(values: dict, original: sm.Robot, mapping: sm.UrdfMapping) -> dict:
    """The state of the robot written, in the names of the robot read back."""
    out = {}
    for j in original.moving_joints:
        k = mapping.joints[f"joint{j}"]
        frame, joint = original.frame(j), original.joint(j)
        new_frame, new_joint = mapping.robot.frame(k), mapping.robot.joint(k)
        out[new_frame.q.name] = values[frame.q.name]
        out[new_joint.QP.name] = values[joint.QP.name]
        out[new_joint.QDP.name] = values[joint.QDP.name]
    return out


def assert_same_models(original: sm.Robot, mapping: sm.UrdfMapping,
                       rng: np.random.Generator, count: int = 8) -> None:
    """World poses of every frame and the IDM of the robot written and of the one read."""
    again = mapping.numeric_robot
    values = random_configurations(rng, original, count)
    renamed = _rename(values, original, mapping)
    ours, theirs = world_poses(original, values), world_poses(again, renamed)
    # in frame 0 (link0): the file's world is turned when G is not along -z of the world
    base = mapping.links["link0"]
    base_a = np.linalg.inv(ours[0])
    base_b = np.linalg.inv(theirs[base.frame] @ base.offset)
    for j in range(original.nf + 1):
        placement = mapping.links[f"link{j}"]
        np.testing.assert_allclose(base_b @ theirs[placement.frame] @ placement.offset,
                                   base_a @ ours[j], atol=1e-10, err_msg=f"frame {j}")
    idm_a, idm_b = sm.idm(original), sm.idm(again)
    torques_a = idm_a.compile()(**{s.name: values[s.name] for s in idm_a.inputs})
    torques_b = idm_b.compile()(**{s.name: renamed[s.name] for s in idm_b.inputs})
    for j in original.moving_joints:
        k = mapping.joints[f"joint{j}"]
        np.testing.assert_allclose(np.broadcast_to(torques_b[f"GAM{k}"], count),
                                   np.broadcast_to(torques_a[f"GAM{j}"], count),
                                   rtol=1e-9, atol=1e-9, err_msg=f"joint {j}")


@pytest.mark.parametrize("name", ["rx90", "stanford", "planar2r"])
def test_sample_robots_through_urdf(name, rng):
    robot, values = sm.robots.load(name), sm.robots.values(name)
    text = sm.save_urdf(robot, values)
    numeric = robot.subs(values)
    g = float(np.linalg.norm([float(v) for v in numeric.G]))
    mapping = sm.read_urdf(text, gravity=g)
    assert mapping.robot.name == robot.name and len(mapping.joints) == robot.nj
    assert_same_models(numeric, mapping, rng)


@pytest.mark.parametrize("name, reason", [
    ("sr400", "trees only"), ("akr3000", "trees only"), ("highspeed", "flexible"),
    ("mobile", "wheeled mobile base")])
def test_what_urdf_cannot_hold_is_refused(name, reason):
    with pytest.raises(ValueError, match=reason):
        sm.save_urdf(sm.robots.load(name), sm.robots.values(name))


def test_missing_values_are_named():
    with pytest.raises(ValueError, match="needs a numeric value for G3"):
        sm.save_urdf(sm.robots.load("rx90"))
    values = {k: v for k, v in sm.robots.values("rx90").items() if k != "D3"}
    with pytest.raises(ValueError, match="d, frame 3: needs a numeric value for D3"):
        sm.save_urdf(sm.robots.load("rx90"), values)


def test_random_robots_through_urdf(rng):
    for k in range(6):
        robot = random_robot(rng, int(rng.integers(1, 7)), tree=k % 2 == 1,
                             fixed_frames=k % 3 != 0, wrench=False, name=f"r{k}")
        g = float(np.linalg.norm([float(v) for v in robot.G]))
        mapping = sm.read_urdf(sm.save_urdf(robot), gravity=g)
        assert_same_models(robot, mapping, rng, count=4)


def test_urdf_to_robot_to_urdf_is_a_fixed_point(rng):
    for k in range(6):
        first = sm.read_urdf(random_urdf(rng, 6, tree=k % 2 == 0, name=f"t{k}"))
        text = sm.save_urdf(first.robot, limits=first.limits)
        second = sm.read_urdf(text)
        assert_same_robot(second.robot, first.robot)


def test_symbolic_robot_with_its_values():
    text = sm.save_urdf(sm.robots.load("rx90"), sm.robots.values("rx90"))
    mapping = sm.read_urdf(text, symbolic=True)
    assert mapping.values["D3"] == 0.45 and mapping.values["RL4"] == 0.45
    again = sm.save_urdf(mapping.robot, mapping.values)
    assert_same_robot(sm.load_urdf(again), mapping.numeric_robot)


def test_the_file(tmp_path):
    path = tmp_path / "rx90.urdf"
    robot, values = sm.robots.load("rx90"), sm.robots.values("rx90")
    limits = {1: JointLimit("joint1", -3.0, 3.0, 50.0, 2.0)}
    text = sm.save_urdf(robot, values, path, limits=limits,
                        link_names={0: "base", 6: "flange"}, joint_names={1: "waist"})
    assert path.read_text() == text
    assert "<!DOCTYPE" not in text and "written by symoro" in text
    document = parse_urdf(path)
    assert list(document.links)[:2] == ["base", "link1"] and "flange" in document.links
    waist = document.joints["waist"]
    assert waist.type == "revolute" and waist.limit.upper == 3.0 and waist.limit.effort == 50
    assert document.joints["joint2"].type == "continuous"      # no limits given
    assert waist.armature == 0.9 and waist.damping == 2.0 and waist.friction == 5.0
    assert f'xmlns:symoro="{SYMORO_NAMESPACE}"' in text
    inertial = document.links["link1"].inertial
    assert inertial.mass == 30.0 and np.allclose(inertial.origin[:3, 3], [0, 0, -0.15])


def test_base_placement_and_gravity_are_kept():
    robot = sm.Robot.serial(2, d=[0, 0.5], Z=[0, -1, 0, 0.1, 1, 0, 0, 0.2, 0, 0, 1, 0.3,
                                             0, 0, 0, 1], G=[0, 0, -9.81])
    numeric = robot.subs({key: 1.0 for key in ("M1", "M2", "XX1", "YY1", "ZZ1", "XX2", "YY2",
                                               "ZZ2")} | {s: 0.0 for s in (
        "XY1", "XZ1", "YZ1", "MX1", "MY1", "MZ1", "XY2", "XZ2", "YZ2", "MX2", "MY2", "MZ2",
        "IA1", "IA2", "FS1", "FS2", "FV1", "FV2", "FX1", "FY1", "FZ1", "CX1", "CY1", "CZ1",
        "FX2", "FY2", "FZ2", "CX2", "CY2", "CZ2")})
    mapping = sm.read_urdf(sm.save_urdf(numeric))
    assert mapping.robot.Z == numeric.Z and mapping.robot.G == (0, 0, sympy.Float(-9.81))
    # gravity along y of frame 0: the file's world is turned so that it points down
    tilted = numeric.replace(G=(sympy.Integer(0), sympy.Float(-9.81), sympy.Integer(0)))
    mapping = sm.read_urdf(sm.save_urdf(tilted))
    assert [float(g) for g in mapping.robot.G] == pytest.approx([0, -9.81, 0])
