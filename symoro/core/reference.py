"""Numbers drawn to make a symbolic choice: the one reference point of the package.

Some choices of a model are made by evaluating it at a reproducible point, where the symbolic
test would be too costly: the IGM branch whose equation holds, the pivot of the loop
constraints, the dependent columns of the base parameters, the non-zero entries of a mobile
robot's Jacobian.  Each uses a :class:`ReferencePoint`: a seeded generator whose draws go to
the symbols in the order of their names (never of a set, so that no choice depends on
``PYTHONHASHSEED``).  A generic point gives the generic answer; the seeds and ranges of each
caller are kept so that every choice stays what it was.

Examples
--------
>>> import sympy
>>> point = ReferencePoint(seed=7, low=0.4, high=1.2)
>>> values = point.values(sympy.symbols("L2 D3"))
>>> [name.name for name in values], all(0.4 <= v <= 1.2 for v in values.values())
(['D3', 'L2'], True)
>>> values == ReferencePoint(seed=7, low=0.4, high=1.2).values(sympy.symbols("D3 L2"))
True
"""

from __future__ import annotations

from typing import Iterable

import numpy as np
import sympy

__all__ = ["ReferencePoint"]


class ReferencePoint:
    """A reproducible configuration: parameters in ``[low, high]``, angles in ``(-π, π)``.

    Parameters
    ----------
    seed : int
        Of the generator (``numpy.random.default_rng``).
    low, high : float
        The range of the parameters (lengths, masses…): away from zero, so that a generic
        point does not cancel a term that is not identically zero.

    Examples
    --------
    >>> point = ReferencePoint(seed=5, low=0.3, high=1.0)
    >>> -3.15 < point.angle() < 3.15, 0.3 <= point.length() <= 1.0
    (True, True)
    """

    def __init__(self, seed: int, low: float, high: float) -> None:
        self._rng = np.random.default_rng(seed)
        self.low, self.high = low, high

    def values(self, symbols: Iterable[sympy.Symbol], *, signed: bool = False,
               ) -> dict[sympy.Symbol, float]:
        """A value in ``[low, high]`` for each symbol, drawn in the order of the names.

        ``signed``: each value also gets a random sign (drawn after all the magnitudes).

        Examples
        --------
        >>> import sympy
        >>> point = ReferencePoint(seed=0, low=0.5, high=1.5)
        >>> sorted(abs(v) >= 0.5 for v in point.values(sympy.symbols("a b"), signed=True).values())
        [True, True]
        """
        ordered = sorted(set(symbols), key=lambda s: s.name)
        draws = self._rng.uniform(self.low, self.high, len(ordered))
        if signed:
            draws = draws * self._rng.choice([-1.0, 1.0], len(ordered))
        return {s: float(v) for s, v in zip(ordered, draws, strict=True)}

    def length(self) -> float:
        """One value in ``[low, high]`` (a prismatic joint's variable).

        >>> 0.3 <= ReferencePoint(seed=1, low=0.3, high=1.2).length() <= 1.2
        True
        """
        return float(self._rng.uniform(self.low, self.high))

    def angle(self) -> float:
        """One angle in ``(-π, π)`` (a revolute joint's variable).

        >>> abs(ReferencePoint(seed=1, low=0.3, high=1.2).angle()) < 3.1416
        True
        """
        return float(self._rng.uniform(-np.pi, np.pi))

    def angles(self, variables: Iterable[sympy.Symbol]) -> dict[sympy.Symbol, float]:
        """An angle for each variable, in the order given (the joints' order).

        >>> import sympy
        >>> list(ReferencePoint(seed=1, low=0, high=1).angles(sympy.symbols("th2 th1")))
        [th2, th1]
        """
        return {q: self.angle() for q in variables}
