"""Identifiers and number literals for generated code.

Every symbol of a model gets a name valid in every target.  Names from a robot file are
identifiers already (the expression grammar admits nothing else), but one may still be a
keyword or a built-in of Python, C or Matlab (``if``, ``double``, ``end``, ``sin``…): those
get a trailing underscore.  Floats are written with enough digits to read back to the same
double (``repr`` of the binary value), so generated code loses nothing.

>>> import sympy
>>> safe_name("lambda"), safe_name("th1")
('lambda_', 'th1')
>>> a, b = sympy.Symbol("if"), sympy.Symbol("if_")
>>> sorted(s.name for s in rename_map([a, b]).values())
['if__']
>>> float_literal(sympy.Float(0.1) * 3)
'0.30000000000000004'
"""

from __future__ import annotations

import keyword
import re
from typing import Iterable

import sympy

__all__ = ["safe_name", "rename_map", "float_literal"]

_C_WORDS = {
    "auto", "break", "case", "char", "const", "continue", "default", "do", "double", "else",
    "enum", "extern", "float", "for", "goto", "if", "inline", "int", "long", "register",
    "restrict", "return", "short", "signed", "sizeof", "static", "struct", "switch", "typedef",
    "union", "unsigned", "void", "volatile", "while", "in", "out", "main", "numpy", "pi",
    "M_PI", "sin", "cos", "tan", "sqrt", "atan2", "fabs", "copysign", "pow",
    "exp", "log", "asin", "acos", "atan", "math", "abs", "bool", "true", "false", "NULL",
}
_MATLAB_WORDS = {"end", "function", "elseif", "endfunction", "global", "persistent",
                 "otherwise", "try", "catch", "parfor", "spmd", "classdef", "methods",
                 "properties", "events", "sign", "abs", "i", "j", "zeros", "size", "ones",
                 "nargin", "nargout", "varargin", "varargout", "ans", "eps", "Inf", "NaN"}


def safe_name(name: str) -> str:
    """``name`` if it is usable everywhere, else ``name_`` (other characters become ``_``).

    >>> safe_name("end"), safe_name("_x"), safe_name("my-model"), safe_name("2r")
    ('end_', 'x_', 'my_model', 'x2r')
    """
    if not (name.isascii() and name.isidentifier()):
        name = re.sub(r"\W", "_", name.encode("ascii", "replace").decode().replace("?", "_"))
        if not name[:1].isalpha() and name.strip("_"):
            name = "x" + name
    if (keyword.iskeyword(name) or name in _C_WORDS or name in _MATLAB_WORDS
            or name.startswith("_")):
        return safe_name(name.strip("_") + "_") if name.strip("_") else "x_"
    return name


def rename_map(symbols: Iterable[sympy.Symbol]) -> dict[sympy.Symbol, sympy.Symbol]:
    """Symbols whose names must change, mapped to their safe replacements.

    A replacement never takes the name of another symbol of ``symbols`` (``if`` becomes
    ``if__`` when ``if_`` is there too).
    """
    symbols = sorted(set(symbols), key=lambda s: s.name)
    taken = {s.name for s in symbols if safe_name(s.name) == s.name}
    renames = {}
    for s in symbols:
        new = safe_name(s.name)
        if new == s.name:
            continue
        while new in taken:
            new = safe_name(new + "_")
        taken.add(new)
        renames[s] = sympy.Symbol(new, real=True)
    return renames


def float_literal(value: sympy.Float) -> str:
    """The shortest decimal text that reads back to the same double as ``value``."""
    return repr(float(value))  # SymPy keeps infinities out of Float (they are oo)
