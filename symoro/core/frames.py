"""The modified-DH frame algebra: the one place where frames are rotated and composed.

Frame j is placed relative to its antecedent a(j) by six elementary transforms (guide eq. 1.3)::

    a(j)Tj = Rot(z, γj) Trans(z, bj) Rot(x, αj) Trans(x, dj) Rot(z, θj) Trans(z, rj)

and ``iTj`` along a tree path is the product of eq. 1.9, with the inverse of each frame's
transform on the way up.  Every model builds on the pieces here:

- :func:`elementary_ops`, :func:`inverse_ops`, :func:`tree_steps`, :func:`step_ops`: the
  elementary transforms of a frame and of a path through the tree, zeros dropped;
- :class:`RunningProduct`: ``[R·Rz(φ) | p]`` formed one elementary transform at a time, the
  rotation about z kept pending so that parallel revolute joints give ``C23`` (the angle-sum
  rule of guide §2.2.2); the transformation matrices, the DGM and the Jacobian use it, through
  :func:`orientations` (running products named at every frame of a walk through the tree) and
  :func:`points` (a point carried along a walk);
- :class:`FrameGeometry`: ``a(j)Rj`` as at most three elementary rotations applied to vectors
  (never a 3×3 product: the zeros and ±1 of ``Cα``, ``Sα`` delete terms, guide §3.5.1.1) and
  ``a(j)Pj`` (guide eq. 4.15); the recursions of the kinematic and dynamic models use it;
- :func:`rotate`, :func:`cross`, :func:`skew`, :func:`transport`: vectors;
- :func:`elementary_matrix`, :func:`frame_matrix`, :func:`inverse_transform`, :func:`product`:
  plain 4×4 SymPy matrices (the inverse geometric model works on them);
- :func:`mdh_matrix`, :func:`numeric_transform`: the same transforms for numbers (NumPy).

Examples
--------
>>> import sympy
>>> from symoro.robot import Robot
>>> robot = Robot.serial(2, d=[0, sympy.Symbol("D2", real=True)])
>>> elementary_ops(robot.frame(2))
[('Tx', D2), ('Rz', th2)]
>>> rotate("z", sympy.Integer(0), sympy.Integer(1), sympy.Matrix([1, 0, 0])).T
Matrix([[0, 1, 0]])
>>> mdh_matrix(0, 0, 0, 1.0, 0, 2.0)[:3, 3]
array([1., 0., 2.])
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Callable, Iterable, Sequence

import numpy as np
import sympy

if TYPE_CHECKING:
    from symoro.core.equations import EquationSystem
    from symoro.robot import Frame, Robot

__all__ = ["WORLD", "Op", "elementary_ops", "inverse_ops", "tree_steps", "step_ops",
           "path_steps", "RunningProduct", "orientations", "points", "FrameGeometry", "rotate",
           "cross", "skew",
           "transport", "axis_rotation", "elementary_matrix", "frame_matrix",
           "inverse_transform", "product", "mdh_matrix", "numeric_transform", "frame_tag",
           "quaternion_rotation"]

#: Frame -1 is the world frame: ``-1T0 = Z`` (guide §2.2.4).
WORLD = -1

#: An elementary transform: ``("Rz" | "Rx" | "Tz" | "Tx", value)``.
Op = tuple[str, sympy.Expr]

_ZERO = sympy.Integer(0)


def frame_tag(k: int) -> str:
    """The frame's label in names: ``w`` for the world frame, else its number."""
    return "w" if k == WORLD else str(k)


# -- elementary transforms of frames and paths ------------------------------------------------

def elementary_ops(frame: "Frame") -> list[Op]:
    """The six elementary transforms of ``a(j)Tj``, zeros dropped (guide eq. 1.3)."""
    ops = [("Rz", frame.gamma), ("Tz", frame.b), ("Rx", frame.alpha), ("Tx", frame.d),
           ("Rz", frame.theta), ("Tz", frame.r)]
    return [(kind, value) for kind, value in ops if value != 0]


def inverse_ops(ops: Sequence[Op]) -> list[Op]:
    """The elementary transforms of the inverse product: reversed, each value negated."""
    return [(kind, -value) for kind, value in reversed(ops)]


def tree_steps(robot: "Robot", start: int, target: int) -> list[tuple[int, int, bool]]:
    """The tree path from frame ``start`` to ``target`` as ``(from, to, downward)`` steps.

    A downward step enters frame ``to`` (``a(to)Tto``); an upward step leaves frame ``from``
    for its antecedent (``(a(from)Tfrom)^-1``), guide eq. 1.9.

    >>> from symoro.robot import Robot
    >>> tree = Robot.from_table("y", sigma=[0, 0, 0], ant=[0, 1, 1])
    >>> tree_steps(tree, 2, 3)
    [(2, 1, False), (1, 3, True)]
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


def step_ops(robot: "Robot", origin: int, to: int, downward: bool) -> list[Op]:
    """The elementary transforms of one step of :func:`tree_steps` (``originTto``)."""
    if downward:
        return elementary_ops(robot.frame(to))
    return inverse_ops(elementary_ops(robot.frame(origin)))


def path_steps(robot: "Robot", i: int, j: int) -> list[tuple[int, list[Op]]]:
    """``(frame reached, operations)`` along the path from frame i to frame j (-1: world).

    The operations are elementary transforms, or ``("Z", matrix)`` for the base placement
    ``-1T0 = Z`` and its inverse.
    """
    steps: list[tuple[int, list[Op]]] = []
    if i == WORLD:
        steps.append((0, [("Z", robot.base_transform)]))
        i = 0
    if j == WORLD:
        steps.extend(path_steps(robot, i, 0))
        steps.append((WORLD, [("Z", inverse_transform(robot.base_transform))]))
        return steps
    for origin, to, downward in tree_steps(robot, i, j):
        steps.append((to, step_ops(robot, origin, to, downward)))
    return steps


# -- vectors ----------------------------------------------------------------------------------

def rotate(axis: str, c: sympy.Expr, s: sympy.Expr, v: sympy.Matrix) -> sympy.Matrix:
    """``Rot(axis, φ) v`` for ``c = cos φ``, ``s = sin φ`` (axis ``"z"`` or ``"x"``).

    Written component by component so that zeros and ±1 of c and s delete terms.
    """
    if axis == "z":
        return sympy.Matrix([c * v[0] - s * v[1], s * v[0] + c * v[1], v[2]])
    return sympy.Matrix([v[0], c * v[1] - s * v[2], s * v[1] + c * v[2]])


def cross(a: sympy.Matrix, b: sympy.Matrix) -> sympy.Matrix:
    """``a × b``, component by component so that zeros vanish.

    >>> x, y = sympy.Matrix([1, 0, 0]), sympy.Matrix([0, 1, 0])
    >>> cross(x, y).T
    Matrix([[0, 0, 1]])
    """
    return sympy.Matrix([a[1] * b[2] - a[2] * b[1],
                         a[2] * b[0] - a[0] * b[2],
                         a[0] * b[1] - a[1] * b[0]])


def skew(a: sympy.Matrix) -> sympy.Matrix:
    """The matrix ``â`` with ``â b = a × b``."""
    return sympy.Matrix([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])


def transport(es: "EquationSystem", ops: Sequence[Op], P: sympy.Matrix) -> sympy.Matrix:
    """``(Π ops) · P`` for a point P: the product applied to it, last operation first."""
    for kind, value in reversed(ops):
        if kind == "Rz":
            P = rotate("z", es.cos(value), es.sin(value), P)
        elif kind == "Rx":
            P = rotate("x", es.cos(value), es.sin(value), P)
        elif kind == "Tx":
            P = P + sympy.Matrix([value, 0, 0])
        else:  # Tz
            P = P + sympy.Matrix([0, 0, value])
    return P


# -- the running product of a chain -----------------------------------------------------------

class RunningProduct:
    """A running product ``[R·Rz(φ) | p]`` with the rotation about z, φ, kept pending.

    Applying ``Rz`` adds to φ; ``Tz`` does not need φ (a rotation about z leaves z alone);
    ``Tx`` needs only its cosine and sine; ``Rx`` folds φ into R first.  So the product of two
    parallel revolute joints reads ``cos(th2 + th3)``, named ``C23`` (guide §2.2.2).

    >>> from symoro.core.equations import EquationSystem
    >>> th1, th2, L = sympy.symbols("th1 th2 L", real=True)
    >>> product = RunningProduct(EquationSystem({th1: 1, th2: 2}))
    >>> for op in [("Rz", th1), ("Tx", L), ("Rz", th2)]:
    ...     product.apply(*op)
    >>> product.matrix()[0, :]
    Matrix([[C12, -S12, 0, C1*L]])
    """

    def __init__(self, es: "EquationSystem") -> None:
        self.es = es
        self.R = sympy.eye(3)
        self.phi: sympy.Expr = _ZERO
        self.p = sympy.zeros(3, 1)

    def copy(self) -> "RunningProduct":
        clone = RunningProduct(self.es)
        clone.R, clone.phi, clone.p = self.R.copy(), self.phi, self.p.copy()
        return clone

    def apply(self, kind: str, value: sympy.Expr) -> None:
        """Multiply on the right by one elementary transform (or ``("Z", 4×4 matrix)``)."""
        es = self.es
        if kind == "Rz":
            self.phi += value
        elif kind == "Tz":
            self.p += value * self.R[:, 2]
        elif kind == "Tx":
            c, s = es.cos(self.phi), es.sin(self.phi)
            self.p += value * (c * self.R[:, 0] + s * self.R[:, 1])
        elif kind == "Rx":
            self.settle()
            c, s = es.cos(value), es.sin(value)
            y, z = self.R[:, 1], self.R[:, 2]
            self.R[:, 1], self.R[:, 2] = c * y + s * z, -s * y + c * z
        elif kind == "Z":
            self.settle()
            self.p += self.R * value[:3, 3]
            self.R = self.R * value[:3, :3]
        else:  # pragma: no cover - internal
            raise ValueError(kind)

    def apply_all(self, ops: Sequence[tuple[str, sympy.Expr]]) -> "RunningProduct":
        for kind, value in ops:
            self.apply(kind, value)
        return self

    def settle(self) -> None:
        """Fold the pending rotation into R."""
        if self.phi == 0:
            return
        c, s = self.es.cos(self.phi), self.es.sin(self.phi)
        x, y = self.R[:, 0], self.R[:, 1]
        self.R[:, 0], self.R[:, 1] = c * x + s * y, -s * x + c * y
        self.phi = _ZERO

    def settled_axes(self, name: str) -> sympy.Matrix:
        """The rotation ``R·Rz(φ)`` without settling: x and y columns named ``{name}{r}{c}``.

        The product itself keeps φ pending (for the frames further down the chain).
        """
        if self.phi == 0:
            return self.R.copy()
        es = self.es
        c, s = es.cos(self.phi), es.sin(self.phi)
        x, y = self.R[:, 0], self.R[:, 1]
        R = self.R.copy()
        for r in range(3):
            R[r, 0] = es.assign(f"{name}{r + 1}1", c * x[r] + s * y[r])
            R[r, 1] = es.assign(f"{name}{r + 1}2", -s * x[r] + c * y[r])
        return R

    def name_all(self, prefix: str) -> None:
        """Customisation: name every non-trivial element (fast DGM); φ stays pending."""
        es = self.es
        self.R = sympy.Matrix(3, 3, [es.assign(f"{prefix}{r + 1}{c + 1}", self.R[r, c])
                                     for r in range(3) for c in range(3)])
        self.p = sympy.Matrix([es.assign(f"{prefix}{r}4", v)
                               for r, v in enumerate(self.p, start=1)])

    def matrix(self) -> sympy.Matrix:
        """The 4×4 matrix (φ folded in)."""
        self.settle()
        return _homogeneous(self.R, self.p)


def orientations(robot: "Robot", es: "EquationSystem", base: int, targets: Iterable[int],
                 prefix: str = "T") -> dict[int, RunningProduct]:
    """``baseTk`` for each target k, as running products named at every frame (guide §2.4.5).

    Only the frames on the tree paths from ``base`` to the targets are visited; each partial
    product is named element by element (``T0_3_11``…, the customised method of guide
    §3.5.1) and a pending rotation about z is carried as an angle.  ``base`` may be -1, the
    world frame (``-1T0 = Z``).
    """
    start = 0 if base == WORLD else base
    first = RunningProduct(es)
    if base == WORLD:
        first.apply("Z", robot.base_transform)
    done: dict[int, RunningProduct] = {start: first}
    for target in targets:
        for origin, to, downward in tree_steps(robot, start, target):
            if to in done:
                continue
            product = done[origin].copy().apply_all(step_ops(robot, origin, to, downward))
            product.name_all(f"{prefix}{frame_tag(base)}_{to}_")
            done[to] = product
    return done


def points(robot: "Robot", es: "EquationSystem", origin: int, targets: Iterable[int],
           prefix: str = "T") -> dict[int, sympy.Matrix]:
    """``kP_origin`` (the point O_origin in frame k) for each target k, named per frame.

    Going from frame m to a neighbour k, ``kP = kTm · mP``: only the point is transported,
    no rotation matrix is formed (the ``kL k,j`` of the Jacobian, guide eq. 2.25).
    """
    done: dict[int, sympy.Matrix] = {origin: sympy.zeros(3, 1)}
    for target in targets:
        for at, to, downward in tree_steps(robot, origin, target):
            if to in done:
                continue
            # the point goes from frame `at` to frame `to` through toTat, the step's inverse
            P = transport(es, inverse_ops(step_ops(robot, at, to, downward)), done[at])
            # named like element (r, 4) of the matrix toT_origin
            done[to] = sympy.Matrix([es.assign(f"{prefix}{to}_{origin}_{r}4", v)
                                     for r, v in enumerate(P, start=1)])
    return done


# -- one frame seen from its antecedent, for the recursions -----------------------------------

Rotation = tuple[str, sympy.Expr, sympy.Expr]  # (axis, cos, sin)


@dataclass
class FrameGeometry:
    """Frame j seen from its antecedent: elementary rotations and ``a(j)Pj``.

    ``a(j)Rj = Rot(z,γj) Rot(x,αj) Rot(z,θj)`` is kept as its (at most three) non-trivial
    rotations, each applied to a vector for 4 multiplications and 2 additions.  The position
    of ``Oj`` in frame a(j) is (guide eq. 4.15)::

        a(j)Pj = [dj Cγj + rj Sγj Sαj,  dj Sγj − rj Cγj Sαj,  rj Cαj + bj]

    named ``LOO1j, LOO2j, LOO3j`` when not constant.  The cosine and sine of a revolute
    joint's θj are named ``Cj``, ``Sj`` even with a constant offset.

    >>> from symoro.core.equations import new_system
    >>> from symoro.robot import Robot
    >>> robot = Robot.serial(2, alpha=[0, sympy.pi / 2], d=[0, sympy.Symbol("D2")])
    >>> g = FrameGeometry(new_system(robot), robot, 2)
    >>> w = sympy.Matrix(sympy.symbols("a b c", real=True))
    >>> g.to_child(w).T                     # 2R1 w = Rz(-th2) Rx(-pi/2) w
    Matrix([[C2*a + S2*c, C2*c - S2*a, -b]])
    >>> g.P.T
    Matrix([[D2, 0, 0]])
    """

    es: "EquationSystem"
    robot: "Robot"
    j: int
    rotations: list[Rotation] = field(init=False)
    P: sympy.Matrix = field(init=False)

    def __post_init__(self) -> None:
        es, frame = self.es, self.robot.frame(self.j)
        self.rotations = []
        for axis, angle, own in (("z", frame.gamma, False), ("x", frame.alpha, False),
                                 ("z", frame.theta, frame.sigma == 0)):
            if angle == 0:
                continue
            if own:  # the joint angle: C{j}, S{j} even with a constant offset
                c = es.assign(es.name("C", self.j), sympy.cos(angle))
                s = es.assign(es.name("S", self.j), sympy.sin(angle))
            else:
                c, s = es.cos(angle), es.sin(angle)
            if s == 0 and c == 1:
                continue
            self.rotations.append((axis, c, s))
        cg, sg = es.cos(frame.gamma), es.sin(frame.gamma)
        ca, sa = es.cos(frame.alpha), es.sin(frame.alpha)
        d, r, b = frame.d, frame.r, frame.b
        P = [d * cg + r * sg * sa, d * sg - r * cg * sa, r * ca + b]
        self.P = es.assign_vector("LOO", self.j, sympy.Matrix(P))

    @property
    def has_offset(self) -> bool:
        return any(p != 0 for p in self.P)

    def _apply(self, v: sympy.Matrix, steps: Sequence[Rotation], base: str) -> sympy.Matrix:
        # every step but the last is named, so that shared sub-sums are computed once
        for n, (axis, c, s) in enumerate(steps):
            v = rotate(axis, c, s, v)
            if n < len(steps) - 1:
                v = self.es.assign_vector(f"{base}{'abc'[n]}", self.j, v)
        return v

    def to_child(self, v: sympy.Matrix, base: str = "R") -> sympy.Matrix:
        """``jRa(j) v`` (a vector of frame a(j) expressed in frame j), last step not named."""
        return self._apply(v, [(axis, c, -s) for axis, c, s in self.rotations], base)

    def to_parent(self, v: sympy.Matrix, base: str = "R") -> sympy.Matrix:
        """``a(j)Rj v`` (a vector of frame j expressed in frame a(j)), last step not named."""
        return self._apply(v, list(reversed(self.rotations)), base)

    def matrix(self) -> sympy.Matrix:
        """``a(j)Rj`` as a 3×3 matrix in the named cosines and sines."""
        R = sympy.eye(3)
        for axis, c, s in self.rotations:
            R = R * elementary_matrix("R" + axis, c=c, s=s)[:3, :3]
        return R


def axis_rotation(frame: "Frame") -> sympy.Matrix:
    """The constant part ``Rot(z,γj) Rot(x,αj)`` of ``a(j)Rj`` (guide eq. 1.3), 3×3."""
    return (elementary_matrix("Rz", frame.gamma) * elementary_matrix("Rx", frame.alpha))[:3, :3]


# -- plain matrices ---------------------------------------------------------------------------

def _homogeneous(R: sympy.Matrix, p: sympy.Matrix) -> sympy.Matrix:
    T = sympy.eye(4)
    T[:3, :3] = R
    T[:3, 3] = p
    return T


def elementary_matrix(kind: str, value: sympy.Expr = _ZERO, *, c: sympy.Expr | None = None,
                      s: sympy.Expr | None = None) -> sympy.Matrix:
    """The 4×4 matrix of one elementary transform; rotations may be given by ``c``, ``s``.

    >>> elementary_matrix("Rz", c=sympy.Symbol("C"), s=sympy.Symbol("S"))[:2, :2]
    Matrix([
    [C, -S],
    [S,  C]])
    """
    T = sympy.eye(4)
    if kind in ("Rz", "Rx"):
        c = sympy.cos(value) if c is None else c
        s = sympy.sin(value) if s is None else s
        p, q = (0, 1) if kind == "Rz" else (1, 2)
        T[p, p], T[p, q], T[q, p], T[q, q] = c, -s, s, c
    elif kind == "Tx":
        T[0, 3] = value
    elif kind == "Tz":
        T[2, 3] = value
    else:  # pragma: no cover - internal
        raise ValueError(kind)
    return T


def frame_matrix(frame: "Frame", joint: Callable[[sympy.Expr], sympy.Matrix] | None = None,
                 ) -> sympy.Matrix:
    """``a(j)Tj`` as a plain 4×4 SymPy matrix (guide eq. 1.3).

    ``joint``, when given, is called with the joint variable's elementary transform's value
    (θj or rj) and returns the 4×4 matrix to use for it (the IGM writes ``Rz(θj)`` in the
    unknowns ``Cj``, ``Sj``).
    """
    q = frame.q
    T = sympy.eye(4)
    for kind, value in elementary_ops(frame):
        own = (joint is not None and q is not None and value.has(q)
               and kind == ("Rz" if frame.sigma == 0 else "Tz"))
        T = T * (joint(value) if own else elementary_matrix(kind, value))  # type: ignore[misc]
    return T


def inverse_transform(T: sympy.Matrix) -> sympy.Matrix:
    """``T⁻¹ = [Rᵀ, −Rᵀp; 0, 1]`` of a homogeneous transform."""
    R, p = T[:3, :3], T[:3, 3]
    return _homogeneous(R.T, -R.T * p)


def product(matrices: Sequence[sympy.Matrix], expand: bool = True) -> sympy.Matrix:
    """``M1 M2 … Mk`` (identity when empty), expanded after each product when asked."""
    out = sympy.eye(4)
    for M in matrices:
        out = out * M
        if expand:
            out = out.applyfunc(sympy.expand)
    return out


# -- numbers ----------------------------------------------------------------------------------

def mdh_matrix(gamma: float, b: float, alpha: float, d: float, theta: float,
               r: float) -> np.ndarray:
    """``Rot(z,γ) Trans(z,b) Rot(x,α) Trans(x,d) Rot(z,θ) Trans(z,r)`` for numbers (eq. 1.3).

    >>> mdh_matrix(0, 0, 0, 1.0, 0, 2.0)[:3, 3]
    array([1., 0., 2.])
    """
    return numeric_transform([("Rz", gamma), ("Tz", b), ("Rx", alpha), ("Tx", d),
                              ("Rz", theta), ("Tz", r)])


def numeric_transform(ops: Sequence[tuple[str, float]]) -> np.ndarray:
    """The product of elementary transforms given by numbers, as a 4×4 NumPy array."""
    T = np.eye(4)
    for kind, value in ops:
        E = np.eye(4)
        if kind in ("Rz", "Rx"):
            c, s = np.cos(value), np.sin(value)
            p, q = (0, 1) if kind == "Rz" else (1, 2)
            E[p, p], E[p, q], E[q, p], E[q, q] = c, -s, s, c
        elif kind == "Tx":
            E[0, 3] = value
        elif kind == "Tz":
            E[2, 3] = value
        else:  # pragma: no cover - internal
            raise ValueError(kind)
        T = T @ E
    return T


def quaternion_rotation(w: float, x: float, y: float, z: float) -> np.ndarray:
    """The rotation of the quaternion ``w + x i + y j + z k``, normalised first.

    MuJoCo stores quaternions ``(w, x, y, z)``, Pinocchio ``(x, y, z, w)``: their readers
    pass the components by name.

    >>> quaternion_rotation(np.cos(np.pi / 4), 0.0, 0.0, np.sin(np.pi / 4)).round(12)
    array([[ 0., -1.,  0.],
           [ 1.,  0.,  0.],
           [ 0.,  0.,  1.]])
    """
    norm = float(np.sqrt(w * w + x * x + y * y + z * z))
    if not np.isfinite(norm) or norm < 1e-9:
        raise ValueError(f"quaternion {(w, x, y, z)}: not a rotation (norm {norm:.3g})")
    w, x, y, z = w / norm, x / norm, y / norm, z / norm
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
