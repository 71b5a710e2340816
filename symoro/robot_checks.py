"""The checks of a robot description: what is wrong with a table, said as data.

:mod:`symoro.robot` builds the description and calls these checks while it validates a new
:class:`~symoro.robot.Robot`.  Each check returns the first :class:`Problem` it finds, or None;
the description raises it as a :class:`~symoro.robot.RobotError`, whose ``field`` and
``index`` are the problem's.  This module sits below the description and imports nothing of
it: it reads numbers, SymPy expressions and the attributes of a frame.

The rules come from the guide: the sizes NL, NJ, NF of a closed structure (guide §1.5,
eq. 1.5), the antecedents a(j) of a tree (guide §1.4), the ``Type`` of a ``.par`` file
(guide §5.4.1), the joint variable of a frame (guide §1.3–1.5) and the transform Z of the
base, a rigid transform.

Examples
--------
>>> from symoro.robot_checks import size_problem
>>> size_problem(2, 2, 2) is None
True
>>> size_problem(0, 1, 1)
Problem(message='expected at least one link, got NL = 0', field='NL', index=None)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Collection, Mapping, Protocol, Sequence

import sympy

__all__ = [
    "Problem",
    "size_problem",
    "structure_problem",
    "antecedent_problem",
    "symbol_name_problem",
    "text_problem",
    "symbol_names_problem",
    "state_clash_problem",
    "numbering_problem",
    "frame_problem",
    "length_problem",
    "overrides_problem",
    "not_real",
    "transform_problem",
]

#: A place of the description: ``(field, index, value)``, as ``symoro.robot`` lists them.
Place = tuple[str, int, sympy.Basic]

#: Tolerance of the rigid-transform check of a numeric Z (values typed with 15 digits).
_Z_TOLERANCE = 1e-9


@dataclass(frozen=True)
class Problem:
    """What is wrong with a description: the message and the place it names.

    Attributes
    ----------
    message : str
        The message of the :class:`~symoro.robot.RobotError` raised for it.
    field : str or None
        The field at fault (``NL``, ``ant``, ``theta``, ``Z``…), None when no single field is.
    index : int or None
        The frame, link or joint (or the component of a base vector, from 1) at fault.

    Examples
    --------
    >>> from symoro.robot_checks import Problem
    >>> Problem("a(2) = 5 is not a frame", "ant", 2).field
    'ant'
    """

    message: str
    field: str | None = None
    index: int | None = None


class _Row(Protocol):
    """What :func:`numbering_problem` reads of a frame, a link or a joint: its number."""

    @property
    def j(self) -> int: ...


class _FrameRow(Protocol):
    """What :func:`frame_problem` reads of a :class:`~symoro.robot.Frame`."""

    @property
    def j(self) -> int: ...
    @property
    def ant(self) -> int: ...
    @property
    def sigma(self) -> int: ...
    @property
    def mu(self) -> int: ...
    @property
    def theta(self) -> sympy.Expr: ...
    @property
    def r(self) -> sympy.Expr: ...
    @property
    def q(self) -> sympy.Symbol | None: ...


def size_problem(nl: int, nj: int, nf: int) -> Problem | None:
    """NL >= 1, NJ >= NL and NF = NJ + B for B = NJ - NL loops (guide eq. 1.5).

    Examples
    --------
    >>> from symoro.robot_checks import size_problem
    >>> size_problem(2, 3, 3).message
    'expected NF = 2*NJ - NL = 4 for 1 loop(s), got 3'
    """
    if nl < 1:
        return Problem(f"expected at least one link, got NL = {nl}", "NL")
    if nj < nl:
        return Problem(f"expected NJ >= NL = {nl} (each link has a joint), got {nj}", "NJ")
    loops = nj - nl
    if loops and nf != nj + loops:
        return Problem(f"expected NF = 2*NJ - NL = {nj + loops} for {loops} loop(s), "
                       f"got {nf}", "NF")
    if nf < nj:
        return Problem(f"expected NF >= NJ = {nj}, got {nf}", "NF")
    return None


def structure_problem(structure: int, nl: int, nj: int, ant: Sequence[int]) -> Problem | None:
    """``Type`` (0 simple, 1 tree, 2 closed loop, guide §5.4.1) agrees with the table.

    ``structure`` is already one of 0, 1 and 2.

    Examples
    --------
    >>> from symoro.robot_checks import structure_problem
    >>> structure_problem(2, 2, 2, [0, 1]).message
    'Type = 2 (closed loop) needs NJ > NL, got NJ = NL = 2'
    """
    loops = nj - nl
    if loops and structure != 2:
        return Problem(f"Type = {int(structure)} but NJ = {nj} > NL = {nl} means {loops} "
                       f"closed loop(s): expected Type = 2", "Type")
    if not loops and structure == 2:
        return Problem(f"Type = 2 (closed loop) needs NJ > NL, got NJ = NL = {nl}", "Type")
    if structure == 0:
        for j, a in enumerate(ant, start=1):
            if a != j - 1:
                return Problem(f"Type = 0 (simple chain) needs a(j) = j - 1, but "
                               f"a({j}) = {a}: expected Type = 1 (tree)", "Type")
    return None


def antecedent_problem(ant: Sequence[int]) -> Problem | None:
    """a(j) names a frame, the antecedents lead back to the base and a(j) < j (guide §1.4).

    Linear in NF: each frame is walked once, and a walk stops at the first frame already
    known to lead back to the base (a chain of 1,000 frames is checked in milliseconds).

    Examples
    --------
    >>> from symoro.robot_checks import antecedent_problem
    >>> antecedent_problem([0, 3, 2]).message
    'the antecedents form a cycle 2 -> 3 -> 2: every frame must lead back to the base 0'
    """
    nf = len(ant)
    for j, a in enumerate(ant, start=1):
        if not 0 <= a <= nf:
            return Problem(f"a({j}) = {a} is not a frame: expected 0 (the base) to {nf}",
                           "ant", j)
    cycle = _antecedent_cycle(ant)
    if cycle:
        return Problem("the antecedents form a cycle " + " -> ".join(map(str, cycle))
                       + ": every frame must lead back to the base 0", "ant", cycle[0])
    for j, a in enumerate(ant, start=1):
        if a >= j:
            return Problem(f"a({j}) = {a}: expected a({j}) < {j} (number the frames from "
                           f"the base outwards)", "ant", j)
    return None


def _antecedent_cycle(ant: Sequence[int]) -> list[int]:
    """The first cycle of the antecedents, closed (``[2, 3, 2]``), or ``[]``."""
    nf = len(ant)
    reaches_base = [False] * (nf + 1)
    reaches_base[0] = True
    for j in range(1, nf + 1):
        path: dict[int, int] = {}  # frame -> its place on the walk, to name a cycle
        k = j
        while not reaches_base[k] and k not in path:
            path[k] = len(path)
            k = ant[k - 1]
        if not reaches_base[k]:
            walk = list(path)
            return [*walk[path[k]:], k]
        for frame in path:
            reaches_base[frame] = True
    return []


def symbol_name_problem(name: str) -> str | None:
    """What is wrong with ``name`` as a symbol name, or None if it is a valid one.

    A symbol name is an ASCII identifier (letters, digits, ``_``, not starting with a
    digit) not starting with ``__`` (symoro's own placeholders): the names the ``.par``
    grammar reads.  Keywords (``lambda``, ``if``) are valid names: the ``.par`` grammar
    reads them and every printer renames them (:mod:`symoro.codegen.names`).

    >>> symbol_name_problem("th1") is None, symbol_name_problem("a b")
    (True, "'a b' is not an identifier (ASCII letters, digits and _)")

    Examples
    --------
    >>> from symoro.robot import symbol_name_problem
    >>> symbol_name_problem("th1") is None
    True
    >>> symbol_name_problem("a b")
    "'a b' is not an identifier (ASCII letters, digits and _)"
    """
    if not (name.isascii() and name.isidentifier()):
        return f"{name!r} is not an identifier (ASCII letters, digits and _)"
    if name.startswith("__"):
        return f"{name!r} starts with __ (reserved for symoro's placeholders)"
    return None


def text_problem(text: str, field: str) -> Problem | None:
    """A robot's name reaches listings and generated code: no NUL or control character.

    Examples
    --------
    >>> from symoro.robot_checks import text_problem
    >>> text_problem("arm\\n", "name").message
    "the name contains control character(s) '\\\\n'"
    """
    bad = sorted({ch for ch in text if ord(ch) < 32 or 127 <= ord(ch) < 160})
    if bad:
        return Problem(f"the {field} contains control character(s) "
                       f"{', '.join(repr(ch) for ch in bad)}", field)
    return None


def symbol_names_problem(places: Sequence[Place]) -> Problem | None:
    """Every symbol of every place has a valid name (:func:`symbol_name_problem`).

    Examples
    --------
    >>> import sympy
    >>> from symoro.robot_checks import symbol_names_problem
    >>> symbol_names_problem([("d", 2, sympy.Symbol("__L"))]).message
    "d (2): the symbol name '__L' starts with __ (reserved for symoro's placeholders)"
    """
    for key, index, value in places:
        for symbol in sorted(value.free_symbols, key=str):
            problem = symbol_name_problem(str(symbol))
            if problem is not None:
                return Problem(f"{key} ({index}): the symbol name {problem}", key, index)
    return None


def state_clash_problem(places: Sequence[Place],
                        parameters: Sequence[tuple[str, int, set[sympy.Symbol]]],
                        state_fields: Collection[str]) -> Problem | None:
    """No symbol is both a joint's state (a field of ``state_fields``: ``QP``, ``QDP``,
    ``GAM``) and a parameter: a model would compute the one and read the other.

    ``parameters`` are the ``(field, index, symbols)`` of :func:`symoro.robot.parameter_places`.

    Examples
    --------
    >>> import sympy
    >>> from symoro.robot_checks import state_clash_problem
    >>> L = sympy.Symbol("L")
    >>> state_clash_problem([("QP", 1, L)], [("d", 2, {L})], ("QP",)).message[:35]
    'd (2): L is also the QP of joint 1:'
    """
    computed = {symbol: (key, index) for key, index, value in places
                if key in state_fields for symbol in value.free_symbols}
    for key, index, symbols in parameters:
        for symbol in sorted(symbols & computed.keys(), key=str):
            where, j = computed[symbol]
            return Problem(f"{key} ({index}): {symbol} is also the {where} of joint {j}: "
                           f"a symbol is either a joint's state or a parameter (rename one)",
                           key, index)
    return None


def numbering_problem(kind: str, rows: Sequence[_Row], start: int,
                      last: int) -> Problem | None:
    """The rows of one table (frames, links or joints) are numbered ``start..last``, in order.

    Examples
    --------
    >>> from symoro.robot import Robot
    >>> from symoro.robot_checks import numbering_problem
    >>> numbering_problem("joint", Robot.serial(2).joints, 1, 3)
    Problem(message='expected 3 joints (1..3), got 2', field=None, index=None)
    """
    if len(rows) != last + 1 - start:
        return Problem(f"expected {last + 1 - start} {kind}s ({start}..{last}), "
                       f"got {len(rows)}")
    for k, row in enumerate(rows, start=start):
        if row.j != k:
            return Problem(f"{kind} {k} is numbered {row.j}", index=k)
    return None


def frame_problem(frame: _FrameRow, nl: int, nj: int) -> Problem | None:
    """One row of the geometric table: its antecedent, σ and μ, and its joint variable.

    A loop frame (j > NL) hangs on a link, a closing frame (j > NJ) is fixed, and the θj
    (revolute) or rj (prismatic) of a joint is its variable plus a constant (guide §1.3–1.5).

    Examples
    --------
    >>> from symoro.robot import Robot
    >>> from symoro.robot_checks import frame_problem
    >>> frame_problem(Robot.serial(2).frame(2), 2, 2) is None
    True
    """
    k = frame.j
    if k > nl and frame.ant > nl:
        return Problem(f"ant of frame {k}: a loop frame must hang on a link "
                       f"(<= NL = {nl}), got {frame.ant}", "ant", k)
    if frame.sigma not in (0, 1, 2):
        return Problem(f"sigma of frame {k} is {frame.sigma}: expected 0 (revolute), "
                       f"1 (prismatic) or 2 (fixed frame)", "sigma", k)
    if frame.mu not in (0, 1):
        return Problem(f"mu of frame {k} is {frame.mu}: expected 1 (active) or "
                       f"0 (passive)", "mu", k)
    if k > nj and frame.sigma != 2:
        return Problem(f"sigma of frame {k}: the frames closing a loop are fixed "
                       f"(sigma = 2), got {frame.sigma}", "sigma", k)
    if k <= nj and frame.sigma != 2:
        return _joint_variable_problem(frame)
    return None


def _joint_variable_problem(frame: _FrameRow) -> Problem | None:
    """θj (revolute) or rj (prismatic) is one symbol, the joint variable, plus a constant."""
    k = frame.j
    value = frame.theta if frame.sigma == 0 else frame.r
    name = "theta" if frame.sigma == 0 else "r"
    q = frame.q
    if q is None:
        return Problem(f"{name} of frame {k}: the joint variable must be a symbol "
                       f"(plus a constant offset), got {value}", name, k)
    if sympy.diff(value, q) != 1:
        return Problem(f"{name} of frame {k}: expected {q} plus a constant, got {value}",
                       name, k)
    return None


def length_problem(key: str, values: Sequence[object], size: int,
                   what: str) -> Problem | None:
    """A column of a table has one value per frame, link or joint (``what``).

    Examples
    --------
    >>> from symoro.robot_checks import length_problem
    >>> length_problem("d", [0, 0], 3, "frame").message
    'd: expected 3 values (one per frame), got 2'
    """
    if len(values) != size:
        return Problem(f"{key}: expected {size} values (one per {what}), got {len(values)}",
                       key)
    return None


def overrides_problem(columns: Mapping[str, Sequence[object]] | None, keys: Sequence[str],
                      size: int, what: str) -> Problem | None:
    """Known keys and one value per link (or joint): a longer list is not cut short.

    Examples
    --------
    >>> from symoro.robot_checks import overrides_problem
    >>> overrides_problem({"m": [1]}, ("M",), 1, "link").message
    "unknown link field 'm': expected one of M"
    """
    for key, values in (columns or {}).items():
        if key not in keys:
            return Problem(f"unknown {what} field {key!r}: expected one of "
                           f"{', '.join(keys)}", key)
        problem = length_problem(key, values, size, what)
        if problem is not None:
            return problem
    return None


def not_real(value: sympy.Basic) -> bool:
    """True if a numeric part of ``value`` is not real: ``sqrt(-1)``, ``(-8)^(1/3)``,
    ``(-1)^(1/7)*L``.  Symbolic parts are left alone (``sqrt(L1 - 10)`` is allowed): the
    symbols are real and their values unknown.

    Examples
    --------
    >>> import sympy
    >>> from symoro.robot_checks import not_real
    >>> L = sympy.Symbol("L", real=True)
    >>> not_real(sympy.sqrt(-1) * L), not_real(sympy.sqrt(L - 10))
    (True, False)
    """
    stack = [value]
    while stack:
        node = stack.pop()
        if node.is_Atom:
            if node.is_real is False:  # I; symbols are real, numbers real but I
                return True
            continue
        if node.free_symbols:
            stack.extend(node.args)
            continue
        real = node.is_real
        if real is None and node.is_number:
            # SymPy cannot decide (e.g. nested radicals): a numeric value can
            real = node.evalf(15, chop=True).is_real
        if real is False:
            return True
    return False


def transform_problem(z: Sequence[sympy.Expr]) -> Problem | None:
    """Z = [R p; 0 0 0 1] (16 values, row-major) with R a rotation (orthonormal, det +1)
    when R is numeric.

    Examples
    --------
    >>> import sympy
    >>> from symoro.robot_checks import transform_problem
    >>> transform_problem([sympy.Integer(v) for v in sympy.eye(4)]) is None
    True
    """
    for index in range(12, 16):
        expected = 1 if index == 15 else 0
        value = z[index]
        # 0.0 and 1.0 (floats from a numeric transform) are as good as the integers
        if not (value.is_number and value.is_real
                and abs(float(value) - expected) <= _Z_TOLERANCE):
            return Problem(f"Z[{index + 1}] is {z[index]}: the last row of the 4x4 "
                           f"transform Z must be 0 0 0 1", "Z", index + 1)
    rotation = sympy.Matrix(3, 3, [z[4 * i + k] for i in range(3) for k in range(3)])
    if rotation.free_symbols:
        return None  # a symbolic rotation is the user's to keep orthonormal
    values = rotation.evalf(15)
    error = values * values.T - sympy.eye(3)
    if max(abs(e) for e in error) > _Z_TOLERANCE or values.det() <= 0:
        return Problem(f"Z: the rotation part {list(rotation)} is not a rotation "
                       f"(expected R R^T = I and det R = +1): Z must be a rigid transform",
                       "Z")
    return None
