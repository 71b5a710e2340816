"""Almost parallel axes (issue 20, item 4): no frame far from the links, at any tol.

Two joint axes a small angle ε apart, offset by a few centimetres, have their common normal
offset/ε away (a kilometre for ε = 1e-5): the MDH frames placed on it would sit far from
the robot, and the model would lose digits to their huge constants.  ``read_urdf`` puts a
fixed frame between such axes, whose axis cuts both near the links; a looser ``tol`` makes
the axes parallel instead (each snap listed).  A Minitaur-like leg the tests build (its
axes ε apart, ε = 1e-7, 1e-8, 3e-10), on a fixed and on a floating base, and the Allegro
hand of example-robot-data, at every tol of {1e-12, 1e-9, 1e-6}: every constant within 10
times the robot's size, FK equal to Pinocchio's up to what the snapping moved, and a
stricter tol never worse.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from urdf_reference import compare_floating, compare_kinematics, robots_directory

import symoro as sm
from symoro.io.urdf_frames import REACH_FACTOR

TOLS = (1e-12, 1e-9, 1e-6)


def minitaur_leg(eps: float, name: str = "leg") -> str:
    """Four revolute joints whose axes are ε, ε and 2ε apart, offset in x and y."""
    inertial = ('<inertial><origin xyz="0.02 0.01 -0.05"/><mass value="0.3"/><inertia '
                'ixx="0.001" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.0015"/></inertial>')
    links = '<link name="base">' + inertial + "</link>" + "".join(
        f'<link name="l{k}">{inertial}</link>' for k in range(1, 5))
    origins = [("0 0 0", "0 0 0"), ("0.1 0.05 0", f"{eps!r} 0 0"),
               ("0.2 -0.03 0.01", f"0 {-eps!r} 0"), ("0.15 0.02 0", f"{2 * eps!r} {eps!r} 0")]
    joints = "".join(
        f'<joint name="j{k}" type="revolute"><parent link="{"base" if k == 1 else f"l{k - 1}"}"/>'
        f'<child link="l{k}"/><origin xyz="{xyz}" rpy="{rpy}"/><axis xyz="0 0 1"/>'
        '<limit lower="-3" upper="3" effort="1" velocity="1"/></joint>'
        for k, (xyz, rpy) in enumerate(origins, start=1))
    return f'<robot name="{name}">{links}{joints}</robot>'


def _farthest_constant(robot: sm.Robot) -> float:
    return max(abs(float(v.subs({frame.q: 0}) if frame.q is not None else v))
               for frame in robot.frames for v in (frame.b, frame.d, frame.r))


def _size(mapping: sm.UrdfMapping) -> float:
    """The robot's size: the farthest link origin from the root at q = 0 (Pinocchio's)."""
    import pinocchio as pin

    model = pin.buildModelFromXML(mapping.document.text)
    data = model.createData()
    pin.framesForwardKinematics(model, data, pin.neutral(model))
    return max([0.1] + [float(np.linalg.norm(frame.translation)) for frame in data.oMf])


def _snap_bound(mapping: sm.UrdfMapping, size: float) -> float:
    """What the snapping may move a pose entry by: angles times the size, plus lengths."""
    angles = sum(abs(s.residual) for s in mapping.snapped
                 if s.where.split()[0] in ("gamma", "alpha", "theta"))
    lengths = sum(abs(s.residual) for s in mapping.snapped if s.where.split()[0] in ("b", "d", "r"))
    return 2 * (angles * max(1.0, size) + lengths)


def _read(text_or_path, **options) -> tuple[sm.UrdfMapping, list[str]]:
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        mapping = sm.read_urdf(text_or_path, **options)
    return mapping, [str(w.message) for w in caught]


def _check(source, seed: int, **options) -> list[float]:
    errors = []
    for tol in TOLS:
        mapping, messages = _read(source, tol=tol, **options)
        size = _size(mapping)
        assert _farthest_constant(mapping.numeric_robot) <= REACH_FACTOR * size, tol
        error = compare_kinematics(mapping, np.random.default_rng(seed), count=4)
        assert error <= 1e-9 + _snap_bound(mapping, size), (tol, error)
        errors.append(error)
    # a stricter tolerance never makes the model worse
    assert errors[0] <= errors[1] + 1e-12 and errors[1] <= errors[2] + 1e-12, errors
    return errors


@pytest.mark.parametrize("eps", [1e-7, 1e-8, 3e-10])
def test_a_minitaur_like_leg_at_every_tol(eps):
    errors = _check(minitaur_leg(eps), seed=1)
    assert errors[0] < 1e-14  # tol=1e-12 snaps nothing: exact


def test_the_fixed_frames_between_the_axes_and_the_warning():
    mapping, messages = _read(minitaur_leg(1e-7))
    robot = mapping.robot
    # j1, a fixed frame, j2, a fixed frame... each joint's frame in mapping.joints
    assert [frame.sigma for frame in robot.frames] == [0, 2, 0, 2, 0, 2, 0]
    assert mapping.joints == {"j1": 1, "j2": 3, "j3": 5, "j4": 7}
    assert [frame.ant for frame in robot.frames] == [0, 1, 2, 3, 4, 5, 6]
    far = [m for m in messages if "almost parallel" in m]
    assert len(far) == 3 and "joint 'j1' and joint 'j2'" in far[0]
    assert "a fixed frame (sigma = 2) is put between them" in far[0]
    assert "1e-07 rad apart" in far[0] and "m away" in far[0]
    # the saved file has no link for them: read back, the same table
    text = sm.save_urdf(robot, limits=mapping.limits)
    assert sorted(sm.io.urdf.parse_urdf(text).links) == [
        "link0", "link1", "link3", "link5", "link7", "world"]
    again, _ = _read(text)
    assert [frame.sigma for frame in again.robot.frames] == [0, 2, 0, 2, 0, 2, 0]


def test_a_floating_minitaur_like_leg_equals_the_free_flyer():
    for tol in TOLS:
        mapping, _ = _read(minitaur_leg(1e-7), tol=tol, floating=True)
        assert _farthest_constant(mapping.numeric_robot) <= REACH_FACTOR * _size(mapping)
        if tol < 1e-7:  # not made parallel: exact
            errors = compare_floating(mapping, np.random.default_rng(2), count=2)
            assert max(errors.values()) < 1e-9, (tol, errors)


def test_the_allegro_hand_at_every_tol():
    path = robots_directory() / "allegro_hand_description/urdf/allegro_left_hand.urdf"
    _check(path, seed=3)


def test_the_common_normal_of_axes_made_parallel_is_at_the_antecedent():
    """At a tol above ε the axes are parallel (α = 0, listed as a snap): no fixed frame."""
    mapping, _ = _read(minitaur_leg(1e-7), tol=1e-6)
    assert all(frame.sigma == 0 for frame in mapping.robot.frames)
    snapped = [s for s in mapping.snapped if s.where.startswith("alpha")]
    assert snapped and all(abs(s.residual) <= 3e-7 for s in snapped)
    assert math.isclose(abs(snapped[0].value), 1e-7, rel_tol=0.5)
