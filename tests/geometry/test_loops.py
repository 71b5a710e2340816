"""Geometric constraint equations of loops: closed forms (SR400, AKR-3000) and Newton."""

import numpy as np
import pytest
import sympy

import symoro as sm
from symoro.geometry.loops import (
    LoopError,
    loop_constraints,
    loop_solution,
    planar_loop,
    solve_loops,
)


def sr400_from_table():
    """SR400 of guide table 1.3, built here so the test does not depend on the .par file."""
    pi = sympy.pi
    d2, d3, d4, d8, RL4 = sympy.symbols("d2 d3 d4 d8 RL4", real=True)
    return sm.Robot.from_table(
        "SR400", ant=[0, 1, 2, 3, 4, 5, 1, 7, 8, 3], sigma=[0] * 9 + [2],
        mu=[1, 1, 0, 1, 1, 1, 1, 0, 0, 0], gamma=[0] * 9 + [pi / 2],
        alpha=[0, -pi / 2, 0, -pi / 2, pi / 2, -pi / 2, -pi / 2, 0, 0, 0],
        d=[0, d2, d3, d4, 0, 0, d2, d8, d3, -d8],
        r=[0, 0, 0, RL4, 0, 0, 0, 0, 0, 0], nl=8, nj=9)


def _closure_error(robot, values):
    T = loop_constraints(robot).numeric(values)
    blocks = T.reshape(len(robot.loops), 4, 4)
    return max(np.abs(block - np.eye(4)).max() for block in blocks)


def _inputs(model, values):
    return {s.name: values[s.name] for s in model.inputs}


@pytest.mark.parametrize("robot", [sm.robots.load("sr400"), sr400_from_table()],
                         ids=["sample", "table"])
def test_sr400_parallelogram_closes_the_loop_in_closed_form(robot):
    solution = loop_solution(robot)
    text = {str(s): str(e) for s, e in solution.equations}
    assert text == {"th3": "-th2 + th7 + pi/2", "th8": "th2 - th7", "th9": "-th2 + th7 + pi"}
    rng = np.random.default_rng(31)
    for _ in range(20):
        values = {name: float(rng.uniform(0.1, 1.0)) for name in ("d2", "d3", "d4", "d8")}
        values.update(th2=float(rng.uniform(-3, 3)), th7=float(rng.uniform(-3, 3)))
        values.update(solution.evaluate(_inputs(solution, values)))
        assert _closure_error(robot, values) < 1e-12


def test_sr400_triangle_gives_both_assembly_modes():
    robot = sm.robots.load("sr400")
    values = dict(sm.robots.values("sr400"), th2=0.4, th7=1.5)
    parallelogram = loop_solution(robot).evaluate(_inputs(loop_solution(robot), values))
    modes = []
    for branch in (1, -1):
        model = loop_solution(robot, branch, parallelogram=False)
        solved = dict(values, **model.evaluate(_inputs(model, values)))
        assert _closure_error(robot, solved) < 1e-12
        modes.append(solved)
    wrap = lambda a: (a + np.pi) % (2 * np.pi) - np.pi  # noqa: E731
    same = [all(abs(wrap(m[k] - parallelogram[k])) < 1e-12 for k in parallelogram)
            for m in modes]
    assert sorted(same) == [False, True]  # one is the parallelogram, the other is crossed


def test_akr3000_two_loops_in_closed_form():
    robot = sm.robots.load("akr3000")
    parameters = sm.robots.values("akr3000")
    constraints = loop_constraints(robot).compile()
    rng = np.random.default_rng(32)
    values = dict(parameters, r5=rng.uniform(0.2, 1.2, 40), r6=rng.uniform(0.2, 1.2, 40))
    closed = 0
    for branch in ((1, 1), (1, -1), (-1, 1), (-1, -1)):
        model = loop_solution(robot, branch)
        with np.errstate(invalid="ignore"):
            out = model.compile()(**_inputs(model, values))
        solved = dict(values, **out)
        # modes that exist (constant outputs, zeros, are scalars: broadcast)
        ok = np.all([np.broadcast_to(np.isfinite(v), (40,)) for v in out.values()], axis=0)
        T = constraints(**{k: solved[k] for k in _names(loop_constraints(robot))})
        for name, value in T.items():
            expected = 1.0 if name[-2] == name[-1] else 0.0
            value = np.broadcast_to(np.asarray(value), (40,))
            assert np.all(np.abs(value[ok] - expected) < 1e-12), name
        closed += int(ok.sum())
    assert closed > 40


def _names(model):
    return [s.name for s in model.inputs]


def test_newton_finds_the_closed_form_from_a_nearby_start():
    robot = sm.robots.load("sr400").subs(sm.robots.values("sr400"))
    solution = loop_solution(robot)
    rng = np.random.default_rng(33)
    for _ in range(5):
        active = {"th2": float(rng.uniform(-2, 2)), "th7": float(rng.uniform(-2, 2))}
        exact = solution.evaluate(active)
        start = {k: v + float(rng.uniform(-0.2, 0.2)) for k, v in exact.items()}
        solved = solve_loops(robot, active, start=start)
        for k in exact:
            assert abs(solved[k] - exact[k]) < 1e-9


def test_newton_reports_a_loop_that_cannot_close():
    robot = sm.robots.load("akr3000").subs(sm.robots.values("akr3000"))
    with pytest.raises(LoopError, match="do not close|did not close"):
        solve_loops(robot, {"r5": 50.0, "r6": 50.0, "th1": 0.0})


def test_spatial_loop_has_no_closed_form():
    # a loop whose joints are not parallel: three revolute joints off the plane
    pi = sympy.pi
    robot = sm.Robot.from_table("spatial", ant=[0, 1, 2, 0, 4, 3], sigma=[0, 0, 0, 0, 0, 2],
                                mu=[1, 0, 0, 1, 0, 0], alpha=[0, pi / 2, 0.3, 0, 0, 0],
                                d=[0, 1, 1, 2, 1, 0.5], nl=4, nj=5)
    assert planar_loop(robot, 5, 6) is None
    with pytest.raises(LoopError, match="not planar"):
        loop_solution(robot)


def test_robot_without_loop_is_an_error():
    with pytest.raises(ValueError, match="no closed loop"):
        loop_constraints(sm.Robot.serial(3))


def test_angles_written_as_decimals_are_recognised():
    """An SR400 whose π/2 are typed as 1.57079632679… is still planar (a tolerance, 1e-9)."""
    robot = sm.robots.load("sr400")
    decimal = robot
    for f in robot.frames:
        decimal = decimal.replace_frame(f.j, **{key: getattr(f, key).xreplace(
            {sympy.pi: sympy.Float("3.14159265359")}) for key in ("gamma", "alpha", "theta")})
    assert decimal.frame(2).alpha.is_Float
    exact, approximate = sm.loop_solution(robot), sm.loop_solution(decimal)
    rng = np.random.default_rng(3)
    for _ in range(5):
        values = {"th2": rng.uniform(-1, 1), "th7": rng.uniform(-1, 1)}
        a, b = exact.evaluate(values), approximate.evaluate(values)
        for name in a:
            assert np.angle(np.exp(1j * (a[name] - b[name]))) == pytest.approx(0, abs=1e-9)
