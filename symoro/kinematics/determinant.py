"""Determinant [det], singular configurations and inverse of the Jacobian (guide §2.4.4, §2.9.2).

The determinant does not depend on the projection and intermediate frames (the matrices of
eq. 2.24 have determinant 1), so it is computed from the simplest one, ``iJn,j`` with
``i = p``, ``j = p + 1`` (p = half the joints, guide §2.4.4): for a robot with a spherical
wrist ``3J6,4`` is block triangular (eq. 2.46).  The matrix is brought to block-triangular
form by permuting rows and columns (a maximum matching, then the strongly connected
components of its graph), each block's determinant is expanded in the ``Cj, Sj`` of the
joints, reduced by ``C² + S² = 1``, factored, and the factors are folded back into angle
sums (``C2 C3 - S2 S3 = C23``) — targeted rules, never a global ``simplify``.  The
non-constant factors are the singular configurations (:func:`singularities`).

The inverse (:func:`inverse_jacobian`) follows the same blocks (eq. 2.47 generalised):
``x_b = D_b^-1 (y_b - Σ J_b,b' x_b')``, each block of size three at most inverted by its
adjugate; a Jacobian without such a structure gets a clear error pointing to the numeric
path.

Examples
--------
>>> import symoro as sm
>>> det = sm.jacobian_determinant(sm.robots.load("rx90"))
>>> det.result
Matrix([[DETJ]])
>>> [str(f) for f in singularities(sm.robots.load("rx90"))]
['cos(th3)', 'sin(th5)', 'D3*cos(th2) - RL4*sin(th2 + th3)']
"""

from __future__ import annotations

import itertools
from typing import Sequence

import sympy

from symoro.core.budget import Budget
from symoro.core.equations import EquationSystem, new_system
from symoro.core.model import Model
from symoro.core.ops import count_ops
from symoro.core.trig import reduce_pythagorean
from symoro.kinematics.jacobian import default_frames, jacobian_columns
from symoro.robot import Robot

__all__ = ["jacobian_determinant", "singularities", "inverse_jacobian",
           "jacobian_matrix", "block_triangular", "simplest_frames", "leibniz_terms"]

_MAX_BLOCK = 3


def simplest_frames(robot: Robot, n: int | None = None) -> tuple[int, int, int]:
    """``(n, i, j)`` of the simplest Jacobian: i = p-th, j = (p+1)-th joint frame of the
    chain, p = half the number of its joints (guide §2.4.4: 3J6,4 for six joints)."""
    n = robot.terminal_frames[0] if n is None else int(n)
    joints = [k for k in robot.chain(n) if not robot.frame(k).is_fixed]
    p = len(joints) // 2
    if p == 0:
        return n, n, n
    return n, joints[p - 1], joints[p]


# -- block-triangular form ---------------------------------------------------------------

def block_triangular(pattern: Sequence[Sequence[bool]],
                     ) -> list[tuple[list[int], list[int]]] | None:
    """Row and column sets of the diagonal blocks of a square pattern, dependencies first.

    ``pattern[r][c]`` is True for a structural non-zero.  With the rows and columns of the
    blocks taken in the order returned, the matrix is block lower-triangular.  None when
    the pattern is structurally singular (no perfect matching).

    >>> block_triangular([[True, False], [True, True]])
    [([0], [0]), ([1], [1])]
    """
    row_of_column = _perfect_matching(pattern)
    if row_of_column is None:
        return None
    size = len(pattern)
    # column c depends on column c2 when the row matched to c has an entry in c2
    edges = {c: [c2 for c2 in range(size) if c2 != c and pattern[row_of_column[c]][c2]]
             for c in range(size)}
    return [([row_of_column[k] for k in columns], columns)
            for columns in _strong_components(edges)]


def _perfect_matching(pattern: Sequence[Sequence[bool]]) -> list[int] | None:
    """The row matched to each column (augmenting paths), None when there is none."""
    size = len(pattern)
    row_of_column = [-1] * size

    def augment(r: int, seen: set[int]) -> bool:
        for c in range(size):
            if pattern[r][c] and c not in seen:
                seen.add(c)
                if row_of_column[c] < 0 or augment(row_of_column[c], seen):
                    row_of_column[c] = r
                    return True
        return False

    for r in range(size):
        if not augment(r, set()):
            return None
    return row_of_column


def _strong_components(edges: dict[int, list[int]]) -> list[list[int]]:
    """Tarjan's strongly connected components, each after those it reaches (sorted)."""
    index: dict[int, int] = {}
    low: dict[int, int] = {}
    stack: list[int] = []
    on_stack: set[int] = set()
    components: list[list[int]] = []
    counter = itertools.count()

    def connect(c: int) -> None:
        index[c] = low[c] = next(counter)
        stack.append(c)
        on_stack.add(c)
        for c2 in edges[c]:
            if c2 not in index:
                connect(c2)
                low[c] = min(low[c], low[c2])
            elif c2 in on_stack:
                low[c] = min(low[c], index[c2])
        if low[c] == index[c]:
            component = []
            while True:
                top = stack.pop()
                on_stack.discard(top)
                component.append(top)
                if top == c:
                    break
            components.append(sorted(component))

    for c in sorted(edges):
        if c not in index:
            connect(c)
    return components


def _parity(order: Sequence[int]) -> int:
    order = list(order)
    sign = 1
    for a in range(len(order)):
        for b in range(a + 1, len(order)):
            if order[a] > order[b]:
                sign = -sign
    return sign


# -- expressions in the C, S of the joints -----------------------------------------------

def _trig_symbols(es: EquationSystem) -> dict[sympy.Symbol, sympy.Expr]:
    return {s: rhs for s, rhs in es.equations if isinstance(rhs, (sympy.cos, sympy.sin))}


def _expanded(es: EquationSystem, M: sympy.Matrix, budget: Budget, name: str,
              ) -> sympy.Matrix:
    """Entries with every intermediate variable but the C/S names substituted back.

    Each entry's expansion is sized first: a parameter like ``(1 + sqrt(2))**(10**6)``
    is refused here, before SymPy builds its million terms."""
    definitions = dict(es.equations)
    trig = _trig_symbols(es)
    memo: dict[sympy.Symbol, sympy.Expr] = {}

    def value(s: sympy.Symbol) -> sympy.Expr:
        if s not in memo:
            memo[s] = substitute(definitions[s])
        return memo[s]

    def substitute(expr: sympy.Expr) -> sympy.Expr:
        inner = {s for s in expr.free_symbols if s in definitions and s not in trig}
        return expr.xreplace({s: value(s) for s in inner}) if inner else expr

    what = f"{name}: an element of the Jacobian"
    return M.applyfunc(lambda x: budget.expand(substitute(x), what))


class _Trig:
    """Rewriting rules between angle-sum names and the names of single angles."""

    def __init__(self, es: EquationSystem, budget: Budget, name: str):
        self.es = es
        self.budget = budget
        self.names = _trig_symbols(es)
        self.what = f"{name}: the determinant of the Jacobian"

    def expand(self, expr: sympy.Expr) -> sympy.Expr:
        return self.budget.expand(expr, self.what)

    def _name(self, expr: sympy.Expr) -> sympy.Expr:
        return self.es.trig(expr)

    def to_single(self, expr: sympy.Expr) -> sympy.Expr:
        """C23 -> C2 C3 - S2 S3 for every name of a sum of angles."""
        mapping = {}
        for s in expr.free_symbols:
            rhs = self.names.get(s)
            if rhs is not None and len(sympy.Add.make_args(rhs.args[0])) > 1:
                mapping[s] = self._name(sympy.expand_trig(rhs))
        if not mapping:
            return expr
        self.names = _trig_symbols(self.es)
        return self.expand(expr.xreplace(mapping))

    def pairs(self, expr: sympy.Expr) -> list[tuple[sympy.Symbol, sympy.Symbol, sympy.Expr]]:
        """(C, S, angle) of the single angles whose names appear in expr."""
        self.names = _trig_symbols(self.es)
        cosines = {rhs.args[0]: s for s, rhs in self.names.items()
                   if isinstance(rhs, sympy.cos) and s in expr.free_symbols}
        sines = {rhs.args[0]: s for s, rhs in self.names.items()
                 if isinstance(rhs, sympy.sin) and s in expr.free_symbols}
        out = []
        for angle, C in cosines.items():
            if angle in sines and len(sympy.Add.make_args(angle)) == 1:
                out.append((C, sines[angle], angle))
        return out

    def fold(self, expr: sympy.Expr) -> sympy.Expr:
        """C_a C_b - S_a S_b -> C_ab and S_a C_b + C_a S_b -> S_ab where it shortens."""
        best = self.expand(expr)
        improved = True
        while improved:
            improved = False
            self.budget.check_time(self.what)
            pairs = self.pairs(best)
            for (Ca, Sa, a), (Cb, Sb, b) in itertools.combinations(pairs, 2):
                Cab = self._name(sympy.cos(a + b))
                Sab = self._name(sympy.sin(a + b))
                for pattern, replacement in ((Ca * Cb, Cab + Sa * Sb),
                                             (Sa * Cb, Sab - Ca * Sb),
                                             (Ca * Sb, Sab - Sa * Cb)):
                    candidate = self.expand(best.subs(pattern, replacement))
                    if count_ops(candidate).total < count_ops(best).total:
                        best, improved = candidate, True
            self.names = _trig_symbols(self.es)
        return best

    def reduce(self, expr: sympy.Expr) -> sympy.Expr:
        expr = self.expand(expr)
        return reduce_pythagorean(expr, [(C, S) for C, S, _ in self.pairs(expr)])


def leibniz_terms(M: sympy.Matrix) -> int:
    """The number of terms of the determinant of M expanded by Leibniz's rule, before
    anything cancels: the permanent of the matrix of the entries' numbers of terms.

    Ryser's formula, ``2^n n`` products for an n × n matrix (n ≤ 7 here, in microseconds).

    >>> import sympy
    >>> a, b = sympy.symbols("a b")
    >>> leibniz_terms(sympy.Matrix([[a + b, 1], [a, a + b + 1]]))
    7
    """
    n = M.rows
    counts = [[0 if M[r, c] == 0 else len(sympy.Add.make_args(M[r, c])) for c in range(n)]
              for r in range(n)]
    total = 0
    for subset in range(1, 1 << n):
        columns = [c for c in range(n) if subset >> c & 1]
        product = 1
        for r in range(n):
            product *= sum(counts[r][c] for c in columns)
            if not product:
                break
        total += (-1) ** (n - len(columns)) * product
    return total


def _block_det(M: sympy.Matrix, trig: _Trig) -> sympy.Expr:
    """The expanded determinant of a block, sized before it is built and expanded.

    The Leibniz count is checked first, because Berkowitz's form alone takes seconds to
    build for a general 7R's ``det(J Jᵀ)`` (4·10^11 Leibniz terms); Berkowitz's division-
    free form, a tree of products of sums, is then sized again before it is expanded (a
    general 5R: 5·10^4 Leibniz terms, about 8·10^7 for the tree)."""
    trig.budget.check_time(trig.what)
    trig.budget.check_count(leibniz_terms(M), trig.what)
    return trig.expand(M.det(method="berkowitz"))


def _factors(expr: sympy.Expr, trig: _Trig) -> tuple[sympy.Expr, list[tuple[sympy.Expr, int]]]:
    """Constant coefficient and (factor, multiplicity) of a determinant, simplified."""
    expr = trig.reduce(trig.to_single(expr))
    if expr == 0:
        return sympy.Integer(0), []
    coefficient, factors = sympy.factor_list(expr)
    out = []
    for factor, multiplicity in factors:
        trig.budget.check_time(trig.what)
        factor = trig.fold(trig.reduce(factor))
        out.append((factor, multiplicity))
    return coefficient, out


def _square(robot: Robot, n: int | None, i: int | None, j: int | None,
            rows: Sequence[int] | None, columns: Sequence[int] | None,
            ) -> tuple[EquationSystem, sympy.Matrix, tuple[int, int, int], list[int]]:
    if i is None and j is None:
        n, i, j = simplest_frames(robot, n)
    n, i, j = default_frames(robot, n, i, j)
    es = new_system(robot)
    J = jacobian_columns(robot, es, n, i, j)
    chain = [k for k in robot.chain(n) if not robot.frame(k).is_fixed]
    columns = list(columns) if columns is not None else chain
    rows = list(rows) if rows is not None else list(range(1, 7))
    bad = [c for c in columns if not 1 <= c <= robot.nj]
    if bad or any(not 1 <= r <= 6 for r in rows):
        raise ValueError(f"{robot.name}: rows are 1..6 and columns joints 1..{robot.nj}")
    return es, J[[r - 1 for r in rows], [c - 1 for c in columns]], (n, i, j), columns


def _determinant(robot: Robot, n, i, j, rows, columns, budget: Budget | None):
    budget = Budget() if budget is None else budget
    es, J, frames, columns = _square(robot, n, i, j, rows, columns)
    trig = _Trig(es, budget, robot.name)
    M = _expanded(es, J, budget, robot.name)
    if M.rows != M.cols:  # SYMORO: det(J Jᵀ) of a matrix that is not square
        M = (M * M.T if M.rows < M.cols else M.T * M).applyfunc(trig.expand)
        blocks = None
    else:
        blocks = block_triangular([[M[r, c] != 0 for c in range(M.cols)]
                                   for r in range(M.rows)])
        if blocks is None:  # structurally singular: zero whatever the configuration
            return es, trig, sympy.Integer(0), [], frames
    if blocks is None:
        blocks = [(list(range(M.rows)), list(range(M.cols)))]
    sign = _parity([r for rs, _ in blocks for r in rs]) * _parity(
        [c for _, cs in blocks for c in cs])
    coefficient = sympy.Integer(sign)
    merged: dict[sympy.Expr, int] = {}
    for rs, cs in blocks:
        c, fs = _factors(_block_det(M[rs, cs], trig), trig)
        coefficient *= c
        for factor, multiplicity in fs:  # the same factor from two blocks: one power
            if -factor in merged:
                factor, coefficient = -factor, coefficient * (-1) ** multiplicity
            merged[factor] = merged.get(factor, 0) + multiplicity
    factors = sorted(merged.items(), key=lambda item: (count_ops(item[0]).total,
                                                        sympy.default_sort_key(item[0])))
    return es, trig, coefficient, factors, frames


def jacobian_matrix(robot: Robot, n: int | None = None, i: int | None = None,
                    j: int | None = None, *, budget: Budget | None = None) -> sympy.Matrix:
    """iJn,j as one SymPy matrix of the ``Cj, Sj`` of the joints, for reading (6 × NJ).

    Every element is expanded, reduced by ``C² + S² = 1`` and folded into angle sums where
    that shortens it (the same targeted rules as the determinant); the names ``C23``… stand
    for ``cos(θ2 + θ3)``….  For computing, use :func:`symoro.jacobian`'s model.  ``budget``
    bounds the work as in :func:`jacobian_determinant`.

    >>> import symoro as sm
    >>> jacobian_matrix(sm.robots.load("rx90"), 6, 3, 4)[:3, :3]
    Matrix([
    [                 0, D3*S3 - RL4, -RL4],
    [                 0,       C3*D3,    0],
    [-C2*D3 + RL4*S23,           0,    0]])
    """
    n, i, j = default_frames(robot, n, i, j)
    budget = Budget() if budget is None else budget
    es = new_system(robot)
    trig = _Trig(es, budget, robot.name)
    M = _expanded(es, jacobian_columns(robot, es, n, i, j), budget, robot.name)
    return M.applyfunc(lambda x: trig.fold(trig.reduce(trig.to_single(x))))


def _depends_on_joints(robot: Robot, trig: _Trig, factor: sympy.Expr) -> bool:
    joints = {q for q in robot.joint_variables if q is not None}
    for s in factor.free_symbols:
        rhs = trig.names.get(s)
        if (rhs is not None and rhs.free_symbols & joints) or s in joints:
            return True
    return False


def jacobian_determinant(robot: Robot, n: int | None = None, i: int | None = None,
                         j: int | None = None, *, rows: Sequence[int] | None = None,
                         columns: Sequence[int] | None = None,
                         budget: Budget | None = None) -> Model:
    """The determinant of the Jacobian, in factored form [det] (guide §2.9.4, §5.6.2).

    Parameters
    ----------
    n, i, j : int, optional
        Terminal, projection and intermediate frames (default: n the first terminal frame,
        i and j those of :func:`simplest_frames`; the value does not depend on i and j).
    rows, columns : sequence of int, optional
        Rows (1-6: V then ω) and joints kept (default: every row, the joints of the chain);
        when the selection is not square the determinant of ``J Jᵀ`` (or ``Jᵀ J``, the
        smaller) is given, as SYMORO does.
    budget : Budget, optional
        The work allowed (default ``Budget()``: :data:`symoro.core.budget.MAX_TERMS` terms
        per expansion, :data:`symoro.core.budget.MAX_SECONDS` seconds in all).

    Returns
    -------
    Model
        Outputs ``DJ1, DJ2…`` (the factors depending on the joints) and ``DETJ``, the
        product with the constant coefficient; ``result`` is ``[[DETJ]]``.

    Raises
    ------
    BudgetError
        When an expansion would exceed the budget (a general 5R or 7R with symbolic
        lengths: ``det(J Jᵀ)`` of about 10^8 terms), before it is made: give numeric values
        (``robot.subs(values)``), ask for fewer rows or columns, or compute
        ``numpy.linalg.det`` of ``sm.jacobian(robot, n, i, j).numeric(values)``.

    Examples
    --------
    >>> import symoro as sm
    >>> model = sm.jacobian_determinant(sm.robots.load("rx90"))
    >>> model.outputs
    (DJ1, DJ2, DJ3, DETJ)
    >>> model.equations[-1]                 # the constant D3 RL4 times the three factors
    (DETJ, D3*DJ1*DJ2*DJ3*RL4)
    """
    es, trig, coefficient, factors, (n, i, j) = _determinant(robot, n, i, j, rows, columns,
                                                             budget)
    product = coefficient
    k = 0
    for factor, multiplicity in factors:
        if _depends_on_joints(robot, trig, factor):
            k += 1
            factor = es.output(f"DJ{k}", factor)
        product *= factor ** multiplicity
    det = es.output("DETJ", product)
    return es.model("det", sympy.Matrix([[det]]), robot=robot,
                    title=f"Determinant of the Jacobian {i}J{n},{j} of {robot.name}").pruned()


def singularities(robot: Robot, n: int | None = None, i: int | None = None,
                  j: int | None = None, *, rows: Sequence[int] | None = None,
                  columns: Sequence[int] | None = None,
                  budget: Budget | None = None) -> list[sympy.Expr]:
    """The factors of the Jacobian's determinant that depend on the joints.

    Each is an expression of the joint variables (``sin(th5)``…): the robot is singular
    where one of them vanishes.  Constant factors (lengths, signs) are left out.  The
    arguments and the :class:`~symoro.core.budget.BudgetError` are those of
    :func:`jacobian_determinant`.

    Examples
    --------
    >>> import symoro as sm
    >>> sm.singularities(sm.robots.load("rx90"))    # the elbow, the wrist and the shoulder
    [cos(th3), sin(th5), D3*cos(th2) - RL4*sin(th2 + th3)]
    """
    _, trig, _, factors, _ = _determinant(robot, n, i, j, rows, columns, budget)
    out = []
    for factor, _ in factors:
        if _depends_on_joints(robot, trig, factor):
            out.append(factor.xreplace({s: trig.names[s] for s in factor.free_symbols
                                        if s in trig.names}))
    return out


def _inverse_block(es: EquationSystem, D: sympy.Matrix, tag: str) -> sympy.Matrix:
    """The inverse of a block of size ≤ 3, its determinant and adjugate named."""
    if D.rows == 1:
        return sympy.Matrix([[es.assign(f"JD{tag}", 1 / D[0, 0])]])
    det = es.assign(f"DJ{tag}", sympy.expand(D.det(method="berkowitz")))
    inverse_det = es.assign(f"IDJ{tag}", 1 / det)
    adjugate = D.adjugate()
    return sympy.Matrix(D.rows, D.cols, lambda r, c: es.assign(
        f"JA{tag}_{r + 1}{c + 1}", inverse_det * sympy.expand(adjugate[r, c])))


def inverse_jacobian(robot: Robot, n: int | None = None, i: int | None = None,
                     j: int | None = None) -> Model:
    """The inverse of the square Jacobian iJn,j in customised form (guide §2.9.2, eq. 2.47).

    Defaults: n the first terminal frame, i and j of :func:`simplest_frames` (``3J6,4`` for
    a six-joint robot).  Then ``q̇ = iJn,j^-1 · iẊj`` with ``iẊj`` the velocity of the point
    at Oj and the angular velocity, in frame i (eq. 2.43–2.45).

    Returns
    -------
    Model
        ``result`` is the m × 6 inverse, rows the joints of the chain, outputs
        ``JI{joint}_{row}``.

    Raises
    ------
    ValueError
        When the chain does not have six joints, or the Jacobian has no block-triangular
        form with blocks of size three at most (its symbolic inverse would be large): then
        invert ``jacobian(robot, n, i, j).numeric(values)`` numerically instead.

    Examples
    --------
    >>> import symoro as sm
    >>> model = sm.inverse_jacobian(sm.robots.load("rx90"))       # the inverse of 3J6,4
    >>> model.result.shape, model.result[:3, 3:].is_zero_matrix    # q̇1…q̇3: from V of O4 alone
    ((6, 6), True)
    >>> model.outputs[:3]
    (JI1_3, JI2_2, JI3_1)
    """
    if i is None and j is None:
        n, i, j = simplest_frames(robot, n)
    es, J, (n, i, j), columns = _square(robot, n, i, j, None, None)
    if J.rows != J.cols:
        raise ValueError(f"{robot.name}: the Jacobian {i}J{n},{j} is {J.rows} x {J.cols}, not "
                         "square: use numpy.linalg.pinv(sm.jacobian(robot, n, i, j)"
                         ".numeric(values)[:, columns]) numerically")
    blocks = block_triangular([[J[r, c] != 0 for c in range(J.cols)] for r in range(J.rows)])
    if blocks is None:
        raise ValueError(f"{robot.name}: the Jacobian {i}J{n},{j} is singular everywhere")
    largest = max(len(cs) for _, cs in blocks)
    if largest > _MAX_BLOCK:
        raise ValueError(f"{robot.name}: the Jacobian {i}J{n},{j} has a {largest} x {largest} "
                         "block: its symbolic inverse is not small; invert "
                         "sm.jacobian(robot, n, i, j).numeric(values) with numpy.linalg.solve "
                         "instead")
    X = sympy.zeros(J.cols, J.rows)      # x = X y: rows joints, columns task components
    solved: list[int] = []
    for b, (rs, cs) in enumerate(blocks, start=1):
        right = sympy.zeros(len(rs), J.rows)
        for k, r in enumerate(rs):
            right[k, r] = 1
            for c in solved:
                if J[r, c] != 0:
                    right[k, :] -= J[r, c] * X[c, :]
        right = right.applyfunc(lambda x, b=b: es.assign(f"JR{b}", sympy.expand(x)))
        D_inv = _inverse_block(es, J[rs, cs], str(b))
        block = (D_inv * right).applyfunc(sympy.expand)
        for k, c in enumerate(cs):
            X[c, :] = block[k, :]
        solved.extend(cs)
    result = sympy.Matrix(len(columns), J.rows, lambda r, c: es.output(
        f"JI{columns[r]}_{c + 1}", X[r, c]))
    return es.model("ijac", result, robot=robot,
                    title=f"Inverse of the Jacobian {i}J{n},{j} of {robot.name}").pruned()
