"""Writing a robot as a URDF: one link per MDH frame, its joint placed at q = 0.

The writer inverts :func:`symoro.io.urdf_mdh.read_urdf` on the robots it can: a tree (guide
§1.4) on a fixed or a floating base, without flexible joints.  Joint j is placed by
``mdh_matrix`` of frame j's constants at q = 0 (guide eq. 1.2 and §1.4, eq. 1.3) with its
axis along z, so the URDF joint positions are the MDH joint variables; link j's
``<inertial>`` is at its centre of mass with the inertia about it (guide §3.5.1); the
placement Z of frame 0 is a fixed joint from a world
link, turned so that gravity points along −z.  A floating base is the root link itself,
link 0 with its inertia, as URDF tools expect (they add the free joint: Pinocchio's
``JointModelFreeFlyer``, ``read_urdf(..., floating=True)``).

Examples
--------
>>> import symoro as sm
>>> from symoro.io.urdf_write import urdf_document
>>> document = urdf_document(sm.robots.load("rx90"), sm.robots.values("rx90"))
>>> list(document.joints)[:3], document.joints["joint2"].type
(['joint1', 'joint2', 'joint3'], 'continuous')
"""

from __future__ import annotations

import os
from typing import Mapping

import numpy as np
import sympy

from symoro.core.frames import mdh_matrix
from symoro.core.parallel_axis import inertia_about_com
from symoro.io.urdf import UrdfDocument, UrdfInertial, UrdfJoint, UrdfLimit, UrdfLink, format_urdf
from symoro.io.urdf_mapping import JointLimit
from symoro.io.urdf_numbers import _E1, _E3, _frame_with_z, _inverse
from symoro.robot import MOMENT_FIELDS, TRANSFORM_FIELDS, Robot

#: Relative size of the round-off left by the parallel-axis theorem (a few ulps of 1).
_ROUND_OFF = 1e-14

__all__ = ["urdf_document", "save_urdf"]


def _number(value: sympy.Expr, where: str) -> float:
    if value.free_symbols:
        names = ", ".join(sorted(s.name for s in value.free_symbols))
        raise ValueError(f"{where}: needs a numeric value for {names} (pass values=...)")
    return float(value)


def _check_writable(robot: Robot) -> None:
    if robot.n_loops:
        raise ValueError(f"{robot.name}: URDF describes trees only; this robot has "
                         f"{robot.n_loops} closed loop(s)")
    if robot.is_mobile:
        raise ValueError(f"{robot.name}: a wheeled mobile base has no URDF form here (its "
                         "rolling constraints are not URDF joints)")
    flexible = [joint.j for joint in robot.joints if joint.eta]
    if flexible:
        raise ValueError(f"{robot.name}: URDF has no flexible joints (eta = 1 at joint(s) "
                         f"{', '.join(map(str, flexible))})")


def _world_placement(robot: Robot) -> np.ndarray:
    """``Z``, turned when needed so that gravity is along −z of the URDF's world."""
    Z = np.array([_number(v, "Z") for v in robot.Z]).reshape(4, 4)
    G = Z[:3, :3] @ np.array([_number(g, "G") for g in robot.G])
    norm = float(np.linalg.norm(G))
    # within 1e-9 rad: G is snapped within tol of Z's axes when read, so no turn is due
    if norm == 0 or np.allclose(G / norm, -_E3, atol=1e-9):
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
    about_com = inertia_about_com(m, c, J)
    # the parallel-axis subtraction leaves round-off where the link is a point mass (or
    # a product vanishes): exact zeros, not -4e-15 that readers take for a negative moment
    scale = max(float(np.abs(J).max()), m * float(c @ c))
    about_com[np.abs(about_com) <= _ROUND_OFF * scale] = 0.0
    return UrdfInertial(mass=m, origin=T, inertia=about_com)


def _joint_limit(kind: str, given: JointLimit | None) -> tuple[str, UrdfLimit | None]:
    """The URDF type and ``<limit>`` of a moving or fixed joint, as urdfdom reads them.

    A revolute joint without position bounds is continuous, with a ``<limit>`` only when an
    effort or a velocity bound is known; revolute and prismatic joints need one.  urdfdom
    requires both effort and velocity in a ``<limit>``: a missing one is written 0
    (missing bounds are urdfdom's 0 too).
    """
    limit = given or JointLimit("")
    if kind == "revolute" and (limit.lower is None or limit.upper is None):
        kind = "continuous"
    if kind == "fixed" or (kind == "continuous" and limit.effort is None
                           and limit.velocity is None):
        return kind, None
    position = kind != "continuous"
    return kind, UrdfLimit(limit.lower if position else None, limit.upper if position else None,
                           _known(limit.effort), _known(limit.velocity))


def _known(value: float | None) -> float:
    return 0.0 if value is None else value


def _constants_at_zero(robot: Robot, j: int) -> list[float]:
    """γ, b, α, d, θ, r of frame j at q = 0, as numbers."""
    frame = robot.frame(j)
    at_zero = {frame.q: sympy.Integer(0)} if frame.q is not None else {}
    return [_number(getattr(frame, key).xreplace(at_zero), f"{key}, frame {j}")
            for key in TRANSFORM_FIELDS]


def _frame_joint(robot: Robot, j: int, parent: str, child: str, name: str,
                 origin: np.ndarray, given: JointLimit | None) -> UrdfJoint:
    """URDF joint j, from the link ``parent`` to link j, placed at q = 0 by ``origin``."""
    frame = robot.frame(j)
    link = robot.link(j)
    kind, limit = _joint_limit(("revolute", "prismatic", "fixed")[frame.sigma], given)
    return UrdfJoint(
        name, kind, parent, child, origin, _E3.copy(),
        limit=limit, damping=_number(link.FV, f"FV, link {j}"),
        friction=_number(link.FS, f"FS, link {j}"),
        armature=_number(link.IA, f"IA, link {j}"))


def _base(robot: Robot, names: Mapping[int, str]
          ) -> tuple[dict[str, UrdfLink], dict[str, UrdfJoint]]:
    """The base link (with its inertia if it floats: URDF tools add the free joint), and a
    world link placing it by Z when it is fixed and Z is not the identity."""
    joints: dict[str, UrdfJoint] = {}
    if robot.is_floating:
        return {names[0]: UrdfLink(names[0], inertial=_link_inertial(robot, 0))}, joints
    links = {names[0]: UrdfLink(names[0])}
    world = _world_placement(robot)
    if not np.array_equal(world, np.eye(4)):
        root = "world" if "world" not in names.values() else "world_root"
        links = {root: UrdfLink(root), **links}
        joints[f"{names[0]}_placement"] = UrdfJoint(f"{names[0]}_placement", "fixed", root,
                                                    names[0], world, _E3)
    return links, joints


def urdf_document(robot: Robot, values: Mapping[str, float] | None = None, *,
                  limits: Mapping[int, JointLimit] | None = None,
                  link_names: Mapping[int, str] | None = None,
                  joint_names: Mapping[int, str] | None = None) -> UrdfDocument:
    """The URDF document of a robot (see :func:`save_urdf`).

    Examples
    --------
    >>> import symoro as sm
    >>> document = urdf_document(sm.robots.load("rx90"), sm.robots.values("rx90"),
    ...                          link_names={0: "floor"})
    >>> list(document.links)[:3], document.joints["joint1"].parent
    (['floor', 'link1', 'link2'], 'floor')
    """
    _check_writable(robot)
    if values:
        state = {s.name for s in robot.state_symbols()}
        robot = robot.subs({k: v for k, v in values.items() if k not in state})
    link_names = dict(link_names or {})
    joint_names = dict(joint_names or {})
    names = {j: link_names.get(j, f"link{j}") for j in range(robot.nf + 1)}
    links, joints = _base(robot, names)
    # fixed frames between two joints (read_urdf puts them between almost parallel axes)
    # are no links of their own: their placement goes into the next joints' origins
    folded: dict[int, tuple[int, np.ndarray]] = {}
    parents = {frame.ant for frame in robot.frames}
    for frame in robot.frames:
        j = frame.j
        origin = mdh_matrix(*_constants_at_zero(robot, j))  # first: the same first error
        inertial = _link_inertial(robot, j)
        parent, before = folded.get(frame.ant, (frame.ant, np.eye(4)))
        if frame.sigma == 2 and j in parents and inertial is None and j not in link_names:
            folded[j] = (parent, before @ origin)
            continue
        links[names[j]] = UrdfLink(names[j], inertial=inertial)
        name = joint_names.get(j, f"joint{j}")
        joints[name] = _frame_joint(robot, j, names[parent], names[j], name, before @ origin,
                                    (limits or {}).get(j))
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
    G points along −z of the world (URDF has no gravity of its own).  A floating robot's
    root link is link 0 with its inertia, without a world link (read it back with
    ``floating=True``; its base motion and gravity are inputs, not in the file).

    Parameters
    ----------
    robot : Robot
        A tree on a fixed or floating base (no closed loop, no flexible joint, no wheels).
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
    >>> robot = sm.load_urdf(text)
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
