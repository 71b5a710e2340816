"""Wheel kinematics of a wheeled mobile robot: the wheels, their constraints, q̇ = G q̇a.

Paper §IV-E.  A tree of links stands on a mobile base, link 0, which moves in the horizontal
plane ``x0 y0``.  Its planar velocity ``ν = (VX, VY, WZ)`` — O0 along x0 and y0, ω0 about z0,
taken from the robot's ``V0`` and ``W0`` — is counted with the joint velocities.  The ground
is the plane z = 0 of the world frame; ``Z`` places frame 0 above it, its third row being
``(0, 0, 1, h)`` (:func:`ground_height`).

**The wheels.**  :func:`wheels` finds them in the tree (the classes of Campion and Chung,
paper ref. [12]):

- *fixed*: a revolute joint φ of link 0, axis horizontal, carrying no link;
- *steered*: a vertical revolute joint β of link 0 carrying only a wheel φ whose centre lies
  on the steering axis;
- *castor* (off-centred): the same, the wheel centre off the steering axis.

**The constraints.**  A wheel of radius ρ (by default the height of its centre above the
ground) touches the ground at ``C = Oj − ρ z0``.  The material point of the wheel at C does
not move::

    u = vOj + ωj × (−ρ z0) = 0

Projected on the wheel axis zj (no sliding) and on ``t = zj × z0`` (rolling without slipping)
this gives two rows per wheel of ``W q̇ = 0``, the paper's eq. (42)
(:func:`wheel_constraints`).

**The solution.**  Given ``q̇a``, the velocities of the actuated joints (μ = 1: the motorised
wheels, the steering joints, the joints of an arm), the other velocities come in three
customised steps (normal equations where rows repeat, as for two wheels on one axle):

1. ν from the rows in which no other dependent velocity appears (the sliding rows of fixed
   and steered wheels, the rolling rows of motorised wheels): ``MᵀM ν = −Mᵀ Ma q̇a``, solved
   by LDLᵀ (:func:`~symoro.core.linear.solve_symmetric`);
2. the steering rate of each passive castor, from its sliding row;
3. the spin of each passive wheel, from its rolling row.

Together, ``q̇ = G q̇a`` (eq. 42, :func:`mobile_jacobian`).  The time derivative of ``u = 0``
gives the accelerations with the same G plus velocity terms, ``u̇ = aOj + ω̇j × r`` at zero
accelerations (``ṙ = ω0 × r = 0`` on a planar base); the base accelerations are those of O0
in frame 0 (``VP0``, ``WP0``), as in every model.  :func:`posture_kinematics` turns ν into
``ξ̇ = (ẋ, ẏ, θ̇)``, the rate of the posture of frame 0 in the world.

:class:`MobileKinematics` holds the constraint rows and this solution in an equation system;
the projected dynamics of :mod:`symoro.dynamics.mobile` (paper eq. 43) are built on it.

Examples
--------
>>> import symoro as sm
>>> robot = sm.robots.load("mobile")
>>> [(w.joint, w.kind, w.steering) for w in wheels(robot)]
[(2, 'fixed', None), (3, 'fixed', None), (4, 'castor', 1)]
>>> wheel_constraints(robot).result.shape      # two rows per wheel; ν then 4 joints
(6, 7)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping, Sequence

import numpy as np
import sympy

from symoro.core.equations import EquationSystem, as_basic, new_system
from symoro.core.frames import FrameGeometry, axis_rotation, cross
from symoro.core.linear import solve_symmetric
from symoro.core.model import Model
from symoro.core.reference import ReferencePoint
from symoro.kinematics.tree import base_coordinates, check_base, tree_children
from symoro.robot import Robot, indexed_name

__all__ = ["Wheel", "wheels", "ground_height", "MobileKinematics", "mobile_system",
           "wheel_constraints", "mobile_jacobian", "posture_kinematics"]

ZERO = sympy.Integer(0)
E3 = sympy.Matrix([0, 0, 1])


@dataclass(frozen=True)
class Wheel:
    """A wheel: its spin joint, its kind, its steering joint and its radius."""

    joint: int
    kind: str                 # "fixed", "steered" or "castor"
    steering: int | None
    radius: sympy.Expr


def _check_mobile(robot: Robot, what: str) -> None:
    check_base(robot, what, "mobile")
    base_coordinates(robot)


def ground_height(robot: Robot) -> sympy.Expr:
    """The height of O0 above the ground (world z = 0): ``Z[3, 4]``, z0 being vertical.

    Examples
    --------
    >>> import symoro as sm
    >>> ground_height(sm.robots.load("mobile"))      # the axles are at the base's height
    RW
    """
    Z = robot.base_transform
    if list(Z[2, :3]) != [0, 0, 1]:
        raise ValueError(f"{robot.name}: on a wheeled mobile base z0 is vertical: row 3 of Z "
                         f"must be (0, 0, 1, h), got {list(Z[2, :])}")
    return Z[2, 3]


def _vertical(frame_rotation: sympy.Matrix) -> int:
    """+1 or −1 if ``R e3 = ±e3`` exactly, else 0."""
    z = list(frame_rotation[:, 2])
    if z[0] == 0 and z[1] == 0 and z[2] in (1, -1):
        return int(z[2])
    return 0


def wheels(robot: Robot, joints: Sequence[int] | None = None,
           radius: Mapping[int, object] | object | None = None) -> tuple[Wheel, ...]:
    """The wheels of a mobile robot, by spin joint, in frame order.

    Parameters
    ----------
    robot : Robot
    joints : sequence of int, optional
        The spin joints of the wheels (default: every revolute joint with no link on it whose
        axis is horizontal, on link 0 or on a vertical steering joint of link 0).
    radius : expression or mapping, optional
        The radius of every wheel, or by spin joint (default: the height of the wheel's
        centre above the ground, :func:`ground_height` plus its height in frame 0).

    >>> import symoro as sm
    >>> [w.radius for w in wheels(sm.robots.load("mobile"))]
    [RW, RW, RW]

    Examples
    --------
    >>> import symoro as sm
    >>> len(sm.wheels(sm.robots.load("mobile")))
    3
    """
    h = ground_height(robot)
    found = []
    candidates = joints if joints is not None else [
        j for j in robot.moving_joints if robot.frame(j).sigma == 0
        and not tree_children(robot, j)]
    for j in candidates:
        wheel = _classify(robot, j, h, radius, explicit=joints is not None)
        if wheel is not None:
            found.append(wheel)
    if not found:
        raise ValueError(f"{robot.name}: no wheel found (a wheel is a revolute joint with a "
                         f"horizontal axis, on link 0 or on a vertical steering joint)")
    return tuple(found)


def _classify(robot: Robot, j: int, h: sympy.Expr, radius: object, explicit: bool,
              ) -> Wheel | None:
    frame = robot.frame(j)

    def refuse(why: str) -> None:
        if explicit:
            raise ValueError(f"{robot.name}: joint {j} is not a wheel: {why}")

    if frame.sigma != 0 or tree_children(robot, j):
        refuse("a wheel is a revolute joint carrying no other link")
        return None
    axis = axis_rotation(frame)[:, 2]
    if axis[2] != 0:
        refuse("its axis is not horizontal")
        return None
    es = EquationSystem()
    P = FrameGeometry(es, robot, j).P
    steering, kind = None, "fixed"
    height = P[2]
    if frame.ant != 0:
        s = robot.frame(frame.ant)
        sign = _vertical(axis_rotation(s))
        if s.ant != 0 or s.sigma != 0 or not sign or tree_children(robot, s.j) != (j,):
            refuse("it is not on link 0 nor on a vertical steering joint of link 0")
            return None
        steering = s.j
        kind = "castor" if (P[0] != 0 or P[1] != 0) else "steered"
        height = FrameGeometry(es, robot, s.j).P[2] + sign * P[2]
    if isinstance(radius, Mapping):
        rho = radius.get(j)
    else:
        rho = radius
    rho = as_basic(h + height if rho is None else rho)
    if rho == 0:
        raise ValueError(f"{robot.name}: wheel {j} has its centre on the ground (radius 0): "
                         f"Z must place frame 0 above the ground, at the height of the axles")
    return Wheel(j, kind, steering, rho)


# -- the constraint rows -------------------------------------------------------------------

Form = dict  # coordinate -> coefficient vector (a linear form in the velocities)


def _add(*forms: Form) -> Form:
    out: Form = {}
    for form in forms:
        for key, vector in form.items():
            out[key] = out[key] + vector if key in out else vector
    return out


def _apply(form: Form, function) -> Form:  # noqa: ANN001 - a linear map of vectors
    return {key: function(vector) for key, vector in form.items()}


def _dot(a: sympy.Matrix, b: sympy.Matrix) -> sympy.Expr:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


class MobileKinematics:
    """The wheel constraints and their solution ``q̇ = G q̇a`` written into an equation system.

    Coordinates are ``"VX"``, ``"VY"``, ``"WZ"`` (the base, named after the robot's own
    symbols) and the moving joints by number.  After :meth:`solve`, :attr:`G` maps each
    coordinate to its row (columns: :attr:`active`), :attr:`velocity` and
    :attr:`acceleration` to the expressions of every coordinate's velocity and acceleration
    (the actuated ones are their ``QPa``, ``QDPa``; ``qdd_active`` replaces the latter).

    Examples
    --------
    >>> import symoro as sm
    >>> from symoro.core.equations import new_system
    >>> robot = sm.robots.load("mobile")
    >>> kin = MobileKinematics(new_system(robot), robot)
    >>> [(joint, label) for joint, label, _ in kin.constraint_rows()][:2]
    [(2, 'sliding'), (2, 'rolling')]
    >>> kin.solve()
    >>> kin.G["WZ"]                          # WZ = GWZ_2 (QP2 − QP3)
    [GWZ_2, -GWZ_2]
    """

    def __init__(self, es: EquationSystem, robot: Robot,
                 wheel_list: Sequence[Wheel] | None = None) -> None:
        _check_mobile(robot, "a mobile model")
        self.es, self.robot = es, robot
        self.wheels = tuple(wheel_list) if wheel_list is not None else wheels(robot)
        self.base = {"VX": robot.V0[0], "VY": robot.V0[1], "WZ": robot.W0[2]}
        self.base_acceleration = {"VX": robot.VP0[0], "VY": robot.VP0[1], "WZ": robot.WP0[2]}
        self.coordinates: list[object] = [*self.base, *robot.moving_joints]
        self.active = tuple(robot.active_joints)
        self.dependent = [c for c in self.coordinates if c not in self.active]
        self.geometry: dict[int, FrameGeometry] = {}
        self.G: dict[object, list[sympy.Expr]] = {}
        self.velocity: dict[object, sympy.Expr] = {}
        self.acceleration: dict[object, sympy.Expr] = {}
        self.rows: list[tuple[int, str, Form]] = []

    def geo(self, j: int) -> FrameGeometry:
        if j not in self.geometry:
            self.geometry[j] = FrameGeometry(self.es, self.robot, j)
        return self.geometry[j]

    # -- velocities of the wheel centres, as linear forms --------------------------------
    def _carrier(self, wheel: Wheel) -> tuple[Form, Form, sympy.Matrix]:
        """``(v, ω, z0)`` of the link carrying the wheel, in its frame."""
        v: Form = {"VX": sympy.Matrix([1, 0, 0]), "VY": sympy.Matrix([0, 1, 0])}
        w: Form = {"WZ": E3}
        if wheel.steering is None:
            return v, w, E3
        geo = self.geo(wheel.steering)
        v = _apply(_add(v, _apply(w, lambda x: cross(x, geo.P))), geo.to_child)
        w = _add(_apply(w, geo.to_child), {wheel.steering: E3})
        return v, w, geo.to_child(E3)

    def _wheel_rows(self, wheel: Wheel) -> list[tuple[str, Form]]:
        v, w, z0 = self._carrier(wheel)
        geo = self.geo(wheel.joint)
        z = axis_rotation(self.robot.frame(wheel.joint))[:, 2]
        t = cross(z, z0)
        r = -wheel.radius * z0
        centre = _add(v, _apply(w, lambda x: cross(x, geo.P)))
        wheel_w = _add(w, {wheel.joint: z})
        u = _add(centre, _apply(wheel_w, lambda x: cross(x, r)))
        rows = []
        for label, direction in (("sliding", z), ("rolling", t)):
            row = {key: _dot(direction, vector) for key, vector in u.items()}
            rows.append((label, {k: c for k, c in row.items() if c != 0}))
        return rows

    def _wheel_bias(self, wheel: Wheel) -> list[sympy.Expr]:
        """``u̇`` along the two rows at zero accelerations (the velocity terms).

        In the frame a of the link carrying the wheel: ``aOj`` gets ``ω̇a × P + ωa × (ωa ×
        P)`` (guide eq. 4.4 with q̈ = 0), the wheel ``ω̇j = ω̇a + ωa × q̇j zj`` (eq. 4.3), and
        ``u̇ = aOj + ω̇j × r``.
        """
        vel = self.velocity
        W = sympy.Matrix([0, 0, vel["WZ"]])
        if wheel.steering is None:
            z0, a, w, wp = E3, sympy.zeros(3, 1), W, sympy.zeros(3, 1)
        else:
            s = self.geo(wheel.steering)
            z0 = s.to_child(E3)
            wi = s.to_child(W)
            a = s.to_child(cross(W, cross(W, s.P)))
            w = wi + vel[wheel.steering] * E3
            wp = cross(wi, vel[wheel.steering] * E3)
        geo = self.geo(wheel.joint)
        z = axis_rotation(self.robot.frame(wheel.joint))[:, 2]
        centre = a + cross(wp, geo.P) + cross(w, cross(w, geo.P))
        wp_wheel = wp + cross(w, vel[wheel.joint] * z)
        bias = centre + cross(wp_wheel, -wheel.radius * z0)
        return [_dot(z, bias), _dot(cross(z, z0), bias)]

    # -- the solution -------------------------------------------------------------------
    def constraint_rows(self) -> list[tuple[int, str, Form]]:
        """``(wheel joint, "sliding" | "rolling", {coordinate: coefficient})`` (eq. 42)."""
        if not self.rows:
            for wheel in self.wheels:
                for label, row in self._wheel_rows(wheel):
                    self.rows.append((wheel.joint, label, row))
        return self.rows

    def _stages(self) -> tuple[list[int], dict[object, int]]:
        """Rows of step 1 (base only) and the row that gives each other dependent velocity."""
        rows = self.constraint_rows()
        base = [n for n, (_, _, row) in enumerate(rows)
                if not any(k in row for k in self.dependent if k not in self.base)]
        solves: dict[object, int] = {}
        for wheel in self.wheels:
            solves.update(self._solved_by(wheel, rows))
        missing = [c for c in self.dependent if c not in self.base and c not in solves]
        if missing:
            raise ValueError(f"{self.robot.name}: joint(s) {', '.join(map(str, missing))} "
                             f"are passive (mu = 0) but no wheel constraint gives their "
                             f"velocity: make them active")
        return base, solves

    def _solved_by(self, wheel: Wheel, rows: Sequence[tuple[int, str, Form]],
                   ) -> dict[object, int]:
        """The dependent velocities the rows of ``wheel`` give (steps 2 and 3): a passive
        castor's steering rate by its sliding row, a passive wheel's spin by its rolling row."""
        solves: dict[object, int] = {}
        for n, (joint, label, _) in enumerate(rows):
            if joint != wheel.joint:
                continue
            if label == "sliding" and wheel.kind == "castor" \
                    and wheel.steering in self.dependent:
                solves[wheel.steering] = n
            if label == "rolling" and wheel.joint in self.dependent:
                solves[wheel.joint] = n
        return solves

    def solve(self, qdd_active: Mapping[int, sympy.Expr] | None = None) -> None:
        """G, then the velocities and accelerations of every coordinate."""
        base_rows, solves = self._stages()
        self._check(base_rows)
        step = _Steps(self, base_rows, solves)
        for a in self.active:
            rhs = [-self.rows[n][2].get(a, ZERO) for n in base_rows]
            column = step.solve(rhs, {b: sympy.Integer(int(b == a)) for b in self.active},
                                {}, str(a))
            for c in self.coordinates:
                self.G.setdefault(c, []).append(column.get(c, ZERO))
        # velocities: q̇ = G q̇a, named after the robot's own symbols
        qp = {a: self.robot.joint(a).QP for a in self.active}
        self.velocity = self._combine(qp, {}, "velocity")
        # accelerations: q̈ = G q̈a + (velocity terms of u̇ = 0)
        qdd = {a: self.robot.joint(a).QDP for a in self.active}
        qdd.update(qdd_active or {})
        bias = self._bias()
        drift = step.solve([-bias[n] for n in base_rows], {a: ZERO for a in self.active},
                           dict(enumerate(bias)), "D")
        self.acceleration = self._combine(qdd, drift, "acceleration")

    def _combine(self, actuated: Mapping[int, sympy.Expr], constant: Mapping[object, sympy.Expr],
                 kind: str) -> dict[object, sympy.Expr]:
        """``G x + constant`` by coordinate, the dependent ones named."""
        out: dict[object, sympy.Expr] = {}
        for c in self.coordinates:
            if c in self.active:
                out[c] = actuated[int(c)]  # type: ignore[call-overload]
                continue
            value = constant.get(c, ZERO) + sum(
                (g * actuated[a] for g, a in zip(self.G[c], self.active, strict=True)), ZERO)
            out[c] = self.es.assign(self._name(c, kind), value)
        return out

    def _bias(self) -> list[sympy.Expr]:
        """The velocity terms of each row of ``u̇ = 0``, named ``UBSj``, ``UBRj``."""
        rows = self.constraint_rows()
        bias = [ZERO] * len(rows)
        for wheel in self.wheels:
            values = self._wheel_bias(wheel)
            for n, (joint, label, _) in enumerate(rows):
                if joint == wheel.joint:
                    bias[n] = self.es.assign(self.es.name(f"UB{label[0].upper()}", joint),
                                             values[0 if label == "sliding" else 1])
        return bias

    def _name(self, c: object, kind: str) -> str:
        robot = self.robot
        if isinstance(c, str):
            symbol = (self.base if kind == "velocity" else self.base_acceleration)[c]
            return symbol.name if isinstance(symbol, sympy.Symbol) else f"{c}{kind[0]}"
        assert isinstance(c, int)
        joint = robot.joint(c)
        symbol = joint.QP if kind == "velocity" else joint.QDP
        return symbol.name if isinstance(symbol, sympy.Symbol) else \
            indexed_name("QP" if kind == "velocity" else "QDP", c, wide=robot.wide)

    def names(self) -> list[str]:
        """Names the solution defines (the dependent velocities and accelerations)."""
        return [self._name(c, kind) for c in self.dependent
                for kind in ("velocity", "acceleration")]

    def _check(self, base_rows: list[int]) -> None:
        """At a reference configuration: the actuated joints determine the motion, and every
        actuated velocity is possible (no over-actuation)."""
        rows = self.constraint_rows()
        values = _reference(self.es, [c for _, _, r in rows for c in r.values()])
        W = np.array([[values(row.get(c, ZERO)) for c in self.coordinates]
                      for _, _, row in rows])
        dependent = [self.coordinates.index(c) for c in self.dependent]
        Wd = W[:, dependent]
        rank = np.linalg.matrix_rank(Wd, tol=1e-9)
        if rank < len(dependent):
            raise ValueError(f"{self.robot.name}: the actuated joints "
                             f"{', '.join(map(str, self.active))} do not determine the motion "
                             f"(the wheel constraints leave {len(dependent) - rank} degree(s) "
                             f"of freedom free)")
        if np.linalg.matrix_rank(W, tol=1e-9) > rank:
            raise ValueError(f"{self.robot.name}: the actuated joints "
                             f"{', '.join(map(str, self.active))} over-determine the motion: "
                             f"some actuated velocities violate the wheel constraints")
        M = W[np.ix_(base_rows, [0, 1, 2])]
        if np.linalg.matrix_rank(M, tol=1e-9) < 3:
            raise ValueError(f"{self.robot.name}: the sliding constraints and the motorised "
                             f"wheels do not determine the velocity of the base")


class _Steps:
    """The three steps of the solution for one right-hand side (see the module's text)."""

    def __init__(self, kin: MobileKinematics, base_rows: list[int],
                 solves: dict[object, int]) -> None:
        es = kin.es
        self.kin, self.base_rows, self.solves = kin, base_rows, solves
        self.names = list(kin.base)
        rows = kin.constraint_rows()
        self.M = sympy.Matrix([[rows[n][2].get(k, ZERO) for k in self.names]
                               for n in base_rows])
        N = self.M.T * self.M
        self.N = sympy.Matrix(3, 3, lambda r, c: es.assign(es.name("NM", r + 1, c + 1),
                                                            N[r, c]))

    def solve(self, rhs: Sequence[sympy.Expr], known: dict[object, sympy.Expr],
              constant: dict[int, sympy.Expr], tag: str) -> dict[object, sympy.Expr]:
        """Steps 1–3: the base by ``MᵀM ν = Mᵀ rhs``, then each passive steering and spin."""
        es, kin = self.kin.es, self.kin
        b = self.M.T * sympy.Matrix(rhs)
        b = [es.assign(es.name(f"BM{tag}", c + 1), b[c]) for c in range(3)]
        base = solve_symmetric(es, self.N, b, [f"G{n}_{tag}" for n in self.names], tag="M",
                               output=False)
        solution: dict[object, sympy.Expr] = dict(known)
        solution.update(zip(self.names, base, strict=True))
        rows = kin.constraint_rows()
        for c in kin.dependent:
            if c in kin.base:
                continue
            row = rows[self.solves[c]][2]
            value = constant.get(self.solves[c], ZERO) + sum(
                (coef * solution[k] for k, coef in row.items() if k != c), ZERO)
            solution[c] = es.assign(f"G{c}_{tag}", -value / row[c])
        return solution


def _reference(es: EquationSystem, expressions: Sequence[sympy.Expr]):
    """A numeric evaluator of expressions of ``es`` at a reproducible configuration: every
    free symbol in [0.3, 1.2] (in the order of the names), the equations of ``es`` in order."""
    point = ReferencePoint(11, 0.3, 1.2)
    defined = {symbol for symbol, _ in es.equations}
    free: set[sympy.Symbol] = set()
    for e in expressions:
        free |= as_basic(e).free_symbols
    for _, rhs in es.equations:
        free |= rhs.free_symbols
    values: dict[sympy.Basic, sympy.Basic] = {
        symbol: sympy.Float(value) for symbol, value in point.values(free - defined).items()}
    for symbol, rhs in es.equations:
        values[symbol] = sympy.Float(float(rhs.xreplace(values)))

    def value(expr: sympy.Expr) -> float:
        return float(as_basic(expr).xreplace(values))

    return value


def mobile_system(robot: Robot, outputs: Sequence[str],
                  ) -> tuple[EquationSystem, MobileKinematics]:
    """A new equation system for a mobile model, and the wheel kinematics written into it.

    The system is made with ``outputs`` and the names of the dependent velocities and
    accelerations (:meth:`MobileKinematics.names`) as the names it defines, so that these keep
    the robot's own state names (``VX``, ``QP4``…) instead of being renamed like a symbol of
    the robot.  The kinematics are not solved yet (call :meth:`MobileKinematics.solve`).

    Examples
    --------
    >>> import symoro as sm
    >>> es, kin = mobile_system(sm.robots.load("mobile"), ["GAM2", "GAM3"])
    >>> kin.active, kin.names()[:4]
    ((2, 3), ['VX', 'VPX', 'VY', 'VPY'])
    """
    probe = MobileKinematics(new_system(robot), robot)
    es = new_system(robot, outputs=(*outputs, *probe.names()))
    return es, MobileKinematics(es, robot, probe.wheels)


def wheel_constraints(robot: Robot) -> Model:
    """W of ``W q̇ = 0`` (paper eq. 42): rows (sliding, rolling) by wheel, columns ν and q̇.

    Returns
    -------
    Model
        ``result`` is W (2 rows per wheel; columns ``VX, VY, WZ`` then the moving joints);
        the non-zero entries are outputs ``WM{row}_{column}``.

    Examples
    --------
    >>> import symoro as sm
    >>> W = sm.wheel_constraints(sm.robots.load("mobile")).result
    >>> W.shape, list(W[0, :3])                  # wheel 2 does not slide: VY = 0
    ((6, 7), [0, 1, 0])
    """
    _check_mobile(robot, "wheel_constraints")
    es = new_system(robot)
    kin = MobileKinematics(es, robot)
    rows = kin.constraint_rows()
    W = sympy.zeros(len(rows), len(kin.coordinates))
    for r, (_, _, row) in enumerate(rows):
        for c, key in enumerate(kin.coordinates):
            value = row.get(key, ZERO)
            W[r, c] = es.output(es.name("WM", r + 1) + f"_{key}", value) \
                if value.free_symbols else value
    return es.model("wheels", W, robot=robot,
                    title=f"Wheel constraints of {robot.name}").pruned()


def mobile_jacobian(robot: Robot) -> Model:
    """``G = ∂q̇/∂q̇a`` of ``q̇ = G q̇a`` (paper eq. 42), and the dependent velocities and
    accelerations.

    Returns
    -------
    Model
        ``result`` is G (rows ``VX, VY, WZ`` then the moving joints, columns the actuated
        joints); outputs ``G{row}_{column}`` for the entries that are not constants, and
        the velocities and accelerations of the dependent coordinates under the robot's own
        names (``VX``, ``QP1``, ``VPX``, ``QDP1``…) as functions of ``QPa``, ``QDPa``.

    Examples
    --------
    >>> import symoro as sm
    >>> model = sm.mobile_jacobian(sm.robots.load("mobile"))
    >>> model.result.shape
    (7, 2)
    >>> values = {s.name: 1.0 for s in model.inputs} | {"QP2": 2.0, "QP3": 2.0, "th1": 3.14159}
    >>> round(model.evaluate(values)["WZ"], 12)          # equal wheel speeds: no turning
    0.0
    """
    es, kin = mobile_system(robot, ())
    kin.solve()
    G = sympy.zeros(len(kin.coordinates), len(kin.active))
    for r, c in enumerate(kin.coordinates):
        for k, a in enumerate(kin.active):
            value = kin.G[c][k]
            G[r, k] = _declare(es, f"G{c}_{a}", value) if value.free_symbols else value
    for c in kin.dependent:
        for kind, table in (("velocity", kin.velocity), ("acceleration", kin.acceleration)):
            _declare(es, kin._name(c, kind), table[c])
    return es.model("mobile", G, robot=robot,
                    title=f"Wheel kinematics of {robot.name}").pruned()


def _declare(es: EquationSystem, name: str, value: sympy.Expr) -> sympy.Expr:
    """``value`` as the output ``name``: the symbol itself when it already has that name."""
    defined = {symbol for symbol, _ in es.equations}
    if isinstance(value, sympy.Symbol) and value.name == name and value in defined:
        if value not in es.outputs:
            es.outputs.append(value)
        return value
    return es.output(name, value)


def posture_kinematics(robot: Robot, heading: str = "TH0") -> Model:
    """``ξ̇ = (ẋ, ẏ, θ̇)``: the posture of frame 0 in the world from the actuated velocities.

    ``ẋ = cos θ VX − sin θ VY``, ``ẏ = sin θ VX + cos θ VY``, ``θ̇ = WZ``, with θ the
    heading of x0 in the world (the input ``heading``) and ν = G q̇a.

    Examples
    --------
    >>> import symoro as sm
    >>> [s.name for s in sm.posture_kinematics(sm.robots.load("mobile")).outputs]
    ['XP0', 'YP0', 'THP0']
    """
    if heading in robot.symbol_names():
        raise ValueError(f"{robot.name}: the heading's name {heading!r} is a symbol of the "
                         f"robot: choose another (heading=...)")
    names = ("XP0", "YP0", "THP0")
    es, kin = mobile_system(robot, names)
    kin.solve()
    theta = sympy.Symbol(heading, real=True)
    c, s = es.cos(theta), es.sin(theta)
    vx, vy, wz = (kin.velocity[k] for k in ("VX", "VY", "WZ"))
    out = [es.output("XP0", c * vx - s * vy), es.output("YP0", s * vx + c * vy),
           es.output("THP0", wz)]
    return es.model("mobile", sympy.Matrix(out), robot=robot,
                    title=f"Posture kinematics of {robot.name}").pruned()

