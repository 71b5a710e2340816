"""Projected dynamics of a wheeled mobile robot (paper §IV-E, eq. 43).

The wheel kinematics — which joints are wheels, the constraints ``W q̇ = 0`` and their
solution ``q̇ = G q̇a`` (paper eq. 42) — are in :mod:`symoro.kinematics.wheels`; their
names are also importable from here.  This module builds the dynamic models on them.

The tree of links on its moving base has an inverse model Γ over the coordinates ν of the
base and the joints: the Newton–Euler recursion continued to link 0, the base wrench
(:func:`~symoro.dynamics.floating.base_wrench`) giving the components along ν, for the
velocities and accelerations the wheels impose.  The ground's constraint forces do no work
in any motion the wheels allow, so projecting on the actuated joints removes them (eq. 43)::

    Γa = Gᵀ Γ,   Aa = Gᵀ A G,   Ha = Gᵀ Γ(q̈a = 0),   Γa = Aa q̈a + Ha

- :func:`mobile_idm` — ``Γa`` from q, ``q̇a``, ``q̈a``;
- :func:`mobile_inertia_matrix` — ``Aa``, with A the inertia matrix of the tree and its base
  (paper eq. 30);
- :func:`mobile_ccg` — ``Ha``;
- :func:`mobile_ddm` — ``q̈a = Aa⁻¹ (Γa − Ha)``, the symmetric system solved by a customised
  LDLᵀ (:func:`~symoro.core.linear.solve_symmetric`).

The doors :func:`symoro.idm`, :func:`symoro.ddm`, :func:`symoro.inertia_matrix` and
:func:`symoro.ccg` call these for a robot with ``is_mobile``.

Examples
--------
>>> import symoro as sm
>>> robot = sm.robots.load("mobile")
>>> [(w.joint, w.kind, w.steering) for w in sm.wheels(robot)]
[(2, 'fixed', None), (3, 'fixed', None), (4, 'castor', 1)]
>>> [s.name for s in sm.idm(robot).outputs]     # Γa of the actuated wheels
['GAM2', 'GAM3']
"""

from __future__ import annotations

import sympy

from symoro.core.equations import EquationSystem
from symoro.core.linear import solve_symmetric
from symoro.core.model import Model
from symoro.dynamics.closed_loop import project, projected_inertia
from symoro.dynamics.floating import BASE_WRENCH
from symoro.dynamics.inertia import inertia_entries
from symoro.dynamics.newton_euler import NewtonEuler
from symoro.kinematics.recursion import LinkState
from symoro.kinematics.tree import base_coordinates
from symoro.kinematics.wheels import (
    MobileKinematics,
    Wheel,
    ground_height,
    mobile_jacobian,
    mobile_system,
    posture_kinematics,
    wheel_constraints,
    wheels,
)
from symoro.robot import Robot, indexed_name

# the wheel kinematics were in this module: their names stay importable from it
__all__ = ["Wheel", "wheels", "ground_height", "MobileKinematics", "wheel_constraints",
           "mobile_jacobian", "posture_kinematics", "mobile_idm", "mobile_ddm",
           "mobile_inertia_matrix", "mobile_ccg"]

ZERO = sympy.Integer(0)


def _tree_forces(es: EquationSystem, robot: Robot, kin: MobileKinematics,
                 prefix: str) -> dict[object, sympy.Expr]:
    """Γ of the tree on its moving base: the base wrench components along ν, the torques."""
    vel, acc = kin.velocity, kin.acceleration
    w = sympy.Matrix([0, 0, vel["WZ"]])
    start = LinkState(w=w, wi=w, wp=sympy.Matrix([0, 0, acc["WZ"]]),
                      vp=sympy.Matrix([acc["VX"], acc["VY"], 0]) - robot.gravity)
    joints = robot.moving_joints
    newton = NewtonEuler(es, robot, root=True, start=start,
                         qp={j: vel[j] for j in joints}, qdd={j: acc[j] for j in joints})
    torques = newton.run()
    wrench = [*newton.E[0], *newton.N[0]]
    forces: dict[object, sympy.Expr] = {
        key: es.assign(f"{prefix}{BASE_WRENCH[c]}", wrench[c])
        for key, c in (("VX", 0), ("VY", 1), ("WZ", 5))}
    forces.update({j: es.assign(es.name(prefix, j), torques[j]) for j in joints})
    return forces


def mobile_idm(robot: Robot) -> Model:
    """The torques of the actuated joints, ``Γa = Gᵀ Γ`` (paper eq. 43).

    Inputs: the joint positions, the actuated ``QPa``, ``QDPa``, the parameters (the wheel
    radii among them).  Γ is the model of the tree on its moving base (Newton–Euler with the
    base wrench), for the velocities and accelerations the wheels impose.

    Returns
    -------
    Model
        Outputs ``GAMa`` for the actuated joints; ``result`` their column.

    Examples
    --------
    >>> import symoro as sm
    >>> mobile_idm(sm.robots.load("mobile")).outputs[:2]
    (GAM2, GAM3)
    """
    names = [indexed_name("GAM", a, wide=robot.wide) for a in robot.active_joints]
    es, kin = mobile_system(robot, names)
    kin.solve()
    forces = _tree_forces(es, robot, kin, "GT")
    out = project(es, kin.G, forces, kin.active, "GAM")
    return es.model("idm", sympy.Matrix(out), robot=robot,
                    title=f"Inverse dynamic model of the mobile robot {robot.name}").pruned()


def _mobile_inertia(es: EquationSystem, robot: Robot, kin: MobileKinematics, prefix: str,
                    output: bool) -> sympy.Matrix:
    A = inertia_entries(es, robot, prefix="AT", output=False, root=base_coordinates(robot))
    Gm = sympy.Matrix([kin.G[c] for c in kin.coordinates])
    return projected_inertia(es, A, Gm, kin.coordinates, kin.active, prefix, output)


def mobile_inertia_matrix(robot: Robot) -> Model:
    """``Aa = Gᵀ A G`` over the actuated joints (A of the tree with its base, paper eq. 30).

    Examples
    --------
    >>> import symoro as sm
    >>> mobile_inertia_matrix(sm.robots.load("mobile")).result.shape
    (2, 2)
    """
    active = robot.active_joints
    names = [indexed_name("A", a, b, wide=robot.wide) for a in active for b in active]
    es, kin = mobile_system(robot, names)
    kin.solve()
    Aa = _mobile_inertia(es, robot, kin, "A", output=True)
    return es.model("inm", Aa, robot=robot,
                    title=f"Inertia matrix of the mobile robot {robot.name}").pruned()


def _still(robot: Robot) -> dict[int, sympy.Expr]:
    return {a: ZERO for a in robot.active_joints}


def mobile_ccg(robot: Robot) -> Model:
    """``Ha = Gᵀ Γ(q, q̇, q̈a = 0)``, so that ``Γa = Aa q̈a + Ha``.

    Examples
    --------
    >>> import symoro as sm
    >>> [s.name for s in mobile_ccg(sm.robots.load("mobile")).outputs]
    ['H2', 'H3']
    """
    names = [indexed_name("H", a, wide=robot.wide) for a in robot.active_joints]
    es, kin = mobile_system(robot, names)
    kin.solve(qdd_active=_still(robot))
    forces = _tree_forces(es, robot, kin, "HT")
    out = project(es, kin.G, forces, kin.active, "H")
    return es.model("ccg", sympy.Matrix(out), robot=robot,
                    title=f"Centrifugal, Coriolis and gravity torques of the mobile robot "
                          f"{robot.name}").pruned()


def mobile_ddm(robot: Robot) -> Model:
    """The accelerations of the actuated joints, ``q̈a = Aa⁻¹ (Γa − Ha)``.

    Inputs: the joint positions, ``QPa`` and ``GAMa`` of the actuated joints.  Outputs
    ``QDPa``; ``Aa`` and ``Ha`` as in :func:`mobile_inertia_matrix` and :func:`mobile_ccg`,
    the system solved by a customised LDLᵀ.

    Examples
    --------
    >>> import symoro as sm
    >>> [s.name for s in mobile_ddm(sm.robots.load("mobile")).outputs]
    ['QDP2', 'QDP3']
    """
    active = list(robot.active_joints)
    names = [indexed_name("QDP", a, wide=robot.wide) for a in active]
    es, kin = mobile_system(robot, names)
    kin.solve(qdd_active=_still(robot))
    forces = _tree_forces(es, robot, kin, "HT")
    H = project(es, kin.G, forces, kin.active, "H", output=False)
    Aa = _mobile_inertia(es, robot, kin, "AC", output=False)
    rhs = [es.assign(es.name("GH", a), robot.joint(a).GAM - h)
           for a, h in zip(active, H, strict=True)]
    qdd = solve_symmetric(es, Aa, rhs, names)
    es.sort_outputs(names)
    return es.model("ddm", sympy.Matrix(qdd),
                    robot=robot,
                    title=f"Direct dynamic model of the mobile robot {robot.name}").pruned()
