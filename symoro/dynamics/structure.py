"""The dynamic models of a robot, whatever its structure: one door per model.

:func:`idm`, :func:`ccg`, :func:`inertia_matrix` and :func:`ddm` give the model that fits the
robot they are given.  The rule, written here once:

=========================  ==============================================================
the robot                  the model
=========================  ==============================================================
fixed base, open chain     the Newton–Euler / composite-link / recursive models of the tree
or tree (rigid)            (guide §3.4–3.6, §4.2; outputs ``GAMj``, ``Aij``, ``Hj``,
                           ``QDPj``)
closed loops               projected on the active joints (guide §4.4, eqs. 4.40, 4.47–4.49;
                           outputs for ``robot.active_joints``)
flexible joints (η = 1)    q̈ of the flexible joints and Γ of the rigid ones, and the
                           inverse (paper §IV-C); A and H are those of the rigid robot
floating base              the base acceleration solved with the joints (paper §IV-D): the
                           base coordinates first in A and H (paper eq. 30)
wheeled mobile base        projected on the actuated joints through the wheel constraints
                           (paper §IV-E, eq. 43)
=========================  ==============================================================

Options, each named for what it does and the same in every door:

- ``tree=True`` — the model of the tree itself with every motion given, no constraint solved:
  the equivalent tree of a closed-loop robot (links 1..NL, guide §5.7.3), and for a floating
  or mobile base the tree on its moving base (for the IDM, the wrench the base needs for the
  given base motion, paper eq. 10 continued to link 0);
- ``base=True`` — in base inertial parameters (guide §3.5.2): the model of the robot of base
  parameters (:func:`symoro.parameters.base_robot`);
- ``world`` (floating base) — also the base acceleration in the world frame (paper eq. 40);
- ``reference`` (flexible joints) — the positions of zero elastic force ``QRj`` as inputs.

Each builder below the doors (:mod:`.newton_euler`, :mod:`.inertia`, :mod:`.direct`,
:mod:`.closed_loop`, :mod:`.flexible`, :mod:`.floating`, :mod:`.mobile`) builds one case;
a user calls the doors.

Examples
--------
>>> import symoro as sm
>>> [s.name for s in idm(sm.robots.load("sr400")).outputs]      # loops: the active joints
['GAM1', 'GAM2', 'GAM4', 'GAM5', 'GAM6', 'GAM7']
>>> len(idm(sm.robots.load("sr400"), tree=True).outputs)         # its equivalent tree
8
"""

from __future__ import annotations

from functools import partial
from typing import Callable

from symoro.core.model import Model
from symoro.dynamics import closed_loop, flexible, floating, mobile
from symoro.dynamics.direct import tree_ddm
from symoro.dynamics.inertia import tree_inertia_matrix
from symoro.dynamics.newton_euler import tree_ccg, tree_idm
from symoro.parameters import base_robot
from symoro.robot import Robot

__all__ = ["idm", "ccg", "inertia_matrix", "ddm"]


def _robot(robot: Robot, tree: bool, base: bool) -> Robot:
    """The robot the model is built on; refuses the structures no model covers."""
    if robot.n_loops and (robot.has_moving_base or flexible.flexible_joints(robot)):
        raise ValueError(f"{robot.name}: closed loops with a moving base or flexible joints "
                         f"are not modelled")
    return base_robot(robot, tree=tree) if base else robot


def _case(robot: Robot, *, tree: bool, reference: bool = False, rigid: bool = False) -> str:
    """Which builder models ``robot``: the rule of the table above, written once.

    ``"moving tree"`` (a floating or mobile base with ``tree``), ``"mobile"``,
    ``"floating"`` (its flexible joints included, unless ``reference`` asks for the positions
    of zero elastic force), ``"flexible"``, ``"loops"`` (projected on the active joints) or
    ``"tree"``.  ``rigid``: a model of the rigid robot (A and H), flexible joints aside.
    """
    if robot.has_moving_base and tree:
        return "moving tree"
    if robot.is_mobile:
        return "mobile"
    flexible_joints = not rigid and bool(flexible.flexible_joints(robot))
    if robot.is_floating and not (reference and flexible_joints):
        return "floating"
    if flexible_joints:
        return "flexible"
    return "loops" if robot.n_loops and not tree else "tree"


def idm(robot: Robot, *, tree: bool = False, base: bool = False, world: bool = True,
        reference: bool = False) -> Model:
    """The inverse dynamic model Γ = f(q, q̇, q̈) by customised Newton–Euler [dyn].

    Guide §3.4–3.5.1 and §4.2; paper §IV-B eqs. (5)–(11).  Inertial parameters about the
    link frame origins (``XX..ZZ``, ``MX..MZ``, ``M``), rotor inertia ``IA q̈``, friction
    ``FS sign(q̇) + FV q̇``, the wrench ``FX..CZ`` exerted by each link on the environment,
    gravity ``G`` and the base motion ``W0``, ``WP0``, ``VP0``.  The model follows the
    robot's structure (:mod:`symoro.dynamics.structure` states the rule).

    Parameters
    ----------
    robot : Robot
    tree : bool
        The tree with every motion given: the equivalent tree of a closed loop (links
        1..NL), the base wrench and joint torques of a floating or mobile base for a given
        base motion (outputs ``FB1..3``, ``NB1..3``, then ``GAMj``).
    base : bool
        In base inertial parameters (guide §3.5.2): the model of the robot of base
        parameters of :func:`symoro.base_parameters` (``XXR2``… in its table), equal to
        this one once the parameters are regrouped.
    world : bool
        Floating base: also the base acceleration in the world frame ``VPW``, ``WPW``.
    reference : bool
        Flexible joints: the positions of zero elastic force ``QRj`` are inputs.

    Returns
    -------
    Model
        Fixed base: outputs ``GAMj`` for each moving joint j (σj ≠ 2), in frame order, or
        for the active joints of a closed loop; floating base: ``VPB1..3``, ``WPB1..3``
        (paper eq. 39) before them; flexible joints: ``QDPj`` in place of ``GAMj``; mobile
        base: the actuated joints.  ``result`` is their column; dead equations are removed.

    Examples
    --------
    >>> import symoro as sm
    >>> robot = sm.Robot.serial(2, alpha=[0, 0], d=[0, 1])
    >>> model = sm.idm(robot)
    >>> [s.name for s in model.outputs]
    ['GAM1', 'GAM2']
    >>> value = model.evaluate({s.name: 0.0 for s in model.inputs})
    >>> value == {'GAM1': 0.0, 'GAM2': 0.0}
    True
    >>> [s.name for s in sm.idm(sm.robots.load("satellite"), world=False).outputs][:3]
    ['VPB1', 'VPB2', 'VPB3']
    """
    robot = _robot(robot, tree, base)
    builders: dict[str, Callable[[Robot], Model]] = {
        "moving tree": floating.base_wrench, "mobile": mobile.mobile_idm,
        "floating": partial(floating.floating_idm, world=world),
        "flexible": partial(flexible.flexible_idm, reference=reference, world=world),
        "loops": closed_loop.closed_loop_idm, "tree": tree_idm,
    }
    return builders[_case(robot, tree=tree, reference=reference)](robot)


def ccg(robot: Robot, *, tree: bool = False, base: bool = False) -> Model:
    """Centrifugal, Coriolis and gravity torques H(q, q̇) [ccg]: the IDM with q̈ = 0.

    Guide §3.6.1 eq. (3.104) and §5.7.4: ``H = B q̇q̇ + C q̇² + Q + Jᵀ Fe``, with friction and
    the external wrench kept, so that ``Γ = A q̈ + H``.  The model follows the robot's
    structure (:mod:`symoro.dynamics.structure`): ``Hc`` of a closed loop on its active
    joints (guide eq. 4.49), the base terms first for a floating base (paper eq. 30), the
    actuated joints of a mobile robot; flexible joints: H of the rigid robot.

    Parameters
    ----------
    robot : Robot
    tree : bool
        The tree with every motion given: H of the equivalent tree of a closed loop, the
        base terms and H of the tree of a mobile robot.
    base : bool
        In base inertial parameters (as :func:`idm`).

    Returns
    -------
    Model
        Outputs ``Hj`` for each moving joint j (the guide's names; after ``HBc`` for a
        floating base), ``result`` their column.

    Examples
    --------
    >>> import symoro as sm
    >>> model = sm.ccg(sm.Robot.serial(1))
    >>> model.outputs
    (H1,)
    >>> 'QDP1' in {s.name for s in model.inputs}
    False
    """
    robot = _robot(robot, tree, base)
    builders: dict[str, Callable[[Robot], Model]] = {
        "moving tree": floating.floating_ccg, "mobile": mobile.mobile_ccg,
        "floating": floating.floating_ccg, "loops": closed_loop.closed_loop_ccg,
        "tree": tree_ccg,
    }
    return builders[_case(robot, tree=tree, rigid=True)](robot)


def inertia_matrix(robot: Robot, *, tree: bool = False, base: bool = False) -> Model:
    """The inertia matrix A(q) by composite links [inm] (guide §3.6.1).

    The rotor inertias are on the diagonal (``Ajj += IAj``).  The model follows the robot's
    structure (:mod:`symoro.dynamics.structure`): ``Ac`` of a closed loop on its active
    joints (guide eq. 4.48), the base coordinates first for a floating base (paper eq. 30),
    ``Aa = Gᵀ A G`` on the actuated joints of a mobile robot; flexible joints: A of the
    rigid robot.

    Parameters
    ----------
    robot : Robot
    tree : bool
        The tree with every motion given: A of the equivalent tree of a closed loop (guide
        §5.7.3), A of the tree with its base for a mobile robot.
    base : bool
        In base inertial parameters (as :func:`idm`).

    Returns
    -------
    Model
        Outputs ``Aij`` for i ≤ j (joint numbers), ``result`` the symmetric n×n matrix over
        the moving joints in frame order (zeros where joint i is not on the path of joint j).

    Examples
    --------
    >>> import symoro as sm
    >>> robot = sm.Robot.serial(2, sigma=[1, 0])
    >>> model = sm.inertia_matrix(robot)
    >>> A = model.numeric({s.name: 1.0 for s in model.inputs})
    >>> bool((A == A.T).all())
    True
    """
    robot = _robot(robot, tree, base)
    builders: dict[str, Callable[[Robot], Model]] = {
        "moving tree": floating.floating_inertia_matrix, "mobile": mobile.mobile_inertia_matrix,
        "floating": floating.floating_inertia_matrix,
        "loops": closed_loop.closed_loop_inertia_matrix, "tree": tree_inertia_matrix,
    }
    return builders[_case(robot, tree=tree, rigid=True)](robot)


def ddm(robot: Robot, *, tree: bool = False, base: bool = False, world: bool = True,
        reference: bool = False) -> Model:
    """The direct dynamic model q̈ = f(q, q̇, Γ) by the recursive algorithm [ddm].

    Guide Appendix 4.4 and §5.7.5: no inertia matrix is formed or inverted.  The inputs are
    the joint positions, velocities ``QPj`` and torques ``GAMj``; friction ``FS``, ``FV``, the
    rotor inertia ``IA``, the external wrenches ``FX..CZ``, gravity and the base motion
    ``W0``, ``WP0``, ``VP0`` are taken into account.  The model follows the robot's
    structure (:mod:`symoro.dynamics.structure`): the accelerations of the active joints of
    a closed loop (``q̈a = Ac⁻¹ (Γa − Hc)``, customised LDLᵀ), the base acceleration first
    for a floating base (paper §IV-D), the actuated joints of a mobile robot, the flexible
    joints' positions as inputs (paper §IV-C).

    Parameters
    ----------
    robot : Robot
    tree : bool
        The equivalent tree of a closed loop (links 1..NL).  A moving base has no other
        direct model: ``tree`` changes nothing there.
    base : bool
        In base inertial parameters (as :func:`idm`).
    world, reference : bool
        As for :func:`idm` (floating base, flexible joints).

    Returns
    -------
    Model
        Outputs ``QDPj`` for each moving joint (frame order), ``result`` their column
        (an empty 0 × 0 matrix for a robot of no moving joint, all frames fixed).

    Raises
    ------
    SingularInertiaError
        When a joint moves no inertia, symbolically (zero mass and inertia beyond it and no
        rotor inertia ``IA``): the model would divide by zero.  The message names the joint.

    Examples
    --------
    >>> import symoro as sm
    >>> robot = sm.Robot.serial(2, d=[0, 1])
    >>> model = sm.ddm(robot)
    >>> [s.name for s in model.outputs]
    ['QDP1', 'QDP2']
    """
    robot = _robot(robot, tree, base)
    # tree: the equivalent tree of a closed loop; a moving base has no other DDM
    builders: dict[str, Callable[[Robot], Model]] = {
        "mobile": mobile.mobile_ddm, "floating": partial(floating.floating_ddm, world=world),
        "flexible": partial(flexible.flexible_ddm, reference=reference, world=world),
        "loops": closed_loop.closed_loop_ddm, "tree": tree_ddm,
    }
    case = _case(robot, tree=tree and not robot.has_moving_base, reference=reference)
    return builders[case](robot)

