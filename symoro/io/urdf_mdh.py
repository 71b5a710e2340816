"""URDF in and out: a tree of URDF links and joints as frames of the modified DH notation.

:func:`read_urdf` turns a URDF (:mod:`symoro.io.urdf`) into a :class:`~symoro.robot.Robot`;
:func:`load_urdf` returns the robot alone; :func:`save_urdf` writes a robot as a URDF.

The frames (guide §1.3–1.4)
---------------------------
Each moving URDF joint (revolute, continuous, prismatic) becomes frame j, fixed to its child
link, with zj along the joint axis *with the axis's sign*, so that the MDH joint variable is
the URDF joint position: ``θj = thj + θ0`` or ``rj = rj + r0`` with constant offsets, and a
trajectory of the URDF robot is one of the MDH robot unchanged.  Frames are numbered depth
first in the file's order, so that a(j) < j and a branch's frames are consecutive; frame j's
antecedent is the frame of the body its parent link belongs to (links welded by fixed joints
form one body).  Then, as the guide lays them out:

- xj is along the common normal of zj and the axis of joint j's first successor (the next
  frame of its branch), and Oj at its foot, so that this successor needs only α, d, θ, r; any
  further successor k is placed by the six parameters γk, bk, αk, dk, θk, rk, where uk is the
  common normal of zj and zk (§1.4, fig. 1.4).  When the two axes are parallel, Oj is put at
  the foot of the normal coming from the antecedent (rj = 0) and the normal from there; when
  they intersect, xj = ±zj × zk, the sign keeping θj's offset within ±π/2; a terminal frame
  takes xj along uj (no θ offset) and rj = 0;
- the axis of a prismatic joint is a direction only: it is moved to cut its antecedent's
  axis when they are not parallel, which makes dj = 0 (§1.3, remarks);
- frame 0 is frame 1 at q1 = 0 (all of frame 1's constants vanish); the placement of frame 0
  in the URDF's root link frame (the world) is Z, and gravity, ``(0, 0, -g)`` in the world,
  is given in frame 0 as G;
- a link welded to a moving body by a fixed joint becomes a fixed frame (σ = 2) at the
  URDF link frame (its angles made exact within :data:`FIXED_FRAME_TOL`), numbered after the
  moving frames by body, or is merged into its body with ``merge_fixed=True``; the links
  welded to the root are the base (link 0), whose inertia a fixed base does not need.

:attr:`UrdfMapping.links` gives each URDF link's MDH frame and its constant placement in it,
so a URDF link's pose is ``Z · 0Tk · offset``.  Angles within ``tol`` of a multiple of π/2
become exact (``pi/2``) and lengths within ``tol`` of zero exact zeros, so that the
customised models lose the terms they should (a :class:`UrdfWarning` tells of angles near a
right angle beyond ``tol``, and of almost parallel axes whose common normal lies far away);
every other number is the float64 the file's numbers give, and
:attr:`UrdfMapping.snapped` lists each value made exact with what it was.
Products of inertia below ``tol`` times the moments, first moments below ``tol`` times the
mass and inertias below ``M tol²`` are zero.  The inertial parameters of each URDF link
are moved from its ``<inertial>`` frame to its MDH frame: with R and c the orientation and
centre of mass of the inertial frame in frame j, ``jJj = R I_c Rᵀ + M (|c|² I₃ − c cᵀ)``
(the tensor about Oj: XX … ZZ) and ``jMSj = M c`` (MX, MY, MZ), summed over the links a
frame carries.  The URDF ``<dynamics>`` damping and friction are FV and FS; the rotor
inertia IA is 0 (URDF has none, save for symoro's own ``symoro:armature`` attribute); the
external wrench FX … CZ is 0.

``symbolic=True`` names every non-zero constant: lengths ``Bj``, ``Dj``, ``RLj``, angles that
are not right angles ``GAj``, ``ALj``, ``THj``, the offsets of the joint variables ``OTj``
(``θj = thj + OTj``) and ``ORj`` (``rj = rj + ORj``), the dynamic parameters ``XXj`` …
``FVj`` and gravity ``G1`` … ``G3``, their numbers in :attr:`UrdfMapping.values`.

What a URDF may not hold: mimic joints (lock them with ``lock=``, or take them as joints of
their own with ``mimic="independent"``), closed chains, floating or planar joints; each is
refused with a :class:`~symoro.io.urdf.UrdfError` naming the joint.

Examples
--------
>>> text = '''<robot name="arm2">
...   <link name="base"/><link name="upper"/><link name="fore"/>
...   <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
...     <origin xyz="0 0 0.5"/><axis xyz="0 0 1"/>
...     <limit lower="-2" upper="2" effort="10" velocity="3"/></joint>
...   <joint name="elbow" type="revolute"><parent link="upper"/><child link="fore"/>
...     <origin xyz="0.4 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 -1"/>
...     <limit lower="-2" upper="2" effort="10" velocity="3"/></joint>
... </robot>'''
>>> arm = read_urdf(text, symbolic=True)
>>> arm.robot
<Robot 'arm2': simple, NL=2, NJ=2, NF=2>
>>> [(f.alpha, f.d, f.theta) for f in arm.robot.frames]
[(0, 0, th1), (-pi/2, D2, th2)]
>>> arm.values["D2"], arm.joints, arm.limits[1].upper
(0.4, {'shoulder': 1, 'elbow': 2}, 2.0)
>>> arm.robot.Z[11]          # frame 0 is 0.5 m above the URDF's base link
0.500000000000000
"""

from __future__ import annotations

import os
from typing import Any, Mapping, Sequence

import sympy

from symoro.io.urdf import UrdfDocument, parse_urdf
from symoro.io.urdf_frames import (
    _axis_lines,
    _check_right_angles,
    _geometry,
    _link_placements,
    _place_frames,
)
from symoro.io.urdf_inertials import _dynamics, _gravity
from symoro.io.urdf_mapping import (
    FIXED_FRAME_TOL,
    MAX_URDF_FRAMES,
    STANDARD_GRAVITY,
    JointLimit,
    LinkPlacement,
    UrdfMapping,
    UrdfWarning,
)
from symoro.io.urdf_numbers import _base_placement, _Numbers, _snap_rotation, place, recording
from symoro.io.urdf_tree import _build_tree, _limits
from symoro.io.urdf_write import save_urdf, urdf_document
from symoro.robot import Robot, RobotError


def _symbols(names: str) -> tuple[sympy.Symbol, ...]:
    return tuple(sympy.Symbol(name, real=True) for name in names.split())


#: The base quantities of a floating robot read from a URDF, in frame 0 (the root link):
#: its twist, the derivative of the twist as SYMORO takes it (VP0: the acceleration of O0)
#: and gravity (guide §3.2 and the floating base of the paper, §IV-D).
FLOATING_BASE: dict[str, Sequence[sympy.Expr]] = {
    "V0": _symbols("VX VY VZ"), "W0": _symbols("WX WY WZ"),
    "VP0": _symbols("VPX VPY VPZ"), "WP0": _symbols("WPX WPY WPZ"), "G": _symbols("G1 G2 G3")}

__all__ = ["FLOATING_BASE", "UrdfMapping", "UrdfWarning", "LinkPlacement", "JointLimit",
           "read_urdf", "load_urdf", "save_urdf", "urdf_document", "STANDARD_GRAVITY",
           "FIXED_FRAME_TOL", "MAX_URDF_FRAMES"]


def read_urdf(source: str | os.PathLike[str] | bytes | UrdfDocument, *,
              symbolic: bool = False,
              tol: float = 1e-9, lock: Mapping[str, float] | None = None,
              merge_fixed: bool = False, mimic: str = "refuse",
              gravity: float | Sequence[float] = STANDARD_GRAVITY,
              floating: bool = False) -> UrdfMapping:
    """Read a URDF as an MDH robot, with the map between the URDF and the frames.

    Parameters
    ----------
    source : str, path, bytes or UrdfDocument
        A file path, or the URDF text itself (a string starting with ``<``), or a document
        already read (:func:`~symoro.io.urdf.parse_urdf`, :func:`~symoro.io.mjcf.mjcf_document`).
    symbolic : bool
        Name the constants (``D3``, ``RL4``, ``XX2``…; numbers in ``values``).
    tol : float
        Lengths (m) and angles (rad) this close to zero or to a multiple of π/2 become
        exact; also the relative size below which an inertia product or a first moment is 0.
    lock : mapping, optional
        Joints held fixed, by name, at a position (e.g. a gripper's fingers, or mimic
        joints): they become fixed joints.
    merge_fixed : bool
        Merge links welded by fixed joints into their body instead of giving them fixed
        frames (σ = 2).
    mimic : {"refuse", "independent"}
        A mimic joint (bound to another) is refused, or, with ``"independent"``, taken as
        a joint of its own (as Pinocchio's URDF loader does by default).
    gravity : float or 3 floats
        Magnitude of gravity, along −z of the URDF's world, or its vector in the world (a
        fixed base only).
    floating : bool
        A floating base (a legged robot, a humanoid, a satellite): link 0 is the root link
        with every link welded to it, its inertia summed there; frame 0 is the root link's
        frame, and the base twist ``V0 = (VX, VY, VZ)``, ``W0 = (WX, WY, WZ)``, its
        acceleration ``VP0``, ``WP0`` and gravity ``G = (G1, G2, G3)``, all in frame 0,
        are inputs of the models (:func:`symoro.interop.pinocchio.free_flyer_values`
        gives them from a Pinocchio free-flyer state).

    Returns
    -------
    UrdfMapping

    Raises
    ------
    UrdfError
        Naming the file, line and element: unsafe or malformed XML, a closed chain, a mimic
        joint, an unsupported joint type, …

    Examples
    --------
    >>> mapping = read_urdf('''<robot name="arm2">
    ...   <link name="base"/><link name="upper"/><link name="fore"/>
    ...   <joint name="shoulder" type="continuous"><parent link="base"/><child link="upper"/>
    ...     <axis xyz="0 0 1"/></joint>
    ...   <joint name="elbow" type="continuous"><parent link="upper"/><child link="fore"/>
    ...     <origin xyz="0.4 0 0"/><axis xyz="0 0 1"/></joint>
    ... </robot>''', lock={"elbow": 0.5})
    >>> mapping.joints, mapping.locked, mapping.robot.frame(2).sigma    # the elbow: a fixed frame
    ({'shoulder': 1}, {'elbow': 0.5}, 2)
    """
    document = source if isinstance(source, UrdfDocument) else parse_urdf(source)
    if mimic not in ("refuse", "independent"):
        raise ValueError(f"mimic: expected 'refuse' or 'independent', got {mimic!r}")
    tree = _build_tree(document, dict(lock or {}), mimic)
    count = len(tree.moving) + (0 if merge_fixed else len(tree.fixed))
    if count > MAX_URDF_FRAMES:
        raise document.error(f"the robot would have {count} MDH frames, more than "
                             f"{MAX_URDF_FRAMES} (symoro.io.urdf_mdh.MAX_URDF_FRAMES)")
    with recording() as snapped:
        placed = _place_frames(tree, _axis_lines(tree), tol, floating)
        placements = _link_placements(tree, placed, merge_fixed, tol)
        frames, frame_of = placed.frames, placed.frame_of
        _check_right_angles(document, frames, tol)
        numbers = _Numbers(symbolic, wide=len(frames) >= 10)
        columns = _geometry(tree, frames, numbers)
        dynamics = _dynamics(tree, len(frames), placements, tol, numbers, floating, frame_of)
        if floating:
            base: dict[str, Any] = dict(FLOATING_BASE)  # Any: from_table takes **base
        else:
            with place("Z"):
                Z = _snap_rotation(placed.W[0], tol)
            base = {"G": _gravity(Z, gravity, tol, numbers), "Z": _base_placement(Z)}
    try:
        robot = Robot.from_table(
            document.name, ant=columns["ant"], sigma=columns["sigma"],
            gamma=columns["gamma"], b=columns["b"], alpha=columns["alpha"], d=columns["d"],
            theta=columns["theta"], r=columns["r"], dynamics=dynamics,
            is_floating=floating, **base)
    except RobotError as error:
        raise document.error(f"the MDH robot is not valid: {error}") from None
    return UrdfMapping(robot=robot, values=numbers.values,
                       joints={joint.name: frame_of[j]
                               for j, joint in enumerate(tree.moving, start=1)},
                       links=placements, limits=_limits(tree, frame_of),
                       locked=dict(lock or {}),
                       document=document, snapped=tuple(snapped))


def load_urdf(source: str | os.PathLike[str] | bytes, *, symbolic: bool = False,
              tol: float = 1e-9, lock: Mapping[str, float] | None = None,
              merge_fixed: bool = False, mimic: str = "refuse",
              gravity: float | Sequence[float] = STANDARD_GRAVITY,
              floating: bool = False) -> Robot:
    """Read a URDF as an MDH robot (:func:`read_urdf` says how; this returns the robot).

    With ``symbolic=True`` the constants are named (``D3``, ``XX2``…): their numbers are
    ``read_urdf(source, symbolic=True).values``.

    Examples
    --------
    >>> load_urdf('''<robot name="slider"><link name="rail"/><link name="cart"/>
    ...   <joint name="x" type="prismatic"><parent link="rail"/><child link="cart"/>
    ...   <axis xyz="1 0 0"/><limit lower="0" upper="1" effort="1" velocity="1"/></joint>
    ... </robot>''').frame(1).r
    r1
    """
    return read_urdf(source, symbolic=symbolic, tol=tol, lock=lock, merge_fixed=merge_fixed,
                     mimic=mimic, gravity=gravity, floating=floating).robot
