"""The algebra of the symbolic method: inertial parameters carried from frame to frame.

Every grouping relation of the guide is the transfer of a *virtual body* from link j to a
link k whose motion it shares: the part of link j's parameters that the motion of the joints
in between cannot reveal.  With ``R = kRj``, ``P = kPj`` constant, a body of inertia ``J``
about Oj, first moment ``MS`` and mass ``M`` in frame j has in frame k, about Ok (guide
eq. 3.80 and Table 3.1, ``kKj = kλj jKj``; eqs. 3.97–3.99)::

    kJ  = R J Rᵀ + 2 (P·s) I3 − (P sᵀ + s Pᵀ) + M (|P|² I3 − P Pᵀ),   s = R MS
    kMS = s + M P
    kM  = M

- revolute joint j (Theorem 1, eqs. 3.86, 4.14): the body ``YYj diag(1, 1, 0)``, ``MZj``
  along zj and ``Mj`` is unchanged by a rotation about zj, so it moves to a(j) with θj = 0;
- prismatic joint j (Theorem 2, eqs. 3.89, 4.16): ``Jj`` alone, rotated (the link does not
  turn relative to a(j));
- fixed frame (σj = 2): the whole link, a rigid part of a(j);
- the particular relations of the first links (eq. 4.18) and of parallelogram loops
  (eqs. 4.55, 4.56) are transfers too.

>>> import sympy
>>> R, P = sympy.eye(3), sympy.Matrix([sympy.Symbol("D2"), 0, 0])
>>> body_matrix(R, P, ["M", "MY"])
{'M': {'YY': D2**2, 'ZZ': D2**2, 'MX': D2, 'M': 1}, 'MY': {'XY': -D2, 'MY': 1}}
"""

from __future__ import annotations

from typing import Iterable, Mapping

import sympy

from symoro.core.frames import axis_rotation, elementary_matrix, frame_matrix
from symoro.robot import INERTIA_FIELDS, MOMENT_FIELDS, Frame

__all__ = ["body_matrix", "frame_rotation", "frame_position", "is_zero", "clean",
           "INERTIA_FIELDS", "MOMENT_FIELDS", "TOLERANCE"]

_INDEX = {"XX": (0, 0), "XY": (0, 1), "XZ": (0, 2), "YY": (1, 1), "YZ": (1, 2),
          "ZZ": (2, 2)}

#: A number smaller than this (a decimal angle like 1.5707963267949) counts as zero.
TOLERANCE = 1e-10

_ZERO = sympy.Integer(0)


def _tiny(number: sympy.Expr) -> bool:
    return number == 0 or (number.is_Float and abs(number) < TOLERANCE)


def is_zero(expr: sympy.Expr) -> bool:
    """Exactly zero, or a number within :data:`TOLERANCE` of it (never a symbol)."""
    if expr.is_Number:
        return _tiny(expr)
    expr = sympy.expand(expr)
    if expr.is_Number:
        return _tiny(expr)
    if expr.free_symbols:
        return False
    return abs(complex(expr.evalf())) < TOLERANCE


def clean(expr: sympy.Expr) -> sympy.Expr:
    """``expr`` expanded, zero when :func:`is_zero`; the tiny floats of a product dropped."""
    if expr.is_Number:
        return _ZERO if _tiny(expr) else expr
    expr = sympy.expand(expr)
    if expr.is_Number:
        return _ZERO if _tiny(expr) else expr
    if not expr.free_symbols:
        return _ZERO if abs(complex(expr.evalf())) < TOLERANCE else expr
    if expr.has(sympy.Float):
        tiny = {f: _ZERO for f in expr.atoms(sympy.Float) if abs(f) < TOLERANCE}
        if tiny:
            expr = sympy.expand(expr.xreplace(tiny))
    return expr


def body_matrix(R: sympy.Matrix, P: sympy.Matrix, sources: Iterable[str],
                ) -> dict[str, dict[str, sympy.Expr]]:
    """``kλj`` column by column: the parameters in frame k of a unit parameter of frame j.

    For each source slot (``"XX"`` … ``"M"``), the slots of frame k it gives, non-zero ones
    only: the transfer above applied to ``J = Eab`` (``XY``: ``E12 + E21``), ``MS = ec`` or
    ``M = 1`` (guide Table 3.1 for ``k = a(j)``; eqs. 4.11–4.13 for its columns 1+4, 9, 10).
    """
    I3 = sympy.eye(3)
    out: dict[str, dict[str, sympy.Expr]] = {}
    for source in sources:
        J = sympy.zeros(3, 3)
        moment = sympy.zeros(3, 1)
        mass = _ZERO
        if source in _INDEX:
            a, b = _INDEX[source]
            J = R[:, a] * R[:, b].T
            if a != b:
                J = J + R[:, b] * R[:, a].T
        elif source in MOMENT_FIELDS:
            s = R[:, MOMENT_FIELDS.index(source)]
            J = 2 * P.dot(s) * I3 - (P * s.T + s * P.T)
            moment = s
        elif source == "M":
            J = P.dot(P) * I3 - P * P.T
            moment = P
            mass = sympy.Integer(1)
        else:  # pragma: no cover - internal
            raise ValueError(source)
        column = {name: clean(J[r, c]) for name, (r, c) in _INDEX.items()}
        column.update({name: clean(moment[c]) for c, name in enumerate(MOMENT_FIELDS)})
        column["M"] = mass
        out[source] = {k: v for k, v in column.items() if v != 0}
    return out


def frame_rotation(frame: Frame, theta: sympy.Expr | None = None) -> sympy.Matrix:
    """``a(j)Rj = Rot(z,γ) Rot(x,α) Rot(z,θ)``, with θ replaced by ``theta`` when given."""
    angle = frame.theta if theta is None else theta
    return axis_rotation(frame) * elementary_matrix("Rz", angle)[:3, :3]


def frame_position(frame: Frame, substitutions: Mapping[sympy.Symbol, sympy.Expr] | None = None,
                   ) -> sympy.Matrix:
    """``a(j)Pj`` (guide eq. 4.15), the joint variable replaced as asked."""
    P = frame_matrix(frame)[:3, 3]
    if substitutions:
        P = P.xreplace(dict(substitutions))
    return P.applyfunc(clean)
