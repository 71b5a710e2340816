"""The operation counting rule of SPEC §4, on hand-made expressions.

n-term sum: n−1 additions; n-factor product: n−1 multiplications with ±1 factors free;
x**k (integer k ≥ 2): k−1 multiplications; a division is a multiplication; sin, cos, sign,
sqrt, atan2… are functions.  A negation is free.
"""

from __future__ import annotations

import pytest
import sympy

from symoro.core.ops import OpCount, count_equations, count_ops

a, b, c, d = sympy.symbols("a b c d", real=True)
E = sympy.UnevaluatedExpr


@pytest.mark.parametrize("expr, add, mul, func", [
    # atoms and negation
    (a, 0, 0, 0),
    (sympy.Integer(3), 0, 0, 0),
    (-a, 0, 0, 0),
    # sums: n terms, n-1 additions; a subtraction is an addition
    (a + b, 1, 0, 0),
    (a + b + c + d, 3, 0, 0),
    (a - b, 1, 0, 0),
    (-a - b - c, 2, 0, 0),
    (a + 1, 1, 0, 0),
    # products: n factors, n-1 multiplications; ±1 factors free, other numbers not
    (a * b, 0, 1, 0),
    (a * b * c * d, 0, 3, 0),
    (-a * b, 0, 1, 0),
    (2 * a, 0, 1, 0),
    (-2 * a * b, 0, 2, 0),
    # integer powers: k-1 multiplications
    (a**2, 0, 1, 0),
    (a**5, 0, 4, 0),
    (a**2 * b**3, 0, 1 + 1 + 2, 0),
    # divisions count as multiplications
    (a / b, 0, 1, 0),
    (1 / a, 0, 1, 0),
    (-1 / a, 0, 1, 0),
    (1 / (a * b), 0, 2, 0),
    (2 / (a * b), 0, 2, 0),
    (a / b**2, 0, 2, 0),
    (a**-3, 0, 3, 0),
    (a / 2, 0, 1, 0),
    (sympy.Rational(1, 2), 0, 1, 0),
    # functions apart; what is inside counts too
    (sympy.sin(a), 0, 0, 1),
    (sympy.cos(a + b), 1, 0, 1),
    (sympy.sign(a) * b, 0, 1, 1),
    (sympy.atan2(a, b * c), 0, 1, 1),
    (sympy.sqrt(a), 0, 0, 1),
    (sympy.sqrt(a * b + 1), 1, 1, 1),
    (1 / sympy.sqrt(a), 0, 1, 1),
    (b / sympy.sqrt(a), 0, 1, 1),
    (sympy.Abs(a - b), 1, 0, 1),
    (sympy.sin(a) ** 2, 0, 1, 1),
    # a mixed example: C1*C2*D3 - S1*RL4 + cos(th)
    (a * b * c - d * a + sympy.cos(c), 2, 3, 1),
])
def test_counting_rule(expr, add, mul, func):
    assert count_ops(expr) == OpCount(add=add, mul=mul, func=func)


def test_nested_expression_counts_every_level():
    # (a + b)*(c - d) + a*(b + c*d): 4 additions, 3 multiplications
    expr = E(a + b) * E(c - d) + a * (b + c * d)
    assert count_ops(expr) == OpCount(add=4, mul=3, func=0)


def test_totals_and_text():
    total = count_equations([a * b, a + b + c, sympy.sin(a)])
    assert total == OpCount(add=2, mul=1, func=1)
    assert total.total == 4
    assert str(total) == "1 multiplications, 2 additions, 1 functions"
    assert OpCount(1, 2, 3) + OpCount(4, 5, 6) == OpCount(5, 7, 9)
