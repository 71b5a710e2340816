"""The dynamic parameters of a URDF robot: ``<inertial>`` and ``<dynamics>`` in MDH frames.

Each URDF link's inertial parameters are moved from its ``<inertial>`` frame to the MDH frame
it is fixed to and summed over the links of a frame (guide §3.5.1: the tensor about Oj,
``jJj = R I_c Rᵀ + M (|c|² I₃ − c cᵀ)``, and ``jMSj = M c``); damping and friction are FV and
FS, ``symoro:armature`` IA; gravity, along −z of the world, is given in frame 0 (guide §3.2).

Examples
--------
>>> import numpy as np
>>> from symoro.io.urdf import UrdfInertial
>>> from symoro.io.urdf_inertials import _about_origin
>>> T = np.eye(4)
>>> T[:3, 3] = [0.0, 0.0, 0.5]
>>> m, ms, J = _about_origin(UrdfInertial(2.0, T, np.zeros((3, 3))), np.eye(4))
>>> m, ms.tolist(), float(J[0, 0])
(2.0, [0.0, 0.0, 1.0], 0.5)
"""

from __future__ import annotations

from typing import Sequence

import numpy as np
import sympy

from symoro.core.parallel_axis import inertia_about_origin
from symoro.io.urdf import UrdfInertial
from symoro.io.urdf_mapping import LinkPlacement
from symoro.io.urdf_numbers import _ROUND_OFF, _Numbers, _snap_length, _tidy, _zero, place
from symoro.io.urdf_tree import _Tree
from symoro.robot import DRIVE_FIELDS, DYNAMIC_FIELDS, INERTIA_FIELDS, MOMENT_FIELDS, WRENCH_FIELDS

__all__: list[str] = []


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


def _frame_inertials(tree: _Tree, nf: int, placements: dict[str, LinkPlacement],
                     floating: bool = False) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Mass, first moment and inertia about Oj of frames 0..nf, summed over their links
    (frame 0's only for a floating base: a fixed base needs none)."""
    mass = np.zeros(nf + 1)
    moment = np.zeros((nf + 1, 3))
    inertia = np.zeros((nf + 1, 3, 3))
    for name, link in tree.document.links.items():
        placement = placements[name]
        if link.inertial is None or (placement.frame == 0 and not floating):
            continue
        m, ms, J = _about_origin(link.inertial, placement.offset)
        mass[placement.frame] += m
        moment[placement.frame] += ms
        inertia[placement.frame] += J
    return mass, moment, inertia


def _inertia_values(J: np.ndarray, m: float, tol: float) -> list[float]:
    """XX … ZZ of a frame: zero below ``m tol²`` (the mass at a distance tol: round-off of
    the frame's placement), products zero below ``tol`` times the moments, moments below
    the round-off of turning the tensor (``_ROUND_OFF`` times the largest)."""
    scale = max(abs(J[0, 0]), abs(J[1, 1]), abs(J[2, 2]))
    scale = 0.0 if scale <= m * tol * tol else scale
    return [_zero(J[row, col], scale == 0 or abs(J[row, col]) <= (
        tol if row != col else _ROUND_OFF) * scale, key) for key, row, col in _INERTIA_KEYS]


def _moment_values(ms: np.ndarray, m: float, tol: float) -> list[float]:
    """MX, MY, MZ of a frame: zero below ``tol`` times the mass."""
    return [_zero(value, m == 0 or abs(value) <= tol * m, key)
            for key, value in zip(MOMENT_FIELDS, ms, strict=True)]


def _dynamics(tree: _Tree, nf: int, placements: dict[str, LinkPlacement], tol: float,
              numbers: _Numbers, floating: bool = False,
              frame_of: dict[int, int] | None = None) -> dict[str, list[sympy.Expr]]:
    """The dynamic columns XX … CZ of frames 1..nf, and of the base (link 0) when it floats
    (the inertials summed in each frame; ``frame_of[j]`` is moving joint j's frame)."""
    mass, moment, inertia = _frame_inertials(tree, nf, placements, floating)
    columns: dict[str, list[sympy.Expr]] = {key: [] for key in DYNAMIC_FIELDS}
    joints = {(frame_of[j] if frame_of else j): joint
              for j, joint in enumerate(tree.moving, start=1)}
    for j in range(0 if floating else 1, nf + 1):
        m = mass[j]
        with place(f"link {j}"):
            inertias = _inertia_values(inertia[j], m, tol)
            moments = _moment_values(moment[j], m, tol)
        for (key, _, _), value in zip(_INERTIA_KEYS, inertias, strict=True):
            columns[key].append(numbers.named(key, j, value))
        for key, value in zip(MOMENT_FIELDS, moments, strict=True):
            columns[key].append(numbers.named(key, j, value))
        columns["M"].append(numbers.named("M", j, _tidy(m)))
        joint = joints.get(j)
        drive = (joint.armature, joint.friction, joint.damping) if joint else (0.0,) * 3
        for key, value in zip(DRIVE_FIELDS, drive, strict=True):  # IA, FS, FV
            columns[key].append(numbers.named(key, j, _tidy(value)))
        for key in WRENCH_FIELDS:
            columns[key].append(sympy.Integer(0))
    return columns


def _gravity(W0: np.ndarray, g: float | Sequence[float], tol: float, numbers: _Numbers
             ) -> list[sympy.Expr]:
    """Gravity in frame 0: ``g`` is its magnitude along −z of the world, or its vector."""
    world = (np.array([0.0, 0.0, -float(g)]) if isinstance(g, (int, float))
             else np.asarray(g, dtype=float))
    G = W0[:3, :3].T @ world
    scale = max(float(np.linalg.norm(world)), 1.0)
    return [numbers.named("G", k, _snap_length(v, tol * scale, f"G{k}"))
            for k, v in enumerate(G, start=1)]
