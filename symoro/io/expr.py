"""Safe conversion between arithmetic text and SymPy expressions.

:func:`parse_expression` reads a small arithmetic language with its own tokenizer and an
operator-precedence parser that keeps its stacks in lists, not in Python recursion. It never
hands text to Python or to SymPy's string parser: every node is built directly from SymPy
classes, so text cannot reach attributes, imports or any callable outside
:data:`ALLOWED_FUNCTIONS`.

Grammar, from loosest to tightest binding::

    expression := term (("+" | "-") term)*
    term       := unary (("*" | "/") unary)*
    unary      := ("-" | "+") unary | power
    power      := atom (("^" | "**") unary)?        # right associative: 2^3^2 = 2^9
    atom       := number | name | name "(" expression ("," expression)* ")"
                | "(" expression ")"

* Numbers are decimal: ``12``, ``1.5``, ``.5``, ``1.``, ``1e-3``, ``2.5E+2``. They become exact
  SymPy numbers (``Integer`` or ``Rational``; ``0.1`` is ``1/10``), never ``Float``.
* Names match ``[A-Za-z_][A-Za-z0-9_]*`` and become ``Symbol(name, real=True)``, except ``pi``
  and ``Pi`` (``sympy.pi``). Names starting with ``__`` are reserved, and function names
  cannot be used as symbols.
* Functions are the keys of :data:`ALLOWED_FUNCTIONS`.
* Unary minus binds looser than powers: ``-x^2`` is ``-(x^2)``; ``2^-3`` is allowed.

Inputs are bounded (:data:`MAX_LENGTH` characters, :data:`MAX_DEPTH` levels of nesting,
:data:`MAX_POWER_DEPTH` levels of exponents, numbers of at most :data:`MAX_NUMBER_BITS`
bits), so that hostile text cannot exhaust the stack or memory; every failure is an
:class:`ExpressionError`. SymPy's automatic evaluation still runs on the result and can take
seconds for adversarial text near the limits: use a timeout where that matters.

:func:`format_expression` prints an expression in the same grammar, so that
``parse_expression(format_expression(e)) == e`` for expressions built from real symbols,
exact numbers, ``pi``, ``I`` and the allowed functions (see :func:`format_expression`).
"""

from __future__ import annotations

import operator
import re
from collections.abc import Callable, Mapping, Sequence
from types import MappingProxyType
from typing import NamedTuple, Union

import sympy
from sympy.printing.precedence import PRECEDENCE
from sympy.printing.str import StrPrinter

__all__ = ["ExpressionError", "parse_expression", "format_expression", "ALLOWED_FUNCTIONS"]

#: Longest accepted text, in characters.
MAX_LENGTH = 10_000
#: Deepest accepted nesting of parentheses, function calls and chained powers. SymPy itself
#: (printing, comparison, assumptions) recurses through expression trees, and a chain of 200
#: nested ``sin`` no longer prints under Python's default recursion limit.
MAX_DEPTH = 100
#: Deepest accepted nesting of exponents (``x^(y^z)`` is 2): SymPy's ``Pow`` rescans its
#: whole exponent, so towers of powers cost quadratic time.
MAX_POWER_DEPTH = 20
#: Largest accepted numerator or denominator, in bits. Beyond a few hundred digits SymPy's
#: root extraction (``sqrt`` of a rational) takes seconds.
MAX_NUMBER_BITS = 1024
_MAX_DIGITS = 330  # digits plus exponent of a literal, before the exact check: 10**330 > 2**1024

_S = sympy.S

_FUNCTIONS: dict[str, tuple[Callable[..., sympy.Expr], int]] = {}
for _name, _func, _arity in (
    ("sin", sympy.sin, 1), ("cos", sympy.cos, 1), ("tan", sympy.tan, 1),
    ("sqrt", sympy.sqrt, 1), ("abs", sympy.Abs, 1), ("sign", sympy.sign, 1),
    ("atan2", sympy.atan2, 2),
):
    _FUNCTIONS[_name] = (_func, _arity)
    if _name != "atan2":
        _FUNCTIONS[_name.capitalize()] = (_func, _arity)  # Mathematica style: Sin, Sqrt, ...
del _name, _func, _arity

#: Function names accepted by :func:`parse_expression`, mapped to their number of arguments.
ALLOWED_FUNCTIONS: Mapping[str, int] = MappingProxyType({
    name: _FUNCTIONS[name][1]
    for name in sorted(_FUNCTIONS, key=lambda n: (n.lower(), n[0].isupper()))})

_CONSTANTS: dict[str, sympy.Expr] = {"pi": sympy.pi, "Pi": sympy.pi}
_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
_SPACE = frozenset(" \t\n\r\f\v")
_DIGITS = frozenset("0123456789")
_NAME_START = frozenset("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz_")
_NAME_CHARS = _NAME_START | _DIGITS
_OPERATORS = frozenset("+-*/^(),")
_BINARY_PRECEDENCE = {"+": 1, "-": 1, "*": 2, "/": 2, "^": 4}
_UNARY_PRECEDENCE = 3
_UNDEFINED = (_S.ComplexInfinity, _S.NaN, _S.Infinity, _S.NegativeInfinity)
# Node types that the grammar writes directly (Pow covers sqrt and division).
_WRITABLE = frozenset({sympy.Add, sympy.Mul, sympy.Pow, sympy.sin, sympy.cos, sympy.tan,
                       sympy.atan2, sympy.Abs, sympy.sign})


class ExpressionError(ValueError):
    """Text that is not a valid expression, or an expression that cannot be written as text.

    Parameters
    ----------
    reason : str
        Short description of the problem.
    text : object, optional
        The input of :func:`parse_expression` (normally a ``str``); ``None`` for
        :func:`format_expression`.
    position : int, optional
        0-based index into `text` where the problem was found; ``None`` when the problem
        has no single place. The message shows it 1-based, as a column.
    action : str, optional
        ``"parse"`` or ``"format"``, used in the message.

    Attributes
    ----------
    reason, text, position, action
        As given.

    Examples
    --------
    >>> str(ExpressionError("unexpected '*'", "a+*b", 2))
    "cannot parse 'a+*b' at column 3: unexpected '*'"
    """

    def __init__(self, reason: str, text: object = None, position: int | None = None,
                 action: str = "parse") -> None:
        self.reason = reason
        self.text = text
        self.position = position
        self.action = action
        super().__init__(self._message())

    def _message(self) -> str:
        subject = "expression" if self.text is None else _shorten(self.text)
        where = "" if self.position is None else f" at column {self.position + 1}"
        return f"cannot {self.action} {subject}{where}: {self.reason}"

    def __reduce__(self) -> tuple[type, tuple[object, ...]]:
        return type(self), (self.reason, self.text, self.position, self.action)


def _shorten(value: object, limit: int = 60) -> str:
    if isinstance(value, str) and len(value) > limit:
        return repr(value[: limit - 3] + "...")
    shown = repr(value)
    return shown if len(shown) <= limit else shown[: limit - 3] + "..."


class _Token(NamedTuple):
    kind: str                      # "number", "name", "op" or "end"
    text: str                      # operators normalised: "**" is "^"
    pos: int
    value: sympy.Expr | None = None
    written: str = ""              # for messages, when it differs from text


class _Pending:
    """An entry of the operator stack: an operator waiting for operands, or an open '('."""

    __slots__ = ("kind", "op", "pos", "prec", "weight", "name", "name_pos", "start")

    def __init__(self, kind: str, op: str, pos: int, prec: int = 0, weight: int = 0,
                 name: str = "", name_pos: int = 0, start: int = 0) -> None:
        self.kind = kind          # "binary", "unary", "paren" or "call"
        self.op = op
        self.pos = pos
        self.prec = prec
        self.weight = weight      # contribution to the nesting depth
        self.name = name          # function name of a call
        self.name_pos = name_pos
        self.start = start        # value-stack height where a call's arguments begin


class _Chain:
    """Operands of consecutive + - (or * /) at one level, combined by one Add (or Mul)."""

    __slots__ = ("func", "items", "pos")

    def __init__(self, func: Callable[..., sympy.Expr], items: list[sympy.Expr],
                 pos: int) -> None:
        self.func = func
        self.items = items
        self.pos = pos


_Value = Union[sympy.Expr, _Chain]


class _Parser:
    def __init__(self, text: str) -> None:
        self.text = text
        self.i = 0
        self.peeked: _Token | None = None
        self.values: list[_Value] = []
        self.ops: list[_Pending] = []
        self.depth = 0
        self.powers = 0  # pending '^' operators: the current exponent depth

    def error(self, reason: str, pos: int | None) -> ExpressionError:
        return ExpressionError(reason, self.text, pos)

    # -- tokens ---------------------------------------------------------------------------

    def peek(self) -> _Token:
        if self.peeked is None:
            self.peeked = self.scan()
        return self.peeked

    def next(self) -> _Token:
        token = self.peek()
        self.peeked = None
        return token

    def scan(self) -> _Token:
        text, n, i = self.text, len(self.text), self.i
        while i < n and text[i] in _SPACE:
            i += 1
        if i == n:
            self.i = n
            return _Token("end", "", n)
        ch = text[i]
        if ch in _DIGITS or (ch == "." and i + 1 < n and text[i + 1] in _DIGITS):
            return self.number(i)
        if ch in _NAME_START:
            j = i + 1
            while j < n and text[j] in _NAME_CHARS:
                j += 1
            self.i = j
            return _Token("name", text[i:j], i)
        if text.startswith("**", i):
            self.i = i + 2
            return _Token("op", "^", i, written="**")
        if ch in _OPERATORS:
            self.i = i + 1
            return _Token("op", ch, i)
        raise self.error(f"unexpected character {ch!r}", i)

    def number(self, start: int) -> _Token:
        text = self.text
        j = _skip_digits(text, start)
        digits, fraction = text[start:j], ""
        if text.startswith(".", j):
            k = _skip_digits(text, j + 1)
            fraction, j = text[j + 1:k], k
        exponent, j = _exponent(text, j)
        self.i = j
        return _Token("number", text[start:j], start,
                      self.decimal(digits, fraction, exponent, start))

    def decimal(self, digits: str, fraction: str, exponent: int | None, start: int
                ) -> sympy.Expr:
        """The exact value of ``digits.fraction × 10^exponent`` (None: a huge exponent)."""
        significant = (digits + fraction).lstrip("0")
        if not significant:
            return _S.Zero
        stripped = significant.rstrip("0")
        if exponent is None:
            raise self.error("number out of range", start)
        exp10 = exponent - len(fraction) + len(significant) - len(stripped)
        if len(stripped) + max(exp10, 0) > _MAX_DIGITS or -exp10 > _MAX_DIGITS:
            raise self.error("number out of range", start)
        mantissa = int(stripped)
        value = (sympy.Integer(mantissa * 10**exp10) if exp10 >= 0
                 else sympy.Rational(mantissa, 10**-exp10))
        if _bits(value) > MAX_NUMBER_BITS:
            raise self.error("number out of range", start)
        return value

    # -- building SymPy objects -------------------------------------------------------------

    def call(self, func: Callable[..., sympy.Expr], args: Sequence[sympy.Expr],
             pos: int) -> sympy.Expr:
        try:
            result = func(*args)
        except RecursionError:
            raise self.error("expression too deeply nested for SymPy", pos) from None
        except (ArithmeticError, ValueError, TypeError, NotImplementedError,
                AttributeError) as exc:
            raise self.error(f"SymPy could not evaluate it ({type(exc).__name__})",
                             pos) from None
        # Operands were checked when built, so new problems can only be at the top.
        for item in (result, *result.args):
            if any(item is bad for bad in _UNDEFINED):
                raise self.error(f"the value is undefined ({item})", pos)
            if item.is_Rational and _bits(item) > MAX_NUMBER_BITS:
                raise self.error("number out of range", pos)
        return result

    def power(self, base: sympy.Expr, exp: sympy.Expr, pos: int) -> sympy.Expr:
        if exp.is_Rational:  # refuse before SymPy computes a huge power of a number
            bits = _number_bits(base)
            if bits and abs(exp.p) * bits > 4 * MAX_NUMBER_BITS * exp.q:
                raise self.error("number out of range", pos)
        return self.call(sympy.Pow, (base, exp), pos)

    def value(self, item: _Value) -> sympy.Expr:
        if isinstance(item, _Chain):
            return self.call(item.func, item.items, item.pos)
        return item

    def extend(self, left: _Value, func: Callable[..., sympy.Expr], item: sympy.Expr,
               pos: int) -> _Chain:
        if isinstance(left, _Chain) and left.func is func:
            left.items.append(item)
            return left
        return _Chain(func, [self.value(left), item], pos)

    # -- the operator stack -----------------------------------------------------------------

    def push(self, entry: _Pending) -> None:
        self.ops.append(entry)
        self.depth += entry.weight
        if self.depth > MAX_DEPTH:
            raise self.error(f"nested too deeply (more than {MAX_DEPTH} levels)", entry.pos)
        if entry.op == "^":
            self.powers += 1
            if self.powers > MAX_POWER_DEPTH:
                raise self.error(f"exponents nested too deeply (more than {MAX_POWER_DEPTH} "
                                 "levels)", entry.pos)

    def reduce_operators(self, prec: int = 0, right_assoc: bool = False) -> None:
        """Apply pending operators that bind at least as tightly as an operator of `prec`."""
        while self.ops and self.ops[-1].kind in ("binary", "unary"):
            top = self.ops[-1]
            if top.prec < prec or (top.prec == prec and right_assoc):
                return
            self.ops.pop()
            self.depth -= top.weight
            self.powers -= top.op == "^"
            self.apply(top)

    def apply(self, entry: _Pending) -> None:
        values = self.values
        if entry.kind == "unary":
            operand = self.value(values.pop())
            values.append(self.call(operator.neg, (operand,), entry.pos)
                          if entry.op == "-" else operand)
            return
        right = self.value(values.pop())
        left = values.pop()
        if entry.op == "^":
            values.append(self.power(self.value(left), right, entry.pos))
        elif entry.op in "+-":
            if entry.op == "-":
                right = self.call(operator.neg, (right,), entry.pos)
            values.append(self.extend(left, sympy.Add, right, entry.pos))
        else:
            if entry.op == "/":
                if right is _S.Zero:
                    raise self.error("division by zero", entry.pos)
                right = self.power(right, _S.NegativeOne, entry.pos)
            values.append(self.extend(left, sympy.Mul, right, entry.pos))

    def close_call(self, entry: _Pending) -> None:
        args = [self.value(v) for v in self.values[entry.start:]]
        del self.values[entry.start:]
        func, arity = _FUNCTIONS[entry.name]
        if len(args) != arity:
            plural = "" if arity == 1 else "s"
            raise self.error(f"function {entry.name!r} takes {arity} argument{plural} "
                             f"({len(args)} given)", entry.name_pos)
        if func is sympy.sqrt:
            self.values.append(self.power(args[0], _S.Half, entry.name_pos))
        else:
            self.values.append(self.call(func, args, entry.name_pos))

    # -- the grammar ------------------------------------------------------------------------

    def operand(self, token: _Token) -> bool:
        """Handle a token where an operand must start; return True once one is complete."""
        # complexity: the grammar's dispatch on the token that starts an operand, one branch
        # per kind of token, read top to bottom as the grammar is; split, it would scatter.
        if token.kind == "number":
            assert token.value is not None
            self.values.append(token.value)
            return True
        if token.kind == "name":
            name = token.text
            if name.startswith("__"):
                raise self.error(f"name {name!r} is reserved", token.pos)
            after = self.peek()
            if after.kind == "op" and after.text == "(":
                if name not in _FUNCTIONS:
                    raise self.error(f"function {name!r} is not allowed (allowed: "
                                     f"{', '.join(ALLOWED_FUNCTIONS)})", token.pos)
                self.next()
                self.push(_Pending("call", "(", after.pos, weight=1, name=name,
                                   name_pos=token.pos, start=len(self.values)))
                return False
            if name in _FUNCTIONS:
                raise self.error(f"{name!r} is a function: write {name}(...)", token.pos)
            self.values.append(_CONSTANTS[name] if name in _CONSTANTS
                               else sympy.Symbol(name, real=True))
            return True
        if token.kind == "op" and token.text in "+-":
            self.push(_Pending("unary", token.text, token.pos, prec=_UNARY_PRECEDENCE))
            return False
        if token.kind == "op" and token.text == "(":
            top = self.ops[-1] if self.ops else None
            after_power = top is not None and top.kind == "binary" and top.op == "^"
            # x^(...) is counted once, by its '^'
            self.push(_Pending("paren", "(", token.pos, weight=0 if after_power else 1))
            return False
        top = self.ops[-1] if self.ops else None
        if (token.kind == "op" and token.text == ")" and top is not None
                and top.kind == "call" and top.start == len(self.values)):
            self.ops.pop()
            self.depth -= top.weight
            self.close_call(top)  # reports the missing arguments
        raise self.error(_unexpected(token), token.pos)

    def operator(self, token: _Token) -> bool:
        """Handle a token after a complete operand; return True if an operand must follow."""
        if token.kind == "op" and token.text in _BINARY_PRECEDENCE:
            prec = _BINARY_PRECEDENCE[token.text]
            self.reduce_operators(prec, right_assoc=token.text == "^")
            self.push(_Pending("binary", token.text, token.pos, prec=prec,
                               weight=1 if token.text == "^" else 0))
            return True
        if token.kind == "op" and token.text in "),":
            self.reduce_operators()
            top = self.ops[-1] if self.ops else None
            if top is None or (token.text == "," and top.kind != "call"):
                raise self.error(_unexpected(token), token.pos)
            if token.text == ",":
                return True
            self.ops.pop()
            self.depth -= top.weight
            if top.kind == "call":
                self.close_call(top)
            else:
                self.values.append(self.value(self.values.pop()))
            return False
        raise self.error(_unexpected(token), token.pos)

    def parse(self) -> sympy.Expr:
        expect_operand = True
        while True:
            token = self.next()
            if expect_operand:
                expect_operand = not self.operand(token)
            elif token.kind == "end":
                break
            else:
                expect_operand = self.operator(token)
        self.reduce_operators()
        if self.ops:  # only '(' can be left
            raise self.error("'(' is never closed", self.ops[-1].pos)
        (result,) = self.values
        return self.value(result)


def _unexpected(token: _Token) -> str:
    if token.kind == "end":
        return "unexpected end of text"
    if token.kind == "op":
        return f"unexpected {token.written or token.text!r}"
    return f"unexpected {token.kind} {token.text!r}"


def _skip_digits(text: str, j: int) -> int:
    while j < len(text) and text[j] in _DIGITS:
        j += 1
    return j


def _exponent(text: str, j: int) -> tuple[int | None, int]:
    """The exponent ``e±N`` at ``j`` and the offset after it: 0 if there is none, None if it
    has more than six digits (the number is then out of range unless it is zero)."""
    if not text.startswith(("e", "E"), j):
        return 0, j
    k = j + 2 if text.startswith(("+", "-"), j + 1) else j + 1
    m = _skip_digits(text, k)
    if m == k:  # no digits: the 'e' starts the next token
        return 0, j
    written = text[k:m]
    if len(written.lstrip("0")) > 6:
        return None, m
    return (-int(written) if text[k - 1] == "-" else int(written)), m


def _bits(number: sympy.Rational) -> int:
    return max(abs(int(number.p)).bit_length(), int(number.q).bit_length())


def _number_bits(expr: sympy.Expr) -> int:
    """Size of the largest number (other than 0 and ±1) that a power of `expr` would raise."""
    best = 0
    stack = [(expr, 0)]
    while stack:
        node, level = stack.pop()
        if node.is_Rational:
            if abs(node.p) > 1 or node.q > 1:
                best = max(best, _bits(node))
        elif (node.is_Mul or node.is_Pow) and level < 3:
            stack.extend((arg, level + 1) for arg in node.args)
    return best


def _valid_name(name: str) -> bool:
    return (_NAME.fullmatch(name) is not None and not name.startswith("__")
            and name not in _FUNCTIONS and name not in _CONSTANTS)


def _unwritable(expr: sympy.Basic) -> str | None:
    """Describe the first part of `expr` that the grammar cannot express, or return None."""
    # complexity: one walk over the tree with a branch per kind of node, like the printer's
    # dispatch; the cases are short and read best side by side.
    stack = [expr]
    seen: set[int] = set()
    while stack:
        node = stack.pop()
        if id(node) in seen:
            continue
        seen.add(id(node))
        kind = type(node)
        if isinstance(node, sympy.Symbol):
            if isinstance(node, (sympy.Dummy, sympy.Wild)) or not _valid_name(node.name):
                return f"the symbol {node.name!r}"
        elif node.is_Rational or node.is_Float or node is _S.Pi or node is _S.ImaginaryUnit:
            pass
        elif kind in _WRITABLE:
            stack.extend(node.args)
        elif kind in (sympy.atan, sympy.cot):
            # printed as atan2(z, 1) and tan(pi/2 - z): accept only if that evaluates back
            (arg,) = node.args
            try:
                same = (sympy.atan2(arg, 1) if kind is sympy.atan
                        else sympy.tan(sympy.pi / 2 - arg)) == node
            except (RecursionError, ArithmeticError, ValueError, TypeError):
                same = False
            if not same:
                return f"{kind.__name__}({arg})"
            stack.append(arg)
        else:
            return repr(str(node) if node.is_Atom else kind.__name__)
    return None


def parse_expression(text: str, *, max_length: int = MAX_LENGTH) -> sympy.Expr:
    """Parse arithmetic text into a SymPy expression, without evaluating any code.

    Parameters
    ----------
    text : str
        An expression in the grammar of :mod:`symoro.io.expr`: numbers, names (real
        symbols; ``pi``), ``+ - * / ^ **``, parentheses and calls of
        :data:`ALLOWED_FUNCTIONS`. Surrounding whitespace is ignored.
    max_length : int, optional
        Longest accepted text, in characters (default :data:`MAX_LENGTH`).

    Returns
    -------
    sympy.Expr
        The expression, evaluated the way SymPy evaluates on construction. Decimals are
        exact rationals; symbols are ``Symbol(name, real=True)``.

    Raises
    ------
    ExpressionError
        For anything that is not a valid expression: wrong type, empty or too long text,
        unknown characters, functions or syntax, wrong numbers of arguments, excessive
        nesting, numbers out of range, undefined values (``1/0``), or results that the
        grammar cannot express (``sin(sqrt(-1))`` is ``I*sinh(1)``).

    Examples
    --------
    >>> parse_expression("-th1^2 + 0.25*Sin(pi/2)")
    1/4 - th1**2
    >>> parse_expression("atan2(y, x)").free_symbols == {sympy.Symbol("x", real=True),
    ...                                                 sympy.Symbol("y", real=True)}
    True
    >>> try:
    ...     parse_expression("__import__('os').system('ls')")
    ... except ExpressionError as err:
    ...     print(err)
    cannot parse "__import__('os').system('ls')" at column 1: name '__import__' is reserved
    """
    if not isinstance(text, str):
        raise ExpressionError(f"expected str, got {type(text).__name__}", text)
    if len(text) > max_length:
        raise ExpressionError(f"text too long ({len(text)} characters, limit {max_length})",
                              text)
    if not text.strip():
        raise ExpressionError("empty expression", text)
    parser = _Parser(text)
    try:
        result = parser.parse()
    except RecursionError:  # from SymPy outside Parser.call; the parser itself is iterative
        raise ExpressionError("expression too deeply nested for SymPy", text) from None
    what = _unwritable(result)
    if what is not None:
        raise ExpressionError(f"the result contains {what}, which this grammar cannot "
                              "express", text)
    return result


class _Printer(StrPrinter):
    """StrPrinter writing only what :func:`parse_expression` reads back."""

    def _print_Symbol(self, expr: sympy.Symbol) -> str:
        name: str = expr.name
        return name

    def _print_ImaginaryUnit(self, expr: sympy.Expr) -> str:
        return "sqrt(-1)"

    def _print_Abs(self, expr: sympy.Abs) -> str:
        return f"abs({self._print(expr.args[0])})"

    def _print_atan(self, expr: sympy.atan) -> str:
        return f"atan2({self._print(expr.args[0])}, 1)"

    def _print_cot(self, expr: sympy.cot) -> str:
        return f"tan(pi/2 - {self.parenthesize(expr.args[0], PRECEDENCE['Add'])})"

    def _print_Mul(self, expr: sympy.Mul) -> str:
        # A number times a sum reads back distributed (2*(a + b) is 2*a + 2*b), so keep
        # a number from meeting a lone sum: StrPrinter's c/(2*(a + b)) becomes
        # c/(a + b)/2, and -(a + b)*c, where '-' would apply to (a + b), becomes
        # -1*(a + b)*c.
        text = None
        coeff, rest = expr.as_coeff_Mul()
        if coeff.is_Rational and coeff.q != 1:
            below = [f for f in sympy.Mul.make_args(rest)
                     if f.is_Pow and f.exp.as_coeff_Mul()[0].is_negative]
            if len(below) == 1 and below[0].exp is _S.NegativeOne and below[0].base.is_Add:
                sign = "-" if coeff.is_negative else ""
                head = sympy.Mul(abs(coeff.p), rest)
                text = f"{sign}{self._print(head)}/{coeff.q}"
        if text is None:
            printed: str = super()._print_Mul(expr)
            text = printed
        return "-1*" + text[1:] if text.startswith("-(") else text

    def _print_Add(self, expr: sympy.Add, order: str | None = None) -> str:
        text: str = super()._print_Add(expr, order=order)
        # after a binary minus the -1* of _print_Mul is not needed: a - 1*(b + c)*d
        return text.replace(" - 1*(", " - (")

    def _print_Float(self, expr: sympy.Float) -> str:
        if expr._prec == 53:  # a Python float: its shortest decimal (read back exactly)
            return repr(float(expr))
        text: str = super()._print_Float(expr)
        return text


def format_expression(expr: sympy.Expr) -> str:
    """Write a SymPy expression as text that :func:`parse_expression` reads back.

    Parameters
    ----------
    expr : sympy.Expr
        An expression made of symbols with valid names (not ``pi``, a function name, or
        starting with ``__``), numbers, ``pi``, ``I``, ``+ - * / **`` and ``sin cos tan
        sqrt atan2 Abs sign`` (``atan`` and ``cot`` are written through ``atan2`` and
        ``tan``). A Python ``int`` is accepted too.

    Returns
    -------
    str
        The text, with ``**`` for powers and ``sqrt(-1)`` for ``I``.
        ``parse_expression(format_expression(expr)) == expr`` holds whenever the symbols
        are real (parsed symbols always are), the expression is in SymPy's evaluated
        form, contains no ``Float`` (written with ``repr`` precision, read back as an exact
        rational) and stays within the parser's limits (the text can be longer than the
        input it was parsed from). One exception is SymPy's own: its evaluation of
        products of several numeric radicals is not idempotent, so
        ``2**(3/14)*2592**(1/7)*sqrt(3)/4`` reads back as the equal
        ``sqrt(2)*3**(9/14)*6**(3/7)/4``.

    Raises
    ------
    ExpressionError
        If `expr` is not a SymPy object or contains something the grammar cannot express
        (``exp``, ``oo``, a symbol named ``"x y"``, ...).

    Examples
    --------
    >>> th1 = sympy.Symbol("th1", real=True)
    >>> text = format_expression(-sympy.Rational(1, 2) * sympy.Abs(sympy.cos(th1))**2)
    >>> text
    '-cos(th1)**2/2'
    >>> parse_expression(text) == -sympy.cos(th1)**2 / 2
    True
    """
    if isinstance(expr, int) and not isinstance(expr, bool):
        expr = sympy.Integer(expr)
    if not isinstance(expr, sympy.Basic):
        raise ExpressionError(f"expected a SymPy expression, got {type(expr).__name__}",
                              action="format")
    try:
        what = _unwritable(expr)
        if what is not None:
            raise ExpressionError(f"it contains {what}, which the grammar cannot express",
                                  action="format")
        text: str = _Printer().doprint(expr)
        return text
    except RecursionError:
        raise ExpressionError("expression too deeply nested to print",
                              action="format") from None
