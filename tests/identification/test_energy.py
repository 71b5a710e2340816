"""The energy identification model (guide §3.6.3.2): h χ is the total energy.

- ``h χ = ½ q̇ᵀ A q̇ + U`` with A from the inertia matrix model and the potential energy
  ``U = −Σ gᵀ (Mj 0Pj + 0Rj MSj)`` from the tests' own numeric transforms;
- base parameters: the same energy up to a constant (the parameters without effect);
- along a motion, ``d(h χ)/dt = Γᵀ q̇`` and ``H(t2) − H(t1) = ∫ Γᵀ q̇ dt`` with the torques
  of Pinocchio's rnea (no friction: it dissipates).
"""

from __future__ import annotations

import numpy as np
import pytest
from dyn_reference import PinRobot
from ident_reference import stacked_states
from mdh_reference import mdh_matrix, random_robot

import symoro as sm
from symoro.identification.regressor import regressor_values
from symoro.parameters.standard import without_wrench
from symoro.runtime.result import ResultFunction


def _potential(robot, values):
    """−Σ gᵀ (Mj 0Pj + 0Rj MSj), the transforms multiplied here in NumPy."""
    g = np.array([float(x) for x in robot.G])
    T = {0: np.eye(4)}
    U = 0.0
    for j in range(1, robot.nl + 1):
        f = robot.frame(j)
        q = values[f.q.name] if f.q is not None else 0.0
        zero = {f.q: q} if f.q is not None else {}
        numbers = [float(getattr(f, k).subs(zero)) for k in ("gamma", "b", "alpha", "d",
                                                              "theta", "r")]
        T[j] = T[f.ant] @ mdh_matrix(*numbers)
        link = robot.link(j)
        ms = np.array([float(link.MX), float(link.MY), float(link.MZ)])
        U -= g @ (float(link.M) * T[j][:3, 3] + T[j][:3, :3] @ ms)
    return U


def _kinetic(robot, values):
    A = sm.inertia_matrix(robot)
    numbers = A.numeric({s.name: values[s.name] for s in A.inputs})
    qd = np.array([values[robot.joint(j).QP.name] for j in robot.moving_joints])
    return 0.5 * qd @ numbers @ qd


def _energy(model, values, states):
    chi = np.array(regressor_values(model, values))
    return (ResultFunction(model, values)(states)[:, 0, :] @ chi)


@pytest.mark.parametrize("seed, n, tree", [(1, 4, False), (2, 5, True), (4, 3, False)])
def test_energy_is_kinetic_plus_potential(seed, n, tree):
    rng = np.random.default_rng(seed)
    robot = random_robot(rng, n, tree=tree, fixed_frames=seed == 2)
    states = stacked_states(robot, 5, rng)
    batch = {k: np.array([s[k] for s in states]) for k in states[0]}
    expected = np.array([_kinetic(robot, s) + _potential(robot, s) for s in states])
    got = _energy(sm.energy_model(robot, base=False), {}, batch)
    assert np.allclose(got, expected, rtol=1e-9, atol=1e-9)
    base = _energy(sm.energy_model(robot), {}, batch)  # up to the constant of no effect
    assert np.allclose(base - base[0], expected - expected[0], rtol=1e-9, atol=1e-9)


def test_power_along_a_motion():
    """d(hχ)/dt = Γᵀ q̇ and ΔH = ∫ Γᵀ q̇ dt on a smooth motion of a random robot."""
    rng = np.random.default_rng(8)
    robot = random_robot(rng, 4, tree=False, wrench=False)
    for j in robot.moving_joints:  # friction dissipates: not in H
        robot = robot.replace_link(j, FS=0, FV=0)
    t = np.linspace(0.0, 1.0, 801)
    amplitude = rng.uniform(0.3, 1.0, (4, 2))
    names = [robot.frame(j).q.name for j in robot.moving_joints]
    q = {n: a[0] * np.sin(2 * np.pi * t) + a[1] * np.cos(4 * np.pi * t) for n, a in
         zip(names, amplitude, strict=False)}
    qd = {n: a[0] * 2 * np.pi * np.cos(2 * np.pi * t) - a[1] * 4 * np.pi * np.sin(4 * np.pi * t)
          for n, a in zip(names, amplitude, strict=False)}
    qdd = {n: -a[0] * (2 * np.pi) ** 2 * np.sin(2 * np.pi * t)
           - a[1] * (4 * np.pi) ** 2 * np.cos(4 * np.pi * t)
           for n, a in zip(names, amplitude, strict=True)}
    batch = dict(q)
    for j, n in zip(robot.moving_joints, names, strict=False):
        batch[robot.joint(j).QP.name] = qd[n]
        batch[robot.joint(j).QDP.name] = qdd[n]
    H = _energy(sm.energy_model(robot), {}, batch)
    pin = PinRobot(without_wrench(robot))
    power = np.array([pin.rnea({k: v[i] for k, v in batch.items()}) @
                      np.array([batch[robot.joint(j).QP.name][i] for j in robot.moving_joints])
                      for i in range(len(t))])
    dt = t[1] - t[0]
    dH = (H[2:] - H[:-2]) / (2 * dt)
    scale = np.max(np.abs(power))
    assert np.max(np.abs(dH - power[1:-1])) < 1e-3 * scale
    integral = dt / 3 * (power[0] + power[-1] + 4 * power[1:-1:2].sum() + 2 * power[2:-1:2].sum())
    assert abs(integral - (H[-1] - H[0])) < 1e-6 * max(1.0, np.max(np.abs(H)))


def test_energy_model_of_a_closed_loop():
    """SR400: the passive joints' velocities come from the loops (guide eq. 4.42)."""
    model = sm.energy_model(sm.robots.load("sr400"))
    assert {"QP3", "QP8", "QP9"}.isdisjoint(s.name for s in model.inputs)
    assert model.kind == "energy" and model.result.shape == (1, 42)
