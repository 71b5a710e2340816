"""The energy identification model: ``H = E + U = h(q, q̇) K`` (guide §3.6.3.2, §5.8.2).

The energy is linear in the inertial parameters (guide eq. 3.68); the coefficient of each
parameter (guide eqs. 3.72–3.74) is written by
``symoro.parameters.energy.energy_coefficients``, whose docstring lists them.  Each
coefficient is an output ``H{param}`` (SYMORO+'s ``HKi``), in customised form.

Between two instants (guide eq. 3.109, 3.112)::

    ∫ Γᵀ q̇ dt = H(t2) − H(t1) = (h(t2) − h(t1)) K

(friction aside), and its derivative is the power model ``Γᵀ q̇ = ḣ K`` (eq. 3.113).

Examples
--------
>>> import symoro as sm
>>> model = energy_model(sm.Robot.serial(1), base=False)
>>> for symbol, rhs in model.equations:
...     print(symbol, "=", rhs)
HZZ1 = QP1**2/2
HMZ1 = -G3
HIA1 = QP1**2/2
>>> model.result
Matrix([[0, 0, 0, 0, 0, HZZ1, 0, 0, HMZ1, 0, HIA1]])

(``HMZ1`` is constant: MZ1 changes the potential energy by a constant, so it has no effect
on the dynamic model, guide eq. 3.69.)
"""

from __future__ import annotations

import sympy

from symoro.core.equations import EquationSystem, new_system
from symoro.core.model import Model
from symoro.deprecation import keyword_only, moved
from symoro.identification.regressor import RegressorModel, identification_parameters
from symoro.kinematics.constraints import kinematic_constraints
from symoro.parameters import energy as parameters_energy
from symoro.parameters.standard import check_identifiable_robot, parameter_robot
from symoro.robot import Robot

__all__ = ["energy_model"]

# moved to the parameters layer: still here for one release
__getattr__ = moved("symoro.identification.energy",
                    {parameters_energy: ["EnergyTerms", "energy_coefficients"]})

_HALF = sympy.Rational(1, 2)
_ZERO = sympy.Integer(0)


def _loop_velocities(robot: Robot, es: EquationSystem) -> tuple[Model | None,
                                                                  dict[int, sympy.Expr]]:
    """For a closed-loop robot, ``q̇p = W q̇a`` of its passive joints (guide eq. 4.42)."""
    if not robot.n_loops:
        return None, {}
    ckel = kinematic_constraints(robot)
    es.reserve(s.name for s, _ in ckel.equations)
    active = robot.active_joints
    qp = {}
    for r, p in enumerate(robot.passive_joints):
        qp[p] = sum((ckel.result[r, c] * robot.joint(a).QP for c, a in enumerate(active)),
                    _ZERO)
    return ckel, qp


@keyword_only("base")
def energy_model(robot: Robot, *, base: bool = True, rotor: bool = True) -> RegressorModel:
    """The energy identification model ``H = h(q, q̇) χ`` (guide §3.6.3.2, §5.8.2).

    Parameters
    ----------
    robot : Robot
        A fixed-base robot; for a closed-loop robot the velocities of the passive joints are
        those of the kinematic constraints (guide eq. 4.42): the inputs are a closed
        configuration and the active joint velocities.
    base : bool
        Columns of the base inertial parameters (default), else of every standard
        inertial parameter not zero in the table.
    rotor : bool
        Include the rotor inertias ``IA`` (friction dissipates energy: no column).

    Returns
    -------
    RegressorModel
        ``result`` is the row ``h`` (one column per parameter), its non-zero entries the
        outputs ``H{parameter}``: ``h χ`` is the kinetic plus potential energy.

    Examples
    --------
    >>> import symoro as sm
    >>> model = sm.energy_model(sm.robots.load("planar2r"))
    >>> model.result.shape, model.outputs[:3]       # one row h, a column per base parameter
    ((1, 7), (HZZR1, HMXR1, HMY1))
    >>> [p.name for p in model.parameters]
    ['ZZR1', 'MXR1', 'MY1', 'ZZ2', 'MX2', 'MY2', 'IA2']
    """
    check_identifiable_robot(robot, "energy_model")
    _, parameters = identification_parameters(robot, base, friction=False, rotor=rotor)
    symbolic = parameter_robot(robot, parameters)
    names = [f"H{p.name}" for p in parameters]
    es = new_system(symbolic, outputs=names)
    ckel, qp = _loop_velocities(symbolic, es)
    h = parameters_energy.energy_coefficients(es, symbolic, parameters, qp)
    row = [es.output(f"H{p.name}", h[p]) if h[p] != 0 else _ZERO for p in parameters]
    kind = "base" if base else "standard"
    equations = (tuple(ckel.equations) if ckel is not None else ()) + tuple(es.equations)
    model = RegressorModel(name="energy", title=f"Energy identification model of "
                           f"{robot.name} ({kind} parameters)", robot=robot,
                           equations=equations, outputs=tuple(es.outputs),
                           result=sympy.ImmutableMatrix([row]), parameters=tuple(parameters),
                           kind="energy", rows=tuple(robot.active_joints if robot.n_loops
                                                     else robot.moving_joints))
    return model.pruned()  # type: ignore[return-value]

