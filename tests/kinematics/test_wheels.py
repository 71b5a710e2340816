"""The wheel kinematics of a mobile robot live in the kinematics layer (symoro.kinematics.wheels);
the names they had in symoro.dynamics keep working."""

import importlib
import warnings

import pytest

import symoro as sm
from symoro import core, dynamics, kinematics
from symoro.core import linear
from symoro.dynamics import closed_loop, floating, inertia, mobile, tree
from symoro.kinematics import tree as ktree

# as with kinematics.jacobian, the attribute symoro.kinematics.wheels is the function
wheels = importlib.import_module("symoro.kinematics.wheels")


@pytest.mark.parametrize("name", ["Wheel", "wheels", "ground_height", "MobileKinematics",
                                  "wheel_constraints", "mobile_jacobian", "posture_kinematics"])
def test_the_kinematic_names_of_dynamics_mobile_are_those_of_kinematics_wheels(name):
    assert getattr(mobile, name) is getattr(wheels, name)
    assert name in mobile.__all__


@pytest.mark.parametrize("name", ["wheels", "wheel_constraints", "mobile_jacobian",
                                  "posture_kinematics"])
def test_the_public_doors_are_the_kinematics_ones(name):
    assert getattr(sm, name) is getattr(kinematics, name) is getattr(dynamics, name) \
        is getattr(wheels, name)
    assert name in kinematics.__all__ and name in sm.__all__


def test_the_moved_helpers_keep_their_former_paths():
    assert inertia.solve_symmetric is linear.solve_symmetric
    assert inertia.BASE_COORDINATES is ktree.BASE_COORDINATES
    assert floating.base_coordinates is ktree.base_coordinates
    assert (tree.tree_links, tree.tree_children) == (ktree.tree_links, ktree.tree_children)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        assert closed_loop.solve_symmetric is linear.solve_symmetric
    assert any(issubclass(w.category, DeprecationWarning) for w in caught)
    assert core.linear is linear


def test_the_wheel_kinematics_import_no_dynamics():
    source = open(wheels.__file__, encoding="utf-8").read()
    assert "symoro.dynamics" not in source.split('"""')[-1]   # the code, not the docstring
