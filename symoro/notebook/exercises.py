"""Self-checks for the exercises of the tutorial notebooks.

:func:`check` compares a student's answer with the expected one and prints a verdict —
``✔ right`` or ``✘ not yet: <hint>`` — instead of raising: a blank answer (``...`` or
``None``), an answer of the wrong type or shape, or one that cannot even be compared is
"not yet", never a traceback.  The verdict never shows the expected value (the hint is the
teacher's text), so a student notebook can be run to the end with every answer blank.
:func:`is_right` is the comparison alone.

What "equal" means depends on the expected value:

- a number (int, float, NumPy scalar, a SymPy number): the answer is a real number within
  ``tol`` of it, relative to ``max(1, |expected|)``; ``True``/``False`` are not numbers here;
- an array (NumPy array, list or tuple of numbers): same shape, every element within ``tol``;
- a SymPy expression or matrix: same shape and ``simplify(answer - expected) == 0``;
- a string: the same text, ignoring case and surrounding spaces;
- a set or frozenset: the same elements (strings compared as above);
- a dict: the same keys, each value compared by these rules;
- a bool, or anything else: ``==``.

>>> check(2, 2, hint="look at the torques")
✔ right
>>> check(..., 2, hint="look at the torques")
✘ not yet: look at the torques
>>> check([0.0, 0.1], [0.0, 0.1, 0.0], hint="three coordinates")
✘ not yet: expected 3 numbers, got a list of 2
>>> check("2", 2, hint="look at the torques")
✘ not yet: expected a number, got a string

An answer of the wrong kind or shape is told so first (``expected a 3×1 matrix, got a list of
5``); the hint is for an answer of the right kind that is not right yet.  Neither shows a
value of the expected answer, only its kind and shape.
>>> is_right({"ZZ1", "ia1"}, {"IA1", "ZZ1"})
True
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import sympy

from symoro.core.equations import as_basic

__all__ = ["check", "is_right", "RIGHT", "NOT_YET"]

RIGHT = "✔ right"
NOT_YET = "✘ not yet"


def _is_number(x: Any) -> bool:
    if isinstance(x, (bool, np.bool_)):
        return False
    if isinstance(x, sympy.Basic):
        return bool(x.is_number) and bool(x.is_real)
    return isinstance(x, (int, float, np.integer, np.floating))


def _close(a: Any, e: Any, tol: float) -> bool:
    a, e = float(a), float(e)
    return math.isfinite(a) and abs(a - e) <= tol * max(1.0, abs(e))


def _is_numeric_sequence(x: Any) -> bool:
    if isinstance(x, np.ndarray):
        return x.dtype.kind in "iuf"
    if isinstance(x, (list, tuple)):
        return all(_is_numeric_sequence(v) or _is_number(v) for v in x)
    return False


def _same_array(answer: Any, expected: Any, tol: float) -> bool:
    if not (_is_numeric_sequence(answer) or _is_number(answer)):
        return False
    a = np.asarray(answer, dtype=float)
    e = np.asarray(expected, dtype=float)
    if a.shape != e.shape:
        return False
    return bool(np.all(np.isfinite(a)) and np.all(np.abs(a - e) <= tol * np.maximum(1.0,
                                                                                 np.abs(e))))


def _same_sympy(answer: Any, expected: Any) -> bool:
    # answers are objects the student built, never text: as_basic refuses a string
    if isinstance(expected, sympy.MatrixBase):
        if not isinstance(answer, sympy.MatrixBase) or answer.shape != expected.shape:
            return False
        return all(sympy.simplify(x - y) == 0 for x, y in zip(answer, expected, strict=True))
    if not isinstance(answer, (sympy.Basic, int, float)) or isinstance(answer, bool):
        return False
    return bool(sympy.simplify(as_basic(answer) - expected) == 0)


def _same_text(answer: Any, expected: str) -> bool:
    return isinstance(answer, str) and answer.strip().casefold() == expected.strip().casefold()


def _normal(item: Any) -> Any:
    return item.strip().casefold() if isinstance(item, str) else item


def _compare(answer: Any, expected: Any, tol: float) -> bool:
    # complexity: one line per kind of expected answer, in the order they must be tried
    if answer is None or answer is Ellipsis:
        return False
    if isinstance(expected, (bool, np.bool_)):
        return isinstance(answer, (bool, np.bool_)) and bool(answer) == bool(expected)
    if _is_number(expected):
        return _is_number(answer) and _close(answer, expected, tol)
    if isinstance(expected, (sympy.Basic, sympy.MatrixBase)):
        return _same_sympy(answer, expected)
    if isinstance(expected, str):
        return _same_text(answer, expected)
    if isinstance(expected, (set, frozenset)):
        return (isinstance(answer, (set, frozenset, list, tuple))
                and {_normal(x) for x in answer} == {_normal(x) for x in expected})
    if isinstance(expected, Mapping):
        return (isinstance(answer, Mapping) and set(answer) == set(expected)
                and all(_compare(answer[k], expected[k], tol) for k in expected))
    if isinstance(expected, np.ndarray) or _is_numeric_sequence(expected):
        return _same_array(answer, expected, tol)
    if isinstance(expected, Sequence):
        return (isinstance(answer, Sequence) and not isinstance(answer, str)
                and len(answer) == len(expected)
                and all(_compare(a, e, tol) for a, e in zip(answer, expected, strict=True)))
    return bool(answer == expected)


def _kind(x: Any) -> str:
    """What ``x`` is, in a few words (``a list of 5``, ``a NumPy array of shape (6, 1)``)."""
    if isinstance(x, str):
        return "a string"
    if isinstance(x, (bool, np.bool_)):
        return f"{bool(x)} (a bool)"
    if isinstance(x, sympy.MatrixBase):
        return f"a {x.rows}×{x.cols} SymPy matrix"
    if isinstance(x, np.ndarray):
        return f"a NumPy array of shape {x.shape}"
    if isinstance(x, (list, tuple, set, frozenset)):
        return f"a {type(x).__name__} of {len(x)}"
    if isinstance(x, Mapping):
        return f"a dict of {len(x)} entries"
    if _is_number(x):
        return "a number"
    if isinstance(x, sympy.Basic):
        return "a SymPy expression"
    return f"a {type(x).__name__}"


def _numbers(count: int) -> str:
    return "1 number" if count == 1 else f"{count} numbers"


def _mismatch(answer: Any, expected: Any) -> str | None:
    """The answer's kind or shape if it cannot be the expected one's, else None (a blank
    answer is not a mismatch: the hint says what to look for)."""
    # complexity: one branch per kind of expected answer, those of _compare in its order
    if answer is None or answer is Ellipsis:
        return None
    if isinstance(expected, (bool, np.bool_)):
        ok, want = isinstance(answer, (bool, np.bool_)), "True or False"
    elif _is_number(expected):
        ok, want = _is_number(answer), "a number"
    elif isinstance(expected, sympy.MatrixBase):
        want = f"a {expected.rows}×{expected.cols} matrix"
        ok = isinstance(answer, sympy.MatrixBase) and answer.shape == expected.shape
    elif isinstance(expected, sympy.Basic):
        ok = isinstance(answer, (sympy.Basic, int, float)) and not isinstance(
            answer, (bool, sympy.MatrixBase))
        want = "a SymPy expression"
    elif isinstance(expected, str):
        ok, want = isinstance(answer, str), "a string"
    elif isinstance(expected, (set, frozenset)):
        ok, want = isinstance(answer, (set, frozenset, list, tuple)), "a set"
    elif isinstance(expected, Mapping):
        ok, want = isinstance(answer, Mapping), "a dict"
    elif isinstance(expected, np.ndarray) or _is_numeric_sequence(expected):
        shape = np.shape(expected)
        want = _numbers(shape[0]) if len(shape) == 1 else f"an array of shape {shape}"
        if isinstance(answer, (list, tuple, np.ndarray)) and np.shape(answer) == shape \
                and not _is_numeric_sequence(answer):
            return f"expected {want}, got {_kind(answer)} that are not all numbers"
        ok = (_is_numeric_sequence(answer) or _is_number(answer)) and np.shape(answer) == shape
    else:
        return None
    return None if ok else f"expected {want}, got {_kind(answer)}"


def is_right(answer: Any, expected: Any, *, tol: float = 1e-9) -> bool:
    """Whether ``answer`` equals ``expected`` by the rules of this module; never raises.

    Parameters
    ----------
    answer : object
        What the student wrote (``...`` or ``None`` when left blank).
    expected : object
        The right answer, computed by the notebook.
    tol : float
        Tolerance on numbers, relative to ``max(1, |expected|)``.

    Returns
    -------
    bool
    """
    try:
        return _compare(answer, expected, tol)
    except Exception:          # a self-check must never end in a traceback
        return False


def check(answer: Any, expected: Any, *, hint: str, tol: float = 1e-9,
          explain: str = "") -> None:
    """Print ``✔ right`` (and ``explain``) or ``✘ not yet: <hint>``; never raises.

    Parameters
    ----------
    answer : object
        The student's answer.
    expected : object
        The right answer; it is never printed.
    hint : str
        What to look at when the answer is not right yet.
    tol : float
        Tolerance on numbers (see :func:`is_right`).
    explain : str
        A sentence printed after ``✔ right`` (the reason, once the student has found it).
    """
    if is_right(answer, expected, tol=tol):
        print(f"{RIGHT}: {explain}" if explain else RIGHT)
        return
    try:
        why = _mismatch(answer, expected)
    except Exception:  # an answer whose shape cannot even be read: the hint
        why = None
    message = why or hint
    print(f"{NOT_YET}: {message}" if message else NOT_YET)
