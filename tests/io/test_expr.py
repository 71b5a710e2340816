"""Tests of symoro.io.expr: the restricted expression parser and its printer."""

import operator
import pickle

import pytest
import sympy
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from symoro.io.expr import (
    ALLOWED_FUNCTIONS,
    MAX_DEPTH,
    ExpressionError,
    format_expression,
    parse_expression,
)

a, b, c, x, y, z, th1, D3 = sympy.symbols("a b c x y z th1 D3", real=True)
SETTINGS = settings(max_examples=300, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow])


# -- parsing ----------------------------------------------------------------------------------

@pytest.mark.parametrize(("text", "expected"), [
    ("-x^2", -(x**2)),
    ("-x**2", -(x**2)),
    ("(-x)^2", x**2),
    ("2^3^2", sympy.Integer(512)),
    ("2**3**2", sympy.Integer(512)),
    ("(2^3)^2", sympy.Integer(64)),
    ("2^-1", sympy.Rational(1, 2)),
    ("2^-3^2", sympy.Rational(1, 512)),
    ("a-b-c", a - b - c),
    ("a/b/c", a / (b * c)),
    ("a/b*c", a * c / b),
    ("a-(b-c)", a - b + c),
    ("a+b*c", a + b * c),
    ("(a+b)*c", (a + b) * c),
    ("a*-b", -a * b),
    ("--a", a),
    ("+a", a),
    ("-+-a", a),
    ("a^b^c", a ** (b**c)),
    ("x^y*z", x**y * z),
    ("2*x^2/3", 2 * x**2 / 3),
    ("  th1 + D3\n", th1 + D3),
    ("((((a))))", a),
])
def test_precedence_and_associativity(text, expected):
    assert parse_expression(text) == expected


@pytest.mark.parametrize(("text", "expected"), [
    ("0", 0), ("42", 42), ("007", 7), ("1.5", sympy.Rational(3, 2)), (".5", sympy.Rational(1, 2)),
    ("1.", 1), ("0.1", sympy.Rational(1, 10)), ("0.25", sympy.Rational(1, 4)),
    ("1e-3", sympy.Rational(1, 1000)), ("2.5E+2", 250), ("1e3", 1000), ("0e99999999", 0),
    ("3.14159", sympy.Rational(314159, 100000)),
])
def test_numbers_are_exact(text, expected):
    result = parse_expression(text)
    assert result == expected
    assert isinstance(result, sympy.Rational)  # Integer is a Rational; never a Float


def test_names_are_real_symbols_and_pi():
    result = parse_expression("th1 + D3 + _q2")
    assert result == th1 + D3 + sympy.Symbol("_q2", real=True)
    assert all(s.is_real for s in result.free_symbols)
    assert parse_expression("pi") is sympy.pi
    assert parse_expression("Pi") is sympy.pi
    assert parse_expression("2*Pi - pi") == sympy.pi


@pytest.mark.parametrize(("text", "expected"), [
    ("sin(th1)", sympy.sin(th1)), ("Sin(th1)", sympy.sin(th1)),
    ("cos(th1)", sympy.cos(th1)), ("Cos(th1)", sympy.cos(th1)),
    ("tan(x)", sympy.tan(x)), ("Tan(x)", sympy.tan(x)),
    ("sqrt(x)", sympy.sqrt(x)), ("Sqrt(4)", 2),
    ("abs(x)", sympy.Abs(x)), ("Abs(-3)", 3),
    ("sign(x)", sympy.sign(x)), ("Sign(-2)", -1),
    ("atan2(y, x)", sympy.atan2(y, x)), ("atan2(1, 1)", sympy.pi / 4),
    ("sin(pi/2)", 1), ("cos(pi)", -1),
    ("sin(x)^2 + cos(x)^2", sympy.sin(x)**2 + sympy.cos(x)**2),
    ("sqrt(-1)", sympy.I),
    ("sin(cos(sqrt(abs(x))))", sympy.sin(sympy.cos(sympy.sqrt(sympy.Abs(x))))),
])
def test_functions(text, expected):
    assert parse_expression(text) == expected


def test_allowed_functions_mapping():
    assert dict(ALLOWED_FUNCTIONS) == {
        "sin": 1, "cos": 1, "tan": 1, "sqrt": 1, "abs": 1, "sign": 1, "atan2": 2,
        "Sin": 1, "Cos": 1, "Tan": 1, "Sqrt": 1, "Abs": 1, "Sign": 1}
    with pytest.raises(TypeError):
        ALLOWED_FUNCTIONS["eval"] = 1  # type: ignore[index]


# -- errors -----------------------------------------------------------------------------------

@pytest.mark.parametrize(("text", "position", "reason"), [
    ("a+*b", 2, "unexpected '*'"),
    ("1 +", 3, "unexpected end of text"),
    ("(", 1, "unexpected end of text"),
    (")", 0, "unexpected ')'"),
    ("()", 1, "unexpected ')'"),
    ("(a", 0, "'(' is never closed"),
    ("a)", 1, "unexpected ')'"),
    ("a.b", 1, "unexpected character '.'"),
    ("a[1]", 1, "unexpected character '['"),
    ("'s'", 0, "unexpected character \"'\""),
    ('"s"', 0, "unexpected character '\"'"),
    ("a = b", 2, "unexpected character '='"),
    ("a, b", 1, "unexpected ','"),
    ("(a, b)", 2, "unexpected ','"),
    ("2x", 1, "unexpected name 'x'"),
    ("a b", 2, "unexpected name 'b'"),
    ("(a)(b)", 3, "unexpected '('"),
    ("1.5.3", 3, "unexpected number '.3'"),
    ("a+**b", 2, "unexpected '**'"),
    ("f(x)", 0, "function 'f' is not allowed"),
    ("Exp(x)", 0, "function 'Exp' is not allowed"),
    ("ArcTan(x)", 0, "function 'ArcTan' is not allowed"),
    ("pi(2)", 0, "function 'pi' is not allowed"),
    ("atan2(x)", 0, "function 'atan2' takes 2 arguments (1 given)"),
    ("atan2(x, y, z)", 0, "function 'atan2' takes 2 arguments (3 given)"),
    ("sin()", 0, "function 'sin' takes 1 argument (0 given)"),
    ("sin(x, y)", 0, "function 'sin' takes 1 argument (2 given)"),
    ("atan2(x,)", 8, "unexpected ')'"),
    ("sin", 0, "'sin' is a function: write sin(...)"),
    ("sin x", 0, "'sin' is a function: write sin(...)"),
    ("__x", 0, "name '__x' is reserved"),
    ("1/0", 1, "division by zero"),
    ("x/(a-a)", 1, "division by zero"),
    ("0^-1", 1, "the value is undefined (zoo)"),
    ("tan(pi/2)", 0, "the value is undefined (zoo)"),
    ("é", 0, "unexpected character 'é'"),
    ("1e999999999", 0, "number out of range"),
    ("9^9^9", 1, "number out of range"),
    ("(2*x)^1000000000", 5, "number out of range"),
    ("2^1024", 1, "number out of range"),
])
def test_syntax_errors(text, position, reason):
    with pytest.raises(ExpressionError) as info:
        parse_expression(text)
    err = info.value
    assert err.text == text
    assert err.position == position
    assert err.reason.startswith(reason)


def test_error_message_and_attributes():
    with pytest.raises(ExpressionError) as info:
        parse_expression("a+*b")
    err = info.value
    assert isinstance(err, ValueError)
    assert str(err) == "cannot parse 'a+*b' at column 3: unexpected '*'"
    assert (err.text, err.position, err.reason) == ("a+*b", 2, "unexpected '*'")
    copy = pickle.loads(pickle.dumps(err))
    assert (str(copy), copy.text, copy.position, copy.reason) == (
        str(err), err.text, err.position, err.reason)


def test_unknown_function_lists_allowed_ones():
    with pytest.raises(ExpressionError, match=r"not allowed \(allowed: .*atan2.*sqrt"):
        parse_expression("log(x)")


@pytest.mark.parametrize("text", ["", "   ", "\n\t"])
def test_empty_text(text):
    with pytest.raises(ExpressionError, match="empty expression"):
        parse_expression(text)


@pytest.mark.parametrize("value", [None, 1, 1.5, b"x", ["x"], x])
def test_non_str_input(value):
    with pytest.raises(ExpressionError, match="expected str") as info:
        parse_expression(value)  # type: ignore[arg-type]
    assert info.value.text is value


def test_results_outside_the_grammar_are_refused():
    with pytest.raises(ExpressionError, match="sinh"):
        parse_expression("sin(sqrt(-1))")  # I*sinh(1)
    with pytest.raises(ExpressionError, match="undefined"):
        parse_expression("atan2(0, 0)")


def test_injection_attempts_are_refused(tmp_path):
    target = tmp_path / "x"
    attempts = [
        f"__import__('os').system('touch {target}')",
        "().__class__.__bases__",
        "().__class__.__bases__[0].__subclasses__()",
        f"open('{target}', 'w')",
        f"os.system('touch {target}')",
        "globals()",
        "lambda: 1",
        "x.__class__",
        "Symbol('x')",
        "a; b",
        "a if b else c",
        "[1, 2]",
        "{}",
        "`x`",
        "sin.__call__(x)",
        "x @ y",
        "x % y",
        "x // y",
    ]
    for text in attempts:
        with pytest.raises(ExpressionError):
            parse_expression(text)
    assert not target.exists()


@pytest.mark.parametrize("text", [
    "(" * 1000 + "x" + ")" * 1000,
    "(" * 1000,
    "sin(" * 1000 + "x" + ")" * 1000,
    "atan2(x, " * 1000 + "y" + ")" * 1000,
    "x^" * 1000 + "x",
    "-x^" * 1000 + "x",
    "x^(" * 1000 + "x" + ")" * 1000,
    "(" * (MAX_DEPTH + 1) + "x" + ")" * (MAX_DEPTH + 1),
    "x" * 10_001,
])
def test_limits_raise_expression_error_not_recursion_error(text):
    with pytest.raises(ExpressionError):
        parse_expression(text)


def test_within_limits():
    assert parse_expression("(" * MAX_DEPTH + "x" + ")" * MAX_DEPTH) == x
    assert parse_expression("-" * 5000 + "x") == x
    assert parse_expression("+".join(["x"] * 4000)) == 4000 * x
    assert parse_expression("x" * 50, max_length=50) == sympy.Symbol("x" * 50, real=True)
    with pytest.raises(ExpressionError, match="too long"):
        parse_expression("x" * 51, max_length=50)


# -- printing ---------------------------------------------------------------------------------

@pytest.mark.parametrize(("expr", "text"), [
    (x**2, "x**2"),
    (-x**2, "-x**2"),
    ((-2)**x, "(-2)**x"),
    (sympy.Rational(1, 2), "1/2"),
    (a / (b * c), "a/(b*c)"),
    (sympy.I, "sqrt(-1)"),
    (2 * sympy.I * x, "2*sqrt(-1)*x"),
    (sympy.Abs(x), "abs(x)"),
    (sympy.sign(x), "sign(x)"),
    (sympy.atan2(y, x), "atan2(y, x)"),
    (sympy.atan(x), "atan2(x, 1)"),
    (sympy.cot(x), "tan(pi/2 - x)"),
    (sympy.cot(x + y), "tan(pi/2 - (x + y))"),
    (sympy.pi / 2, "pi/2"),
    (sympy.sqrt(x), "sqrt(x)"),
    (1 / sympy.sqrt(x), "1/sqrt(x)"),
    (x ** sympy.Rational(-1, 3), "x**(-1/3)"),
    (sympy.Float(0.25), "0.25"),
    (7, "7"),
])
def test_format_expression(expr, text):
    assert format_expression(expr) == text
    reparsed = parse_expression(text)
    if isinstance(expr, sympy.Float):
        assert reparsed == sympy.Rational(1, 4)
    else:
        assert reparsed == expr


@pytest.mark.parametrize("expr", [
    sympy.exp(x), sympy.log(x), sympy.sinh(x), sympy.oo, sympy.zoo, sympy.nan, sympy.E,
    sympy.Symbol("x y"), sympy.Symbol("pi"), sympy.Symbol("sin"), sympy.Symbol("__x"),
    sympy.Symbol(""), sympy.Dummy("x"), sympy.Function("f")(x), sympy.Eq(x, 1),
    sympy.Matrix([x]), sympy.atan(x + sympy.I), "x", 1.5, True, None,
])
def test_format_refuses_what_the_grammar_cannot_express(expr):
    with pytest.raises(ExpressionError, match="cannot format"):
        format_expression(expr)


# -- properties -------------------------------------------------------------------------------

SYMBOLS = (a, b, th1, D3)
_numbers = st.one_of(
    st.integers(-6, 6).map(sympy.Integer),
    st.fractions(min_value=-3, max_value=3, max_denominator=7).map(
        lambda f: sympy.Rational(f.numerator, f.denominator)),
)
_leaves = st.one_of(st.sampled_from(SYMBOLS), _numbers, st.just(sympy.pi))
_exponents = st.one_of(st.integers(-3, 4).map(sympy.Integer), _numbers,
                       st.sampled_from(SYMBOLS))
_BINARY = (operator.add, operator.sub, operator.mul, operator.truediv)
_UNARY = (sympy.sin, sympy.cos, sympy.tan, sympy.sqrt, sympy.Abs, sympy.sign, operator.neg)


def _apply(func, *args):
    try:
        return func(*args)
    except (TypeError, ValueError, ArithmeticError):  # SymPy refusing e.g. atan2(nan, 1)
        return sympy.nan


def _extend(children):
    return st.one_of(
        st.builds(_apply, st.sampled_from(_BINARY), children, children),
        st.builds(_apply, st.just(operator.pow), children, _exponents),
        st.builds(_apply, st.sampled_from(_UNARY), children),
        st.builds(_apply, st.just(sympy.atan2), children, children),
    )


expressions = st.recursive(_leaves, _extend, max_leaves=10)

_WRITABLE_TYPES = (sympy.Symbol, sympy.Rational, sympy.Add, sympy.Mul, sympy.Pow, sympy.sin,
                   sympy.cos, sympy.tan, sympy.cot, sympy.atan, sympy.atan2, sympy.Abs,
                   sympy.sign)


def _writable(expr):
    return all(isinstance(node, _WRITABLE_TYPES) or node in (sympy.pi, sympy.I)
               for node in sympy.preorder_traversal(expr))


def _rebuild(expr):
    """expr re-evaluated bottom-up."""
    return expr.func(*map(_rebuild, expr.args)) if expr.args else expr


def _numeric_radicals(expr):
    return sum(1 for node in sympy.preorder_traversal(expr)
               if node.is_Pow and node.base.is_number and node.exp.is_Rational
               and not node.exp.is_Integer)


def _same_value(left, right):
    values = {a: sympy.Rational(37, 100), b: sympy.Rational(-13, 10),
              th1: sympy.Rational(81, 100), D3: sympy.Rational(22, 10)}
    try:
        difference = complex((left - right).subs(values).evalf(30))
        scale = 1 + abs(complex(right.subs(values).evalf(30)))
    except (TypeError, ValueError):  # a pole at these values: do not judge
        return True
    return abs(difference) < 1e-12 * scale


def _assert_round_trip(parsed, expr, text):
    """parsed == expr, up to re-evaluation by SymPy.

    SymPy leaves an occasional non-canonical node (a Mul nested in a Mul): parsing builds
    the evaluated form, which is what re-evaluating expr gives. And its evaluation of
    products of numeric radicals is not idempotent (2**(3/14)*2592**(1/7)*sqrt(3)/4 reads
    back as sqrt(2)*3**(9/14)*6**(3/7)/4): with several of them only the value is kept.
    """
    if parsed == expr or parsed == _rebuild(expr):
        return
    assert _numeric_radicals(expr) >= 2 and _same_value(parsed, expr), text


def _max_bits(expr):
    return max((max(abs(n.p).bit_length(), n.q.bit_length())
                for n in expr.atoms(sympy.Rational)), default=0)


@SETTINGS
@given(expressions)
def test_format_then_parse_round_trips(expr):
    if not _writable(expr):  # zoo from 1/0, nan, sinh(...) from complex arguments, ...
        with pytest.raises(ExpressionError):
            format_expression(expr)
        return
    text = format_expression(expr)
    if _max_bits(expr) > 1000:  # beyond the parser's number limit
        return
    parsed = parse_expression(text)
    _assert_round_trip(parsed, expr, text)
    again = format_expression(parsed)
    _assert_round_trip(parse_expression(again), parsed, again)


_GRAMMAR_ALPHABET = "()+-*/^ .,abc123_[]"
_TOKENS = ["a", "b", "th1", "D3", "0", "1", "2", "0.5", ".25", "1e-2", "pi", "Pi", "sin(",
           "cos(", "Tan(", "sqrt(", "abs(", "Sign(", "atan2(", "f(", "(", ")", ",", "+",
           "-", "*", "/", "^", "**", " ", "__", "."]
texts = st.one_of(
    st.text(max_size=40),
    st.text(alphabet=_GRAMMAR_ALPHABET, max_size=40),
    st.lists(st.sampled_from(_TOKENS), max_size=25).map("".join),
)


@SETTINGS
@given(texts)
def test_any_text_parses_or_raises_expression_error(text):
    try:
        result = parse_expression(text)
    except ExpressionError as err:
        assert err.text == text
        assert err.position is None or 0 <= err.position <= len(text)
        assert str(err).startswith("cannot parse ")
        return
    assert isinstance(result, sympy.Basic)
    text = format_expression(result)
    _assert_round_trip(parse_expression(text), result, text)


_TEXT_ATOMS = ["a", "b", "th1", "D3", "0", "1", "2", "3", "0.5", ".25", "1e-2", "pi", "Pi"]


def _text_extend(children):
    return st.one_of(
        st.builds("{}{}{}".format, children,
                  st.sampled_from(["+", "-", "*", "/", "^", "**", " + ", " - ", " * "]),
                  children),
        st.builds("{}{}".format, st.sampled_from(["-", "+", "- "]), children),
        st.builds("({})".format, children),
        st.builds("{}({})".format, st.sampled_from(["sin", "Cos", "tan", "sqrt", "abs", "Sign"]),
                  children),
        st.builds("atan2({}, {})".format, children, children),
    )


grammatical_texts = st.recursive(st.sampled_from(_TEXT_ATOMS), _text_extend, max_leaves=10)


@SETTINGS
@given(grammatical_texts)
def test_grammatical_text_parses_unless_its_value_is_refused(text):
    try:
        result = parse_expression(text)
    except ExpressionError as err:  # 1/0, 3^3^3^3, sin(sqrt(-1)), ... but never syntax
        assert err.reason.startswith(("division by zero", "the value is undefined",
                                      "number out of range", "the result contains")), err
        return
    text = format_expression(result)
    _assert_round_trip(parse_expression(text), result, text)
