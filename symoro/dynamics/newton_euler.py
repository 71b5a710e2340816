"""The inverse dynamic model by the customised Newton–Euler algorithm [dyn/idm].

Guide §3.4.2 (eqs. 3.45–3.55) for serial robots and §4.2.1 (eqs. 4.1–4.10) for trees; the paper
§IV-B, eqs. (5)–(11).  With ``i = a(j)``, the forward recursion, for j = 1..n, gives::

    jωi = jRi iωi                                   WIj     (4.1)
    jωj = jωi + σ̄j q̇j zj                            Wj      (4.2)
    jω̇j = jRi iω̇i + σ̄j (q̈j zj + jωi × q̇j zj)       WPj     (4.3)
    jV̇j = jRi (iV̇i + iUi iPj) + σj (q̈j zj + 2 jωi × q̇j zj)
                                                    VSPj, VPj (4.4)
    jUj = jω̇̂j + jω̂j jω̂j                             DVj, Uj (3.45, 3.58)
    jFj = Mj jV̇j + jUj jMSj                           Fj      (4.5)
    jNOj = jJj jω̇j + jωj × (jJj jωj)                  NOj     (4.6, 3.51 with PISj)

with ``0ω0 = W0``, ``0ω̇0 = WP0`` and gravity folded into ``0V̇0 = VP0 − G`` (eq. 3.39); the
backward recursion, for j = n..1::

    jfj = jFj + jfej + Σ_{a(k)=j} jRk kfk                      Ej, FDIk  (4.7, 4.8)
    jnj = jNOj + jMSj × jV̇j + jnej + Σ_{a(k)=j} (jRk knk + jPk × jRk kfk)
                                                                Nj, NDIk  (4.9)
    Γj = σj fzj + σ̄j nzj + FSj sign(q̇j) + FVj q̇j + IAj q̈j       GAMj      (4.10)

where ``(fej, nej) = (FX..FZ, CX..CZ)j`` is the wrench exerted by link j on the environment.
Each component is one equation whose non-trivial right-hand side gets a name (guide §3.5.1):
exact zeros and ±1 delete terms, and the unused equations are removed at the end.  The
rotations are applied as elementary rotations (:mod:`symoro.dynamics.frames`), never as full
matrices.  ``V0`` does not enter a fixed-base model (only accelerations and ω do).

One saving beyond the guide's algorithm: when a revolute link k has its origin on that of its
antecedent j (``jPk = 0``, a wrist), ``jRk (Mk kV̇k) = Mk jV̇j``, so the mass term of k is
added to j's own as ``MTj = Mj + Mk`` and left out of ``Fk`` (three products and two sums
fewer per such link; ``Ek`` then lacks ``Mk V̇k``, which only ``Ej`` needed).

Two more savings, exact for any robot (they rest on identities of rotations, not on the
values of the parameters):

- when ``zk`` is a coordinate axis ``±e_m`` of frame j = a(k) (γk, αk multiples of π/2), a
  rotation about ``zk`` keeps the part of ω orthogonal to it, so ``U33k = −(ωk1² + ωk2²)``
  equals ``Ummj`` (:meth:`NewtonEuler.known_u33`): one sum fewer per such link;
- for two parallel revolute joints (``γk = αk = 0``) the two rotations about z compose with
  the sum of the angles, ``Rot(z,θj) Rot(z,θk) = Rot(z,θj+θk)`` (guide eq. 1.3; the
  ``C23``, ``S23`` of the fast geometric model, §2.2.3, here formed as products): ``kωk``
  and ``kω̇k`` are taken from link ``a(j)`` directly when that is cheaper (a vertical first
  axis followed by two parallel ones,
  :meth:`~symoro.kinematics.recursion.LinkRecursion.summed_rotation`), and the plane
  part of ``knk`` goes to ``a(j)`` in one rotation, so that the part of ``jnj`` that only
  one row of ``a(j)Rj`` needs is not formed in full (:meth:`NewtonEuler._moment_to_parent`).
  The x, y components of ``Nj`` then lack that of ``jRk knk`` (z, the torque, is complete).

For the RX-90 with every parameter symbolic and the wrench on link 6 only, these bring the
IDM from 300 multiplications and 306 additions to 298 and 299, the CCG from 285/279 to
277/262.

Frames with σj = 2 carry a link but no joint: they get no torque.

Examples
--------
>>> import sympy
>>> import symoro as sm
>>> robot = sm.Robot.serial(1)                       # one revolute link, gravity (0, 0, G3)
>>> model = sm.idm(robot)
>>> model.outputs
(GAM1,)
>>> model.equations[-1][1]
FS1*sign(QP1) + FV1*QP1 + IA1*QDP1 + N31
"""

from __future__ import annotations

from typing import Any, Mapping

import sympy

from symoro.core.equations import EquationSystem, new_system
from symoro.core.frames import axis_rotation, cross, rotate
from symoro.core.model import Model
from symoro.deprecation import module_getattr
from symoro.dynamics.tree import tree_children, tree_links
from symoro.kinematics.recursion import LinkRecursion, LinkState, base_state
from symoro.robot import Robot, indexed_name

__all__ = ["NewtonEuler", "torque_model", "tree_idm", "tree_ccg"]

# renamed in 0.2 (the doors of every structure are symoro.dynamics.structure's)
__getattr__ = module_getattr("symoro.dynamics.newton_euler", {
    "idm": (lambda: tree_idm, "symoro.idm (any structure; newton_euler.tree_idm: the tree's)"),
    "ccg": (lambda: tree_ccg, "symoro.ccg (any structure; newton_euler.tree_ccg: the tree's)"),
})

ZERO = sympy.Integer(0)


class NewtonEuler:
    """The two recursions of the Newton–Euler algorithm, written into an equation system.

    Reusable by the other dynamic models: H is this with q̈ = 0 (:func:`ccg`), the
    closed-loop models run it on the equivalent tree (:mod:`symoro.dynamics.closed_loop`).

    Parameters
    ----------
    es : EquationSystem
    robot : Robot
    qdd : mapping, optional
        Joint accelerations by joint number (default: each joint's ``QDP``).
    gravity, friction, rotor, wrench : bool
        Include gravity (``G``), friction (``FS``, ``FV``), rotor inertia (``IA``) and the
        external wrenches (``FX..CZ``).
    fold_masses : bool
        Carry the mass term of concurrent revolute links by their antecedent (see
        :meth:`folded`); then ``Ej`` of such a link lacks ``Mj V̇j``.
    root : bool
        For a floating or mobile base, link 0 too: its wrench and the wrench ``0f0``,
        ``0n0`` the environment must exert on it (:attr:`E`, :attr:`N` of link 0) for the
        given motion of the base — the backward recursion continued to j = 0 (paper eq. 10).
    start : LinkState, optional
        The motion of link 0 (default: ``W0``, ``WP0`` and ``VP0 − G``, guide eq. 3.39).
    qp : mapping, optional
        Joint velocities by joint number (default: each joint's ``QP``), for the recursion
        and the friction.
    """

    def __init__(self, es: EquationSystem, robot: Robot, *,
                 qdd: Mapping[int, sympy.Expr] | None = None, gravity: bool = True,
                 friction: bool = True, rotor: bool = True, wrench: bool = True,
                 fold_masses: bool = True, root: bool = False,
                 start: LinkState | None = None,
                 qp: Mapping[int, sympy.Expr] | None = None) -> None:
        self.es, self.robot = es, robot
        self.qdd = {j: robot.joint(j).QDP for j in robot.moving_joints}
        self.qdd.update(qdd or {})
        self.qp = {j: robot.joint(j).QP for j in robot.moving_joints}
        self.qp.update(qp or {})
        self.gravity, self.friction, self.rotor, self.wrench = gravity, friction, rotor, wrench
        self.fold_masses = fold_masses
        self.root = root and robot.has_moving_base
        self._rows: dict[int, frozenset[int]] = {}
        if start is None:
            start = base_state(robot, gravity=gravity, velocity=False)
        #: the forward recursion (guide eqs. 4.1–4.4), with gravity in 0V̇0 = VP0 − G
        self.recursion = LinkRecursion(es, robot, qp=qp, qdp=self.qdd, u33=self.known_u33,
                                       start=start)
        self.geometry = self.recursion.geometry
        self.state = self.recursion.state
        self.F: dict[int, sympy.Matrix] = {}
        self.NO: dict[int, sympy.Matrix] = {}
        self.E: dict[int, sympy.Matrix] = {}
        self.N: dict[int, sympy.Matrix] = {}

    def moment_rows(self, j: int) -> frozenset[int]:
        """The components of ``jnj`` the torques may depend on (a conservative answer).

        Row z for a revolute joint's own torque; the rows that ``a(j)Rj`` sends to the
        rows the antecedent needs (``Rot(z,θj)`` mixes x and y).
        """
        if j in self._rows:
            return self._rows[j]
        frame = self.robot.frame(j)
        rows = {2} if frame.sigma == 0 else set()
        if frame.ant != 0:
            E = axis_rotation(self.robot.frame(j))
            for r in self.moment_rows(frame.ant):
                if E[r, 0] != 0 or E[r, 1] != 0:
                    rows |= {0, 1}
                if E[r, 2] != 0:
                    rows.add(2)
        self._rows[j] = result = frozenset(rows)
        return result

    def known_u33(self, k: int) -> sympy.Expr | None:
        """``U33k`` taken from the antecedent's U, when that is free (one sum fewer).

        ``kωk − kRj jωj`` is along ``zk`` (zero or ``q̇k zk``), and a rotation about ``zk``
        keeps the norm of the part of ω orthogonal to ``zk``: ``ωk1² + ωk2² = |jωj|² −
        (jωj·jzk)²``.  When ``jzk = ±e_m`` (γk, αk multiples of π/2, guide eq. 1.3), this is
        ``Σ_{l≠m} ωjl²``, so ``U33k = DV11k + DV22k`` equals ``Ummj`` — computed anyway when
        the two DV of j it sums enter ``jNOj`` (row m, through the product of inertia of
        eq. 3.51 not involving m), or the sum itself enters j's other terms.
        """
        if k == 0:
            return None
        j = self.robot.frame(k).ant
        if j == 0:
            return None
        z = axis_rotation(self.robot.frame(k))[:, 2]
        axes = [m for m in range(3) if z[m] != 0]
        if len(axes) != 1 or not z[axes[0]].is_Number or abs(z[axes[0]]) != 1:
            return None
        m = axes[0]
        link = self.robot.link(j)
        product = (link.YZ, link.XZ, link.XY)[m]
        if product == 0 or m not in self.moment_rows(j):
            return None
        return self.recursion.U(j)[m, m]

    def forward_kinematics(self) -> None:
        """ω, ω̇ and V̇ of every link (eqs. 4.1–4.4), by the shared recursion."""
        self.recursion.run()

    def folded(self, j: int) -> bool:
        """Is the mass term of link j carried by its antecedent?

        A revolute joint whose origin coincides with that of its antecedent (``iPj = 0``)
        does not move Oj: ``iRj (Mj jV̇j) = Mj iV̇i``.  The term ``Mj V̇`` is then added, with the
        antecedent's own, as ``(Mi + Mj) iV̇i``: three products and two sums fewer (the wrist of
        a 6R arm).  ``jfj`` is then computed without it (it is needed only by the
        antecedent, never for the moment since ``iPj = 0``).
        """
        if j == 0:
            return False
        frame = self.robot.frame(j)
        return (self.fold_masses and frame.sigma == 0 and frame.ant != 0
                and not self.geometry[j].has_offset)

    def links(self) -> tuple[int, ...]:
        """The links whose wrench is formed: 1..NL, and link 0 first with :attr:`root`."""
        return ((0,) if self.root else ()) + tree_links(self.robot)

    def link_wrenches(self) -> None:
        """The total force ``jFj`` and moment ``jNOj`` of every link (eqs. 4.5, 4.6).

        ``Fj`` holds the mass terms of the folded children (see :meth:`folded`): ``MTj`` is
        ``Mj`` plus their masses, and zero for a folded link.
        """
        es, robot = self.es, self.robot
        carried: dict[int, sympy.Expr] = {}
        for j in reversed(self.links()):
            mass = robot.link(j).M + sum((carried[k] for k in tree_children(robot, j)
                                          if self.folded(k)), ZERO)
            carried[j] = es.assign(es.name("MT", j), mass)
        for j in self.links():
            link, state = robot.link(j), self.state[j]
            U = self.recursion.U(j)
            mass = ZERO if self.folded(j) else carried[j]
            self.F[j] = es.assign_vector("F", j, mass * state.vp + U * link.first_moment)
            self.NO[j] = es.assign_vector("NO", j, self._inertia_moment(j))

    def _inertia_moment(self, j: int) -> sympy.Matrix:
        """``J ω̇ + ω × (J ω)`` in the guide's form with ``PISj`` and ``DVj`` (§3.5.1.2)."""
        es, link, state = self.es, self.robot.link(j), self.state[j]
        U, wp = state.U, state.wp
        assert U is not None and wp is not None  # formed by link_wrenches
        dv = lambda a, b: state.DV[(min(a, b) - 1, max(a, b) - 1)]  # noqa: E731
        pis = [es.assign(es.name("PIS", c, j), value) for c, value in enumerate(
            (link.ZZ - link.YY, link.XX - link.ZZ, link.YY - link.XX), start=1)]
        XX, XY, XZ, YY, YZ, ZZ = link.XX, link.XY, link.XZ, link.YY, link.YZ, link.ZZ
        return sympy.Matrix([
            wp[0] * XX + dv(2, 3) * pis[0] + U[1, 0] * XZ - U[2, 0] * XY
            + (dv(3, 3) - dv(2, 2)) * YZ,
            wp[1] * YY + dv(1, 3) * pis[1] + U[2, 1] * XY - U[0, 1] * YZ
            + (dv(1, 1) - dv(3, 3)) * XZ,
            wp[2] * ZZ + dv(1, 2) * pis[2] + U[0, 2] * YZ - U[1, 2] * XZ
            + (dv(2, 2) - dv(1, 1)) * XY,
        ])

    # -- backward -----------------------------------------------------------------------
    def backward(self) -> dict[int, sympy.Expr]:
        """Reaction wrenches ``jfj``, ``jnj`` (eqs. 4.7–4.9); returns Γj, not yet named.

        With :attr:`root`, the recursion ends at link 0: ``E`` and ``N`` of link 0 are the
        wrench the environment exerts on the base.
        """
        es, robot = self.es, self.robot
        fdi: dict[int, sympy.Matrix] = {}   # a(k)Rk kfk, by child k
        ndi: dict[int, sympy.Matrix] = {}   # a(k)Rk knk
        torques: dict[int, sympy.Expr] = {}
        for j in reversed(self.links()):
            f, n, pending = self._reaction(j, fdi, ndi)
            frame = robot.frame(j) if j else None
            if frame is not None and frame.sigma != 2:
                torques[j] = self.joint_torque(j, f, n)
            if frame is not None and (frame.ant != 0 or self.root):
                geo = self.geometry[j]
                fdi[j] = es.assign_vector("FDI", j, geo.to_parent(f, "FDI"))
                if any(pending):
                    ndi[j] = es.assign_vector("NDI", j, self._moment_to_parent(j, n, pending))
        return torques

    def _reaction(self, j: int, fdi: dict[int, sympy.Matrix], ndi: dict[int, sympy.Matrix],
                  ) -> tuple[sympy.Matrix, sympy.Matrix, sympy.Matrix]:
        """``jfj``, ``jnj`` named ``Ej``, ``Nj`` (eqs. 4.7–4.9), and the plane part of the
        moments of parallel children still to be rotated (see ``_moment_to_parent``)."""
        es, robot = self.es, self.robot
        link, state = robot.link(j), self.state[j]
        f = self.F[j]
        n = self.NO[j] + cross(link.first_moment, state.vp)
        if self.wrench:
            f = f + link.external_force
            n = n + link.external_moment
        grandparent = robot.frame(j).ant if j else None
        pending = sympy.zeros(3, 1)  # Rot(z,θj+θk) knk in the plane, for parallel k
        for k in tree_children(robot, j):
            f = f + fdi[k]
            n = n + cross(self.geometry[k].P, fdi[k])
            if k in self.recursion.summed and grandparent not in (None, 0):
                c, s = self.recursion.summed[k]
                nk = self.N[k]
                n = n + sympy.Matrix([0, 0, nk[2]])
                pending = pending + sympy.Matrix([c * nk[0] - s * nk[1],
                                                  s * nk[0] + c * nk[1], 0])
            else:
                n = n + self._child_moment(k, ndi)
        self.E[j] = f = es.assign_vector("E", j, f)
        self.N[j] = n = es.assign_vector("N", j, n)
        return f, n, pending

    def _child_moment(self, k: int, ndi: dict[int, sympy.Matrix]) -> sympy.Matrix:
        """``a(k)Rk knk``, formed when the antecedent first needs it."""
        if k not in ndi:
            ndi[k] = self.es.assign_vector("NDI", k, self.geometry[k].to_parent(self.N[k],
                                                                                 "NDI"))
        return ndi[k]

    def _moment_to_parent(self, j: int, n: sympy.Matrix, pending: sympy.Matrix,
                          ) -> sympy.Matrix:
        """``a(j)Rj jnj`` when the plane part of parallel children's moments is ``pending``.

        ``jnj`` then lacks ``Rot(z,θk) knk`` in the plane: the first rotation, by θj, is
        applied to it with the summed angle, ``Rot(z,θj) Rot(z,θk) = Rot(z,θj+θk)``; the
        same products and sums as rotating twice, but the plane part of ``jnj`` that only
        one row of ``a(j)Rj`` needs is no longer formed in full.
        """
        es = self.es
        steps = list(reversed(self.geometry[j].rotations))
        _, c, s = steps[0]
        v = sympy.Matrix([c * n[0] - s * n[1], s * n[0] + c * n[1], n[2]]) + pending
        for idx, (axis, c, s) in enumerate(steps[1:]):
            v = es.assign_vector(f"NDI{'abc'[idx]}", j, v)
            v = rotate(axis, c, s, v)
        return v

    def joint_torque(self, j: int, f: sympy.Matrix, n: sympy.Matrix) -> sympy.Expr:
        """Eq. (4.10): projection on the joint axis plus friction and rotor inertia."""
        robot = self.robot
        frame, link, joint = robot.frame(j), robot.link(j), robot.joint(j)
        gam = f[2] if frame.sigma == 1 else n[2]
        if self.friction:
            qp = self.qp.get(j, joint.QP)
            gam = gam + link.FS * sympy.sign(qp) + link.FV * qp
        if self.rotor:
            gam = gam + link.IA * self.qdd.get(j, ZERO)
        return gam

    def run(self) -> dict[int, sympy.Expr]:
        self.forward_kinematics()
        self.link_wrenches()
        return self.backward()


def torque_model(robot: Robot, name: str, prefix: str, title: str, **options: Any) -> Model:
    """The model whose outputs ``{prefix}j`` are the joint torques of :class:`NewtonEuler`
    run with ``options``, dead equations pruned."""
    names = tuple(indexed_name(prefix, j, wide=robot.wide) for j in robot.moving_joints)
    es = new_system(robot, outputs=names)
    torques = NewtonEuler(es, robot, **options).run()
    outputs = [es.output(es.name(prefix, j), torques[j]) for j in robot.moving_joints]
    return es.model(name, sympy.Matrix(outputs), robot=robot, title=title).pruned()


def tree_idm(robot: Robot) -> Model:
    """Γ of the tree (links 1..NL) with every joint's motion given (guide eqs. 4.1–4.10).

    The fixed-base model of :func:`symoro.dynamics.structure.idm`; for a closed-loop robot
    the model of its equivalent tree.
    """
    return torque_model(robot, "idm", "GAM", f"Inverse dynamic model of {robot.name}")


def tree_ccg(robot: Robot) -> Model:
    """H of the tree: :func:`tree_idm` with q̈ = 0 (guide eq. 3.104)."""
    zero = {j: ZERO for j in robot.moving_joints}
    return torque_model(robot, "ccg", "H",
                        f"Centrifugal, Coriolis and gravity torques of {robot.name}", qdd=zero)
