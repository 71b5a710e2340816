"""The equation system (guide §3.5.1, customised symbolic method) and the model's pruning
and common-subexpression elimination."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import sympy

import symoro as sm
from symoro.core.equations import EquationSystem, is_trivial

a, b, c, d, e = sympy.symbols("a b c d e", real=True)


def _values(model, values):
    """Every defined symbol by SymPy substitution, in equation order (no printer)."""
    known = {s: sympy.Float(values[s.name], 30) for s in model.inputs}
    out = {}
    for symbol, rhs in model.equations:
        known[symbol] = rhs.xreplace(known).evalf(30)
        out[symbol.name] = float(known[symbol])
    return out


def _assert_ordered(model):
    """Each right-hand side uses only inputs and symbols defined before it."""
    seen = set(model.inputs)
    for symbol, rhs in model.equations:
        assert rhs.free_symbols <= seen, (symbol, rhs.free_symbols - seen)
        assert symbol not in seen, f"{symbol} defined twice"
        seen.add(symbol)


def test_equal_and_opposite_expressions_reuse_one_name():
    es = EquationSystem()
    x = es.assign("X1", a * b + 1)
    assert es.assign("X2", a * b + 1) is x
    assert es.assign("X3", -a * b - 1) == -x
    assert es.assign("X4", (a * b + 1) * 1) is x
    assert es.equations == [(x, a * b + 1)]


def test_atoms_and_their_opposites_stay_unnamed():
    es = EquationSystem()
    assert es.assign("A", a) is a
    assert es.assign("N", -a) == -a
    assert es.assign("K", 3) == 3
    assert es.assign("F", 0.5) == sympy.Float(0.5)
    assert es.assign("Z", 0) == 0
    assert es.equations == []
    assert is_trivial(-a) and is_trivial(sympy.Integer(-2)) and not is_trivial(2 * a)


def test_names_never_collide():
    es = EquationSystem(reserved=["X"])
    first = es.assign("X", a * b)
    second = es.assign("X", a * c)
    assert (first.name, second.name) == ("X_2", "X_3")


def test_zeros_propagate():
    es = EquationSystem()
    w = es.assign_vector("W", 2, sympy.Matrix([0, 0 * a + b * 0, b * c]))
    assert list(w) == [0, 0, sympy.Symbol("W32", real=True)]
    assert len(es.equations) == 1
    # a planar chain: the z row of the rotation and z of the position vanish exactly,
    # and are not outputs
    model = sm.transform(sm.Robot.serial(3, d=[0, 1, 1]), 0, 3)
    assert list(model.result[2, :]) == [0, 0, 1, 0]
    assert all(not rhs.is_zero for _, rhs in model.equations)
    # a zero length deletes terms: fewer operations than a symbolic length
    D = sympy.Symbol("D2", real=True)
    symbolic = sm.transform(sm.Robot.serial(3, d=[0, D, 1]), 0, 3).ops()
    zero = sm.transform(sm.Robot.serial(3, d=[0, 0, 1]), 0, 3).ops()
    assert zero.mul < symbolic.mul


def test_trigonometric_names_and_reuse():
    th1, th2, th3 = sympy.symbols("th1 th2 th3", real=True)
    es = EquationSystem({th1: 1, th2: 2, th3: 3})
    c1 = es.cos(th1)
    assert c1.name == "C1" and es.cos(th1) is c1
    assert es.sin(th2 + th3).name == "S23"
    assert es.trig(sympy.cos(th1) * sympy.sin(th1)) == c1 * sympy.Symbol("S1", real=True)
    assert es.cos(sympy.pi / 3) == sympy.Rational(1, 2)  # constants are not named


def test_outputs_and_definitions():
    es = EquationSystem()
    y = es.output("Y", a)  # an output is always written, even an atom
    assert es.equations[-1] == (y, a) and es.outputs == [y]
    assert es.output("K", sympy.Integer(2)) == 2 and es.outputs == [y]
    z = es.define("Z", a * b)
    assert es.define("Z", a * b) != z  # define never reuses
    model = es.model("m", sympy.Matrix([y, 2]))
    assert model.outputs == (y,) and model.inputs == (a, b)


def _dead_code_model():
    es = EquationSystem()
    x = es.assign("X", a * b)
    dead1 = es.assign("DEAD1", x + c)       # only used by another dead equation
    es.assign("DEAD2", dead1 * d)
    y = es.output("Y", x * c + 1)
    kept = es.assign("R", d * e)             # not an output but in the result
    return es.model("m", sympy.Matrix([y, kept])), {"X", "Y", "R"}


def test_pruned_keeps_exactly_what_outputs_and_result_need():
    model, live = _dead_code_model()
    pruned = model.pruned()
    assert {s.name for s, _ in pruned.equations} == live
    assert [s.name for s, _ in pruned.equations] == ["X", "Y", "R"]  # order kept
    assert pruned.pruned() == pruned
    values = {"a": 0.3, "b": -1.2, "c": 2.0, "d": 0.7, "e": 1.5}
    assert model.evaluate(values) == pytest.approx(pruned.evaluate(values))
    assert pruned.ops().total < model.ops().total
    # a DGM of two branches of a tree, keeping one: the other branch's equations go, the
    # shared ones (C1, S1) stay
    tree = sm.Robot.from_table("tree", ant=[0, 1, 1, 3], sigma=[0, 0, 0, 0], d=[0, 1, 1, 1])
    both = sm.dgm(tree, [2, 4])
    one = dataclasses.replace(both, outputs=tuple(s for s in both.outputs
                                                  if s.name.startswith("T0_4_")),
                              result=both.result[4:, :],
                              constants=tuple(c for c in both.constants
                                              if c[0].startswith("T0_4_")))
    names = {s.name for s, _ in one.pruned().equations}
    assert not any(n.startswith("T0_2_") for n in names)
    assert {"C1", "S1"} <= names and len(names) < len(both)
    _assert_ordered(one.pruned())
    values = {s.name: 0.1 * k for k, s in enumerate(both.inputs, start=1)}
    got = one.pruned().evaluate(values)
    assert got == pytest.approx({k: v for k, v in both.evaluate(values).items()
                                 if k.startswith("T0_4_")})


def _cse_models():
    rx90 = sm.robots.load("rx90")
    es = EquationSystem()
    u = es.assign("U", a * b)
    es.output("Y0", u + c)
    # nested: a*b + c, then its square, in two outputs; the placement must follow uses
    es.output("Y1", (a * b + c) ** 2 * d + sympy.sin(a * b + c))
    es.output("Y2", (a * b + c) ** 2 * e + sympy.sin(a * b + c) * d)
    return [sm.transform(rx90, 0, 6), sm.dgm(sm.robots.load("stanford")),
            es.model("nested", sympy.Matrix([es.outputs]))]


@pytest.mark.parametrize("k", range(3))
def test_cse_preserves_values_and_places_definitions_before_use(k):
    model = _cse_models()[k]
    reduced = model.cse()
    _assert_ordered(model)
    _assert_ordered(reduced)
    new = [s for s, _ in reduced.equations if s.name.startswith("CSE")]
    assert new, "expected common subexpressions"
    assert [s for s, _ in reduced.equations if s not in set(new)] == \
        [s for s, _ in model.equations]  # the original equations keep their order
    assert reduced.ops().total < model.ops().total
    rng = np.random.default_rng(k)
    for _ in range(3):
        values = {s.name: float(rng.uniform(-2, 2)) for s in model.inputs}
        before, after = _values(model, values), _values(reduced, values)
        for s in model.outputs:
            assert after[s.name] == pytest.approx(before[s.name], abs=1e-12)
        assert reduced.evaluate(values) == pytest.approx(model.evaluate(values), abs=1e-12)


def test_cse_of_a_model_without_repetition_is_itself():
    es = EquationSystem()
    es.output("Y", a * b + c)
    model = es.model("m", sympy.Matrix([es.outputs]))
    assert model.cse() is model
