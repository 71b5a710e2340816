"""The filtered dynamic identification model (guide §3.6.3.3, Appendix 4.5, §5.8.4).

From Lagrange's equation the model is written without the joint accelerations (eq. A5-4)::

    Γ = [d/dt D1(q, q̇) + D2(q, q̇)] K,    D1 K = ∂E/∂q̇,    D2 K = −∂E/∂q + ∂U/∂q + friction

so that a low-pass filter F applied to both sides, with F' = s F its derivative, gives the
filtered model (eq. A5-6) ``Γf = D1df K + D2f K`` — no q̈, no differentiation of noisy data.

Both come from the one Newton–Euler recursion (:class:`symoro.dynamics.newton_euler.
NewtonEuler`), and their columns are derivatives with respect to the parameters
(:mod:`symoro.identification.regressor`):

- ``∂E/∂q̇ = A(q) q̇`` is the Newton–Euler model with the joint velocities set to zero, the
  accelerations set to q̇ and no gravity (:func:`momentum_robot`): its forward recursion
  gives the twist ``(ωi, Vi)`` of every link and its backward recursion the momentum
  ``(Pi, Li)`` of the subtree of link i about Oi — the "wrench" it carries.  **D1** is the
  regressor of its torques (SYMORO+'s ``DEPjKi``);
- for a tree, the kinetic energy of the subtree of joint i changes with qi only through the
  twist of link i (``∂vj/∂qi = Si × (vj − vi)`` and ``∂Ij/∂qi = Si ×* Ij − Ij Si ×``), so::

      ∂E/∂qi = −(Si × vi)ᵀ (Pi, Li) = [Li × ωi + Pi × Vi]z   (revolute),  [Pi × ωi]z  (prismatic)

  and ``∂U/∂qi`` is the gravity torque (the Newton–Euler model at rest): **D2** is the
  regressor of ``−∂E/∂q + ∂U/∂q + FS sign(q̇) + FV q̇`` (SYMORO+'s ``DLQjKi``);
- for a closed loop (projected on the active joints, guide eq. 4.40), D2 is the regressor
  of H (:func:`symoro.ccg`) less the time derivative of D1 along ``dq/dt = q̇``, ``dq̇/dt =
  0``, propagated through D1's equations (:func:`symoro.identification.derivatives.
  propagate`).

Examples
--------
>>> import symoro as sm
>>> model = filtered_model(sm.Robot.serial(1), base=False, friction=False)
>>> model.result
Matrix([[0, 0, 0, 0, 0, DEP1ZZ1, 0, 0, 0, 0, DEP1IA1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]])
>>> model.equations[-2:]
((DEP1ZZ1, QP1), (DEP1IA1, QP1))
"""

from __future__ import annotations

from typing import Any

import sympy

from symoro.core.equations import new_system
from symoro.core.model import Model
from symoro.deprecation import keyword_only
from symoro.dynamics.newton_euler import NewtonEuler
from symoro.dynamics.structure import ccg, idm
from symoro.identification.derivatives import propagate
from symoro.identification.regressor import (
    RegressorModel,
    identification_parameters,
    regressor,
)
from symoro.kinematics.constraints import kinematic_constraints
from symoro.parameters.standard import Parameter, check_identifiable_robot
from symoro.robot import Robot, indexed_name

__all__ = ["filtered_model", "momentum_robot"]

_ZERO = sympy.Integer(0)


def momentum_robot(robot: Robot) -> Robot:
    """The robot whose inverse dynamic model is the momentum ``∂E/∂q̇ = A q̇``.

    Joint velocities zero, accelerations ``QPj``, no gravity and a still base: the
    Newton–Euler model then gives ``A(q) q̇`` (rotor inertias included).
    """
    zero = (sympy.Integer(0),) * 3
    out = robot.replace(G=zero, W0=zero, WP0=zero, V0=zero, VP0=zero)
    for joint in robot.joints:
        out = out.replace_joint(joint.j, QP=0, QDP=joint.QP)
    return out


def _time_seeds(robot: Robot, model: Model, ckel: Model,
                ) -> dict[sympy.Symbol, dict[Any, sympy.Expr]]:
    """``dq/dt = q̇`` for every joint variable the model uses (loops: their constraints)."""
    seeds: dict[sympy.Symbol, dict[Any, sympy.Expr]] = {}
    inputs = set(model.inputs)
    passive = {}
    if robot.n_loops:
        active = robot.active_joints
        for r, p in enumerate(robot.passive_joints):
            passive[p] = sum((ckel.result[r, c] * robot.joint(a).QP
                              for c, a in enumerate(active)), _ZERO)
    for frame, joint in zip(robot.frames[: robot.nj], robot.joints, strict=False):
        if frame.q is None or frame.q not in inputs:
            continue
        seeds[frame.q] = {"t": passive.get(frame.j, joint.QP)}
    return seeds


@keyword_only("base")
def filtered_model(robot: Robot, *, base: bool = True, friction: bool = True,
                   rotor: bool = True) -> RegressorModel:
    """The filtered identification model: D1 and D2 of ``Γ = (d/dt D1 + D2) χ`` (App. 4.5).

    Parameters
    ----------
    robot : Robot
        A fixed-base robot (serial, tree, closed loop projected on the active joints).
    base : bool
        Columns of the base parameters (default) or of the standard ones.
    friction, rotor : bool
        Include the FS, FV columns (in D2: ``sign(q̇)``, ``q̇``) and the IA ones.

    Returns
    -------
    RegressorModel
        ``result`` is ``[D1 | D2]`` (rows: the joints; twice as many columns as
        ``parameters``), entries ``DEP{j}{p}`` and ``DLQ{j}{p}``; inputs q and q̇ only.

    Examples
    --------
    >>> import symoro as sm
    >>> model = sm.filtered_model(sm.robots.load("planar2r"))
    >>> model.result.shape, len(model.parameters)   # [D1 | D2]: two blocks of 11 columns
    ((2, 22), 11)
    >>> model.outputs[:2], model.inputs             # no accelerations among the inputs
    ((DEP1ZZR1, DEP1ZZ2), (G2, L1, QP1, QP2, th1, th2))
    """
    check_identifiable_robot(robot, "filtered_model")
    symbolic, parameters = identification_parameters(robot, base, friction=friction,
                                                     rotor=rotor)
    kind = "base" if base else "standard"
    title = f"Filtered identification model of {robot.name} ({kind} parameters)"
    if not robot.n_loops:
        return _tree_model(robot, symbolic, parameters, title)
    rows = robot.active_joints
    momentum = idm(momentum_robot(symbolic))
    D1 = regressor(momentum, parameters, name="d1", title="", prefix="DEP", kind="d1",
                   rows=rows, robot=robot)
    H = regressor(ccg(symbolic), parameters, name="d2", title="", prefix="DH", kind="d2",
                  rows=rows, robot=robot)
    names = [f"DLQ{r}{p.name}" for r in rows for p in parameters]
    # the passive velocities that the time derivatives need (guide eq. 4.42) come first; a
    # name of D1 that means something else there is renamed, in D1 and its result alike
    ckel = kinematic_constraints(robot)
    first, renamed = _merge(ckel.equations, D1.equations, set())
    d1 = D1.result.xreplace(renamed)
    es = new_system(symbolic, outputs=names + [s.name for s in D1.outputs])
    for equations in (first, H.equations):
        es.reserve(s.name for s, _ in equations)
    dt = propagate(first, _time_seeds(robot, D1, ckel), es, name=lambda s, _: f"DT{s.name}")
    merged, rename = _merge(first, H.equations, {s.name for s, _ in es.equations} | set(names))
    D2 = sympy.zeros(len(rows), len(parameters))
    for r in range(len(rows)):
        for c in range(len(parameters)):
            h, column = H.result[r, c].xreplace(rename), d1[r, c]
            rate = dt.get(column, {}).get("t", _ZERO) if column != 0 else _ZERO
            value = h - rate
            if value != 0:
                D2[r, c] = es.output(names[r * len(parameters) + c], value)
    equations = merged + tuple(es.equations)
    outputs = tuple(s.xreplace(renamed) for s in D1.outputs) + tuple(es.outputs)
    model = RegressorModel(name="filtered", title=title, robot=robot,
                           equations=equations, outputs=outputs,
                           result=sympy.ImmutableMatrix(sympy.Matrix.hstack(d1, D2)),
                           parameters=tuple(parameters), kind="filtered", rows=tuple(rows))
    return model.pruned()  # type: ignore[return-value]


def _still(robot: Robot) -> Robot:
    """The robot at rest: its Newton–Euler torques are the gravity torques ``∂U/∂q``."""
    out = robot
    for joint in robot.joints:
        out = out.replace_joint(joint.j, QP=0, QDP=0)
    return out


def _tree_model(robot: Robot, symbolic: Robot, parameters: list[Parameter],
                title: str) -> RegressorModel:
    """D1 and D2 of a tree by the momentum form of ``∂E/∂q`` (see the module)."""
    rows = robot.moving_joints
    names = {(kind, r, p.name): f"{kind}{indexed_name('', r, wide=robot.wide)}{p.name}"
             for kind in ("DEP", "DLQ") for r in rows for p in parameters}
    es = new_system(symbolic, outputs=list(names.values()))
    moving = NewtonEuler(es, momentum_robot(symbolic), gravity=False, friction=False,
                         wrench=False, fold_masses=False)
    moving.recursion.angle_sums = False  # the whole momentum of each subtree is needed
    momenta = moving.run()
    gravity = NewtonEuler(es, _still(symbolic), friction=False, rotor=False, wrench=False)
    weights = gravity.run()
    outputs: list[sympy.Expr] = []
    for j in rows:
        state, L, P = moving.state[j], moving.N[j], moving.E[j]
        w, v = state.wp, state.vp  # the twist: the momentum model's "accelerations"
        assert w is not None and v is not None
        if symbolic.frame(j).sigma == 0:
            rate = L[0] * w[1] - L[1] * w[0] + P[0] * v[1] - P[1] * v[0]
        else:
            rate = P[0] * w[1] - P[1] * w[0]
        link, joint = symbolic.link(j), symbolic.joint(j)
        friction = link.FS * sympy.sign(joint.QP) + link.FV * joint.QP  # type: ignore
        outputs.append(es.assign(es.name("LQ", j), weights[j] - rate + friction))
    seeds = {p.symbol: {p.symbol: 1} for p in parameters}
    torques = [momenta[j] for j in rows]
    model = Model(name="x", title="", robot=symbolic, equations=tuple(es.equations),
                  outputs=(), result=sympy.ImmutableMatrix([]))
    derivatives = propagate(model.equations, seeds, es)
    columns = {}
    for kind, values in (("DEP", torques), ("DLQ", outputs)):
        for r, expr in zip(rows, values, strict=False):
            for p in parameters:
                d = _derivative(expr, p.symbol, derivatives)
                if d != 0:
                    columns[(kind, r, p.name)] = es.output(names[(kind, r, p.name)], d)
    result = sympy.Matrix(len(rows), 2 * len(parameters), lambda r, c: columns.get(
        ("DEP" if c < len(parameters) else "DLQ", rows[r],
         parameters[c % len(parameters)].name), _ZERO))
    model = RegressorModel(name="filtered", title=title, robot=robot,
                           equations=tuple(es.equations), outputs=tuple(es.outputs),
                           result=sympy.ImmutableMatrix(result), parameters=tuple(parameters),
                           kind="filtered", rows=tuple(rows))
    return model.pruned()  # type: ignore[return-value]


def _derivative(expr: sympy.Expr, symbol: sympy.Symbol,
                derivatives: dict) -> sympy.Expr:
    """∂expr/∂symbol for an expression of variables whose derivatives are known (the
    parameters themselves among them, seeded with 1)."""
    if expr in derivatives:
        return derivatives[expr].get(symbol, _ZERO)
    total = _ZERO
    for v in sorted(expr.free_symbols & derivatives.keys(), key=lambda x: x.name):
        d = derivatives[v].get(symbol)
        if d is not None:
            total += sympy.diff(expr, v) * d
    return total


def _merge(first: tuple, second: tuple, reserved: set[str],
           ) -> tuple[tuple, dict[sympy.Symbol, sympy.Symbol]]:
    """The equations of two models of the same robot, the second's duplicates dropped.

    Both start with the same kinematics (``C2 = cos(th2)``…); equal names with equal
    right-hand sides are written once, and a name the second model gives to another
    expression is renamed.
    """
    known = dict(first)
    out = list(first)
    rename: dict[sympy.Symbol, sympy.Symbol] = {}
    taken = {s.name for s, _ in first} | reserved
    for symbol, rhs in second:
        rhs = rhs.xreplace(rename) if rename else rhs
        if symbol in known and known[symbol] == rhs:
            continue
        if symbol.name in taken:
            k = 2
            while f"{symbol.name}_{k}" in taken:
                k += 1
            new = sympy.Symbol(f"{symbol.name}_{k}", real=True)
            rename[symbol] = new
            symbol = new
        taken.add(symbol.name)
        known[symbol] = rhs
        out.append((symbol, rhs))
    return tuple(out), rename
