"""The one forward recursion of link velocities and accelerations (guide §2.4.7, §2.5.1, §4.2.1).

For j in a list of links (antecedents first), with i = a(j), ``jRi = (a(j)Rj)ᵀ`` applied as
elementary rotations (:class:`~symoro.core.frames.FrameGeometry`) and ``iPj`` the origin of
frame j in frame i (guide eqs. 2.28, 2.32, 4.1–4.4; paper eqs. (5)–(7))::

    jωi = jRi iωi                                        WIj
    jωj = jωi + σ̄j q̇j zj                                 Wj
    jVj = jRi (iVi + iωi × iPj) + σj q̇j zj               Vj
    jω̇j = jRi iω̇i + σ̄j (q̈j zj + jωi × q̇j zj)            WPj
    iUi = ^iω̇i + ^iωi ^iωi                               DVi, Ui (guide eqs. 3.45, 3.58)
    jV̇j = jRi (iV̇i + iUi iPj) + σj (q̈j zj + 2 jωi × q̇j zj)   VSPj, VPj

Every kinematic and dynamic model runs it: the link velocities [vel], accelerations [acc] and
J̇q̇ [jpqp], the acceleration terms of the loop constraints [ckel], the forward pass of the
Newton–Euler IDM (with gravity folded into ``0V̇0 = VP0 − G``, guide eq. 3.39) and the first
pass of the DDM.  What differs between them is a parameter:

- ``start`` — the state of the root link: the fixed base at rest, the robot's base motion
  ``W0, V0, WP0, VP0``, a floating base's unknown acceleration, or a loop's root;
- ``qp``, ``qdp`` — joint velocities and accelerations by joint (``QPj``, ``QDPj`` unless
  given: zeros for J̇q̇ and H, the constraint solutions of a loop's passive joints, the unknown
  accelerations of flexible joints…);
- ``velocity`` / ``accelerations`` — which quantities are wanted;
- ``names`` — the names of the intermediate variables and which of them are outputs;
- ``u33`` — a hook giving a value already known for ``U33j`` (the Newton–Euler model's saving).

When two consecutive revolute joints are parallel (``γk = αk = 0``), the two rotations about z
compose with the sum of the angles, ``Rot(z,θj) Rot(z,θk) = Rot(z,θj+θk)`` (guide eq. 1.3; the
``C23``, ``S23`` of §2.2.3): ``kωk`` and ``kω̇k`` are taken from link ``a(j)`` directly when
that is cheaper (:meth:`LinkRecursion.summed_rotation`).

Examples
--------
>>> import sympy
>>> from symoro.core.equations import new_system
>>> from symoro.robot import Robot
>>> robot = Robot.serial(2, d=[0, 1])
>>> es = new_system(robot)
>>> state = LinkRecursion(es, robot, velocity=True, accelerations=False).run()
>>> state[2].v.T, state[2].w.T
(Matrix([[V12, V22, 0]]), Matrix([[0, 0, W32]]))
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Mapping, Sequence

import sympy

from symoro.core.equations import EquationSystem
from symoro.core.frames import FrameGeometry, cross, rotate
from symoro.core.ops import count_ops
from symoro.robot import Robot

__all__ = ["LinkState", "Names", "LinkRecursion", "velocity_products", "base_state"]

ZERO = sympy.Integer(0)


@dataclass
class LinkState:
    """What the forward recursion knows about link j, in frame j.

    ``v`` and the accelerations are None when they were not asked for; ``U`` and ``DV``
    are formed when first needed.
    """

    w: sympy.Matrix                      # jωj
    wi: sympy.Matrix                     # jωi (ω of the antecedent, in frame j)
    v: sympy.Matrix | None = None        # jVj, velocity of Oj
    wp: sympy.Matrix | None = None       # jω̇j
    vp: sympy.Matrix | None = None       # jV̇j, acceleration of Oj
    U: sympy.Matrix | None = None        # jUj = ω̇̂ + ω̂ω̂
    DV: dict[tuple[int, int], sympy.Expr] = field(default_factory=dict)


@dataclass(frozen=True)
class Names:
    """Names of the recursion's variables; ``outputs`` are kinds declared model outputs.

    ``outputs`` holds kinds among ``"w", "v", "wp", "vp"``; ``frames`` restricts them to
    some links (None: every link).
    """

    w: str = "W"
    wi: str = "WI"
    v: str = "V"
    wp: str = "WP"
    vp: str = "VP"
    vsp: str = "VSP"
    u: str = "U"
    dv: str = "DV"
    dqp: str = "DQP"
    qps: str = "QPS"
    outputs: frozenset[str] = frozenset()
    frames: frozenset[int] | None = None

    @classmethod
    def suffixed(cls, suffix: str, **changes: object) -> "Names":
        """Every name with a suffix (``WR``, ``VPR``… for the loops' relative motion)."""
        base = cls()
        names = {k: getattr(base, k) + suffix for k in
                 ("w", "wi", "v", "wp", "vp", "vsp", "u", "dv", "dqp", "qps")}
        names.update(changes)  # type: ignore[arg-type]
        return cls(**names)  # type: ignore[arg-type]


def base_state(robot: Robot, *, gravity: bool = False, velocity: bool = True) -> LinkState:
    """The motion of link 0: ``W0, V0, WP0, VP0`` (with ``VP0 − G`` when ``gravity``)."""
    w = sympy.Matrix(robot.W0)
    vp = sympy.Matrix(robot.VP0)
    if gravity:
        vp = vp - sympy.Matrix(robot.G)
    return LinkState(w=w, wi=w, v=sympy.Matrix(robot.V0) if velocity else None,
                     wp=sympy.Matrix(robot.WP0), vp=vp)


def velocity_products(es: EquationSystem, j: int, w: sympy.Matrix, wp: sympy.Matrix,
                      u33: sympy.Expr | None = None, names: Names = Names(),
                      ) -> tuple[dict[tuple[int, int], sympy.Expr], sympy.Matrix]:
    """The ω products ``DVabj`` and ``jUj = ω̇̂ + ω̂ω̂`` (guide eqs. 3.45, 3.58).

    ``DVaa = −ωa²`` and ``DVab = ωa ωb``; the entries of U are sums of them and of ω̇.
    ``u33``, when given, is a value already known for ``U33j = DV11j + DV22j``.
    """
    DV = {}
    for a in range(3):
        for b in range(a, 3):
            value = -w[a] * w[a] if a == b else w[a] * w[b]
            DV[(a, b)] = es.assign(es.name(names.dv, 10 * (a + 1) + b + 1, j), value)

    def dv(a: int, b: int) -> sympy.Expr:
        return DV[(min(a, b), max(a, b))]

    U = sympy.Matrix([
        [dv(2, 2) + dv(1, 1), dv(0, 1) - wp[2], dv(0, 2) + wp[1]],
        [dv(0, 1) + wp[2], dv(0, 0) + dv(2, 2), dv(1, 2) - wp[0]],
        [dv(0, 2) - wp[1], dv(1, 2) + wp[0], dv(0, 0) + dv(1, 1) if u33 is None else u33],
    ])
    U = sympy.Matrix(3, 3, [es.assign(es.name(names.u, 10 * (r + 1) + c + 1, j), U[r, c])
                            for r in range(3) for c in range(3)])
    return DV, U


class LinkRecursion:
    """The forward recursion of ω, V, ω̇ and V̇ over a list of links, in customised form.

    Parameters
    ----------
    es : EquationSystem
    robot : Robot
    links : sequence of int, optional
        The links, antecedents first (default: the links 1..NL of the tree).
    root : int
        The link whose state is ``start`` (default 0, the base).
    start : LinkState, optional
        The state of the root (default: :func:`base_state` of the robot for root 0, else at
        rest).
    qp, qdp : mapping, optional
        Joint velocities / accelerations by joint number (default ``QPj`` / ``QDPj``).
    velocity, accelerations : bool
        Compute the linear velocities V; compute ω̇ and V̇.
    names : Names
    angle_sums : bool
        Use the angle-sum shortcut for parallel revolute joints.
    u33 : callable, optional
        ``u33(j)`` gives a value already known for ``U33j``, or None.
    """

    def __init__(self, es: EquationSystem, robot: Robot, *,
                 links: Sequence[int] | None = None, root: int = 0,
                 start: LinkState | None = None,
                 qp: Mapping[int, sympy.Expr] | None = None,
                 qdp: Mapping[int, sympy.Expr] | None = None,
                 velocity: bool = False, accelerations: bool = True,
                 names: Names = Names(), angle_sums: bool = True,
                 u33: Callable[[int], sympy.Expr | None] | None = None) -> None:
        self.es, self.robot = es, robot
        self.links = tuple(links) if links is not None else tuple(range(1, robot.nl + 1))
        self.root = root
        if start is None:
            rest = sympy.zeros(3, 1)
            start = (base_state(robot, velocity=velocity) if root == 0 else
                     LinkState(w=rest, wi=rest, v=rest, wp=rest, vp=rest))
        self.start = start
        self._qp = dict(qp or {})
        self._qdp = dict(qdp or {})
        self.velocity, self.accelerations = velocity, accelerations
        self.names = names
        self.angle_sums = angle_sums
        self._u33 = u33
        self.geometry: dict[int, FrameGeometry] = {}
        self.state: dict[int, LinkState] = {}
        #: k -> (C(j+k), S(j+k)) for the links given by the angle-sum shortcut
        self.summed: dict[int, tuple[sympy.Expr, sympy.Expr]] = {}

    # -- joint quantities -----------------------------------------------------------------
    def qp(self, j: int) -> sympy.Expr:
        if self.robot.frame(j).sigma == 2:
            return ZERO
        return self._qp.get(j, self.robot.joint(j).QP)

    def qdp(self, j: int) -> sympy.Expr:
        if self.robot.frame(j).sigma == 2:
            return ZERO
        return self._qdp.get(j, self.robot.joint(j).QDP)

    # -- naming ---------------------------------------------------------------------------
    def _vector(self, kind: str, j: int, vector: sympy.Matrix) -> sympy.Matrix:
        names, es = self.names, self.es
        base = getattr(names, kind)
        if kind in names.outputs and (names.frames is None or j in names.frames):
            return sympy.Matrix([es.output(es.name(base, c, j), x)
                                 for c, x in enumerate(vector, start=1)])
        return es.assign_vector(base, j, vector)

    def U(self, j: int) -> sympy.Matrix:
        """``jUj`` of a link already visited, formed (and named) when first asked for."""
        state = self.state[j]
        if state.U is None:
            u33 = self._u33(j) if self._u33 is not None else None
            state.DV, state.U = velocity_products(self.es, j, state.w, state.wp, u33=u33,
                                                  names=self.names)
        return state.U

    # -- the recursion --------------------------------------------------------------------
    def run(self) -> dict[int, LinkState]:
        """Visit every link; returns the states by link (the root included)."""
        self.state[self.root] = self.start
        for j in self.links:
            self.step(j)
        return self.state

    def step(self, j: int) -> LinkState:
        """Eqs. 2.28/2.32 for link j, its antecedent done."""
        es, robot, names = self.es, self.robot, self.names
        frame = robot.frame(j)
        i = frame.ant
        if i not in self.state:
            raise ValueError(f"{robot.name}: frame {j} comes before its antecedent {i}")
        geo = self.geometry[j] = FrameGeometry(es, robot, j)
        parent = self.state[i]
        revolute, prismatic = frame.sigma == 0, frame.sigma == 1
        qd = self.qp(j)
        summed = self.summed_rotation(j) if self.angle_sums else None
        if summed is not None:
            wi, w, wp = self._parallel_velocities(j, *summed)
        else:
            wi = es.assign_vector(names.wi, j, geo.to_child(parent.w, names.wi))
            w = self._vector("w", j, wi + sympy.Matrix([0, 0, qd]) if revolute else wi)
            wp = None
            if self.accelerations:
                wp = geo.to_child(parent.wp, names.wp)
                if revolute:
                    wp = wp + sympy.Matrix([wi[1] * qd, -wi[0] * qd, 0])
        link = LinkState(w=w, wi=wi)
        if self.velocity:
            v = parent.v
            if geo.has_offset and any(parent.w):
                v = v + cross(parent.w, geo.P)
            v = geo.to_child(v, names.v)
            if prismatic:
                v = v + sympy.Matrix([0, 0, qd])
            link.v = self._vector("v", j, v)
        if self.accelerations:
            link.wp = self._vector("wp", j, wp + sympy.Matrix([0, 0, self.qdp(j)])
                                   if revolute else wp)
            link.vp = self._vector("vp", j, self._linear_acceleration(j, geo, parent, wi, qd))
        self.state[j] = link
        return link

    def _linear_acceleration(self, j: int, geo: FrameGeometry, parent: LinkState,
                             wi: sympy.Matrix, qd: sympy.Expr) -> sympy.Matrix:
        es, names = self.es, self.names
        vsp = parent.vp
        assert parent.wp is not None  # accelerations are on whenever this runs
        if geo.has_offset and (any(parent.w) or any(parent.wp)):
            vsp = es.assign_vector(names.vsp, j, parent.vp + self.U(self.robot.frame(j).ant)
                                   * geo.P)
        vp = geo.to_child(vsp, names.vp)
        if self.robot.frame(j).sigma == 1:
            if any(wi):
                qd2 = es.assign(es.name(names.dqp, j), 2 * qd)
                vp = vp + sympy.Matrix([wi[1] * qd2, -wi[0] * qd2, 0])
            vp = vp + sympy.Matrix([0, 0, self.qdp(j)])
        return vp

    # -- parallel revolute joints ---------------------------------------------------------
    def summed_rotation(self, k: int) -> tuple[sympy.Matrix, sympy.Matrix] | None:
        """The data of the angle-sum shortcut for ``kωk``, ``kω̇k``, or None.

        When joints j = a(k) and k are revolute and parallel (``γk = αk = 0``), ``kRj jRi =
        Rot(z,−(θj+θk)) Rot(x,−αj) Rot(z,−γj)`` with i = a(j) (guide eq. 1.3).  Then, with
        ``v = Rot(x,−αj) Rot(z,−γj) iωi``::

            kωi = Rot(z,−(θj+θk)) v + q̇j zk,
            kω̇k = Rot(z,−(θj+θk)) (Rot(x,−αj) Rot(z,−γj) iω̇i) + (q̈j + q̈k) zk
                  + (q̇j + q̇k) kωi × zk          (eqs. 4.1–4.3 applied twice)

        which is cheaper than rotating ``jωj``, ``jω̇j`` by θk when ``v`` and its ω̇
        counterpart have one non-zero component in the plane (a vertical first joint followed
        by two parallel ones: two sums fewer, the ``C(j+k)``, ``S(j+k)`` products included).
        """
        # complexity: the conditions of the shortcut, one guard each, in the order above
        robot = self.robot
        frame = robot.frame(k)
        j = frame.ant
        if j == 0 or j == self.root or frame.sigma != 0 or frame.gamma != 0 \
                or frame.alpha != 0 or robot.frame(j).sigma != 0:
            return None
        geo_k, geo_j = self.geometry[k], self.geometry.get(j)
        if geo_j is None or len(geo_k.rotations) != 1 or not geo_j.rotations \
                or geo_j.rotations[-1][0] != "z":
            return None
        grand = self.state[robot.frame(j).ant]
        v_w = sympy.Matrix(grand.w)
        v_wp = sympy.Matrix(grand.wp) if self.accelerations else sympy.zeros(3, 1)
        for axis, c, s in geo_j.rotations[:-1]:
            v_w, v_wp = rotate(axis, c, -s, v_w), rotate(axis, c, -s, v_wp)
        for v, least in ((v_w, 1), (v_wp, 0)):
            plane = [e for e in v[:2] if e != 0]
            if not least <= len(plane) <= 1 or any(count_ops(e).total for e in plane):
                return None
        return v_w, v_wp

    def _parallel_velocities(self, k: int, v_w: sympy.Matrix, v_wp: sympy.Matrix,
                             ) -> tuple[sympy.Matrix, sympy.Matrix, sympy.Matrix | None]:
        """``kωi``, ``kωk`` (named) and ``kω̇k`` less ``q̈k zk`` by the angle-sum shortcut."""
        es, robot, names = self.es, self.robot, self.names
        j = robot.frame(k).ant
        _, cj, sj = self.geometry[j].rotations[-1]
        _, ck, sk = self.geometry[k].rotations[0]
        c = es.assign(es.name("C", j, k), cj * ck - sj * sk)
        s = es.assign(es.name("S", j, k), sj * ck + cj * sk)
        self.summed[k] = (c, s)
        parent = self.state[j]
        w = rotate("z", c, -s, v_w)
        wi = es.assign_vector(names.wi, k, sympy.Matrix([w[0], w[1], parent.w[2]]))
        w = self._vector("w", k, wi + sympy.Matrix([0, 0, self.qp(k)]))
        if not self.accelerations:
            return wi, w, None
        # q̇j + q̇k: this is W3k itself when jωi has no z component (reused by name)
        qsum = es.assign(es.name(names.qps, k), self.qp(j) + self.qp(k))
        wp = rotate("z", c, -s, v_wp)
        assert parent.wp is not None  # accelerations are on (tested above)
        # along zk = zj: the named ω̇ of j (which holds q̈j)
        wp = sympy.Matrix([wp[0] + qsum * wi[1], wp[1] - qsum * wi[0], parent.wp[2]])
        return wi, w, wp
