"""Issue 12 item 4: a massless chain is named, not a silent NaN; a robot of no moving joint
has empty, well-shaped dynamic models."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
import sympy

import symoro as sm
from symoro.dynamics.direct import SingularInertiaError
from symoro.dynamics.floating import floating_idm
from tests.hostile.guards import bounded

_INERTIAL = ("XX", "XY", "XZ", "YY", "YZ", "ZZ", "MX", "MY", "MZ", "M")




def chain(sigma: list[int], massless: set[int], rotor: set[int]) -> sm.Robot:
    """A serial chain with symbolic lengths; the links in ``massless`` have zero inertial
    parameters, the joints not in ``rotor`` have ``IA = 0``."""
    n = len(sigma)
    robot = sm.Robot.from_table(
        "massless", sigma=sigma, alpha=[0] + [sympy.pi / 2] * (n - 1),
        d=[0] + [sympy.Symbol(f"D{k}", real=True) for k in range(2, n + 1)])
    for j in range(1, n + 1):
        changes = {key: 0 for key in _INERTIAL} if j in massless else {}
        if j not in rotor:
            changes["IA"] = 0
        if changes:
            robot = robot.replace_link(j, **changes)
    return robot


def _values(model: sm.Model, rng: np.random.Generator) -> dict[str, float]:
    return {s.name: float(rng.uniform(0.5, 1.5)) for s in model.inputs}


def test_massless_tip_names_its_joint():
    robot = chain([0, 0], massless={2}, rotor=set())
    with pytest.raises(SingularInertiaError, match="massless: joint 2 moves no inertia about "
                                                   "its axis .*link 2.*IA2") as caught:
        sm.ddm(robot)
    assert isinstance(caught.value, ValueError)


def test_massless_prismatic_joint_says_along():
    robot = chain([0, 1], massless={2}, rotor=set())
    with pytest.raises(SingularInertiaError, match="joint 2 moves no inertia along"):
        sm.ddm(robot)


def test_the_first_massless_joint_from_the_tip_is_named():
    robot = chain([0, 0, 0], massless={1, 2, 3}, rotor=set())
    with pytest.raises(SingularInertiaError, match="joint 3 .*link 3"):
        sm.ddm(robot)
    with pytest.raises(SingularInertiaError, match="joint 2 .*links 2, 3"):
        sm.ddm(robot.replace_link(3, IA=sympy.Symbol("IA3", real=True)))


def test_a_rotor_inertia_or_a_massive_tip_is_enough(rng):
    for robot in (chain([0, 0], massless={2}, rotor={2}),
                  chain([0, 0, 0], massless={2}, rotor=set())):
        model = sm.ddm(robot)
        qdd = model.numeric(_values(model, rng))
        assert qdd.shape == (robot.nj, 1) and np.all(np.isfinite(qdd))


def test_no_silent_nan_over_massless_subsets(rng):
    """Every choice of massless links and rotors: a named error or finite accelerations."""
    outcomes = set()
    with bounded(60):
        for massless in itertools.chain.from_iterable(
                itertools.combinations(range(1, 4), k) for k in range(4)):
            rotor = {j for j in range(1, 4) if rng.random() < 0.3}
            robot = chain([0, 0, 1], massless=set(massless), rotor=rotor)
            try:
                model = sm.ddm(robot)
            except SingularInertiaError as error:
                outcomes.add("refused")
                assert "joint" in str(error)
                continue
            qdd = model.numeric(_values(model, rng))
            assert np.all(np.isfinite(qdd)), (massless, rotor)
            outcomes.add("finite")
    assert outcomes == {"refused", "finite"}


@pytest.mark.parametrize("sigma", [[2], [2, 2]])
@pytest.mark.parametrize("name", ["idm", "inertia_matrix", "ccg", "ddm"])
def test_no_moving_joint_gives_an_empty_model(sigma, name):
    robot = sm.Robot.from_table("still", sigma=sigma,
                                d=[0] * (len(sigma) - 1) + [sympy.Symbol("L", real=True)])
    model = getattr(sm, name)(robot)
    assert 0 in model.result.shape
    for values in ({}, {"L": 0.3, "G3": -9.81}, {"L": np.linspace(0, 1, 5)}):
        array = model.numeric(values)
        assert array.shape == tuple(model.result.shape) and array.size == 0


def test_a_massless_floating_robot_is_named():
    robot = sm.robots.load("satellite")
    massless = robot
    for j in range(0, robot.nl + 1):
        massless = massless.replace_link(j, **{key: 0 for key in _INERTIAL}, IA=0)
    with pytest.raises(SingularInertiaError, match="Satellite: the base .*no mass"):
        floating_idm(massless)
    # a mass but no inertia: the angular acceleration is undetermined
    point = massless.replace_link(0, M=sympy.Symbol("M0", real=True))
    with pytest.raises(SingularInertiaError, match="Satellite: the base .*no inertia"):
        floating_idm(point)
