"""The filtered model (guide Appendix 4.5): Γ = d/dt(D1 χ) + D2 χ without accelerations.

Along smooth motions (analytic q, q̇, q̈), the time derivative of D1 χ by five-point
differences plus D2 χ is the inverse dynamic model's torque (Pinocchio for a tree, symoro's
projected model for the SR400's closed loop), to the differences' error; D1 χ is A(q) q̇.
"""

from __future__ import annotations

import numpy as np
import pytest
from dyn_reference import PinRobot
from mdh_reference import random_robot

import symoro as sm
from symoro.identification.regressor import regressor_values
from symoro.parameters.standard import without_wrench
from symoro.runtime.result import ResultFunction


def _motion(names, t, rng):
    a = rng.uniform(0.3, 1.0, (len(names), 2))
    w = 2 * np.pi * np.array([0.5, 1.0])
    q = {n: a[k, 0] * np.sin(w[0] * t) + a[k, 1] * np.cos(w[1] * t) for k, n in enumerate(names)}
    qd = {n: a[k, 0] * w[0] * np.cos(w[0] * t) - a[k, 1] * w[1] * np.sin(w[1] * t)
          for k, n in enumerate(names)}
    qdd = {n: -a[k, 0] * w[0] ** 2 * np.sin(w[0] * t) - a[k, 1] * w[1] ** 2 * np.cos(w[1] * t)
           for k, n in enumerate(names)}
    return q, qd, qdd


def _check(F, values, batch, torques, dt):
    chi = np.array(regressor_values(F, values))
    M = ResultFunction(F, values)(batch)
    p = len(chi)
    d1, d2 = M[:, :, :p] @ chi, M[:, :, p:] @ chi
    rate = (-d1[4:] + 8 * d1[3:-1] - 8 * d1[1:-3] + d1[:-4]) / (12 * dt)  # error O(dt⁴)
    got = rate + d2[2:-2]
    assert np.max(np.abs(got - torques[2:-2])) < 1e-8 * np.max(np.abs(torques))
    return d1


@pytest.mark.parametrize("seed, n, tree", [(3, 4, False), (6, 4, True)])
def test_filtered_model_of_a_tree(seed, n, tree):
    rng = np.random.default_rng(seed)
    robot = without_wrench(random_robot(rng, n, tree=tree))
    F = sm.filtered_model(robot)
    assert not any(s.name.startswith("QDP") for s in F.inputs)
    t = np.linspace(0.0, 1.0, 2001)
    joints = robot.moving_joints
    q, qd, qdd = _motion([robot.frame(j).q.name for j in joints], t, rng)
    batch = dict(q)
    for j in joints:
        name = robot.frame(j).q.name
        batch[robot.joint(j).QP.name], batch[robot.joint(j).QDP.name] = qd[name], qdd[name]
    pin = PinRobot(robot)
    torques = np.array([pin.rnea({k: v[i] for k, v in batch.items()}) for i in range(len(t))])
    d1 = _check(F, {}, batch, torques, t[1] - t[0])
    A = pin.crba({k: v[7] for k, v in batch.items()})
    velocity = np.array([batch[robot.joint(j).QP.name][7] for j in joints])
    assert np.allclose(d1[7], A @ velocity, atol=1e-10)


def test_filtered_model_of_a_closed_loop():
    """SR400: D2 from the time derivative of D1 (the projected model, guide eq. 4.40)."""
    from symoro.geometry.loops import loop_solution

    robot = sm.robots.load("sr400")
    values = sm.robots.values("sr400")
    F = sm.filtered_model(robot)
    t = np.linspace(0.0, 1.0, 2001)
    rng = np.random.default_rng(4)
    names = [robot.frame(a).q.name for a in robot.active_joints]
    q, qd, qdd = _motion(names, t, rng)
    batch = dict(q)
    for a in robot.active_joints:
        name = robot.frame(a).q.name
        batch[robot.joint(a).QP.name], batch[robot.joint(a).QDP.name] = qd[name], qdd[name]
    solution = loop_solution(robot)
    closed = ResultFunction(solution, values)(batch)[:, :, 0]
    for k, symbol in enumerate(solution.result):
        batch[symbol.name] = closed[:, k]
    torques = ResultFunction(sm.idm(robot), values)(
        {**batch, **{f"{w}{j}": 0.0 for w in ("FX", "FY", "FZ", "CX", "CY", "CZ")
                     for j in range(1, 9)}})[:, :, 0]
    _check(F, values, batch, torques, t[1] - t[0])
