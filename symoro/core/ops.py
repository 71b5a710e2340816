"""Operation counting, by the one rule every comparison in this project uses.

The rule is stated on the Theory page of the documentation (counting operations).

- an n-term sum costs n−1 additions (a subtraction is an addition);
- an n-factor product costs n−1 multiplications, factors ±1 being free;
- ``x**k`` for an integer k ≥ 2 costs k−1 multiplications; a division is a multiplication;
- sin, cos, sign, sqrt, atan2… are counted apart, as function calls.

Examples
--------
>>> import sympy
>>> a, b, c = sympy.symbols("a b c")
>>> count_ops(a*b - 2*c + sympy.cos(a))
OpCount(add=2, mul=2, func=1)
>>> count_ops(a/b**2)
OpCount(add=0, mul=2, func=0)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable

import sympy

__all__ = ["OpCount", "count_ops", "count_equations"]


@dataclass(frozen=True)
class OpCount:
    """Numbers of additions, multiplications and function calls.

    Examples
    --------
    >>> import symoro as sm
    >>> sm.OpCount(add=1, mul=2) + sm.OpCount(func=1)
    OpCount(add=1, mul=2, func=1)
    """

    add: int = 0
    mul: int = 0
    func: int = 0

    def __add__(self, other: "OpCount") -> "OpCount":
        return OpCount(self.add + other.add, self.mul + other.mul, self.func + other.func)

    @property
    def total(self) -> int:
        return self.add + self.mul + self.func

    def __str__(self) -> str:
        return f"{self.mul} multiplications, {self.add} additions, {self.func} functions"


def _is_unit(e: sympy.Basic) -> bool:
    return bool(e == 1 or e == -1)


def _is_reciprocal(e: sympy.Basic) -> bool:
    return bool(e.is_Pow and e.args[1].is_Number and e.args[1] < 0)


def count_ops(expr: sympy.Basic) -> OpCount:
    """Count the operations needed to evaluate ``expr`` once, as written.

    Examples
    --------
    >>> import sympy
    >>> import symoro as sm
    >>> a, b = sympy.symbols("a b")
    >>> sm.count_ops(a * b + sympy.sin(a))
    OpCount(add=1, mul=1, func=1)
    """
    # complexity: the counting rule, one case per kind of node, kept as one table to read
    add = mul = func = 0
    stack = [(expr, False)]
    while stack:
        e, in_product = stack.pop()
        if e.is_Atom:
            if e.is_Rational and not e.is_Integer and not in_product:
                mul += 1  # a lone p/q is a division
            continue
        if e.is_Add:
            add += len(e.args) - 1
            stack.extend((a, False) for a in e.args)
        elif e.is_Mul:
            factors = [a for a in e.args if not _is_unit(a)]
            mul += max(len(factors) - 1, 0)
            if factors and all(_is_reciprocal(a) for a in factors):
                mul += 1  # -1/x, 1/(x*y): the division by the product is one more
            stack.extend((a, True) for a in factors)
        elif e.is_Pow:
            base, exp = e.args
            if exp.is_Integer:
                k = abs(int(exp))
                # x**-k = 1/(x*...*x): k-1 products, plus the division unless a product
                # already counted it as one of its factors
                mul += k - 1 + (1 if exp < 0 and not in_product else 0)
            else:
                func += 1  # sqrt and other real powers are function calls
                if exp.is_Number:  # the 1/2 of sqrt is no division; 1/sqrt(x) has one
                    mul += 1 if exp < 0 and not in_product else 0
                else:
                    stack.append((exp, False))
            stack.append((base, False))
        elif isinstance(e, sympy.Function) or e.is_Function:
            func += 1
            stack.extend((a, False) for a in e.args)
        else:  # relational or other structure: count what is inside
            stack.extend((a, False) for a in e.args)
    return OpCount(add, mul, func)


def count_equations(rhs: Iterable[sympy.Basic]) -> OpCount:
    """Total cost of a sequence of right-hand sides."""
    total = OpCount()
    for e in rhs:
        total = total + count_ops(e)
    return total
