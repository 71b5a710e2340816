"""Placing the MDH frames on a URDF tree (guide §1.3–1.4).

Each moving joint's axis is a line of the world at q = 0 (``_axis_lines``, a prismatic
axis moved to cut its antecedent's); frame by frame from the base, xj is laid along the
common normal of zj and its first successor's axis and the constants γ, b, α, d, θ, r are
read off (``_place_frames``, guide §1.4, fig. 1.4); the welded links become fixed frames
(``_frame_placements``).  ``_geometry`` turns the constants into the columns of the
geometric table.  What :mod:`symoro.io.urdf_mdh` says of the frames is done here.

Examples
--------
>>> import numpy as np
>>> from symoro.io.urdf_frames import _normal_parameters
>>> _normal_parameters(np.array([0.4, 0.0, 0.0]), np.array([0.0, -1.0, 0.0]), 1e-9)
(0.0, 0.0, 1.5707963267948966, 0.4)
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import Any

import numpy as np
import sympy

from symoro.core.frames import mdh_matrix
from symoro.io.urdf import UrdfDocument
from symoro.io.urdf_mapping import FIXED_FRAME_TOL, LinkPlacement, UrdfWarning
from symoro.io.urdf_numbers import (
    _E1,
    _E3,
    _frame_with_z,
    _inverse,
    _Numbers,
    _snap_angle,
    _snap_length,
    _unit,
    place,
)
from symoro.io.urdf_tree import _Tree
from symoro.robot import TRANSFORM_FIELDS, indexed_name

__all__: list[str] = []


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
    return (_snap_angle(gamma, tol, "gamma"), _snap_length(b, tol, "b"),
            _snap_angle(alpha, tol, "alpha"), _snap_length(d, tol, "d"))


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
    return _snap_angle(math.atan2(u[1], u[0]), tol, "theta"), _snap_length(r, tol, "r")


def _in_frame(T: np.ndarray, line: tuple[np.ndarray, np.ndarray]
              ) -> tuple[np.ndarray, np.ndarray]:
    R, o = T[:3, :3], T[:3, 3]
    return R.T @ (line[0] - o), R.T @ line[1]


def _decompose(T: np.ndarray, tol: float, reach: float = math.inf) -> tuple[float, ...]:
    """γ, b, α, d, θ, r of a fixed frame placed by T in its antecedent, near enough.

    Angles and lengths are made exact within :data:`FIXED_FRAME_TOL` (the URDF link's offset keeps
    its exact placement): the common normal of two almost parallel axes lies far away, and
    URDF files often round π/2 to nine digits.  A frame whose common normal with its
    antecedent's axis lies beyond ``reach`` is placed with its z along the antecedent's
    (γ = α = 0): a link's frame is free, its offset keeps its placement.
    """
    angle_tol = max(tol, FIXED_FRAME_TOL)
    gamma, b, alpha, d = _normal_parameters(T[:3, 3], T[:3, 2], angle_tol)
    if abs(b) > reach:  # as if z were the antecedent's: what reading it back gives
        gamma, b, alpha, d = _normal_parameters(T[:3, 3], _E3, angle_tol)
        N = _inverse(mdh_matrix(gamma, b, alpha, d, 0.0, 0.0))
        return gamma, b, alpha, d, 0.0, _snap_length(float(N[2, :3] @ T[:3, 3] + N[2, 3]),
                                                     tol, "r")
    N = _inverse(mdh_matrix(gamma, b, alpha, d, 0.0, 0.0)) @ T
    theta = _snap_angle(math.atan2(N[1, 0], N[0, 0]), angle_tol, "theta")
    return gamma, b, alpha, d, theta, _snap_length(N[2, 3], tol, "r")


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


#: A common normal farther than this many times the robot's size from the links is not
#: used: a fixed frame is put between the two almost parallel axes instead.
REACH_FACTOR = 10.0
#: Axes closer to parallel than this (rad), but beyond ``tol``, get the same fixed frame:
#: the place of their common normal moves by the round-off of the numbers over the square
#: of their angle (1e-16 / 1e-6: the tables of a file and of its saved copy would differ).
ILL_CONDITIONED = 1e-3


@dataclass
class _Placed:
    """The frames laid on a URDF tree: world placements ``W[f]`` at q = 0 (``W[0]`` frame 0),
    ``frames[f - 1] = (a(f), σf, (γ, b, α, d, θ, r))`` and ``frame_of[j]``, the MDH frame of
    moving joint j (``tree.moving[j - 1]``; 0 for the base)."""

    W: list[np.ndarray]
    frames: list[tuple[int, int, tuple[float, ...]]]
    frame_of: dict[int, int]
    reach: float  # REACH_FACTOR times the robot's size: no frame farther


def _size(tree: _Tree, lines: list[tuple[np.ndarray, np.ndarray]]) -> float:
    """The robot's size at q = 0: the farthest link origin or axis point from the root (at
    least 0.1 m, so that a robot drawn at one point still has a scale)."""
    points = [T[:3, 3] for T in tree.pose.values()] + [point for point, _ in lines]
    return max([0.1] + [float(np.linalg.norm(point)) for point in points])


def _towards(P: np.ndarray, line: tuple[np.ndarray, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """The line through P's origin, normal to P's z, that cuts ``line`` (an axis almost
    parallel to z): the axis of a fixed frame whose common normals with both lie near P."""
    p, w = _in_frame(P, line)
    q = p - (p[2] / w[2]) * w  # where the line crosses P's xy plane
    u = np.array([q[0], q[1], 0.0])
    direction = _unit(u) if np.linalg.norm(u) > 1e-12 else _E1
    return P[:3, 3].copy(), P[:3, :3] @ direction


def _ill_conditioned(w: np.ndarray, tol: float) -> bool:
    """An axis (direction ``w`` in a frame) almost parallel to that frame's z, beyond tol."""
    return tol < math.hypot(w[0], w[1]) < ILL_CONDITIONED


def _warn_far(tree: _Tree, names: tuple[str, str],
              lines: tuple[tuple[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]],
              distance: float, reach: float, tol: float) -> None:
    angle = math.asin(min(1.0, float(np.linalg.norm(np.cross(lines[0][1], lines[1][1])))))
    where = (f"their common normal lies {distance:.3g} m away, beyond {reach:.3g} m (10 times "
             "the robot's size)" if distance > reach else
             f"the place of their common normal is ill-conditioned (under {ILL_CONDITIONED:g} "
             "rad)")
    warnings.warn(
        f"{tree.document.file}: the axes of {names[0]} and {names[1]} are almost parallel "
        f"({angle:.2g} rad apart): {where}; a fixed frame (sigma = 2) is put "
        f"between them, so that every frame stays near the links and the model is exact "
        f"(tol={10 ** math.ceil(math.log10(angle)):g}, now {tol:g}, would make them "
        f"parallel instead, moving the links by up to that angle times their distance)",
        UrdfWarning, stacklevel=5)


class _Placer:
    """Lays the frames of the moving joints one by one from the base (``_place_frames``).

    Nodes 1..n are the moving joints (``tree.moving[j - 1]``); fixed frames put between two
    almost parallel axes are n+1, n+2, … and go into ``order`` just before their child.
    """

    def __init__(self, tree: _Tree, lines: list[tuple[np.ndarray, np.ndarray]], tol: float,
                 floating: bool) -> None:
        n = len(tree.moving)
        self.tree, self.tol, self.floating = tree, tol, floating
        self.reach = REACH_FACTOR * _size(tree, lines)
        self.ant = {j: tree.ant[j - 1] for j in range(1, n + 1)}
        self.line = {j: lines[j - 1] for j in range(1, n + 1)}
        self.sigma = {j: 1 if tree.moving[j - 1].type == "prismatic" else 0
                      for j in range(1, n + 1)}
        self.label = {j: f"joint '{tree.moving[j - 1].name}'" for j in range(1, n + 1)}
        self.label[0] = f"the base '{tree.root}'"
        self.children: dict[int, list[int]] = {j: [] for j in range(0, n + 1)}
        for j in range(1, n + 1):
            self.children[self.ant[j]].append(j)
        self.order = list(range(1, n + 1))  # depth first already
        self.W = {0: np.eye(4)}
        self.params: dict[int, tuple[float, ...]] = {}

    def insert(self, h: int, k: int, P: np.ndarray) -> int:
        """A fixed frame between h and its child k, its axis through P's origin."""
        f = max(self.label) + 1
        self.ant[f], self.line[f], self.sigma[f] = h, _towards(P, self.line[k]), 2
        self.label[f] = f"the fixed frame before {self.label[k]}"
        self.children[h][self.children[h].index(k)] = f
        self.children[f], self.ant[k] = [k], f
        self.order.insert(self.order.index(k), f)
        return f

    def far(self, distance: float, direction: np.ndarray) -> bool:
        return abs(distance) > self.reach or _ill_conditioned(direction, self.tol)

    def own(self, j: int, N: np.ndarray) -> tuple[float, float]:
        """θj, rj towards j's first child (a fixed frame first if that child is too far)."""
        if not self.children[j]:
            return _own_parameters(None, self.tol)
        k = self.children[j][0]
        successor = _in_frame(N, self.line[k])
        theta, r = _own_parameters(successor, self.tol)
        if self.far(r, successor[1]):
            _warn_far(self.tree, (self.label[j], self.label[k]), (self.line[j], self.line[k]),
                      abs(r), self.reach, self.tol)
            f = self.insert(j, k, N)
            theta, r = _own_parameters(_in_frame(N, self.line[f]), self.tol)
        return theta, r

    def first_frame(self) -> None:
        """Frame 1 of a fixed base: on its axis through the URDF joint origin, x from the
        world's x; frame 0 is frame 1 at q1 = 0."""
        N = np.eye(4)
        N[:3, :3] = _frame_with_z(self.line[1][1], _E1)
        N[:3, 3] = self.line[1][0]
        self.W[0] = self.W[1] = N @ mdh_matrix(0, 0, 0, 0, *self.own(1, N))
        self.params[1] = (0.0,) * 6

    def frame(self, j: int) -> bool:
        """Place node j; False when a fixed frame was put before it (placed first)."""
        h = self.ant[j]
        P = self.W[h]
        relative = _in_frame(P, self.line[j])
        gamma, b, alpha, d = _normal_parameters(*relative, self.tol)
        first = self.children[h][0] == j and (h or not self.floating)
        if not first and self.sigma[j] != 2 and self.far(b, relative[1]):
            _warn_far(self.tree, (self.label[h], self.label[j]), ((P[:3, 3], P[:3, 2]),
                      self.line[j]), abs(b), self.reach, self.tol)
            self.insert(h, j, P)
            return False
        N = P @ mdh_matrix(gamma, b, alpha, d, 0, 0)
        theta, r = self.own(j, N)
        self.W[j] = N @ mdh_matrix(0, 0, 0, 0, theta, r)
        self.params[j] = (gamma, b, alpha, d, theta, r)
        return True

    def run(self) -> _Placed:
        i = 0
        while i < len(self.order):
            j = self.order[i]
            with place(self.label[j] if self.sigma[j] == 2 else f"the frame of {self.label[j]}"):
                if j == 1 and not self.floating:
                    self.first_frame()
                elif not self.frame(j):
                    continue  # the fixed frame put before j, now order[i], goes first
            i += 1
        number = {node: k for k, node in enumerate(self.order, start=1)}
        number[0] = 0
        n = len(self.tree.moving)
        return _Placed(W=[self.W[0]] + [self.W[node] for node in self.order],
                       frames=[(number[self.ant[node]], self.sigma[node], self.params[node])
                               for node in self.order],
                       frame_of={j: number[j] for j in range(0, n + 1)}, reach=self.reach)


def _place_frames(tree: _Tree, lines: list[tuple[np.ndarray, np.ndarray]], tol: float,
                  floating: bool = False) -> _Placed:
    """The frames of the moving joints, placed frame by frame from the base (guide §1.4).

    A fixed base puts frame 0 at frame 1 for q1 = 0 (frame 1's constants vanish); a
    floating base keeps frame 0 at the root link's frame, where the base twist is given,
    and places frame 1 in it like any other frame.  Where two axes are almost parallel and
    their common normal lies beyond :data:`REACH_FACTOR` times the robot's size (or its
    place is ill-conditioned, :data:`ILL_CONDITIONED`), a fixed frame is put between them
    whose axis cuts both near the links (:func:`_towards`): the constants stay of the
    robot's size and the placements exact.
    """
    return _Placer(tree, lines, tol, floating).run()


def _link_placements(tree: _Tree, placed: _Placed, merge_fixed: bool, tol: float
                     ) -> dict[str, LinkPlacement]:
    """Each URDF link's MDH frame and placement there, in the file's order of the links.

    The welded links not on the base become fixed frames (σ = 2) appended to ``placed`` by
    body, then in the file's order, or, with ``merge_fixed``, are placed in their body's
    frame.
    """
    W, frames, frame_of = placed.W, placed.frames, placed.frame_of
    placements = {tree.root: LinkPlacement(0, _inverse(W[0]))}
    for j, joint in enumerate(tree.moving, start=1):
        f = frame_of[j]
        placements[joint.child] = LinkPlacement(f, _inverse(W[f]) @ tree.pose[joint.child])
    for name, body in tree.body.items():
        if body == 0 and name not in placements:  # welded to the base
            placements[name] = LinkPlacement(0, _inverse(W[0]) @ tree.pose[name])
    for name in tree.fixed:  # by body, then in the file's order
        body = frame_of[tree.body[name]]
        offset = _inverse(W[body]) @ tree.pose[name]
        if merge_fixed:
            placements[name] = LinkPlacement(body, offset)
            continue
        with place(f"the frame of link '{name}'"):
            constants = _decompose(offset, tol, placed.reach)
        W.append(W[body] @ mdh_matrix(*constants))
        frames.append((body, 2, constants))
        placements[name] = LinkPlacement(len(frames), _inverse(W[-1]) @ tree.pose[name])
    return {name: placements[name] for name in tree.document.links}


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
