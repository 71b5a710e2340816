"""The LaTeX printer: environment, one line per equation, balanced braces, readable names."""

from __future__ import annotations

import re

import pytest
import sympy

import symoro as sm
from symoro.codegen.latex import latex_matrix, latex_name, symbol_names
from symoro.core.equations import EquationSystem


def _balanced(text: str) -> bool:
    depth = 0
    for token in re.findall(r"\\\\|\\[{}]|[{}]", text):  # a line break, \{ \}, or a brace
        if token not in ("{", "}"):
            continue
        depth += 1 if token == "{" else -1
        if depth < 0:
            return False
    return depth == 0


@pytest.mark.parametrize("name", ["planar2r", "rx90", "stanford", "sr400"])
def test_align_block_of_the_samples(name):
    robot = sm.robots.load(name)
    for model in (sm.fast_dgm(robot), sm.transform(robot, 0, robot.terminal_frames[0])):
        latex = model.to_latex()
        lines = latex.splitlines()
        assert lines[0] == r"\begin{align*}" and lines[-1] == r"\end{align*}"
        body = lines[1:-1]
        assert len(body) == len(model.equations)
        assert all(line.count("&=") == 1 for line in body)
        assert all(line.endswith(r" \\") for line in body[:-1])
        assert not body[-1].endswith(r"\\")
        assert _balanced(latex)
        plain = latex.replace(r"\theta", "").replace(r"\mathit", "")
        assert "th" not in plain  # joint angles all rendered θ
        assert "_" not in re.sub(r"_\{", "", latex)  # no stray underscore (subscripts only)


def test_symbol_names():
    assert latex_name("th1") == r"\theta_{1}"
    assert latex_name("C23") == "C_{23}" and latex_name("S1") == "S_{1}"
    assert latex_name("W32") == r"\omega_{32}" and latex_name("WP32") == r"\dot{\omega}_{32}"
    assert latex_name("QP1") == r"\dot{q}_{1}" and latex_name("QDP12") == r"\ddot{q}_{12}"
    assert latex_name("GAM3") == r"\Gamma_{3}"
    assert latex_name("T0_6_11") == "{}^{0}T_{6,11}" and latex_name("Tw_2_34") == "{}^{w}T_{2,34}"
    assert latex_name("W3_12") == r"\omega_{3,12}"
    assert latex_name("alpha2") == r"\alpha_{2}" and latex_name("Omega") == r"\Omega"
    assert latex_name("XX1") == r"\mathit{XX}_{1}" and latex_name("D3") == "D_{3}"
    assert latex_name("if_") == r"\mathrm{if\_}"
    # names that would look alike are written verbatim instead
    names = symbol_names([sympy.Symbol("th1"), sympy.Symbol("theta1"), sympy.Symbol("S1")])
    assert sorted(names.values()) == sorted([r"\mathrm{th1}", r"\mathrm{theta1}", "S_{1}"])


def test_max_equations_and_environment():
    model = sm.fast_dgm(sm.robots.load("rx90"))
    latex = model.to_latex(max_equations=5, environment="aligned")
    lines = latex.splitlines()
    assert lines[0] == r"\begin{aligned}" and lines[-1] == r"\end{aligned}"
    assert len(lines) == 5 + 3
    left_out = len(model.equations) - 5
    assert rf"\vdots \quad \text{{({left_out} more equations)}}" in lines[-2]
    assert model.to_latex(max_equations=len(model.equations)) == model.to_latex()
    assert _balanced(latex)
    with pytest.raises(ValueError):
        model.to_latex(environment="equation")
    with pytest.raises(ValueError):
        model.to_latex(max_equations=-1)


def test_expressions_are_sympy_latex():
    a, b = sympy.symbols("th1 QP1", real=True)
    es = EquationSystem()
    es.output("Y", sympy.sqrt(a) / b + sympy.Rational(1, 3))
    latex = es.model("m", sympy.Matrix([es.outputs])).to_latex()
    assert r"Y &= " in latex and r"\frac{\sqrt{\theta_{1}}}{\dot{q}_{1}}" in latex
    assert r"\frac{1}{3}" in latex


def test_latex_matrix_of_the_result():
    model = sm.transform(sm.robots.load("rx90"), 0, 6)
    latex = latex_matrix(model)
    assert latex.startswith(r"\left[\begin{matrix}") and latex.endswith(r"\end{matrix}\right]")
    rows = latex[len(r"\left[\begin{matrix}"):-len(r"\end{matrix}\right]")].split(r"\\")
    assert len(rows) == 4 and all(row.count("&") == 3 for row in rows)
    assert "{}^{0}T_{6,11}" in rows[0] and rows[3].split("&")[3].strip() == "1"
    assert _balanced(latex)
