"""FrameKinematics: Z · 0Tj of every frame against the plain MDH product, over arrays."""

import numpy as np
import pytest
import sympy

import symoro as sm
from symoro.numeric import FrameKinematics
from symoro.runtime import MissingValueError
from tests.mdh_reference import mdh_matrix, random_robots


def _reference(robot, q, Z):
    T = {0: Z}
    for f in robot.frames:
        value = lambda e: float(sympy.sympify(e).subs(  # noqa: E731
            {s: q[s.name] for s in sympy.sympify(e).free_symbols}))
        T[f.j] = T[f.ant] @ mdh_matrix(*(value(getattr(f, k))
                                         for k in ("gamma", "b", "alpha", "d", "theta", "r")))
    return T


def test_world_transforms_of_random_trees_with_a_placed_base():
    Z = mdh_matrix(0.3, 0.2, -0.4, 0.1, 0.5, 0.6)
    for rng, robot in random_robots(71, 10):
        robot = robot.replace(Z=tuple(sympy.Float(v) for v in Z.ravel()))
        kin = FrameKinematics(robot)
        grid = {n: rng.uniform(-2, 2, 4) for n in kin.joint_names}
        T = kin.world(grid)
        assert T.shape == (4, robot.nf + 1, 4, 4)
        for k in (0, 3):
            reference = _reference(robot, {n: v[k] for n, v in grid.items()}, Z)
            for j in range(robot.nf + 1):
                np.testing.assert_allclose(T[k, j], reference[j], atol=1e-12)


def test_parameters_come_from_values_and_missing_ones_are_named():
    robot, values = sm.robots.load("rx90"), sm.robots.values("rx90")
    kin = FrameKinematics(robot, values)
    T = kin.world({})  # joints left out are zero
    assert T[3][0, 3] == pytest.approx(values["D3"])
    with pytest.raises(MissingValueError, match="frame 3: no numeric value for D3"):
        FrameKinematics(robot, {"RL4": 0.4})
    with pytest.raises(KeyError, match="Z: no numeric value for z0"):
        FrameKinematics(robot.replace(Z=(sympy.Symbol("z0", real=True),) + robot.Z[1:]),
                        values)
