"""MuJoCo's MJCF as a URDF document: the same conversion to MDH frames serves both.

MuJoCo compiles an MJCF file into a tree of bodies, each placed in its parent by ``pos`` and
``quat`` and moved by its joints, in order: a ``hinge`` turns the body about an axis through
the joint's ``pos`` (in the body frame), a ``slide`` moves it along one, by the joint position
less its ``ref``; inertias come from ``<inertial>`` or from the geoms (``inertiafromgeom``).
:func:`mjcf_document` reads that compiled model (the ``mujoco`` package, an optional extra:
``pip install symoro[mjcf]``) and writes it as a :class:`~symoro.io.urdf.UrdfDocument`: a
body's joints become URDF joints in a chain of massless links (``body/joint``), its inertia
the inertial of the link named after it; :func:`read_mjcf` converts that document as
:func:`~symoro.io.urdf_mdh.read_urdf` converts a URDF, so that every MJCF joint position is
an MDH joint variable, and ``UrdfMapping.links`` gives each body's
frame.  The rotor inertia (``armature``), ``damping`` and ``frictionloss`` of a joint are IA,
FV and FS; gravity is the model's ``opt.gravity``.

A body attached to the world by a ``free`` joint is a floating base (``floating=None``, the
default, takes it so; ``False`` welds it where it is).  What a tree of one-degree-of-freedom
joints cannot hold is refused with a :class:`~symoro.io.urdf.UrdfError` naming the element:
``ball`` joints, ``free`` joints inside the tree, equality constraints (other free bodies
than the robot's are left out with a warning);
tendons (which act through actuators and passive forces, outside the rigid-body model) are
reported with a :class:`~symoro.io.urdf.UrdfWarning`.  The XML goes through the same safe
reader as a URDF (no document type, no entity) before MuJoCo compiles it.

Examples
--------
>>> import symoro as sm
>>> mapping = sm.read_mjcf('''<mujoco model="pendulum"><worldbody>
...   <body name="pole" pos="0 0 1"><joint name="hinge" type="hinge" axis="0 1 0"/>
...     <geom type="capsule" fromto="0 0 0 0 0 -0.5" size="0.02" mass="1"/></body>
... </worldbody></mujoco>''')
>>> mapping.joints, mapping.robot.G            # z1 along the hinge: gravity along y1
({'hinge': 1}, (0, 9.81000000000000, 0))
>>> mapping.robot.link(1).M, mapping.robot.link(1).MY   # the pole's centre 0.25 m down
(1.00000000000000, 0.250000000000000)
"""

from __future__ import annotations

import os
import warnings
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from symoro.core.frames import quaternion_rotation
from symoro.io.urdf import (
    UrdfDocument,
    UrdfError,
    UrdfInertial,
    UrdfJoint,
    UrdfLimit,
    UrdfLink,
    UrdfWarning,
    _parse_xml,
    _source,
)
from symoro.io.urdf_mapping import UrdfMapping
from symoro.io.urdf_mdh import read_urdf
from symoro.io.urdf_tree import _axis_motion
from symoro.robot import Robot

__all__ = ["mjcf_document", "read_mjcf", "load_mjcf"]

_HINGE, _SLIDE, _BALL, _FREE = 3, 2, 1, 0  # mujoco.mjtJoint


def _mujoco() -> Any:
    try:
        import mujoco  # why: optional dependency
    except ImportError as error:
        raise ImportError("reading MJCF needs MuJoCo: pip install 'symoro[mjcf]'") from error
    return mujoco


def _rotation(quaternion: np.ndarray) -> np.ndarray:
    """The rotation of MuJoCo's unit quaternion ``(w, x, y, z)``."""
    return quaternion_rotation(*(float(c) for c in quaternion))


def _placement(position: np.ndarray, rotation: np.ndarray | None = None) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = position
    if rotation is not None:
        T[:3, :3] = rotation
    return T


class _Compiled:
    """The compiled MuJoCo model with names, and what a tree of 1-DOF joints refuses."""

    def __init__(self, model: Any, file: str) -> None:
        self.model, self.file = model, file
        mujoco = _mujoco()
        self.body_name = [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, i) or f"body{i}"
                          for i in range(model.nbody)]
        self.joint_name = [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, i) or f"joint{i}"
                           for i in range(model.njnt)]

    def error(self, reason: str, element: str | None = None) -> UrdfError:
        return UrdfError(reason, file=self.file, element=element)

    def check(self) -> None:
        model = self.model
        if model.neq:
            raise self.error(f"{model.neq} equality constraint(s) couple joints or bodies: "
                             "symoro models trees of joints (remove the <equality>)",
                             "<equality>")
        for j in range(model.njnt):
            kind, body = int(model.jnt_type[j]), int(model.jnt_bodyid[j])
            element = f'<joint name="{self.joint_name[j]}">'
            if kind == _BALL:
                raise self.error("a ball joint (3 DOF) is not a joint of the MDH notation: "
                                 "write it as three hinges", element)
            if kind == _FREE and int(model.body_parentid[body]) != 0:
                raise self.error("a free joint inside the tree: only a body attached to the "
                                 "world may float", element)
        springs = [self.joint_name[j] for j in range(model.njnt) if model.jnt_stiffness[j]]
        if springs:
            warnings.warn(f"{self.file}: the stiffness of joint(s) {', '.join(springs[:5])} "
                          "is not modelled (a spring torque to add to Γ)", UrdfWarning,
                          stacklevel=4)
        if model.ntendon:
            warnings.warn(f"{self.file}: {model.ntendon} tendon(s) are not modelled (they act "
                          "through actuators and passive forces: give their torques as Γ)",
                          UrdfWarning, stacklevel=4)


    def free_bodies(self) -> list[int]:
        """The bodies with a free joint, the robot first: the one carrying the most bodies
        (others, a ball to play with, are scenery, left out with a warning)."""
        model = self.model
        free = [int(model.jnt_bodyid[j]) for j in range(model.njnt)
                if int(model.jnt_type[j]) == _FREE]
        free.sort(key=lambda body: -int(np.sum(model.body_rootid == body)))
        for other in free[1:]:
            warnings.warn(f"{self.file}: body '{self.body_name[other]}' floats on its own: "
                          "not part of the robot, left out", UrdfWarning, stacklevel=3)
        return free

    def left_out(self, body: int, root: int, floats: bool, free: list[int]) -> bool:
        """The root itself, a free body of its own and what it carries, and with a floating
        base the scenery on the world (the floor, obstacles)."""
        model = self.model
        if body == root or int(model.body_rootid[body]) in free[1:]:
            return True
        if floats and int(model.body_parentid[body]) == 0:
            if int(model.body_jntnum[body]):
                raise self.error("a second body moving on the world besides the floating "
                                 "base", f'<body name="{self.body_name[body]}">')
            return True
        return False

    def placement(self, body: int, welded: bool) -> np.ndarray:
        """A body's frame in its parent's at q = 0; a free body welded where its free joint
        first puts it."""
        model = self.model
        if welded:
            start = int(model.jnt_qposadr[int(model.body_jntadr[body])])
            pose = np.array(model.qpos0[start:start + 7], dtype=float)
            return _placement(pose[:3], _rotation(pose[3:]))
        return _placement(np.array(model.body_pos[body], dtype=float),
                          _rotation(np.array(model.body_quat[body], dtype=float)))


def _inertial(model: Any, body: int) -> UrdfInertial | None:
    mass = float(model.body_mass[body])
    if mass <= 0 and not np.any(model.body_inertia[body]):
        return None
    origin = _placement(np.array(model.body_ipos[body], dtype=float),
                        _rotation(np.array(model.body_iquat[body], dtype=float)))
    return UrdfInertial(mass=mass, origin=origin,
                        inertia=np.diag(np.array(model.body_inertia[body], dtype=float)))


def _body_joints(compiled: _Compiled, body: int, parent: str, placement: np.ndarray
                 ) -> tuple[list[UrdfLink], list[UrdfJoint]]:
    """The links and joints of one body: its joints in a chain of massless links from
    ``parent`` (placed by ``placement``), then the body's own link."""
    model = compiled.model
    name = compiled.body_name[body]
    links: list[UrdfLink] = []
    joints: list[UrdfJoint] = []
    first, count = int(model.body_jntadr[body]), int(model.body_jntnum[body])
    moving = [j for j in range(first, first + count) if int(model.jnt_type[j]) != _FREE]
    origin, previous, at = placement, parent, np.zeros(3)
    for j in moving:
        kind = int(model.jnt_type[j])
        position = np.array(model.jnt_pos[j], dtype=float)
        axis = np.array(model.jnt_axis[j], dtype=float)
        axis = axis / np.linalg.norm(axis)
        dof = int(model.jnt_dofadr[j])
        ref = float(model.qpos0[int(model.jnt_qposadr[j])])
        limit = None
        if bool(model.jnt_limited[j]):
            lower, upper = (float(v) for v in model.jnt_range[j])
            limit = UrdfLimit(lower=lower, upper=upper)
        link = f"{name}/{compiled.joint_name[j]}"
        # the joint's ref undone at q = 0: MuJoCo moves by q − ref from the model's pose
        joint_origin = origin @ _placement(position - at) @ _axis_motion(kind == _SLIDE, axis,
                                                                         -ref)
        joints.append(UrdfJoint(
            name=compiled.joint_name[j], type="revolute" if kind == _HINGE and limit
            else "continuous" if kind == _HINGE else "prismatic", parent=previous,
            child=link, origin=joint_origin, axis=axis, limit=limit,
            damping=float(model.dof_damping[dof]), friction=float(model.dof_frictionloss[dof]),
            armature=float(model.dof_armature[dof])))
        links.append(UrdfLink(link))
        origin, previous, at = np.eye(4), link, position
    links.append(UrdfLink(name, inertial=_inertial(model, body)))
    joints.append(UrdfJoint(name=f"{name}/weld", type="fixed", parent=previous, child=name,
                            origin=origin @ _placement(-at), axis=np.array([1.0, 0.0, 0.0])))
    return links, joints


def _compile(source: str | os.PathLike[str] | bytes, data: bytes, file: str,
             directory: str | None) -> Any:
    """MuJoCo's compiled model, after the safe reader (no document type, no entity)."""
    mujoco = _mujoco()
    _parse_xml(data, file)
    said: list[str] = []
    # MuJoCo's own warnings would go to MUJOCO_LOG.TXT in the working directory: they are
    # the compiler's remarks on the file, so they become UrdfWarnings naming it
    previous = mujoco.get_mju_user_warning()
    mujoco.set_mju_user_warning(said.append)
    try:
        if directory is not None:
            return mujoco.MjModel.from_xml_path(str(Path(str(source)).resolve()))
        return mujoco.MjModel.from_xml_string(data.decode("utf-8"))
    except ValueError as error:
        raise UrdfError(f"MuJoCo does not compile it: {error}", file=file) from None
    finally:
        mujoco.set_mju_user_warning(previous)
        for text in said:
            warnings.warn(f"{file}: MuJoCo: {text}", UrdfWarning, stacklevel=4)


def mjcf_document(source: str | os.PathLike[str] | bytes, *,
                  floating: bool | None = None) -> tuple[UrdfDocument, bool, np.ndarray]:
    """The compiled MJCF model as a URDF document, whether its base floats, and gravity
    in the world (zero when the model disables it).

    Parameters
    ----------
    source : path, str or bytes
        An MJCF file, or its text (a string starting with ``<``).
    floating : bool or None
        The base floats (a body attached to the world by a free joint is the root link);
        ``None``: when there is such a body.

    Raises
    ------
    UrdfError
        Naming the element: what MuJoCo refuses, unsafe XML, ball joints, free joints in
        the tree, equality constraints.
    """
    data, file, directory = _source(source)
    compiled = _Compiled(_compile(source, data, file, directory), file)
    compiled.check()
    model = compiled.model
    free = compiled.free_bodies()
    floats = bool(free) if floating is None else floating
    if floats and not free:
        raise compiled.error("floating=True, but no body is attached to the world by a free "
                             "joint", "<worldbody>")
    root = free[0] if floats else 0
    name = compiled.body_name[root]
    links = {name: UrdfLink(name, inertial=_inertial(model, root) if floats else None)}
    joints: dict[str, UrdfJoint] = {}
    for body in range(1, model.nbody):
        if compiled.left_out(body, root, floats, free):
            continue
        new_links, new_joints = _body_joints(
            compiled, body, compiled.body_name[int(model.body_parentid[body])],
            compiled.placement(body, welded=not floats and body in free))
        links.update((link.name, link) for link in new_links)
        joints.update((joint.name, joint) for joint in new_joints)
    mujoco = _mujoco()
    off = int(model.opt.disableflags) & int(mujoco.mjtDisableBit.mjDSBL_GRAVITY)
    gravity = np.zeros(3) if off else np.array(model.opt.gravity, dtype=float)
    title = bytes(model.names).split(b"\0", 1)[0].decode("utf-8", "replace")
    document = UrdfDocument(name=title or "mjcf",
                            links=links, joints=joints, file=file, directory=directory,
                            text=data.decode("utf-8", "replace"))
    return document, floats, gravity


def read_mjcf(source: str | os.PathLike[str] | bytes, *, symbolic: bool = False,
              tol: float = 1e-9, lock: Mapping[str, float] | None = None,
              merge_fixed: bool = True, floating: bool | None = None) -> UrdfMapping:
    """Read an MJCF model as an MDH robot (see the module), with the map to its bodies.

    The options are those of :func:`~symoro.io.urdf_mdh.read_urdf`; ``merge_fixed`` is
    True by default here: the massless links of a body's joint chain and its welded
    children join their body's frame rather than becoming fixed frames.

    Examples
    --------
    >>> import symoro as sm
    >>> robot = sm.load_mjcf('''<mujoco><worldbody><body name="cart">
    ...   <joint name="x" type="slide" axis="1 0 0"/><geom type="box" size="0.1 0.1 0.1"
    ...   mass="1"/></body></worldbody></mujoco>''')
    >>> robot.frame(1).r
    r1
    """
    document, floats, gravity = mjcf_document(source, floating=floating)
    return read_urdf(document, symbolic=symbolic, tol=tol, lock=lock, merge_fixed=merge_fixed,
                     mimic="refuse", gravity=tuple(float(v) for v in gravity),
                     floating=floats)


def load_mjcf(source: str | os.PathLike[str] | bytes, **options: Any) -> Robot:
    """Read an MJCF model as an MDH robot (:func:`read_mjcf` says how; this returns it).

    Examples
    --------
    >>> import symoro as sm
    >>> sm.load_mjcf('''<mujoco model="arm"><worldbody><body name="upper">
    ...   <joint name="shoulder" type="hinge" axis="0 0 1"/><geom size="0.1" mass="1"/>
    ...   </body></worldbody></mujoco>''')
    <Robot 'arm': simple, NL=1, NJ=1, NF=1>
    """
    return read_mjcf(source, **options).robot

