"""Walking the tree of frames in customised form: orientations and points (guide §2.4.5).

Two walks feed the Jacobian iJn,j (guide eq. 2.25–2.26):

- :func:`orientations` goes from a projection frame ``i`` to frames ``k`` and keeps
  ``iAk`` as a running product whose elements are named at every frame (the customised
  method of guide §3.5.1); a rotation about z that is still pending is carried as an angle,
  so that parallel revolute joints give ``C23`` (angle-sum rule, guide §2.2.2);
- :func:`points` goes from a frame ``j`` to frames ``k`` carrying only the point ``Oj``,
  i.e. the vectors ``kPj`` (= ``kL k,j``), three named components per frame.

Both only visit the frames on the tree paths they need.
"""

from __future__ import annotations

from typing import Iterable

import sympy

from symoro.core.equations import EquationSystem
from symoro.geometry.transforms import _Product, elementary_ops
from symoro.robot import Robot

__all__ = ["tree_steps", "orientations", "points", "frame_rotation", "settled_axes"]

WORLD = -1


def tree_steps(robot: Robot, start: int, target: int) -> list[tuple[int, int, bool]]:
    """The path from ``start`` to ``target`` as ``(from, to, downward)`` steps.

    A downward step enters frame ``to`` (apply ``a(to)Tto``), an upward step leaves frame
    ``from`` for its antecedent (apply ``(a(from)Tfrom)^-1``).
    """
    up, down = robot.path(start, target)
    steps: list[tuple[int, int, bool]] = []
    node = start
    for k in up:
        steps.append((node, robot.frame(k).ant, False))
        node = robot.frame(k).ant
    for k in down:
        steps.append((node, k, True))
        node = k
    return steps


def _step_ops(robot: Robot, origin: int, to: int, downward: bool) -> list[tuple[str, sympy.Expr]]:
    if downward:
        return elementary_ops(robot.frame(to))
    return [(kind, -value) for kind, value in reversed(elementary_ops(robot.frame(origin)))]


def _copy(product: _Product) -> _Product:
    clone = _Product(product.es)
    clone.R, clone.phi, clone.p = product.R.copy(), product.phi, product.p.copy()
    return clone


def orientations(robot: Robot, es: EquationSystem, base: int, targets: Iterable[int],
                 prefix: str = "T") -> dict[int, _Product]:
    """``baseTk`` for each target k, as running products (named, z-rotation pending).

    ``base`` may be -1, the world frame (``-1T0 = Z``).
    """
    start = 0 if base == WORLD else base
    first = _Product(es)
    if base == WORLD:
        first.apply_matrix(robot.base_transform)
    done: dict[int, _Product] = {start: first}
    tag = "w" if base == WORLD else str(base)
    for target in targets:
        for origin, to, downward in tree_steps(robot, start, target):
            if to in done:
                continue
            product = _copy(done[origin])
            for kind, value in _step_ops(robot, origin, to, downward):
                product.apply(kind, value)
            product.name_all(f"{prefix}{tag}_{to}_")
            done[to] = product
    return done


def settled_axes(es: EquationSystem, product: _Product, name: str) -> sympy.Matrix:
    """The rotation ``R·Rz(φ)`` of a running product, x and y columns named ``{name}{r}{c}``."""
    if product.phi == 0:
        return product.R.copy()
    c, s = es.cos(product.phi), es.sin(product.phi)
    x, y = product.R[:, 0], product.R[:, 1]
    R = product.R.copy()
    for r in range(3):
        R[r, 0] = es.assign(f"{name}{r + 1}1", c * x[r] + s * y[r])
        R[r, 1] = es.assign(f"{name}{r + 1}2", -s * x[r] + c * y[r])
    return R


def _rotate_z(es: EquationSystem, angle: sympy.Expr, P: sympy.Matrix) -> sympy.Matrix:
    c, s = es.cos(angle), es.sin(angle)
    return sympy.Matrix([c * P[0] - s * P[1], s * P[0] + c * P[1], P[2]])


def _rotate_x(es: EquationSystem, angle: sympy.Expr, P: sympy.Matrix) -> sympy.Matrix:
    c, s = es.cos(angle), es.sin(angle)
    return sympy.Matrix([P[0], c * P[1] - s * P[2], s * P[1] + c * P[2]])


def _transport(es: EquationSystem, ops: list[tuple[str, sympy.Expr]], P: sympy.Matrix,
               ) -> sympy.Matrix:
    """``(Π ops)·P``: the product applied to a point, last operation first."""
    for kind, value in reversed(ops):
        if kind == "Rz":
            P = _rotate_z(es, value, P)
        elif kind == "Rx":
            P = _rotate_x(es, value, P)
        elif kind == "Tx":
            P = P + sympy.Matrix([value, 0, 0])
        else:  # Tz
            P = P + sympy.Matrix([0, 0, value])
    return P


def points(robot: Robot, es: EquationSystem, origin: int, targets: Iterable[int],
           prefix: str = "T") -> dict[int, sympy.Matrix]:
    """``kP_origin`` (the point O_origin in frame k) for each target k, named per frame.

    Going from frame m to a neighbour k, ``kP = kTm · mP``: only the point is transported,
    no rotation matrix is formed.
    """
    done: dict[int, sympy.Matrix] = {origin: sympy.zeros(3, 1)}
    for target in targets:
        for at, to, downward in tree_steps(robot, origin, target):
            if to in done:
                continue
            # a step at -> to of the tree path; the point goes from frame `at` to frame `to`,
            # i.e. through toT_at, the inverse of the step's transform
            ops = _step_ops(robot, at, to, downward)
            inverse = [(kind, -value) for kind, value in reversed(ops)]
            P = _transport(es, inverse, done[at])
            # named like element (r, 4) of the matrix toT_origin
            done[to] = sympy.Matrix([es.assign(f"{prefix}{to}_{origin}_{r}4", v)
                                     for r, v in enumerate(P, start=1)])
    return done


def frame_rotation(es: EquationSystem, robot: Robot, j: int) -> tuple[sympy.Matrix, sympy.Matrix]:
    """``a(j)Aj`` and ``a(j)Pj`` of frame j (guide eq. 1.3), in C/S names, not named further."""
    product = _Product(es)
    for kind, value in elementary_ops(robot.frame(j)):
        product.apply(kind, value)
    product.settle()
    return product.R, product.p
