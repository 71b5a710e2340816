"""Names for sines and cosines, the SYMORO way: ``C1 = cos(th1)``, ``S23 = sin(th2 + th3)``.

The builder (:class:`symoro.core.equations.EquationSystem`) asks :class:`TrigNamer` for the
name of every ``cos``/``sin`` it meets.  Joint angles are named by their joint index (``C1``),
sums of joint angles by the concatenated indices (``C23``, guide §2.2.2: the angle-sum rule for
consecutive parallel revolute joints), any other symbol by its name (``Cg13``).

Also the targeted reduction ``C**2 + S**2 = 1`` used to bring determinants to a compact form.

Examples
--------
>>> import sympy
>>> th1, th2 = sympy.symbols("th1 th2", real=True)
>>> namer = TrigNamer({th1: 1, th2: 2})
>>> namer.name("C", th1 + th2)
'C12'
"""

from __future__ import annotations

from typing import Iterable, Mapping

import sympy

from symoro.core.ops import count_ops
from symoro.robot import indexed_name

__all__ = ["TrigNamer", "lower_degree", "reduce_pythagorean"]


class TrigNamer:
    """Chooses the names of trigonometric intermediate variables."""

    def __init__(self, joint_index: Mapping[sympy.Symbol, int] | None = None,
                 wide: bool = False) -> None:
        self._index = dict(joint_index or {})
        self._wide = wide

    def name(self, prefix: str, angle: sympy.Expr) -> str:
        """``prefix`` is ``"C"`` or ``"S"``; the rest of the name depends on the angle."""
        terms = sympy.Add.make_args(angle)
        if all(t in self._index for t in terms):
            indices = sorted(self._index[t] for t in terms)
            if len(indices) == 1:
                return indexed_name(prefix, indices[0], wide=self._wide)
            sep = "_" if self._wide else ""
            return prefix + sep.join(str(i) for i in indices)
        if isinstance(angle, sympy.Symbol):
            return prefix + str(angle.name)
        return prefix + "A"


def lower_degree(expr: sympy.Expr, C: sympy.Symbol, S: sympy.Symbol) -> sympy.Expr:
    """``expr`` with every ``S**k`` (k ≥ 2) rewritten by ``S² = 1 − C²``: degree ≤ 1 in S.

    >>> C, S, a = sympy.symbols("C S a")
    >>> lower_degree(a*S**3 + C**2, C, S)
    -C**2*S*a + C**2 + S*a
    """
    terms: dict[tuple[int, int], sympy.Expr] = {}
    for term in sympy.Add.make_args(sympy.expand(expr)):
        coeff, i, j = [], 0, 0
        for factor in sympy.Mul.make_args(term):
            base, exp = factor.as_base_exp()
            if base == C and exp.is_Integer:
                i += int(exp)
            elif base == S and exp.is_Integer:
                j += int(exp)
            else:
                coeff.append(factor)
        while j >= 2:  # C^i S^j = C^i S^(j-2) - C^(i+2) S^(j-2)
            j -= 2
            key = (i + 2, j)
            terms[key] = terms.get(key, sympy.Integer(0)) - sympy.Mul(*coeff)
        key = (i, j)
        terms[key] = terms.get(key, sympy.Integer(0)) + sympy.Mul(*coeff)
    return sympy.expand(sympy.Add(*[c * C ** i * S ** j for (i, j), c in terms.items()]))


def reduce_pythagorean(expr: sympy.Expr,
                       pairs: Iterable[tuple[sympy.Symbol, sympy.Symbol]]) -> sympy.Expr:
    """``C² + S² = 1`` applied where it shortens ``expr``, for each ``(C, S)`` pair.

    A targeted rule (never a global ``simplify``): for each pair the powers of S, then those
    of C, are lowered by :func:`lower_degree`, and a rewriting is kept only when it lowers
    the operation count (docs, Theory: counting operations).  The IGM and the Jacobian
    determinant use it.

    >>> C1, S1, a = sympy.symbols("C1 S1 a")
    >>> reduce_pythagorean(a*C1**2 + a*S1**2, [(C1, S1)])
    a
    """
    best = sympy.expand(expr)
    for C, S in pairs:
        if not best.has(C, S):
            continue
        for a, b in ((C, S), (S, C)):
            candidate = lower_degree(best, a, b)
            if count_ops(candidate).total < count_ops(best).total:
                best = candidate
    return best
