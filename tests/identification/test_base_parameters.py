"""Base inertial parameters: the symbolic rules against the numerical method and Pinocchio.

On random robots (serial and tree, prismatic joints, γ, b and θ, r offsets, fixed frames,
friction, rotor inertia, vertical and tilted gravity):

- the number of symbolic base parameters equals the rank of the regressor of every standard
  parameter, built from Pinocchio's ``computeJointTorqueRegressor`` plus the IA, FS, FV
  columns (rank by singular values, tolerance ``max(r, c) ε σmax`` — NumPy's default, the
  guide's eq. A3-5 with σ for |Rii| — and a gap of at least 1e6 below it);
- the inverse dynamic model of the robot of base parameters equals the standard one
  (Pinocchio's rnea + armature + friction) at random states, to 1e-9 relative;
- the columns of the base regressor span the same space as Pinocchio's regressor.
"""

from __future__ import annotations

import numpy as np
import pytest
import sympy
from dyn_reference import PinRobot
from ident_reference import numeric_rank, pin_regressor, stacked_states
from mdh_reference import random_robot

import symoro as sm
from symoro.parameters.standard import parameter_robot, without_wrench
from symoro.runtime.result import ResultFunction

N_ROBOTS = 50
STATES = 36  # rows = STATES × joints, well above the 13 columns per link


def _robots() -> list[sm.Robot]:
    """1 to 5 links; odd ones trees, one in five with fixed frames, one in three with a
    vertical gravity (redrawn until the robot is what its index asks for)."""
    rng = np.random.default_rng(20261216)
    out = []
    for k in range(N_ROBOTS):
        n = int(rng.integers(2 if k % 5 == 4 else 1, 6))
        for _ in range(50):
            robot = random_robot(rng, n, tree=k % 2 == 1, fixed_frames=k % 5 == 4,
                                 wrench=False, name=f"ident{k}")
            fixed_ok = k % 5 != 4 or any(f.sigma == 2 for f in robot.frames)
            tree_ok = k % 2 == 0 or n < 3 or robot.structure == sm.Structure.TREE
            if fixed_ok and tree_ok:
                break
        if k % 3 == 0:  # vertical gravity: the special rules of the first links apply
            robot = robot.replace(G=(sympy.Integer(0), sympy.Integer(0), sympy.Float(-9.81)))
        out.append(robot)
    return out


ROBOTS = _robots()


def _base_regressor(robot, base, states):
    """W of the base parameters from the inverse dynamic model of the table of their
    symbols (linear in them, without wrench): column k is the model at χ = e_k."""
    symbolic = parameter_robot(robot, base.parameters)
    model = sm.idm(symbolic)
    f = ResultFunction(model)
    names = [p.name for p in base.parameters]
    batch = {k: np.array([s[k] for s in states]) for k in states[0]}
    columns = []
    for k in range(len(names) + 1):
        chi = {n: float(i == k) for i, n in enumerate(names)}
        columns.append(f({**batch, **chi})[:, :, 0])
    zero = columns.pop()
    W = np.stack([c - zero for c in columns], axis=-1)  # (states, joints, parameters)
    return W, zero


@pytest.mark.parametrize("k", range(N_ROBOTS))
def test_symbolic_base_parameters_on_random_robots(k):
    robot = ROBOTS[k]
    base = sm.base_parameters(robot)
    rng = np.random.default_rng(k)
    states = stacked_states(robot, STATES, rng)
    Y = pin_regressor(robot, states)
    rank, gap = numeric_rank(Y)
    assert rank == len(base.parameters), (base.names, rank)
    assert gap > 1e6
    W, zero = _base_regressor(robot, base, states)
    assert np.all(zero == 0)  # no term without a parameter
    chi = np.array([float(p.value) for p in base.parameters])
    reference = PinRobot(without_wrench(robot))
    for i, values in enumerate(states):
        expected = reference.rnea(values)
        got = W[i] @ chi
        assert np.max(np.abs(got - expected)) <= 1e-9 * max(1.0, np.max(np.abs(expected)))
    W2 = W.reshape(-1, W.shape[-1])
    assert numeric_rank(W2)[0] == rank
    assert numeric_rank(np.hstack([W2, Y]))[0] == rank  # the same column space


def test_random_robots_cover_the_cases():
    """The set holds what the issue asks for: trees, prismatic joints, fixed frames, γ, b,
    vertical and tilted gravity, friction and rotor inertia."""
    kinds = {"tree": 0, "prismatic": 0, "fixed": 0, "gamma": 0, "b": 0, "vertical": 0,
             "tilted": 0}
    for robot in ROBOTS:
        kinds["tree"] += robot.structure == sm.Structure.TREE
        kinds["prismatic"] += any(f.sigma == 1 for f in robot.frames)
        kinds["fixed"] += any(f.sigma == 2 for f in robot.frames)
        kinds["gamma"] += any(f.gamma != 0 for f in robot.frames)
        kinds["b"] += any(f.b != 0 for f in robot.frames)
        vertical = robot.G[0] == 0 and robot.G[1] == 0
        kinds["vertical"] += vertical
        kinds["tilted"] += not vertical
        assert all(robot.link(j).FV != 0 and robot.link(j).IA != 0
                   for j in robot.moving_joints)
    assert len(ROBOTS) >= 50 and min(kinds.values()) >= 5, kinds


def _pin_counts(name, rotor, friction, count=30):
    robot = sm.robots.load(name).subs(sm.robots.values(name))
    rng = np.random.default_rng(1)
    return numeric_rank(pin_regressor(robot, stacked_states(robot, count, rng),
                                      rotor=rotor, friction=friction))[0]


@pytest.mark.parametrize("name, rotor, friction, expected", [
    ("rx90", True, False, 40), ("rx90", False, False, 36), ("rx90", True, True, 52),
    ("stanford", True, False, 37), ("stanford", False, False, 33),
    ("stanford", True, True, 49)])
def test_known_counts(name, rotor, friction, expected):
    """The issue's counts (gravity along z0), symbolic and numeric (Pinocchio)."""
    robot = sm.robots.load(name)
    assert len(sm.base_parameters(robot, rotor=rotor, friction=friction)) == expected
    assert _pin_counts(name, rotor, friction) == expected


def test_rx90_relations():
    """The classical RX-90 groupings (guide §3.5.2, eq. 3.90)."""
    base = sm.base_parameters(sm.robots.load("rx90"), friction=False)
    s = {p.name: p.value for p in base.parameters}
    D3, RL4 = sympy.symbols("D3 RL4", real=True)
    M = {j: sympy.Symbol(f"M{j}", real=True) for j in range(1, 7)}
    sym = lambda n: sympy.Symbol(n, real=True)  # noqa: E731
    assert sympy.expand(s["ZZR1"] - (sym("ZZ1") + sym("IA1") + sym("YY2") + sym("YY3")
                                     + D3**2 * (M[3] + M[4] + M[5] + M[6]))) == 0
    assert sympy.expand(s["MYR3"] - (sym("MY3") + sym("MZ4") + RL4 * (M[4] + M[5] + M[6]))) \
        == 0
    assert sympy.expand(s["XXR6"] - (sym("XX6") - sym("YY6"))) == 0
    assert s["MX6"] == sym("MX6")
    assert {"XX1", "MX1", "MY1", "MZ2", "M1"} <= set(base.no_effect)
    assert "IA1" in base.grouped and "IA2" in base.grouped


def test_sr400_loop_grouped():
    """The parallelogram of the SR400 (guide §4.5.2): the numerical method finds no more."""
    robot = sm.robots.load("sr400")
    values = sm.robots.values("sr400")
    assert len(sm.base_parameters(robot, friction=False)) == 42
    base = sm.base_parameters(robot)
    numeric = sm.numeric_base_parameters(robot, values)
    assert len(base) == numeric.rank == 56 and numeric.gap > 1e6
    steps = " ".join(step.rule for step in base.steps)
    assert "parallelogram loop: links 2 and 8" in steps and "links 3 and 7" in steps
    assert "FV8" in base.grouped


def test_numeric_method_matches_the_symbolic_choice():
    """QR without pivoting keeps the first independent columns (guide App. 4.3 b): the
    same slots as the symbolic rules, for the RX-90; β regroups the numbers."""
    robot = sm.robots.load("rx90")
    values = sm.robots.values("rx90")
    base = sm.base_parameters(robot)
    numeric = sm.numeric_base_parameters(robot, values)
    slots = [f"{p.field}{p.link}" for p in base.parameters]
    assert list(numeric.independent) == slots
    standard = {k: v for k, v in values.items()}
    expected = base.values(standard)
    got = numeric.base_values(standard)
    for p, slot in zip(base.parameters, slots, strict=False):
        assert abs(got[slot] - expected[p.name]) <= 1e-8 * max(1.0, abs(expected[p.name]))
    assert set(numeric.no_effect()) == set(base.no_effect)


def test_eq_4_14_zz_term_uses_alpha_j():
    """Guide eq. 4.14 prints ``ZZRi = ZZi + YYj SSαi + …``; the transfer gives SSαj (as the
    other rows, and eq. 3.90 for γ = 0): checked on a two-link tree-like pair where αi ≠ αj."""
    a1, a2 = sympy.Rational(3, 10), sympy.Rational(7, 10)
    robot = sm.Robot.serial(2, alpha=[a1, a2], G=[0, 0, 0])
    base = sm.base_parameters(robot, friction=False, rotor=False)
    steps = [s for s in base.steps if s.rule.startswith("revolute joint 2")]
    assert steps
    yy2 = sympy.Symbol("YY2", real=True)
    zz1 = [p for p in base.parameters if p.link == 1 and p.field == "ZZ"][0].value
    assert sympy.simplify(zz1.coeff(yy2) - sympy.sin(a2) ** 2) == 0
    assert sympy.simplify(zz1.coeff(yy2) - sympy.sin(a1) ** 2) != 0


def test_display():
    base = sm.base_parameters(sm.robots.load("rx90"), friction=False)
    text = base.to_text()
    assert text.splitlines()[0].startswith("Base inertial parameters of RX90: 40")
    assert "XXR2 = " in text and "Theorem 1" in text
    assert r"\mathit{XXR}_{2} &=" in base.to_latex()
    html = base._repr_html_()
    assert html.count("<tr>") == 41 and "XXR2" in html
    assert "40 base parameters" in repr(base)


@pytest.mark.parametrize("name", ["rx90", "stanford", "sr400"])
def test_idm_in_base_parameters(name):
    """``sm.idm(robot, base=True)`` equals the standard IDM once the parameters are regrouped
    (closed loops: at closed configurations, on the active joints)."""
    from symoro.identification.numeric_base import closed_states

    robot = sm.robots.load(name)
    values = sm.robots.values(name)
    standard, base = sm.idm(robot), sm.idm(robot, base=True)
    assert base.ops().mul < standard.ops().mul
    rng = np.random.default_rng(4)
    if robot.n_loops:
        states = closed_states(robot, 6, rng, values)
    else:
        states = {k: np.array([s[k] for s in stacked_states(robot, 6, rng)])
                  for k in stacked_states(robot, 1, rng)[0]}
    for s in set(standard.inputs) | set(base.inputs):  # the wrench: any numbers
        if s.name[:2] in ("FX", "FY", "FZ", "CX", "CY", "CZ"):
            states[s.name] = rng.uniform(-1, 1, 6)
    grouped = sm.base_parameters(robot).values(values)
    expected = ResultFunction(standard, values)(states)
    got = ResultFunction(base, {**values, **grouped})(states)
    assert np.max(np.abs(got - expected)) <= 1e-9 * np.max(np.abs(expected))
    if robot.n_loops:
        with pytest.raises(ValueError, match="equivalent tree"):
            sm.idm(robot, base=True, tree=True)


def test_general_loops_akr3000():
    """Two triangular loops cut at revolute joints (guide §4.5.1, eq. 4.51): the symbolic
    count is the numeric rank, and the IDM in base parameters is the standard one."""
    from symoro.identification.numeric_base import closed_states

    robot = sm.robots.load("akr3000")
    values = sm.robots.values("akr3000")
    base = sm.base_parameters(robot)
    assert len(base) == sm.numeric_base_parameters(robot, values).rank == 79
    assert any("eq. 4.51" in step.rule for step in base.steps)
    numeric = robot.subs(values)
    grouped = sm.base_parameters(numeric)
    states = closed_states(numeric, 5, np.random.default_rng(3), {})
    expected = ResultFunction(sm.idm(numeric))(states)
    got = ResultFunction(sm.idm(grouped.robot))(states)
    assert np.max(np.abs(got - expected)) <= 1e-9 * np.max(np.abs(expected))


def test_base_robot_saved_as_par(tmp_path):
    """SYMORO+'s "base .par": the robot of base parameters written and read back."""
    base = sm.base_parameters(sm.robots.load("rx90"))
    path = tmp_path / "rx90base.par"
    sm.save_par(base.robot, path)
    again = sm.load_par(path)
    assert again.links == base.robot.links and again.frames == base.robot.frames
    text = path.read_text()
    assert "XXR2" in text and "ZZR1" in text
    assert sm.idm(again).equations == sm.idm(base.robot).equations
