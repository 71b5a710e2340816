"""The dynamic identification model: W χ is the inverse dynamic model, W is Pinocchio's.

- standard parameters: ``W χ`` = the IDM without wrench at random states, and with the
  tests' own mapping of Pinocchio's parameter order onto the MDH parameters, ``W χ`` =
  ``Y_pin π + IA q̈ + friction``, column by column where the parameters coincide;
- base parameters: ``W χ_base`` = the IDM (to 1e-9 relative), for a serial robot, a tree and
  the SR400's closed loop (rows: the active joints);
- the derivative propagation writes no column that is identically zero and names the
  columns ``DG{joint}{parameter}``.
"""

from __future__ import annotations

import numpy as np
import pytest
import sympy
from ident_reference import PIN_ORDER, mdh_parameters, pin_regressor, stacked_states
from mdh_reference import pinocchio_model, random_robot

import symoro as sm
from symoro.identification.numeric_base import closed_states
from symoro.identification.regressor import regressor_values
from symoro.parameters.standard import without_wrench
from symoro.runtime.result import ResultFunction


def _batch(states):
    return {k: np.array([s[k] for s in states]) for k in states[0]}


def _check(W, robot, values, states, tol=1e-9):
    chi = np.array(regressor_values(W, values))
    got = ResultFunction(W, values)(states) @ chi
    torques = ResultFunction(sm.idm(without_wrench(robot)), values)(states)[:, :, 0]
    scale = max(1.0, float(np.max(np.abs(torques))))
    assert np.max(np.abs(got - torques)) <= tol * scale


@pytest.mark.parametrize("seed, n, tree", [(1, 4, False), (2, 4, True)])
def test_standard_regressor_is_the_idm_and_pinocchio(seed, n, tree):
    rng = np.random.default_rng(seed)
    robot = random_robot(rng, n, tree=tree)
    W = sm.dim(robot, base=False)
    states = stacked_states(robot, 6, rng)
    _check(W, robot, {}, _batch(states))
    # Pinocchio's columns, mapped onto the MDH parameters by the tests' own code
    _, _, offsets = pinocchio_model(robot, dynamics=False)
    Y = pin_regressor(robot, states)
    chi = np.array(regressor_values(W))
    pi = mdh_parameters(robot, offsets)
    moving = [j for j in range(1, robot.nl + 1) if robot.frame(j).sigma != 2]
    extra = np.array([float(getattr(robot.link(j), key)) for key in ("IA", "FS", "FV")
                      for j in moving])
    numbers = ResultFunction(W)(_batch(states)).reshape(-1, len(chi))
    assert np.allclose(numbers @ chi, Y @ np.concatenate([pi, extra]), atol=1e-9)
    names = [p.name for p in W.parameters]
    for block, j in enumerate(moving):  # a link on a moving frame: the same columns
        for c, key in enumerate(PIN_ORDER):
            name = f"{key}{j}"
            if name in names:
                assert np.allclose(numbers[:, names.index(name)], Y[:, 10 * block + c],
                                   atol=1e-9)


def test_base_regressor_rx90():
    robot = sm.robots.load("rx90")
    values = sm.robots.values("rx90")
    W = sm.dim(robot)
    assert W.result.shape == (6, 52)
    assert [p.name for p in W.parameters][:4] == ["ZZR1", "FS1", "FV1", "XXR2"]
    rng = np.random.default_rng(5)
    _check(W, robot, values, _batch(stacked_states(robot, 8, rng)))
    assert all(e == 0 or e.name == f"DG{W.rows[r]}{W.parameters[c].name}"
               for (r, c), e in np.ndenumerate(np.array(W.result, dtype=object)))


def test_base_regressor_of_a_tree():
    rng = np.random.default_rng(11)
    robot = random_robot(rng, 5, tree=True)
    W = sm.dim(robot)
    assert len(W.parameters) == len(sm.base_parameters(robot))
    _check(W, robot, {}, _batch(stacked_states(robot, 6, rng)))


def test_base_regressor_closed_loop():
    robot = sm.robots.load("sr400")
    values = sm.robots.values("sr400")
    W = sm.dim(robot)
    assert W.rows == robot.active_joints and W.result.shape == (6, 56)
    states = closed_states(robot, 6, np.random.default_rng(2), values)
    _check(W, robot, values, states)


def test_columns_of_parameters_without_effect_vanish():
    """A parameter with no effect (guide eq. 3.61) has a zero column; the columns are those
    of the table's symbols."""
    robot = sm.Robot.serial(2, alpha=[0, sympy.pi / 2])
    W = sm.dim(robot, base=False, friction=False)
    assert all(p.value == p.symbol for p in W.parameters)
    rng = np.random.default_rng(3)
    numbers = ResultFunction(W, {"G3": -9.81})(_batch(stacked_states(robot, 5, rng)))
    names = [p.name for p in W.parameters]
    base = sm.base_parameters(robot, friction=False)
    for name in base.no_effect:
        assert np.max(np.abs(numbers[:, :, names.index(name)])) < 1e-12, name
    for p in base.parameters:
        if p.symbol == sympy.Symbol(f"{p.field}{p.link}", real=True):
            assert np.max(np.abs(numbers[:, :, names.index(p.name)])) > 1e-3, p.name
    with pytest.raises(ValueError, match="floating"):
        sm.dim(sm.robots.load("satellite"))
