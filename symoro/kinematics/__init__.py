"""Kinematic models (guide §2.4–2.7): Jacobians, link velocities and accelerations, J̇q̇,
and the kinematic constraint equations of closed loops.

Every model is a function ``robot -> Model``.  The frames are named as in the guide, the
same way in every function: ``n`` is the frame whose motion is wanted, ``i`` the frame the
result is expressed in, ``j`` the intermediate frame of a Jacobian (``jacobian(robot, n, i,
j)`` is iJn,j, guide eq. 2.23); in :func:`symoro.transform` ``(i, j)`` is iTj, the pose of
frame j expressed in frame i.  So ``i`` is always the frame of the result.


- :func:`jacobian` — iJn,j [jac]; :func:`jacobian_determinant` [det] in factored form,
  :func:`singularities` (its factors), :func:`inverse_jacobian` (the menu's
  "Inverse of a Jacobian") and :func:`jacobian_matrix` (the matrix for
  reading, in Cj, Sj);
- :func:`velocities` [vel], :func:`accelerations` [acc], :func:`jdot_qdot` [jpqp];
- :func:`kinematic_constraints` [ckel]: q̇p = W q̇a for the passive and cut joints of the
  loops (``robot.passive_joints`` are the rows of W), with :func:`g_matrix` /
  :func:`g_numeric` (G = ∂q̇/∂q̇a, the matrix of the closed-loop dynamic model);
- wheeled mobile robots (paper §IV-E, :mod:`symoro.kinematics.wheels`): :func:`wheels`,
  the constraints ``W q̇ = 0`` of the wheels on the ground (:func:`wheel_constraints`),
  their solution ``q̇ = G q̇a`` (:func:`mobile_jacobian`) and the rate of the posture of
  the base (:func:`posture_kinematics`).
"""

from symoro.kinematics.constraints import g_matrix, g_numeric, kinematic_constraints
from symoro.kinematics.determinant import (
                                           inverse_jacobian,
                                           jacobian_determinant,
                                           jacobian_matrix,
                                           singularities,
)
from symoro.kinematics.jacobian import jacobian
from symoro.kinematics.velocities import accelerations, jdot_qdot, velocities
from symoro.kinematics.wheels import (
                                      mobile_jacobian,
                                      posture_kinematics,
                                      wheel_constraints,
                                      wheels,
)

__all__ = ["jacobian", "jacobian_determinant", "singularities", "inverse_jacobian",
           "jacobian_matrix",
           "velocities", "accelerations", "jdot_qdot",
           "kinematic_constraints", "g_matrix", "g_numeric",
           "wheels", "wheel_constraints", "mobile_jacobian", "posture_kinematics"]
