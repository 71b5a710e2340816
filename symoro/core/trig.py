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

from typing import Mapping

import sympy

from symoro.robot import indexed_name

__all__ = ["TrigNamer", "reduce_pythagorean"]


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
            return prefix + angle.name
        return prefix + "A"


def reduce_pythagorean(expr: sympy.Expr, pairs: Mapping[sympy.Symbol, sympy.Symbol]) -> sympy.Expr:
    """Replace ``C**2`` by ``1 - S**2`` where that shortens ``expr``, for each ``C: S`` pair.

    A targeted rule (never a global ``simplify``): the expression is expanded as a polynomial
    in the pair and the substitution kept only when it lowers the operation count.

    >>> C1, S1, a = sympy.symbols("C1 S1 a")
    >>> reduce_pythagorean(a*C1**2 + a*S1**2, {C1: S1})
    a
    """
    from symoro.core.ops import count_ops

    best = expr
    for c, s in pairs.items():
        candidate = sympy.expand(best.subs(c**2, 1 - s**2))
        candidate = sympy.factor_terms(candidate)
        if count_ops(candidate).total < count_ops(best).total:
            best = candidate
    return best
