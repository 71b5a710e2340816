"""Dynamic models of fixed-base robots (guide chapters 3–4; seed §IV-A/B).

- :func:`idm` — inverse dynamic model, customised Newton–Euler [dyn/idm];
- :func:`inertia_matrix` — A(q) by composite links [inm]; :func:`ccg` — H(q, q̇) [ccg];
- :func:`ddm` — direct dynamic model, recursive, without inverting A [ddm];
- closed loops, projected on the active joints: :func:`closed_loop_idm`,
  :func:`closed_loop_inertia_matrix`, :func:`closed_loop_ccg`, :func:`closed_loop_ddm`.
"""

from symoro.dynamics.closed_loop import (closed_loop_ccg, closed_loop_ddm, closed_loop_idm,
                                         closed_loop_inertia_matrix)
from symoro.dynamics.direct import ddm
from symoro.dynamics.inertia import inertia_matrix
from symoro.dynamics.newton_euler import ccg, idm

__all__ = ["idm", "ccg", "inertia_matrix", "ddm", "closed_loop_idm", "closed_loop_ccg",
           "closed_loop_inertia_matrix", "closed_loop_ddm"]
