"""Dynamic models (guide chapters 3–4; paper §IV).

One door per model, for every structure (:mod:`.structure` states the rule):

- :func:`idm` — inverse dynamic model, customised Newton–Euler [dyn/idm];
- :func:`inertia_matrix` — A(q) by composite links [inm]; :func:`ccg` — H(q, q̇) [ccg];
- :func:`ddm` — direct dynamic model, recursive, without inverting A [ddm];
- :func:`lagrange` — A, the Christoffel form of C and Q from the energies [lag];
- :func:`rigid_robot` (flexible joints made rigid).

The wheel kinematics of a mobile robot (paper §IV-E), on which its dynamic models are
projected — :func:`wheels`, :func:`wheel_constraints`, :func:`mobile_jacobian`,
:func:`posture_kinematics` — are those of :mod:`symoro.kinematics.wheels`, still
importable from here.

The models of one structure (``closed_loop_idm``, ``floating_idm``, ``base_wrench``,
``mobile_ccg``…) were public doors before this release: they still work, with a
:class:`DeprecationWarning` naming the door and the option that gives the same model.

>>> import symoro as sm
>>> from symoro.dynamics import idm
>>> [s.name for s in idm(sm.robots.load("rx90")).outputs][:2]
['GAM1', 'GAM2']
"""

from functools import partial
from typing import Any, Callable

from symoro.deprecation import deprecated, module_getattr
from symoro.dynamics import closed_loop, flexible, floating, mobile
from symoro.dynamics.flexible import rigid_robot
from symoro.dynamics.lagrange import lagrange
from symoro.dynamics.structure import ccg, ddm, idm, inertia_matrix
from symoro.kinematics.wheels import mobile_jacobian, posture_kinematics, wheel_constraints, wheels

__all__ = ["idm", "ccg", "inertia_matrix", "ddm", "lagrange", "rigid_robot", "wheels",
           "wheel_constraints", "mobile_jacobian", "posture_kinematics"]

#: The former doors of one structure: (the builder, the door that gives the same model).
DEPRECATED: dict[str, tuple[Callable[..., Any], str]] = {
    "closed_loop_idm": (closed_loop.closed_loop_idm, "idm(robot)"),
    "closed_loop_ccg": (closed_loop.closed_loop_ccg, "ccg(robot)"),
    "closed_loop_inertia_matrix": (closed_loop.closed_loop_inertia_matrix,
                                   "inertia_matrix(robot)"),
    "closed_loop_ddm": (closed_loop.closed_loop_ddm, "ddm(robot)"),
    "flexible_idm": (flexible.flexible_idm, "idm(robot, reference=..., world=...)"),
    "flexible_ddm": (flexible.flexible_ddm, "ddm(robot, reference=..., world=...)"),
    "floating_idm": (floating.floating_idm, "idm(robot, world=...)"),
    "floating_ddm": (floating.floating_ddm, "ddm(robot, world=...)"),
    "base_wrench": (floating.base_wrench, "idm(robot, tree=True)"),
    "floating_inertia_matrix": (floating.floating_inertia_matrix,
                                "inertia_matrix(robot, tree=True)"),
    "floating_ccg": (floating.floating_ccg, "ccg(robot, tree=True)"),
    "mobile_idm": (mobile.mobile_idm, "idm(robot)"),
    "mobile_ddm": (mobile.mobile_ddm, "ddm(robot)"),
    "mobile_inertia_matrix": (mobile.mobile_inertia_matrix, "inertia_matrix(robot)"),
    "mobile_ccg": (mobile.mobile_ccg, "ccg(robot)"),
}

_ALIASES = {name: deprecated(builder, f"symoro.{name}", f"symoro.{new}")
            for name, (builder, new) in DEPRECATED.items()}

__getattr__ = module_getattr("symoro.dynamics", {
    name: (partial(_ALIASES.__getitem__, name), None) for name in DEPRECATED})
