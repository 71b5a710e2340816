"""The Lagrange form of the dynamic model: A(q), C(q, q̇) and Q(q) [lag].

Guide §3.3 (eqs. 3.3–3.8, 3.19) and Appendix 4.2; paper eq. (2)::

    Γ = A(q) q̈ + C(q, q̇) q̇ + Q(q)     (friction and external wrenches aside)

- A, the matrix of the kinetic energy ``E = ½ q̇ᵀ A q̇``, by the generalised (composite) links
  of guide §3.6.1, the rotor inertias on its diagonal (§3.3.2.4) — the method of Appendix 4.2;
- U, the potential energy (eq. 3.19): ``U = −gᵀ Σj (Mj 0Pj + 0Rj jMSj) = −gᵀ 0MS+``, the
  first moment of the whole robot about O0 (the composite link 0), with ``g = G − VP0`` for
  an accelerated base; plus ``½ kj (qj − qrj)²`` for a flexible joint (§3.3.2.5, qrj = 0);
- ``Q = ∂U/∂q`` (eq. 3.8), and the Christoffel form of the Coriolis and centrifugal matrix::

      cijk = ½ (∂Aij/∂qk + ∂Aik/∂qj − ∂Ajk/∂qi),   Cij = Σk cijk q̇k
           = ½ (Ȧij + Dij − Dji),   Ȧij = Σk ∂Aij/∂qk q̇k,   Dij = Σk ∂Aik/∂qj q̇k

  so that ``C q̇ = B q̇q̇ + C' q̇²`` of eq. (3.5) and ``Ȧ − 2C = Dᵀ − D`` is skew-symmetric
  (guide §3.3.3, property 3).

The derivatives are taken on the customised equations themselves (forward differentiation of
each equation in order, :func:`differentiate`): every derivative is one more named equation,
so no expression grows; ``∂ cos θj / ∂θj = −Sj`` reuses the sines already named.

Examples
--------
>>> import symoro as sm
>>> model = sm.lagrange(sm.Robot.serial(2, d=[0, 1]))
>>> model.result.shape                        # [A | C | Q]
(2, 5)
>>> [s.name for s in model.outputs][:3]
['A11', 'A22', 'A12']
"""

from __future__ import annotations

from typing import Iterable, Mapping, Sequence

import sympy

from symoro.core.equations import EquationSystem, new_system
from symoro.core.frames import FrameGeometry
from symoro.core.model import Model
from symoro.dynamics.flexible import flexible_joints
from symoro.dynamics.inertia import composite_links, inertia_entries, transfer
from symoro.dynamics.tree import tree_children, tree_links
from symoro.robot import Robot, indexed_name

__all__ = ["lagrange", "refusal", "differentiate", "potential_energy", "MAX_JOINTS"]

ZERO = sympy.Integer(0)
#: The Christoffel symbols are n³ and their derivatives n passes over A: beyond this many
#: joints the model takes minutes (12 joints: about 3,000 equations in 8 s), and the
#: Newton–Euler models give the same torques at a cost linear in n.
MAX_JOINTS = 12


def differentiate(es: EquationSystem, equations: Iterable[tuple[sympy.Symbol, sympy.Expr]],
                  variable: sympy.Symbol, tag: str,
                  seed: Mapping[sympy.Symbol, sympy.Expr] | None = None,
                  ) -> dict[sympy.Symbol, sympy.Expr]:
    """∂x/∂variable for every x defined by ``equations`` (in order) that depends on it.

    Forward mode: ``dx = Σ_s ∂rhs/∂s · ds`` over the symbols s of x's right-hand side that
    depend on the variable, each derivative written into ``es`` as ``{x}_d{tag}`` (cosines
    and sines renamed to the ``C``, ``S`` already defined).  Returns the non-zero ones,
    the variable itself included (``seed`` gives other known derivatives).

    >>> th = sympy.Symbol("th1", real=True)
    >>> es = EquationSystem({th: 1})
    >>> c = es.assign("C1", sympy.cos(th)); s = es.assign("S1", sympy.sin(th))
    >>> x = es.assign("X", c * s)
    >>> differentiate(es, list(es.equations), th, "1")[x]
    X_d1
    >>> es.equations[-1]
    (X_d1, C1**2 - S1**2)
    """
    d: dict[sympy.Symbol, sympy.Expr] = {variable: sympy.Integer(1)}
    d.update(seed or {})
    for symbol, rhs in equations:
        deps = [s for s in rhs.free_symbols if s in d]
        if not deps:
            continue
        value = sum((sympy.diff(rhs, s) * d[s] for s in sorted(deps, key=lambda s: s.name)),
                    ZERO)
        value = es.trig(value)
        if value != 0:
            d[symbol] = es.assign(f"{symbol.name}_d{tag}", value)
    return d


def potential_energy(es: EquationSystem, robot: Robot) -> sympy.Expr:
    """U of guide eq. (3.19) from the composite links, plus the elastic energy (§3.3.2.5)."""
    geometry = {j: FrameGeometry(es, robot, j) for j in tree_links(robot)}
    composite = composite_links(es, robot, geometry)
    MS = sympy.zeros(3, 1)
    for k in tree_children(robot, 0):
        MS = MS + transfer(es, geometry[k], composite[k]).MS
    MS = es.assign_vector("MSP", 0, MS)
    g = robot.gravity - sympy.Matrix(robot.VP0)
    U = -sum((g[c] * MS[c] for c in range(3)), ZERO)
    for j in flexible_joints(robot):
        q = robot.frame(j).q
        assert q is not None
        U = U + robot.joint(j).k * q * q / 2
    return U


def refusal(robot: Robot, *, tree: bool = False) -> str | None:
    """Why :func:`lagrange` does not model ``robot``, or None when it does: the one
    statement of the robots it applies to (the model registry asks it too).

    Examples
    --------
    >>> import symoro as sm
    >>> refusal(sm.robots.load("rx90")) is None
    True
    >>> refusal(sm.robots.load("sr400"))
    'SR400: lagrange gives the coefficients of the equivalent tree ... tree=True, ...'
    """
    if robot.has_moving_base:
        return (f"{robot.name}: lagrange is the model of a fixed base (for a floating base: "
                f"inertia_matrix(robot, tree=True), ccg(robot, tree=True))")
    if robot.n_loops and not tree:
        return (f"{robot.name}: lagrange gives the coefficients of the equivalent tree of a "
                f"closed-loop robot (guide Appendix 4.2.4): ask for them with tree=True, or "
                f"use inertia_matrix and ccg, projected on the active joints")
    if any(w != 0 for w in (*robot.W0, *robot.WP0)):
        return f"{robot.name}: lagrange needs a base that does not rotate (W0 = WP0 = 0)"
    n = len(robot.moving_joints)
    if n > MAX_JOINTS:
        return (f"{robot.name}: the Lagrange model of {n} joints would take minutes (its "
                f"cost grows as n⁴; at most {MAX_JOINTS} joints): use inertia_matrix and "
                f"ccg, or idm")
    return None


def lagrange(robot: Robot, *, tree: bool = False) -> Model:
    """A(q), the Christoffel matrix C(q, q̇) and Q(q) of ``Γ = A q̈ + C q̇ + Q`` [lag].

    Parameters
    ----------
    robot : Robot
        A fixed-base chain or tree (for a closed-loop robot, ``tree=True`` gives the
        coefficients of its equivalent tree).
    tree : bool

    Returns
    -------
    Model
        Outputs ``Aij`` (i ≤ j), ``Cij`` (every i, j), ``Qi`` over the moving joints and the
        potential energy ``U``; ``result`` is the n × (2n + 1) matrix ``[A | C | Q]``.
        Friction and external wrenches are not part of it: with them zero,
        ``A q̈ + C q̇ + Q`` is the inverse dynamic model.

    Examples
    --------
    >>> import symoro as sm
    >>> model = sm.lagrange(sm.Robot.serial(1))        # one link turning about z0 ∥ g
    >>> [(s.name, rhs) for s, rhs in model.equations if s.name in ("A11", "C11", "Q1")]
    [('A11', IA1 + ZZ1)]
    """
    reason = refusal(robot, tree=tree)
    if reason is not None:
        raise ValueError(reason)
    joints = list(robot.moving_joints)
    wide = robot.wide
    a_names = [indexed_name("A", i, j, wide=wide) for i in joints for j in joints]
    c_names = [indexed_name("C", i, j, wide=wide) for i in joints for j in joints]
    q_names = [indexed_name("Q", i, wide=wide) for i in joints]
    es = new_system(robot, outputs=(*a_names, *c_names, *q_names, "U"))
    A = inertia_entries(es, robot)            # outputs Aij, i <= j (zeros off the paths)
    U = es.assign("UP", potential_energy(es, robot))
    equations = list(es.equations)
    dA, Q = _gradients(es, robot, equations, A, U)
    C = _christoffel(es, robot, dA)
    Qv = sympy.Matrix([es.output(es.name("Q", j), Q[m]) for m, j in enumerate(joints)])
    es.output("U", U)
    result = sympy.Matrix.hstack(A, C, Qv)
    return es.model("lag", result, robot=robot,
                    title=f"Lagrange model (A, C, Q) of {robot.name}").pruned()


def _gradients(es: EquationSystem, robot: Robot,
               equations: Sequence[tuple[sympy.Symbol, sympy.Expr]], A: sympy.Matrix,
               U: sympy.Expr,
               ) -> tuple[dict[int, sympy.Matrix], list[sympy.Expr]]:
    """``∂A/∂qk`` and ``∂U/∂qk`` for each moving joint k, on the customised ``equations``."""
    joints = list(robot.moving_joints)
    n = len(joints)
    dA: dict[int, sympy.Matrix] = {}
    Q = []
    for k in joints:
        q = robot.frame(k).q
        d = differentiate(es, equations, q, str(k))
        dA[k] = sympy.Matrix(n, n, [_derivative(e, d, q) for e in A])
        Q.append(_derivative(U, d, q))
    return dA, Q


def _christoffel(es: EquationSystem, robot: Robot, dA: Mapping[int, sympy.Matrix],
                 ) -> sympy.Matrix:
    """The outputs ``Cij`` of ``C = (Ȧ + D − Dᵀ) / 2``, ``Dij = Σk ∂Aik/∂qj q̇k``, with
    ``Ȧ = Σk ∂A/∂qk q̇k`` (``ADij``, ``DAij`` in ``es``)."""
    joints = list(robot.moving_joints)
    n = len(joints)
    qp = {j: robot.joint(j).QP for j in joints}
    pos = {j: m for m, j in enumerate(joints)}
    Adot = sympy.zeros(n, n)
    D = sympy.zeros(n, n)
    for i in joints:
        for j in joints:
            if pos[j] >= pos[i]:
                value = sum((dA[k][pos[i], pos[j]] * qp[k] for k in joints), ZERO)
                Adot[pos[i], pos[j]] = Adot[pos[j], pos[i]] = es.assign(
                    es.name("AD", i, j), value)
            D[pos[i], pos[j]] = es.assign(es.name("DA", i, j), sum(
                (dA[j][pos[i], pos[k]] * qp[k] for k in joints), ZERO))
    return sympy.Matrix(n, n, lambda r, c: es.output(
        es.name("C", joints[r], joints[c]), (Adot[r, c] + D[r, c] - D[c, r]) / 2))


def _derivative(expr: sympy.Expr, d: Mapping[sympy.Symbol, sympy.Expr],
                variable: sympy.Symbol) -> sympy.Expr:
    """∂expr/∂variable for an expression of the differentiated equations' symbols."""
    return sum((sympy.diff(expr, s) * d[s] for s in expr.free_symbols if s in d), ZERO)
