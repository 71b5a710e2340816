"""Transformation matrices against Pinocchio's forward kinematics on random robots."""

import warnings

import numpy as np
import pinocchio as pin
import pytest
import sympy
from mdh_reference import (
    pin_configuration,
    pinocchio_model,
    random_robot,
    random_robots,
    random_state,
)

import symoro as sm

N_ROBOTS = 50


def _robots(seed: int):
    return random_robots(seed, N_ROBOTS)


def test_transform_equals_pinocchio_forward_kinematics():
    checked = 0
    for rng, robot in _robots(1):
        model, joint_of, offset = pinocchio_model(robot, dynamics=False)
        data = model.createData()
        values = random_state(rng, robot)
        pin.forwardKinematics(model, data, pin_configuration(robot, values))
        for j in range(1, robot.nf + 1):
            expected = data.oMi[joint_of[j]].homogeneous @ offset[j]
            got = sm.transform(robot, 0, j).numeric(values)
            np.testing.assert_allclose(got, expected, atol=1e-10, rtol=0)
            checked += 1
    assert checked >= N_ROBOTS


def test_inverse_pairs_give_identity():
    for rng, robot in _robots(2):
        values = random_state(rng, robot)
        for _ in range(3):
            i, j = (int(x) for x in rng.integers(-1, robot.nf + 1, 2))
            T_ij = sm.transform(robot, i, j).numeric(values)
            T_ji = sm.transform(robot, j, i).numeric(values)
            np.testing.assert_allclose(T_ij @ T_ji, np.eye(4), atol=1e-10)


def test_path_through_the_tree_composes():
    rng = np.random.default_rng(3)
    robot = random_robot(rng, 7, tree=True, dynamics=False)
    values = random_state(rng, robot)
    for i in range(robot.nf + 1):
        for j in range(robot.nf + 1):
            direct = sm.transform(robot, i, j).numeric(values)
            via_base = (sm.transform(robot, i, 0).numeric(values)
                        @ sm.transform(robot, 0, j).numeric(values))
            np.testing.assert_allclose(direct, via_base, atol=1e-10)


def test_fast_dgm_equals_expanded_transform():
    for rng, robot in list(_robots(4))[:15]:
        values = random_state(rng, robot)
        for j in robot.terminal_frames:
            fast = sm.fast_dgm(robot, 0, j)
            np.testing.assert_allclose(fast.numeric(values),
                                       sm.transform(robot, 0, j).numeric(values), atol=1e-10)


def test_fast_dgm_cost_grows_linearly():
    rng = np.random.default_rng(5)
    costs = {}
    for n in (6, 12, 24):
        robot = random_robot(rng, n, prismatic=False, offsets=False, dynamics=False)
        costs[n] = sm.fast_dgm(robot).ops().total
        if n == 12:
            assert costs[n] < sm.transform(robot, 0, n).ops().total
    assert costs[24] / costs[12] < 2.3


def test_world_frame_uses_base_placement():
    robot = sm.Robot.serial(2).replace(Z=tuple(sympy.Integer(v) for v in
                                               (0, -1, 0, 1, 1, 0, 0, 2, 0, 0, 1, 3, 0, 0, 0, 1)))
    values = {"th1": 0.3, "th2": -0.2}
    world = sm.transform(robot, -1, 2).numeric(values)
    base = sm.transform(robot, 0, 2).numeric(values)
    Z = np.array(robot.base_transform, dtype=float)
    np.testing.assert_allclose(world, Z @ base, atol=1e-12)
    np.testing.assert_allclose(sm.dgm(robot, world=True).numeric(values), Z @ base, atol=1e-12)


def test_angle_sum_rule_for_parallel_joints():
    robot = sm.Robot.serial(3)  # alpha = 0 everywhere: all axes parallel
    names = {s.name for s, _ in sm.transform(robot, 0, 3).equations}
    assert {"C123", "S123"} <= names
    assert "C2" not in names


def test_bad_frame_is_an_error():
    with pytest.raises(ValueError, match="frame 9 does not exist"):
        sm.transform(sm.Robot.serial(2), 0, 9)


def test_numeric_broadcasts_over_states():
    robot = sm.Robot.serial(2, alpha=[0, sympy.pi / 2], d=[0, 1])
    th = np.linspace(-1, 1, 5)
    model = sm.fast_dgm(robot)
    T = model.numeric({"th1": th, "th2": 0.3}, axes="first")
    assert T.shape == (5, 4, 4)
    for k in range(5):
        np.testing.assert_allclose(T[k], model.numeric({"th1": th[k], "th2": 0.3}))
    np.testing.assert_array_equal(model.numeric({"th1": th, "th2": 0.3}, axes="last"),
                                  np.moveaxis(T, 0, -1))
    # the one convention: that of ResultFunction
    from symoro.runtime import ResultFunction

    np.testing.assert_array_equal(ResultFunction(model)({"th1": th, "th2": 0.3}), T)


def test_numeric_without_axes_warns_that_they_will_come_first():
    model = sm.fast_dgm(sm.Robot.serial(2, d=[0, 1]))
    with pytest.warns(FutureWarning, match="axes='first'"):
        T = model.numeric({"th1": np.zeros(3), "th2": 0.3})
    assert T.shape == (4, 4, 3)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert model.numeric({"th1": 0.1, "th2": 0.3}).shape == (4, 4)  # no array: no warning
    with pytest.raises(ValueError, match="'first' or 'last'"):
        model.numeric({"th1": 0.1, "th2": 0.3}, axes="middle")
