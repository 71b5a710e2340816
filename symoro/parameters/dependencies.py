"""Exact linear relations between energy functions (guide eqs. 3.69, 3.70).

A parameter ``Ki`` has no effect when its energy function ``hi`` is constant, and it can be
grouped with ``Ki1 … Kir`` when ``hi = Σ tik hik`` with constant ``tik`` (eqs. 3.69–3.70).  For
the first links of a robot — those that only translate, or turn about one fixed direction —
and for the links of a parallelogram loop, the functions ``h`` are short enough to be written
in a canonical form and compared term by term:

- every ``cos``/``sin`` of a joint angle (offsets expanded) becomes ``Ck``, ``Sk``, reduced by
  ``Ck² + Sk² = 1`` to degree ≤ 1 in ``Sk`` (:func:`symoro.core.trig.lower_degree`); the
  monomials ``Ck^a Sk^b`` (b ≤ 1) of the angles, times powers of the prismatic variables and
  of the joint velocities, are linearly independent functions;
- ``h`` is then a vector of coefficients over these monomials (constant term dropped: a
  constant does not act on the dynamics).

The relations are found column by column in the order given (the first independent columns
stay, as in the guide's choice, Appendix 4.3 b): whether a column depends on the previous ones
is decided with numbers (the symbols of the geometry drawn at random); the coefficients
``tik`` are then solved exactly with SymPy.

>>> import sympy
>>> C1, S1, q = sympy.symbols("C1 S1 q", real=True)
>>> th = sympy.Symbol("th1", real=True)
>>> columns = [canonical(q**2 / 2, {th}, {q}), canonical(q**2, {th}, {q}),
...            canonical(sympy.cos(th)**2 + sympy.sin(th)**2, {th}, {q})]
>>> relations(columns)
[(1, {0: 2}), (2, {})]
"""

from __future__ import annotations

from typing import Any, Iterable, Mapping, Sequence

import numpy as np
import sympy
from sympy.polys.domains import QQ, RR
from sympy.polys.rings import ring

from symoro.core.reference import ReferencePoint

__all__ = ["canonical", "relations", "Canonical", "PolynomialForms"]

Canonical = dict[tuple[int, ...], sympy.Expr]

_ZERO = sympy.Integer(0)


def canonical(expr: sympy.Expr, angles: Iterable[sympy.Symbol],
              variables: Iterable[sympy.Symbol]) -> Canonical:
    """``expr`` as ``{monomial exponents: coefficient}`` over the angles' C, S and variables.

    ``angles`` are the joint angles (their cosines and sines become independent
    monomials), ``variables`` the prismatic positions and joint velocities.  The constant
    term is left out.
    """
    return PolynomialForms((), angles, variables).canonical(expr)


def _is_constant_factor(e: sympy.Expr, moving: set[sympy.Symbol]) -> bool:
    """A factor free of the moving symbols that is not a sum, a product or a positive power:
    it becomes a generator of the ring."""
    return not (e.free_symbols & moving) and not e.is_Add and not e.is_Mul \
        and not (e.is_Pow and e.exp.is_Integer and e.exp > 0)


class PolynomialForms:
    """Canonical forms of the variables of a customised model, computed once each.

    Each variable of ``equations`` (and each substitution) becomes a polynomial in the
    ``Sk``, ``Ck`` of the joint angles, the ``variables`` and the constants of the geometry
    (symbols, cosines of constant angles…), reduced by ``Sk² + Ck² − 1`` after every product:
    sums and products of sparse polynomials instead of expanding nested expressions.

    Parameters
    ----------
    equations : sequence of (Symbol, Expr)
    angles, variables : iterables of Symbol
    substitutions : mapping, optional
        Inputs replaced by expressions of the others (a closed loop's passive joints).
    """

    def __init__(self, equations: Sequence[tuple[sympy.Symbol, sympy.Expr]],
                 angles: Iterable[sympy.Symbol], variables: Iterable[sympy.Symbol],
                 substitutions: Mapping[sympy.Symbol, sympy.Expr] | None = None) -> None:
        self.angles = sorted(set(angles), key=lambda a: a.name)
        self.variables = sorted(set(variables), key=lambda a: a.name)
        self.definitions = dict(equations)
        self.substitutions = dict(substitutions or {})
        self._memo: dict[sympy.Expr, Any] = {}
        self._constants: dict[sympy.Expr, sympy.Symbol] = {}
        self._ring: Any = None

    # -- the ring -------------------------------------------------------------------------
    def _prepare(self, exprs: Iterable[sympy.Expr]) -> None:
        """Collect the constants that become generators, then build the ring."""
        constants, floats = self._collect_constants(exprs)
        self._cs = {a: (sympy.Dummy(f"S{a.name}"), sympy.Dummy(f"C{a.name}"))
                    for a in self.angles}
        gens = [g for a in self.angles for g in self._cs[a]] + list(self.variables) \
            + [self._constants[c] for c in constants]
        self._ring, *generators = ring(gens or [sympy.Dummy("unused")],
                                       RR if floats else QQ)
        self._gen = dict(zip(gens, generators, strict=False))
        self._relations = [self._gen[s] ** 2 + self._gen[c] ** 2 - 1
                           for s, c in self._cs.values()]
        self._trig = len(self.angles) * 2
        self._free = len(self.angles) * 2 + len(self.variables)
        self._inverse_constants = {v: k for k, v in self._constants.items()}
        self._all_gens = gens

    def _collect_constants(self, exprs: Iterable[sympy.Expr]) -> tuple[list[sympy.Expr], bool]:
        """The new constant factors of ``exprs`` (and of the definitions and substitutions),
        each given a generator ``Kn``, and whether a float appears among them."""
        constants: list[sympy.Expr] = []
        seen: set[sympy.Expr] = set()
        floats = False
        todo = list(exprs) + list(self.definitions.values()) + list(self.substitutions.values())
        moving = set(self.angles) | set(self.variables) | set(self.definitions) \
            | set(self.substitutions)
        while todo:
            e = todo.pop()
            if e in seen:
                continue
            seen.add(e)
            if e.is_Float:
                floats = True
            if e.is_Rational or e.is_Float:
                continue
            if _is_constant_factor(e, moving):
                if e not in self._constants:
                    constants.append(e)
                    self._constants[e] = sympy.Dummy(f"K{len(self._constants)}")
                continue
            if isinstance(e, (sympy.cos, sympy.sin)) and e.args[0].free_symbols & moving:
                todo.append(sympy.expand_trig(e.xreplace(self.substitutions)))
                continue
            todo.extend(e.args)
        return constants, floats

    def _reduce(self, p: Any) -> Any:
        return p.rem(self._relations) if self._relations else p

    def _poly(self, e: sympy.Expr) -> Any:
        memo = self._memo
        if e not in memo:
            memo[e] = self._convert(e)
        return memo[e]

    def _convert(self, e: sympy.Expr) -> Any:
        ring = self._ring
        if e.is_Rational or e.is_Float:
            return ring(ring.domain.convert(e))
        for table, convert in ((self._constants, lambda k: self._gen[self._constants[k]]),
                               (self.substitutions, lambda k: self._poly(self.substitutions[k])),
                               (self.definitions, lambda k: self._poly(self.definitions[k])),
                               (self._gen, lambda k: self._gen[k])):
            if e in table:
                return convert(e)
        if e.is_Add:
            out = ring.zero
            for a in e.args:
                out += self._poly(a)
            return out
        if e.is_Mul:
            out = ring.one
            for a in e.args:
                out = self._reduce(out * self._poly(a))
            return out
        if e.is_Pow and e.exp.is_Integer and e.exp > 0:
            return self._reduce(self._poly(e.base) ** int(e.exp))
        if isinstance(e, (sympy.cos, sympy.sin)):
            arg = e.args[0].xreplace(self.substitutions)
            if arg in self._cs:
                s, c = self._cs[arg]
                return self._gen[c] if isinstance(e, sympy.cos) else self._gen[s]
            return self._poly(sympy.expand_trig(type(e)(arg)))
        raise ValueError(  # pragma: no cover - every atom is met by _prepare
            f"canonical: cannot write {e} as a polynomial of the joint variables")

    def canonical(self, expr: sympy.Expr) -> Canonical:
        """The canonical form of ``expr`` (constant term left out)."""
        if self._ring is None:
            self._prepare([expr])
        p = self._poly(expr)
        out: Canonical = {}
        k = self._free
        for monomial, coefficient in p.terms():
            key = tuple(monomial[:k])
            if not any(key):
                continue
            value = self._ring.domain.to_sympy(coefficient)
            for g, power in zip(self._all_gens[k:], monomial[k:], strict=False):
                if power:
                    value = value * self._inverse_constants[g] ** power
            out[key] = out.get(key, _ZERO) + value
        return {m: c for m, c in out.items() if c != 0}

    def prepare(self, exprs: Iterable[sympy.Expr]) -> None:
        """Build the ring once for all the expressions to come."""
        self._prepare(list(exprs))


def _numbers(columns: Sequence[Canonical], rows: list[tuple[int, ...]],
             values: Mapping[sympy.Symbol, float]) -> np.ndarray:
    A = np.zeros((len(rows), len(columns)))
    index = {m: r for r, m in enumerate(rows)}
    for c, column in enumerate(columns):
        for monomial, coefficient in column.items():
            A[index[monomial], c] = float(coefficient.xreplace(values)) \
                if coefficient.free_symbols else float(coefficient)
    return A


def _random_values(columns: Sequence[Canonical], seed: int) -> dict[sympy.Symbol, sympy.Float]:
    free: set[sympy.Symbol] = set()
    for column in columns:
        for coefficient in column.values():
            free |= coefficient.free_symbols
    drawn = ReferencePoint(seed, 0.5, 1.5).values(free, signed=True)
    return {s: sympy.Float(v) for s, v in drawn.items()}


def _independent_rows(A: np.ndarray, tol: float) -> list[int]:
    chosen: list[int] = []
    basis = np.zeros((0, A.shape[1]))
    for r in range(A.shape[0]):
        row = A[r]
        if basis.shape[0]:
            row = row - basis.T @ (basis @ row)
        norm = float(np.linalg.norm(row))
        if norm > tol * max(1.0, float(np.linalg.norm(A[r]))):
            chosen.append(r)
            basis = np.vstack([basis, row / norm])
            if basis.shape[0] == A.shape[1]:
                break
    return chosen


def relations(columns: Sequence[Canonical], *, seed: int = 0, tol: float = 1e-9,
              ) -> list[tuple[int, dict[int, sympy.Expr]]]:
    """The columns that depend on earlier ones: ``[(q, {p: t})]`` with ``col_q = Σ t col_p``.

    An empty ``{}`` is a zero column (no effect).  Columns not listed are independent.
    """
    rows = sorted({m for column in columns for m in column})
    values = _random_values(columns, seed)
    A = _numbers(columns, rows, values)
    scale = np.linalg.norm(A, axis=0)
    # exact coefficients unless the functions hold decimals (a robot given by numbers)
    symbolic = not any(coefficient.has(sympy.Float) for column in columns
                       for coefficient in column.values())
    independent: list[int] = []
    basis = np.zeros((len(rows), 0))
    out: list[tuple[int, dict[int, sympy.Expr]]] = []
    for c in range(len(columns)):
        column = A[:, c]
        if scale[c] <= tol:
            out.append((c, {}))
            continue
        residual = column - basis @ (basis.T @ column)
        residual = residual - basis @ (basis.T @ residual)
        if np.linalg.norm(residual) > tol * scale[c]:
            independent.append(c)
            basis = np.hstack([basis, (residual / np.linalg.norm(residual))[:, None]])
            continue
        out.append((c, _coefficients(columns, rows, A, independent, c, symbolic, tol)))
    return out


def _coefficients(columns: Sequence[Canonical], rows: list[tuple[int, ...]], A: np.ndarray,
                  independent: list[int], c: int, symbolic: bool, tol: float,
                  ) -> dict[int, sympy.Expr]:
    """``t`` with ``col_c = Σ t_p col_p`` over the independent columns, exactly."""
    if not symbolic:
        t = np.linalg.lstsq(A[:, independent], A[:, c], rcond=None)[0]
        scale = max(1.0, float(np.max(np.abs(t))))
        return {p: sympy.Float(float(v)) for p, v in zip(independent, t, strict=False)
                if abs(v) > tol * scale}
    # the support of the solution, from the numbers; then the exact coefficients on it
    t = np.linalg.lstsq(A[:, independent], A[:, c], rcond=None)[0]
    scale = max(1.0, float(np.max(np.abs(t))))
    support = [p for p, v in zip(independent, t, strict=False) if abs(v) > tol * scale]
    if not support:
        return {}
    chosen = _independent_rows(A[:, support], tol)
    index = [rows[r] for r in chosen]
    M = sympy.Matrix([[columns[p].get(m, _ZERO) for p in support] for m in index])
    b = sympy.Matrix([columns[c].get(m, _ZERO) for m in index])
    solution = M.LUsolve(b)
    out = {}
    for p, value in zip(support, solution, strict=False):
        value = sympy.factor_terms(sympy.cancel(value))
        if value != 0:
            out[p] = value
    return out
