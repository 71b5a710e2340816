"""symoro — symbolic modelling of robots in the modified DH notation, on SymPy.

Describe a robot (``load_par``, ``robots.load``, :class:`Robot`), then call a model function:
each takes a robot and returns a :class:`Model` of customised equations that prints as text,
LaTeX, Python, C or Matlab and evaluates numerically.

>>> import symoro as sm
>>> robot = sm.robots.load("rx90")
>>> model = sm.fast_dgm(robot)
>>> model.result.shape
(4, 4)
"""

# codegen, runtime, numeric and models provide services to the layers below them (the Model's
# printers and compilers, the IGM's solutions, the registry's dynamic models: symoro.services);
# notebook is light: its widgets load on first use
import importlib.metadata
from typing import Any

from symoro import codegen, dynamics, models, notebook, numeric, robots, runtime  # noqa: F401
from symoro.core.budget import Budget, BudgetError
from symoro.core.model import Model
from symoro.core.ops import OpCount, count_ops
from symoro.dynamics import (
    ccg,
    ddm,
    idm,
    inertia_matrix,
    lagrange,
    rigid_robot,
)
from symoro.geometry.igm import IGMError, IGMModel, igm
from symoro.geometry.loops import loop_constraints, loop_solution, solve_loops
from symoro.geometry.transforms import dgm, fast_dgm, transform
from symoro.identification import (
                             BaseParameters,
                             IdentificationWarning,
                             base_parameters,
                             dim,
                             energy_model,
                             excitation,
                             filtered_model,
                             identify,
                             numeric_base_parameters,
)
from symoro.io.expr import ExpressionError, parse_expression
from symoro.io.mjcf import load_mjcf, read_mjcf
from symoro.io.par import ParError, load_par, save_par
from symoro.io.urdf import UrdfError
from symoro.io.urdf_mdh import UrdfMapping, load_urdf, read_urdf, save_urdf
from symoro.kinematics import (
                             accelerations,
                             inverse_jacobian,
                             jacobian,
                             jacobian_determinant,
                             jdot_qdot,
                             kinematic_constraints,
                             mobile_jacobian,
                             posture_kinematics,
                             singularities,
                             velocities,
                             wheel_constraints,
                             wheels,
)
from symoro.robot import Frame, Joint, Link, Robot, RobotError, RobotWarning, Structure

__all__ = [
    "Robot", "Frame", "Link", "Joint", "Structure", "RobotError", "RobotWarning",
    "load_par", "save_par", "ParError", "parse_expression", "ExpressionError", "robots",
    "load_urdf", "read_urdf", "save_urdf", "UrdfMapping", "UrdfError", "load_mjcf", "read_mjcf",
    "notebook",
    "Model", "OpCount", "count_ops", "Budget", "BudgetError",
    "transform", "dgm", "fast_dgm",
    "jacobian", "jacobian_determinant", "singularities", "inverse_jacobian",
    "velocities", "accelerations", "jdot_qdot", "kinematic_constraints",
    "loop_constraints", "loop_solution", "solve_loops", "igm", "IGMModel", "IGMError",
    "idm", "inertia_matrix", "ccg", "ddm", "lagrange", "rigid_robot",
    "wheels", "wheel_constraints", "mobile_jacobian", "posture_kinematics",
    "base_parameters", "BaseParameters", "numeric_base_parameters", "dim", "energy_model",
    "filtered_model", "identify", "IdentificationWarning", "excitation",
]

# The version is written once, in pyproject.toml; the installed metadata carries it.
try:
    __version__ = importlib.metadata.version("symoro")
except importlib.metadata.PackageNotFoundError:  # a source tree on sys.path, not installed
    __version__ = "0+unknown"


def __getattr__(name: str) -> Any:
    # the former doors of one structure (closed_loop_idm, floating_idm…): deprecated
    if name in dynamics.DEPRECATED:
        return getattr(dynamics, name)
    raise AttributeError(f"module 'symoro' has no attribute {name!r}")
