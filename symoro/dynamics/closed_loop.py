"""Dynamic models of closed-loop robots, projected on the active joints (guide §4.3, §4.4).

The loops are cut at passive joints; the equivalent tree (links 1..NL) has the Newton–Euler
model Γ(q, q̇, q̈) of :mod:`symoro.dynamics.newton_euler`, in which the passive joint
velocities and accelerations are given by the kinematic constraints of the loops
(:func:`symoro.kinematics.kinematic_constraints`, guide eqs. 4.42–4.43)::

    q̇p = W q̇a,    q̈p = W q̈a + (velocity terms)

With ``G = ∂q̇/∂q̇a`` (identity rows for the active joints, rows of W for the passive ones of
the tree), the virtual work of the constraint forces vanishes, so that the torques of the
active joints are (eq. 4.40)::

    Γa = Gᵀ Γtree = Γa,tree + Wᵀ Γp,tree

and the loop's inertia matrix and velocity terms are (eqs. 4.48–4.49)::

    Ac = Gᵀ A G = Aaa + Aap W + Wᵀ Apa + Wᵀ App W
    Hc = Gᵀ Γtree(q, q̇, q̈ with q̈a = 0)

The direct dynamic model solves ``Ac q̈a = Γa − Hc`` by an LDLᵀ factorisation in customised
form (every element named; exact zeros of Ac propagate), never forming Ac⁻¹.

All these models need a *closed* configuration: the positions of the passive and cut joints
must satisfy the loop equations (e.g. :func:`symoro.geometry.loops.solve_loops`).  The cut
joints carry no link; their friction is not modelled.

Examples
--------
>>> import symoro as sm
>>> model = closed_loop_idm(sm.robots.load("sr400"))
>>> [s.name for s in model.outputs]
['GAM1', 'GAM2', 'GAM4', 'GAM5', 'GAM6', 'GAM7']
>>> {"QDP3", "GAM3"} & {s.name for s in model.inputs}
set()
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any, Mapping, Sequence

import sympy

from symoro.core.equations import EquationSystem, new_system
from symoro.core.model import Model
from symoro.deprecation import module_getattr
from symoro.dynamics import inertia
from symoro.dynamics.inertia import inertia_entries
from symoro.dynamics.newton_euler import NewtonEuler
from symoro.dynamics.tree import check_fixed_base
from symoro.kinematics.constraints import kinematic_constraints
from symoro.robot import Robot, indexed_name

__all__ = ["closed_loop_idm", "closed_loop_ccg", "closed_loop_inertia_matrix",
           "closed_loop_ddm", "tree_jacobian", "project",
           "projected_inertia"]

# moved in 0.2 to the composite-link module, which the other models use too
__getattr__ = module_getattr("symoro.dynamics.closed_loop", {
    "solve_symmetric": (lambda: inertia.solve_symmetric, "symoro.dynamics.inertia.solve_symmetric"),
})


def _constraints(robot: Robot) -> Model:
    if not robot.loops:
        raise ValueError(f"{robot.name}: no closed loop (use the tree models: idm, ddm…)")
    return kinematic_constraints(robot)


def tree_jacobian(robot: Robot, ckel: Model) -> dict[int, list[sympy.Expr]]:
    """G = ∂q̇/∂q̇a restricted to the moving joints of the tree, row by row (eq. 4.40).

    ``ckel`` is the model of :func:`symoro.kinematics.kinematic_constraints`: its ``result``
    is W (rows: the passive and cut joints, columns: ``robot.active_joints``).
    """
    active = list(robot.active_joints)
    dependent = list(robot.passive_joints)
    rows: dict[int, list[sympy.Expr]] = {}
    for j in robot.moving_joints:
        if j in active:
            rows[j] = [sympy.Integer(int(a == j)) for a in active]
        elif j in dependent:
            rows[j] = list(ckel.result[dependent.index(j), :])
        else:  # pragma: no cover - kinematic_constraints rejects such robots
            raise ValueError(f"{robot.name}: joint {j} is neither active nor determined by "
                             f"the loops")
    return rows


def _system(robot: Robot, ckel: Model, outputs: Sequence[str]) -> EquationSystem:
    es = new_system(robot, outputs=tuple(outputs))
    es.reserve(s.name for s, _ in ckel.equations)
    return es


def _assemble(name: str, title: str, robot: Robot, ckel: Model, es: EquationSystem,
              result: sympy.Matrix) -> Model:
    """The constraint equations followed by ours; ours that repeat one of theirs are dropped."""
    theirs = {rhs: s for s, rhs in ckel.equations}
    mapping: dict[sympy.Symbol, sympy.Symbol] = {}
    equations = list(ckel.equations)
    for symbol, rhs in es.equations:
        rhs = rhs.xreplace(mapping) if mapping else rhs
        same = theirs.get(rhs)
        if same is not None and symbol not in es.outputs:
            mapping[symbol] = same
            continue
        equations.append((symbol, rhs))
    model = Model(name=name, title=title, robot=robot, equations=tuple(equations),
                  outputs=tuple(es.outputs), constants=tuple(es.constants),
                  result=sympy.ImmutableMatrix(result.xreplace(mapping)))
    return model.pruned()


def _tree_torques(es: EquationSystem, robot: Robot, prefix: str) -> dict[int, sympy.Expr]:
    torques = NewtonEuler(es, robot).run()
    return {j: es.assign(es.name(prefix, j), value) for j, value in torques.items()}


def project(es: EquationSystem, G: Mapping[Any, Sequence[sympy.Expr]],
            vector: Mapping[Any, sympy.Expr], active: Sequence[int], prefix: str,
            output: bool = True) -> list[sympy.Expr]:
    """``Gᵀ v`` (guide eq. 4.40, paper eq. 43), one entry per active joint ``{prefix}a``.

    ``G`` maps each coordinate of the tree to its row of ``∂q̇/∂q̇a`` (columns: ``active``),
    ``vector`` maps the same coordinates to the generalised forces.
    """
    out = []
    for c, a in enumerate(active):
        value = sum((G[j][c] * vector[j] for j in G), sympy.Integer(0))
        name = es.name(prefix, a)
        out.append(es.output(name, value) if output else es.assign(name, value))
    return out


def _project(es: EquationSystem, robot: Robot, G: dict[int, list[sympy.Expr]],
             vector: dict[int, sympy.Expr], prefix: str, output: bool = True,
             ) -> list[sympy.Expr]:
    return project(es, G, vector, robot.active_joints, prefix, output)


def _zero_active_accelerations(robot: Robot) -> Robot:
    for a in robot.active_joints:
        robot = robot.replace_joint(a, QDP=0)
    return robot


def closed_loop_idm(robot: Robot) -> Model:
    """Torques of the active joints of a closed-loop robot, ``Γa = Gᵀ Γtree`` (eq. 4.40).

    Inputs: the joint positions of a closed configuration, the active ``QPa``, ``QDPa``, the
    parameters.  The passive ``QPp``, ``QDPp`` come from the kinematic constraints.

    Returns
    -------
    Model
        Outputs ``GAMa`` for the active joints (``robot.active_joints``); the tree torques are
        the intermediate variables ``GTj``.

    Examples
    --------
    >>> import symoro as sm
    >>> closed_loop_idm(sm.robots.load("sr400")).result.shape
    (6, 1)
    """
    check_fixed_base(robot, "closed_loop_idm")
    ckel = _constraints(robot)
    names = [indexed_name("GAM", a, wide=robot.wide) for a in robot.active_joints]
    es = _system(robot, ckel, names)
    torques = _tree_torques(es, robot, "GT")
    out = _project(es, robot, tree_jacobian(robot, ckel), torques, "GAM")
    return _assemble("idm", f"Inverse dynamic model of the closed loops of {robot.name}",
                     robot, ckel, es, sympy.Matrix(out))


def closed_loop_ccg(robot: Robot) -> Model:
    """``Hc = Gᵀ Γtree(q, q̇, q̈a = 0)`` (eq. 4.49): outputs ``Ha`` for the active joints.

    With it, ``Γa = Ac q̈a + Hc`` (eq. 4.47), Ac from :func:`closed_loop_inertia_matrix`.
    """
    check_fixed_base(robot, "closed_loop_ccg")
    still = _zero_active_accelerations(robot)
    ckel = _constraints(still)
    names = [indexed_name("H", a, wide=robot.wide) for a in robot.active_joints]
    es = _system(still, ckel, names)
    torques = _tree_torques(es, still, "HT")
    out = _project(es, still, tree_jacobian(still, ckel), torques, "H")
    return replace(_assemble("ccg", f"Centrifugal, Coriolis and gravity torques of the "
                             f"closed loops of {robot.name}", still, ckel, es,
                             sympy.Matrix(out)), robot=robot)


def projected_inertia(es: EquationSystem, A: sympy.Matrix, Gm: sympy.Matrix,
                      rows: Sequence[Any], active: Sequence[int], prefix: str,
                      output: bool) -> sympy.Matrix:
    """``Gᵀ A G`` (guide eq. 4.48) with ``T = A G`` named on the way (``AG``).

    ``rows`` label the coordinates of A (and of the rows of G) in names, ``active`` the
    columns of G.
    """
    T = A * Gm
    T = sympy.Matrix(T.rows, T.cols, [es.assign(es.name("AG", rows[r], active[c]), T[r, c])
                                      for r in range(T.rows) for c in range(T.cols)])
    Ac = sympy.zeros(len(active), len(active))
    for r in range(len(active)):
        for c in range(r, len(active)):
            value = (Gm[:, r].T * T[:, c])[0, 0]
            name = es.name(prefix, active[r], active[c])
            Ac[r, c] = Ac[c, r] = es.output(name, value) if output else es.assign(name, value)
    return Ac


def _loop_inertia(es: EquationSystem, robot: Robot, G: dict[int, list[sympy.Expr]],
                  prefix: str, output: bool) -> sympy.Matrix:
    """``Ac = Gᵀ A G`` (eq. 4.48) over the moving joints of the equivalent tree."""
    A = inertia_entries(es, robot, prefix="AT", output=False)
    joints = list(robot.moving_joints)
    Gm = sympy.Matrix([G[j] for j in joints])
    return projected_inertia(es, A, Gm, joints, robot.active_joints, prefix, output)


def closed_loop_inertia_matrix(robot: Robot) -> Model:
    """``Ac = Gᵀ A G`` (eq. 4.48) over the active joints: outputs ``Aab`` for a ≤ b."""
    check_fixed_base(robot, "closed_loop_inertia_matrix")
    ckel = _constraints(robot)
    active = list(robot.active_joints)
    names = [indexed_name("A", a, b, wide=robot.wide) for a in active for b in active]
    es = _system(robot, ckel, names)
    Ac = _loop_inertia(es, robot, tree_jacobian(robot, ckel), "A", output=True)
    return _assemble("inm", f"Inertia matrix of the closed loops of {robot.name}", robot,
                     ckel, es, Ac)


def closed_loop_ddm(robot: Robot) -> Model:
    """Accelerations of the active joints, ``q̈a = Ac⁻¹ (Γa − Hc)`` (guide §4.4).

    Ac and Hc as in :func:`closed_loop_inertia_matrix` and :func:`closed_loop_ccg`, in one
    equation system; the linear system is solved by a customised LDLᵀ.  Inputs: a closed
    configuration, the active ``QPa`` and ``GAMa``.  Outputs ``QDPa``.
    """
    check_fixed_base(robot, "closed_loop_ddm")
    still = _zero_active_accelerations(robot)
    ckel = _constraints(still)
    active = list(robot.active_joints)
    names = [indexed_name("QDP", a, wide=robot.wide) for a in active]
    es = _system(still, ckel, names)
    G = tree_jacobian(still, ckel)
    torques = _tree_torques(es, still, "HT")
    H = _project(es, still, G, torques, "H", output=False)
    Ac = _loop_inertia(es, still, G, "AC", output=False)
    rhs = [es.assign(es.name("GH", a), robot.joint(a).GAM - h)
           for a, h in zip(active, H, strict=True)]
    x = inertia.solve_symmetric(es, Ac, rhs, names)
    es.sort_outputs(names)
    return replace(_assemble("ddm", f"Direct dynamic model of the closed loops of "
                             f"{robot.name}", still, ckel, es, sympy.Matrix(x)), robot=robot)
