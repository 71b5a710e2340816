"""ResultFunction: compiled outputs -> the array of model.result, against the MDH product."""

import numpy as np
import pytest
import sympy

import symoro as sm
from symoro.core.equations import EquationSystem
from symoro.runtime import (
    CBatchModel,
    CompiledModel,
    CompilerNotFoundError,
    MissingValueError,
    ResultFunction,
)
from tests.mdh_reference import mdh_matrix, random_robots


def _reference(robot, j, q):
    """0Tj by the plain numeric product of the frame matrices (guide eq. 1.3)."""
    T = np.eye(4)
    for k in robot.chain(j):
        f = robot.frame(k)
        value = lambda e: float(sympy.sympify(e).subs(  # noqa: E731
            {s: q[s.name] for s in sympy.sympify(e).free_symbols}))
        T = T @ mdh_matrix(*(value(getattr(f, key))
                             for key in ("gamma", "b", "alpha", "d", "theta", "r")))
    return T


def test_transforms_of_random_robots_match_the_product_and_broadcast():
    for rng, robot in random_robots(61, 12):
        names = [q.name for q in robot.joint_variables if q is not None]
        j = robot.terminal_frames[-1]
        function = ResultFunction(sm.transform(robot, 0, j))
        grid = {n: rng.uniform(-2, 2, (3, 5)) for n in names}
        T = function(grid)
        assert T.shape == (3, 5, 4, 4)
        for a, b in [(0, 0), (2, 4), (1, 3)]:
            point = {n: float(v[a, b]) for n, v in grid.items()}
            np.testing.assert_allclose(T[a, b], _reference(robot, j, point), atol=1e-12)
            np.testing.assert_array_equal(function(point), T[a, b])


def test_constants_are_bound_once_and_calls_give_the_variables():
    robot = sm.robots.load("rx90")
    values = dict(sm.robots.values("rx90"))
    function = ResultFunction(sm.fast_dgm(robot), values)
    assert function.variables == tuple(f"th{k}" for k in range(1, 7))
    assert set(function.constants) == {"D3", "RL4"}
    q = {f"th{k}": 0.1 * k for k in range(1, 7)}
    before = function(q)
    values["D3"] = 100.0  # the caller's mapping is not read again
    np.testing.assert_array_equal(function(q), before)
    model = sm.fast_dgm(robot)
    np.testing.assert_array_equal(model.numeric({**sm.robots.values("rx90"), **q}), before)
    with pytest.raises(MissingValueError, match="fgm: missing input value.*th6"):
        function({k: v for k, v in q.items() if k != "th6"})


def test_declared_variables_require_every_other_input():
    model = sm.fast_dgm(sm.robots.load("rx90"))
    names = [f"th{k}" for k in range(1, 7)]
    with pytest.raises(MissingValueError, match="frame 6: no numeric value for D3, RL4"):
        ResultFunction(model, {"th1": 0.0}, variables=names, where="frame 6")
    function = ResultFunction(model, {"D3": 1.0, "RL4": 2.0, "th1": 5.0}, variables=names)
    assert "th1" not in function.constants  # a variable's constant is ignored
    T = function({n: 0.0 for n in names})
    assert T[0, 3] == pytest.approx(1.0) and T[2, 3] == pytest.approx(2.0)


def test_entries_that_are_numbers_inputs_or_expressions():
    a, b, c = sympy.symbols("a b c", real=True)
    es = EquationSystem()
    y = es.output("Y", a * b)
    model = es.model("mixed", sympy.Matrix([[y, 2, a], [c + 1, a * c, sympy.pi]]))
    function = ResultFunction(model, {"c": 0.5})
    got = function({"a": 3.0, "b": 2.0})
    np.testing.assert_allclose(got, [[6.0, 2.0, 3.0], [1.5, 1.5, np.pi]])
    plain = es.model("plain", sympy.Matrix([[y, a, c + 1]]))
    arrays = ResultFunction(plain, {"b": 2.0, "c": 0.5})({"a": np.array([1.0, 3.0])})
    np.testing.assert_allclose(arrays[:, 0], [[2.0, 1.0, 1.5], [6.0, 3.0, 1.5]])
    with pytest.raises(ValueError, match="a\\*c is not an output and cannot be evaluated"):
        ResultFunction(model, {"b": 1.0})({"a": np.array([0.0, 1.0]), "c": 1.0})
    hidden = es.model("hidden", sympy.Matrix([es.assign("Z", a + b + c)]))
    with pytest.raises(ValueError, match="result entry Z is not an output"):
        ResultFunction(hidden)


def test_model_numeric_keeps_result_axes_first():
    robot = sm.Robot.serial(2, alpha=[0, sympy.pi / 2], d=[0, 1])
    model = sm.fast_dgm(robot)
    th = np.linspace(-1, 1, 5)
    stacked = ResultFunction(model)({"th1": th, "th2": 0.3})
    numeric = model.numeric({"th1": th, "th2": 0.3}, axes="last")
    assert stacked.shape == (5, 4, 4) and numeric.shape == (4, 4, 5)
    np.testing.assert_array_equal(np.moveaxis(numeric, -1, 0), stacked)
    np.testing.assert_array_equal(model.numeric({"th1": th, "th2": 0.3}, axes="first"), stacked)
    q1 = sympy.Symbol("th1", real=True)
    np.testing.assert_array_equal(model.numeric({q1: 0.2, "th2": 0.3}),
                                  ResultFunction(model)(th1=0.2, th2=0.3))


def test_dynamic_models_give_columns_and_matrices():
    robot, values = sm.robots.load("rx90"), sm.robots.values("rx90")
    inertia = sm.inertia_matrix(robot)
    state = {**values, **{f"th{k}": 0.2 * k for k in range(1, 7)}}
    A = ResultFunction(inertia, values)(state)
    assert A.shape == (6, 6)
    np.testing.assert_allclose(A, A.T, atol=1e-12)  # symmetric, both halves from outputs
    assert np.all(np.linalg.eigvalsh(A) > 0)


@pytest.mark.parametrize("builder", [sm.dim, sm.energy_model], ids=["dim", "energy"])
def test_c_and_numpy_backends_give_the_same_arrays(builder, c_compiler, rng):
    """The observation matrices of the RX-90 from the C batch library and from NumPy."""
    model, values = builder(sm.robots.load("rx90")), sm.robots.values("rx90")
    c, numpy = ResultFunction(model, values, backend="c"), ResultFunction(model, values)
    assert isinstance(c.compiled, CBatchModel) and isinstance(numpy.compiled, CompiledModel)
    assert c.variables == numpy.variables and c.constants == numpy.constants
    states = {n: rng.uniform(-2, 2, 300) for n in numpy.variables}
    W = c(states)
    assert W.shape == (300, *model.result.shape)
    np.testing.assert_allclose(W, numpy(states), rtol=1e-12, atol=1e-12)
    one = {n: float(v[7]) for n, v in states.items()}  # floats in, one matrix out
    np.testing.assert_allclose(c(one), W[7], rtol=1e-12, atol=1e-12)
    # broadcasting: one variable over the rows of a grid, one scalar, the others (4, 5)
    first, second, *others = numpy.variables
    grid = {first: rng.uniform(-2, 2, (4, 1)), second: 0.3,
            **{n: rng.uniform(-2, 2, (4, 5)) for n in others}}
    assert c(grid).shape == (4, 5, *model.result.shape)
    np.testing.assert_allclose(c(grid), numpy(grid), rtol=1e-12, atol=1e-12)
    outputs = c.outputs(grid)
    for name, value in numpy.outputs(grid).items():
        assert np.shape(outputs[name]) == np.shape(value), name
        np.testing.assert_allclose(outputs[name], value, rtol=1e-12, atol=1e-12)


def test_auto_backend_is_c_with_a_compiler(c_compiler):
    model = sm.dim(sm.robots.load("planar2r"))
    function = ResultFunction(model, sm.robots.values("planar2r"), backend="auto")
    assert isinstance(function.compiled, CBatchModel)


def test_auto_backend_is_numpy_without_a_compiler(monkeypatch):
    monkeypatch.setenv("CC", "symoro-no-such-compiler")
    model, values = sm.dim(sm.robots.load("planar2r")), sm.robots.values("planar2r")
    with pytest.raises(CompilerNotFoundError, match="symoro-no-such-compiler"):
        ResultFunction(model, values, backend="c")
    function = ResultFunction(model, values, backend="auto")
    assert isinstance(function.compiled, CompiledModel)
    with pytest.raises(ValueError, match="unknown backend 'fortran'"):
        ResultFunction(model, values, backend="fortran")
