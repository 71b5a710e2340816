"""The inverse geometric model: every solution reproduces the pose through the DGM."""

import ctypes
import shutil
import subprocess

import numpy as np
import pytest
import sympy
from mdh_reference import mdh_matrix, random_robot

import symoro as sm
from symoro.geometry.igm import POSE_NAMES, IGMError, igm

N_POSES = 120


def _dgm(robot, values, q):
    """0Tn by plain NumPy products of the MDH matrices (guide eq. 1.3): independent."""
    T = np.eye(4)
    for (gamma, b, alpha, d, theta, r), k, revolute in _table(robot, values):
        if k is not None:
            theta, r = (theta + q[k], r) if revolute else (theta, r + q[k])
        T = T @ mdh_matrix(gamma, b, alpha, d, theta, r)
    return T


_TABLES = {}


def _table(robot, values):
    """Per frame of the chain: numeric (γ, b, α, d, θ0, r0), index of its variable."""
    key = (id(robot), tuple(sorted(values.items())))
    if key not in _TABLES:
        numbers = {sympy.Symbol(n, real=True): v for n, v in values.items()}
        rows, k = [], 0
        for j in robot.chain(robot.terminal_frames[0]):
            f = robot.frame(j)
            zero = {f.q: sympy.Integer(0)} if f.q is not None else {}
            entries = tuple(float(getattr(f, name).xreplace(zero).xreplace(numbers))
                            for name in ("gamma", "b", "alpha", "d", "theta", "r"))
            rows.append((entries, None if f.is_fixed else k, f.is_revolute))
            k += 0 if f.is_fixed else 1
        _TABLES[key] = (robot, rows)
    return _TABLES[key][1]


def _moving(robot):
    return [robot.frame(j) for j in robot.chain(robot.terminal_frames[0])
            if not robot.frame(j).is_fixed]


def _random_configurations(robot, rng, count):
    Q = rng.uniform(-np.pi, np.pi, (count, len(_moving(robot))))
    for k, f in enumerate(_moving(robot)):
        if f.is_prismatic:
            Q[:, k] = rng.uniform(0.2, 1.0, count)
    return Q


def _wrap(x):
    return (x + np.pi) % (2 * np.pi) - np.pi


def _check_robot(name, method, expected_count):
    robot = sm.robots.load(name)
    values = sm.robots.values(name)
    model = igm(robot, method)
    rng = np.random.default_rng(51)
    Q = _random_configurations(robot, rng, N_POSES)
    poses = np.array([_dgm(robot, values, q) for q in Q])
    all_solutions = model.solver(values)(poses)
    revolute = np.array([f.is_revolute for f in _moving(robot)])
    for q, T, solutions in zip(Q, poses, all_solutions, strict=True):
        assert len(solutions) == expected_count
        for row in solutions:
            np.testing.assert_allclose(_dgm(robot, values, row), T, atol=1e-9)
        distance = np.abs(np.where(revolute, _wrap(solutions - q), solutions - q)).max(axis=1)
        assert distance.min() < 1e-7  # the configuration the pose came from is found
        for a in range(len(solutions)):  # distinct
            for b in range(a):
                assert np.abs(np.where(revolute, _wrap(solutions[a] - solutions[b]),
                                       solutions[a] - solutions[b])).max() > 1e-6


@pytest.mark.parametrize("method", ["paul", "pieper"])
def test_rx90_gives_eight_solutions_reproducing_every_pose(method):
    _check_robot("rx90", method, 8)


@pytest.mark.parametrize("method", ["paul", "pieper"])
def test_stanford_solutions_reproduce_every_pose(method):
    # r3 takes both signs: eight solutions, four of them with the arm through the base
    _check_robot("stanford", method, 8)


def test_rx90_solution_uses_the_known_equation_types():
    model = igm(sm.robots.load("rx90"))
    labels = dict((j, label) for j, label, _ in model.steps)
    assert labels[1] == "type 2"                       # -S1 Px + C1 Py = 0
    assert "type 3" in (labels[2], labels[3])          # after the elimination
    assert model.result.shape == (8, 6)
    assert model.ops().mul < 250
    names = {s.name for s in model.outputs}
    assert {"th1_1", "th6_8"} <= names


@pytest.mark.parametrize("method", ["paul", "pieper"])
def test_end_effector_frame_and_joint_offsets(method):
    """A fixed tool frame after the wrist (U0 E^-1, eq. 2.7) and offsets in the θ's."""
    frames = sm.robots.load("rx90").frames
    offsets = [0, -sympy.pi / 2, 0.2, 0, 0.1, 0]
    robot = sm.Robot.from_table(
        "rx90_tool", sigma=[0] * 6 + [2], alpha=[f.alpha for f in frames] + [0],
        d=[f.d for f in frames] + [0.05], r=[f.r for f in frames] + [0.12],
        theta=[f.theta + c for f, c in zip(frames, offsets, strict=True)] + [0],
        gamma=[0] * 6 + [0.3])
    values = sm.robots.values("rx90")
    model = igm(robot, method)
    rng = np.random.default_rng(54)
    Q = _random_configurations(robot, rng, 20)
    poses = np.array([_dgm(robot, values, q) for q in Q])
    for q, T, solutions in zip(Q, poses, model.solver(values)(poses), strict=True):
        assert len(solutions) == 8
        for row in solutions:
            np.testing.assert_allclose(_dgm(robot, values, row), T, atol=1e-9)
        assert np.abs(_wrap(solutions - q)).max(axis=1).min() < 1e-7


@pytest.mark.parametrize("method", ["paul", "pieper"])
def test_three_prismatic_joints(method):
    """Pieper's second case (guide §2.3.6): the orientation from the three revolute joints,
    then the position, linear in the prismatic ones (type 1)."""
    pi = sympy.pi
    q = {name: sympy.Symbol(name, real=True) for name in ("r1", "r2", "r3", "th4", "th5",
                                                          "th6")}
    robot = sm.Robot.from_table(
        "PPPRRR", sigma=[1, 1, 1, 0, 0, 0], alpha=[0, pi / 2, pi / 2, 0, pi / 2, -pi / 2],
        d=[0, 0, 0.1, 0.2, 0.3, 0.15], theta=[0, pi / 2, 0.4, q["th4"], q["th5"], q["th6"]],
        r=[q["r1"], q["r2"], q["r3"], 0, 0.1, 0.05])
    model = igm(robot, method)
    assert [label for j, label, _ in model.steps if j <= 3] == ["type 1"] * 3
    rng = np.random.default_rng(55)
    for q0 in _random_configurations(robot, rng, 20):
        T = _dgm(robot, {}, q0)
        solutions = model.solutions(T)
        assert len(solutions) == 2  # θ5 and its mirror
        for row in solutions:
            np.testing.assert_allclose(_dgm(robot, {}, row), T, atol=1e-9)


def test_unreachable_pose_gives_no_solution():
    robot = sm.robots.load("rx90")
    values = sm.robots.values("rx90")
    T = np.eye(4)
    T[:3, 3] = [5.0, 0.0, 0.0]  # beyond D3 + RL4
    assert igm(robot).solutions(T, values).shape == (0, 6)


def test_numeric_parameters_and_symbolic_ones_agree():
    robot = sm.robots.load("rx90")
    values = sm.robots.values("rx90")
    numeric = robot.subs(values)
    q = np.array([0.2, -0.3, 0.9, 1.1, -0.7, 0.4])
    T = _dgm(robot, values, q)
    a = igm(robot).solutions(T, values)
    b = igm(numeric).solutions(T)
    np.testing.assert_allclose(np.sort(a, axis=0), np.sort(b, axis=0), atol=1e-10)


def _compile_c(model, folder):
    source = folder / "igm.c"
    source.write_text(model.to_c())
    library = folder / "libigm.so"
    subprocess.run(["gcc", "-std=c99", "-Wall", "-Wextra", "-Werror", "-O2", "-shared",
                    "-fPIC", str(source), "-o", str(library), "-lm"], check=True)
    function = ctypes.CDLL(str(library)).igm
    function.restype = None
    return function


@pytest.mark.skipif(shutil.which("gcc") is None, reason="no C compiler")
def test_generated_c_returns_all_solutions(tmp_path):
    robot = sm.robots.load("rx90")
    values = sm.robots.values("rx90")
    model = igm(robot)
    function = _compile_c(model, tmp_path)
    q = np.array([0.4, -0.8, 0.5, -1.0, 0.9, 2.0])
    T = _dgm(robot, values, q)
    numbers = dict(values)
    numbers.update({f"{k}": T[r, c] for r, row in enumerate(POSE_NAMES)
                    for c, k in enumerate(row)})
    inputs = (ctypes.c_double * len(model.inputs))(*[numbers[s.name] for s in model.inputs])
    outputs = (ctypes.c_double * len(model.outputs))()
    function(inputs, outputs)
    table = np.array(list(outputs)).reshape(8, 6)  # outputs are the result, row by row
    python = model.compile()(**{s.name: numbers[s.name] for s in model.inputs})
    expected = np.array([[python[e.name] for e in model.result.row(r)] for r in range(8)])
    np.testing.assert_allclose(table, expected, atol=1e-12)
    for row in table:
        np.testing.assert_allclose(_dgm(robot, values, row), T, atol=1e-9)


def test_fewer_than_six_joints_use_part_of_the_pose():
    L1, L2 = sympy.symbols("L1 L2", real=True)
    planar = sm.Robot.from_table("planar2r_tool", sigma=[0, 0, 2], d=[0, L1, L2],
                                 theta=[sympy.Symbol("th1", real=True),
                                        sympy.Symbol("th2", real=True), 0])
    model = igm(planar, use="P")
    values = {"L1": 0.7, "L2": 0.4}
    q = np.array([0.3, 1.2])
    T = _dgm(planar, values, q)
    solutions = model.solutions(T, values)
    assert len(solutions) == 2  # elbow up, elbow down
    for row in solutions:
        np.testing.assert_allclose(_dgm(planar, values, row)[:3, 3], T[:3, 3], atol=1e-12)
    # the RX-90 arm alone positions its wrist centre: three joints, P only, 4 solutions
    rx = sm.robots.load("rx90")
    arm = sm.Robot.from_table("arm", sigma=[0, 0, 0, 2],
                              alpha=[0, sympy.pi / 2, 0, -sympy.pi / 2],
                              d=[0, 0, rx.frame(3).d, 0], r=[0, 0, 0, rx.frame(4).r],
                              theta=[rx.frame(1).theta, rx.frame(2).theta,
                                     rx.frame(3).theta, 0])
    values = sm.robots.values("rx90")
    q = np.array([0.5, -0.4, 1.0])
    T = _dgm(arm, values, q)
    solutions = igm(arm).solutions(T, values)
    assert len(solutions) == 4
    for row in solutions:
        np.testing.assert_allclose(_dgm(arm, values, row)[:3, 3], T[:3, 3], atol=1e-9)


def test_numeric_method_converges_from_a_nearby_start():
    rng = np.random.default_rng(52)
    for k in range(12):
        robot = random_robot(rng, 6, dynamics=False, offsets=k % 2 == 0, name=f"r{k}")
        model = igm(robot, "numeric")
        q = _random_configurations(robot, rng, 1)[0]
        T = _dgm(robot, {}, q)
        start = q + rng.uniform(-0.1, 0.1, q.shape)
        solutions = model.solutions(T, start=start)
        assert solutions.shape == (1, 6)
        np.testing.assert_allclose(_dgm(robot, {}, solutions[0]), T, atol=1e-9)


def test_general_robot_has_no_closed_form():
    robot = sm.Robot.serial(6, alpha=[0, 0.7, -1.1, 0.4, 1.3, -0.9],
                            d=[0, 0.3, 0.5, 0.2, 0.4, 0.25], r=[0, 0.1, 0, 0.3, 0.2, 0.15])
    with pytest.raises(IGMError, match="numeric"):
        igm(robot, "paul")
    with pytest.raises(IGMError, match="spherical wrist"):
        igm(robot, "pieper")


def test_bad_arguments():
    robot = sm.robots.load("rx90")
    with pytest.raises(ValueError, match="method"):
        igm(robot, "magic")
    with pytest.raises(ValueError, match="use"):
        igm(robot, use="xyz")
