"""The numbers of a URDF conversion: made exact near zero and right angles, named.

A URDF gives floating-point lengths and angles; the customised models (guide §1.3 for the
frames, §3.5.2 for the parameters) lose the terms they should only when zeros are exact
zeros and right angles exact ``pi/2``.  Everything else keeps every bit of the float64 the
file's numbers give (nothing is rounded to a number of digits; the round-off of a few ulps
that products of transforms leave is taken off); each value made exact is
recorded, with what it was (:class:`~symoro.io.urdf_mapping.Snap`), while
:func:`recording` is active.  ``symbolic=True`` names each non-zero number (``_Numbers``).
Private helpers of :mod:`symoro.io.urdf_mdh` and its writer.

Examples
--------
>>> from symoro.io.urdf_numbers import _snap_angle
>>> _snap_angle(1.5707963, 1e-6), _snap_angle(1.5707963, 1e-9)     # exact pi/2, or kept
(1.5707963267948966, 1.5707963)
"""

from __future__ import annotations

import contextlib
import math
from contextvars import ContextVar
from typing import Iterator

import numpy as np
import sympy

from symoro.io.urdf_mapping import Snap
from symoro.robot import indexed_name

__all__: list[str] = []

_E1, _E2, _E3 = np.eye(3)
#: An entry of a rotation (or of a turned tensor, relative to its largest) this close to 0 is
#: the round-off of products of sines and cosines.
_ROUND_OFF = 1e-15

# why a context variable: the snapping happens deep in the geometry (common normals,
# decompositions) that knows nothing of frames; read_urdf names the place and collects
_SNAPS: ContextVar[list[Snap] | None] = ContextVar("urdf_snaps", default=None)
_PLACE: ContextVar[str] = ContextVar("urdf_place", default="")


@contextlib.contextmanager
def recording() -> Iterator[list[Snap]]:
    """Collect every value the snapping functions make exact (in order)."""
    snaps: list[Snap] = []
    token = _SNAPS.set(snaps)
    try:
        yield snaps
    finally:
        _SNAPS.reset(token)


@contextlib.contextmanager
def place(where: str) -> Iterator[None]:
    """Name the place (``frame 3``, ``link 2``) of the values snapped inside."""
    token = _PLACE.set(where)
    try:
        yield
    finally:
        _PLACE.reset(token)


def _record(what: str, value: float, exact: float) -> None:
    snaps = _SNAPS.get()
    if snaps is not None and value != exact:
        where = _PLACE.get()
        snaps.append(Snap(f"{what} of {where}" if where else what, float(value),
                          float(exact)))


def _unit(v: np.ndarray) -> np.ndarray:
    unit: np.ndarray = v / np.linalg.norm(v)
    return unit


def _inverse(T: np.ndarray) -> np.ndarray:
    return np.linalg.inv(T)


def _tidy(x: float) -> float:
    """x, or the shortest decimal within 4 ulps of it: a length the file writes 0.39225
    comes out of products of transforms as 0.39225000000000004, and goes back to what the
    file wrote (a change of round-off size, not a rounding to some number of digits)."""
    x = float(x)
    if x == 0 or not math.isfinite(x):
        return 0.0 if x == 0 else x
    near = 4 * math.ulp(x)
    for digits in range(1, 16):  # 16 or 17 digits: the file wrote the float itself, kept
        shorter = float(f"{x:.{digits}g}")
        if abs(shorter - x) <= near:
            return shorter
    return x


def _zero(x: float, small: bool, what: str) -> float:
    """0 when ``small`` (recorded), else x without its last-bit round-off (:func:`_tidy`)."""
    if small:
        _record(what, x, 0.0)
        return 0.0
    return _tidy(x)


def _snap_length(x: float, tol: float, what: str = "a length") -> float:
    return _zero(x, abs(x) <= tol, what)


def _snap_angle(a: float, tol: float, what: str = "an angle") -> float:
    """An angle in (−π, π], exactly k·π/2 when within ``tol`` of it."""
    a = math.remainder(a, 2 * math.pi)
    k = round(a / (math.pi / 2))
    if abs(a - k * math.pi / 2) <= tol:
        exact = {0: 0.0, 1: math.pi / 2, 2: math.pi, -1: -math.pi / 2, -2: math.pi}[k]
        if abs(a) != abs(exact):  # ±π is the same angle
            _record(what, a, exact)
        return exact
    return _tidy(a)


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
    its translations within tol of zero made zero."""
    T = T.copy()
    R = T[:3, :3]
    rounded = np.round(R)
    if np.all(np.abs(R - rounded) <= tol) and abs(abs(np.linalg.det(rounded)) - 1) < 0.5:
        for (row, col), value in np.ndenumerate(R):
            if value != rounded[row, col]:
                _record(f"R{row + 1}{col + 1}", value, float(rounded[row, col]))
        T[:3, :3] = rounded + 0.0
    else:  # a turned base: only round-off zeros (rpy of a file written by symoro) go
        for (row, col), value in np.ndenumerate(R):
            if 0 < abs(value) <= min(tol, _ROUND_OFF):
                _record(f"R{row + 1}{col + 1}", value, 0.0)
                T[row, col] = 0.0
    T[:3, 3] = [_snap_length(v, tol, f"P{k}") for k, v in enumerate(T[:3, 3], start=1)]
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
