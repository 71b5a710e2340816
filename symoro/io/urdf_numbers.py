"""The numbers of a URDF conversion: rounded, made exact near zero and right angles, named.

A URDF gives floating-point lengths and angles; the customised models (guide §1.3 for the
frames, §3.5.2 for the parameters) lose the terms they should only when zeros are exact
zeros and right angles exact ``pi/2``.  Lengths and angles keep 12 decimals, dynamic
parameters 12 digits of their link's largest; ``symbolic=True`` names each non-zero number
(``_Numbers``).  Private helpers of :mod:`symoro.io.urdf_mdh` and its writer.

Examples
--------
>>> from symoro.io.urdf_numbers import _snap_angle
>>> _snap_angle(1.5707963, 1e-6), _snap_angle(1.5707963, 1e-9)     # exact pi/2, or kept
(1.5707963267948966, 1.5707963)
"""

from __future__ import annotations

import math

import numpy as np
import sympy

from symoro.robot import indexed_name

__all__: list[str] = []

_DIGITS = 12
_E1, _E2, _E3 = np.eye(3)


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
