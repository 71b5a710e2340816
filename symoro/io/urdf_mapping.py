"""What reading a URDF gives back: the robot and the map from URDF names to MDH frames.

:func:`symoro.io.urdf_mdh.read_urdf` returns a :class:`UrdfMapping`: the MDH robot (guide
§1.3–1.4 for its frames, §3.5 for its dynamic parameters) with, for each URDF link, the MDH
frame it is fixed to and its constant placement there (:class:`LinkPlacement`), for each
moving joint its frame and its ``<limit>`` (:class:`JointLimit`).  The constants that bound
and tune the conversion, and the warning it gives, are here too; all are re-exported by
:mod:`symoro.io.urdf_mdh`.

Examples
--------
>>> from symoro.io.urdf_mapping import JointLimit
>>> JointLimit("elbow", -2.0, 2.0).upper
2.0
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from symoro.io.urdf import UrdfDocument, UrdfWarning
from symoro.robot import Robot

__all__ = ["UrdfMapping", "UrdfWarning", "LinkPlacement", "JointLimit", "Snap", "STANDARD_GRAVITY",
           "FIXED_FRAME_TOL", "MAX_URDF_FRAMES"]

#: Gravity's magnitude, along −z of the URDF's world (the value of Pinocchio and ROS).
STANDARD_GRAVITY = 9.81
#: Most MDH frames a URDF may give (moving joints plus welded links).
MAX_URDF_FRAMES = 1000
#: Angles of a fixed frame this close to a multiple of π/2 are made exact (rad).
FIXED_FRAME_TOL = 1e-6


@dataclass(frozen=True)
class JointLimit:
    """The ``<limit>`` of a URDF joint: position bounds (None for a continuous joint),
    effort and velocity bounds, in the units of the joint variable."""

    joint: str
    lower: float | None = None
    upper: float | None = None
    effort: float | None = None
    velocity: float | None = None


@dataclass(frozen=True)
class Snap:
    """A value of the conversion made exact within ``tol``: where, what the file's numbers
    gave, and the exact value (0, a multiple of π/2, ±1 in a rotation) that replaced it.

    Examples
    --------
    >>> f'{Snap("alpha of frame 2", 1.5707963, 1.5707963267948966).residual:.6g}'
    '2.67949e-08'
    """

    where: str
    value: float
    exact: float

    @property
    def residual(self) -> float:
        """``exact − value``: the change the snapping made."""
        return self.exact - self.value


@dataclass(frozen=True, eq=False)  # holds arrays: compared by identity
class LinkPlacement:
    """Where a URDF link sits: MDH ``frame`` (0 for the base) and ``offset``, the constant
    4×4 placement of the URDF link frame in that MDH frame."""

    frame: int
    offset: np.ndarray


@dataclass(frozen=True, eq=False)  # holds arrays: compared by identity
class UrdfMapping:
    """A URDF robot in the MDH notation and how its links and joints map to the frames.

    Attributes
    ----------
    robot : Robot
        The MDH description.
    values : dict
        The numbers of the named constants (``symbolic=True``; empty otherwise).
    joints : dict
        URDF moving joint name -> MDH frame j (joint variable ``thj`` or ``rj``).
    links : dict
        URDF link name -> :class:`LinkPlacement`.
    limits : dict
        MDH frame j -> :class:`JointLimit` of its URDF joint.
    locked : dict
        The joints held fixed (``lock=``) and their positions.
    document : UrdfDocument
        The URDF read (visual geometry, file, text).
    snapped : tuple of Snap
        Each value made exact within ``tol`` (angles to multiples of π/2, lengths,
        first moments and products of inertia to zero) and what it was; every other
        number is the float64 the file's numbers give.

    Examples
    --------
    >>> import symoro as sm
    >>> mapping = sm.read_urdf('''<robot name="slider"><link name="rail"/><link name="cart"/>
    ...   <joint name="x" type="prismatic"><parent link="rail"/><child link="cart"/>
    ...   <axis xyz="1 0 0"/><limit lower="0" upper="1" effort="1" velocity="1"/></joint>
    ... </robot>''')
    >>> mapping.joints, mapping.links["cart"].frame, mapping.limits[1].upper
    ({'x': 1}, 1, 1.0)
    """

    robot: Robot
    values: dict[str, float]
    joints: dict[str, int]
    links: dict[str, LinkPlacement]
    limits: dict[int, JointLimit]
    locked: dict[str, float] = field(default_factory=dict)
    document: UrdfDocument | None = field(default=None, repr=False)
    snapped: tuple[Snap, ...] = field(default=(), repr=False)

    @property
    def numeric_robot(self) -> Robot:
        """The robot with :attr:`values` substituted."""
        return self.robot.subs(self.values) if self.values else self.robot

    def frame_names(self) -> dict[int, str]:
        """MDH frame -> the URDF link it is (moving and fixed frames; 0 -> the root link)."""
        names: dict[int, str] = {}
        for name, placement in self.links.items():
            if placement.frame not in names and np.allclose(placement.offset, np.eye(4)):
                names[placement.frame] = name
        for name, placement in self.links.items():
            names.setdefault(placement.frame, name)
        return names
