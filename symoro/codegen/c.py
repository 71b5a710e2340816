"""C printer: a standalone C99 function ``void NAME(const double in[restrict N], double
out[restrict M])``.

The file starts with a comment giving the index of every input in ``in[]`` and of every
output in ``out[]`` (with its place in the model's result matrix) and the operation count,
then ``#include <math.h>`` and the function.  Inside, every input used is copied to a
``const double`` of its own name, every equation becomes ``const double NAME = expr;`` and the
outputs are stored at the end.  Nothing but ``<math.h>`` is needed; constants such as π,
fractions and functions of numbers (``sqrt(2)``) are written as double literals (``M_PI`` is
not part of strict C99), integer powers of a variable as products, ``sign(x)`` as
``((x > 0) - (x < 0))``.  Both pointers are ``restrict``: the caller's input and output
never overlap, so the compiler need not reload inputs after each store.

Where the model computes both the sine and the cosine of one angle (``S1 = sin(th1)`` and
``C1 = cos(th1)``), the two come from one call, ``symoro_sincos(th1, &S1, &C1)``: a
``static inline`` function of the file that calls the C library's ``sincos`` when it is
declared (glibc with ``_GNU_SOURCE``) and ``sin`` then ``cos`` otherwise, so the file stays
portable C99 and its values are the library's, like those of ``evaluate`` and of the NumPy
backend.  Compiled with ``-DSYMORO_SERIES_TRIG``, it computes them itself for ``|x| < 10⁵``:
x reduced to t = x − k π/2 (``|t| ≤ π/4``, π/2 in two parts, Cody–Waite), then the Taylor
series of sin t and cos t (truncated below 10⁻¹⁷), about 1 ulp from the exact values, the
same bits on every platform (plain IEEE operations; ``-std=c99`` keeps GCC from contracting
them into fused multiply-adds) and at about half the cost of glibc's ``sincos``, where the
generated code spends much of its time.  A 1-ulp difference in a sine is amplified by the
model's conditioning: the RX-90's direct dynamic model then differs from ``evaluate`` by
a few 10⁻¹² relative at some states, which is why the library's functions stay the default.

The code compiles cleanly with ``gcc -std=c99 -Wall -Wextra -Werror``: inputs no equation
reads are not copied, equations nothing reads are left out (``prune=True``) or marked used
with ``(void)NAME;``.

Built on SymPy's :class:`~sympy.printing.c.C99CodePrinter` and :mod:`sympy.codegen.ast`.

Examples
--------
>>> from symoro.robot import Robot
>>> from symoro.geometry.transforms import transform
>>> code = transform(Robot.serial(2), 0, 2).to_c()
>>> print(code[code.index("void trm"):])
void trm(const double in[restrict 2], double out[restrict 4])
{
   const double th1 = in[0];
   const double th2 = in[1];
   double S12, C12;
   symoro_sincos(th1 + th2, &S12, &C12);
   const double T0_2_11 = C12;
   const double T0_2_12 = -S12;
   const double T0_2_21 = S12;
   const double T0_2_22 = C12;
   out[0] = T0_2_11;
   out[1] = T0_2_12;
   out[2] = T0_2_21;
   out[3] = T0_2_22;
}
<BLANKLINE>
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any, Callable, Sequence

import sympy
from sympy.codegen.ast import (
    Assignment,
    CodeBlock,
    Declaration,
    Element,
    FunctionDefinition,
    FunctionPrototype,
    Pointer,
    Token,
    Type,
    Variable,
    real,
    value_const,
)
from sympy.printing.c import C99CodePrinter

from symoro.codegen.names import float_literal, rename_map, safe_name, shown_name
from symoro.core.ops import OpCount, count_equations

if TYPE_CHECKING:
    from symoro.core.model import Model

__all__ = ["print_model", "prototype", "function_name", "output_positions", "SINCOS",
           "SINCOS_BOUND"]

# Symbols, not strings: sympy.codegen.ast would parse a string name with sympify
_IN, _OUT = sympy.Symbol("in"), sympy.Symbol("out")
#: Integer powers of a symbol up to this exponent are written as products.
_MAX_PRODUCT_POWER = 8
_SINCOS_NAME = "symoro_sincos"


def _series(first: int, last: int) -> str:
    """Horner form in ``t2`` of Σ (−1)^(k+1) t2^k / (first + 2k)! up to ``last``: the Taylor
    coefficients, computed here (1/n! rounded once, by Python's int / int)."""
    terms = [(-1) ** (k + 1) / math.factorial(n)
             for k, n in enumerate(range(first, last + 1, 2))]
    text = repr(terms[-1])
    for c in reversed(terms[:-1]):
        text = f"{c!r} + t2 * ({text})"
    return text


# π/2 = _PIO2_HI + _PIO2_LO: HI keeps 33 significant bits, so that k·HI is exact for
# |k| < 2^20 and x − k·HI has no rounding (Cody and Waite's reduction)
_EXPONENT = math.frexp(math.pi / 2)[1]
_PIO2_HI = math.ldexp(math.floor(math.ldexp(math.pi / 2, 33 - _EXPONENT)), _EXPONENT - 33)
_PIO2_LO = float((sympy.pi / 2).evalf(60) - sympy.Rational(_PIO2_HI))  # the rest, rounded
#: Reduction bound of the series sincos: beyond it (and for NaN, ±inf) the C library's.
SINCOS_BOUND = 1.0e5
#: The helper behind paired sines and cosines; guarded, so that several generated files can
#: be pasted into one translation unit.
SINCOS = f"""#ifndef SYMORO_SINCOS_DEFINED
#define SYMORO_SINCOS_DEFINED
/* The sine and the cosine of one angle: the C library's (one sincos call where glibc
 * declares it).  With SYMORO_SERIES_TRIG defined, for |x| < {SINCOS_BOUND:g}: one reduction
 * x = k pi/2 + t (|t| <= pi/4), then the Taylor series of sin t to t^17 and of cos t to
 * t^16 (truncated below 1e-17), about 1 ulp from the exact values, the same bits on every
 * platform and about twice as fast as glibc's sincos. */
static inline void {_SINCOS_NAME}(double x, double *s, double *c)
{{
#ifdef SYMORO_SERIES_TRIG
   if (fabs(x) < {SINCOS_BOUND!r}) {{
      const double big = 6755399441055744.0; /* 1.5 * 2^52: x + big - big rounds x */
      const double k = (x * {2 / math.pi!r} + big) - big;
      const double t = (x - k * {_PIO2_HI!r}) - k * {_PIO2_LO!r};
      const double t2 = t * t;
      const double st = t * (1.0 + t2 * ({_series(3, 17)}));  /* keeps the sign of -0 */
      const double ct = 1.0 + t2 * ({_series(2, 16)});
      /* the quadrant q of x picks (±sin t, ±cos t) by indexing, without branches */
      static const double sign_s[4] = {{1.0, 1.0, -1.0, -1.0}};
      static const double sign_c[4] = {{1.0, -1.0, -1.0, 1.0}};
      const int q = (int)((long)k & 3);
      const double v[2] = {{st, ct}};
      *s = sign_s[q] * v[q & 1];
      *c = sign_c[q] * v[(q & 1) ^ 1];
      return;
   }}
#endif
#if defined(__GNUC__) && defined(_GNU_SOURCE) && defined(__GLIBC__)
   sincos(x, s, c);
#else
   *s = sin(x);
   *c = cos(x);
#endif
}}
#endif
"""


def function_name(model: "Model", name: str | None = None) -> str:
    return safe_name(name or model.name)


class _Printer(C99CodePrinter):
    """C99 with literal constants, products for small integer powers, sized array params."""

    def __init__(self, sizes: dict[str, int]) -> None:
        super().__init__({"math_macros": {}})
        self._sizes = sizes

    def _print_Float(self, expr: sympy.Float) -> str:
        return float_literal(expr)

    def _print_Rational(self, expr: sympy.Rational) -> str:
        # folded: 0.5 rather than 1.0/2.0 (Python's int / int is correctly rounded, like the
        # compiler's division of the two exact doubles)
        if expr.is_Integer:
            return super()._print_Rational(expr)
        return repr(int(expr.p) / int(expr.q))

    def _print_Mul(self, expr: sympy.Mul) -> str:
        # the numeric factors folded into one literal, in their place: 0.5*a*b, not
        # (1.0/2.0)*a*b; 1.5707963267948966*x, not 0.5*3.141592653589793*x
        factors = sympy.Mul.make_args(expr)
        numbers = [f for f in factors if f.is_number]
        if len(numbers) > 1 or (numbers and not numbers[0].is_Integer):
            value = sympy.Mul(*numbers)
            literal = (sympy.Float(int(value.p) / int(value.q)) if value.is_Rational
                       else sympy.Float(value.evalf(30), 30))
            rest = [f for f in factors if not f.is_number]
            if not rest:
                return self._print(literal)
            expr = sympy.Mul(literal, *rest, evaluate=False)
        return super()._print_Mul(expr)

    def _print_NumberSymbol(self, expr: sympy.Expr) -> str:
        # π, e, … as double literals: M_PI is not in strict C99's <math.h>
        return float_literal(sympy.Float(expr.evalf(20)))

    _print_Pi = _print_Exp1 = _print_GoldenRatio = _print_EulerGamma = _print_NumberSymbol
    _print_Catalan = _print_TribonacciConstant = _print_NumberSymbol

    def _print_Pow(self, expr: sympy.Pow) -> str:
        base, exp = expr.args
        if base.is_Symbol and exp.is_Integer and 2 <= abs(int(exp)) <= _MAX_PRODUCT_POWER:
            product = "*".join([self._print(base)] * abs(int(exp)))
            return f"({product})" if exp > 0 else f"1.0/({product})"
        return super()._print_Pow(expr)

    def _print__Unused(self, expr: "_Unused") -> str:
        return f"(void){self._print(expr.symbol)}"

    def _print__Doubles(self, expr: "_Doubles") -> str:
        return f"double {', '.join(self._print(s) for s in expr.symbols)}"

    def _print__SinCos(self, expr: "_SinCos") -> str:
        return (f"{_SINCOS_NAME}({self._print(expr.angle)}, &{self._print(expr.sine)}, "
                f"&{self._print(expr.cosine)})")

    def _print_Declaration(self, decl: Declaration) -> str:
        # array parameters are printed with their size, "const double in[restrict 8]", for
        # readers; restrict because in[] and out[] never overlap
        var = decl.variable
        if isinstance(var, Pointer):
            size = self._sizes.get(var.symbol.name) or ""
            const = "const " if value_const in var.attrs else ""
            return (f"{const}{self._print(var.type)} "
                    f"{self._print(var.symbol)}[restrict{' ' if size else ''}{size}]")
        return super()._print_Declaration(decl)


class _Unused(Token):
    """``(void)x;``: tells the compiler an unread variable is meant (no such node in SymPy)."""

    __slots__ = _fields = ("symbol",)


class _Doubles(Token):
    """``double a, b;``: variables assigned by a call rather than initialised."""

    __slots__ = _fields = ("symbols",)


class _SinCos(Token):
    """``symoro_sincos(angle, &sine, &cosine);``"""

    __slots__ = _fields = ("angle", "sine", "cosine")


def _sincos_pairs(equations: Sequence[tuple[sympy.Symbol, sympy.Expr]],
                  names: set[str]) -> dict[sympy.Symbol, tuple[sympy.Symbol, sympy.Symbol]]:
    """Equations ``S = sin(x)`` and ``C = cos(x)`` of one angle: first of the two -> (S, C)."""
    if _SINCOS_NAME in names:  # a model symbol would hide the helper
        return {}
    first: dict[tuple[type, sympy.Expr], sympy.Symbol] = {}
    for symbol, rhs in equations:
        if isinstance(rhs, (sympy.sin, sympy.cos)):
            first.setdefault((type(rhs), rhs.args[0]), symbol)
    pairs = {}
    order = {symbol: k for k, (symbol, _) in enumerate(equations)}
    for (kind, angle), sine in first.items():
        cosine = first.get((sympy.cos, angle))
        if kind is sympy.sin and cosine is not None:
            pairs[min(sine, cosine, key=order.__getitem__)] = (sine, cosine)
    return pairs


def _folded(expr: sympy.Expr) -> sympy.Expr:
    """Functions and powers of numbers only (``sqrt(2)``, ``cos(1/3)``) as Float literals."""
    def numeric(e: sympy.Basic) -> bool:
        return (isinstance(e, (sympy.Function, sympy.Pow)) and bool(e.args)
                and all(a.is_number for a in e.args) and bool(e.is_real))
    found = [e for e in sympy.preorder_traversal(expr) if numeric(e)]
    if not found:
        return expr
    return expr.xreplace({e: sympy.Float(e.evalf(30), 30) for e in found})


def output_positions(model: "Model") -> dict[sympy.Symbol, list[tuple[int, int]]]:
    """Where each output sits in ``model.result`` (1-based row, column)."""
    positions: dict[sympy.Symbol, list[tuple[int, int]]] = {s: [] for s in model.outputs}
    rows, cols = model.result.shape
    for r in range(rows):
        for c in range(cols):
            entry = model.result[r, c]
            if entry in positions:
                positions[entry].append((r + 1, c + 1))
    return positions


def _live(model: "Model") -> set[sympy.Symbol]:
    live = set(model.outputs) | set(model.result.free_symbols)
    for symbol, rhs in reversed(model.equations):
        if symbol in live:
            live |= rhs.free_symbols
    return live


def _one_line(text: str) -> str:
    return " ".join(text.split())


def _comment(model: "Model", inputs: Sequence[sympy.Symbol], used: set[sympy.Symbol],
             renames: dict[sympy.Symbol, sympy.Symbol], ops: OpCount) -> str:
    lines = [f"{_one_line(model.title)} - generated by symoro.", ""]
    lines.append(f"Inputs, in[0..{len(inputs) - 1}]:" if inputs else "Inputs: none.")
    for k, s in enumerate(inputs):
        note = "" if s in used else "  (not used)"
        lines.append(f"  in[{k}] = {shown_name(s, renames)}{note}")
    lines.append(f"Outputs, out[0..{len(model.outputs) - 1}]:" if model.outputs
                 else "Outputs: none.")
    positions = output_positions(model)
    for k, s in enumerate(model.outputs):
        where = ", ".join(f"({r}, {c})" for r, c in positions[s])
        lines.append(f"  out[{k}] = {shown_name(s, renames)}"
                     + (f"  result{where}" if where else ""))
    lines.append(f"Cost: {ops.mul} multiplications, {ops.add} additions, "
                 f"{ops.func} function calls.")
    text = "\n".join(f" * {line}".rstrip() for line in lines).replace("*/", "* /")
    return "/*" + text[2:] + "\n */"


def prototype(model: "Model", *, name: str | None = None) -> str:
    """The function's prototype, ``void NAME(const double in[N], double out[M]);``."""
    printer = _Printer({_IN.name: len(model.inputs), _OUT.name: len(model.outputs)})
    proto = FunctionPrototype(Type("void"), function_name(model, name), _parameters())
    return printer.doprint(proto) + ";"


def _parameters() -> list[Pointer]:
    return [Pointer(_IN, type=real, attrs={value_const}), Pointer(_OUT, type=real)]


def _header(model: "Model", function: str, name: str | None) -> str:
    """The header file of the model's function: its prototype behind an include guard."""
    guard = f"SYMORO_{function.upper()}_H"
    title = _one_line(model.title).replace("*/", "* /")
    return (f"/* {title} - generated by symoro. */\n"
            f"#ifndef {guard}\n#define {guard}\n\n{prototype(model, name=name)}\n\n"
            f"#endif\n")


def _statements(equations: list[tuple[sympy.Symbol, sympy.Expr]],
                pairs: dict[sympy.Symbol, tuple[sympy.Symbol, sympy.Symbol]],
                live: set[sympy.Symbol], renames: dict[sympy.Symbol, sympy.Symbol],
                constant: Callable[[sympy.Symbol, sympy.Expr], Any]) -> list[Any]:
    """One declaration per equation, in order: a sine and cosine of one angle in one
    ``symoro_sincos`` call, the others constants; a dead one marked unused."""
    body: list[Any] = []
    paired = {s for pair in pairs.values() for s in pair}
    for symbol, rhs in equations:
        if symbol in pairs:
            sine, cosine = (renames.get(s, s) for s in pairs[symbol])
            body += [_Doubles((sine, cosine)), _SinCos(rhs.args[0].xreplace(renames),
                                                       sine, cosine)]
        elif symbol not in paired:
            body.append(constant(symbol, _folded(rhs).xreplace(renames)))
        if symbol not in live:
            body.append(_Unused(renames.get(symbol, symbol)))
    return body


def _stores(model: "Model", renames: dict[sympy.Symbol, sympy.Symbol]) -> list[Any]:
    """``out[k] = output k``, or the output array marked unused when there is none."""
    if not model.outputs:
        return [_Unused(_OUT)]
    return [Assignment(Element(_OUT, [sympy.Integer(k)]), renames.get(s, s))
            for k, s in enumerate(model.outputs)]


def print_model(model: "Model", *, name: str | None = None, prune: bool = True,
                header: bool = False) -> str:
    """The model as a C99 source file (or, with ``header``, the matching header file).

    Parameters
    ----------
    model : Model
    name : str, optional
        The function's name (default: the model's name, ``fgm``, ``idm``…).
    prune : bool
        Leave out equations no output depends on (else they are kept, marked used).
    header : bool
        Return a header with an include guard and the prototype instead of the source.

    Notes
    -----
    ``in[k]`` follows ``model.inputs`` and ``out[k]`` follows ``model.outputs`` whether or
    not every input is used, so the layout is the same for the pruned and the full model.
    """
    function = function_name(model, name)
    if header:
        return _header(model, function, name)
    live = _live(model)
    equations = [(s, rhs) for s, rhs in model.equations if not prune or s in live]
    inputs = list(model.inputs)
    used: set[sympy.Symbol] = set()
    for _, rhs in equations:
        used |= rhs.free_symbols
    renames = rename_map(set(inputs) | model.defined)
    printer = _Printer({_IN.name: len(inputs), _OUT.name: len(model.outputs)})

    def constant(symbol: sympy.Symbol, value: sympy.Expr) -> Declaration:
        return Declaration(Variable(renames.get(symbol, symbol), type=real,
                                    attrs={value_const}, value=value))

    body: list = [constant(s, Element(_IN, [sympy.Integer(k)]))
                  for k, s in enumerate(inputs) if s in used]
    if not any(s in used for s in inputs):
        body.append(_Unused(_IN))
    pairs = _sincos_pairs(equations, {s.name for s in renames.values()}
                          | {s.name for s in set(inputs) | model.defined})
    body += _statements(equations, pairs, live, renames, constant)
    body += _stores(model, renames)
    definition = FunctionDefinition(Type("void"), function, _parameters(), CodeBlock(*body))
    source = printer.doprint(definition).replace("){\n", ")\n{\n", 1)
    comment = _comment(model, inputs, used, renames,
                       count_equations(rhs for _, rhs in equations))
    helper = f"\n{SINCOS}" if pairs else ""
    return f"{comment}\n#include <math.h>\n{helper}\n{source.rstrip()}\n"
