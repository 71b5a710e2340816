"""Read and write robot descriptions in the ``.par`` format of SYMORO+ and OpenSYMORO.

A ``.par`` file is a list of ``key = value`` assignments with Mathematica-style comments
``(* … *)`` (guide §5.4.1; paper §III).  A value is one expression or a ``{a, b, c}`` list that may
span lines.  The header comment ``(* Robotname = 'RX90' *)`` names the robot.

Lists have one value per frame (NF: ``ant sigma b d r gamma alpha mu theta``), per link
(NL, or NL + 1 with link 0 first when the base floats or rolls: ``XX … CZ``), per joint
(NJ: ``eta k QP QDP GAM``), or are base vectors (``W0 WP0 V0 VP0 G``: 3 values, ``Z``: 16,
row-major).  Keys are case-insensitive, so the capitalised spellings of SYMORO+ (``Ant``,
``Sigma``, ``B``, ``R``, ``Alpha``, ``Mu``, ``Theta``) are read too.  NF may be left out: it is
``NJ + B = 2·NJ − NL`` (guide eq. 1.5).  Any list left out takes the defaults of a new robot
(:meth:`symoro.robot.Robot.from_table`), so a file holding only the geometry is complete.

Every value goes through the restricted grammar of :mod:`symoro.io.expr`: a file shared in a
course cannot run code.  Any mistake stops the reading with a :class:`ParError` that names the
file, the line and the field, and says what was expected.  The reading is bounded and linear
in the size of the file: at most :data:`MAX_BYTES` bytes and :data:`MAX_FRAMES` frames (the
``max_bytes`` and ``max_frames`` keywords), both checked before anything of that size is made.

Examples
--------
>>> robot = loads_par('''
... (* Robotname = 'RP' *)
... NL = 2
... NJ = 2
... Sigma = {0, 1}
... Alpha = {0, -Pi/2}
... ''')
>>> robot
<Robot 'RP': simple, NL=2, NJ=2, NF=2>
>>> robot.frame(2).alpha, robot.frame(2).r
(-pi/2, r2)
>>> loads_par(dumps_par(robot)) == robot
True
>>> loads_par("NL = 2\\nNJ = 2\\nd = {0, L1, L2}", filename="arm.par")
Traceback (most recent call last):
...
symoro.io.par.ParError: arm.par, line 3, field 'd': expected 2 values (NF), got 3
"""

from __future__ import annotations

import bisect
import difflib
import os
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Iterable, Iterator, Sequence

import sympy

from symoro.io.expr import ExpressionError, format_expression, parse_expression
from symoro.robot import (
    BASE_FIELDS,
    BASE_MOTION_FIELDS,
    DYNAMIC_FIELDS,
    GEOMETRIC_FIELDS,
    JOINT_FIELDS,
    STRUCTURE_FIELDS,
    TRANSFORM_FIELDS,
    Robot,
    RobotError,
    check_sizes,
)

__all__ = ["ParError", "load_par", "loads_par", "save_par", "dumps_par", "read_text",
           "MAX_FRAMES", "MAX_BYTES"]

#: Default bound on NL, NJ and NF (the ``max_frames`` keyword of :func:`load_par` and
#: :func:`loads_par`): the largest robots of the guide have tens of frames, and a typo such
#: as ``NL = 1e8`` must be refused before lists of that size are made.
MAX_FRAMES = 1000
#: Default bound on the size of a file, in bytes (``max_bytes``): 10 MB holds a 1,000-frame
#: robot hundreds of times over, and the reader's time is linear in the size.
MAX_BYTES = 10_000_000

# -- the keys ------------------------------------------------------------------------------
_HEADER_KEYS = ("NL", "NJ", "NF", "Type", "is_floating", "is_mobile")
#: Per-frame lists in the order OpenSYMORO writes them (:data:`GEOMETRIC_FIELDS` reordered).
_FRAME_KEYS = ("ant", "sigma", "b", "d", "r", "gamma", "alpha", "mu", "theta")
#: Per-link lists in the order of the SYMORO+ file (guide §5.4.1): IA, FV, FS, then the wrench
#: (the order of :data:`DYNAMIC_FIELDS` with FS and FV swapped).
_LINK_KEYS = tuple({"FS": "FV", "FV": "FS"}.get(key, key) for key in DYNAMIC_FIELDS)
_JOINT_KEYS = JOINT_FIELDS
_ALL_KEYS = _HEADER_KEYS + _FRAME_KEYS + _LINK_KEYS + _JOINT_KEYS + BASE_FIELDS
#: Case-insensitive lookup: no two keys differ only by case (``M``/``mu``, ``G``/``gamma``…).
_CANONICAL = {key.lower(): key for key in _ALL_KEYS}
assert set(DYNAMIC_FIELDS) == set(_LINK_KEYS) and set(GEOMETRIC_FIELDS) == set(_FRAME_KEYS)

_IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
_ROBOTNAME = re.compile(r"robotname\s*=\s*(?:'([^'\n]*)'|\"([^\"\n]*)\")", re.IGNORECASE)
_BOOLEANS = {"0": False, "1": True, "false": False, "true": True}
# Linear-time scanning of large files: the delimiters of comments, the characters that end
# or split a list item, and runs of blanks are found by regular expressions, not char by char.
_OPEN_RUN = re.compile(r"(?:\(\*)+")
_CLOSE_RUN = re.compile(r"(?:\*\))+")
_BLANK_ASCII = {code: " " for code in range(128) if chr(code) != "\n"}
_LIST_MARK = re.compile(r"[()]+|[,{}=]")
_BLANKS = {" \t\r": re.compile(r"[ \t\r]*"), "": re.compile(r"\s*")}


class ParError(ValueError):
    """A ``.par`` file that cannot be read: ``file, line N, field 'key': what was expected``.

    Attributes
    ----------
    file : str
        The file name as given (``"<string>"`` for text).
    line : int or None
        1-based line number of the offending value (or key).
    field : str or None
        The key concerned, in its canonical spelling (``ant``, ``XX``, ``NL``…).
    reason : str
        The message without its location.

    Examples
    --------
    >>> from symoro.io.par import ParError, loads_par
    >>> try:
    ...     loads_par("NL = 2\\nNJ = 2\\nSigma = {0, 3}", filename="arm.par")
    ... except ParError as error:
    ...     print(error.file, error.line, error.field)
    ...     print(error.reason)
    arm.par 3 sigma
    sigma of frame 2 is 3: expected 0 (revolute), 1 (prismatic) or 2 (fixed frame)
    """

    def __init__(self, reason: str, *, file: str = "<string>", line: int | None = None,
                 field: str | None = None) -> None:
        self.reason = reason
        self.file = file
        self.line = line
        self.field = field
        where = file
        if line is not None:
            where += f", line {line}"
        if field is not None:
            where += f", field '{field}'"
        super().__init__(f"{where}: {reason}")

    def __reduce__(self) -> tuple[Any, ...]:  # keep the keyword-only attributes in pickles
        return (_rebuild_error, (self.reason, self.file, self.line, self.field))


def _rebuild_error(reason: str, file: str, line: int | None, field: str | None) -> ParError:
    return ParError(reason, file=file, line=line, field=field)


# -- lexical layer: comments, assignments, list items ----------------------------------------
@dataclass(frozen=True)
class _Item:
    """One value as written, with the line it starts on."""

    text: str
    line: int


@dataclass(frozen=True)
class _Entry:
    """One ``key = value`` assignment."""

    key: str           # as written by the scanner, in its canonical spelling by the reader
    line: int          # line of the key
    items: tuple[_Item, ...]
    is_list: bool


class _Source:
    """The text of a file and the means to turn offsets into line numbers."""

    def __init__(self, text: str, filename: str, max_items: int = MAX_FRAMES + 1) -> None:
        self.text = text
        self.filename = filename
        #: The longest list the scanner reads (one value per link of NL + 1 at most, or 16
        #: for Z): a longer one is refused as it is found, before its items pile up.
        self.max_items = max(max_items, 16)
        # offsets whose line is known, and their lines: lines are counted from the nearest
        # known offset before, so that the scanner's forward queries cost linear time in all
        self._offsets = [0]
        self._lines = [1]

    def line(self, offset: int) -> int:
        """The 1-based line of ``offset``."""
        k = bisect.bisect_right(self._offsets, offset) - 1
        line = self._lines[k] + self.text.count("\n", self._offsets[k], offset)
        self._offsets.insert(k + 1, offset)
        self._lines.insert(k + 1, line)
        return line

    def error(self, reason: str, offset: int | None = None, field: str | None = None,
              line: int | None = None) -> ParError:
        if line is None and offset is not None:
            line = self.line(offset)
        return ParError(reason, file=self.filename, line=line, field=field)


def _strip_comments(source: _Source) -> tuple[str, list[tuple[int, str]]]:
    """Blank out ``(* … *)`` comments (they nest, as in Mathematica), keeping line breaks.

    Returns the cleaned text, offsets unchanged, and the comments as ``(offset, body)``.
    The delimiters are found by a regular expression, so that the time is linear and small
    even for a file of megabytes of comment.
    """
    text = source.text
    pieces: list[str] = []
    comments: list[tuple[int, str]] = []
    depth = 0
    start = kept = 0
    for i, opens, count in _comment_marks(text):
        if opens:
            if depth == 0:
                start = i
                pieces.append(text[kept:i])
            depth += count
            continue
        if depth < count:  # the close after the outermost one has no open
            at = i + 2 * depth
            raise source.error("'*)' closes a comment that was never opened", at,
                               _key_of_line(text, at))
        depth -= count
        if depth == 0:
            end = i + 2 * count
            comments.append((start, text[start + 2:end - 2]))
            pieces.append(_blank(text[start:end]))
            kept = end
    if depth:
        raise source.error("unterminated comment: '(*' is never closed by '*)'", start,
                           _key_of_line(text, start))
    pieces.append(text[kept:])
    return "".join(pieces), comments


def _comment_marks(text: str) -> Iterator[tuple[int, bool, int]]:
    """The runs of ``(*`` and of ``*)``, left to right: ``(offset, opens, how many)``.

    ``str.find`` does the searching (``(*)`` opens, as a left-to-right reading sees it):
    megabytes of text without a comment cost milliseconds.
    """
    pos = 0
    next_open, next_close = text.find("(*"), text.find("*)")
    while next_open >= 0 or next_close >= 0:
        opens = next_close < 0 or 0 <= next_open < next_close
        i = next_open if opens else next_close
        run = (_OPEN_RUN if opens else _CLOSE_RUN).match(text, i)
        assert run is not None
        pos = run.end()
        yield i, opens, (pos - i) // 2
        if next_open < pos:
            next_open = text.find("(*", pos)
        if next_close < pos:
            next_close = text.find("*)", pos)


def _blank(text: str) -> str:
    """Spaces in place of every character of ``text`` but its line breaks."""
    if text.isascii():  # str.translate's fast path
        return text.translate(_BLANK_ASCII)
    return "\n".join(" " * len(line) for line in text.split("\n"))


def _key_of_line(text: str, offset: int) -> str | None:
    """The key assigned on the line holding ``offset``, if the line starts ``key =``."""
    line_start = text.rfind("\n", 0, offset) + 1
    match = re.match(r"\s*([A-Za-z_][A-Za-z0-9_]*)\s*=", text[line_start:offset])
    if not match:
        return None
    return _CANONICAL.get(match.group(1).lower(), match.group(1))


def _skip(clean: str, pos: int, blanks: str = " \t\r") -> int:
    """The first offset from ``pos`` that is not one of ``blanks`` (any space if empty)."""
    match = _BLANKS[blanks].match(clean, pos)
    return match.end() if match else pos


def _scan(source: _Source, clean: str) -> Iterator[_Entry]:
    """Split the comment-free text into assignments (keys as written), one at a time: the
    reader stops at the first unknown or repeated key, so a file of millions of assignments
    is refused without scanning it all."""
    pos = _skip(clean, 0, "")
    while pos < len(clean):
        match = _IDENT.match(clean, pos)
        if not match:
            snippet = clean[pos:].split("\n", 1)[0].strip()
            raise source.error(f"expected 'key = value', got {snippet!r}", pos)
        spelled, key_pos = match.group(), pos
        key = _CANONICAL.get(spelled.lower(), spelled)
        pos = _skip(clean, match.end())
        if pos >= len(clean) or clean[pos] != "=":
            raise source.error("expected '=' after the key", key_pos, key)
        items, is_list, pos = _scan_value(source, clean, _skip(clean, pos + 1), key_pos, key)
        yield _Entry(spelled, source.line(key_pos), items, is_list)
        pos = _skip(clean, pos, "")


def _scan_value(source: _Source, clean: str, pos: int, key_pos: int, key: str
                ) -> tuple[tuple[_Item, ...], bool, int]:
    """The value starting at ``pos``: ``(items, is_list, offset after it)``."""
    if clean.startswith("\n", pos):
        # the value may only continue on the next line as a list
        look = _skip(clean, pos, "")
        if clean.startswith("{", look):
            pos = look
    if clean.startswith("{", pos):
        items, end = _scan_list(source, clean, pos, key)
        return items, True, end
    end = clean.find("\n", pos)
    end = len(clean) if end < 0 else end
    text = clean[pos:end].strip()
    if not text:
        raise source.error("missing value after '='", key_pos, key)
    return (_Item(text, source.line(key_pos)),), False, end


def _scan_list(source: _Source, clean: str, start: int, key: str
               ) -> tuple[tuple[_Item, ...], int]:
    """Read ``{a, b, …}`` from ``start`` (the brace); commas inside parentheses don't split."""
    items: list[_Item] = []
    pos = item_start = start + 1
    depth = 0
    while (mark := _LIST_MARK.search(clean, pos)) is not None:
        pos = mark.start()
        char = clean[pos]
        if char in "()":  # a run of parentheses: only the depth after it matters
            depth += mark.group().count("(") - mark.group().count(")")
            pos = mark.end() - 1
        elif char == "," and depth <= 0:
            items.append(_list_item(source, clean, item_start, pos, len(items), key))
            item_start = pos + 1
            if len(items) >= source.max_items:
                raise source.error(f"more than {source.max_items} values in a list: over "
                                   f"the limit of frames (raise it with load_par(..., "
                                   f"max_frames=N))", start, key)
        elif char == "}":
            if items or clean[item_start:pos].strip():
                items.append(_list_item(source, clean, item_start, pos, len(items), key))
            return tuple(items), _after_list(source, clean, pos + 1, key)
        elif char == "{":
            raise source.error("'{' inside a list: lists do not nest", pos, key)
        elif char == "=" and _starts_assignment(clean, start, pos):
            break  # the list ran into the next assignment
        pos += 1
    raise source.error(
        f"unterminated list: the '{{' on line {source.line(start)} is never closed by '}}'",
        start, key)


def _list_item(source: _Source, clean: str, start: int, end: int, count: int, key: str
               ) -> _Item:
    """The item ``clean[start:end]``, the ``count + 1``-th of its list; empty is an error."""
    raw = clean[start:end]
    text = raw.strip()
    offset = start + (len(raw) - len(raw.lstrip()))
    if not text:
        raise source.error(f"empty value (position {count + 1} of the list)",
                           min(offset, end), key)
    return _Item(text, source.line(offset))


def _after_list(source: _Source, clean: str, pos: int, key: str) -> int:
    """The end of the line of a closing brace at ``pos - 1``, which must hold nothing else."""
    end = clean.find("\n", pos)
    end = len(clean) if end < 0 else end
    rest = clean[pos:end].strip()
    if rest:
        raise source.error(f"unexpected text {rest!r} after the closing '}}'", pos, key)
    return end


def _starts_assignment(clean: str, start: int, pos: int) -> bool:
    """True if the ``=`` at ``pos`` follows a lone key on a line after the list's ``{``
    (any other ``=`` is left to the expression parser, which rejects it)."""
    line_start = clean.rfind("\n", 0, pos) + 1
    return line_start > start and _IDENT.fullmatch(clean[line_start:pos].strip()) is not None


# -- semantic layer -------------------------------------------------------------------------
class _Reader:
    """Turns the scanned assignments into the arguments of :meth:`Robot.from_table`."""

    def __init__(self, source: _Source, entries: Iterable[_Entry],
                 comments: list[tuple[int, str]], max_frames: int = MAX_FRAMES) -> None:
        self.source = source
        self.max_frames = max_frames
        self.file = source.filename
        self.comments = comments
        self.first_link = 1  # link 0 is the base when it floats or rolls (set by robot())
        self.entries: dict[str, _Entry] = {}
        for spelled, line, items, is_list in (
                (e.key, e.line, e.items, e.is_list) for e in entries):
            key = _CANONICAL.get(spelled.lower())
            if key is None:
                close = difflib.get_close_matches(spelled.lower(), list(_CANONICAL), n=1)
                hint = f" (did you mean '{_CANONICAL[close[0]]}'?)" if close else ""
                raise ParError(f"unknown key '{spelled}'{hint}", file=self.file, line=line,
                               field=spelled)
            if key in self.entries:
                first = self.entries[key].line
                raise ParError(f"duplicate key '{spelled}' (already given on line {first})",
                               file=self.file, line=line, field=key)
            self.entries[key] = _Entry(key, line, items, is_list)

    # errors ------------------------------------------------------------------------------
    def error(self, reason: str, key: str, line: int | None = None) -> ParError:
        if line is None and key in self.entries:
            line = self.entries[key].line
        return ParError(reason, file=self.file, line=line, field=key)

    # values ------------------------------------------------------------------------------
    def expression(self, key: str, item: _Item, label: str = "") -> sympy.Expr:
        try:
            return parse_expression(item.text)
        except ExpressionError as exc:
            where = f" ({label})" if label else ""
            position = getattr(exc, "position", None)
            at = f" at character {position + 1}" if isinstance(position, int) else ""
            reason = getattr(exc, "reason", None) or str(exc)
            raise self.error(f"not a valid expression{where}: {item.text!r}{at}: {reason}",
                             key, item.line) from None

    def integer(self, key: str, item: _Item, label: str = "") -> int:
        value = self.expression(key, item, label)
        if not (isinstance(value, sympy.Integer) or getattr(value, "is_Integer", False)):
            where = f" ({label})" if label else ""
            raise self.error(f"expected an integer{where}, got {item.text!r}", key, item.line)
        return int(value)

    def scalar(self, key: str) -> _Item | None:
        entry = self.entries.get(key)
        if entry is None:
            return None
        if entry.is_list:
            raise self.error("expected a single value, got a list {…}", key)
        return entry.items[0]

    def header_int(self, key: str, required: bool) -> int | None:
        item = self.scalar(key)
        if item is None:
            if required:
                raise ParError(f"missing {key}: the number of "
                               f"{'links' if key == 'NL' else 'joints'} must be given",
                               file=self.file, line=None, field=key)
            return None
        return self.integer(key, item)

    def boolean(self, key: str) -> bool:
        item = self.scalar(key)
        if item is None:
            return False
        value = _BOOLEANS.get(item.text.strip().lower())
        if value is None:
            raise self.error(f"expected 0, 1, True or False, got {item.text!r}", key)
        return value

    def items(self, key: str, size: int, what: str) -> tuple[_Item, ...] | None:
        entry = self.entries.get(key)
        if entry is None:
            return None
        if not entry.is_list:
            raise self.error(f"expected a list {{…}} of {size} values ({what}), "
                             f"got a single value", key)
        if len(entry.items) != size:
            raise self.error(f"expected {size} values ({what}), got {len(entry.items)}", key)
        return entry.items

    def column(self, key: str, size: int, what: str, label: Callable[[int], str]
               ) -> list[sympy.Expr] | None:
        items = self.items(key, size, what)
        if items is None:
            return None
        return [self.expression(key, item, label(i)) for i, item in enumerate(items)]

    def int_column(self, key: str, size: int, what: str, label: Callable[[int], str]
                   ) -> list[int] | None:
        items = self.items(key, size, what)
        if items is None:
            return None
        return [self.integer(key, item, label(i)) for i, item in enumerate(items)]

    def item_line(self, key: str, index: int | None) -> int | None:
        """The line of item ``index`` (0-based) of ``key``, else of the key; None if absent."""
        entry = self.entries.get(key)
        if entry is None:
            return None
        if index is not None and entry.is_list and 0 <= index < len(entry.items):
            return entry.items[index].line
        return entry.line

    def locate(self, exc: RobotError) -> ParError:
        """A :class:`RobotError` of the validation, pointed at the line of its field."""
        if exc.field is None:
            return ParError(str(exc), file=self.file)
        key = _CANONICAL.get(exc.field.lower(), exc.field)
        position = None
        if exc.index is not None:
            # link lists start at link 0 on a moving base; the others count from 1
            position = exc.index - (self.first_link if key in _LINK_KEYS else 1)
        return ParError(str(exc), file=self.file, line=self.item_line(key, position),
                        field=key)

    # the robot ---------------------------------------------------------------------------
    def sizes(self) -> tuple[int, int, int]:
        """NL, NJ and NF (NF = 2·NJ − NL when left out), checked before the lists are read."""
        nl = self.header_int("NL", required=True)
        nj = self.header_int("NJ", required=True)
        assert nl is not None and nj is not None
        nf = self.header_int("NF", required=False)
        for key, value in (("NL", nl), ("NJ", nj), ("NF", nf)):
            # before anything of that size is made: NL = 1e8 would exhaust the memory
            if value is not None and value > self.max_frames:
                shown = value if value < 10**9 else self.entries[key].items[0].text
                raise self.error(f"{key} = {shown} is over the limit of {self.max_frames} "
                                 f"frames (raise it with load_par(..., max_frames=N))", key)
        if nf is None:
            nf = 2 * nj - nl
        check_sizes(nl, nj, nf)
        if nf > self.max_frames:  # NF = 2·NJ − NL, computed: point at NJ
            raise self.error(f"NF = 2*NJ - NL = {nf} is over the limit of {self.max_frames} "
                             f"frames (raise it with load_par(..., max_frames=N))", "NF",
                             self.entries["NJ"].line)
        return nl, nj, nf

    def robot(self, name: str) -> Robot:
        nl, nj, nf = self.sizes()
        is_floating = self.boolean("is_floating")
        is_mobile = self.boolean("is_mobile")
        self.first_link = 0 if is_floating or is_mobile else 1
        structure_item = self.scalar("Type")
        structure = None if structure_item is None else self.integer("Type", structure_item)

        def frame(i: int) -> str:
            return f"frame {i + 1}"

        ant, sigma, mu = (self.int_column(key, nf, "NF", frame) for key in STRUCTURE_FIELDS)
        gamma, b, alpha, d, theta, r = (self.column(key, nf, "NF", frame)
                                        for key in TRANSFORM_FIELDS)
        if sigma is None:  # SYMORO's new robot: revolute joints, fixed loop frames
            sigma = [0] * nj + [2] * (nf - nj)
        n_links = nl + 1 - self.first_link
        what = "NL + 1: links 0..NL" if self.first_link == 0 else "NL"
        dynamics = self.columns(_LINK_KEYS, n_links, what,
                                lambda i: f"link {i + self.first_link}")
        joints = self.joint_columns(nj)
        base = self.base_columns()
        return Robot.from_table(
            name, ant=ant, sigma=sigma, mu=mu, gamma=gamma, b=b, alpha=alpha, d=d,
            theta=theta, r=r, nl=nl, nj=nj, structure=structure, dynamics=dynamics or None,
            joints=joints or None, is_floating=is_floating, is_mobile=is_mobile, **base)

    def joint_columns(self, nj: int) -> dict[str, Sequence[object]]:
        """The joint columns the file gives (``eta`` holds integers)."""
        joints: dict[str, Sequence[object]] = dict(
            self.columns([k for k in _JOINT_KEYS if k != "eta"], nj, "NJ",
                         lambda i: f"joint {i + 1}"))
        eta = self.int_column("eta", nj, "NJ", lambda i: f"joint {i + 1}")
        if eta is not None:
            joints["eta"] = eta
        return joints

    def base_columns(self) -> dict[str, list[sympy.Expr]]:
        """Z (row-major 4×4), w0, v0, G… that the file gives."""
        return {key: values for key in BASE_FIELDS
                if (values := self.column(key, 16 if key == "Z" else 3,
                                          "row-major 4x4" if key == "Z" else "x, y, z",
                                          lambda i: f"component {i + 1}")) is not None}

    def columns(self, keys: Sequence[str], size: int, what: str,
                label: Callable[[int], str]) -> dict[str, list[sympy.Expr]]:
        """The lists of expressions among ``keys`` that the file gives."""
        found = {key: self.column(key, size, what, label) for key in keys}
        return {key: values for key, values in found.items() if values is not None}

    # the robot name ----------------------------------------------------------------------
    def robot_name(self, fallback: str) -> str:
        for offset, body in self.comments:
            match = _ROBOTNAME.search(body)
            if match:
                name = (match.group(1) if match.group(1) is not None else match.group(2))
                name = name.strip()
                if not name:
                    raise ParError("the robot name in the header comment is empty",
                                   file=self.file, line=self.source.line(offset),
                                   field="Robotname")
                return name
        return fallback


def _read(source: _Source, fallback_name: str, max_frames: int) -> Robot:
    clean, comments = _strip_comments(source)
    reader = _Reader(source, _scan(source, clean), comments, max_frames)
    if not reader.entries:
        raise ParError("the file is empty: a robot needs at least 'NL = …' and 'NJ = …'",
                       file=source.filename)
    try:
        return reader.robot(reader.robot_name(fallback_name))
    except RobotError as exc:
        # the robot's validation names the field and the frame, link or joint: point at it
        raise reader.locate(exc) from None


def _check_limits(size: int, max_bytes: int, max_frames: int, filename: str) -> None:
    """Refuse a file over ``max_bytes`` before it is scanned, and bad limits themselves."""
    if not (isinstance(max_frames, int) and max_frames >= 1):
        raise ValueError(f"max_frames must be a positive integer, got {max_frames!r}")
    if not (isinstance(max_bytes, int) and max_bytes >= 1):
        raise ValueError(f"max_bytes must be a positive integer, got {max_bytes!r}")
    if size > max_bytes:
        raise ParError(f"the file is {size} bytes, over the limit of {max_bytes} "
                       f"(raise it with load_par(..., max_bytes=N))", file=filename)


# -- public functions -----------------------------------------------------------------------
def loads_par(text: str, filename: str | os.PathLike[str] = "<string>", *,
              max_frames: int = MAX_FRAMES, max_bytes: int = MAX_BYTES) -> Robot:
    """Read a robot from the text of a ``.par`` file.

    Parameters
    ----------
    text : str
        The content of the file.
    filename : str
        Used in error messages; its stem names the robot when the file has no
        ``(* Robotname = '…' *)`` comment (``"robot"`` for ``"<string>"``).
    max_frames : int
        The largest NL, NJ and NF accepted (default :data:`MAX_FRAMES`), checked before
        anything of that size is made.
    max_bytes : int
        The largest text accepted, in bytes of UTF-8 (default :data:`MAX_BYTES`), checked
        before the text is scanned.

    Raises
    ------
    ParError
        On any mistake, naming the file, the line and the field.
    ValueError
        ``max_frames`` or ``max_bytes`` is not a positive integer.

    Examples
    --------
    >>> loads_par("NL = 1\\nNJ = 1\\nSigma = {1}").frame(1).q
    r1
    >>> loads_par("NL = 1e8\\nNJ = 1e8")
    Traceback (most recent call last):
    ...
    symoro.io.par.ParError: <string>, line 1, field 'NL': NL = 100000000 is over the limit \
of 1000 frames (raise it with load_par(..., max_frames=N))
    """
    filename = os.fspath(filename)
    # a character is 1 to 4 bytes: encode only when the length alone does not decide
    size = len(text) if len(text) > max_bytes or 4 * len(text) <= max_bytes else len(
        text.encode("utf-8", "surrogatepass"))
    _check_limits(size, max_bytes, max_frames, filename)
    stem = Path(filename).stem if not filename.startswith("<") else "robot"
    return _read(_Source(text, filename, max_frames + 1), stem or "robot", max_frames)


def load_par(path: str | os.PathLike[str], *, max_frames: int = MAX_FRAMES,
             max_bytes: int = MAX_BYTES) -> Robot:
    """Read a robot from a ``.par`` file (UTF-8, or Latin-1 for old SYMORO+ files).

    The size of the file is checked before it is read, NL, NJ and NF before the lists
    (``max_bytes`` and ``max_frames``, as in :func:`loads_par`).

    Examples
    --------
    >>> from symoro import robots
    >>> load_par(robots.path("sr400")).loops
    ((9, 10),)
    """
    filename = os.fspath(path)
    _check_limits(Path(path).stat().st_size, max_bytes, max_frames, filename)
    return loads_par(read_text(path), filename=filename, max_frames=max_frames,
                     max_bytes=max_bytes)


def read_text(source: str | os.PathLike[str] | bytes) -> str:
    """The text of a ``.par`` file (a path) or of its bytes: UTF-8 (a BOM is dropped), else
    Latin-1, the encoding of the files of SYMORO+ on Windows.

    Examples
    --------
    >>> read_text("Robotname = 'Bras à 2 axes'".encode("latin-1"))
    "Robotname = 'Bras à 2 axes'"
    >>> read_text("NL = 2".encode("utf-8-sig"))
    'NL = 2'
    """
    data = source if isinstance(source, bytes) else Path(source).read_bytes()
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError:  # every byte string is Latin-1
        return data.decode("latin-1")


def _format_list(values: Sequence[object]) -> str:
    return "{" + ",".join(
        str(v) if isinstance(v, int) else format_expression(v) for v in values) + "}"


def dumps_par(robot: Robot) -> str:
    """The ``.par`` text of a robot, in the OpenSYMORO layout (paper §III).

    Reading the text back gives an equal robot: ``loads_par(dumps_par(r)) == r``.

    Examples
    --------
    >>> from symoro.robot import Robot
    >>> print(dumps_par(Robot.serial(2, name="RR")))  # doctest: +ELLIPSIS
    (* Robotname = 'RR' *)
    NL = 2
    NJ = 2
    NF = 2
    Type = 0
    is_floating = 0
    is_mobile = 0
    <BLANKLINE>
    (* Geometric parameters *)
    ant = {0,1}
    sigma = {0,0}
    ...
    G = {0,0,G3}
    <BLANKLINE>
    (* End of definition *)
    <BLANKLINE>
    """
    if "'" in robot.name or "*)" in robot.name or "\n" in robot.name:
        raise ValueError(f"the robot name {robot.name!r} cannot be written in a .par header "
                         f"(no quote, '*)' or line break)")
    lines = [
        f"(* Robotname = '{robot.name}' *)",
        f"NL = {robot.nl}",
        f"NJ = {robot.nj}",
        f"NF = {robot.nf}",
        f"Type = {int(robot.structure)}",
        f"is_floating = {int(robot.is_floating)}",
        f"is_mobile = {int(robot.is_mobile)}",
        "",
        "(* Geometric parameters *)",
    ]
    for key in _FRAME_KEYS:
        lines.append(f"{key} = {_format_list([getattr(f, key) for f in robot.frames])}")
    lines += ["", "(* Dynamic parameters and external forces *)"]
    for key in _LINK_KEYS:
        lines.append(f"{key} = {_format_list([getattr(link, key) for link in robot.links])}")
    lines += ["", "(* Joint parameters *)"]
    for key in _JOINT_KEYS:
        lines.append(f"{key} = {_format_list([getattr(jt, key) for jt in robot.joints])}")
    lines += ["", "(* Speed and acceleration of the base *)"]
    for key in BASE_MOTION_FIELDS:
        lines.append(f"{key} = {_format_list(getattr(robot, key))}")
    lines += ["", "(* Matrix Z *)", f"Z = {_format_list(robot.Z)}",
              "", "(* Acceleration of gravity *)", f"G = {_format_list(robot.G)}",
              "", "(* End of definition *)", ""]
    return "\n".join(lines)


def save_par(robot: Robot, path: str | os.PathLike[str]) -> None:
    """Write a robot to a ``.par`` file (UTF-8) that :func:`load_par` reads back unchanged.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from symoro import robots
    >>> robot = robots.load("stanford")
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     target = pathlib.Path(tmp) / "copy.par"
    ...     save_par(robot, target)
    ...     load_par(target) == robot
    True
    """
    Path(path).write_text(dumps_par(robot), encoding="utf-8")
