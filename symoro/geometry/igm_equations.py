"""The equations of the inverse geometric model [pau]: Paul's matrices Uj in a polynomial ring.

The desired location U0 (guide §2.3.2, eq. 2.10) has the elements ``sx … Pz``
(:data:`POSE_NAMES`).  Paul's method (guide §2.3.3) premultiplies ``U0 = 0Tn`` by
``jT(j-1)`` one frame at a time, ``Uj = jT(j-1) U(j-1) = jTn`` (eq. 2.11, the forward
equations), or postmultiplies it (the backward ones); every element of rows 1 to 3 of the
used columns is one equation ``L = R``.  This module writes those equations:

- ``_Var``: a joint of the chain, a revolute one entering by ``C = cos q, S = sin q``;
- ``_frame_matrix``: ``a(j)Tj`` polynomial in ``C, S`` (or in ``r``), sized by the budget;
- ``_Algebra``: the products of the matrices in a sparse polynomial ring (fast expansion);
- ``_Registry``: the elements of the left-hand matrices Uj named as placeholders (the
  customised form of the guide);
- ``_Equation``: one element ``L = R``, converted to SymPy only when the solver looks at it;
- ``_paul_pool``: every forward (and backward) equation of a stage.

The equation types these equations are scanned for are in :mod:`symoro.geometry.igm_types`;
the stages of Paul's and Pieper's methods in :mod:`symoro.geometry.igm_methods`.

Examples
--------
>>> import sympy
>>> from symoro.geometry.igm_equations import POSE_NAMES, _pose_matrix
>>> POSE_NAMES[0]
('sx', 'nx', 'ax', 'Px')
>>> _pose_matrix()[:, 3].T
Matrix([[Px, Py, Pz, 1]])
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Sequence

import sympy
from sympy.polys.domains import EX, QQ, RR
from sympy.polys.polyerrors import CoercionFailed
from sympy.polys.rings import ring

from symoro.core.budget import Budget
from symoro.core.frames import elementary_matrix, frame_matrix, inverse_transform
from symoro.robot import Robot

__all__ = ["POSE_NAMES"]

#: The names of the elements of U0, row by row (guide eq. 2.10).
POSE_NAMES = (("sx", "nx", "ax", "Px"), ("sy", "ny", "ay", "Py"), ("sz", "nz", "az", "Pz"))


def _pose_matrix() -> sympy.Matrix:
    U = sympy.eye(4)
    for r in range(3):
        for c in range(4):
            U[r, c] = sympy.Symbol(POSE_NAMES[r][c], real=True)
    return U


# -- joint variables as polynomial unknowns ----------------------------------------------

@dataclass(frozen=True)
class _Var:
    """A joint of the chain: revolute ones enter the equations by ``C = cos q, S = sin q``."""

    j: int
    q: sympy.Symbol
    revolute: bool
    C: sympy.Symbol | None = None
    S: sympy.Symbol | None = None

    @property
    def symbols(self) -> frozenset[sympy.Symbol]:
        return frozenset({self.C, self.S}) if self.revolute else frozenset({self.q})




def _frame_matrix(robot: Robot, j: int, var: _Var | None, budget: Budget) -> sympy.Matrix:
    """``a(j)Tj`` polynomial in ``C, S`` (revolute) or ``r`` (prismatic) of its variable.

    The robot's parameters enter the equations here: each expansion is sized first, so that
    a parameter like ``(1 + sqrt(2))**(10**6)`` is refused before SymPy expands it."""
    what = f"{robot.name}: the transform of frame {j}"
    joint = None
    if var is not None and var.revolute:
        def joint(value: sympy.Expr) -> sympy.Matrix:
            offset = budget.expand(value - var.q, what)
            return elementary_matrix("Rz", offset) * elementary_matrix("Rz", c=var.C, s=var.S)
    return frame_matrix(robot.frame(j), joint).applyfunc(lambda x: budget.expand(x, what))


def _inverse(T: sympy.Matrix) -> sympy.Matrix:
    return inverse_transform(T).applyfunc(sympy.expand)


# -- equations ---------------------------------------------------------------------------

class _Equation:
    """``L = R`` of one matrix element, kept as polynomials until the solver looks at it.

    ``full`` is ``L - R`` expanded; ``compact`` is ``U - R`` with U the named element of
    the left-hand matrix (usable once the joints of L, ``lhs``, are known).  Both SymPy
    forms are built on first use: most equations are never looked at closely.
    """

    def __init__(self, full: Any, right: Any, left: sympy.Expr, lhs: frozenset[int],
                 where: str, algebra: "_Algebra | None" = None):
        self._full, self._right, self.left = full, right, left
        self.lhs, self.where, self.algebra = lhs, where, algebra
        self._cache: dict[str, sympy.Expr] = {}
        self._symbols: dict[str, set[sympy.Symbol]] = {}

    @classmethod
    def of(cls, expr: sympy.Expr, where: str) -> "_Equation":
        """An equation given by its expression (``= 0``), e.g. from an elimination."""
        eq = cls(None, None, sympy.Integer(0), frozenset(), where)
        eq._cache = {"full": expr, "compact": expr}
        eq._symbols = {"full": expr.free_symbols, "compact": expr.free_symbols}
        return eq

    def symbols(self, form: str) -> set[sympy.Symbol]:
        """Generators present in a form, read off the polynomial (no conversion)."""
        if form not in self._symbols:
            poly = self._full if form == "full" else self._right
            assert self.algebra is not None  # an equation made by `of` holds its forms
            gens = self.algebra.ring.symbols
            present = {gens[k] for k, d in enumerate(poly.degrees()) if d > 0}
            if form == "compact":
                present |= self.left.free_symbols
            self._symbols[form] = {self.algebra.show.get(g, g) for g in present}
        return self._symbols[form]

    def form(self, form: str) -> sympy.Expr:
        if form not in self._cache:
            assert self.algebra is not None  # an equation made by `of` holds its forms
            if form == "full":
                self._cache[form] = self.algebra.expr(self._full)
            else:
                self._cache[form] = sympy.expand(self.left - self.algebra.expr(self._right))
        return self._cache[form]


@dataclass
class _Registry:
    """The elements of the left-hand matrices Uj (eq. 2.11), as placeholders.

    ``definition[P]`` is P in terms of the previous level's placeholders and one frame's
    ``C, S`` (the customised form: each Uj element is a short expression).
    """

    definition: dict[sympy.Symbol, sympy.Expr] = field(default_factory=dict)
    label: dict[sympy.Symbol, str] = field(default_factory=dict)

    def name(self, tag: str, r: int, c: int, definition: sympy.Expr) -> sympy.Expr:
        if definition.is_Atom or not definition.free_symbols:
            return definition
        symbol = sympy.Symbol(f"_{tag}_{r + 1}{c + 1}_{len(self.definition)}", real=True)
        self.definition[symbol] = definition
        self.label[symbol] = f"{tag}{r + 1}{c + 1}"
        return symbol


class _Algebra:
    """Matrix products in a sparse polynomial ring: the expanded forms, fast.

    Generators: every symbol of the matrices, and function atoms of constants
    (``cos(g13)``) hidden behind symbols; the coefficients are rationals (floats if the
    robot has float parameters, SymPy expressions if neither will do).
    """

    def __init__(self, matrices: Sequence[sympy.Matrix]):
        symbols: set[sympy.Symbol] = set()
        atoms: set[sympy.Expr] = set()
        floats = False
        for M in matrices:
            for e in M:
                symbols |= e.free_symbols
                atoms |= {f for f in e.atoms(sympy.Function) if f.free_symbols}
                floats = floats or bool(e.atoms(sympy.Float))
        self.hide = {f: sympy.Symbol(f"_F{k}", real=True)
                     for k, f in enumerate(sorted(atoms, key=sympy.default_sort_key))}
        self.show = {v: k for k, v in self.hide.items()}
        gens = sorted(symbols, key=lambda x: x.name) + list(self.hide.values())
        for domain in ((RR, EX) if floats else (QQ, EX)):
            self.ring = ring(gens, domain)[0]
            try:
                for M in matrices:
                    self.matrix(M)
                break
            except (CoercionFailed, TypeError, ValueError):
                continue

    def matrix(self, M: sympy.Matrix) -> list[list[Any]]:
        return [[self.ring(sympy.expand(M[r, c]).xreplace(self.hide)) for c in range(4)]
                for r in range(4)]

    def mul(self, A: list[list[Any]], B: list[list[Any]]) -> list[list[Any]]:
        zero = self.ring.zero
        return [[sum((A[r][k] * B[k][c] for k in range(4)), zero) for c in range(4)]
                for r in range(4)]

    def expr(self, p: Any) -> sympy.Expr:
        out = p.as_expr()
        return out.xreplace(self.show) if self.show else out


def _add(pool: list[_Equation], seen: set, algebra: _Algebra, L: sympy.Matrix,
         L_full: list[list[Any]], R: list[list[Any]], lhs: frozenset[int],
         rows: Sequence[int], columns: Sequence[int], where: str) -> None:
    for r in rows:
        for c in columns:
            difference = L_full[r][c] - R[r][c]
            if not difference or difference in seen or -difference in seen:
                continue
            seen.add(difference)
            pool.append(_Equation(difference, R[r][c], L[r, c], lhs,
                                  f"{where}[{r + 1},{c + 1}]", algebra))


def _named(registry: _Registry, tag: str, product: sympy.Matrix) -> sympy.Matrix:
    """The next Uj in customised form: every element of rows 1-3 a placeholder."""
    return sympy.Matrix(4, 4, lambda r, c: registry.name(tag, r, c, sympy.expand(product[r, c]))
                        if r < 3 else product[r, c])


def _paul_pool(mats: list[sympy.Matrix], movable: list[bool], joints: list[frozenset[int]],
               U: sympy.Matrix, rows: Sequence[int], columns: Sequence[int], backward: bool,
               registry: _Registry) -> list[_Equation]:
    """Forward (``Uj = jT0 U0 = jTn``) and backward equations of Paul's method (eq. 2.11).

    ``joints[k]`` is the set of joints ``mats[k]`` depends on.
    """
    m = len(mats)
    inverses = [_inverse(M) for M in mats]
    algebra = _Algebra(list(mats) + inverses + [U])
    A = [algebra.matrix(M) for M in mats]
    A_inv = [algebra.matrix(M) for M in inverses]
    identity = algebra.matrix(sympy.eye(4))
    pool: list[_Equation] = []
    seen: set = set()
    suffix = [identity] * (m + 1)
    for i in range(m - 1, -1, -1):
        suffix[i] = algebra.mul(A[i], suffix[i + 1])
    L, L_full = U, algebra.matrix(U)
    lhs: frozenset[int] = frozenset()
    for i in range(m):
        if i == 0 or movable[i - 1]:
            _add(pool, seen, algebra, L, L_full, suffix[i], lhs, rows, columns, f"U{i}")
        L = _named(registry, f"U{i + 1}", inverses[i] * L)
        L_full = algebra.mul(A_inv[i], L_full)
        lhs = lhs | joints[i]
    if backward:
        prefix = [identity]
        for M in A:
            prefix.append(algebra.mul(prefix[-1], M))
        L, L_full = U, algebra.matrix(U)
        lhs = frozenset()
        for i in range(1, m):
            L = _named(registry, f"V{i}", L * inverses[m - i])
            L_full = algebra.mul(L_full, A_inv[m - i])
            lhs = lhs | joints[m - i]
            if movable[m - i]:
                _add(pool, seen, algebra, L, L_full, prefix[m - i], lhs, rows, columns,
                     f"V{i}")
    return pool
