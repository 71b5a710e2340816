"""The tree the recursions run over, and the coordinates of a moving base (guide §1.5, §4.2).

The links of a robot form a tree rooted at link 0: for a closed-loop robot it is the
*equivalent tree*, links 1..NL, the frames NL+1..NF closing the loops and carrying no link
(:func:`tree_links`, :func:`tree_children`).  The velocity of link 0 has six coordinates,
:data:`BASE_COORDINATES`: all of them move for a floating base, three (the planar motion) for
a wheeled mobile base (:func:`base_coordinates`).

The kinematic recursions, the wheel constraints of a mobile robot
(:mod:`symoro.kinematics.wheels`) and the dynamic models all read these.

Examples
--------
>>> from symoro.robot import Robot
>>> tree = Robot.from_table("y", sigma=[0, 0, 0], ant=[0, 1, 1])
>>> tree_links(tree), tree_children(tree, 1)
((1, 2, 3), (2, 3))
"""

from __future__ import annotations

from symoro.robot import Robot

__all__ = ["tree_links", "tree_children", "base_coordinates", "check_base", "BASE_COORDINATES"]

#: The six coordinates of a moving base: the velocity of O0 then ω0, in frame 0.
BASE_COORDINATES = ("vx", "vy", "vz", "wx", "wy", "wz")


def tree_links(robot: Robot) -> tuple[int, ...]:
    """The links of the (equivalent) tree: frames 1..NL.

    Examples
    --------
    >>> import symoro as sm
    >>> tree_links(sm.robots.load("sr400"))      # 10 frames, 2 of them close the loops
    (1, 2, 3, 4, 5, 6, 7, 8)
    """
    return tuple(range(1, robot.nl + 1))


def tree_children(robot: Robot, j: int) -> tuple[int, ...]:
    """Links of the tree articulated on link j (loop-closing frames excluded).

    Examples
    --------
    >>> import symoro as sm
    >>> tree_children(sm.robots.load("rx90"), 2)
    (3,)
    """
    return tuple(k for k in robot.children(j) if k <= robot.nl)


#: The bases a model of a moving base is for: (what the model is for, the base in a message).
_BASES = {"floating": ("floating base (is_floating = 1)", "floating"),
          "mobile": ("wheeled mobile robot (is_mobile = 1)", "mobile"),
          "moving": ("floating or mobile base", "moving")}


def check_base(robot: Robot, what: str, base: str) -> None:
    """Refuse, naming the model ``what``, a robot without the ``base`` it is for
    (``"floating"``, ``"mobile"`` or ``"moving"``: either) or with closed loops on it.

    Examples
    --------
    >>> import symoro as sm
    >>> check_base(sm.robots.load("satellite"), "floating_idm", "floating")
    >>> check_base(sm.robots.load("rx90"), "floating_idm", "floating")
    Traceback (most recent call last):
    ...
    ValueError: RX90: floating_idm is the model of a floating base (is_floating = 1)
    """
    model_of, noun = _BASES[base]
    has = {"floating": robot.is_floating, "mobile": robot.is_mobile,
           "moving": robot.has_moving_base}[base]
    if not has:
        raise ValueError(f"{robot.name}: {what} is the model of a {model_of}")
    if robot.n_loops:
        raise ValueError(f"{robot.name}: {what}: closed loops on a {noun} base are not "
                         f"modelled")


def base_coordinates(robot: Robot) -> tuple[int, ...]:
    """The coordinates of the base motion, indices in ``(vx, vy, vz, ωx, ωy, ωz)``.

    All six for a floating base; for a wheeled mobile base, the planar motion
    ``(vx, vy, ωz)`` — its ``V0`` must be ``(VX, VY, 0)`` and ``W0`` ``(0, 0, WZ)``.

    Examples
    --------
    >>> import symoro as sm
    >>> base_coordinates(sm.robots.load("mobile"))
    (0, 1, 5)
    """
    if robot.is_floating:
        return tuple(range(6))
    if robot.is_mobile:
        motion = (*robot.V0, *robot.W0)
        for c in (2, 3, 4):
            if motion[c] != 0:
                raise ValueError(f"{robot.name}: a wheeled mobile base moves in the plane "
                                 f"x0 y0: {BASE_COORDINATES[c]} must be 0 in V0, W0, got "
                                 f"{motion[c]}")
        return (0, 1, 5)
    raise ValueError(f"{robot.name}: a fixed base has no base coordinates")
