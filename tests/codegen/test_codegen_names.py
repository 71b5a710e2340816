"""Issue 12 items 1 and 6 in the printers: names of <math.h>, C keywords, names over
Matlab's 63 characters and names a model generates all compile and give the same numbers.

One rename rule (:func:`symoro.codegen.names.rename_map`) serves the Python, C and Matlab
printers; each lists the renamed symbols as ``NEW (model symbol OLD)`` in its header, in the
order of the inputs.
"""

from __future__ import annotations

import re
import shutil

import numpy as np
import pytest
import sympy
from codegen_helpers import compile_c, import_python, random_inputs

import symoro as sm
from symoro.codegen.names import MAX_NAME_LENGTH, rename_map, safe_name
from symoro.robot import Robot

MATH_H = ["NAN", "INFINITY", "M_PI", "HUGE_VAL", "sin", "y0", "j1", "exp", "fabs", "double",
          "sqrtf", "FP_NAN", "isnan"]
LONG = ["L" * 70, "L" * 63 + "x", "q" * 63]  # the first two agree on 63 characters


def _robot() -> Robot:
    """Parameters with every hostile name: <math.h>, keywords, long names."""
    s = [sympy.Symbol(n, real=True) for n in MATH_H + LONG]
    n = 4
    d = [s[0], s[1] + s[2], s[3] * s[4], s[5] - s[6]]
    r = [s[7], s[8] * s[9], s[10] + s[13], s[11] + s[12] + s[14] * s[15]]
    return Robot.from_table("mathh", ant=list(range(n)), sigma=[0] * n,
                            alpha=[0.3, sympy.pi / 2, -0.4, sympy.pi / 2], d=d, r=r,
                            theta=[sympy.Symbol(f"th{j}", real=True) for j in range(1, n + 1)])


def _clashing_tree() -> Robot:
    """A tree whose parameters are named like the outputs of its dynamic models."""
    L = {k: sympy.Symbol(k, real=True) for k in ("A11", "W31", "H2", "C1")}
    return Robot.from_table("clash", ant=[0, 1, 1], sigma=[0, 0, 0],
                            alpha=[0, sympy.pi / 2, 0], d=[0, L["A11"], L["W31"] + L["H2"]],
                            r=[0, L["C1"], 0],
                            theta=[sympy.Symbol(f"th{j}", real=True) for j in (1, 2, 3)])


def test_the_rename_rule_keeps_names_distinct_and_short():
    symbols = [sympy.Symbol(n) for n in MATH_H + LONG + ["NAN_", "sin_"]]
    renames = rename_map(symbols)
    final = [renames.get(s, s).name for s in symbols]
    assert len(set(final)) == len(final)
    assert all(len(n) <= MAX_NAME_LENGTH and safe_name(n) == n for n in final)
    assert {s.name for s in renames} == set(MATH_H + LONG[:2])


def test_the_headers_list_the_mapping_in_the_inputs_order():
    model = sm.fast_dgm(_robot())
    inputs = [s.name for s in model.inputs]
    renames = rename_map(set(model.inputs) | model.defined)
    for text, pattern in ((model.to_c(), r"in\[(\d+)\] = (\w+)(?: \(model symbol (\w+)\))?"),
                          (model.to_matlab(), r"in\((\d+)\) = (\w+)(?: \(model symbol (\w+)\))?")):
        listed = re.findall(pattern, text)
        assert [old or new for _, new, old in listed] == inputs
        for _, new, old in listed:
            symbol = sympy.Symbol(old or new, real=True)
            assert new == renames.get(symbol, symbol).name
    matlab = model.to_matlab()
    assert max(len(w) for w in re.findall(r"\b\w+\b", matlab.split("\n", 1)[0])) <= 63
    for line in matlab.splitlines():
        if not line.lstrip().startswith("%"):
            assert all(len(w) <= MAX_NAME_LENGTH for w in re.findall(r"[A-Za-z_]\w*", line))


@pytest.mark.skipif(shutil.which("gcc") is None, reason="gcc is not installed")
def test_hostile_names_compile_in_c_and_agree_with_python(tmp_path):
    models = [sm.fast_dgm(_robot()), sm.jacobian(_robot())]
    tree = _clashing_tree()
    models += [sm.idm(tree), sm.inertia_matrix(tree), sm.ccg(tree), sm.ddm(tree)]
    for model in models[2:]:  # the parameters stay inputs, the outputs are renamed
        assert {"A11", "W31", "H2", "C1"} <= {s.name for s in model.inputs}
    callers = compile_c(models, tmp_path)  # -Werror: a macro or a hidden function fails
    rng = np.random.default_rng(6)
    for model, c_function in zip(models, callers, strict=True):
        values = random_inputs(model, rng)
        expected = model.evaluate(values)
        python_function = import_python(model, tmp_path)
        renames = rename_map(set(model.inputs) | model.defined)
        arguments = {renames.get(s, s).name: values[s.name] for s in model.inputs}
        computed = {s.name for s in model.outputs}  # the C listing has no constant outputs
        for got, names in ((c_function(values), computed), (python_function(**arguments),
                                                            set(expected))):
            assert got.keys() == names and names <= expected.keys()
            for name in names:
                assert got[name] == pytest.approx(expected[name], rel=1e-9, abs=1e-9)
