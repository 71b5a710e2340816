"""The inverse geometric model [pau, pie]: Paul's and Pieper's methods, and a numeric one.

The problem (guide §2.3.2): find the joint variables of the chain from the base to frame n
such that ``0Tn(q) = U0``, the desired location::

    U0 = [[sx, nx, ax, Px],
          [sy, ny, ay, Py],
          [sz, nz, az, Pz],
          [ 0,  0,  0,  1]]

(for a world frame or an end-effector frame, ``U0 = Z^-1 · fTEd · E^-1``, eq. 2.7).

**Paul's method** (guide §2.3.3): premultiplying both sides by ``jT(j-1)`` one frame at a time
gives ``Uj = jT(j-1) U(j-1) = jTn`` (eq. 2.11, forward) and postmultiplying gives the backward
equations; the elements of these matrices are scanned for an equation of a known type in
one or two unknowns, solved, and the scan starts again with that joint known.  The types
recognised are those of guide table 2.1, detected from the form of the equation:

- type 1: ``X r = Y`` (a prismatic joint);
- type 2: ``X sin θ + Y cos θ = Z`` — two solutions (types 9 and 10 are its cases Y = 0
  and X = 0);
- type 3: two equations linear in ``cos θ, sin θ`` — one solution ``atan2``;
- types 4-8: two equations in two unknowns, linear in ``cos θj, sin θj`` (or in ``rj``):
  θj (rj) is eliminated, ``cos² + sin² = 1``, which leaves a type 2 equation (or a
  quadratic in r, Pieper's type 2 of table 2.2) in the other unknown; θj then follows as a
  type 3.

Every equation giving two solutions doubles the number of branches: all of them are kept,
so the model returns every solution (8 for the RX-90).  Robots with fewer than six joints
use only some columns of U0 (guide §2.3.5, ``use="aP"``, ``"P"``…); a joint that none of the
used elements depends on (the last joint of a planar 2R asked for a position) is left
free, its variable an input of the model (guide §2.3.4).

**Pieper's method** (guide §2.3.6): when the last three joints form a spherical wrist, the
position of the wrist centre depends on q1, q2, q3 only (eq. 2.12) and is solved first,
then the orientation ``3A0 [s n a] = 3A6`` (eq. 2.13); with three prismatic joints the
orientation (three revolute joints) comes first, then the position.  Both stages use the
same equation-type engine.

**Numeric method**: damped least squares on the DGM (``q += Jᵀ(JJᵀ + λ²I)⁻¹ e``, e the
position and orientation error) from a start point, for any robot.

Coverage, honestly: the closed forms are found for robots whose equations fall into the
types above — 6-dof robots with a spherical wrist (RX-90, Stanford, PUMA-like), three
prismatic joints, and the usual 2- and 3-dof arms; a general 6R robot has no such
equations (its IGM is a degree-16 polynomial, guide appendix 4.1) and :func:`igm` then raises
:class:`IGMError` pointing to ``method="numeric"``.  For closed loops the IGM is that of the
chain from the base to frame n; active joints off that chain follow from the loop
equations (:mod:`symoro.geometry.loops`).

Examples
--------
>>> import numpy as np
>>> import symoro as sm
>>> robot = sm.robots.load("rx90").subs(sm.robots.values("rx90"))
>>> model = sm.igm(robot)
>>> model.result.shape                          # eight solutions of six joints
(8, 6)
>>> q = np.array([0.3, -0.5, 0.8, 0.4, -0.6, 1.2])
>>> T = sm.fast_dgm(robot).numeric({f"th{k + 1}": q[k] for k in range(6)})
>>> solutions = model.solutions(T)
>>> solutions.shape, bool(np.min(np.abs(solutions - q).max(axis=1)) < 1e-9)
((8, 6), True)
"""

from __future__ import annotations

import dataclasses
import itertools
from dataclasses import dataclass, field
from typing import Any, Callable, Mapping, Sequence

import numpy as np
import sympy
from sympy.polys.domains import EX, QQ, RR
from sympy.polys.polyerrors import CoercionFailed
from sympy.polys.rings import ring

from symoro import services
from symoro.core.budget import Budget
from symoro.core.equations import EquationSystem, new_system
from symoro.core.frames import elementary_matrix, frame_matrix, inverse_transform, product
from symoro.core.model import Model
from symoro.core.ops import count_ops
from symoro.core.reference import ReferencePoint
from symoro.core.trig import lower_degree, reduce_pythagorean
from symoro.geometry.transforms import fast_dgm
from symoro.robot import Robot

__all__ = ["igm", "IGMModel", "IGMError", "POSE_NAMES", "pose_values", "METHODS"]

METHODS = ("paul", "pieper", "numeric")

#: The names of the elements of U0, row by row (guide eq. 2.10).
POSE_NAMES = (("sx", "nx", "ax", "Px"), ("sy", "ny", "ay", "Py"), ("sz", "nz", "az", "Pz"))
_COLUMNS = {"s": 0, "n": 1, "a": 2, "P": 3}


class IGMError(ValueError):
    """No closed-form inverse geometric model by the method asked for.

    Examples
    --------
    >>> import symoro as sm
    >>> sm.igm(sm.robots.load("planar2r"), method="pieper")
    Traceback (most recent call last):
    ...
    symoro.geometry.igm.IGMError: Planar2R: Pieper's method is for six joints and a full pose
    (guide §2.3.6)
    """


def pose_values(T: Any) -> dict[str, float]:
    """The pose inputs ``sx … Pz`` of a numeric 4 × 4 matrix (or a 3 × 4 one).

    Examples
    --------
    >>> import numpy as np
    >>> pose = np.eye(4)
    >>> pose[0, 3] = 0.5
    >>> values = pose_values(pose)
    >>> values["sx"], values["Px"], values["az"]
    (1.0, 0.5, 1.0)
    """
    T = np.asarray(T, dtype=float)
    if T.shape[0] < 3 or T.shape[1] != 4:
        raise ValueError(f"expected a 4 x 4 pose matrix, got shape {T.shape}")
    return {POSE_NAMES[r][c]: float(T[r, c]) for r in range(3) for c in range(4)}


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


def _joint_name(robot: Robot, j: int) -> str:
    """The name of the variable of joint j, a moving joint of the chain."""
    q = robot.frame(j).q
    if q is None:  # the chain's joints are moving ones: never a fixed frame here
        raise AssertionError(f"{robot.name}: frame {j} has no joint variable")
    return q.name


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


# -- the solver: equation types ----------------------------------------------------------

@dataclass
class _Step:
    """One joint solved: ``kind`` says the formula, ``branches`` how many solutions."""

    var: _Var
    kind: str                   # "trig2", "cs", "lin", "quad"
    data: tuple[sympy.Expr, ...]
    label: str                  # the equation type, for listings
    where: str

    @property
    def branches(self) -> int:
        return 2 if self.kind in ("trig2", "quad") else 1


_FUNCTIONS: dict[Any, Callable[..., Any]] = {
    sympy.cos: np.cos, sympy.sin: np.sin, sympy.tan: np.tan, sympy.atan2: np.arctan2,
    sympy.Abs: abs, sympy.sign: np.sign}


def _evaluate(expr: sympy.Expr, values: Mapping[sympy.Symbol, float]) -> float:
    """A float for ``expr`` with numbers for its symbols (faster than substitution)."""
    if expr.is_Symbol:
        return float(values[expr])
    if expr.is_Number or expr.is_NumberSymbol:
        return float(expr)
    if expr.is_Add:
        return float(sum(_evaluate(a, values) for a in expr.args))
    if expr.is_Mul:
        out = 1.0
        for a in expr.args:
            out *= _evaluate(a, values)
        return out
    if expr.is_Pow:
        base, exp = expr.args
        return float(_evaluate(base, values) ** _evaluate(exp, values))
    function = _FUNCTIONS.get(expr.func)
    if function is None:
        raise ValueError(f"cannot evaluate {expr.func}")
    return float(function(*(_evaluate(a, values) for a in expr.args)))


class _Solver:
    """Scans equations for the types of guide table 2.1 and records how each joint is solved.

    A reference configuration (random parameters, random joints and the pose they give)
    rejects formulas that degenerate: a candidate whose coefficients vanish there is not
    used (e.g. a type 3 whose determinant is zero).
    """

    def __init__(self, variables: list[_Var], reference: dict[sympy.Symbol, float]):
        self.variables = variables
        self.by_symbol = {s: v for v in variables for s in v.symbols}
        self.reference = reference
        self.known: set[int] = set()
        self.steps: list[_Step] = []

    # numbers at the reference ---------------------------------------------------------
    def number(self, expr: sympy.Expr) -> float:
        try:
            return _evaluate(expr, self.reference)
        except (KeyError, ValueError, ZeroDivisionError, OverflowError, TypeError):
            return float("nan")

    def nonzero(self, expr: sympy.Expr, scale: float = 1.0) -> bool:
        value = self.number(expr)
        return np.isfinite(value) and abs(value) > 1e-8 * max(scale, 1.0)

    def _form(self, eq: _Equation) -> str:
        return "compact" if eq.lhs <= self.known else "full"

    def expr(self, eq: _Equation) -> sympy.Expr:
        """The compact form once the left-hand side is known, else the expanded one."""
        return eq.form(self._form(eq))

    def unknowns(self, expr: sympy.Expr | _Equation) -> frozenset[_Var]:
        symbols = (expr.symbols(self._form(expr)) if isinstance(expr, _Equation)
                   else expr.free_symbols)
        return frozenset(self.by_symbol[s] for s in symbols
                         if s in self.by_symbol and self.by_symbol[s].j not in self.known)

    # reductions -----------------------------------------------------------------------
    @staticmethod
    def reduce(expr: sympy.Expr, var: _Var) -> sympy.Expr:
        """``S² = 1 - C²`` for a revolute variable: at most degree 1 in S."""
        expr = sympy.expand(expr)
        if not var.revolute or not expr.has(var.S):
            return expr
        return lower_degree(expr, var.C, var.S)

    def linear(self, expr: sympy.Expr, var: _Var) -> tuple[sympy.Expr, ...] | None:
        """``(a, b, c)`` with ``expr = a C + b S + c`` (revolute) or ``(a, c)`` with
        ``expr = a r + c`` (prismatic), if expr has that form."""
        gens = (var.C, var.S) if var.revolute else (var.q,)
        poly = sympy.Poly(expr, *gens)
        if poly.total_degree() > 1:
            return None
        if var.revolute:
            return (poly.coeff_monomial(var.C), poly.coeff_monomial(var.S),
                    poly.coeff_monomial(1))
        return (poly.coeff_monomial(var.q), poly.coeff_monomial(1))

    # candidate steps ------------------------------------------------------------------
    def _type2(self, var: _Var, expr: sympy.Expr, where: str, label: str) -> list[_Step]:
        """``X S + Y C = Z`` from ``a C + b S + c = 0``: X = b, Y = a, Z = -c."""
        form = self.linear(self.reduce(expr, var), var)
        if form is None:
            return []
        a, b, c = form
        if not self.nonzero(a ** 2 + b ** 2):
            return []
        return [_Step(var, "trig2", (b, a, -c), label, where)]

    def _pair(self, var: _Var, e1: _Equation, e2: _Equation, label: str) -> list[_Step]:
        f1 = self.linear(self.reduce(self.expr(e1), var), var)
        f2 = self.linear(self.reduce(self.expr(e2), var), var)
        if f1 is None or f2 is None:
            return []
        (a1, b1, c1), (a2, b2, c2) = f1, f2
        det = sympy.expand(a1 * b2 - a2 * b1)
        if det == 0 or not self.nonzero(det):
            return []
        # a1 C + b1 S = -c1, a2 C + b2 S = -c2
        cos_num = sympy.expand(b1 * c2 - b2 * c1)
        sin_num = sympy.expand(a2 * c1 - a1 * c2)
        return [_Step(var, "cs", (cos_num, sin_num, det), label, f"{e1.where}, {e2.where}")]

    def _prismatic(self, var: _Var, eq: _Equation) -> list[_Step]:
        poly = sympy.Poly(self.expr(eq), var.q)
        degree = poly.degree()
        if degree == 1:
            a, c = poly.coeff_monomial(var.q), poly.coeff_monomial(1)
            if self.nonzero(a):
                return [_Step(var, "lin", (-c, a), "type 1", eq.where)]
        if degree == 2:
            a, b, c = (poly.coeff_monomial(var.q ** 2), poly.coeff_monomial(var.q),
                       poly.coeff_monomial(1))
            if self.nonzero(a):
                return [_Step(var, "quad", (a, b, c), "quadratic (Pieper type 2)", eq.where)]
        return []

    def _eliminate(self, u: _Var, v: _Var, e1: _Equation, e2: _Equation) -> list[_Step]:
        """Eliminate v from two equations in (u, v): types 4-8 of guide table 2.1."""
        where = f"{e1.where}, {e2.where}"
        f1 = self.linear(self.reduce(self.reduce(self.expr(e1), u), v), v)
        f2 = self.linear(self.reduce(self.reduce(self.expr(e2), u), v), v)
        if f1 is None or f2 is None:
            return []
        if v.revolute:
            (a1, b1, c1), (a2, b2, c2) = f1, f2
            det = self.reduce(a1 * b2 - a2 * b1, u)
            if det == 0 or not self.nonzero(det):
                return []
            norm1 = self.reduce(a1 ** 2 + b1 ** 2, u)
            orthogonal = (self.reduce(a1 * a2 + b1 * b2, u) == 0
                          and self.reduce(norm1 - a2 ** 2 - b2 ** 2, u) == 0)
            if orthogonal:  # rows are a scaled rotation: C² + S² = (c1² + c2²) / |row|²
                F = self.reduce(c1 ** 2 + c2 ** 2 - norm1, u)
            elif not det.free_symbols & u.symbols:
                F = self.reduce((b1 * c2 - b2 * c1) ** 2 + (a2 * c1 - a1 * c2) ** 2
                                - det ** 2, u)
            else:
                return []
            second = _Step(v, "cs", (sympy.expand(b1 * c2 - b2 * c1),
                                     sympy.expand(a2 * c1 - a1 * c2), det), "type 3", where)
        else:
            (a1, c1), (a2, c2) = f1, f2
            F = self.reduce(a1 * c2 - a2 * c1, u)
            pick = (a1, c1) if self.nonzero(a1) else (a2, c2)
            if not self.nonzero(pick[0]):
                return []
            second = _Step(v, "lin", (-pick[1], pick[0]), "type 1", where)
        if F == 0:
            return []
        if u.revolute:
            first = self._type2(u, F, where, "types 6-8 (elimination, then type 2)")
        else:
            first = self._prismatic(u, _Equation.of(F, where))
            for step in first:
                step.label = "types 4-5 (elimination, then quadratic)"
        return first + [second] if first else []

    def _candidates(self, pool: list[_Equation]) -> list[tuple[tuple, list[_Step]]]:
        singles: dict[_Var, list[_Equation]] = {}
        doubles: dict[frozenset, list[_Equation]] = {}
        for eq in pool:
            unknown = self.unknowns(eq)
            if len(unknown) == 1:
                singles.setdefault(next(iter(unknown)), []).append(eq)
            elif len(unknown) == 2:
                doubles.setdefault(unknown, []).append(eq)
        found = [c for var, eqs in singles.items() for c in self._single(var, eqs)]
        if not found:
            found = [c for pair, eqs in doubles.items() for c in self._double(pair, eqs)]
        return found

    def _by_cost(self, eqs: list[_Equation]) -> list[_Equation]:
        """The eight cheapest equations (the search looks no further)."""
        return sorted(eqs, key=lambda e: count_ops(self.expr(e)).total)[:8]

    def _single(self, var: _Var, eqs: list[_Equation]) -> list[tuple[tuple, list[_Step]]]:
        """Ranked solutions of one unknown: types 3 and 2 (revolute), 1 or 3 (prismatic)."""
        eqs = self._by_cost(eqs)
        found: list[tuple[tuple, list[_Step]]] = []
        if not var.revolute:
            for e in eqs:
                steps = self._prismatic(var, e)
                if steps:
                    return [((1 if steps[0].kind == "lin" else 3, self._cost(steps)), steps)]
            return found
        for e1, e2 in itertools.combinations(eqs, 2):
            steps = self._pair(var, e1, e2, "type 3")
            if steps:
                found.append(((0, self._cost(steps)), steps))
                break
        for e in eqs:
            steps = self._type2(var, self.expr(e), e.where, "type 2")
            if steps:
                found.append(((2, self._cost(steps)), steps))
                break
        return found

    def _double(self, pair: frozenset, eqs: list[_Equation]) -> list[tuple[tuple, list[_Step]]]:
        """Ranked eliminations of two unknowns (types 4 to 8), each order of the pair."""
        eqs = self._by_cost(eqs)
        found: list[tuple[tuple, list[_Step]]] = []
        for u, v in itertools.permutations(sorted(pair, key=lambda x: x.j)):
            for e1, e2 in itertools.combinations(eqs, 2):
                steps = self._eliminate(u, v, e1, e2)
                if steps:
                    found.append(((4, self._cost(steps)), steps))
                    break
        return found

    @staticmethod
    def _cost(steps: list[_Step]) -> int:
        return sum(count_ops(x).total for s in steps for x in s.data)

    def solve(self, pool: list[_Equation], targets: Sequence[_Var], budget: Budget,
              what: str) -> None:
        """Solve for ``targets`` (all, or raise IGMError naming those left)."""
        wanted = {v.j for v in targets}
        while wanted - self.known:
            budget.check_time(what)  # a safe point: between two scans of the pool
            found = self._candidates(pool)
            found = [(rank, steps) for rank, steps in found
                     if all(s.var.j in wanted for s in steps)]
            if not found:
                left = sorted(wanted - self.known)
                raise IGMError("no equation of a known type (guide table 2.1) for joint(s) "
                               f"{', '.join(map(str, left))}: use method='numeric'")
            _, steps = min(found, key=lambda item: item[0])
            for step in steps:
                step.data = tuple(self.compact(x) for x in step.data)
                self.steps.append(step)
                self.known.add(step.var.j)

    def compact(self, expr: sympy.Expr) -> sympy.Expr:
        """``C² + S² = 1`` of the solved joints where it shortens ``expr`` (a targeted rule)."""
        return reduce_pythagorean(expr, [(var.C, var.S) for var in self.variables
                                         if var.revolute and var.j in self.known])


# -- the model ---------------------------------------------------------------------------

@dataclass(frozen=True)
class IGMModel(Model):
    """A :class:`~symoro.core.model.Model` of the IGM, with :meth:`solutions` for numbers.

    For the closed-form methods ``result`` is m × n: row s is solution s, column k the
    variable of joint ``joints[k]``; outputs ``th1_1 … th6_8`` (variable, solution).  For
    the numeric method the equations are those of the fast DGM ``0Tn``, on whose Jacobian
    :func:`symoro.numeric.ik.igm_solver` iterates.

    Examples
    --------
    >>> import symoro as sm
    >>> model = sm.igm(sm.robots.load("stanford"))
    >>> model.joints, model.outputs[:2]
    ((1, 2, 3, 4, 5, 6), (th1_1, th2_1))
    >>> q = {"th1": 0.2, "th2": 0.5, "r3": 0.7, "th4": -0.4, "th5": 0.9, "th6": 0.3}
    >>> T = sm.fast_dgm(model.robot).numeric({**q, "RL2": 0.154})
    >>> [round(float(v), 6) for v in model.solutions(T, {"RL2": 0.154})[0]]   # q is solution 1
    [0.2, 0.5, 0.7, -0.4, 0.9, 0.3]
    """

    joints: tuple[int, ...] = ()
    method: str = "paul"
    frame: int = 0
    use: str = "snaP"
    steps: tuple[tuple[int, str, str], ...] = ()       # (joint, equation type, equation)

    def solver(self, values: Mapping[str, float] | None = None, *, start: Any = None,
               tol: float = 1e-9) -> Callable[[Any], Any]:
        """A function ``T -> solutions`` with the generated code compiled once.

        ``T`` is one 4 × 4 pose (the result is an (m, n) array) or a stack of them,
        shape (k, 4, 4) (the result is a list of k arrays).  See :meth:`solutions`; the
        numbers are computed by :func:`symoro.numeric.ik.igm_solver`.
        """
        # the numeric solvers sit above the model packages: they provide it (symoro.services)
        solver: Callable[[Any], Any] = services.lookup("igm.solver")(
            self, values, start=start, tol=tol)
        return solver

    def solutions(self, T: Any, values: Mapping[str, float] | None = None, *,
                  start: Any = None, tol: float = 1e-9) -> Any:
        """Every solution for the numeric pose T (4 × 4) as an (m, n) array.

        ``values`` gives the robot's symbolic parameters (e.g. ``robots.values("rx90")``);
        ``start`` the start point(s) of the numeric method (one row per start, default
        zeros).  Each solution is checked against the DGM on the used columns of T (error
        below ``1e3·tol``, relative to the size of the position), wrapped to (-π, π] for
        revolute joints, and duplicates are removed; an unreachable pose gives an empty
        (0, n) array.  A stack of poses (k, 4, 4) gives a list of k arrays.
        """
        return self.solver(values, start=start, tol=tol)(T)


# -- building the model ------------------------------------------------------------------

def _chain(robot: Robot, n: int) -> tuple[list[int], list[_Var]]:
    frames = list(robot.chain(n))
    variables = []
    for j in frames:
        frame = robot.frame(j)
        if frame.is_fixed:
            continue
        if frame.is_revolute:
            variables.append(_Var(j, frame.q, True, sympy.Symbol(f"_C{j}", real=True),
                                  sympy.Symbol(f"_S{j}", real=True)))
        else:
            variables.append(_Var(j, frame.q, False))
    return frames, variables


def _reference(robot: Robot, frames: list[int], variables: list[_Var], mats: list[sympy.Matrix],
               seed: int = 5) -> dict[sympy.Symbol, float]:
    point = ReferencePoint(seed, 0.3, 1.0)
    free: set[sympy.Symbol] = set()
    for M in mats:
        free |= M.free_symbols
    internal = {s for v in variables for s in v.symbols} | {v.q for v in variables}
    values = point.values(free - internal)
    for v in variables:
        if v.revolute:
            angle = point.angle()
            values[v.C], values[v.S], values[v.q] = np.cos(angle), np.sin(angle), angle
        else:
            values[v.q] = point.length()
    T = np.eye(4)
    for M in mats:
        T = T @ np.array(M.xreplace({s: sympy.Float(values[s]) for s in M.free_symbols}),
                         dtype=float)
    for r in range(3):
        for c in range(4):
            values[sympy.Symbol(POSE_NAMES[r][c], real=True)] = float(T[r, c])
    return values


def _spherical_wrist(robot: Robot, frames: list[int], variables: list[_Var],
                     mats: list[sympy.Matrix]) -> bool:
    if len(variables) != 6 or not all(v.revolute for v in variables[3:]):
        return False
    index = {j: k for k, j in enumerate(frames)}
    w1, w3 = index[variables[3].j], index[variables[5].j]
    between = product(mats[w1 + 1: w3 + 1])   # w1 T w3: its origin must be O_w1
    return all(sympy.expand(between[r, 3]) == 0 for r in range(3))


def _stages(method: str, robot: Robot, frames: list[int], variables: list[_Var],
            mats: list[sympy.Matrix], use: str, registry: _Registry, backward: bool,
            ) -> list[tuple[list[_Equation], list[_Var]]]:
    """The equation pools of each stage and the joints each solves for (forward
    equations only, or with the backward ones too, as SYMORO does when the first fail)."""
    U = _pose_matrix()
    movable = [not robot.frame(j).is_fixed for j in frames]
    has = {v.j for v in variables}
    joints = [frozenset({j}) if j in has else frozenset() for j in frames]
    everything = use == "snaP"
    backward = backward and everything  # fewer than six columns: forward only (§5.5.6)
    columns = [_COLUMNS[ch] for ch in use]
    if method == "paul":
        last = max(k for k, m in enumerate(movable) if m)
        if everything and last < len(mats) - 1:
            # fixed frames after the last joint (an end effector E): U0 E^-1 = 0T(last)
            # (eq. 2.7), so that the last joint's frame is the one the equations reach
            U = (U * _inverse(product(mats[last + 1:]))).applyfunc(sympy.expand)
            mats, movable, joints = mats[: last + 1], movable[: last + 1], joints[: last + 1]
        return [(_paul_pool(mats, movable, joints, U, range(3), columns, backward,
                            registry), variables)]
    # Pieper
    if not everything or len(variables) != 6:
        raise IGMError(f"{robot.name}: Pieper's method is for six joints and a full pose "
                       "(guide §2.3.6)")
    if _spherical_wrist(robot, frames, variables, mats):
        index = {j: k for k, j in enumerate(frames)}
        w1, w3 = index[variables[3].j], index[variables[5].j]
        tail = product(mats[w3 + 1:])                         # w3 T n, constant
        U_w = (U * _inverse(tail)).applyfunc(sympy.expand)   # 0T(w3) wanted
        # the arm's equations: the wrist centre O_w1 = O_w3 is the position of U_w
        position = _paul_pool(mats[: w1 + 1], movable[: w1 + 1], joints[: w1 + 1], U_w,
                              range(3), [3], False, registry)
        orientation = _paul_pool(mats[: w3 + 1], movable[: w3 + 1], joints[: w3 + 1], U_w,
                                 range(3), [0, 1, 2], backward, registry)
        return [(position, variables[:3]), (orientation, variables[3:])]
    prismatic = [v for v in variables if not v.revolute]
    if len(prismatic) == 3:
        revolute = [v for v in variables if v.revolute]
        orientation = _paul_pool(mats, movable, joints, U, range(3), [0, 1, 2], backward,
                                 registry)
        position = _paul_pool(mats, movable, joints, U, range(3), [3], backward, registry)
        return [(orientation, revolute), (position, prismatic)]
    raise IGMError(f"{robot.name}: Pieper's method needs a spherical wrist (the axes of the "
                   "last three joints meeting at a point) or three prismatic joints "
                   "(guide §2.3.6); use method='paul' or 'numeric'")


def _default_use(robot: Robot, variables: list[_Var], use: str | None) -> str:
    if use is None:
        count = len(variables)
        use = "snaP" if count >= 6 else ("aP" if count == 5 else "P")
    if not use or any(ch not in "snaP" for ch in use) or len(set(use)) != len(use):
        raise ValueError(f"use: a combination of the letters s, n, a, P, got {use!r}")
    return "".join(ch for ch in "snaP" if ch in use)


def _instantiate(robot: Robot, steps: list[_Step], variables: list[_Var],
                 registry: _Registry) -> tuple[EquationSystem, sympy.Matrix]:
    es = new_system(robot)
    es.reserve(name for row in POSE_NAMES for name in row)

    def resolve(expr: sympy.Expr, subs: dict, cache: dict) -> sympy.Expr:
        """Placeholders of the Uj matrices named in this branch, C/S of solved joints."""
        mapping = {}
        for P in sorted(expr.free_symbols & registry.definition.keys(), key=lambda s: s.name):
            if P not in cache:
                cache[P] = es.assign(registry.label[P],
                                     resolve(registry.definition[P], subs, cache))
            mapping[P] = cache[P]
        return expr.xreplace(mapping).xreplace(subs)

    partials: list[tuple[str, dict, dict[int, sympy.Expr], dict]] = [("", {}, {}, {})]
    for step in steps:
        var = step.var
        grown = []
        for tag, subs, values, cache in partials:
            data = [resolve(x, subs, cache) for x in step.data]
            label = f"{var.j}_{tag}" if tag else f"{var.j}"
            results = _formulas(es, step, data, label)
            for b, (value, cos_, sin_) in enumerate(results, start=1):
                new_tag = tag + (str(b) if len(results) > 1 else "")
                name = f"{var.j}_{new_tag}" if new_tag else f"{var.j}"
                q = es.assign(f"Q{name}", value)
                new_subs = dict(subs)
                if var.revolute:
                    new_subs[var.C] = es.assign(f"C{name}", cos_)
                    new_subs[var.S] = es.assign(f"S{name}", sin_)
                else:
                    new_subs[var.q] = q
                grown.append((new_tag, new_subs, {**values, var.j: q}, dict(cache)))
        partials = grown
    order = [v.j for v in variables]
    rows = []
    for s, (_, _, values, _) in enumerate(partials, start=1):
        rows.append([es.output(f"{_joint_name(robot, j)}_{s}", values[j]) for j in order])
    return es, sympy.Matrix(rows)


def _formulas(es: EquationSystem, step: _Step, data: list[sympy.Expr], label: str,
              ) -> list[tuple[sympy.Expr, sympy.Expr, sympy.Expr]]:
    """(value, cos, sin) of each solution of one step, intermediate variables named."""
    if step.kind == "trig2":  # X S + Y C = Z
        X, Y, Z = (es.assign(f"{base}{label}", x)
                   for base, x in zip(("X", "Y", "Z"), data, strict=True))
        D = es.assign(f"D{label}", X ** 2 + Y ** 2)
        R = es.assign(f"R{label}", sympy.sqrt(D - Z ** 2))
        out = []
        for eps in (1, -1):
            S = es.assign(f"SN{label}", (X * Z + eps * Y * R) / D)
            C = es.assign(f"CN{label}", (Y * Z - eps * X * R) / D)
            out.append((sympy.atan2(S, C), C, S))
        return out
    if step.kind == "cs":
        cos_num, sin_num, den = data
        C = es.assign(f"CN{label}", sympy.cancel(cos_num / den))
        S = es.assign(f"SN{label}", sympy.cancel(sin_num / den))
        return [(sympy.atan2(S, C), C, S)]
    if step.kind == "lin":
        num, den = data
        return [(sympy.cancel(num / den), None, None)]
    if step.kind == "free":
        q = step.var.q
        return [(q, es.cos(q), es.sin(q)) if step.var.revolute else (q, None, None)]
    a, b, c = (es.assign(f"{base}{label}", x)
               for base, x in zip(("QA", "QB", "QC"), data, strict=True))
    R = es.assign(f"R{label}", sympy.sqrt(b ** 2 - 4 * a * c))
    return [((-b + eps * R) / (2 * a), None, None) for eps in (1, -1)]


def _request(robot: Robot, method: str, n: int | None, use: str | None
             ) -> tuple[int, list[int], list[_Var], str]:
    """The checked terminal frame, the chain's frames and joints, and the columns of U0."""
    if method not in METHODS:
        raise ValueError(f"method: expected one of {', '.join(METHODS)}, got {method!r}")
    n = robot.terminal_frames[0] if n is None else int(n)
    if not 1 <= n <= robot.nf:
        raise ValueError(f"{robot.name}: frame n = {n} does not exist (1..{robot.nf})")
    frames, variables = _chain(robot, n)
    if not variables:
        raise IGMError(f"{robot.name}: no joint between the base and frame {n}")
    taken = robot.symbol_names() & {name for row in POSE_NAMES for name in row}
    if taken:
        raise ValueError(f"{robot.name}: parameter name(s) {', '.join(sorted(taken))} are "
                         "the pose inputs of the IGM; rename them")
    return n, frames, variables, _default_use(robot, variables, use)


def _numeric_igm(robot: Robot, n: int, joints: tuple[int, ...], use: str) -> IGMModel:
    """Damped least squares on the DGM: the model holds 0Tn and its Jacobian."""
    base = fast_dgm(robot, 0, n)
    fields = {f.name: getattr(base, f.name) for f in dataclasses.fields(Model)}
    fields.update(name="igm", title=f"Inverse geometric model of {robot.name} (numeric: "
                  f"damped least squares on 0T{n})")
    return IGMModel(**fields, joints=joints, method="numeric", frame=n, use=use)


def _solve_paul(robot: Robot, method: str, frames: list[int], variables: list[_Var],
                use: str, budget: Budget) -> tuple[_Solver, _Registry]:
    """Solve the stages of Paul's (or Pieper's) method, forwards then, if that fails with
    all of U0 used, backwards."""
    what = f"{robot.name}: the inverse geometric model"
    mats = [_frame_matrix(robot, j, next((v for v in variables if v.j == j), None), budget)
            for j in frames]
    reference = _reference(robot, frames, variables, mats)
    for backward in (False, True):
        budget.check_time(what)
        registry = _Registry()
        stages = _stages(method, robot, frames, variables, mats, use, registry, backward)
        solver = _Solver(variables, dict(reference))
        for P, definition in registry.definition.items():
            solver.reference[P] = solver.number(definition)
        # a joint no used element of U0 depends on stays free: an input (guide §2.3.4)
        present: set[sympy.Symbol] = set()
        for pool, _ in stages:
            for eq in pool:
                present |= eq.symbols("full")
        for var in variables:
            if not var.symbols & present:
                solver.steps.append(_Step(var, "free", (), "free (no equation)", ""))
                solver.known.add(var.j)
        try:
            for pool, targets in stages:
                solver.solve(pool, targets, budget, what)
            return solver, registry
        except IGMError:
            if backward or use != "snaP":
                raise
    raise AssertionError("unreachable: the backward pass returns or raises")


def igm(robot: Robot, method: str = "paul", n: int | None = None, *,
        use: str | None = None, budget: Budget | None = None) -> IGMModel:
    """The inverse geometric model of the chain from the base to frame n.

    Parameters
    ----------
    robot : Robot
    method : {"paul", "pieper", "numeric"}
        Paul's method (guide §2.3.3, equation types of table 2.1), Pieper's (§2.3.6:
        spherical wrist or three prismatic joints), or damped least squares on the DGM.
    n : int, optional
        The terminal frame (default: the first terminal frame).  Fixed frames (σ = 2) on
        the chain, an end effector after the wrist included, are taken into account.
    use : str, optional
        The columns of U0 the solution must satisfy (guide §2.3.5): letters of ``"snaP"``;
        default ``"snaP"`` for six joints or more, ``"aP"`` for five, ``"P"`` below.
    budget : Budget, optional
        The work allowed to the closed forms (default ``Budget()``: see
        :mod:`symoro.core.budget`).

    Returns
    -------
    IGMModel
        Closed forms: ``result`` is m × n (every solution branch, row by row, for the
        joints ``model.joints``), inputs the pose ``sx … Pz`` and the robot's parameters;
        ``model.steps`` lists how each joint was solved.  ``model.solutions(T, values)``
        evaluates them for a numeric pose.

    Raises
    ------
    IGMError
        When the method finds no closed form (a general 6R robot): use ``"numeric"``.
    BudgetError
        When an expansion would exceed the budget (a parameter such as
        ``(1 + sqrt(2))**(10**6)``), before it is made, or the time budget is spent: give
        numeric values (``robot.subs(values)``) or use ``"numeric"``.

    Examples
    --------
    >>> import symoro as sm
    >>> model = sm.igm(sm.robots.load("stanford"))
    >>> model.result.shape                  # every solution branch: eight, of six joints
    (8, 6)
    >>> model.steps[2]                      # the prismatic joint 3, by an equation of type 1
    (3, 'type 1', 'U2[2,4]')
    """
    n, frames, variables, use = _request(robot, method, n, use)
    joints = tuple(v.j for v in variables)
    if method == "numeric":
        return _numeric_igm(robot, n, joints, use)
    budget = Budget() if budget is None else budget
    solver, registry = _solve_paul(robot, method, frames, variables, use, budget)
    es, result = _instantiate(robot, solver.steps, variables, registry)
    title = {"paul": "Paul's method", "pieper": "Pieper's method"}[method]
    model = es.model("igm", result, robot=robot,
                     title=f"Inverse geometric model of {robot.name} ({title}, 0T{n} = U0)"
                     ).pruned()
    fields = {f.name: getattr(model, f.name) for f in dataclasses.fields(Model)}
    steps = tuple((s.var.j, s.label, s.where) for s in solver.steps)
    return IGMModel(**fields, joints=joints, method=method, frame=n, use=use, steps=steps)
