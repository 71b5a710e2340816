"""Flexible joints (seed §IV-C): the three-step IDM and the DDM against the rigid twin.

The flexible IDM gives q̈f and Γr from q, q̇, q̈r; fed with Γr and the elastic torques
``−k (qf − qrf)``, the rigid DDM of the same tree (and Pinocchio's ``aba`` on the rigid twin)
must give back q̈r and q̈f.  Without friction the energy (kinetic + gravity + elastic) of a
simulation of the flexible DDM is conserved.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
import sympy
from dyn_reference import PinRobot, relative_error
from mdh_reference import random_robot, random_state
from moving_reference import FreeFlyer, random_floating_robot, rotation

import symoro as sm
from symoro.dynamics.flexible import flexible_ddm, flexible_idm

N_ROBOTS = 16


def _flexible(rng: np.random.Generator, robot: sm.Robot) -> sm.Robot:
    """About half of the moving joints made elastic (at least one), stiffness 10..100."""
    joints = list(robot.moving_joints)
    chosen = [j for j in joints if rng.random() < 0.5] or [joints[-1]]
    for j in chosen:
        robot = robot.replace_joint(j, eta=1, k=float(rng.uniform(10, 100)))
    return robot


def _robots() -> list[sm.Robot]:
    rng = np.random.default_rng(20261217)
    return [_flexible(rng, random_robot(rng, int(rng.integers(2, 6)), tree=k % 2 == 1,
                                        fixed_frames=k % 4 == 3, name=f"flex{k}"))
            for k in range(N_ROBOTS)]


ROBOTS = _robots()


def _elastic(robot: sm.Robot, values: dict, j: int) -> float:
    return -float(robot.joint(j).k) * values[robot.frame(j).q.name]


@pytest.mark.parametrize("k", range(N_ROBOTS))
def test_flexible_idm_fed_to_the_rigid_ddm_gives_the_accelerations_back(k):
    robot = ROBOTS[k]
    flexible = set(sm.dynamics.flexible.flexible_joints(robot))
    idm, ddm = flexible_idm(robot), sm.ddm(sm.rigid_robot(robot))
    assert [s.name for s in idm.outputs] == [
        f"{'QDP' if j in flexible else 'GAM'}{j}" for j in robot.moving_joints]
    reference = PinRobot(robot)
    rng = np.random.default_rng(700 + k)
    for _ in range(2):
        values = random_state(rng, robot)
        out = idm.evaluate({s.name: values[s.name] for s in idm.inputs})
        torques = dict(values)
        for j in robot.moving_joints:
            torques[robot.joint(j).GAM.name] = (_elastic(robot, values, j) if j in flexible
                                                else out[f"GAM{j}"])
        qdd = ddm.evaluate({s.name: torques[s.name] for s in ddm.inputs})
        expected = [out[f"QDP{j}"] if j in flexible else values[f"QDP{j}"]
                    for j in robot.moving_joints]
        got = [qdd[f"QDP{j}"] for j in robot.moving_joints]
        assert relative_error(got, expected) < 1e-9
        assert relative_error(reference.aba(torques), expected) < 1e-9


@pytest.mark.parametrize("k", range(0, N_ROBOTS, 2))
def test_flexible_ddm_is_aba_with_the_elastic_torques(k):
    robot = ROBOTS[k]
    flexible = set(sm.dynamics.flexible.flexible_joints(robot))
    model = sm.ddm(robot)
    assert model == flexible_ddm(robot)
    names = {s.name for s in model.inputs}
    assert not {f"GAM{j}" for j in flexible} & names
    reference = PinRobot(robot)
    rng = np.random.default_rng(800 + k)
    values = random_state(rng, robot)
    for j in flexible:
        values[f"GAM{j}"] = _elastic(robot, values, j)
    out = model.evaluate({s.name: values[s.name] for s in model.inputs})
    got = [out[f"QDP{j}"] for j in robot.moving_joints]
    assert relative_error(got, reference.aba(values)) < 1e-9


def test_reference_positions_of_the_springs():
    robot = ROBOTS[1]
    flexible = sm.dynamics.flexible.flexible_joints(robot)
    model = flexible_ddm(robot, reference=True)
    assert {f"QR{j}" for j in flexible} <= {s.name for s in model.inputs}
    rng = np.random.default_rng(3)
    values = random_state(rng, robot) | {f"QR{j}": float(rng.uniform(-1, 1)) for j in flexible}
    shifted = flexible_ddm(robot).evaluate(
        {s.name: values[s.name] for s in flexible_ddm(robot).inputs} | {
            f"GAM{j}": 0.0 for j in flexible})
    # the elastic torque of a spring at qr: −k (q − qr) = −k q + k qr; compare with a DDM
    # whose rigid twin gets that torque
    torques = dict(values)
    for j in flexible:
        torques[f"GAM{j}"] = -float(robot.joint(j).k) * (values[robot.frame(j).q.name]
                                                        - values[f"QR{j}"])
    rigid = sm.ddm(sm.rigid_robot(robot))
    expected = rigid.evaluate({s.name: torques[s.name] for s in rigid.inputs})
    got = model.evaluate({s.name: values[s.name] for s in model.inputs})
    assert relative_error([got[k] for k in expected], list(expected.values())) < 1e-9
    assert shifted.keys() == got.keys()


def _energy(reference: PinRobot, robot: sm.Robot, q: np.ndarray, qd: np.ndarray) -> float:
    model, data = reference.model, reference.data
    kinetic = pin.computeKineticEnergy(model, data, q, qd)   # the rotors' ½ IA q̇² included
    potential = pin.computePotentialEnergy(model, data, q)
    elastic = sum(0.5 * float(robot.joint(j).k) * q[n] ** 2
                  for n, j in enumerate(robot.moving_joints) if robot.joint(j).eta == 1)
    return kinetic + potential + elastic


def _named(robot: sm.Robot, q: np.ndarray, qd: np.ndarray) -> dict:
    values = {}
    for n, j in enumerate(robot.moving_joints):
        values[robot.frame(j).q.name] = q[n]
        values[robot.joint(j).QP.name] = qd[n]
    return values


@pytest.mark.parametrize("k", [0, 3, 6])
def test_energy_is_conserved_without_friction(k):
    """RK4 of the flexible DDM, Γr = 0, FS = FV = 0, no external wrench: the kinetic, the
    gravity and the elastic energies sum to a constant (Pinocchio's kinetic and potential
    energies, the springs' ½ k q²)."""
    robot = ROBOTS[k]
    for j in robot.moving_joints:
        robot = robot.replace_link(j, FS=0, FV=0)
    for j in range(1, robot.nl + 1):
        robot = robot.replace_link(j, FX=0, FY=0, FZ=0, CX=0, CY=0, CZ=0)
    model = sm.ddm(robot)
    f = model.compile()
    joints = list(robot.moving_joints)
    reference = PinRobot(robot)
    fixed = {s.name: 0.0 for s in model.inputs if s.name.startswith("GAM")}

    def qdd(q, qd):
        args = _named(robot, q, qd) | fixed
        out = f(**{s.name: args[s.name] for s in model.inputs})
        return np.array([out[f"QDP{j}"] for j in joints])

    rng = np.random.default_rng(k)
    q, qd = rng.uniform(-0.5, 0.5, len(joints)), rng.uniform(-1, 1, len(joints))
    h = 2e-3
    energies = [_energy(reference, robot, q, qd)]
    for _ in range(150):
        k1q, k1v = qd, qdd(q, qd)
        k2q, k2v = qd + h / 2 * k1v, qdd(q + h / 2 * k1q, qd + h / 2 * k1v)
        k3q, k3v = qd + h / 2 * k2v, qdd(q + h / 2 * k2q, qd + h / 2 * k2v)
        k4q, k4v = qd + h * k3v, qdd(q + h * k3q, qd + h * k3v)
        q = q + h / 6 * (k1q + 2 * k2q + 2 * k3q + k4q)
        qd = qd + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
        energies.append(_energy(reference, robot, q, qd))
    energies = np.array(energies)
    scale = np.max(np.abs(energies - np.mean(energies))) + abs(np.mean(energies))
    assert np.ptp(energies) / scale < 1e-6, np.ptp(energies)
    assert np.ptp(qd) > 0 or np.max(np.abs(qd)) > 0                 # it moved


def test_highspeed_machine_idm_and_ddm_are_the_flexible_models():
    robot = sm.robots.load("highspeed")
    idm, ddm = sm.idm(robot), sm.ddm(robot)
    assert idm == flexible_idm(robot) and ddm == flexible_ddm(robot)
    assert [s.name for s in idm.outputs] == ["QDP1", "QDP2", "QDP3", "QDP4", "GAM5", "QDP6",
                                             "QDP7", "QDP8", "GAM9", "QDP10", "QDP11", "QDP13"]
    assert sorted(s.name for s in ddm.inputs if s.name.startswith("GAM")) == ["GAM5", "GAM9"]
    # its rigid twin keeps the Newton-Euler model
    rigid = sm.idm(sm.rigid_robot(robot))
    assert [s.name for s in rigid.outputs] == [f"GAM{j}" for j in robot.moving_joints]
    numeric = robot.subs(sm.robots.values("highspeed"))
    idm_n, ddm_n = flexible_idm(numeric), flexible_ddm(numeric)
    rng = np.random.default_rng(12)
    values = random_state(rng, numeric)
    out = idm_n.evaluate({s.name: values[s.name] for s in idm_n.inputs})
    values.update(GAM5=out["GAM5"], GAM9=out["GAM9"])
    back = ddm_n.evaluate({s.name: values[s.name] for s in ddm_n.inputs})
    for j in numeric.moving_joints:
        expected = values[f"QDP{j}"] if j in (5, 9) else out[f"QDP{j}"]
        assert back[f"QDP{j}"] == pytest.approx(expected, rel=1e-9, abs=1e-6)


def test_flexible_joints_on_a_floating_base():
    """A floating tree with elastic joints: the base and the elastic accelerations of the IDM
    equal the free-flyer ``aba`` with the elastic torques and the rigid joints' Γr."""
    rng = np.random.default_rng(14)
    robot = _flexible(rng, random_floating_robot(rng, 4, tree=True, name="floatflex"))
    flexible = set(sm.dynamics.flexible.flexible_joints(robot))
    idm = sm.idm(robot)
    ff = FreeFlyer(robot)
    values = random_state(rng, robot)
    R, p = rotation(rng), rng.normal(size=3)
    G0 = R.T @ rng.uniform(-10, 10, 3)
    twist = rng.uniform(-1, 1, 6)
    values.update(zip(["VX", "VY", "VZ", "WX", "WY", "WZ"], twist, strict=True))
    values.update(G1=G0[0], G2=G0[1], G3=G0[2])
    out = idm.evaluate({s.name: values[s.name] for s in idm.inputs})
    ff.set_gravity(R, G0)
    q = ff.configuration(values, R, p)
    v = np.concatenate([twist, ff.joint_vector(values, "QP")])
    tau = np.array([_elastic(robot, values, j) if j in flexible else out[f"GAM{j}"]
                    for j in ff.joints]) - ff.friction(values)
    a = pin.aba(ff.model, ff.data, q, v, np.concatenate([np.zeros(6), tau]), ff.fext())
    base = np.array([out[n] for n in ("VPB1", "VPB2", "VPB3", "WPB1", "WPB2", "WPB3")])
    assert relative_error(base, np.concatenate([a[:3] + np.cross(twist[3:], twist[:3]),
                                                a[3:6]])) < 1e-9
    expected = [a[6 + n] if j in flexible else values[f"QDP{j}"]
                for n, j in enumerate(ff.joints)]
    got = [out[f"QDP{j}"] if j in flexible else values[f"QDP{j}"] for j in ff.joints]
    assert relative_error(got, expected) < 1e-9


def test_flexible_joints_in_closed_loops_are_refused():
    robot = sm.robots.load("sr400").replace_joint(2, eta=1, k=sympy.Symbol("K2", real=True))
    with pytest.raises(ValueError, match="closed loops"):
        flexible_idm(robot)
