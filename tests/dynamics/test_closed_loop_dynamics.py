"""Closed loops: the projected models against virtual work on the tree (SR400, AKR-3000).

The reference never uses the kinematic constraint equations: the loop is closed numerically
here (Gauss–Newton on ``0Tk = 0Tk+B``), G = ∂q/∂qa comes from central differences of that
solution, and the passive accelerations from second differences along q̇a.  Then, by virtual
work, ``Γa = Gᵀ Γtree(q, q̇, q̈)`` with the tree's own inverse dynamic model.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import pytest
from dyn_reference import relative_error

import symoro as sm
from symoro.dynamics.closed_loop import (
    closed_loop_ccg,
    closed_loop_ddm,
    closed_loop_idm,
    closed_loop_inertia_matrix,
)


@lru_cache(maxsize=None)
def _sample(name: str):
    robot = sm.robots.load(name)
    return robot.subs(sm.robots.values(name))


@lru_cache(maxsize=None)
def _closure(name: str):
    """Loop residual as a function of the joint variables (dict -> vector)."""
    robot = _sample(name)
    pairs = []
    for k, kb in robot.loops:
        mk, mkb = sm.transform(robot, 0, k), sm.transform(robot, 0, kb)
        pairs.append((mk.compile(), mkb.compile(), mk, mkb))

    def residual(q: dict) -> np.ndarray:
        out = []
        for fk, fkb, mk, mkb in pairs:
            a = _matrix(fk, mk, q)
            b = _matrix(fkb, mkb, q)
            out.append((a[:3, :] - b[:3, :]).ravel())
        return np.concatenate(out)

    return residual


def _matrix(f, model, q) -> np.ndarray:
    out = f(**{s.name: q[s.name] for s in model.inputs})
    M = np.eye(4)
    for (r, c), entry in np.ndenumerate(np.array(model.result, dtype=object)):
        M[r, c] = out[entry.name] if entry.is_Symbol else float(entry)
    return M


def _unknowns(robot) -> list[str]:
    return [robot.frame(j).q.name for j in range(1, robot.nj + 1)
            if robot.frame(j).mu == 0 and robot.frame(j).q is not None]


def close(name: str, q: dict, tol: float = 1e-14) -> dict:
    """The unknown joint variables closing the loops, from the values in ``q``."""
    robot = _sample(name)
    residual = _closure(name)
    names = _unknowns(robot)
    q = dict(q)
    x = np.array([q[n] for n in names])
    for _ in range(60):
        q.update(zip(names, x, strict=True))
        r = residual(q)
        if np.max(np.abs(r)) < tol:
            return q
        J = np.empty((r.size, x.size))
        for c in range(x.size):
            h = 1e-7
            qp = dict(q)
            qp[names[c]] = x[c] + h
            qm = dict(q)
            qm[names[c]] = x[c] - h
            J[:, c] = (residual(qp) - residual(qm)) / (2 * h)
        x = x - np.linalg.lstsq(J, r, rcond=None)[0]
    raise AssertionError(f"{name}: the loops did not close ({np.max(np.abs(r))})")


def _start(name: str, rng: np.random.Generator) -> dict:
    robot = _sample(name)
    q = {robot.frame(a).q.name: float(rng.uniform(-0.6, 0.6)) for a in robot.active_joints}
    if name == "sr400":  # near the parallelogram: th8 = th2 − th7, th3 = th7 − th2 + π/2
        q.update(th3=q["th7"] - q["th2"] + np.pi / 2, th8=q["th2"] - q["th7"], th9=0.0)
    if name == "akr3000":  # actuator lengths where both triangles close
        q.update(r5=1.0 + 0.1 * q["r5"], r6=0.45 + 0.1 * q["r6"])
    return q


def _closed_state(name: str, rng: np.random.Generator):
    """A closed configuration, G = ∂q/∂qa and the passive velocities and accelerations."""
    robot = _sample(name)
    base = _start(name, rng)
    for key, value in _reference_start(name).items():
        base.setdefault(key, value)
    q0 = close(name, base)
    active = [robot.frame(a).q.name for a in robot.active_joints]
    names = [robot.frame(j).q.name for j in range(1, robot.nj + 1) if robot.frame(j).q]

    def solve(qa: np.ndarray) -> np.ndarray:
        q = dict(q0)
        q.update(zip(active, qa, strict=True))
        q = close(name, q)
        return np.array([q[n] for n in names])

    qa0 = np.array([q0[n] for n in active])
    h = 1e-5
    G = np.column_stack([(solve(qa0 + h * e) - solve(qa0 - h * e)) / (2 * h)
                         for e in np.eye(len(active))])
    qd_a = rng.uniform(-1, 1, len(active))
    qdd_a = rng.uniform(-1, 1, len(active))
    s = 1e-4
    curvature = (solve(qa0 + s * qd_a) - 2 * solve(qa0) + solve(qa0 - s * qd_a)) / s ** 2
    q = solve(qa0)
    return robot, dict(zip(names, q, strict=True)), G, G @ qd_a, G @ qdd_a + curvature, qd_a, qdd_a


def _reference_start(name: str) -> dict:
    robot = _sample(name)
    return {robot.frame(j).q.name: 0.3 for j in range(1, robot.nj + 1) if robot.frame(j).q}


def _values(robot, q: dict, qd: np.ndarray, qdd: np.ndarray, gam: np.ndarray | None = None):
    values = dict(q)
    joints = [j for j in range(1, robot.nj + 1) if robot.frame(j).q]
    for n, j in enumerate(joints):
        values[robot.joint(j).QP.name] = float(qd[n])
        values[robot.joint(j).QDP.name] = float(qdd[n])
    if gam is not None:
        for a, g in zip(robot.active_joints, gam, strict=True):
            values[robot.joint(a).GAM.name] = float(g)
    return values


@pytest.fixture(scope="module")
def sr400_models():
    robot = _sample("sr400")
    return {"tree": sm.idm(robot, tree=True), "idm": closed_loop_idm(robot),
            "inm": closed_loop_inertia_matrix(robot), "ccg": closed_loop_ccg(robot),
            "ddm": closed_loop_ddm(robot)}


def _evaluate(model, values):
    return model.evaluate({s.name: values[s.name] for s in model.inputs})


def test_sr400_projected_torques_equal_virtual_work(sr400_models):
    rng = np.random.default_rng(40)
    tree, projected = sr400_models["tree"], sr400_models["idm"]
    for _ in range(3):
        robot, q, G, qd, qdd, qd_a, qdd_a = _closed_state("sr400", rng)
        values = _values(robot, q, qd, qdd)
        gam_tree = np.array([_evaluate(tree, values)[s.name] for s in tree.outputs])
        rows = [j - 1 for j in robot.moving_joints]  # tree joints among 1..NJ
        expected = G[rows].T @ gam_tree
        got = _evaluate(projected, values)
        got = np.array([got[f"GAM{a}"] for a in robot.active_joints])
        assert relative_error(got, expected) < 1e-6


def test_sr400_direct_model_inverts_the_inverse_one(sr400_models):
    rng = np.random.default_rng(41)
    models = sr400_models
    for _ in range(3):
        robot, q, G, qd, qdd, qd_a, qdd_a = _closed_state("sr400", rng)
        gam = rng.uniform(-5, 5, len(robot.active_joints))
        values = _values(robot, q, qd, qdd, gam)
        out = _evaluate(models["ddm"], values)
        qdd_a = np.array([out[f"QDP{a}"] for a in robot.active_joints])
        values.update({robot.joint(a).QDP.name: float(x)
                       for a, x in zip(robot.active_joints, qdd_a, strict=True)})
        back = _evaluate(models["idm"], values)
        assert relative_error([back[f"GAM{a}"] for a in robot.active_joints], gam) < 1e-9
        # and Γa = Ac q̈a + Hc, Ac symmetric positive definite
        A = models["inm"].numeric({s.name: values[s.name] for s in models["inm"].inputs})
        H = _evaluate(models["ccg"], values)
        H = np.array([H[f"H{a}"] for a in robot.active_joints])
        assert np.allclose(A, A.T, rtol=0, atol=0)
        assert np.linalg.eigvalsh(A).min() > 0
        assert relative_error(A @ qdd_a + H, gam) < 1e-9


def test_akr3000_projected_torques_equal_virtual_work():
    """Two loops, prismatic actuators, non-parallelogram: the same virtual-work check."""
    robot = _sample("akr3000")
    tree, projected = sm.idm(robot, tree=True), closed_loop_idm(robot)
    rng = np.random.default_rng(42)
    robot, q, G, qd, qdd, qd_a, qdd_a = _closed_state("akr3000", rng)
    values = _values(robot, q, qd, qdd)
    gam_tree = np.array([_evaluate(tree, values)[s.name] for s in tree.outputs])
    rows = [j - 1 for j in robot.moving_joints]
    got = _evaluate(projected, values)
    got = np.array([got[f"GAM{a}"] for a in robot.active_joints])
    assert relative_error(got, G[rows].T @ gam_tree) < 1e-6


def test_a_robot_without_loop_is_refused():
    with pytest.raises(ValueError, match="no closed loop"):
        closed_loop_idm(sm.robots.load("rx90"))


@pytest.mark.parametrize("name", ["sr400", "akr3000"])
def test_the_generic_models_of_a_closed_loop_are_the_projected_ones(name):
    """``sm.idm`` & co. never return the tree's model of a closed loop silently (SPEC §4)."""
    robot = sm.robots.load(name)
    pairs = ((sm.idm, closed_loop_idm), (sm.ccg, closed_loop_ccg),
             (sm.inertia_matrix, closed_loop_inertia_matrix), (sm.ddm, closed_loop_ddm))
    for generic, projected in pairs:
        model, expected = generic(robot), projected(robot)
        assert model.equations == expected.equations and model.outputs == expected.outputs
        assert [s.name for s in model.outputs] != [s.name for s in
                                                   generic(robot, tree=True).outputs]
