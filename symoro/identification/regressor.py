"""The dynamic identification model [dim]: the regressor ``Γ = W(q, q̇, q̈) χ`` (guide §3.6.3.1).

The inverse dynamic model is linear in the dynamic parameters (guide eq. 3.59), so its
columns are its derivatives with respect to them: ``Wj,i = ∂Γj/∂Ki`` — SYMORO+'s ``DGjKi``
(guide §5.8.3).  They are obtained from the one customised Newton–Euler model
(:func:`symoro.idm`, which for a closed-loop robot is the model projected on the active
joints, guide eq. 4.40): the derivatives are propagated through its equations
(:mod:`symoro.identification.derivatives`).  The velocities and accelerations do not depend
on any parameter, so they are computed once for all columns (guide §3.6.3.1: "the forward
recursive calculation … is common to all of the columns"); each parameter only runs through
the backward recursion of the links it belongs to and their ancestors, and the zeros of the
customised model (a parameter's link does not act on a joint of another branch) delete whole
columns.

In base parameters (``base=True``) the columns are those of the base inertial parameters
(:func:`symoro.base_parameters`), the only identifiable ones (guide eq. 3.107).

Examples
--------
>>> import sympy
>>> import symoro as sm
>>> robot = sm.Robot.serial(1, G=[0, sympy.Symbol("G2", real=True), 0])   # a pendulum
>>> W = sm.dim(robot, base=False, friction=False)
>>> [p.name for p in W.parameters]
['XX1', 'XY1', 'XZ1', 'YY1', 'YZ1', 'ZZ1', 'MX1', 'MY1', 'MZ1', 'M1', 'IA1']
>>> W.result
Matrix([[0, 0, 0, 0, 0, DG1ZZ1, DG1MX1, DG1MY1, 0, 0, DG1IA1]])
>>> base = sm.dim(robot, friction=False)          # the base parameters
>>> [p.name for p in base.parameters], base.result
(['ZZR1', 'MX1', 'MY1'], Matrix([[DG1ZZR1, DG1MX1, DG1MY1]]))
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping, Sequence

import sympy

from symoro.core.equations import new_system
from symoro.core.model import Model
from symoro.deprecation import keyword_only
from symoro.dynamics.structure import idm
from symoro.identification.derivatives import propagate
from symoro.parameters.base import base_parameters
from symoro.parameters.standard import (
    Parameter,
    check_identifiable_robot,
    numeric_values,
    parameter_robot,
    standard_parameters,
)
from symoro.robot import Robot, indexed_name

__all__ = ["RegressorModel", "dim", "regressor", "identification_parameters",
           "regressor_values"]


@dataclass(frozen=True)
class RegressorModel(Model):
    """A model whose result is a regressor: each column belongs to one parameter.

    Attributes
    ----------
    parameters : tuple of Parameter
        The columns' parameters, in order: ``result @ [p.value …]`` is what the model
        identifies (the torques for :func:`dim`, the energy for the energy model…).
    kind : str
        ``"dim"``, ``"energy"`` or ``"filtered"``: how :func:`symoro.identify` forms its
        observations.
    rows : tuple of int
        The joint of each row (the active joints of a closed-loop robot); for the energy
        model, whose result is one row, the joints whose power ``Γᵀ q̇`` it balances.
    """

    parameters: tuple[Parameter, ...] = field(default=(), compare=False)
    kind: str = "dim"
    rows: tuple[int, ...] = ()

    @property
    def parameter_names(self) -> tuple[str, ...]:
        return tuple(p.name for p in self.parameters)


def identification_parameters(robot: Robot, base: bool, *, friction: bool = True,
                              rotor: bool = True) -> tuple[Robot, list[Parameter]]:
    """The robot whose table holds the columns' symbols, and the columns' parameters.

    Standard parameters: every non-zero entry of the table (:func:`standard_parameters`).
    Base parameters: those of :func:`symoro.base_parameters`, in the table of the robot of
    base parameters (grouped slots hold ``XXR2``…).
    """
    if base:
        parameters = list(base_parameters(robot, friction=friction, rotor=rotor).parameters)
    else:
        parameters = standard_parameters(robot, friction=friction, rotor=rotor)
    return parameter_robot(robot, parameters), parameters


def _column_name(robot: Robot, prefix: str, j: int, p: Parameter) -> str:
    return indexed_name(prefix, j, wide=robot.wide) + p.name


def regressor(model: Model, parameters: Sequence[Parameter], *, name: str, title: str,
              prefix: str, kind: str, rows: Sequence[int] | None = None,
              robot: Robot | None = None) -> RegressorModel:
    """The coefficients of a model linear in ``parameters``: ``result = W``, ``out = W χ``.

    ``model``'s outputs (one per row) must be linear in the parameters' symbols; output j's
    coefficient of parameter i is named ``{prefix}{row}{parameter}`` (``DG2XXR3``).  The
    model's equations that do not depend on a parameter are kept as they are; the others
    are replaced by their derivatives (:func:`~symoro.identification.derivatives.
    propagate`), then what no coefficient needs is pruned.
    """
    robot = robot if robot is not None else model.robot
    rows = tuple(rows) if rows is not None else tuple(range(1, len(model.outputs) + 1))
    names = [_column_name(robot, prefix, r, p) for r in rows for p in parameters]
    es = new_system(robot, outputs=names)
    es.reserve(s.name for s, _ in model.equations)
    es.reserve(s.name for s in model.inputs)
    seeds = {p.symbol: {p.symbol: 1} for p in parameters}
    derivatives = propagate(model.equations, seeds, es)
    W = sympy.zeros(len(rows), len(parameters))
    for r, (row, output) in enumerate(zip(rows, model.outputs, strict=False)):
        column = derivatives.get(output, {})
        for c, p in enumerate(parameters):
            value = column.get(p.symbol, sympy.Integer(0))
            if value != 0:
                W[r, c] = es.output(_column_name(robot, prefix, row, p), value)
    equations = tuple(model.equations) + tuple(es.equations)
    result = RegressorModel(name=name, title=title, robot=robot, equations=equations,
                            outputs=tuple(es.outputs), result=sympy.ImmutableMatrix(W),
                            parameters=tuple(parameters), kind=kind, rows=rows)
    return result.pruned()  # type: ignore[return-value]


@keyword_only("base")
def dim(robot: Robot, *, base: bool = True, friction: bool = True,
        rotor: bool = True) -> RegressorModel:
    """The dynamic identification model ``Γ = W(q, q̇, q̈) χ`` [dim] (guide §3.6.3.1, §5.8.3).

    Parameters
    ----------
    robot : Robot
        A fixed-base robot: simple, tree or closed loop (then the rows are the active joints
        and the model is the Newton–Euler model projected on them, guide eq. 4.40).
    base : bool
        Columns of the base inertial parameters (default), else of every standard
        parameter that is not zero in the table.
    friction, rotor : bool
        Include the columns of ``FS``, ``FV`` and of ``IA``.

    Returns
    -------
    RegressorModel
        ``result`` is W (rows: the moving joints, or the active ones of a closed loop;
        columns: ``parameters``), its non-zero entries the outputs ``DG{j}{parameter}``.
        The external wrench is not a parameter: ``W χ`` is the inverse dynamic model
        without it.  Dead equations are removed.

    Examples
    --------
    >>> import symoro as sm
    >>> W = sm.dim(sm.robots.load("rx90"))
    >>> W.result.shape
    (6, 52)
    """
    check_identifiable_robot(robot, "dim")
    symbolic, parameters = identification_parameters(robot, base, friction=friction,
                                                     rotor=rotor)
    torques = idm(symbolic)
    rows = (robot.active_joints if robot.n_loops else robot.moving_joints)
    kind = "base" if base else "standard"
    return regressor(torques, parameters, name="dim",
                     title=f"Dynamic identification model of {robot.name} ({kind} "
                           f"parameters)", prefix="DG", kind="dim", rows=rows, robot=robot)


def regressor_values(model: RegressorModel,
                     values: Mapping[str, float] | None = None) -> list[float]:
    """χ: the values of the model's parameters, the table's symbols replaced by ``values``.

    >>> import symoro as sm
    >>> W = sm.dim(sm.Robot.serial(1).subs({"ZZ1": 2.0, "IA1": 0.5}), friction=False)
    >>> regressor_values(W)
    [2.5]
    """
    return numeric_values(model.parameters, values)
