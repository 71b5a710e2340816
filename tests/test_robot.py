"""The robot description and the sample robots: tables of the guide §1.7, structure queries,
numeric parameter sets, validation errors."""

from __future__ import annotations

import dataclasses
import pickle

import numpy as np
import pytest
import sympy
from mdh_reference import mdh_matrix

import symoro as sm
from symoro.robot import Robot, RobotError, Structure, check_sizes, check_structure

pi = sympy.pi


def sym(name: str) -> sympy.Symbol:
    return sympy.Symbol(name, real=True)


def S(text: str) -> list[sympy.Expr]:
    """A table column written the guide's way: names, 0, ±pi/2 (no parser used)."""
    out = []
    for item in text.split():
        sign = -1 if item.startswith("-") else 1
        item = item.lstrip("-")
        if item == "0":
            out.append(sympy.Integer(0))
        elif item.startswith("pi"):
            out.append(sign * (pi / 2 if item == "pi/2" else pi))
        else:
            out.append(sign * sym(item))
    return out


def column(robot: Robot, key: str) -> list:
    return [getattr(f, key) for f in robot.frames]


# -- the sample tables against the guide (§1.7) -------------------------------------------
def test_stanford_is_table_1_1():
    robot = sm.robots.load("stanford")
    assert column(robot, "sigma") == [0, 0, 1, 0, 0, 0]
    assert column(robot, "alpha") == S("0 -pi/2 pi/2 0 -pi/2 pi/2")
    assert column(robot, "d") == S("0 0 0 0 0 0")
    assert column(robot, "theta") == S("th1 th2 0 th4 th5 th6")
    assert column(robot, "r") == S("0 RL2 r3 0 0 0")
    assert robot.structure == Structure.SIMPLE


def test_rx90_is_table_1_2():
    robot = sm.robots.load()
    assert robot.name == "RX90"
    assert column(robot, "alpha") == S("0 pi/2 0 -pi/2 pi/2 -pi/2")
    assert column(robot, "d") == S("0 0 D3 0 0 0")
    assert column(robot, "r") == S("0 0 0 RL4 0 0")
    assert column(robot, "theta") == S("th1 th2 th3 th4 th5 th6")
    assert robot.link(3).XX == sym("XX3") and robot.link(6).CZ == sym("CZ6")


def test_sr400_is_table_1_3():
    robot = sm.robots.load("sr400")
    assert (robot.nl, robot.nj, robot.nf, robot.structure) == (8, 9, 10, Structure.CLOSED_LOOP)
    assert column(robot, "ant") == [0, 1, 2, 3, 4, 5, 1, 7, 8, 3]
    assert column(robot, "mu") == [1, 1, 0, 1, 1, 1, 1, 0, 0, 0]
    assert column(robot, "sigma") == [0] * 9 + [2]
    assert column(robot, "gamma") == S("0 0 0 0 0 0 0 0 0 pi/2")
    assert column(robot, "b") == [0] * 10
    assert column(robot, "alpha") == S("0 -pi/2 0 -pi/2 pi/2 -pi/2 -pi/2 0 0 0")
    assert column(robot, "d") == S("0 d2 d3 d4 0 0 d2 d8 d3 -d8")   # d9 = d3, d10 = -d8
    assert column(robot, "theta") == S("th1 th2 th3 th4 th5 th6 th7 th8 th9 0")
    assert column(robot, "r") == S("0 0 0 RL4 0 0 0 0 0 0")


def test_akr3000_is_table_1_4():
    robot = sm.robots.load("akr3000")
    assert (robot.nl, robot.nj, robot.nf) == (10, 12, 14)
    assert column(robot, "ant") == [0, 1, 1, 1, 3, 4, 2, 7, 8, 9, 5, 6, 7, 2]
    assert column(robot, "mu") == [1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 0, 0, 0, 0]
    assert column(robot, "sigma") == [0, 0, 0, 0, 1, 1, 0, 0, 0, 0, 0, 0, 2, 2]
    assert column(robot, "gamma") == S("0 0 0 0 0 0 0 0 0 0 0 0 g13 g14")
    assert column(robot, "alpha") == S(
        "0 pi/2 pi/2 pi/2 -pi/2 -pi/2 0 -pi/2 pi/2 -pi/2 pi/2 pi/2 0 0")
    assert column(robot, "d") == S("0 0 d3 d4 0 0 d7 0 0 0 0 0 d13 d14")
    assert column(robot, "theta") == S("th1 th2 th3 th4 0 0 th7 th8 th9 th10 th11 th12 0 0")
    assert column(robot, "r") == S("0 0 0 0 r5 r6 0 RL8 0 0 0 0 0 0")   # r8 of the table


def test_highspeed_is_table_1_5_with_flexible_joints():
    robot = sm.robots.load("highspeed")
    assert (robot.nl, robot.nj, robot.nf, robot.structure) == (13, 13, 13, Structure.TREE)
    assert column(robot, "ant") == [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 5]
    # σ5 = 1: the table prints 0, but joint 5 is the linear X axis with variable r5
    assert column(robot, "sigma") == [0, 1, 1, 1, 1, 0, 1, 1, 1, 1, 1, 2, 1]
    assert column(robot, "mu") == [1] * 11 + [0, 1]
    assert column(robot, "alpha") == S("0 -pi/2 0 0 0 -pi/2 pi/2 0 0 0 0 0 0")
    assert column(robot, "d") == S("0 0 0 D4 0 0 0 0 0 0 0 D12 D13")
    assert column(robot, "theta") == S("th1 -pi/2 0 0 0 th6 pi/2 pi/2 0 0 0 0 0")
    assert column(robot, "r") == S("0 r2 r3 r4 r5 0 r7 r8 r9 r10 r11 L12 r13")
    elastic = [1, 2, 3, 4, 6, 7, 8, 10, 11, 13]
    assert [jt.eta for jt in robot.joints] == [int(j in elastic) for j in range(1, 14)]
    assert [jt.k for jt in robot.joints] == [sym(f"K{j}") if j in elastic else 0
                                             for j in range(1, 14)]


def test_mobile_robot_is_table_1_6_on_a_mobile_base():
    robot = sm.robots.load("mobile")
    assert robot.is_mobile and robot.has_moving_base and not robot.is_floating
    assert [link.j for link in robot.links] == [0, 1, 2, 3, 4]        # the body is link 0
    # guide frames 4..7, hung on the body (the guide's frame 3) instead of frame 3
    assert column(robot, "ant") == [0, 0, 0, 1]
    assert column(robot, "gamma") == S("0 pi pi 0")
    assert column(robot, "alpha") == S("0 pi/2 pi/2 pi/2")
    assert column(robot, "d") == S("L 0 0 df")
    assert column(robot, "r") == S("0 l -l 0")                   # the two rear wheels apart
    assert robot.active_joints == (2, 3)                          # motorised rear wheels
    assert robot.W0 == (0, 0, sym("WZ")) and robot.V0 == (sym("VX"), sym("VY"), 0)


def test_satellite_is_a_floating_base():
    robot = sm.robots.load("satellite")
    assert robot.is_floating and not robot.is_mobile
    assert robot.link(0).M == sym("M0") and robot.link(0).IA == 0
    assert robot.W0 == (sym("WX"), sym("WY"), sym("WZ"))


def test_planar2r_moves_in_a_vertical_plane():
    robot = sm.robots.load("planar2r")
    assert column(robot, "alpha") == [0, 0] and column(robot, "d") == [0, sym("L1")]
    assert robot.G == (0, sym("G2"), 0)
    assert sm.robots.values("planar2r")["G2"] < 0


# -- structure queries (guide §1.4–1.6) -----------------------------------------------------
def test_sr400_structure():
    robot = sm.robots.load("sr400")
    assert robot.loops == ((9, 10),)
    assert robot.n_loops == 1
    assert robot.chain(6) == (1, 2, 3, 4, 5, 6)
    assert robot.chain(9) == (1, 7, 8, 9)
    assert robot.chain(10) == (1, 2, 3, 10)
    assert robot.path(9, 10) == ((9, 8, 7), (2, 3, 10))
    assert robot.common_ancestor(9, 10) == 1
    assert robot.children(1) == (2, 7) and robot.children(3) == (4, 10)
    assert robot.active_joints == (1, 2, 4, 5, 6, 7)
    assert robot.passive_joints == (3, 8, 9)
    assert robot.terminal_frames == (6, 8)
    assert robot.joint_variables == tuple(sym(f"th{j}") for j in range(1, 10))


def test_akr3000_structure():
    robot = sm.robots.load("akr3000")
    assert robot.loops == ((11, 13), (12, 14))
    assert robot.active_joints == (1, 5, 6, 8, 9, 10)
    assert robot.passive_joints == (2, 3, 4, 7, 11, 12)      # as the guide's text says
    assert robot.chain(10) == (1, 2, 7, 8, 9, 10)
    assert robot.chain(13) == (1, 2, 7, 13)
    assert robot.path(11, 13) == ((11, 5, 3), (2, 7, 13))
    assert robot.path(12, 14) == ((12, 6, 4), (2, 14))
    assert robot.terminal_frames == (5, 6, 10)
    q = robot.joint_variables
    assert q[4] == sym("r5") and q[5] == sym("r6") and q[7] == sym("th8")
    assert robot.frame(8).q == sym("th8")          # RL8 is a constant, not the variable


def test_highspeed_tree_structure():
    robot = sm.robots.load("highspeed")
    assert robot.children(5) == (6, 13)
    assert robot.terminal_frames == (12, 13)
    assert robot.frame(12).q is None and robot.joint_variables[11] is None
    assert 12 not in robot.moving_joints
    assert robot.path(12, 13) == ((12, 11, 10, 9, 8, 7, 6), (13,))


def _numeric(expr: sympy.Expr, values: dict) -> float:
    return float(expr.subs({sym(k): v for k, v in values.items()}))


def _world(robot: Robot, j: int, values: dict) -> np.ndarray:
    """0Tj numerically from the table (guide eq. 1.3 and 1.9), independent of symoro."""
    T = np.eye(4)
    for k in robot.chain(j):
        f = robot.frame(k)
        T = T @ mdh_matrix(*(_numeric(getattr(f, key), values)
                             for key in ("gamma", "b", "alpha", "d", "theta", "r")))
    return T


def test_sr400_loop_is_a_parallelogram(rng):
    # closing the loop: θ3 = θ7 - θ2 + π/2, θ8 = θ2 - θ7, θ9 = θ7 - θ2 + π (planar loop)
    robot = sm.robots.load("sr400")
    values = sm.robots.values("sr400")
    for _ in range(5):
        th1, th2, th7 = rng.uniform(-np.pi, np.pi, 3)
        state = dict(values, th1=th1, th2=th2, th7=th7, th3=th7 - th2 + np.pi / 2,
                     th8=th2 - th7, th9=th7 - th2 + np.pi)
        T9, T10 = _world(robot, 9, state), _world(robot, 10, state)
        np.testing.assert_allclose(T9, T10, atol=1e-12)           # guide eq. 1.7
        state["th8"] += 0.1                                       # an open loop does not close
        assert not np.allclose(_world(robot, 9, state), T10, atol=1e-6)


# -- the numeric parameter sets --------------------------------------------------------------
def _base_motion_symbols(robot: Robot) -> set:
    out = set()
    for key in ("W0", "WP0", "V0", "VP0"):
        for value in getattr(robot, key):
            out |= value.free_symbols
    return out


@pytest.mark.parametrize("name", sm.robots.names())
def test_values_cover_every_parameter(name):
    robot = sm.robots.load(name)
    values = sm.robots.values(name)
    assert all(isinstance(v, float) for v in values.values())
    states = {q for q in robot.joint_variables if q is not None}
    for joint in robot.joints:
        states |= {joint.QP, joint.QDP, joint.GAM}
    states |= _base_motion_symbols(robot)
    numeric = robot.subs(values)
    left = set()
    for row in numeric.frames + numeric.links + numeric.joints:
        for value in vars(row).values():
            if isinstance(value, sympy.Basic):
                left |= value.free_symbols
    for key in ("G", "Z"):
        for value in getattr(numeric, key):
            left |= value.free_symbols
    assert left <= states, sorted(s.name for s in left - states)
    # and nothing in the set is foreign to the robot
    every = left | {sym(k) for k in values}
    symbols = set()
    for row in robot.frames + robot.links + robot.joints:
        for value in vars(row).values():
            if isinstance(value, sympy.Basic):
                symbols |= value.free_symbols
    for key in ("G", "Z"):
        for value in getattr(robot, key):
            symbols |= value.free_symbols
    assert {sym(k) for k in values} <= symbols
    assert every <= symbols | states


@pytest.mark.parametrize("name", sm.robots.names())
def test_values_are_physically_consistent(name):
    robot = sm.robots.load(name).subs(sm.robots.values(name))
    for link in robot.links:
        mass = float(link.M)
        assert mass > 0
        com = np.array([float(v) for v in link.first_moment]) / mass
        inertia_o = np.array(link.inertia.tolist(), dtype=float)
        # about the centre of mass (Huygens–Steiner, STACK-NOTES)
        inertia_c = inertia_o - mass * (com @ com * np.eye(3) - np.outer(com, com))
        np.testing.assert_allclose(inertia_c, inertia_c.T)
        principal = np.linalg.eigvalsh(inertia_c)
        assert principal.min() > 0, (link.j, principal)
        a, b, c = principal
        assert a + b >= c * (1 - 1e-9) and a + c >= b and b + c >= a
        assert np.linalg.norm(com) < 2.0                        # metres: a plausible size
        for key in ("IA", "FS", "FV"):
            assert float(getattr(link, key)) >= 0
        for key in ("FX", "FY", "FZ", "CX", "CY", "CZ"):
            assert float(getattr(link, key)) == 0
    for joint in robot.joints:
        if joint.eta == 1:
            assert float(joint.k) > 0
    gravity = np.array([float(g) for g in robot.G])
    assert np.linalg.norm(gravity) in (0.0, pytest.approx(9.81))


def test_robots_api():
    assert sm.robots.names()[0] == "rx90"
    assert set(sm.robots.names()) == {"rx90", "stanford", "sr400", "akr3000", "planar2r",
                                      "highspeed", "mobile", "satellite", "biped",
                                      "mobilearm"}
    for name in sm.robots.names():
        assert sm.robots.path(name).is_file()
        assert sm.robots.path(name).with_suffix(".json").is_file()
    assert sm.robots.load("RX-90") == sm.robots.load()
    with pytest.raises(ValueError, match="unknown sample robot 'puma'"):
        sm.robots.load("puma")
    with pytest.raises(ValueError):
        sm.robots.values("../rx90")


# -- validation errors of Robot ----------------------------------------------------------------
@pytest.mark.parametrize("kwargs, message, field, index", [
    (dict(sigma=[0, 0, 0], ant=[0, 2, 1]), "the antecedents form a cycle 2 -> 2", "ant", 2),
    (dict(sigma=[0, 0, 0], ant=[0, 5, 1]), "a(2) = 5 is not a frame", "ant", 2),
    (dict(sigma=[0, 0, 0], ant=[0, 3, 1]), "a(2) = 3: expected a(2) < 2", "ant", 2),
    (dict(sigma=[0, 3]), "sigma of frame 2 is 3: expected 0 (revolute), 1 (prismatic) or 2",
     "sigma", 2),
    (dict(sigma=[0, 0], mu=[1, 2]), "mu of frame 2 is 2: expected 1 (active) or 0 (passive)",
     "mu", 2),
    (dict(sigma=[0, 0], ant=[0, 0], structure=0),
     "Type = 0 (simple chain) needs a(j) = j - 1, but a(2) = 0", "Type", None),
    (dict(sigma=[0, 0], structure=5), "expected 0 (simple), 1 (tree) or 2 (closed loop)",
     "Type", None),
    (dict(sigma=[0, 0], structure=2), "Type = 2 (closed loop) needs NJ > NL", "Type", None),
    (dict(sigma=[0, 0, 0], nl=3, nj=2), "expected NJ >= NL = 3", "NJ", None),
    (dict(sigma=[0, 0, 0], nl=2, nj=3), "expected NF = 2*NJ - NL = 4 for 1 loop(s), got 3",
     "NF", None),
    (dict(sigma=[0, 0, 0, 2], ant=[0, 1, 1, 2], nl=2, nj=3, structure=1),
     "expected Type = 2", "Type", None),
    (dict(sigma=[0, 0], theta=[sym("th1"), 0]), "theta of frame 2: the joint variable",
     "theta", 2),
    (dict(sigma=[0, 1], r=[0, sym("r2") ** 2]), "r of frame 2: expected r2 plus a constant",
     "r", 2),
    (dict(sigma=[0, 0, 0, 0], ant=[0, 1, 1, 3], nl=2, nj=3),
     "ant of frame 4: a loop frame must hang", "ant", 4),
    (dict(sigma=[0, 0, 0, 0], ant=[0, 1, 1, 2], nl=2, nj=3),
     "sigma of frame 4: the frames closing a loop", "sigma", 4),
    (dict(sigma=[0, 0], d=[0]), "d: expected 2 values (one per frame), got 1", "d", None),
    (dict(sigma=[0, 0], dynamics={"XX": [1, 2, 3]}), "XX: expected 2 values (one per link)",
     "XX", None),
    (dict(sigma=[0], dynamics={"Xx": [1]}), "unknown link field 'Xx'", "Xx", None),
    (dict(sigma=[0], joints={"eta": [2]}), "eta of joint 1 is 2: expected 0 (rigid) or 1",
     "eta", 1),
    (dict(sigma=[0], joints={"eta": [0.5]}), "eta of joint 1: expected an integer", "eta", 1),
    (dict(sigma=[0.0]), "sigma of frame 1: expected an integer, got 0.0", "sigma", 1),
    (dict(sigma=[0], G=[0, 0]), "G: expected 3 values, got 2", "G", None),
    (dict(sigma=[0], G=[0, 0, "g"]), "G[2]: expected a number", "G", 3),
    (dict(sigma=[0], Q0=[0, 0, 0]), "unknown base field(s): Q0", None, None),
    (dict(sigma=[0], d=["L1"]), "d of frame 1: expected a number or a SymPy expression",
     "d", 1),
    (dict(sigma=[0], is_floating=True, is_mobile=True), "not both", "is_mobile", None),
])
def test_robot_validation_errors(kwargs, message, field, index):
    with pytest.raises(RobotError) as info:
        Robot.from_table("bad", **kwargs)
    assert message in str(info.value)
    assert (info.value.field, info.value.index) == (field, index)
    # the structured facts survive pickling (errors cross process boundaries in pytest -n)
    again = pickle.loads(pickle.dumps(info.value))
    assert (str(again), again.field, again.index) == (str(info.value), field, index)


def test_sizes_and_structure_are_checked_by_one_function_each():
    with pytest.raises(RobotError, match="expected at least one link, got NL = 0") as info:
        check_sizes(0, 0, 0)
    assert info.value.field == "NL"
    check_sizes(2, 3, 4)
    check_structure(1, 2, 2, [0, 0])
    with pytest.raises(RobotError) as info:
        check_structure(0, 2, 2, [0, 0])
    assert info.value.field == "Type"


def test_robots_are_immutable_and_compare_by_value():
    robot = sm.robots.load("rx90")
    with pytest.raises(dataclasses.FrozenInstanceError):
        robot.nl = 3  # type: ignore[misc]
    assert robot == sm.robots.load("rx90")
    assert robot != robot.replace_frame(3, d=sym("D4"))
    with pytest.raises(RobotError, match="cannot substitute joint variable"):
        robot.subs({"th1": 0})


@pytest.mark.parametrize("key, values", [
    ("G", (0, 0, 0)), ("G", (0.0, 0.0, -9.81)), ("G", (0, 0.5, sym("g"))),
    ("Z", (1, 0, 0, 0.25, 0, 1, 0, 0, 0, 0, 1, 2, 0, 0, 0, 1)), ("W0", (0, 0, 1)),
    ("VP0", (0.0, 0, 0)),
])
def test_base_vectors_of_plain_numbers_become_sympy_numbers(key, values):
    robot = Robot.serial(2).replace(**{key: values})
    stored = getattr(robot, key)
    assert all(isinstance(v, sympy.Expr) for v in stored)
    expected = tuple(sympy.Float(v) if isinstance(v, float) else
                     sympy.Integer(v) if isinstance(v, int) else v for v in values)
    assert stored == expected
    # the crash of issue 8: symbol_names read .free_symbols of every component
    assert "th1" in robot.symbol_names()
    assert robot == Robot.serial(2).replace(**{key: stored})


# -- the field-name lists are written once, in symoro/robot.py (issue 18, item 4) -------------

#: Literal lists still retyped in the files of another change (delete each line when fixed).
_RETYPED_NOT_YET: set[str] = set()
#: The ``.par`` file's frame order (OpenSYMORO's), a fact of the format: a reordering.
_FILE_ORDERS = {("io/par.py", ("ant", "sigma", "b", "d", "r", "gamma", "alpha", "mu", "theta"))}


def test_the_field_name_lists_are_not_retyped():
    import ast
    from pathlib import Path

    from symoro import robot as robot_module

    package = Path(robot_module.__file__).parent
    lists = {name: set(value) for name, value in vars(robot_module).items()
             if name.endswith("_FIELDS") and not name.startswith("_")}
    retyped = []
    for path in sorted(package.rglob("*.py")):
        relative = path.relative_to(package).as_posix()
        if relative == "robot.py" or relative in _RETYPED_NOT_YET:
            continue
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if not isinstance(node, (ast.Tuple, ast.List, ast.Set)) or len(node.elts) < 3:
                continue
            names = tuple(e.value for e in node.elts
                          if isinstance(e, ast.Constant) and isinstance(e.value, str))
            if len(names) < len(node.elts) or (relative, names) in _FILE_ORDERS:
                continue
            retyped += [f"{relative}:{node.lineno} retypes {name}"
                        for name, fields in lists.items() if set(names) == fields]
    assert retyped == []


# -- the checks, in their own module (symoro/robot_checks.py) ----------------------------------

def test_the_public_names_of_robot_stay_where_they_were():
    from symoro import robot as robot_module

    assert robot_module.__all__ == [
        "Structure", "Frame", "Link", "Joint", "Robot", "RobotError", "RobotWarning",
        "GEOMETRIC_FIELDS", "STRUCTURE_FIELDS", "TRANSFORM_FIELDS", "DYNAMIC_FIELDS",
        "INERTIA_FIELDS", "MOMENT_FIELDS", "INERTIAL_FIELDS", "DRIVE_FIELDS", "WRENCH_FIELDS",
        "JOINT_FIELDS", "JOINT_STATE_FIELDS", "BASE_FIELDS", "BASE_MOTION_FIELDS",
        "indexed_name", "symbol_name_problem", "parameter_places", "check_sizes",
        "check_structure"]
    assert all(hasattr(robot_module, name) for name in robot_module.__all__)
    # the errors are still those of the description, in tracebacks and pickles alike
    assert RobotError.__module__ == sm.RobotWarning.__module__ == "symoro.robot"


def test_the_checks_import_nothing_of_symoro():
    import ast
    from pathlib import Path

    from symoro import robot_checks

    tree = ast.parse(Path(robot_checks.__file__).read_text(encoding="utf-8"))
    imported = {alias.name for node in ast.walk(tree) if isinstance(node, ast.Import)
                for alias in node.names}
    imported |= {node.module or "" for node in ast.walk(tree)
                 if isinstance(node, ast.ImportFrom)}
    assert not {name for name in imported if name.split(".")[0] == "symoro"}


def test_a_check_reports_and_the_description_raises():
    from symoro.robot_checks import Problem, antecedent_problem, size_problem

    assert size_problem(1, 1, 1) is None
    assert antecedent_problem([0, 5]) == Problem(
        "a(2) = 5 is not a frame: expected 0 (the base) to 2", "ant", 2)
    with pytest.raises(RobotError, match=r"a\(2\) = 5 is not a frame") as info:
        Robot.from_table("bad", ant=[0, 5], sigma=[0, 0])
    assert (info.value.field, info.value.index) == ("ant", 2)


@pytest.mark.parametrize("columns, message", [
    ({"d": [0]}, r"d: expected 2 values \(one per frame\), got 1"),
    ({"dynamics": {"m": [1, 1]}}, r"unknown link field 'm'"),
    ({"joints": {"k": [0]}}, r"k: expected 2 values \(one per joint\), got 1"),
    ({"H": [0, 0, 1]}, r"unknown base field\(s\): H"),
    ({"Z": [1, 0, 0]}, r"Z: expected 16 values, got 3"),
])
def test_from_table_checks_its_columns_in_its_helpers(columns, message):
    with pytest.raises(RobotError, match=message):
        Robot.from_table("bad", sigma=[0, 1], **columns)
