"""Every URDF of example-robot-data (the ``robots`` extra) against Pinocchio's own loader.

For each file Pinocchio reads (the others are skipped: Pinocchio is the reference), symoro
reads it with ``tol=1e-12`` (the exactness of the conversion itself; the snapping of the
default ``tol`` changes values by up to 1e-9, listed in ``UrdfMapping.snapped``), or refuses
it with a clear message (a robot with no moving joint).  Then: every link pose (FK) equals
``framesForwardKinematics``, the IDM ``rnea`` plus the URDF's damping and friction, the
inertia matrix ``crba`` — all to 1e-9 relative; the DDM satisfies A q̈ + h = τ with
Pinocchio's A and h to a backward error of 1e-9 (‖A q̈ + h − τ‖ over ‖A‖ ‖q̈‖ + ‖h‖ + ‖τ‖;
robots of at most 40 joints: the DDM of a 120-joint tree takes a while to generate, and
adds nothing the others do not test); Pinocchio's model of the file ``save_urdf`` writes
has the same FK and ``rnea`` to 1e-12, and symoro reads that file back as the same table.

The files of one folder are variants of one robot (``talos_full_v2``, ``talos_reduced_box``,
``ur5_joint_limited_robot``…): the first of each gets every check, the others FK and IDM.
Mimic joints are read with ``mimic="independent"`` here (each its own joint, as Pinocchio's
loader does by default).
"""

from __future__ import annotations

import dataclasses
import warnings

import numpy as np
import pinocchio as pin
import pytest
from urdf_reference import (
    assert_same_robot,
    compare_ddm,
    compare_dynamics,
    compare_inertia,
    compare_kinematics,
    robots_directory,
)

import symoro as sm
from symoro.dynamics.direct import SingularInertiaError
from symoro.io.urdf_mdh import LinkPlacement, UrdfWarning

TOL = 1e-9


def _files() -> list[str]:
    try:
        directory = robots_directory()
    except pytest.skip.Exception:
        return []
    return sorted(str(path.relative_to(directory)) for path in directory.glob("*/*/*.urdf"))


def _first_of_each_folder(files: list[str]) -> set[str]:
    first: dict[str, str] = {}
    for name in files:
        first.setdefault(name.split("/")[0], name)
    return set(first.values())


_FIRST_OF_EACH_FOLDER = _first_of_each_folder(_files())


def _read(path, **options) -> sm.UrdfMapping:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UrdfWarning)
        try:
            return sm.read_urdf(path, **options)
        except sm.UrdfError as error:
            if "mimic" not in error.reason:
                raise
            return sm.read_urdf(path, mimic="independent", **options)


def _as_saved(mapping: sm.UrdfMapping, text: str) -> sm.UrdfMapping:
    """The robot of ``mapping`` with the names of the file save_urdf wrote (``link{j}`` is
    MDH frame j, ``joint{j}`` joint j), so that Pinocchio's model of that file is compared
    with it, not with a reading of it."""
    document = sm.io.urdf.parse_urdf(text)
    links = {name: LinkPlacement(int(name[4:]), np.eye(4)) for name in document.links
             if name.startswith("link")}
    return dataclasses.replace(mapping, document=document, links=links,
                               joints={f"joint{j}": j for j in mapping.robot.moving_joints})


@pytest.mark.parametrize("name", _files() or ["(example-robot-data not installed)"])
def test_every_robot_of_example_robot_data(name):
    path = robots_directory() / name
    try:
        pin.buildModelFromUrdf(str(path))
    except (ValueError, RuntimeError):
        pytest.skip("Pinocchio does not read it (no reference)")
    try:
        mapping = _read(path, tol=1e-12)
    except sm.UrdfError as error:
        assert "no moving joint" in error.reason  # the one refusal among them
        return
    rng = np.random.default_rng(sum(map(ord, name)))
    assert compare_kinematics(mapping, rng, count=3) < TOL
    assert compare_dynamics(mapping, rng, count=3) < TOL
    if name not in _FIRST_OF_EACH_FOLDER:
        return  # a variant of a robot checked in full (talos_reduced_box…): FK and IDM only
    assert compare_inertia(mapping, rng, count=2) < TOL
    if len(mapping.joints) <= 40:
        try:
            assert compare_ddm(mapping, rng, count=2) < TOL
        except SingularInertiaError as error:  # a massless chain: Pinocchio's A is singular
            assert "moves no inertia" in str(error)
    # Pinocchio's model of the saved file is symoro's robot, to round-off
    text = sm.save_urdf(mapping.robot, mapping.values, limits=mapping.limits)
    saved = _as_saved(mapping, text)
    assert compare_kinematics(saved, rng, count=2) < 1e-12
    assert compare_dynamics(saved, rng, count=2) < 1e-12
    # and read back at the default tol, the same table (at tol=1e-12 an offset of 1e-10 m
    # or an angle of 1e-11 rad between axes stays, and the direction it gives a common
    # normal is round-off over it: the poses agree, the table's angles need not)
    mapping = _read(path)
    text = sm.save_urdf(mapping.robot, mapping.values, limits=mapping.limits)
    assert_same_robot(_read(text).robot, mapping.robot, rtol=1e-10)
    saved = _as_saved(mapping, text)  # gravity snapped within tol: 1e-9
    assert compare_kinematics(saved, rng, count=2) < TOL
    assert compare_dynamics(saved, rng, count=2) < TOL


def test_the_default_tol_changes_values_by_what_snapped_says():
    """At the default tol the values made exact are listed, each moved by at most tol."""
    mapping = _read(robots_directory() / "allegro_hand_description/urdf/allegro_left_hand.urdf")
    assert mapping.snapped and all(abs(s.residual) <= 1e-9 * max(1.0, abs(s.exact))
                                   for s in mapping.snapped)
