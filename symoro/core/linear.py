"""Linear algebra written into an equation system: a symmetric system solved by LDLᵀ.

The dynamic models solve small symmetric positive definite systems symbolically: the direct
model of a closed-loop or mobile robot (``Aa q̈a = Γa − Ha``), a floating base's 6 × 6 system,
and the normal equations of the wheel constraints.  :func:`solve_symmetric` writes each step
of the factorisation as named equations, so the cost stays that of the customised method.

Examples
--------
>>> import sympy
>>> from symoro.core.equations import EquationSystem
>>> a, b = sympy.symbols("a b", positive=True)
>>> es = EquationSystem()
>>> solve_symmetric(es, sympy.Matrix([[a, 0], [0, b]]), [1, 1], ["X1", "X2"])
[X1, X2]
>>> es.equations                      # the zero of A does not couple the unknowns
[(JDL1, 1/a), (JDL2, 1/b), (X2, JDL2), (X1, JDL1)]
"""

from __future__ import annotations

from typing import Sequence

import sympy

from symoro.core.equations import EquationSystem

__all__ = ["solve_symmetric"]


def solve_symmetric(es: EquationSystem, A: sympy.Matrix, b: Sequence[sympy.Expr],
                    names: Sequence[str], tag: str = "", *,
                    output: bool = True) -> list[sympy.Expr]:
    """``x`` with ``A x = b`` for a symmetric positive definite A, by LDLᵀ, customised.

    ``A = L D Lᵀ`` (L unit lower triangular) with ``LDij = Lij Dj`` kept::

        Dj = Ajj − Σk<j LDjk Ljk,   Lij = (Aij − Σk<j Lik LDjk) / Dj
        y = L⁻¹ b,  z = y / D,  x = L⁻ᵀ z

    The unknowns are named ``names`` and declared outputs (plain intermediate variables
    without ``output``); the factors are ``LDL..``, ``DL..`` (``JDLj = 1/Dj``).  Exact zeros
    of A (joints that do not couple) vanish.

    Parameters
    ----------
    es : EquationSystem
        The system the steps are written into.
    A : sympy.Matrix
        The n × n matrix; only its lower triangle (and diagonal) is read.
    b : sequence of expressions
        The right-hand side, n values.
    names : sequence of str
        The names of the n unknowns.
    tag : str
        Inserted in the names of the factors (``LDL{tag}21``…), to keep two solves apart.
    output : bool
        Declare the unknowns as outputs of ``es``.

    Returns
    -------
    list of expressions
        The unknowns ``x``, in the order of ``names``.

    Examples
    --------
    >>> import sympy
    >>> from symoro.core.equations import EquationSystem
    >>> a, b, c = sympy.symbols("a b c", positive=True)
    >>> es = EquationSystem()
    >>> solve_symmetric(es, sympy.Matrix([[a, b], [b, c]]), [1, 0], ["X1", "X2"])
    [X1, X2]
    >>> for symbol, rhs in es.equations:
    ...     print(symbol, "=", rhs)
    JDL1 = 1/a
    LL21 = JDL1*b
    LDL21 = LL21*a
    DL2 = -LDL21*LL21 + c
    JDL2 = 1/DL2
    X2 = -JDL2*LL21
    X1 = JDL1 - LL21*X2
    """
    n = A.rows
    zero = sympy.Integer(0)
    L = sympy.zeros(n, n)
    LD = sympy.zeros(n, n)
    D: list[sympy.Expr] = []
    inv: list[sympy.Expr] = []
    for j in range(n):
        for k in range(j):
            LD[j, k] = es.assign(es.name(f"LDL{tag}", j + 1, k + 1), L[j, k] * D[k])
        D.append(es.assign(es.name(f"DL{tag}", j + 1),
                           A[j, j] - sum((LD[j, k] * L[j, k] for k in range(j)), zero)))
        inv.append(es.assign(es.name(f"JDL{tag}", j + 1), 1 / D[j]))
        for i in range(j + 1, n):
            value = A[i, j] - sum((L[i, k] * LD[j, k] for k in range(j)), zero)
            L[i, j] = es.assign(es.name(f"LL{tag}", i + 1, j + 1), value * inv[j])
    y: list[sympy.Expr] = []
    for i in range(n):
        y.append(es.assign(es.name(f"YL{tag}", i + 1),
                           b[i] - sum((L[i, k] * y[k] for k in range(i)), zero)))
    x: list[sympy.Expr] = [zero] * n
    for i in reversed(range(n)):
        value = y[i] * inv[i] - sum((L[k, i] * x[k] for k in range(i + 1, n)), zero)
        x[i] = es.output(names[i], value) if output else es.assign(names[i], value)
    return x
