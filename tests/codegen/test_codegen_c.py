"""The generated C: one sincos call per angle, folded constants, restrict, same numbers."""

import ctypes
import math
import re
import shutil
import subprocess

import numpy as np
import pytest
import sympy
from codegen_helpers import GCC_FLAGS, random_inputs, run_gcc

import symoro as sm
from symoro.core.equations import EquationSystem

pytestmark = pytest.mark.skipif(shutil.which("gcc") is None, reason="gcc is not installed")
TOL = 1e-12


def _call(library, model, values):
    function = getattr(ctypes.CDLL(str(library)), model.name)
    function.restype = None
    inputs = (ctypes.c_double * max(len(model.inputs), 1))(
        *[values[s.name] for s in model.inputs])
    outputs = (ctypes.c_double * max(len(model.outputs), 1))()
    function(inputs, outputs)
    return [outputs[k] for k in range(len(model.outputs))]


def test_every_angle_with_a_sine_and_a_cosine_makes_one_call():
    code = sm.fast_dgm(sm.robots.load("rx90")).to_c()
    calls = re.findall(r"symoro_sincos\((.+?), &(\w+), &(\w+)\);", code)
    assert [(s, c) for _, s, c in calls] == [("S1", "C1"), ("S2", "C2"), ("S23", "C23"),
                                             ("S4", "C4"), ("S5", "C5"), ("S6", "C6")]
    assert calls[2][0] == "th2 + th3"
    body = code[code.index("void fgm"):]
    assert " sin(" not in body and " cos(" not in body
    assert "double S1, C1;" in body and code.count("static inline void symoro_sincos") == 1


def test_a_lone_sine_stays_a_plain_call_and_a_clashing_name_disables_pairing():
    q, t = sympy.symbols("q t", real=True)
    es = EquationSystem()
    es.output("Y", es.assign("S", sympy.sin(q)) + es.assign("C", sympy.cos(t)))
    code = es.model("lone", sympy.Matrix([es.outputs])).to_c()
    assert "symoro_sincos" not in code and "const double S = sin(q);" in code
    es = EquationSystem()
    clash = sympy.Symbol("symoro_sincos", real=True)
    es.output("Y", es.assign("S", sympy.sin(q)) * es.assign("C", sympy.cos(q)) + clash)
    code = es.model("clash", sympy.Matrix([es.outputs])).to_c()
    assert "symoro_sincos(" not in code and "const double C = cos(q);" in code


def test_constants_are_folded_to_literals():
    x, y = sympy.symbols("x y", real=True)
    es = EquationSystem()
    es.output("A", sympy.Rational(1, 2) * x - sympy.Rational(1, 3) * y)
    es.output("B", sympy.sqrt(2) * x + sympy.pi / 2)
    es.output("D", sympy.cos(x + sympy.Rational(1, 4)) * sympy.pi * y / 4)
    code = es.model("consts", sympy.Matrix([es.outputs])).to_c()
    assert "1.0/2.0" not in code and "1.0/3.0" not in code and "sqrt(" not in code
    assert "const double A = 0.5*x - 0.3333333333333333*y;" in code
    assert "const double B = 1.4142135623730951*x + 1.5707963267948966;" in code
    assert "const double D = 0.7853981633974483*y*cos(x + 0.25);" in code


def test_interface_is_restrict_qualified():
    model = sm.fast_dgm(sm.robots.load("planar2r"))
    assert "void fgm(const double in[restrict 3], double out[restrict 6])" in model.to_c()
    assert "void fgm(const double in[restrict 3], double out[restrict 6]);" in \
        model.to_c(header=True)


@pytest.mark.parametrize("defines", [[], ["-D_GNU_SOURCE"], ["-DSYMORO_SERIES_TRIG"]],
                         ids=["portable", "gnu", "series"])
def test_every_sincos_branch_gives_the_numbers_of_evaluate(tmp_path, defines):
    """glibc's ``sincos``, sin-then-cos and the series: all equal to ``evaluate``."""
    robot = sm.robots.load("rx90")
    models = [sm.fast_dgm(robot), sm.idm(robot)]
    rng = np.random.default_rng(7)
    for model in models:
        source = tmp_path / f"{model.name}.c"
        source.write_text(model.to_c())
        library = tmp_path / f"lib{model.name}{len(defines)}.so"
        run_gcc([*GCC_FLAGS, *defines, "-shared", "-fPIC", str(source), "-o", str(library),
                 "-lm"])
        if "-D_GNU_SOURCE" in defines:  # the library really calls sincos
            symbols = subprocess.run(["nm", "-D", str(library)], capture_output=True,
                                     text=True).stdout if shutil.which("nm") else "sincos"
            assert "sincos" in symbols
        for _ in range(5):
            values = random_inputs(model, rng)
            expected = model.evaluate(values)
            got = _call(library, model, values)
            np.testing.assert_allclose(got, [expected[s.name] for s in model.outputs],
                                       rtol=TOL, atol=TOL)


def _sincos_library(tmp_path, defines=()):
    x = sympy.Symbol("x", real=True)
    es = EquationSystem()
    es.output("SX", es.assign("S", sympy.sin(x)))
    es.output("CX", es.assign("C", sympy.cos(x)))
    model = es.model("trig", sympy.Matrix([es.outputs]))
    source = tmp_path / "trig.c"
    source.write_text(model.to_c(prune=False))
    assert "symoro_sincos(x, &S, &C);" in source.read_text()
    library = tmp_path / f"libtrig{len(defines)}.so"
    run_gcc([*GCC_FLAGS, *defines, "-shared", "-fPIC", str(source), "-o", str(library), "-lm"])
    function = ctypes.CDLL(str(library)).trig
    function.restype = None

    def sincos(value):
        inputs, outputs = (ctypes.c_double * 1)(value), (ctypes.c_double * 2)()
        function(inputs, outputs)
        return outputs[0], outputs[1]
    return sincos


def test_the_series_sincos_is_within_an_ulp_or_so_of_the_library(tmp_path):
    """Quadrant edges, ±0, tiny angles, angles up to the reduction bound and beyond, NaN."""
    from symoro.codegen.c import SINCOS_BOUND

    sincos = _sincos_library(tmp_path, ["-DSYMORO_SERIES_TRIG"])
    rng = np.random.default_rng(11)
    edges = np.pi / 4 * np.arange(-40, 41)
    points = np.concatenate([
        edges, np.nextafter(edges, np.inf), np.nextafter(edges, -np.inf), [0.0, -0.0, 1e-300],
        rng.uniform(-4, 4, 4000), rng.uniform(-200, 200, 2000),
        rng.uniform(-SINCOS_BOUND, SINCOS_BOUND, 2000), [SINCOS_BOUND, -3e7, 1e300]])
    got = np.array([sincos(float(v)) for v in points])
    worst = np.max(np.abs(got - np.column_stack([np.sin(points), np.cos(points)])))
    assert worst <= 2.5e-16  # one unit in the last place of 1 is 2.2e-16
    assert np.all(np.abs(got) <= 1.0)
    assert math.copysign(1.0, sincos(-0.0)[0]) == -1.0 and sincos(0.0) == (0.0, 1.0)
    assert sincos(1e-300) == (1e-300, 1.0)
    assert all(math.isnan(v) for v in sincos(float("nan")) + sincos(float("inf")))


def test_the_library_trig_by_default_and_the_series_on_request(tmp_path):
    libm = _sincos_library(tmp_path)
    series = _sincos_library(tmp_path, ["-DSYMORO_SERIES_TRIG"])
    points = np.random.default_rng(3).uniform(-4, 4, 500)
    assert all(libm(float(v)) == (math.sin(v), math.cos(v)) for v in points)
    assert any(series(float(v)) != libm(float(v)) for v in points)  # really another code


def test_pedantic_c99_compiles_cleanly(tmp_path):
    source = tmp_path / "ddm.c"
    source.write_text(sm.ddm(sm.robots.load("rx90")).to_c())
    run_gcc([*GCC_FLAGS, "-pedantic", "-c", str(source), "-o", str(tmp_path / "ddm.o")])
