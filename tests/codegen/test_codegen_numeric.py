"""Generated Python and C give the numbers of the model — checked by running them.

The reference is independent of every printer: the equations substituted one by one with
SymPy (:func:`reference_values`) and, for transforms, the product of the numeric MDH
matrices (guide eq. 1.3, :func:`mdh_reference.mdh_matrix`).
"""

from __future__ import annotations

import re
import shutil

import numpy as np
import pytest
import sympy
from codegen_helpers import (
    GCC_FLAGS,
    compile_c,
    geometric_robot,
    import_python,
    random_inputs,
    reference_outputs,
    run_gcc,
)
from mdh_reference import mdh_matrix

import symoro as sm
from symoro.core.equations import EquationSystem

pytestmark = pytest.mark.skipif(shutil.which("gcc") is None, reason="gcc is not installed")

TOL = 1e-12


def _numeric_frame(robot, j, values):
    f = robot.frame(j)
    subs = {sympy.Symbol(k, real=True): v for k, v in values.items()}
    args = [float(getattr(f, k).xreplace(subs)) for k in ("gamma", "b", "alpha", "d",
                                                             "theta", "r")]
    return mdh_matrix(*args)


def _numeric_transform(robot, i, j, values):
    """iTj from the numeric frame matrices along the tree path (guide eq. 1.9)."""
    up, down = robot.path(i, j)
    T = np.eye(4)
    for k in up:
        T = T @ np.linalg.inv(_numeric_frame(robot, k, values))
    for k in down:
        T = T @ _numeric_frame(robot, k, values)
    return T


def _cases():
    """(model, robot, i, j) for random serial and tree robots and the samples."""
    rng = np.random.default_rng(7)
    cases = []
    for k in range(8):
        n = int(rng.integers(2, 8))
        robot = geometric_robot(rng, n, tree=k % 2 == 1, name=f"g{k}")
        j = robot.terminal_frames[-1]
        cases.append((sm.fast_dgm(robot, 0, j), robot, 0, j))
        cases.append((sm.transform(robot, 0, j), robot, 0, j))
        a, b = (int(x) for x in rng.integers(0, n + 1, 2))
        cases.append((sm.transform(robot, a, b), robot, a, b))
        cases.append((sm.fast_dgm(robot, b, a), robot, b, a))
    for name in ("planar2r", "rx90", "stanford"):
        robot = sm.robots.load(name)
        j = robot.terminal_frames[0]
        cases.append((sm.fast_dgm(robot), robot, 0, j))
        cases.append((sm.transform(robot, 0, j), robot, 0, j))
    return cases


CASES = _cases()


@pytest.fixture(scope="module")
def c_functions(tmp_path_factory):
    return compile_c([model for model, *_ in CASES], tmp_path_factory.mktemp("c"))


@pytest.mark.parametrize("k", range(len(CASES)))
def test_python_c_and_evaluate_agree_with_the_mdh_product(k, c_functions, tmp_path):
    model, robot, i, j = CASES[k]
    rng = np.random.default_rng(100 + k)
    python_function = import_python(model, tmp_path)
    for _ in range(3):
        values = random_inputs(model, rng)
        expected = _numeric_transform(robot, i, j, values)
        reference = reference_outputs(model, values)
        from_python = python_function(**values)
        from_c = c_functions[k](values)
        from_model = model.evaluate(values)
        for r, c in np.ndindex(4, 4):
            entry = model.result[r, c]
            if entry.is_Number:
                assert float(entry) == pytest.approx(expected[r, c], abs=TOL)
                continue
            name = entry.name
            assert reference[name] == pytest.approx(expected[r, c], abs=1e-10)
            for got in (from_python[name], from_c[name], from_model[name]):
                assert got == pytest.approx(reference[name], abs=TOL, rel=TOL)
        np.testing.assert_allclose(model.numeric(values), expected, atol=1e-10)


def test_python_broadcasts_over_many_states(tmp_path):
    model = sm.fast_dgm(sm.robots.load("rx90"))
    rng = np.random.default_rng(3)
    values = {s.name: rng.uniform(-2, 2, 50) for s in model.inputs}
    got = import_python(model, tmp_path)(**values)
    for k in (0, 17, 49):
        one = reference_outputs(model, {n: float(v[k]) for n, v in values.items()})
        for name, value in one.items():
            assert got[name][k] == pytest.approx(value, abs=TOL)


def _special_model():
    """Functions, rationals, π, floats, divisions, powers: every printing rule at once."""
    a, b, c = sympy.symbols("a b c", real=True)
    es = EquationSystem()
    x = es.assign("X", a * b + c)
    es.output("Y1", sympy.sign(a) * b**3 + sympy.sqrt(a**2 + 1) + sympy.atan2(a, b))
    es.output("Y2", sympy.pi * a / 3 + sympy.Rational(1, 7) + sympy.Float(0.1) * b)
    es.output("Y3", 1 / (a * b) + b**-2 + x**2 - sympy.Abs(c) * x)
    es.output("Y4", sympy.cos(x) ** 2 + sympy.tan(c) + sympy.exp(-a) + (a + b) ** 3)
    es.output("Y5", sympy.sqrt(2) * sympy.E - x / sympy.sqrt(b**2 + 2))
    return es.model("special", sympy.Matrix([es.outputs]))


def test_functions_constants_and_powers_in_python_and_c(tmp_path):
    model = _special_model()
    (c_function,) = compile_c([model], tmp_path)
    python_function = import_python(model, tmp_path)
    rng = np.random.default_rng(11)
    for _ in range(20):
        values = random_inputs(model, rng)
        reference = reference_outputs(model, values)
        for got in (c_function(values), python_function(**values), model.evaluate(values)):
            for name, value in reference.items():
                assert got[name] == pytest.approx(value, rel=TOL, abs=TOL), name
    code = model.to_c()
    assert "M_PI" not in code and "pow(b, 3)" not in code  # strict C99, products
    assert "(b*b*b)" in code


def test_keywords_never_reach_the_code(tmp_path):
    """Parameters named like keywords or built-ins of Python, C and Matlab still work."""
    names = {"double": "d", "end": "r", "lambda": "theta", "in": "d2", "if": "r2"}
    s = {k: sympy.Symbol(k, real=True) for k in names}
    robot = sm.Robot.from_table("kw", sigma=[0, 1], theta=[s["lambda"], 0.3],
                                d=[s["double"], s["in"]], r=[s["end"], s["if"]],
                                alpha=[0.2, sympy.pi / 2])
    model = sm.fast_dgm(robot)
    assert {x.name for x in model.inputs} == set(names)
    (c_function,) = compile_c([model], tmp_path)
    python_function = import_python(model, tmp_path)
    rng = np.random.default_rng(5)
    values = random_inputs(model, rng)
    reference = reference_outputs(model, values)
    generated = python_function(**{sm_name + "_": v for sm_name, v in values.items()})
    for got in (c_function(values), generated, model.evaluate(values)):
        for name, value in reference.items():
            assert got[name] == pytest.approx(value, abs=TOL)
    code = model.to_c()
    assert "const double in_ = in[" in code and "const double double_ = in[" in code


def test_c_compiles_cleanly_without_pruning_and_without_inputs(tmp_path):
    """Dead equations are marked used; a model with no input casts ``in`` away."""
    a, b = sympy.symbols("a b", real=True)
    es = EquationSystem()
    es.assign("DEAD", a * b + 1)  # nothing uses it
    es.output("Y", a + 2 * b)
    with_dead = es.model("withdead", sympy.Matrix([es.outputs]))
    fixed = sm.Robot.from_table("fixed", sigma=[0, 2], alpha=[0, sympy.pi / 6],
                                d=[0, sympy.Rational(1, 2)])
    constant = sm.transform(fixed, 1, 2)
    assert constant.inputs == () and constant.outputs
    nothing = sm.transform(fixed, 2, 2)
    assert nothing.outputs == ()
    sources = {"dead.c": with_dead.to_c(prune=False), "pruned.c": with_dead.to_c(),
               "constant.c": constant.to_c(), "nothing.c": nothing.to_c()}
    assert "(void)DEAD;" in sources["dead.c"] and "DEAD" not in sources["pruned.c"]
    assert "(void)in;" in sources["constant.c"] and "(void)out;" in sources["nothing.c"]
    for file_name, code in sources.items():
        path = tmp_path / file_name
        path.write_text(code)
        run_gcc([*GCC_FLAGS, "-c", str(path), "-o", str(tmp_path / (file_name + ".o"))])
    (c_function,) = compile_c([constant], tmp_path)
    got = c_function({})
    assert got == pytest.approx(reference_outputs(constant, {}), abs=TOL)
    assert {k: v for k, v in constant.evaluate({}).items() if k in got} == pytest.approx(
        got, abs=TOL)


def test_c_comment_lists_inputs_outputs_and_cost_and_main_program_runs(tmp_path):
    """The index comment is right, and a main() built from it prints the model's numbers."""
    model = sm.fast_dgm(sm.robots.load("rx90")).pruned()
    code = model.to_c()
    listed_inputs = re.findall(r"in\[(\d+)\] = (\w+)", code.split("*/")[0])
    assert [name for _, name in listed_inputs] == [s.name for s in model.inputs]
    assert [int(k) for k, _ in listed_inputs] == list(range(len(model.inputs)))
    listed_outputs = re.findall(r"out\[(\d+)\] = (\w+)  result\((\d), (\d)\)",
                                code.split("*/")[0])
    assert [name for _, name, _, _ in listed_outputs] == [s.name for s in model.outputs]
    for _, name, r, c in listed_outputs:
        assert model.result[int(r) - 1, int(c) - 1].name == name
    ops = model.ops()
    assert (f"Cost: {ops.mul} multiplications, {ops.add} additions, {ops.func} function "
            f"calls.") in code
    assert code.count("#include <math.h>") == 1
    header = model.to_c(header=True)
    prototype = (f"void fgm(const double in[restrict {len(model.inputs)}], "
                 "double out[restrict 12]);")
    assert prototype in header and "#ifndef SYMORO_FGM_H" in header
    assert prototype[:-1] in code  # the definition matches the prototype
    rng = np.random.default_rng(2)
    values = random_inputs(model, rng)
    main = "\n".join([
        "#include <stdio.h>", '#include "fgm.h"', "int main(void) {",
        f"    const double in[{len(model.inputs)}] = "
        f"{{{', '.join(repr(values[s.name]) for s in model.inputs)}}};",
        "    double out[12];", "    fgm(in, out);",
        '    for (int k = 0; k < 12; ++k) printf("%.17g\\n", out[k]);', "    return 0;", "}"])
    (tmp_path / "fgm.c").write_text(code)
    (tmp_path / "fgm.h").write_text(header)
    (tmp_path / "main.c").write_text(main)
    run_gcc([*GCC_FLAGS, str(tmp_path / "main.c"), str(tmp_path / "fgm.c"), "-o",
             str(tmp_path / "main"), "-lm"])
    import subprocess

    printed = subprocess.run([str(tmp_path / "main")], capture_output=True, text=True,
                             check=True).stdout.split()
    reference = reference_outputs(model, values)
    for s, text in zip(model.outputs, printed, strict=True):
        assert float(text) == pytest.approx(reference[s.name], abs=TOL)


def test_cse_and_pruned_models_print_and_compile(tmp_path):
    robot = sm.robots.load("rx90")
    models = [sm.transform(robot, 0, 6).cse(), sm.fast_dgm(robot).pruned().cse()]
    callers = compile_c(models, tmp_path)
    rng = np.random.default_rng(9)
    for model, call in zip(models, callers, strict=True):
        values = random_inputs(model, rng)
        reference = reference_outputs(model, values)
        assert call(values) == pytest.approx(reference, abs=TOL)
        assert import_python(model, tmp_path)(**values) == pytest.approx(reference, abs=TOL)
