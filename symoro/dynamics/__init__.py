"""Dynamic models (guide chapters 3–4; paper §IV).

- :func:`idm` — inverse dynamic model, customised Newton–Euler [dyn/idm];
- :func:`inertia_matrix` — A(q) by composite links [inm]; :func:`ccg` — H(q, q̇) [ccg];
- :func:`ddm` — direct dynamic model, recursive, without inverting A [ddm];
- :func:`lagrange` — A, the Christoffel form of C and Q from the energies [lag];
- closed loops, projected on the active joints: :func:`closed_loop_idm`,
  :func:`closed_loop_inertia_matrix`, :func:`closed_loop_ccg`, :func:`closed_loop_ddm`;
- flexible joints (paper §IV-C): :func:`flexible_idm`, :func:`flexible_ddm`;
- floating base (paper §IV-D): :func:`floating_idm`, :func:`floating_ddm`,
  :func:`base_wrench`, :func:`floating_inertia_matrix`, :func:`floating_ccg`;
- wheeled mobile robots (paper §IV-E): :func:`wheels`, :func:`wheel_constraints`,
  :func:`mobile_jacobian`, :func:`posture_kinematics`, :func:`mobile_idm`,
  :func:`mobile_ddm`, :func:`mobile_inertia_matrix`, :func:`mobile_ccg`.

``idm``, ``ddm``, ``inertia_matrix`` and ``ccg`` give the model that fits the robot: for a
floating base, a mobile base or flexible joints, the model of the matching module.
"""

from symoro.dynamics.closed_loop import (
                                         closed_loop_ccg,
                                         closed_loop_ddm,
                                         closed_loop_idm,
                                         closed_loop_inertia_matrix,
)
from symoro.dynamics.direct import ddm
from symoro.dynamics.flexible import flexible_ddm, flexible_idm, rigid_robot
from symoro.dynamics.floating import (
                                         base_wrench,
                                         floating_ccg,
                                         floating_ddm,
                                         floating_idm,
                                         floating_inertia_matrix,
)
from symoro.dynamics.inertia import inertia_matrix
from symoro.dynamics.lagrange import lagrange
from symoro.dynamics.mobile import (
                                         mobile_ccg,
                                         mobile_ddm,
                                         mobile_idm,
                                         mobile_inertia_matrix,
                                         mobile_jacobian,
                                         posture_kinematics,
                                         wheel_constraints,
                                         wheels,
)
from symoro.dynamics.newton_euler import ccg, idm

__all__ = ["idm", "ccg", "inertia_matrix", "ddm", "closed_loop_idm", "closed_loop_ccg",
           "closed_loop_inertia_matrix", "closed_loop_ddm", "flexible_idm", "flexible_ddm",
           "rigid_robot", "floating_idm", "floating_ddm", "base_wrench",
           "floating_inertia_matrix", "floating_ccg", "wheels", "wheel_constraints",
           "mobile_jacobian", "posture_kinematics", "mobile_idm", "mobile_ddm",
           "mobile_inertia_matrix", "mobile_ccg", "lagrange"]
