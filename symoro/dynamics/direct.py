"""The direct dynamic model q̈ = f(q, q̇, Γ), recursive, without forming or inverting A [ddm].

Guide Appendix 4.4 (eqs. A4-1 to A4-24; the method of Armstrong, Featherstone and Brandl, in
the MDH notation) and §5.7.5.  Spatial vectors are (linear; angular) at the frame origin:
``V = (v, ω)``, wrenches ``(f, n)``, the joint axis ``ξj = (σj zj, σ̄j zj)`` and the spatial
inertia about Oj (eq. A4-3)::

    Ij = [[Mj I3, −M̂Sj], [M̂Sj, Jj]]

For ``i = a(j)`` the screw transform ``jXi = [[jRi, −jRi iP̂j], [0, jRi]]`` (A4-6) carries motion
to the child and ``jXiᵀ`` carries wrenches back.

1. Velocities (eqs. 4.1–4.2) and the velocity terms (A4-12, A4-15)::

       γj = (jRi (iωi × (iωi × iPj)) + 2σj jωi × q̇j zj,  σ̄j jωi × q̇j zj)        LWj, GAj
       βj = −(fej, nej) − (ωj × (ωj × MSj), ωj × (Jj ωj))                         BEj

2. Backward, j = n..1, over the children k of j (A4-19 to A4-24)::

       I*j = Ij + Σk kXjᵀ Kk kXj,    β*j = βj − Σk kXjᵀ αk                        MJEj, VBEj
       hj = I*j ξj,  Hj = ξjᵀ hj + IAj,  τj = Γj − FSj sign(q̇j) − FVj q̇j        JDj = 1/Hj
       Kj = I*j − hj hjᵀ / Hj,  αj = Kj γj + hj (τj + ξjᵀ β*j) / Hj − β*j         GKj, APj

   (a σ = 2 frame has no joint: ``Kj = I*j``, ``αj = I*j γj − β*j``).

3. Forward, j = 1..n, from ``V̇0 = (VP0 − G, WP0)``::

       VRj = jXi V̇i + γj,  q̈j = (τj + ξjᵀ β*j − hjᵀ VRj) / Hj,  V̇j = VRj + ξj q̈j

The 6×6 congruences ``Xᵀ K X`` are done one elementary rotation at a time (the three 3×3
blocks turn by ``R B Rᵀ``, the symmetric ones with the double angle) and then one translation
by ``iPj``, so that the zeros of the MDH parameters delete terms.

Examples
--------
>>> import symoro as sm
>>> model = sm.ddm(sm.Robot.serial(1))   # one link: q̈ = (Γ − friction − CZ1) / (ZZ1 + IA1)
>>> model.outputs
(QDP1,)
>>> for symbol, rhs in model.equations:
...     print(symbol, "=", rhs)
JD1 = 1/(IA1 + ZZ1)
TAU1 = -FS1*sign(QP1) - FV1*QP1 + GAM1
WJ1 = -CZ1 + TAU1
QDP1 = JD1*WJ1
"""

from __future__ import annotations

from typing import Mapping, Sequence

import sympy

from symoro.core.equations import EquationSystem, new_system
from symoro.core.frames import cross, skew
from symoro.core.linear import solve_symmetric
from symoro.core.model import Model
from symoro.deprecation import module_getattr
from symoro.dynamics.inertia import (
    CompositeLink,
    composite_link,
    rotate_symmetric,
    transfer,
)
from symoro.dynamics.tree import tree_children, tree_links
from symoro.kinematics.recursion import LinkRecursion
from symoro.robot import Robot, indexed_name

__all__ = ["tree_ddm", "DirectDynamics", "spatial_inertia", "solve_rigid_body",
           "SingularInertiaError"]

# renamed in 0.2 (the doors of every structure are symoro.dynamics.structure's)
__getattr__ = module_getattr("symoro.dynamics.direct", {
    "ddm": (lambda: tree_ddm, "symoro.ddm (any structure; direct.tree_ddm: the tree's)"),
})

_PAIRS = {"z": (0, 1), "x": (1, 2)}


class SingularInertiaError(ValueError):
    """The inertia a joint (or a free base) moves is zero: its acceleration is undetermined.

    Raised when the zero is symbolic (no mass and no inertia beyond a joint, no rotor inertia
    ``IA``), instead of a model that divides by zero and evaluates to NaN.  A pivot that is
    zero only for some numeric values cannot be seen here: check the values' masses.
    """


def _subtree(robot: Robot, j: int) -> list[int]:
    """Link j and every link carried by it, in frame order."""
    out, stack = [], [j]
    while stack:
        k = stack.pop()
        out.append(k)
        stack.extend(tree_children(robot, k))
    return sorted(out)


def _pivot(robot: Robot, j: int, value: sympy.Expr) -> sympy.Expr:
    """``Hj = ξjᵀ I*j ξj + IAj``, refused when it is symbolically zero (a massless chain)."""
    if value == 0 or value.is_zero:
        carried = _subtree(robot, j)
        links = ("link " if len(carried) == 1 else "links ") + ", ".join(map(str, carried))
        motion = "along" if robot.frame(j).sigma == 1 else "about"
        raise SingularInertiaError(
            f"{robot.name}: joint {j} moves no inertia {motion} its axis (none in {links}, "
            f"no rotor inertia IA{j}): its acceleration is undetermined "
            f"and the direct dynamic model would divide by zero; give those links a mass or "
            f"inertia, or joint {j} a rotor inertia IA, or make frame {j} fixed (sigma = 2)")
    return value


def spatial_inertia(robot: Robot, j: int) -> sympy.Matrix:
    """Eq. (A4-3): ``[[M I3, −M̂S], [M̂S, J]]`` of link j about Oj, in frame j."""
    link = robot.link(j)
    return _assemble(link.M * sympy.eye(3), -skew(link.first_moment), link.inertia)


def _blocks(K: sympy.Matrix) -> tuple[sympy.Matrix, sympy.Matrix, sympy.Matrix]:
    return K[:3, :3], K[:3, 3:], K[3:, 3:]


def _assemble(A: sympy.Matrix, B: sympy.Matrix, C: sympy.Matrix) -> sympy.Matrix:
    """``[[A, B], [Bᵀ, C]]``."""
    rows = [list(A.row(r)) + list(B.row(r)) for r in range(3)]
    rows += [list(B.col(r)) + list(C.row(r)) for r in range(3)]
    return sympy.Matrix(rows)


def _rotate_general(es: EquationSystem, B: sympy.Matrix, axis: str, c: sympy.Expr,
                    s: sympy.Expr, base: str, j: int) -> sympy.Matrix:
    """``E B Eᵀ`` for a general 3×3 B: rows then columns, the half-way product named."""
    p, q = _PAIRS[axis]
    if s == 0 and c == 1:
        return sympy.Matrix(B)
    E = sympy.eye(3)
    E[p, p], E[p, q], E[q, p], E[q, q] = c, -s, s, c
    half = E * B
    if c != 0 and s != 0:
        half = sympy.Matrix(3, 3, [es.assign(es.name(f"{base}{r + 1}{k + 1}", j), half[r, k])
                                   for r in range(3) for k in range(3)])
    return half * E.T


def _name_spatial(es: EquationSystem, K: sympy.Matrix, base: str, j: int) -> sympy.Matrix:
    """Name the 21 entries of a symmetric 6×6 matrix ``{base}{a}{b}{j}``, a ≤ b."""
    out = sympy.zeros(6, 6)
    for a in range(6):
        for b in range(a, 6):
            out[a, b] = out[b, a] = es.assign(es.name(base, 10 * (a + 1) + b + 1, j), K[a, b])
    return out


def solve_rigid_body(es: EquationSystem, body: CompositeLink, f: sympy.Matrix,
                     n: sympy.Matrix, names: Sequence[str]) -> tuple[sympy.Matrix, sympy.Matrix]:
    """``(v̇, ω̇)`` with ``[[M I3, −M̂S], [M̂S, J]] (v̇, ω̇) = (f, n)``, in customised form.

    The 6×6 solve of paper eq. (35) through the inertial parameters of the composite link
    (never a numeric inverse): with ``g = MS / M`` the centre of mass and
    ``Jc = J + M ĝ ĝ`` the inertia about it (Huygens–Steiner)::

        Jc ω̇ = n − g × f      (3×3, by LDLᵀ)      v̇ = f / M + g × ω̇

    ``names`` are the six unknowns' names (named, not declared outputs).
    """
    if body.M == 0:
        raise SingularInertiaError("the composite link has no mass: its acceleration is "
                                   "undetermined (give the base or its links a mass)")
    inv_m = es.assign(names[0] + "M", 1 / body.M)
    g = es.assign_vector(names[0] + "G", 0, body.MS * inv_m)
    Jc = sympy.Matrix(3, 3, lambda r, c: body.J[r, c]
                      - (sum(body.MS[k] * g[k] for k in range(3)) if r == c else 0)
                      + body.MS[r] * g[c])
    Jc = _name_symmetric3(es, Jc, names[0] + "J")
    if any(Jc[k, k] == 0 for k in range(3)):  # a zero diagonal: singular, being semi-definite
        raise SingularInertiaError("the composite link has no inertia about an axis through "
                                   "its centre of mass: its angular acceleration is "
                                   "undetermined (give the base or its links an inertia)")
    rhs = es.assign_vector(names[0] + "N", 0, n - cross(g, f))
    w = solve_symmetric(es, Jc, list(rhs), names[3:], tag=names[0], output=False)
    wp = sympy.Matrix(w)
    v = sympy.Matrix([es.assign(names[c], value)
                      for c, value in enumerate(f * inv_m + cross(g, wp))])
    return v, wp


def _name_symmetric3(es: EquationSystem, J: sympy.Matrix, base: str) -> sympy.Matrix:
    out = sympy.zeros(3, 3)
    for r in range(3):
        for c in range(r, 3):
            out[r, c] = out[c, r] = es.assign(es.name(base, r + 1, c + 1), J[r, c])
    return out


class DirectDynamics:
    """The three recursions of the direct dynamic model, written into an equation system.

    They are the three steps of the paper's algorithms too (eqs. 16–29 and 31–39), which differ
    only in what is known at each joint and at the base:

    - a joint whose torque is known (``torques``, default ``GAMj``) gets the articulated
      inertia ``Kj = I*j − hj hjᵀ / Hj`` and its acceleration in the last pass (A4-19,
      A4-20; paper eqs. 19–21, 27–28);
    - a joint whose acceleration is known (``known``) keeps ``Kj = I*j`` and
      ``αj = I*j ζj − β*j`` with ``ζj = γj + ξj q̈j`` (paper eqs. 22–23, 31, 34) and gets its
      torque in the last pass, ``Γj = ξjᵀ (I*j V̇j − β*j) + FSj sign(q̇j) + FVj q̇j +
      IAj q̈j`` (paper eqs. 26, 29, 37–38);
    - with ``floating``, link 0 is a "joint" whose six accelerations are unknown and whose
      wrench is zero: ``I*0 0V̇0 = β*0`` (paper eq. 35) gives them, then the true base
      acceleration is ``0V̇0 + (G, 0)`` (paper eq. 39).

    When every joint of a subtree has a known acceleration, ``I*`` of its links is the
    inertia of a composite link (paper eq. 33): it is carried as ``(J+, MS+, M+)`` by the
    composite-link transfer of guide eqs. 3.97–3.99 (:func:`symoro.dynamics.inertia.transfer`)
    rather than as a 6×6 congruence, and at the base the 6×6 system is solved through it
    (:func:`solve_rigid_body`); otherwise by a customised LDLᵀ.

    Parameters
    ----------
    es : EquationSystem
    robot : Robot
    known : mapping, optional
        Joint number -> known acceleration q̈j.
    torques : mapping, optional
        Joint number -> known torque Γj (default ``GAMj``) for the other joints.
    floating : bool
        Solve for the acceleration of link 0 (a floating base).
    """

    def __init__(self, es: EquationSystem, robot: Robot, *,
                 known: Mapping[int, sympy.Expr] | None = None,
                 torques: Mapping[int, sympy.Expr] | None = None,
                 floating: bool = False) -> None:
        self.es, self.robot = es, robot
        self.known = dict(known or {})
        self.torques = dict(torques or {})
        self.floating = floating and robot.has_moving_base
        #: the shared forward recursion, velocities only (step 1: ω, eqs. 4.1–4.2)
        self.recursion = LinkRecursion(es, robot, accelerations=False, angle_sums=False)
        self.geometry = self.recursion.geometry
        self.gamma: dict[int, sympy.Matrix] = {}
        self.beta: dict[int, sympy.Matrix] = {}
        self.Istar: dict[int, sympy.Matrix] = {}
        self.betastar: dict[int, sympy.Matrix] = {}
        self.K: dict[int, sympy.Matrix] = {}
        self.alpha: dict[int, sympy.Matrix] = {}
        self.h: dict[int, sympy.Matrix] = {}
        self.D: dict[int, sympy.Expr] = {}
        self.w_term: dict[int, sympy.Expr] = {}
        self.qdd: dict[int, sympy.Expr] = {}
        self.gam: dict[int, sympy.Expr] = {}
        #: composite links of the subtrees whose accelerations are all known
        self.body: dict[int, CompositeLink] = {}
        self.base_acceleration: tuple[sympy.Matrix, sympy.Matrix] | None = None
        self._rigid: dict[int, bool] = {}

    def links(self) -> tuple[int, ...]:
        return ((0,) if self.floating else ()) + tree_links(self.robot)

    def rigid(self, j: int) -> bool:
        """Are the accelerations of joint j and of all its subtree known (a composite link)?"""
        if j not in self._rigid:
            # a fixed frame alone is left to the 6×6 congruence of the DDM, which the
            # known-acceleration models replace by the composite transfer
            fixed = (j != 0 and self.robot.frame(j).sigma == 2
                     and bool(self.known or self.floating))
            own = j == 0 or j in self.known or fixed
            self._rigid[j] = own and all(self.rigid(k) for k in tree_children(self.robot, j))
        return self._rigid[j]

    # -- 1. velocities and velocity terms ----------------------------------------------
    def velocities(self) -> None:
        es, robot = self.es, self.robot
        state = self.recursion.run()
        for j in tree_links(robot):
            frame, geo = robot.frame(j), self.geometry[j]
            i = frame.ant
            wi = state[j].wi
            qd = self.recursion.qp(j)
            # γj (A4-12): centripetal acceleration of Oj and the Coriolis terms of joint j
            lin = sympy.zeros(3, 1)
            wpar = state[i].w
            if any(wpar) and geo.has_offset:
                wwp = es.assign_vector("WWP", j, cross(wpar, cross(wpar, geo.P)))
                lin = geo.to_child(wwp, "LW")
            ang = sympy.zeros(3, 1)
            coriolis = sympy.Matrix([wi[1] * qd, -wi[0] * qd, 0])
            if frame.sigma == 1:
                lin = lin + 2 * coriolis
            elif frame.sigma == 0:
                ang = coriolis
            self.gamma[j] = sympy.Matrix.vstack(es.assign_vector("LW", j, lin),
                                                es.assign_vector("GA", j, ang))
        for j in self.links():
            self.beta[j] = self._beta(j, state[j].w)

    def _beta(self, j: int, w: sympy.Matrix) -> sympy.Matrix:
        """βj (A4-15): minus the external wrench and the gyroscopic terms."""
        link = self.robot.link(j)
        sw = cross(w, cross(w, link.first_moment))
        jw = self.es.assign_vector("JW", j, link.inertia * w)
        kw = cross(w, jw)
        beta = -sympy.Matrix.vstack(link.external_force + sw, link.external_moment + kw)
        return self._name6("BE", j, beta)

    def _name6(self, base: str, j: int, v: sympy.Matrix) -> sympy.Matrix:
        return sympy.Matrix([self.es.assign(self.es.name(base, c, j), v[c - 1])
                             for c in range(1, 7)])

    # -- transfers between frames -------------------------------------------------------
    def inertia_to_parent(self, k: int, K: sympy.Matrix) -> sympy.Matrix:
        """``kXiᵀ K kXi``: rotations first (θ, α, γ), then the translation by ``iPk``."""
        es, geo = self.es, self.geometry[k]
        if self.rigid(k):  # a composite link: its ten parameters (guide eqs. 3.97–3.99)
            return transfer(es, geo, self.body[k]).spatial()
        A, B, C = _blocks(K)
        rotations = list(reversed(geo.rotations))
        for n, (axis, c, s) in enumerate(rotations):
            tag = "abc"[n]
            A = rotate_symmetric(es, A, axis, c, s, f"TKA{tag}", k)
            B = _rotate_general(es, B, axis, c, s, f"TKB{tag}", k)
            C = rotate_symmetric(es, C, axis, c, s, f"TKC{tag}", k)
            if n < len(rotations) - 1:
                A, B, C = _blocks(_name_spatial(es, _assemble(A, B, C), f"TK{tag}", k))
        if any(geo.P):
            A, B, C = _blocks(_name_spatial(es, _assemble(A, B, C), "TKR", k))
            Ph = skew(geo.P)
            B2 = B - A * Ph
            B2 = sympy.Matrix(3, 3, [es.assign(es.name("TKS", 10 * (r + 1) + c + 1, k),
                                               B2[r, c]) for r in range(3) for c in range(3)])
            C = C + Ph * B2 - B.T * Ph
            B = B2
        return _assemble(A, B, C)

    def wrench_to_parent(self, k: int, F: sympy.Matrix, base: str) -> sympy.Matrix:
        """``kXiᵀ (f, n) = (iRk f, iRk n + iPk × iRk f)``."""
        geo = self.geometry[k]
        f = self.es.assign_vector(f"{base}F", k, geo.to_parent(F[:3, 0], f"{base}F"))
        n = geo.to_parent(F[3:, 0], f"{base}N") + cross(geo.P, f)
        return sympy.Matrix.vstack(f, n)

    # -- 2. backward recursion ----------------------------------------------------------
    def backward(self) -> None:
        es, robot = self.es, self.robot
        for j in reversed(self.links()):
            children = tree_children(robot, j)
            betastar = self.beta[j]
            for k in children:
                betastar = betastar - self.wrench_to_parent(k, self.alpha[k], "TA")
            if self.rigid(j):
                self.body[j] = composite_link(es, robot, j, [
                    transfer(es, self.geometry[k], self.body[k]) for k in children])
                Istar = self.body[j].spatial()
            else:
                Istar = spatial_inertia(robot, j)
                for k in children:
                    Istar = Istar + self.inertia_to_parent(k, self.K[k])
                if children:
                    Istar = _name_spatial(es, Istar, "MJE", j)
            if children:
                betastar = self._name6("VBE", j, betastar)
            self.Istar[j], self.betastar[j] = Istar, betastar
            if j == 0:
                continue
            frame, gamma = robot.frame(j), self.gamma[j]
            if frame.sigma == 2 or j in self.known:
                # a known acceleration (none for a fixed frame): Kj = I*j (paper eqs. 22-23)
                self.K[j] = Istar
                zeta = gamma
                if frame.sigma != 2:
                    zeta = sympy.Matrix(gamma)
                    zeta[self._axis(j)] += self.known[j]
                alpha = self._inertia_times(j, zeta) - betastar
            else:
                axis = self._axis(j)
                h = Istar[:, axis]
                link, joint = robot.link(j), robot.joint(j)
                D = es.assign(es.name("JD", j), 1 / _pivot(robot, j, h[axis] + link.IA))
                gam = self.torques.get(j, joint.GAM)
                tau = es.assign(es.name("TAU", j), gam - link.FS * sympy.sign(joint.QP)
                                - link.FV * joint.QP)
                w_term = es.assign(es.name("WJ", j), tau + betastar[axis])
                U = sympy.Matrix([es.assign(es.name("JU", c, j), h[c - 1] * D)
                                  for c in range(1, 7)])
                K = _name_spatial(es, Istar - U * h.T, "GK", j)
                self.K[j], self.h[j], self.D[j], self.w_term[j] = K, h, D, w_term
                alpha = K * gamma + U * w_term - betastar
            self.alpha[j] = self._name6("AP", j, alpha)

    def _axis(self, j: int) -> int:
        return 2 if self.robot.frame(j).sigma == 1 else 5

    def _inertia_times(self, j: int, V: sympy.Matrix) -> sympy.Matrix:
        """``I*j V`` (through the composite link's parameters when it is one)."""
        if self.rigid(j):
            f, n = self.body[j].wrench(V[:3, 0], V[3:, 0])
            return sympy.Matrix.vstack(f, n)
        return self.Istar[j] * V

    # -- the base -----------------------------------------------------------------------
    def solve_base(self, names: Sequence[str]) -> sympy.Matrix:
        """``0V̇0 = (I*0)⁻¹ β*0`` (paper eq. 35), gravity included: ``0V̇0 = 0V̇b − (G, 0)``."""
        beta = self.betastar[0]
        if self.rigid(0):
            try:
                v, w = solve_rigid_body(self.es, self.body[0], beta[:3, 0], beta[3:, 0], names)
            except SingularInertiaError as error:  # say which robot and which body
                raise SingularInertiaError(f"{self.robot.name}: the base (link 0 and every "
                                           f"link it carries): {error}") from None
        else:
            x = solve_symmetric(self.es, self.Istar[0], list(beta), names, tag="B",
                                output=False)
            v, w = sympy.Matrix(x[:3]), sympy.Matrix(x[3:])
        self.base_acceleration = (v, w)
        return sympy.Matrix.vstack(v, w)

    # -- 3. forward recursion -----------------------------------------------------------
    def forward(self, names: Mapping[int, str],
                torque_names: Mapping[int, str] | None = None,
                base_names: Sequence[str] = ("VB1", "VB2", "VB3", "WB1", "WB2", "WB3"),
                ) -> None:
        es, robot = self.es, self.robot
        torque_names = torque_names or {}
        if self.floating:
            acc = {0: self.solve_base(base_names)}
        else:
            acc = {0: sympy.Matrix.vstack(sympy.Matrix(robot.VP0) - sympy.Matrix(robot.G),
                                          sympy.Matrix(robot.WP0))}
        for j in tree_links(robot):
            frame, geo = robot.frame(j), self.geometry[j]
            parent = acc[frame.ant]
            vsp = parent[:3, 0] + cross(parent[3:, 0], geo.P)
            if any(geo.P):
                vsp = es.assign_vector("VSP", j, vsp)
            lin = geo.to_child(vsp, "VR")
            ang = geo.to_child(parent[3:, 0], "VR")
            VR = sympy.Matrix.vstack(lin, ang) + self.gamma[j]
            VR = self._name6("VR", j, VR)
            if frame.sigma == 2:
                acc[j] = VR
                continue
            axis = self._axis(j)
            V = sympy.Matrix(VR)
            if j in self.known:
                qdd = self.known[j]
            else:
                h = self.h[j]
                qdd = es.output(names[j], self.D[j] * (self.w_term[j] - (h.T * VR)[0, 0]))
                self.qdd[j] = qdd
            V[axis] = V[axis] + qdd
            acc[j] = sympy.Matrix.vstack(es.assign_vector("VP", j, V[:3, 0]),
                                         es.assign_vector("WP", j, V[3:, 0]))
            if j in self.known:
                self.gam[j] = self._known_torque(j, acc[j], torque_names)

    def _known_torque(self, j: int, V: sympy.Matrix, names: Mapping[int, str]) -> sympy.Expr:
        """Seed eqs. (26), (29): ``Γj = ξjᵀ (I*j V̇j − β*j)`` plus friction and rotor."""
        link, joint = self.robot.link(j), self.robot.joint(j)
        axis = self._axis(j)
        if self.rigid(j):  # only the component along the joint axis
            body = self.body[j]
            MS, vp, wp = body.MS, V[:3, 0], V[3:, 0]
            row = (body.M * vp[2] - (MS[0] * wp[1] - MS[1] * wp[0]) if axis == 2 else
                   MS[0] * vp[1] - MS[1] * vp[0] + sum(body.J[2, c] * wp[c] for c in range(3)))
        else:
            row = (self.Istar[j][axis, :] * V)[0, 0]
        force = row - self.betastar[j][axis]
        value = (force + link.FS * sympy.sign(joint.QP) + link.FV * joint.QP
                 + link.IA * self.known[j])
        name = names.get(j, self.es.name("GAM", j))
        return self.es.output(name, value)

    def run(self, names: Mapping[int, str], torque_names: Mapping[int, str] | None = None,
            base_names: Sequence[str] = ("VB1", "VB2", "VB3", "WB1", "WB2", "WB3"),
            ) -> dict[int, sympy.Expr]:
        """The three passes; returns the accelerations (outputs ``names``) of the joints
        whose torque is known; :attr:`gam` holds the torques of the others."""
        self.velocities()
        self.backward()
        self.forward(names, torque_names, base_names)
        return self.qdd


def tree_ddm(robot: Robot) -> Model:
    """q̈ of the tree (links 1..NL) by the recursive algorithm (guide Appendix 4.4).

    The fixed-base model of :func:`symoro.dynamics.structure.ddm`; for a closed-loop robot
    the model of its equivalent tree.
    """
    joints = robot.moving_joints
    names = {j: indexed_name("QDP", j, wide=robot.wide) for j in joints}
    es = new_system(robot, outputs=tuple(names.values()))
    qdd = DirectDynamics(es, robot).run(names)
    result = sympy.Matrix([qdd[j] for j in joints])
    return es.model("ddm", result, robot=robot,
                    title=f"Direct dynamic model of {robot.name}").pruned()


#: Names of the base acceleration ``0V̇b`` (paper eq. 39) and of ``WV̇b`` (eq. 40).
BASE_ACCELERATION = ("VPB1", "VPB2", "VPB3", "WPB1", "WPB2", "WPB3")
WORLD_ACCELERATION = ("VPW1", "VPW2", "VPW3", "WPW1", "WPW2", "WPW3")


def three_step_model(robot: Robot, name: str, title: str, *,
                     known: Mapping[int, sympy.Expr],
                     torques: Mapping[int, sympy.Expr] | None = None,
                     floating: bool = False, world: bool = True) -> Model:
    """A model of :class:`DirectDynamics`: the unknown accelerations and torques.

    Outputs, in this order: with ``floating`` the true base acceleration ``0V̇b`` of paper
    eq. (39), ``VPB1..3`` (of O0) and ``WPB1..3`` (ω̇0), in frame 0; then for each moving
    joint j in frame order ``QDPj`` if its torque is known, ``GAMj`` if its acceleration
    is (``known``); with ``floating`` and ``world``, ``WV̇b = diag(WR0, WR0) 0V̇b`` of eq.
    (40), ``VPW1..3``, ``WPW1..3``, with ``WR0`` the rotation of the robot's ``Z``.
    ``result`` is the column of the base acceleration (frame 0) and the joint unknowns.
    """
    joints = robot.moving_joints
    qdd_names = {j: indexed_name("QDP", j, wide=robot.wide) for j in joints if j not in known}
    gam_names = {j: indexed_name("GAM", j, wide=robot.wide) for j in joints if j in known}
    floating = floating and robot.has_moving_base
    base = (BASE_ACCELERATION + (WORLD_ACCELERATION if world else ())) if floating else ()
    es = new_system(robot, outputs=(*qdd_names.values(), *gam_names.values(), *base))
    dynamics = DirectDynamics(es, robot, known=known, torques=torques, floating=floating)
    qdd = dynamics.run(qdd_names, gam_names)
    result = _base_outputs(es, robot, dynamics, world) if floating else []
    result += [qdd[j] if j in qdd else dynamics.gam[j] for j in joints]
    order = [*base[:6], *(indexed_name("QDP" if j in qdd else "GAM", j, wide=robot.wide)
                          for j in joints), *base[6:]]
    es.sort_outputs(order)
    return es.model(name, sympy.Matrix(result), robot=robot, title=title).pruned()


def _base_outputs(es: EquationSystem, robot: Robot, dynamics: DirectDynamics,
                  world: bool) -> list[sympy.Expr]:
    """The outputs of a floating base's acceleration: ``0V̇b`` (``VPB1..3``, ``WPB1..3``,
    eq. 39, gravity added back) and, with ``world``, ``WV̇b`` (``VPW1..3``, ``WPW1..3``, eq.
    40); returns ``0V̇b``, the first entries of the model's result."""
    assert dynamics.base_acceleration is not None
    v, w = dynamics.base_acceleration
    vb = sympy.Matrix([es.output(n, x + g) for n, x, g in
                       zip(BASE_ACCELERATION[:3], v, robot.G, strict=True)])
    wb = sympy.Matrix([es.output(n, x)
                       for n, x in zip(BASE_ACCELERATION[3:], w, strict=True)])
    if world:
        R = robot.base_transform[:3, :3]
        for n, x in zip(WORLD_ACCELERATION, list(R * vb) + list(R * wb), strict=True):
            es.output(n, x)
    return list(vb) + list(wb)
