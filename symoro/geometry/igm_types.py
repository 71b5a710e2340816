"""The equation types of the inverse geometric model [pau] and their solutions (guide §2.3.3).

The equations of :mod:`symoro.geometry.igm_equations` are scanned for the types of guide
table 2.1, detected from the form of the equation (``_Solver``):

- type 1: ``X r = Y`` (a prismatic joint); a quadratic in r is Pieper's type 2 (table 2.2);
- type 2: ``X sin θ + Y cos θ = Z`` — two solutions (types 9 and 10 are its cases);
- type 3: two equations linear in ``cos θ, sin θ`` — one solution ``atan2``;
- types 4-8: two equations in two unknowns: one is eliminated with ``cos² + sin² = 1``,
  which leaves a type 2 (or a quadratic) in the other.

A reference configuration (numbers for every symbol, made by
:mod:`symoro.geometry.igm_methods`) rejects the formulas that degenerate.  Each solved joint
is a ``_Step``; ``_formulas`` writes the solutions of one step (guide §2.3.3, the formulas
of table 2.1) and ``_instantiate`` writes every branch of every step into an equation
system: a type 2 doubles the number of branches.

Examples
--------
>>> import sympy
>>> from symoro.geometry.igm_types import _evaluate
>>> x, y = sympy.symbols("x y")
>>> _evaluate(x * sympy.cos(y) + 2, {x: 3.0, y: 0.0})
5.0
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from typing import Any, Callable, Mapping, Sequence

import numpy as np
import sympy

from symoro.core.budget import Budget
from symoro.core.equations import EquationSystem, new_system
from symoro.core.ops import count_ops
from symoro.core.trig import lower_degree, reduce_pythagorean
from symoro.geometry.igm_equations import POSE_NAMES, _Equation, _Registry, _Var
from symoro.robot import Robot

__all__ = ["IGMError"]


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


# its public home (the API reference, tracebacks, pickles) is the module of igm()
IGMError.__module__ = "symoro.geometry.igm"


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


# -- the solutions, written branch by branch --------------------------------------------

def _joint_name(robot: Robot, j: int) -> str:
    """The name of the variable of joint j, a moving joint of the chain."""
    q = robot.frame(j).q
    if q is None:  # the chain's joints are moving ones: never a fixed frame here
        raise AssertionError(f"{robot.name}: frame {j} has no joint variable")
    return q.name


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
