"""Numbers for the symbols of a description: one rule, one error.

A robot's parameters are SymPy expressions (``D3``, ``pi/2``, ``RL4 + 0.1``); numeric code
needs floats.  :func:`number` substitutes the values the user gave and says which symbol is
missing, and where, when one is not given.

Examples
--------
>>> import sympy
>>> d = sympy.Symbol("D3", real=True)
>>> number(d / 2, {"D3": 0.45}, "d, frame 3")
0.225
>>> number(d, {}, "d, frame 3")
Traceback (most recent call last):
...
symoro.runtime.values.MissingValueError: d, frame 3: no numeric value for D3 (pass values=...)
"""

from __future__ import annotations

from typing import Any, Mapping

import sympy

__all__ = ["MissingValueError", "number", "names_to_values"]


class MissingValueError(KeyError):
    """A numeric value needed by a model or a description was not given.

    A :class:`KeyError` (a value is missing from a mapping) whose text is the plain message.
    """

    def __str__(self) -> str:
        return str(self.args[0]) if self.args else ""


def names_to_values(values: Mapping[Any, Any] | None) -> dict[str, Any]:
    """The same mapping keyed by names: ``{th1: 0.1}`` and ``{"th1": 0.1}`` alike.

    >>> names_to_values({sympy.Symbol("th1"): 0.1, "D3": 2})
    {'th1': 0.1, 'D3': 2}
    """
    return {(k if isinstance(k, str) else k.name): v for k, v in (values or {}).items()}


def number(expr: object, values: Mapping[str, float], where: str) -> float:
    """``expr`` as a float, its symbols replaced by ``values`` (name -> number).

    ``None`` counts as zero (an empty cell of a table).  Raises :class:`MissingValueError`
    naming ``where`` and every symbol without a value.

    Examples
    --------
    >>> import sympy
    >>> number(2 * sympy.Symbol("L"), {"L": 1.5}, "an example")
    3.0
    >>> number(sympy.Symbol("L"), {}, "d, frame 2")
    Traceback (most recent call last):
    ...
    symoro.runtime.values.MissingValueError: d, frame 2: no numeric value for L ...
    """
    if expr is None:
        return 0.0
    if not isinstance(expr, sympy.Basic):
        return float(expr)  # type: ignore[arg-type]
    value = expr.xreplace({s: sympy.Float(float(values[s.name]))
                           for s in expr.free_symbols if s.name in values})
    missing = sorted(s.name for s in value.free_symbols)
    if missing:
        raise MissingValueError(f"{where}: no numeric value for {', '.join(missing)} "
                                "(pass values={...}, e.g. symoro.robots.values(name))")
    return float(value)
