"""A work budget for symbolic model generation: stop early, with a clear error.

Expanding a product of sums, or a power of a sum, can take more time and memory than the
machine has (a general 5R's ``det(J Jᵀ)``, a parameter ``(1 + sqrt(2))**(10**6)``).  The
size of an expansion is known before it is made: :func:`expanded_terms` bounds the number
of terms ``sympy.expand`` would build (a sum adds its terms, a product multiplies them, a
power ``s**n`` of a sum of ``k`` terms has ``C(n + k - 1, k - 1)`` monomials).  A
:class:`Budget` refuses an expansion over its term limit, and a generation that runs past
its time limit (checked between the steps, never inside one), with a :class:`BudgetError`
that says what to do instead: give numeric values to some parameters
(``robot.subs(values)``), ask for a smaller model, or use a numeric method.

The defaults are the module settings :data:`MAX_TERMS` and :data:`MAX_SECONDS`, read when a
:class:`Budget` is made: change them for a session (``symoro.core.budget.MAX_TERMS = 10**6``),
or pass ``budget=Budget(max_terms=..., max_seconds=...)`` to a model function that takes one.

Examples
--------
>>> import sympy
>>> a, b = sympy.symbols("a b")
>>> expanded_terms((a + b) ** 3 * (a + 1))
8
>>> Budget(max_terms=3).expand((a + b) ** 3, "an example")
Traceback (most recent call last):
...
symoro.core.budget.BudgetError: an example: expanding it would build more than 3 terms, ...
"""

from __future__ import annotations

import math
import time
from typing import Callable

import sympy

__all__ = ["BudgetError", "Budget", "expanded_terms", "MAX_TERMS", "MAX_SECONDS"]

#: Default limit on the terms of one expansion (the bound of :func:`expanded_terms`).  The
#: sample robots' models stay far below it (tens of terms); a general 6R's determinant block
#: is about 11,000 (seconds of work), a general 5R's ``det(Jᵀ J)`` about 8·10^7.
MAX_TERMS = 50_000

#: Default limit, in seconds, on one model generation (checked between its steps).
MAX_SECONDS = 120.0

_ADVICE = ("give numeric values to some parameters (robot.subs(values)), ask for a smaller "
           "model (fewer joints, rows or columns), or use a numeric method "
           "(e.g. method=\"numeric\", or model.numeric(values) with numpy); "
           "or raise the limit (budget=Budget(...), symoro.core.budget.MAX_TERMS / MAX_SECONDS)")


class BudgetError(RuntimeError):
    """A symbolic generation would exceed its work budget (terms or time).

    Examples
    --------
    >>> import symoro as sm
    >>> sm.jacobian_determinant(sm.robots.load("rx90"), budget=sm.Budget(max_terms=2))
    Traceback (most recent call last):
    ...
    symoro.core.budget.BudgetError: RX90: an element of the Jacobian: expanding it would build
    more than 2 terms, over the term budget of 2: give numeric values to some parameters ...
    """


def _saturating_binomial(n: int, k: int, cap: int) -> int:
    """``C(n, k)``, or any number above ``cap`` as soon as it is known to exceed it."""
    k = min(k, n - k)
    value = 1
    for i in range(1, k + 1):
        value = value * (n - k + i) // i
        if value > cap:
            return cap + 1
    return value


def expanded_terms(expr: sympy.Basic, cap: int = 10**12) -> int:
    """An upper bound on the number of terms of the largest sum ``sympy.expand(expr)``
    builds (the result or one inside a function or a denominator), saturated above ``cap``.

    Computed on the expression's tree, each shared sub-expression once: linear in its size.
    Cancellations are not foreseen, so it may over-estimate, never under-estimate.
    """
    memo: dict[sympy.Basic, tuple[int, int]] = {}

    def size(e: sympy.Basic) -> tuple[int, int]:
        """(terms of e expanded, largest expansion inside e), both saturated."""
        if e.is_Atom:
            return 1, 1
        found = memo.get(e)
        if found is not None:
            return found
        parts = [size(a) for a in e.args]
        inner = max(w for _, w in parts)
        if e.is_Add:
            terms = min(sum(t for t, _ in parts), cap + 1)
        elif e.is_Mul:
            terms = 1
            for t, _ in parts:
                terms = min(terms * t, cap + 1)
        elif e.is_Pow and e.args[1].is_Rational:
            # s**(p/q) expands as s**(p mod q / q) times the multinomial s**(p // q)
            exponent = e.args[1]
            k, n = parts[0][0], abs(int(exponent.p)) // int(exponent.q)
            terms = 1 if k == 1 or n == 0 else _saturating_binomial(n + k - 1, k - 1, cap)
            if exponent < 0:  # the expanded denominator is one term of the sum
                inner, terms = max(inner, terms), 1
        else:  # a function, or a power of another exponent: its arguments expand apart
            terms = 1
        found = (terms, max(inner, terms))
        memo[e] = found
        return found

    return min(size(expr)[1], cap + 1)


class Budget:
    """The work allowed to one model generation: terms per expansion and seconds in all.

    Parameters
    ----------
    max_terms : int, optional
        Most terms one expansion may build (default :data:`MAX_TERMS`).
    max_seconds : float, optional
        Most seconds from the budget's creation to a :meth:`check_time` (default
        :data:`MAX_SECONDS`); ``math.inf`` for none.
    clock : callable, optional
        The time source (default ``time.monotonic``): tests may pass their own.

    Examples
    --------
    >>> import sympy
    >>> import symoro as sm
    >>> sm.Budget()                         # the defaults MAX_TERMS and MAX_SECONDS
    Budget(max_terms=50000, max_seconds=120.0)
    >>> x, y = sympy.symbols("x y")
    >>> sm.Budget(max_terms=4).expand((x + y) ** 3, "a cube")     # four terms: within the limit
    x**3 + 3*x**2*y + 3*x*y**2 + y**3
    """

    def __init__(self, max_terms: int | None = None, max_seconds: float | None = None, *,
                 clock: Callable[[], float] = time.monotonic) -> None:
        self.max_terms = int(MAX_TERMS if max_terms is None else max_terms)
        self.max_seconds = float(MAX_SECONDS if max_seconds is None else max_seconds)
        if self.max_terms < 1 or not self.max_seconds > 0:
            raise ValueError("budget: max_terms must be >= 1 and max_seconds > 0, got "
                             f"{self.max_terms} and {self.max_seconds}")
        self._clock = clock
        self._start = clock()

    def __repr__(self) -> str:
        return f"Budget(max_terms={self.max_terms}, max_seconds={self.max_seconds})"

    @classmethod
    def unlimited(cls) -> "Budget":
        """A budget that never refuses (for a user who knows the work is finite)."""
        return cls(max_terms=2**62, max_seconds=math.inf)

    def elapsed(self) -> float:
        """Seconds since the budget was made."""
        return self._clock() - self._start

    def check_time(self, what: str) -> None:
        """Raise :class:`BudgetError` when the time limit is spent (a safe point)."""
        if self.elapsed() > self.max_seconds:
            raise BudgetError(f"{what}: stopped after {self.elapsed():.1f} s, over the time "
                              f"budget of {self.max_seconds:g} s: {_ADVICE}")

    def check_terms(self, expr: sympy.Basic, what: str) -> None:
        """Raise :class:`BudgetError` when expanding ``expr`` may exceed the term limit."""
        try:
            terms = expanded_terms(expr, self.max_terms)
        except RecursionError:  # sympy.expand, recursive too, would fail on it as well
            raise BudgetError(f"{what}: the expression is too deeply nested to expand: "
                              f"{_ADVICE}") from None
        self.check_count(terms, what)

    def check_count(self, terms: int, what: str) -> None:
        """Raise :class:`BudgetError` when a known count of terms exceeds the limit."""
        if terms > self.max_terms:
            size = (f"more than {self.max_terms}" if terms == self.max_terms + 1
                    else f"up to {terms}")
            raise BudgetError(f"{what}: expanding it would build {size} terms, over the term "
                              f"budget of {self.max_terms}: {_ADVICE}")

    def expand(self, expr: sympy.Expr, what: str) -> sympy.Expr:
        """``sympy.expand(expr)`` once :meth:`check_terms` and :meth:`check_time` pass."""
        self.check_time(what)
        self.check_terms(expr, what)
        return sympy.expand(expr)
