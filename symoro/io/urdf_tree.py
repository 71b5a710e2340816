"""The URDF tree as the MDH notation sees it: bodies, moving joints and their order.

Links welded by fixed joints (or by locked ones) form one body; each moving joint gives
frame j, numbered depth first in the file's order so that a(j) < j and a branch's frames are
consecutive (guide §1.4, tree structures).  The placements of the links at q = 0 are computed
here; the frames are laid on them by :mod:`symoro.io.urdf_frames`.

Examples
--------
>>> from symoro.io.urdf import parse_urdf
>>> from symoro.io.urdf_tree import _build_tree
>>> tree = _build_tree(parse_urdf('''<robot name="r"><link name="a"/><link name="b"/>
...   <joint name="q" type="continuous"><parent link="a"/><child link="b"/>
...   <axis xyz="0 0 1"/></joint></robot>'''), {}, "refuse")
>>> tree.root, [joint.name for joint in tree.moving], tree.body
('a', ['q'], {'a': 0, 'b': 1})
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Mapping

import numpy as np

from symoro.core.frames import numeric_transform
from symoro.io.urdf import UrdfDocument, UrdfJoint, UrdfLimit
from symoro.io.urdf_mapping import JointLimit
from symoro.io.urdf_numbers import _E1, _frame_with_z, _inverse

__all__: list[str] = []


def _axis_motion(prismatic: bool, axis: np.ndarray, value: float) -> np.ndarray:
    """A turn about (or a slide along) a unit axis through the origin by ``value``."""
    if value == 0:
        return np.eye(4)
    B = np.eye(4)
    B[:3, :3] = _frame_with_z(axis, _E1)
    motion: np.ndarray = (B @ numeric_transform([("Tz" if prismatic else "Rz", value)])
                          @ _inverse(B))
    return motion


def _motion(joint: UrdfJoint, value: float) -> np.ndarray:
    """The joint's own motion at a position (for locked joints)."""
    if not joint.moving:
        return np.eye(4)
    return _axis_motion(joint.type == "prismatic", joint.axis, value)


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


def _limits(tree: _Tree, frame_of: Mapping[int, int] | None = None) -> dict[int, JointLimit]:
    """The ``<limit>`` of each moving joint by MDH frame (``frame_of[j]`` for joint j)."""
    limits = {}
    for k, joint in enumerate(tree.moving, start=1):
        j = frame_of[k] if frame_of else k
        limit = joint.limit or UrdfLimit()
        bounded = joint.type != "continuous"
        limits[j] = JointLimit(joint.name, limit.lower if bounded else None,
                               limit.upper if bounded else None, limit.effort, limit.velocity)
    return limits
