"""Robots with flexible joints: the inverse and direct dynamic models (paper §IV-C).

A joint with ``ηj = 1`` is elastic, of stiffness ``kj``: its torque is the elastic one
(paper eq. 13, guide §3.3.2.5 and Example 1.5)::

    Γfj = −kj (qj − qrj)

with ``qrj`` the position of zero elastic force (zero by default: the lumped elasticity of
guide Example 1.5, where qj is the deformation itself; ``reference=True`` makes it an input
``QRj``, e.g. the position of the motor driving the spring).  Splitting the joints into rigid
(r) and flexible (f) ones, the dynamic model Γ = A q̈ + H (paper eq. 12) gives

- the **inverse** model (paper eqs. 14–15): ``q̈f`` and ``Γr`` from q, q̇ and ``q̈r``;
- the **direct** model: ``q̈`` of every joint from q, q̇ and ``Γr``.

Both are the three recursions of :class:`~symoro.dynamics.direct.DirectDynamics` (paper eqs.
16–29): a rigid joint is one whose acceleration is known (``Kj = I*j``, its torque computed
in the last pass, eq. 29), a flexible one one whose torque is known (the articulated inertia,
its acceleration computed in the last pass, eq. 27).  The friction ``FSj sign(q̇j) + FVj q̇j``
and the rotor inertia ``IAj`` of a flexible joint enter its balance as for any joint (eq. 29
read for the joint whose torque is known: ``Hj + IAj`` and ``Γfj − FSj sign(q̇j) − FVj q̇j``);
with ``FS = FV = IA = 0`` on the flexible joints this is eq. (27) exactly — a viscous ``FV``
is the damping of the spring.

A floating base with flexible joints combines both: the base is one more unknown
(:mod:`symoro.dynamics.floating`).

Examples
--------
>>> import sympy
>>> import symoro as sm
>>> K2 = sympy.Symbol("K2", real=True)
>>> robot = sm.Robot.serial(2, d=[0, 1]).replace_joint(2, eta=1, k=K2)
>>> model = flexible_idm(robot)
>>> [s.name for s in model.outputs]          # Γ of the rigid joint, q̈ of the elastic one
['GAM1', 'QDP2']
>>> {"QDP1", "K2", "th2"} <= {s.name for s in model.inputs}
True
"""

from __future__ import annotations

import sympy

from symoro.core.model import Model
from symoro.dynamics.direct import three_step_model
from symoro.robot import Robot, indexed_name

__all__ = ["flexible_idm", "flexible_ddm", "elastic_torques", "flexible_joints",
           "rigid_robot"]


def flexible_joints(robot: Robot) -> tuple[int, ...]:
    """The moving joints with ``η = 1``."""
    return tuple(j for j in robot.moving_joints if robot.joint(j).eta == 1)


def rigid_robot(robot: Robot) -> Robot:
    """The same robot with every joint rigid (η = 0): its models are the rigid ones.

    >>> import symoro as sm
    >>> any(j.eta for j in rigid_robot(sm.robots.load("highspeed")).joints)
    False

    Examples
    --------
    >>> import symoro as sm
    >>> flexible = sm.robots.load("highspeed")
    >>> [joint.eta for joint in sm.rigid_robot(flexible).joints][:2]
    [0, 0]
    """
    for j in flexible_joints(robot):
        robot = robot.replace_joint(j, eta=0)
    return robot


def elastic_torques(robot: Robot, reference: bool = False) -> dict[int, sympy.Expr]:
    """``Γfj = −kj (qj − qrj)`` by flexible joint (paper eq. 13); ``qrj`` is 0 or ``QRj``.

    >>> import symoro as sm
    >>> elastic_torques(sm.robots.load("highspeed"))[2]
    -K2*r2
    """
    out = {}
    taken = robot.symbol_names()
    for j in flexible_joints(robot):
        q = robot.frame(j).q
        assert q is not None
        name = indexed_name("QR", j, wide=robot.wide)
        if reference and name in taken:  # the input would merge with the user's symbol
            raise ValueError(f"{robot.name}: the reference input {name} of joint {j} is the "
                             f"name of a parameter of the robot: rename the parameter")
        qr = sympy.Symbol(name, real=True) if reference else sympy.Integer(0)
        out[j] = -robot.joint(j).k * (q - qr)
    return out


def _check(robot: Robot, what: str) -> None:
    if robot.n_loops:
        raise ValueError(f"{robot.name}: {what} models flexible joints of open chains and "
                         f"trees; this robot has closed loops")
    if robot.is_mobile:
        raise ValueError(f"{robot.name}: {what}: flexible joints on a wheeled mobile base "
                         f"are not modelled")


def flexible_idm(robot: Robot, *, reference: bool = False, world: bool = True) -> Model:
    """q̈ of the flexible joints and Γ of the rigid ones from q, q̇ and q̈r (paper eqs. 14–29).

    Parameters
    ----------
    robot : Robot
        A tree (or chain) with joints of ``η = 1`` (a robot without any is its rigid IDM
        computed by the same recursions); on a floating base the base acceleration is
        solved for too (:func:`symoro.dynamics.floating.floating_idm`).
    reference : bool
        Make the positions of zero elastic force inputs ``QRj`` (default 0).
    world : bool
        For a floating base, also the base acceleration in the world frame.

    Returns
    -------
    Model
        Outputs, by joint in frame order, ``QDPj`` for a flexible joint and ``GAMj`` for a
        rigid one (after the base acceleration of a floating base); inputs: the positions
        and velocities of every joint, ``QDPj`` of the rigid ones, the stiffnesses ``kj``.

    Examples
    --------
    >>> import symoro as sm
    >>> model = flexible_idm(sm.robots.load("highspeed"))
    >>> [s.name for s in model.outputs][:6]
    ['QDP1', 'QDP2', 'QDP3', 'QDP4', 'GAM5', 'QDP6']
    """
    _check(robot, "flexible_idm")
    flexible = set(flexible_joints(robot))
    known = {j: robot.joint(j).QDP for j in robot.moving_joints if j not in flexible}
    return three_step_model(robot, "idm", f"Inverse dynamic model of {robot.name} with "
                            f"flexible joints", known=known,
                            torques=elastic_torques(robot, reference),
                            floating=robot.is_floating, world=world)


def flexible_ddm(robot: Robot, *, reference: bool = False, world: bool = True) -> Model:
    """q̈ of every joint from q, q̇ and the torques of the rigid joints (paper §IV-C).

    The direct dynamic model (guide Appendix 4.4) with the elastic torques ``−kj (qj −
    qrj)`` of the flexible joints; the rigid joints' torques are the inputs ``GAMj``.

    Examples
    --------
    >>> import symoro as sm
    >>> model = flexible_ddm(sm.robots.load("highspeed"))
    >>> sorted(s.name for s in model.inputs if s.name.startswith("GAM"))
    ['GAM5', 'GAM9']
    """
    _check(robot, "flexible_ddm")
    return three_step_model(robot, "ddm", f"Direct dynamic model of {robot.name} with "
                            f"flexible joints", known={},
                            torques=elastic_torques(robot, reference),
                            floating=robot.is_floating, world=world)
