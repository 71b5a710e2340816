"""The energy functions of the links, on which the base parameters are found (guide §3.5.2).

The total energy of the robot is linear in the inertial parameters (guide eq. 3.68).  The
coefficient of each parameter of link j is (guide eqs. 3.72–3.74), with ``jωj = (ω1, ω2, ω3)``,
``jVj = (V1, V2, V3)`` the velocity of Oj, ``jg = jR0 g`` and ``0Pj`` the position of Oj::

    hXX = ω1²/2   hXY = ω1 ω2   hXZ = ω1 ω3   hYY = ω2²/2   hYZ = ω2 ω3   hZZ = ω3²/2
    hMX = ω3 V2 − ω2 V3 − g1     hMY = ω1 V3 − ω3 V1 − g2     hMZ = ω2 V1 − ω1 V2 − g3
    hM  = jVjᵀ jVj / 2 − gᵀ 0Pj  hIA = q̇j²/2

The velocities come from the one forward recursion (:mod:`symoro.kinematics.recursion`);
``jg`` from the same recursion with the joints still and ``g`` as the base's "angular
velocity" (a vector carried from frame to frame by the rotations only); the height
``gᵀ 0Pj = gᵀ 0Pi + ig · iPj`` link after link.  The energy identification model
(:func:`symoro.identification.energy_model`) names these coefficients.

Examples
--------
>>> import symoro as sm
>>> from symoro.core.equations import new_system
>>> from symoro.parameters.standard import standard_parameters
>>> robot = sm.Robot.serial(1)
>>> es = new_system(robot)
>>> h = energy_coefficients(es, robot, standard_parameters(robot, friction=False))
>>> {p.name: value for p, value in h.items() if value != 0}
{'ZZ1': QP1**2/2, 'MZ1': -G3, 'IA1': QP1**2/2}
"""

from __future__ import annotations

from typing import Iterable, Mapping, Sequence

import sympy

from symoro.core.equations import EquationSystem
from symoro.kinematics.recursion import LinkRecursion, LinkState, Names
from symoro.parameters.standard import Parameter
from symoro.robot import Robot

__all__ = ["EnergyTerms", "energy_coefficients"]

_HALF = sympy.Rational(1, 2)
_ZERO = sympy.Integer(0)


class EnergyTerms:
    """The velocities, gravity and heights of the links, and the coefficients built on them.

    Parameters
    ----------
    es : EquationSystem
    robot : Robot
    links : sequence of int, optional
        The links (antecedents first; default 1..NL).
    qp : mapping, optional
        Joint velocities by joint (default ``QPj``; e.g. the passive joints' velocities of
        a closed loop in terms of the active ones).
    """

    def __init__(self, es: EquationSystem, robot: Robot, links: Sequence[int] | None = None,
                 qp: Mapping[int, sympy.Expr] | None = None) -> None:
        self.es, self.robot = es, robot
        self.links = tuple(links) if links is not None else tuple(range(1, robot.nl + 1))
        self.qp = dict(qp or {})
        moving = LinkRecursion(es, robot, links=self.links, qp=self.qp, velocity=True,
                               accelerations=False)
        self.state = moving.run()
        g = sympy.Matrix(robot.G)
        still = {j: _ZERO for j in robot.moving_joints}
        carried = LinkRecursion(es, robot, links=self.links, qp=still,
                                start=LinkState(w=g, wi=g), velocity=False,
                                accelerations=False, names=Names(w="GR", wi="GR"))
        self.gravity = carried.run()
        self.geometry = moving.geometry
        self.height: dict[int, sympy.Expr] = {0: _ZERO}
        for j in self.links:
            i = robot.frame(j).ant
            P = self.geometry[j].P
            value = self.height[i] + sum((self.gravity[i].w[c] * P[c] for c in range(3)),
                                         _ZERO)
            self.height[j] = es.assign(es.name("PG", j), value)

    def joint_velocity(self, j: int) -> sympy.Expr:
        return self.qp.get(j, self.robot.joint(j).QP)

    def coefficients(self, j: int) -> dict[str, sympy.Expr]:
        """``{field: h}`` of link j (guide eqs. 3.73, 3.74), not yet named."""
        w, v = self.state[j].w, self.state[j].v
        g = self.gravity[j].w
        assert v is not None  # the recursion was asked for the velocities
        out = {
            "XX": _HALF * w[0] ** 2, "XY": w[0] * w[1], "XZ": w[0] * w[2],
            "YY": _HALF * w[1] ** 2, "YZ": w[1] * w[2], "ZZ": _HALF * w[2] ** 2,
            "MX": w[2] * v[1] - w[1] * v[2] - g[0],
            "MY": w[0] * v[2] - w[2] * v[0] - g[1],
            "MZ": w[1] * v[0] - w[0] * v[1] - g[2],
            "M": _HALF * (v[0] ** 2 + v[1] ** 2 + v[2] ** 2) - self.height[j],
        }
        if self.robot.frame(j).sigma != 2:
            out["IA"] = _HALF * self.joint_velocity(j) ** 2
        return out


def energy_coefficients(es: EquationSystem, robot: Robot,
                        parameters: Iterable[Parameter],
                        qp: Mapping[int, sympy.Expr] | None = None,
                        ) -> dict[Parameter, sympy.Expr]:
    """The coefficient ``h`` of each parameter (by its slot), not named."""
    parameters = list(parameters)
    links = sorted({p.link for p in parameters})
    needed: set[int] = set()
    for j in links:
        needed |= set(robot.chain(j))
    terms = EnergyTerms(es, robot, [j for j in range(1, robot.nl + 1) if j in needed], qp)
    by_link = {j: terms.coefficients(j) for j in links}
    return {p: by_link[p.link].get(p.field, _ZERO) for p in parameters}
