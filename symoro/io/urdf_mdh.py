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
lengths and angles keep 12 decimals, dynamic parameters 12 digits of their link's largest.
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

import math
import os
import warnings
from dataclasses import dataclass, field
from typing import Any, Mapping

import numpy as np
import sympy

from symoro.core.frames import mdh_matrix, numeric_transform
from symoro.core.parallel_axis import inertia_about_com, inertia_about_origin
from symoro.io.urdf import (
    UrdfDocument,
    UrdfInertial,
    UrdfJoint,
    UrdfLimit,
    UrdfLink,
    format_urdf,
    parse_urdf,
)
from symoro.robot import (
    DRIVE_FIELDS,
    DYNAMIC_FIELDS,
    INERTIA_FIELDS,
    MOMENT_FIELDS,
    TRANSFORM_FIELDS,
    WRENCH_FIELDS,
    Robot,
    RobotError,
    indexed_name,
)

__all__ = ["UrdfMapping", "UrdfWarning", "LinkPlacement", "JointLimit", "read_urdf",
           "load_urdf", "save_urdf", "urdf_document", "STANDARD_GRAVITY", "FIXED_FRAME_TOL",
           "MAX_URDF_FRAMES"]

#: Gravity's magnitude, along −z of the URDF's world (the value of Pinocchio and ROS).
STANDARD_GRAVITY = 9.81
#: Most MDH frames a URDF may give (moving joints plus welded links).
MAX_URDF_FRAMES = 1000
#: Angles of a fixed frame this close to a multiple of π/2 are made exact (rad).
FIXED_FRAME_TOL = 1e-6
_DIGITS = 12
_E1, _E2, _E3 = np.eye(3)


class UrdfWarning(UserWarning):
    """A URDF that converts, with something the user may want to change (e.g. ``tol``)."""


@dataclass(frozen=True)
class JointLimit:
    """The ``<limit>`` of a URDF joint: position bounds (None for a continuous joint),
    effort and velocity bounds, in the units of the joint variable."""

    joint: str
    lower: float | None = None
    upper: float | None = None
    effort: float | None = None
    velocity: float | None = None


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


# -- small numeric helpers --------------------------------------------------------------------

def _unit(v: np.ndarray) -> np.ndarray:
    unit: np.ndarray = v / np.linalg.norm(v)
    return unit


def _inverse(T: np.ndarray) -> np.ndarray:
    return np.linalg.inv(T)


def _clean(x: float) -> float:
    value = float(f"{x:.{_DIGITS}g}")
    return 0.0 if value == 0 else value


def _on_grid(x: float, scale: float) -> float:
    """x to 12 digits of ``scale`` (the largest of its kind in a link): products of inertia
    much smaller than the moments keep what double precision knows of them, and no more."""
    unit = scale * 10.0 ** -_DIGITS
    return _clean(round(x / unit) * unit)


def _round(x: float) -> float:
    """A length (m) or an angle (rad) to 12 decimals: round-off gone, no precision lost
    that double precision had on a robot's scale."""
    value = round(x, _DIGITS)
    return 0.0 if value == 0 else value


def _snap_length(x: float, tol: float) -> float:
    return 0.0 if abs(x) <= tol else _round(x)


def _snap_angle(a: float, tol: float) -> float:
    """An angle in (−π, π], exactly k·π/2 when within ``tol`` of it."""
    a = math.remainder(a, 2 * math.pi)
    k = round(a / (math.pi / 2))
    if abs(a - k * math.pi / 2) <= tol:
        return {0: 0.0, 1: math.pi / 2, 2: math.pi, -1: -math.pi / 2, -2: math.pi}[k]
    return _round(a)


def _frame_with_z(z: np.ndarray, x_hint: np.ndarray) -> np.ndarray:
    """A rotation whose third column is z and first column the part of x_hint normal to z
    (or of the y axis when x_hint is along z)."""
    x = x_hint - (x_hint @ z) * z
    if np.linalg.norm(x) < 1e-6:
        x = _E2 - (_E2 @ z) * z
    x = _unit(x)
    return np.column_stack([x, np.cross(z, x), z])


def _feet(p: np.ndarray, w: np.ndarray) -> tuple[float, float, np.ndarray, float]:
    """The common normal of the z axis and the line p + s·w (not parallel to z): the height
    b of its foot on z, the parameter s of its foot on the line, its direction n = z × w
    (unit) and the signed distance d along n.

    Computed from the projections on the xy plane, which stay accurate when the lines are
    almost parallel (the textbook formula loses its digits there).
    """
    cross2 = w[0] * w[0] + w[1] * w[1]
    n = np.array([-w[1], w[0], 0.0]) / math.sqrt(cross2)
    s = -(p[0] * w[0] + p[1] * w[1]) / cross2
    return p[2] + s * w[2], s, n, float(p @ n)


def _perpendicular(n: np.ndarray, tol: float) -> np.ndarray:
    """±n (a unit vector normal to z), the sign making its angle from x within ±π/2
    (+π/2 rather than −π/2)."""
    if n[0] < -tol or (abs(n[0]) <= tol and n[1] < 0):
        return -n
    return n


def _common_normal(p: np.ndarray, w: np.ndarray, tol: float
                   ) -> tuple[np.ndarray, float, float, float]:
    """From the z axis (through the origin) to the line p + s·w: the unit normal u, the
    height b of its foot on z, the signed distance d along u, and s of its foot on the line.

    Parallel lines: the normal at height b = 0.  Intersecting lines: u = ±z × w.  The x
    axis is taken as u whenever u is along ±x (then d carries the sign), so that γ = 0.
    """
    if math.hypot(w[0], w[1]) > tol:
        b, s, n, d = _feet(p, w)
        u = n if d > tol else -n if d < -tol else _perpendicular(n, tol)
    else:
        b, s = 0.0, -(p[2] / w[2])
        v = p - p[2] * _E3
        u = _unit(v) if np.linalg.norm(v) > tol else _E1
        n, d = u, float(v @ u)
    if abs(u[1]) <= tol:
        u = _E1  # along ±x: x itself, d taking the sign
    return u, b, d * float(n @ u), s


def _normal_parameters(p: np.ndarray, w: np.ndarray, tol: float
                       ) -> tuple[float, float, float, float]:
    """γ, b, α, d placing the common normal uj of z (the antecedent's axis) and zj."""
    u, b, d, _ = _common_normal(p, w, tol)
    gamma = math.atan2(u[1], u[0])
    alpha = math.atan2(w @ np.cross(u, _E3), w[2])
    return (_snap_angle(gamma, tol), _snap_length(b, tol), _snap_angle(alpha, tol),
            _snap_length(d, tol))


def _own_parameters(successor: tuple[np.ndarray, np.ndarray] | None, tol: float
                    ) -> tuple[float, float]:
    """θ, r placing xj and Oj on zj (the z axis here, uj the x axis) towards a successor's
    axis (a line ``(point, direction)``), or with no offset when there is none."""
    if successor is None:
        return 0.0, 0.0
    q, w = successor
    u, r, _, _ = _common_normal(q, w, tol)
    if math.hypot(w[0], w[1]) <= tol:
        r = 0.0  # parallel axes: Oj stays at the foot of uj (rj = 0)
    return _snap_angle(math.atan2(u[1], u[0]), tol), _snap_length(r, tol)


def _in_frame(T: np.ndarray, line: tuple[np.ndarray, np.ndarray]
              ) -> tuple[np.ndarray, np.ndarray]:
    R, o = T[:3, :3], T[:3, 3]
    return R.T @ (line[0] - o), R.T @ line[1]


def _decompose(T: np.ndarray, tol: float) -> tuple[float, ...]:
    """γ, b, α, d, θ, r of a fixed frame placed by T in its antecedent, near enough.

    Angles and lengths are made exact within :data:`FIXED_FRAME_TOL` (the URDF link's offset keeps
    its exact placement): the common normal of two almost parallel axes lies far away, and
    URDF files often round π/2 to nine digits.
    """
    angle_tol = max(tol, FIXED_FRAME_TOL)
    gamma, b, alpha, d = _normal_parameters(T[:3, 3], T[:3, 2], angle_tol)
    N = _inverse(mdh_matrix(gamma, b, alpha, d, 0.0, 0.0)) @ T
    theta = _snap_angle(math.atan2(N[1, 0], N[0, 0]), angle_tol)
    return gamma, b, alpha, d, theta, _snap_length(N[2, 3], tol)


def _motion(joint: UrdfJoint, value: float) -> np.ndarray:
    """The joint's own motion at a position (for locked joints)."""
    if not joint.moving or value == 0:
        return np.eye(4)
    B = np.eye(4)
    B[:3, :3] = _frame_with_z(joint.axis, _E1)
    kind = "Tz" if joint.type == "prismatic" else "Rz"
    motion: np.ndarray = B @ numeric_transform([(kind, value)]) @ _inverse(B)
    return motion


# -- the conversion ---------------------------------------------------------------------------

@dataclass
class _Tree:
    """The URDF tree seen as bodies and moving joints, with the placements at q = 0."""

    document: UrdfDocument
    root: str
    pose: dict[str, np.ndarray]               # URDF link frame in the world at q = 0
    body: dict[str, int]                      # link -> MDH frame of its body (0: base)
    moving: list[UrdfJoint]                   # frame j = index + 1
    fixed: list[str]                          # links welded to a moving body, in order
    ant: list[int]                            # a(j) for the moving frames


def _build_tree(document: UrdfDocument, lock: Mapping[str, float], mimic: str) -> _Tree:
    root, children = document.tree()
    for name, value in lock.items():
        joint = document.joints.get(name)
        if joint is None or not joint.moving:
            raise document.error(f"lock: '{name}' is not a moving joint of the robot")
        if not math.isfinite(value):
            raise document.error(f"lock: the position of '{name}' is {value}", joint)
    tree = _Tree(document, root, {root: np.eye(4)}, {root: 0}, [], [], [])
    stack = [joint for joint in reversed(children[root])]
    while stack:  # depth first (pre-order), children in the file's order
        joint = stack.pop()
        link = joint.parent
        moving = joint.moving and joint.name not in lock
        if moving and joint.mimic is not None and mimic != "independent":
            raise document.error(
                f"mimic joint (it follows '{joint.mimic}'): a joint bound to another is "
                f"not a tree joint; hold it with lock={{'{joint.name}': 0.0}}, or make it "
                "a joint of its own with mimic='independent'", joint)
        motion = _motion(joint, lock.get(joint.name, 0.0))
        tree.pose[joint.child] = tree.pose[link] @ joint.origin @ motion
        if moving:
            tree.moving.append(joint)
            tree.ant.append(tree.body[link])
            tree.body[joint.child] = len(tree.moving)
        else:
            tree.body[joint.child] = tree.body[link]
            if tree.body[link]:
                tree.fixed.append(joint.child)
        stack.extend(reversed(children[joint.child]))
    if not tree.moving:
        raise document.error("the robot has no moving joint: nothing to model")
    tree.fixed.sort(key=lambda name: tree.body[name])  # stable: by body, then file order
    return tree


def _axis_lines(tree: _Tree) -> list[tuple[np.ndarray, np.ndarray]]:
    """Each moving joint's axis in the world at q = 0, a prismatic one moved to cut its
    antecedent's axis (its position along the normal is free: guide §1.3)."""
    lines: list[tuple[np.ndarray, np.ndarray]] = []
    for k, joint in enumerate(tree.moving):
        T = tree.pose[joint.child]
        point, direction = T[:3, 3].copy(), _unit(T[:3, :3] @ joint.axis)
        if joint.type == "prismatic" and k > 0:
            h = tree.ant[k] or 1
            base = np.eye(4)
            base[:3, :3] = _frame_with_z(lines[h - 1][1], _E1)
            base[:3, 3] = lines[h - 1][0]
            p, w = _in_frame(base, (point, direction))
            if math.hypot(w[0], w[1]) > 1e-9:
                point = base[:3, 3] + _feet(p, w)[0] * base[:3, 2]
        lines.append((point, direction))
    return lines


def _check_reach(tree: _Tree, j: int, k: int, offset: float, near: np.ndarray,
                 tol: float) -> None:
    """Warn when the common normal of two almost parallel axes lies far from them."""
    reach = 100.0 * (float(np.linalg.norm(near)) + 1e-3)
    if abs(offset) > reach:
        names = [tree.moving[i - 1].name for i in (j, k)]
        warnings.warn(
            f"{tree.document.file}: the axes of joints '{names[0]}' and '{names[1]}' are "
            f"almost parallel: their common normal lies {abs(offset):.3g} m away (exact, but "
            f"a large constant); a larger tol (now {tol:g}) makes them parallel",
            UrdfWarning, stacklevel=4)


def _place_frames(tree: _Tree, lines: list[tuple[np.ndarray, np.ndarray]], tol: float
                  ) -> tuple[list[np.ndarray], list[tuple[float, ...]]]:
    """World placements W[0..n] at q = 0 and the constants (γ, b, α, d, θ, r) of frames
    1..n, frame by frame from the base (guide §1.4)."""
    n = len(tree.moving)
    first_child: dict[int, int] = {}
    for j in range(n, 0, -1):
        first_child[tree.ant[j - 1]] = j
    W = [np.eye(4)] * (n + 1)
    params: list[tuple[float, ...]] = []

    def own(j: int, N: np.ndarray) -> tuple[float, float]:
        k = first_child.get(j)
        if k is None:
            return _own_parameters(None, tol)
        successor = _in_frame(N, lines[k - 1])
        theta, r = _own_parameters(successor, tol)
        _check_reach(tree, j, k, r, successor[0], tol)
        return theta, r

    # frame 1: on its axis through the URDF joint origin, x from the world's x
    N = np.eye(4)
    N[:3, :3] = _frame_with_z(lines[0][1], _E1)
    N[:3, 3] = lines[0][0]
    W[0] = W[1] = N @ mdh_matrix(0, 0, 0, 0, *own(1, N))
    params.append((0.0,) * 6)
    for j in range(2, n + 1):
        h = tree.ant[j - 1]
        P = W[h]
        p, w = _in_frame(P, lines[j - 1])
        gamma, b, alpha, d = _normal_parameters(p, w, tol)
        _check_reach(tree, h or 1, j, b, p, tol)
        N = P @ mdh_matrix(gamma, b, alpha, d, 0, 0)
        theta, r = own(j, N)
        W[j] = N @ mdh_matrix(0, 0, 0, 0, theta, r)
        params.append((gamma, b, alpha, d, theta, r))
    return W, params


def _check_right_angles(document: UrdfDocument, frames: list[tuple[int, int, tuple[float, ...]]],
                        tol: float) -> None:
    """Warn of angles close to a right angle but beyond ``tol`` (a URDF writing π/2 as
    1.5708, say): left as they are, they keep every cosine and sine in the models."""
    near = []
    for j, (_, _, constants) in enumerate(frames, start=1):
        for key, angle in zip(("gamma", "alpha", "theta"), constants[0:5:2], strict=True):
            off = abs(math.remainder(angle, math.pi / 2))
            if tol < off <= 1e-4:
                near.append((off, j, key))
    if near:
        off, j, key = max(near)
        warnings.warn(
            f"{document.file}: {len(near)} angle(s) lie within 1e-4 rad of a multiple of "
            f"pi/2 but beyond tol = {tol:g} (the farthest: {key} of frame {j}, {off:.2g} rad "
            f"away); they stay as they are and keep their cosines and sines in the models. "
            f"tol={10 ** math.ceil(math.log10(off)):g} would make them exact",
            UrdfWarning, stacklevel=3)


def _snap_rotation(T: np.ndarray, tol: float) -> np.ndarray:
    """T with its rotation made an exact signed permutation when within tol of one, and
    its numbers cleaned."""
    T = T.copy()
    R = T[:3, :3]
    rounded = np.round(R)
    if np.all(np.abs(R - rounded) <= tol) and abs(abs(np.linalg.det(rounded)) - 1) < 0.5:
        T[:3, :3] = rounded + 0.0
    else:
        T[:3, :3] = np.vectorize(_round)(R)
    T[:3, 3] = [_snap_length(v, tol) for v in T[:3, 3]]
    return T


def _base_placement(Z: np.ndarray) -> list[sympy.Expr]:
    """Z row-major: exact 0 and ±1 in the rotation and the last row, translations Float."""
    out: list[sympy.Expr] = []
    for k, v in enumerate(Z.flatten()):
        translation = k in (3, 7, 11)
        exact = v == 0 or (not translation and v in (1.0, -1.0))
        out.append(sympy.Integer(int(v)) if exact else sympy.Float(v))
    return out


class _Numbers:
    """Numbers as SymPy values: exact right angles and zeros; named when symbolic."""

    def __init__(self, symbolic: bool, wide: bool) -> None:
        self.symbolic, self.wide = symbolic, wide
        self.values: dict[str, float] = {}

    def named(self, prefix: str, j: int, value: float) -> sympy.Expr:
        if value == 0:
            return sympy.Integer(0)
        if not self.symbolic:
            return sympy.Float(value)
        name = indexed_name(prefix, j, wide=self.wide)
        self.values[name] = float(value)
        return sympy.Symbol(name, real=True)

    def angle(self, prefix: str, j: int, value: float) -> sympy.Expr:
        k = value / (math.pi / 2)
        if abs(k - round(k)) < 1e-15:
            return sympy.pi * sympy.Integer(round(k)) / 2
        return self.named(prefix, j, value)


def _geometry(tree: _Tree, frames: list[tuple[int, int, tuple[float, ...]]],
              numbers: _Numbers) -> dict[str, list[Any]]:
    """The geometric columns from (antecedent, σ, constants) of each frame."""
    # Any: ant and sigma hold ints, the other columns expressions
    columns: dict[str, list[Any]] = {k: [] for k in ("ant", "sigma",
                                                                  *TRANSFORM_FIELDS)}
    for j, (ant, sigma, (gamma, b, alpha, d, theta, r)) in enumerate(frames, start=1):
        # an offset is not named like the joint variable (th…, r…): OTj, ORj
        theta_value = numbers.angle("OT" if sigma == 0 else "TH", j, theta)
        r_value = numbers.named("OR" if sigma == 1 else "RL", j, r)
        if sigma == 0:
            theta_value += sympy.Symbol(indexed_name("th", j, wide=numbers.wide), real=True)
        elif sigma == 1:
            r_value += sympy.Symbol(indexed_name("r", j, wide=numbers.wide), real=True)
        columns["ant"].append(ant)
        columns["sigma"].append(sigma)
        columns["gamma"].append(numbers.angle("GA", j, gamma))
        columns["b"].append(numbers.named("B", j, b))
        columns["alpha"].append(numbers.angle("AL", j, alpha))
        columns["d"].append(numbers.named("D", j, d))
        columns["theta"].append(theta_value)
        columns["r"].append(r_value)
    return columns


#: (field, row, column) of the inertia tensor's upper triangle (:attr:`Link.inertia`).
_INERTIA_KEYS = tuple((key, row, col) for key, (row, col) in zip(
    INERTIA_FIELDS, ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)), strict=True))


def _about_origin(inertial: UrdfInertial, offset: np.ndarray
                  ) -> tuple[float, np.ndarray, np.ndarray]:
    """Mass, first moment and inertia tensor about the frame origin of a URDF inertial
    placed in an MDH frame by ``offset`` (the link frame in the MDH frame)."""
    T = offset @ inertial.origin
    R, c, m = T[:3, :3], T[:3, 3], inertial.mass
    return m, m * c, inertia_about_origin(m, c, inertial.inertia, R)


def _dynamics(tree: _Tree, nf: int, placements: dict[str, LinkPlacement], tol: float,
              numbers: _Numbers) -> dict[str, list[sympy.Expr]]:
    mass = np.zeros(nf + 1)
    moment = np.zeros((nf + 1, 3))
    inertia = np.zeros((nf + 1, 3, 3))
    for name, link in tree.document.links.items():
        placement = placements[name]
        if link.inertial is None or placement.frame == 0:
            continue  # the base: a fixed base needs no inertia
        m, ms, J = _about_origin(link.inertial, placement.offset)
        mass[placement.frame] += m
        moment[placement.frame] += ms
        inertia[placement.frame] += J
    columns: dict[str, list[sympy.Expr]] = {key: [] for key in DYNAMIC_FIELDS}
    joints = {j: joint for j, joint in enumerate(tree.moving, start=1)}
    for j in range(1, nf + 1):
        J, m = inertia[j], mass[j]
        # below m·tol² (the mass at a distance tol) an inertia is round-off of the frame's
        # placement; products below tol of the moments are zero
        scale = max(abs(J[0, 0]), abs(J[1, 1]), abs(J[2, 2]))
        scale = 0.0 if scale <= m * tol * tol else scale
        for key, row, col in _INERTIA_KEYS:
            value = J[row, col]
            small = scale == 0 or (row != col and abs(value) <= tol * scale)
            columns[key].append(numbers.named(key, j, 0.0 if small else
                                              _on_grid(value, scale)))
        first = float(np.abs(moment[j]).max())
        for key, value in zip(MOMENT_FIELDS, moment[j], strict=True):
            small = m == 0 or abs(value) <= tol * m
            columns[key].append(numbers.named(key, j, 0.0 if small else
                                              _on_grid(value, first)))
        columns["M"].append(numbers.named("M", j, _clean(m)))
        joint = joints.get(j)
        drive = (joint.armature, joint.friction, joint.damping) if joint else (0.0,) * 3
        for key, value in zip(DRIVE_FIELDS, drive, strict=True):  # IA, FS, FV
            columns[key].append(numbers.named(key, j, _clean(value)))
        for key in WRENCH_FIELDS:
            columns[key].append(sympy.Integer(0))
    return columns


def _gravity(W0: np.ndarray, g: float, tol: float, numbers: _Numbers) -> list[sympy.Expr]:
    G = W0[:3, :3].T @ np.array([0.0, 0.0, -g])
    return [numbers.named("G", k, _snap_length(v, tol * max(g, 1.0)))
            for k, v in enumerate(G, start=1)]


def _limits(tree: _Tree) -> dict[int, JointLimit]:
    limits = {}
    for j, joint in enumerate(tree.moving, start=1):
        limit = joint.limit or UrdfLimit()
        bounded = joint.type != "continuous"
        limits[j] = JointLimit(joint.name, limit.lower if bounded else None,
                               limit.upper if bounded else None, limit.effort, limit.velocity)
    return limits


def read_urdf(source: str | os.PathLike[str] | bytes, *, symbolic: bool = False,
              tol: float = 1e-9, lock: Mapping[str, float] | None = None,
              merge_fixed: bool = False, mimic: str = "refuse",
              gravity: float = STANDARD_GRAVITY) -> UrdfMapping:
    """Read a URDF as an MDH robot, with the map between the URDF and the frames.

    Parameters
    ----------
    source : str, path or bytes
        A file path, or the URDF text itself (a string starting with ``<``).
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
    gravity : float
        Magnitude of gravity, along −z of the URDF's world.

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
    document = parse_urdf(source)
    if mimic not in ("refuse", "independent"):
        raise ValueError(f"mimic: expected 'refuse' or 'independent', got {mimic!r}")
    tree = _build_tree(document, dict(lock or {}), mimic)
    count = len(tree.moving) + (0 if merge_fixed else len(tree.fixed))
    if count > MAX_URDF_FRAMES:
        raise document.error(f"the robot would have {count} MDH frames, more than "
                             f"{MAX_URDF_FRAMES} (symoro.io.urdf_mdh.MAX_URDF_FRAMES)")
    lines = _axis_lines(tree)
    W, params = _place_frames(tree, lines, tol)
    n = len(tree.moving)
    frames = [(tree.ant[j - 1], 1 if tree.moving[j - 1].type == "prismatic" else 0,
               params[j - 1]) for j in range(1, n + 1)]
    placements = {tree.root: LinkPlacement(0, _inverse(W[0]))}
    for j, joint in enumerate(tree.moving, start=1):
        placements[joint.child] = LinkPlacement(j, _inverse(W[j]) @ tree.pose[joint.child])
    for name, body in tree.body.items():
        if body == 0 and name not in placements:  # welded to the base
            placements[name] = LinkPlacement(0, _inverse(W[0]) @ tree.pose[name])
    for name in tree.fixed:  # by body, then in the file's order
        body = tree.body[name]
        offset = _inverse(W[body]) @ tree.pose[name]
        if merge_fixed:
            placements[name] = LinkPlacement(body, offset)
            continue
        constants = _decompose(offset, tol)
        W.append(W[body] @ mdh_matrix(*constants))
        frames.append((body, 2, constants))
        placements[name] = LinkPlacement(len(frames), _inverse(W[-1]) @ tree.pose[name])
    placements = {name: placements[name] for name in document.links}
    _check_right_angles(document, frames, tol)
    numbers = _Numbers(symbolic, wide=len(frames) >= 10)
    columns = _geometry(tree, frames, numbers)
    dynamics = _dynamics(tree, len(frames), placements, tol, numbers)
    Z = _snap_rotation(W[0], tol)
    G = _gravity(Z, gravity, tol, numbers)
    try:
        robot = Robot.from_table(
            document.name, ant=columns["ant"], sigma=columns["sigma"],
            gamma=columns["gamma"], b=columns["b"], alpha=columns["alpha"], d=columns["d"],
            theta=columns["theta"], r=columns["r"], dynamics=dynamics, G=G,
            Z=_base_placement(Z))
    except RobotError as error:
        raise document.error(f"the MDH robot is not valid: {error}") from None
    return UrdfMapping(robot=robot, values=numbers.values,
                       joints={joint.name: j for j, joint in enumerate(tree.moving, start=1)},
                       links=placements, limits=_limits(tree), locked=dict(lock or {}),
                       document=document)


def load_urdf(source: str | os.PathLike[str] | bytes, *, symbolic: bool = False,
              tol: float = 1e-9, lock: Mapping[str, float] | None = None,
              merge_fixed: bool = False, mimic: str = "refuse",
              gravity: float = STANDARD_GRAVITY) -> Robot:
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
                     mimic=mimic, gravity=gravity).robot


# -- writing ----------------------------------------------------------------------------------

def _number(value: sympy.Expr, where: str) -> float:
    if value.free_symbols:
        names = ", ".join(sorted(s.name for s in value.free_symbols))
        raise ValueError(f"{where}: needs a numeric value for {names} (pass values=...)")
    return float(value)


def _check_writable(robot: Robot) -> None:
    if robot.n_loops:
        raise ValueError(f"{robot.name}: URDF describes trees only; this robot has "
                         f"{robot.n_loops} closed loop(s)")
    if robot.has_moving_base:
        raise ValueError(f"{robot.name}: a floating or mobile base has no URDF form here")
    flexible = [joint.j for joint in robot.joints if joint.eta]
    if flexible:
        raise ValueError(f"{robot.name}: URDF has no flexible joints (eta = 1 at joint(s) "
                         f"{', '.join(map(str, flexible))})")


def _world_placement(robot: Robot) -> np.ndarray:
    """``Z``, turned when needed so that gravity is along −z of the URDF's world."""
    Z = np.array([_number(v, "Z") for v in robot.Z]).reshape(4, 4)
    G = Z[:3, :3] @ np.array([_number(g, "G") for g in robot.G])
    norm = float(np.linalg.norm(G))
    if norm == 0 or np.allclose(G / norm, -_E3, atol=1e-12):
        return Z
    B = np.eye(4)
    B[:3, :3] = _frame_with_z(-G / norm, _E1)
    turned: np.ndarray = _inverse(B) @ Z
    return turned


def _link_inertial(robot: Robot, j: int) -> UrdfInertial | None:
    link = robot.link(j)
    m = _number(link.M, f"M, link {j}")
    ms = np.array([_number(getattr(link, k), f"{k}, link {j}") for k in MOMENT_FIELDS])
    J = np.array([[_number(x, f"inertia, link {j}") for x in row]
                  for row in link.inertia.tolist()])
    if m == 0 and np.any(ms):
        raise ValueError(f"{robot.name}, link {j}: a first moment without mass")
    if m == 0 and not np.any(J):
        return None
    c = ms / m if m else np.zeros(3)
    T = np.eye(4)
    T[:3, 3] = c
    return UrdfInertial(mass=m, origin=T, inertia=inertia_about_com(m, c, J))


def urdf_document(robot: Robot, values: Mapping[str, float] | None = None, *,
                  limits: Mapping[int, JointLimit] | None = None,
                  link_names: Mapping[int, str] | None = None,
                  joint_names: Mapping[int, str] | None = None) -> UrdfDocument:
    """The URDF document of a robot (see :func:`save_urdf`)."""
    _check_writable(robot)
    if values:
        state = {s.name for s in robot.state_symbols()}
        robot = robot.subs({k: v for k, v in values.items() if k not in state})
    link_names = dict(link_names or {})
    joint_names = dict(joint_names or {})
    names = {j: link_names.get(j, f"link{j}") for j in range(robot.nf + 1)}
    links = {names[0]: UrdfLink(names[0])}
    joints: dict[str, UrdfJoint] = {}
    world = _world_placement(robot)
    if not np.array_equal(world, np.eye(4)):
        root = "world" if "world" not in names.values() else "world_root"
        links = {root: UrdfLink(root), **links}
        joints[f"{names[0]}_placement"] = UrdfJoint(f"{names[0]}_placement", "fixed", root,
                                                    names[0], world, _E3)
    for frame in robot.frames:
        j = frame.j
        at_zero = {frame.q: sympy.Integer(0)} if frame.q is not None else {}
        constants = [_number(getattr(frame, key).xreplace(at_zero), f"{key}, frame {j}")
                     for key in TRANSFORM_FIELDS]
        links[names[j]] = UrdfLink(names[j], inertial=_link_inertial(robot, j))
        link = robot.link(j)
        kind = ("revolute", "prismatic", "fixed")[frame.sigma]
        limit = None
        if limits and j in limits:
            given = limits[j]
            limit = UrdfLimit(given.lower, given.upper, given.effort, given.velocity)
        if kind == "revolute" and (limit is None or limit.lower is None):
            kind = "continuous"
        if kind == "prismatic" and limit is None:
            limit = UrdfLimit(effort=0.0, velocity=0.0)
        name = joint_names.get(j, f"joint{j}")
        joints[name] = UrdfJoint(
            name, kind, names[frame.ant], names[j], mdh_matrix(*constants), _E3.copy(),
            limit=limit, damping=_number(link.FV, f"FV, link {j}"),
            friction=_number(link.FS, f"FS, link {j}"),
            armature=_number(link.IA, f"IA, link {j}"))
    return UrdfDocument(name=robot.name, links=links, joints=joints)


def save_urdf(robot: Robot, values: Mapping[str, float] | None = None,
              path: str | os.PathLike[str] | None = None, *,
              limits: Mapping[int, JointLimit] | None = None,
              link_names: Mapping[int, str] | None = None,
              joint_names: Mapping[int, str] | None = None) -> str:
    """Write a robot as a URDF: one link per MDH frame, its joint placed at q = 0.

    Link j's frame is MDH frame j (``link0`` the base), joint j's axis is its z axis, so the
    URDF joint positions are the MDH joint variables.  Link j's ``<inertial>`` is at its
    centre of mass (``MS/M``) with the inertia about it; FV and FS are the joint's damping
    and friction, IA symoro's ``symoro:armature`` attribute (other readers ignore it).  The
    placement Z of frame 0 is a fixed joint from a ``world`` link, turned if needed so that
    G points along −z of the world (URDF has no gravity of its own).

    Parameters
    ----------
    robot : Robot
        A fixed-base tree (no closed loop, no flexible joint).
    values : mapping, optional
        Numbers for the symbolic parameters.
    path : path, optional
        Where to write; the text is returned in any case.
    limits : mapping, optional
        Frame -> :class:`JointLimit` (e.g. :attr:`UrdfMapping.limits`); a revolute joint
        without position limits is written ``continuous``.
    link_names, joint_names : mapping, optional
        Names by frame instead of ``link{j}``, ``joint{j}``.

    Examples
    --------
    >>> import symoro as sm
    >>> text = save_urdf(sm.robots.load("rx90"), sm.robots.values("rx90"))
    >>> robot = load_urdf(text)
    >>> robot.nl, [f.d for f in robot.frames][2]
    (6, 0.450000000000000)
    """
    text = format_urdf(urdf_document(robot, values, limits=limits, link_names=link_names,
                                     joint_names=joint_names),
                       comment=f"{robot.name}: written by symoro from its MDH description")
    if path is not None:
        with open(path, "w", encoding="utf-8") as handle:
            handle.write(text)
    return text

