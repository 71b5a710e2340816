"""The inertia matrix A(q) by composite links [inm] (guide §3.6.1, eqs. 3.96–3.103; §4.2).

Links j..n of a chain — in a tree, link j and all its descendants — move as one rigid body,
the *generalised link* j, when only joint j accelerates.  Its inertial parameters about Oj in
frame j are built from the leaves to the base, for each link j with ``i = a(j)`` (eqs.
3.97–3.99, with ``iMS'j = iRj jMS+j``)::

    iJ+i  += iRj jJ+j jRi − (iP̂j iM̂S'j + iM̂S'j iP̂j) + M+j iP̂j iP̂jᵀ
    iMS+i += iMS'j + M+j iPj
    M+i   += M+j

The shift term is written ``2 (P·Q) I3 − (P Qᵀ + Q Pᵀ)`` with ``Q = MS' + M+ P / 2``.  The
rotation ``R J Rᵀ`` is done one elementary rotation at a time, on the symmetric matrix, with
``cos 2θ`` and ``sin 2θ`` formed from ``Cj``, ``Sj``.

Column j then needs no velocity at all (eq. 3.101–3.103): the wrench of the generalised link j
for ``q̈j = 1`` is ``f = (−MY+, MX+, 0)``, ``n = (XZ+, YZ+, ZZ+)`` for a revolute joint
(``f = (0, 0, M+)``, ``n = (MY+, −MX+, 0)`` for a prismatic one), so that
``Ajj = σj M+j + σ̄j ZZ+j + IAj``, and it is carried down to the base: for k = j, a(j), …::

    a(k)f = a(k)Rk kf,   a(k)n = a(k)Rk kn + a(k)Pk × a(k)f,
    A(a(k), j) = σ f_z + σ̄ n_z   (at joint a(k))

``A(i, j) = 0`` when i is not on the path from j to the base.

Examples
--------
>>> import symoro as sm
>>> model = sm.inertia_matrix(sm.Robot.serial(2, d=[0, 1]))
>>> model.result
Matrix([
[A11, A12],
[A12, A22]])
>>> for symbol, rhs in model.equations:
...     print(symbol, "=", rhs)
C2 = cos(th2)
S2 = sin(th2)
MSR12 = C2*MX2 - MY2*S2
QM12 = M2/2 + MSR12
ZZP1 = 2*QM12 + ZZ1 + ZZ2
A11 = IA1 + ZZP1
A22 = IA2 + ZZ2
AN2_31 = MSR12 + ZZ2
A12 = AN2_31
"""

from __future__ import annotations

import sympy

from symoro.core.equations import EquationSystem, new_system
from symoro.core.frames import FrameGeometry, cross, skew
from symoro.core.linear import solve_symmetric
from symoro.core.model import Model
from symoro.deprecation import module_getattr
from symoro.dynamics.tree import tree_children, tree_links
from symoro.kinematics.tree import BASE_COORDINATES
from symoro.robot import INERTIA_FIELDS, Robot, indexed_name

__all__ = ["tree_inertia_matrix", "solve_symmetric", "inertia_entries", "CompositeLink",
           "composite_links", "composite_link", "rotate_symmetric", "transfer", "BASE_COORDINATES"]

# renamed in 0.2 (the doors of every structure are symoro.dynamics.structure's)
__getattr__ = module_getattr("symoro.dynamics.inertia", {
    "inertia_matrix": (lambda: tree_inertia_matrix,
                       "symoro.inertia_matrix (any structure; inertia.tree_inertia_matrix: "
                       "the tree's)"),
})

_PAIRS = {"z": (0, 1), "x": (1, 2)}
_INERTIA_NAMES = INERTIA_FIELDS
_INDEX = ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2))


def _double_angle(es: EquationSystem, c: sympy.Expr, s: sympy.Expr, tag: str,
                  j: int) -> tuple[sympy.Expr, sympy.Expr]:
    c2 = es.assign(es.name(f"C2{tag}", j), c * c - s * s)
    s2 = es.assign(es.name(f"S2{tag}", j), 2 * c * s)
    return c2, s2


def rotate_symmetric(es: EquationSystem, J: sympy.Matrix, axis: str, c: sympy.Expr,
                     s: sympy.Expr, base: str, j: int) -> sympy.Matrix:
    """``E J Eᵀ`` for a symmetric 3×3 ``J`` and the elementary rotation E (axis z or x).

    The 2×2 block in the rotated plane turns by the double angle::

        h = (a − c)/2,  m = (a + c)/2,  t = h cos2φ − b sin2φ
        a' = m + t,  c' = m − t,  b' = h sin2φ + b cos2φ

    and the two off-plane entries turn as a vector.
    """
    p, q = _PAIRS[axis]
    o = 3 - p - q  # the axis itself
    out = sympy.Matrix(J)
    if s == 0 and c == 1:
        return out
    a, b, cc = J[p, p], J[p, q], J[q, q]
    if c == 0 or s == 0:  # ±π/2 or π: a permutation with signs, no arithmetic
        E = sympy.eye(3)
        E[p, p], E[p, q], E[q, p], E[q, q] = c, -s, s, c
        return E * J * E.T
    c2, s2 = _double_angle(es, c, s, axis, j)
    h = es.assign(es.name(f"{base}H", j), (a - cc) / 2)
    m = es.assign(es.name(f"{base}M", j), (a + cc) / 2)
    t = es.assign(es.name(f"{base}T", j), h * c2 - b * s2)
    out[p, p] = m + t
    out[q, q] = m - t
    out[p, q] = out[q, p] = h * s2 + b * c2
    u, v = J[p, o], J[q, o]
    out[p, o] = out[o, p] = c * u - s * v
    out[q, o] = out[o, q] = s * u + c * v
    return out


class CompositeLink:
    """Inertial parameters of generalised link j about Oj in frame j: J+, MS+, M+."""

    def __init__(self, J: sympy.Matrix, MS: sympy.Matrix, M: sympy.Expr) -> None:
        self.J, self.MS, self.M = J, MS, M

    def spatial(self) -> sympy.Matrix:
        """The spatial inertia ``[[M+ I3, −M̂S+], [M̂S+, J+]]`` (guide eq. A4-3)."""
        S = skew(self.MS)
        rows = [[self.M if r == c else 0 for c in range(3)] + list(-S.row(r))
                for r in range(3)]
        rows += [list(S.row(r)) + list(self.J.row(r)) for r in range(3)]
        return sympy.Matrix(rows)

    def wrench(self, vp: sympy.Matrix, wp: sympy.Matrix) -> tuple[sympy.Matrix, sympy.Matrix]:
        """``(f, n) = (M+ v̇ − MS+ × ω̇, MS+ × v̇ + J+ ω̇)``: the spatial inertia times an
        acceleration, zeros kept."""
        return (self.M * vp - cross(self.MS, wp), cross(self.MS, vp) + self.J * wp)


def transfer(es: EquationSystem, geo: FrameGeometry, body: CompositeLink) -> CompositeLink:
    """Generalised link j seen from its antecedent: ``iRj J iRjᵀ``, ``iRj MS``, shift to Oi."""
    j = geo.j
    J = body.J
    rotations = list(reversed(geo.rotations))  # θ first, then α, then γ
    for n, (axis, c, s) in enumerate(rotations):
        J = rotate_symmetric(es, J, axis, c, s, f"JR{'abc'[n]}", j)
        if n < len(rotations) - 1:
            J = sympy.Matrix(J)
            J = _name_symmetric(es, J, f"R{'abc'[n]}", j)
    MS = es.assign_vector("MSR", j, geo.to_parent(body.MS, "MSR"))
    P = geo.P
    if any(P):
        Q = es.assign_vector("QM", j, MS + body.M * P / 2)
        pq = sum(P[k] * Q[k] for k in range(3))
        shift = 2 * pq * sympy.eye(3) - (P * Q.T + Q * P.T)
        J = J + shift
        MS = MS + body.M * P
    return CompositeLink(J, MS, body.M)


def _name_symmetric(es: EquationSystem, J: sympy.Matrix, base: str, j: int) -> sympy.Matrix:
    out = sympy.zeros(3, 3)
    for name, (r, c) in zip(_INERTIA_NAMES, _INDEX, strict=True):
        out[r, c] = out[c, r] = es.assign(es.name(f"{name}{base}", j), J[r, c])
    return out


def composite_link(es: EquationSystem, robot: Robot, j: int,
                   moved: list[CompositeLink]) -> CompositeLink:
    """Link j with the generalised links of its children already seen from frame j
    (:func:`transfer`) added, named ``XXPj``…, ``MSPj``, ``MPj`` when there are any."""
    link = robot.link(j)
    J, MS, M = link.inertia, link.first_moment, link.M
    for body in moved:
        J, MS, M = J + body.J, MS + body.MS, M + body.M
    if moved:
        J = _name_symmetric(es, J, "P", j)
        MS = es.assign_vector("MSP", j, MS)
        M = es.assign(es.name("MP", j), M)
    return CompositeLink(J, MS, M)


def composite_links(es: EquationSystem, robot: Robot, geometry: dict[int, FrameGeometry],
                    *, root: bool = False) -> dict[int, CompositeLink]:
    """Eqs. (3.97)–(3.99) for every link of the tree, leaves first (names ``XXP2``, ``MP2``…).

    With ``root`` (a floating or mobile base), link 0 too: the whole robot as one body about
    O0 in frame 0, the composite link 0 of paper eq. (30).
    """
    composite: dict[int, CompositeLink] = {}
    links = tree_links(robot)
    if root and robot.has_moving_base:
        links = (0,) + links
    for j in reversed(links):
        composite[j] = composite_link(es, robot, j, [
            transfer(es, geometry[k], composite[k]) for k in tree_children(robot, j)])
    return composite


def inertia_entries(es: EquationSystem, robot: Robot, prefix: str = "A", *,
                    output: bool = True, root: tuple[int, ...] = ()) -> sympy.Matrix:
    """The matrix A over the moving joints, its entries named ``{prefix}ij`` in ``es``.

    With ``output`` the entries are declared outputs, else plain intermediate variables.
    ``root`` lists coordinates of a moving base (indices in
    :data:`~symoro.kinematics.tree.BASE_COORDINATES`): they come first, with the blocks A11
    (composite link 0) and A12 of paper eq. (30), named ``{prefix}BBcd`` and ``{prefix}Bcj``
    (c, d = 1..6 the base coordinates).
    """
    joints = robot.moving_joints
    geometry = {j: FrameGeometry(es, robot, j) for j in tree_links(robot)}
    composite = composite_links(es, robot, geometry, root=bool(root))
    base = len(root)
    position = {j: base + n for n, j in enumerate(joints)}
    name = (lambda n, v: es.output(n, v)) if output else (lambda n, v: es.assign(n, v))
    A = sympy.zeros(base + len(joints), base + len(joints))
    if root:
        I0 = composite[0].spatial()
        for r, a in enumerate(root):
            for c, b in enumerate(root[r:], start=r):
                entry = name(es.name(f"{prefix}BB", a + 1, b + 1), I0[a, b])
                A[r, c] = A[c, r] = entry
    for j in joints:
        frame, body, link = robot.frame(j), composite[j], robot.link(j)
        if frame.sigma == 0:
            f = sympy.Matrix([-body.MS[1], body.MS[0], 0])
            n = sympy.Matrix([body.J[0, 2], body.J[1, 2], body.J[2, 2]])
            diagonal = body.J[2, 2]
        else:
            f = sympy.Matrix([0, 0, body.M])
            n = sympy.Matrix([body.MS[1], -body.MS[0], 0])
            diagonal = body.M
        A[position[j], position[j]] = name(es.name(prefix, j, j), diagonal + link.IA)
        k = j
        while robot.frame(k).ant != 0 or root:
            geo, i = geometry[k], robot.frame(k).ant
            f = es.assign_vector(es.name("AF", j) + "_", i, geo.to_parent(f, f"AF{j}_"))
            n = es.assign_vector(es.name("AN", j) + "_", i,
                                 geo.to_parent(n, f"AN{j}_") + cross(geo.P, f))
            if i == 0:  # the base rows: the wrench on link 0 for q̈j = 1
                wrench = list(f) + list(n)
                for r, a in enumerate(root):
                    A[r, position[j]] = A[position[j], r] = name(
                        es.name(f"{prefix}B", a + 1, j), wrench[a])
                break
            if robot.frame(i).sigma != 2:
                value = f[2] if robot.frame(i).sigma == 1 else n[2]
                entry = name(es.name(prefix, i, j), value)
                A[position[i], position[j]] = A[position[j], position[i]] = entry
            k = i
    return A


def tree_inertia_matrix(robot: Robot) -> Model:
    """A(q) of the tree (links 1..NL) by composite links (guide §3.6.1), ``Ajj += IAj``.

    The fixed-base model of :func:`symoro.dynamics.structure.inertia_matrix`; for a
    closed-loop robot the matrix of its equivalent tree.
    """
    joints = robot.moving_joints
    names = tuple(indexed_name("A", i, j, wide=robot.wide) for i in joints for j in joints)
    es = new_system(robot, outputs=names)
    A = inertia_entries(es, robot)
    return es.model("inm", A, robot=robot,
                    title=f"Inertia matrix of {robot.name}").pruned()

