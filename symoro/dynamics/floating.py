"""Robots on a floating base: inverse and direct dynamic models, base wrench (paper §IV-D).

Link 0 (the base: a satellite, the trunk of a walking robot…) moves freely: its velocity
``0V0 = (V0, W0)`` (of O0 and ω0, in frame 0) is part of the state and its acceleration is
unknown.  With the joint accelerations q̈ and the base acceleration, the model is (paper
eq. 30)::

    [ 0 ]   [ A11   A12 ] [ 0V̇0 ]   [ H1 ]
    [ Γ ] = [ A12ᵀ  A22 ] [  q̈   ] + [ H2 ]

- :func:`floating_idm` — the base acceleration and Γ from q, q̇, q̈ and the base velocity
  (paper eqs. 31–39): the known joint accelerations make every link's ``I*`` the inertia of
  its composite link (eq. 33), and the 6×6 system of eq. (35) is solved through the ten
  inertial parameters of composite link 0 (:func:`~symoro.dynamics.direct.solve_rigid_body`);
  the base acceleration comes out in frame 0 (eq. 39, gravity ``G`` given in frame 0) and in
  the world frame (eq. 40, with the rotation of ``Z``, the base placement);
- :func:`floating_ddm` — q̈ and the base acceleration from q, q̇, Γ and the base velocity
  (the articulated-body recursion with link 0 as a six-degree-of-freedom joint);
- :func:`base_wrench` — the wrench the environment must exert on the base (``FB1..3``,
  ``NB1..3``, in frame 0 about O0) and Γ for a *given* base acceleration ``VP0``, ``WP0``:
  the Newton–Euler backward recursion continued to link 0; it is also the inverse model of
  the robot on a mobile base (the tree model of :mod:`symoro.dynamics.mobile`);
- :func:`floating_inertia_matrix`, :func:`floating_ccg` — A and H of eq. (30), the base
  coordinates first, for the true base acceleration (gravity in H).

All these are built on the recursions of the fixed-base models, with link 0 included.
External wrenches ``FX0..CZ0`` act on the base as on any link (exerted by it on the
environment: a thrust on the base is their opposite).

Examples
--------
>>> import symoro as sm
>>> model = floating_idm(sm.robots.load("satellite"))
>>> [s.name for s in model.outputs][:7]
['VPB1', 'VPB2', 'VPB3', 'WPB1', 'WPB2', 'WPB3', 'GAM1']
>>> "VPX" in {s.name for s in model.inputs}       # the base acceleration is the unknown
False
"""

from __future__ import annotations

import sympy

from symoro.core.equations import new_system
from symoro.core.model import Model
from symoro.dynamics.direct import three_step_model
from symoro.dynamics.flexible import elastic_torques, flexible_joints
from symoro.dynamics.inertia import inertia_entries
from symoro.dynamics.newton_euler import NewtonEuler
from symoro.kinematics.recursion import base_state
from symoro.kinematics.tree import base_coordinates, check_base
from symoro.robot import Robot, indexed_name

__all__ = ["floating_idm", "floating_ddm", "base_wrench", "floating_inertia_matrix",
           "floating_ccg", "base_coordinates", "BASE_WRENCH"]

#: Names of the wrench on the base: force ``FB1..3`` and moment about O0 ``NB1..3``.
BASE_WRENCH = ("FB1", "FB2", "FB3", "NB1", "NB2", "NB3")


def floating_idm(robot: Robot, *, world: bool = True) -> Model:
    """Base acceleration and joint torques from q, q̇, q̈ and the base twist (paper §IV-D).

    Parameters
    ----------
    robot : Robot
        A tree (or chain) on a floating base.  Its flexible joints, if any, get their
        accelerations computed (their torques are elastic, :mod:`symoro.dynamics.flexible`).
    world : bool
        Also give ``WV̇b`` (eq. 40) with the rotation of ``Z``.

    Returns
    -------
    Model
        Outputs ``VPB1..3``, ``WPB1..3`` (``0V̇b``: the acceleration of O0 and ω̇0 in frame
        0, eq. 39), ``GAMj`` of every moving joint (``QDPj`` for a flexible one), then
        ``VPW1..3``, ``WPW1..3`` with ``world``.  Inputs: q, ``QPj``, ``QDPj``, the base
        angular velocity ``W0`` (the linear one does not enter), gravity ``G`` in frame 0.

    Examples
    --------
    >>> import symoro as sm
    >>> robot = sm.robots.load("satellite")
    >>> model = floating_idm(robot.subs(sm.robots.values("satellite")), world=False)
    >>> values = {s.name: 0.0 for s in model.inputs}
    >>> float(model.evaluate(values)["VPB1"])      # at rest, in orbit: no motion
    0.0
    """
    check_base(robot, "floating_idm", "floating")
    flexible = set(flexible_joints(robot))
    known = {j: robot.joint(j).QDP for j in robot.moving_joints if j not in flexible}
    return three_step_model(robot, "idm", f"Inverse dynamic model of {robot.name} on its "
                            f"floating base", known=known,
                            torques=elastic_torques(robot), floating=True, world=world)


def floating_ddm(robot: Robot, *, world: bool = True) -> Model:
    """Base and joint accelerations from q, q̇, Γ and the base twist (paper §IV-D).

    The recursive direct dynamic model (guide Appendix 4.4) continued to link 0, a joint of
    six unknown accelerations whose wrench is zero: ``I*0 0V̇0 = β*0`` solved by a
    customised LDLᵀ; flexible joints get their elastic torques.

    Returns
    -------
    Model
        Outputs ``VPB1..3``, ``WPB1..3`` (frame 0), ``QDPj``, then ``VPW1..3``, ``WPW1..3``
        with ``world``.

    Examples
    --------
    >>> import symoro as sm
    >>> model = floating_ddm(sm.robots.load("satellite"))
    >>> [s.name for s in model.outputs][6:8]
    ['QDP1', 'QDP2']
    """
    check_base(robot, "floating_ddm", "floating")
    return three_step_model(robot, "ddm", f"Direct dynamic model of {robot.name} on its "
                            f"floating base", known={}, torques=elastic_torques(robot),
                            floating=True, world=world)


def base_wrench(robot: Robot) -> Model:
    """The wrench on the base and the joint torques for a given motion of the base.

    Newton–Euler (guide §4.2, paper eqs. 5–11) with the backward recursion continued to link
    0 (paper eq. 10 for i = 0): for q, q̇, q̈ and the base motion ``W0``, ``WP0``, ``VP0``
    (the acceleration of O0 in frame 0), the wrench ``0F0 = (FB, NB)`` the environment must
    exert on link 0 — zero for a free base moving as :func:`floating_idm` says.

    Returns
    -------
    Model
        Outputs ``FB1..3``, ``NB1..3`` (frame 0, moment about O0), then ``GAMj``.

    Examples
    --------
    >>> import symoro as sm
    >>> robot = sm.robots.load("satellite").subs({"G1": 0, "G2": 0, "G3": -9.81})
    >>> model = base_wrench(robot)
    >>> values = {s.name: 0.0 for s in model.inputs} | {"M0": 1.0}
    >>> round(float(model.evaluate(values)["FB3"]), 2)    # a base of 1 kg held still
    9.81
    """
    check_base(robot, "base_wrench", "moving")
    names = (*BASE_WRENCH, *(indexed_name("GAM", j, wide=robot.wide)
                             for j in robot.moving_joints))
    es = new_system(robot, outputs=names)
    newton = NewtonEuler(es, robot, root=True)
    torques = newton.run()
    wrench = [es.output(n, v)
              for n, v in zip(BASE_WRENCH, [*newton.E[0], *newton.N[0]], strict=True)]
    gam = [es.output(es.name("GAM", j), torques[j]) for j in robot.moving_joints]
    return es.model("idm", sympy.Matrix(wrench + gam), robot=robot,
                    title=f"Base wrench and joint torques of {robot.name}").pruned()


def floating_inertia_matrix(robot: Robot) -> Model:
    """A of paper eq. (30): the base coordinates (:func:`base_coordinates`) first.

    ``A11`` is the spatial inertia of composite link 0 (all links, about O0 in frame 0;
    outputs ``ABBcd``), ``A12`` the wrench on the base for a unit acceleration of each
    joint (``ABcj``), ``A22`` the fixed-base inertia matrix (``Aij``), built by composite
    links (guide §3.6.1) continued to link 0.

    Examples
    --------
    >>> import symoro as sm
    >>> floating_inertia_matrix(sm.robots.load("satellite")).result.shape
    (8, 8)
    """
    check_base(robot, "floating_inertia_matrix", "moving")
    coordinates = base_coordinates(robot)
    es = new_system(robot)
    A = inertia_entries(es, robot, root=coordinates)
    return es.model("inm", A, robot=robot,
                    title=f"Inertia matrix of {robot.name} with its base").pruned()


def floating_ccg(robot: Robot) -> Model:
    """H of paper eq. (30): the base wrench and torques at zero accelerations (gravity in).

    So that ``A (0V̇b, q̈) + H = (0F0, Γ)`` with the true base acceleration ``0V̇b`` (of
    O0, in frame 0): outputs ``HBc`` for the base coordinates, then ``Hj``.

    Examples
    --------
    >>> import symoro as sm
    >>> [s.name for s in floating_ccg(sm.robots.load("mobile")).outputs][:3]
    ['HB1', 'HB2', 'HB6']
    """
    check_base(robot, "floating_ccg", "moving")
    coordinates = base_coordinates(robot)
    names = (*(f"HB{c + 1}" for c in coordinates),
             *(indexed_name("H", j, wide=robot.wide) for j in robot.moving_joints))
    es = new_system(robot, outputs=names)
    still = base_state(robot, gravity=True, velocity=False)
    still.wp, still.vp = sympy.zeros(3, 1), -robot.gravity
    newton = NewtonEuler(es, robot, root=True, start=still,
                         qdd={j: sympy.Integer(0) for j in robot.moving_joints})
    torques = newton.run()
    wrench = [*newton.E[0], *newton.N[0]]
    base = [es.output(f"HB{c + 1}", wrench[c]) for c in coordinates]
    joints = [es.output(es.name("H", j), torques[j]) for j in robot.moving_joints]
    return es.model("ccg", sympy.Matrix(base + joints), robot=robot,
                    title=f"Centrifugal, Coriolis and gravity terms of {robot.name} with its "
                          f"base").pruned()
