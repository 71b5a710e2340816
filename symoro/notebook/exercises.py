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
- a SymPy expression or matrix: same shape and the same value at random points, the
  answer's symbols matched to the expected's by name (``Symbol("L1")`` is
  ``Symbol("L1", real=True)``), so a formula counts by what it means, not how it is written;
- a :class:`~symoro.robot.Robot`: the same motion — the tool (the last frame) at the same
  place with its z axis on the same line, as a function of the joint variables, up to each
  variable's sign and offset (:func:`~symoro.notebook.same_robot.same_motion`), so every
  valid MDH table of the robot is right;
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
from symoro.notebook.same_robot import robot_mismatch, same_motion
from symoro.robot import Robot

__all__ = ["check", "check_form", "grade", "verdict", "is_right", "RIGHT", "NOT_YET", "WELL_FORMED"]

RIGHT = "✔ right"
NOT_YET = "✘ not yet"
WELL_FORMED = "✔ well-formed"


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
        return all(_same_formula(x, y) for x, y in zip(answer, expected, strict=True))
    if not isinstance(answer, (sympy.Basic, int, float)) or isinstance(answer, bool):
        return False
    return _same_formula(answer, expected)


def _by_name(answer: Any, expected: sympy.Basic) -> sympy.Basic:
    """The answer with its symbols replaced by the expected's symbols of the same name: a
    student's ``Symbol("L1")`` means the notebook's ``Symbol("L1", real=True)``."""
    answer = as_basic(answer)
    names = {s.name: s for s in expected.free_symbols if isinstance(s, sympy.Symbol)}
    return answer.xreplace({s: names[s.name] for s in answer.free_symbols
                            if isinstance(s, sympy.Symbol) and s.name in names})


def _same_formula(answer: Any, expected: sympy.Basic, points: int = 6) -> bool:
    """Equal by value at random points (names matched), not by how it is written: the
    points are in [0.2, 1.8] (positive, so that lengths declared positive make sense), the
    same for every run."""
    expected = as_basic(expected)
    difference = _by_name(answer, expected) - expected
    if difference == 0:
        return True
    symbols = sorted(difference.free_symbols, key=str)
    rng = np.random.default_rng(20261222)
    for _ in range(points):
        point = {s: sympy.Float(rng.uniform(0.2, 1.8), 30) for s in symbols}
        error = complex(difference.xreplace(point).evalf(30))
        scale = max(1.0, abs(complex(expected.xreplace(point).evalf(30))))
        if not abs(error) <= 1e-9 * scale:
            return False
    return True


def _foreign_symbols(answer: Any, expected: Any) -> list[str]:
    """Names the student's formula uses that the expected one does not (``x`` for ``th1``)."""
    if not isinstance(answer, (sympy.Basic, sympy.MatrixBase)):
        return []
    mine = {s.name for s in answer.free_symbols if isinstance(s, sympy.Symbol)}
    return sorted(mine - {s.name for s in expected.free_symbols if isinstance(s, sympy.Symbol)})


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
    if isinstance(expected, Robot):
        return same_motion(answer, expected)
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


def _what_is_wrong(answer: Any, expected: Any) -> str | None:
    """What is wrong with an answer before its value: its kind, its shape, its joints (a
    robot) or its symbols (a formula); None for a blank or an answer of the right form."""
    if answer is None or answer is Ellipsis:
        return None
    if isinstance(expected, Robot):
        return robot_mismatch(answer, expected)
    why = _mismatch(answer, expected)
    if why is None and isinstance(expected, (sympy.Basic, sympy.MatrixBase)):
        foreign = _foreign_symbols(answer, expected)
        if foreign:
            return f"your formula uses {', '.join(foreign)}: write it with the notebook's names"
    return why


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


def verdict(answer: Any, expected: Any, *, hint: str = "", tol: float = 1e-9) -> tuple[bool, str]:
    """Whether ``answer`` is right, and what :func:`check` prints about it; never raises.

    The one judgement behind the visible self-check (:func:`check`) and the graded test
    (:func:`grade`), so that the two never disagree.

    Returns
    -------
    right, message
        ``(True, "✔ right")``, or ``(False, "✘ not yet: <what kind was expected, or the
        hint>")``.

    >>> verdict([1, 2], [1.0, 2.0])
    (True, '✔ right')
    >>> verdict(None, 2, hint="look at the torques")
    (False, '✘ not yet: look at the torques')
    """
    if is_right(answer, expected, tol=tol):
        return True, RIGHT
    try:
        why = _what_is_wrong(answer, expected)
    except Exception:  # an answer whose shape cannot even be read: the hint
        why = None
    message = why or hint
    return False, f"{NOT_YET}: {message}" if message else NOT_YET


def grade(answer: Any, expected: Any, *, hint: str = "", tol: float = 1e-9) -> None:
    """The graded test of an exercise: nothing if the answer is right, else AssertionError.

    nbgrader's autograder gives a test cell its points when the cell raises nothing; the
    notebooks call this in the cell's hidden-test region, right after the visible
    :func:`check` of the same answer (the same :func:`verdict`).

    Raises
    ------
    AssertionError
        With the message :func:`check` prints.

    >>> grade(2, 2)
    >>> grade(None, 2, hint="look at the torques")
    Traceback (most recent call last):
    ...
    AssertionError: ✘ not yet: look at the torques
    """
    right, message = verdict(answer, expected, hint=hint, tol=tol)
    if not right:
        raise AssertionError(message)


def check_form(answer: Any, form: Any, *, hint: str) -> None:
    """Print whether an answer has the form of the right one; for answers that the visible
    self-check cannot judge without giving them away.

    ``form`` has the kind, shape and (for a robot) joint types of the right answer, not its
    values: the graded test, in nbgrader's hidden region, compares the answer itself.  Prints
    ``✔ well-formed`` (not "right") or ``✘ not yet: <what kind was expected, or the hint>``;
    never raises.

    >>> check_form([1.0, 2.0, 0.5], [0.0, 0.0, 0.0], hint="three numbers")
    ✔ well-formed: it is graded when you hand it in
    >>> check_form(None, [0.0, 0.0, 0.0], hint="three numbers")
    ✘ not yet: three numbers
    """
    try:
        why = _what_is_wrong(answer, form)
    except Exception:
        why = "this answer cannot be read"
    if answer is None or answer is Ellipsis or why:
        print(f"{NOT_YET}: {why or hint}")
        return
    print(f"{WELL_FORMED}: it is graded when you hand it in")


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
        A sentence printed after ``✔ right`` (the reason, once the student has found it); it
        is in the notebook's text, so it must not give the answer away.
    """
    right, message = verdict(answer, expected, hint=hint, tol=tol)
    print(f"{message}: {explain}" if right and explain else message)
