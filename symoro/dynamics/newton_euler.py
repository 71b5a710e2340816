"""The inverse dynamic model by the customised Newton–Euler algorithm [dyn/idm].

Guide §3.4.2 (eqs. 3.45–3.55) for serial robots and §4.2.1 (eqs. 4.1–4.10) for trees; the seed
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

from dataclasses import dataclass, field
from typing import Mapping

import sympy

from symoro.core.equations import EquationSystem
from symoro.core.model import Model
from symoro.dynamics.frames import (FrameGeometry, check_fixed_base, cross, link_system,
                                    moving_links, tree_children, tree_links)
from symoro.robot import Robot, indexed_name

__all__ = ["idm", "ccg", "NewtonEuler", "LinkState", "velocity_products"]

ZERO = sympy.Integer(0)


@dataclass
class LinkState:
    """What the forward recursion knows about link j, in frame j."""

    w: sympy.Matrix                 # jωj
    wp: sympy.Matrix                # jω̇j
    vp: sympy.Matrix                # jV̇j (origin Oj)
    wi: sympy.Matrix                # jωi (ω of the antecedent, in frame j)
    U: sympy.Matrix | None = None   # jUj = ω̇̂ + ω̂ω̂
    DV: dict[tuple[int, int], sympy.Expr] = field(default_factory=dict)


def velocity_products(es: EquationSystem, j: int, w: sympy.Matrix, wp: sympy.Matrix,
                      ) -> tuple[dict[tuple[int, int], sympy.Expr], sympy.Matrix]:
    """The ω products ``DVabj`` and ``jUj = ω̇̂ + ω̂ω̂`` (guide eqs. 3.45, 3.58).

    ``DVaa = −ωa²`` and ``DVab = ωa ωb``; the entries of U are sums of them and of ω̇.
    """
    DV = {}
    for a in range(3):
        for b in range(a, 3):
            value = -w[a] * w[a] if a == b else w[a] * w[b]
            DV[(a, b)] = es.assign(es.name("DV", 10 * (a + 1) + b + 1, j), value)
    dv = lambda a, b: DV[(min(a, b), max(a, b))]  # noqa: E731
    U = sympy.Matrix([
        [dv(2, 2) + dv(1, 1), dv(0, 1) - wp[2], dv(0, 2) + wp[1]],
        [dv(0, 1) + wp[2], dv(0, 0) + dv(2, 2), dv(1, 2) - wp[0]],
        [dv(0, 2) - wp[1], dv(1, 2) + wp[0], dv(0, 0) + dv(1, 1)],
    ])
    U = sympy.Matrix(3, 3, [es.assign(es.name("U", 10 * (r + 1) + c + 1, j), U[r, c])
                            for r in range(3) for c in range(3)])
    return DV, U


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
    """

    def __init__(self, es: EquationSystem, robot: Robot, *,
                 qdd: Mapping[int, sympy.Expr] | None = None, gravity: bool = True,
                 friction: bool = True, rotor: bool = True, wrench: bool = True,
                 fold_masses: bool = True) -> None:
        self.es, self.robot = es, robot
        self.qdd = {j: robot.joint(j).QDP for j in moving_links(robot)}
        self.qdd.update(qdd or {})
        self.gravity, self.friction, self.rotor, self.wrench = gravity, friction, rotor, wrench
        self.fold_masses = fold_masses
        self.geometry: dict[int, FrameGeometry] = {}
        self.state: dict[int, LinkState] = {}
        self.F: dict[int, sympy.Matrix] = {}
        self.NO: dict[int, sympy.Matrix] = {}
        self.E: dict[int, sympy.Matrix] = {}
        self.N: dict[int, sympy.Matrix] = {}

    # -- forward ------------------------------------------------------------------------
    def base_state(self) -> LinkState:
        r = self.robot
        w = sympy.Matrix(r.W0)
        wp = sympy.Matrix(r.WP0)
        vp = sympy.Matrix(r.VP0) - (sympy.Matrix(r.G) if self.gravity else sympy.zeros(3, 1))
        return LinkState(w=w, wp=wp, vp=vp, wi=w)

    def _ensure_U(self, j: int) -> sympy.Matrix:
        state = self.state[j]
        if state.U is None:
            state.DV, state.U = velocity_products(self.es, j, state.w, state.wp)
        return state.U

    def forward_kinematics(self) -> None:
        """ω, ω̇ and V̇ of every link (eqs. 4.1–4.4)."""
        es, robot = self.es, self.robot
        self.state[0] = self.base_state()
        for j in tree_links(robot):
            frame = robot.frame(j)
            i = frame.ant
            geo = self.geometry[j] = FrameGeometry(es, robot, j)
            parent = self.state[i]
            wi = es.assign_vector("WI", j, geo.to_child(parent.w, "WI"))
            revolute, prismatic = frame.sigma == 0, frame.sigma == 1
            qd = robot.joint(j).QP if frame.sigma != 2 else ZERO
            qdd = self.qdd.get(j, ZERO) if frame.sigma != 2 else ZERO
            if revolute:
                w = es.assign_vector("W", j, wi + sympy.Matrix([0, 0, qd]))
            else:
                w = wi
            wp = geo.to_child(parent.wp, "WP")
            if revolute:
                wp = wp + sympy.Matrix([wi[1] * qd, -wi[0] * qd, qdd])
            wp = es.assign_vector("WP", j, wp)
            vsp = parent.vp
            if geo.has_offset and (any(parent.w) or any(parent.wp)):
                U = self._ensure_U(i)
                vsp = es.assign_vector("VSP", j, parent.vp + U * geo.P)
            vp = geo.to_child(vsp, "VP")
            if prismatic:
                if any(wi):
                    qd2 = es.assign(es.name("DQP", j), 2 * qd)
                    vp = vp + sympy.Matrix([wi[1] * qd2, -wi[0] * qd2, 0])
                vp = vp + sympy.Matrix([0, 0, qdd])
            vp = es.assign_vector("VP", j, vp)
            self.state[j] = LinkState(w=w, wp=wp, vp=vp, wi=wi)

    def folded(self, j: int) -> bool:
        """Is the mass term of link j carried by its antecedent?

        A revolute joint whose origin coincides with that of its antecedent (``iPj = 0``)
        does not move Oj: ``iRj (Mj jV̇j) = Mj iV̇i``.  The term ``Mj V̇`` is then added, with the
        antecedent's own, as ``(Mi + Mj) iV̇i``: three products and two sums fewer (the wrist of
        a 6R arm).  ``jfj`` is then computed without it (it is needed only by the
        antecedent, never for the moment since ``iPj = 0``).
        """
        frame = self.robot.frame(j)
        return (self.fold_masses and frame.sigma == 0 and frame.ant != 0
                and not self.geometry[j].has_offset)

    def link_wrenches(self) -> None:
        """The total force ``jFj`` and moment ``jNOj`` of every link (eqs. 4.5, 4.6).

        ``Fj`` holds the mass terms of the folded children (see :meth:`folded`): ``MTj`` is
        ``Mj`` plus their masses, and zero for a folded link.
        """
        es, robot = self.es, self.robot
        carried: dict[int, sympy.Expr] = {}
        for j in reversed(tree_links(robot)):
            mass = robot.link(j).M + sum((carried[k] for k in tree_children(robot, j)
                                          if self.folded(k)), ZERO)
            carried[j] = es.assign(es.name("MT", j), mass)
        for j in tree_links(robot):
            link, state = robot.link(j), self.state[j]
            U = self._ensure_U(j)
            mass = ZERO if self.folded(j) else carried[j]
            self.F[j] = es.assign_vector("F", j, mass * state.vp + U * link.first_moment)
            self.NO[j] = es.assign_vector("NO", j, self._inertia_moment(j))

    def _inertia_moment(self, j: int) -> sympy.Matrix:
        """``J ω̇ + ω × (J ω)`` in the guide's form with ``PISj`` and ``DVj`` (§3.5.1.2)."""
        es, link, state = self.es, self.robot.link(j), self.state[j]
        U, wp = state.U, state.wp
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
        """Reaction wrenches ``jfj``, ``jnj`` (eqs. 4.7–4.9); returns Γj, not yet named."""
        es, robot = self.es, self.robot
        fdi: dict[int, sympy.Matrix] = {}   # a(k)Rk kfk, by child k
        ndi: dict[int, sympy.Matrix] = {}   # a(k)Rk knk
        torques: dict[int, sympy.Expr] = {}
        for j in reversed(tree_links(robot)):
            link, state = robot.link(j), self.state[j]
            f = self.F[j]
            n = self.NO[j] + cross(link.first_moment, state.vp)
            if self.wrench:
                f = f + link.external_force
                n = n + link.external_moment
            for k in tree_children(robot, j):
                f = f + fdi[k]
                n = n + ndi[k] + cross(self.geometry[k].P, fdi[k])
            self.E[j] = f = es.assign_vector("E", j, f)
            self.N[j] = n = es.assign_vector("N", j, n)
            frame = robot.frame(j)
            if frame.sigma != 2:
                torques[j] = self.joint_torque(j, f, n)
            if frame.ant != 0:
                geo = self.geometry[j]
                fdi[j] = es.assign_vector("FDI", j, geo.to_parent(f, "FDI"))
                ndi[j] = es.assign_vector("NDI", j, geo.to_parent(n, "NDI"))
        return torques

    def joint_torque(self, j: int, f: sympy.Matrix, n: sympy.Matrix) -> sympy.Expr:
        """Eq. (4.10): projection on the joint axis plus friction and rotor inertia."""
        robot = self.robot
        frame, link, joint = robot.frame(j), robot.link(j), robot.joint(j)
        gam = f[2] if frame.sigma == 1 else n[2]
        if self.friction:
            gam = gam + link.FS * sympy.sign(joint.QP) + link.FV * joint.QP
        if self.rotor:
            gam = gam + link.IA * self.qdd.get(j, ZERO)
        return gam

    def run(self) -> dict[int, sympy.Expr]:
        self.forward_kinematics()
        self.link_wrenches()
        return self.backward()


def _torque_model(robot: Robot, name: str, prefix: str, title: str, **options) -> Model:
    names = tuple(indexed_name(prefix, j, wide=robot.wide) for j in moving_links(robot))
    es = link_system(robot, outputs=names)
    torques = NewtonEuler(es, robot, **options).run()
    outputs = [es.output(es.name(prefix, j), torques[j]) for j in moving_links(robot)]
    return es.model(name, sympy.Matrix(outputs), robot=robot, title=title).pruned()


def idm(robot: Robot) -> Model:
    """The inverse dynamic model Γ = f(q, q̇, q̈) by customised Newton–Euler [dyn].

    Guide §3.4–3.5.1 and §4.2; seed §IV-B eqs. (5)–(11).  Inertial parameters about the link
    frame origins (``XX..ZZ``, ``MX..MZ``, ``M``), rotor inertia ``IA q̈``, friction
    ``FS sign(q̇) + FV q̇``, the wrench ``FX..CZ`` exerted by each link on the environment,
    gravity ``G`` and the base motion ``W0``, ``WP0``, ``VP0``.

    For a closed-loop robot this is the model of the equivalent tree (links 1..NL); see
    :func:`symoro.dynamics.closed_loop.closed_loop_idm` for the torques of the active joints.

    Parameters
    ----------
    robot : Robot
        A fixed-base robot (simple, tree or closed loop).

    Returns
    -------
    Model
        Outputs ``GAMj`` for each moving joint j of the tree (σj ≠ 2), in frame order;
        ``result`` is their column.  Dead equations are removed.

    Examples
    --------
    >>> import symoro as sm
    >>> robot = sm.Robot.serial(2, alpha=[0, 0], d=[0, 1])
    >>> model = sm.idm(robot)
    >>> [s.name for s in model.outputs]
    ['GAM1', 'GAM2']
    >>> value = model.evaluate({s.name: 0.0 for s in model.inputs})
    >>> value == {'GAM1': 0.0, 'GAM2': 0.0}
    True
    """
    check_fixed_base(robot, "idm")
    return _torque_model(robot, "idm", "GAM", f"Inverse dynamic model of {robot.name}")


def ccg(robot: Robot) -> Model:
    """Centrifugal, Coriolis and gravity torques H(q, q̇) [ccg]: the IDM with q̈ = 0.

    Guide §3.6.1 eq. (3.104) and §5.7.4: ``H = B q̇q̇ + C q̇² + Q + Jᵀ Fe``, with friction and
    the external wrench kept, so that ``Γ = A q̈ + H``.

    Returns
    -------
    Model
        Outputs ``Hj`` for each moving joint j (the guide's names), ``result`` their column.

    Examples
    --------
    >>> import symoro as sm
    >>> model = sm.ccg(sm.Robot.serial(1))
    >>> model.outputs
    (H1,)
    >>> 'QDP1' in {s.name for s in model.inputs}
    False
    """
    check_fixed_base(robot, "ccg")
    zero = {j: ZERO for j in moving_links(robot)}
    return _torque_model(robot, "ccg", "H",
                         f"Centrifugal, Coriolis and gravity torques of {robot.name}",
                         qdd=zero)
