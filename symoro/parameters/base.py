"""Base inertial parameters by the symbolic method (guide §3.5.2, §4.2.3, §4.5).

The base (minimum) parameters are the standard ones less those that have no effect on the
dynamic model and with others grouped (guide eqs. 3.61–3.63).  The rules work on the energy
functions h (eqs. 3.68–3.70) and are applied from the last link to the first (guide §3.5.2.3,
§4.5.3), each one moving the part of a link's parameters that the joints cannot reveal to
the links whose motion it shares (:mod:`symoro.parameters.grouping`):

1. **revolute joint j** (Theorem 1, eqs. 3.86, 4.14): ``XXRj = XXj − YYj``; YYj, MZj, Mj go to
   a(j).  The guide's printed ZZR term of eq. 4.14 has ``SSαi`` where the transfer gives
   ``SSαj`` (the ``1 − CC…SSα`` terms use αj too): the relation here is computed, not typed;
2. **prismatic joint j** (Theorem 2, eqs. 3.89, 4.16): the inertia tensor ``Jj`` goes to a(j);
3. **fixed frame** (σj = 2): the whole link goes to a(j);
4. **the first links** (Theorem 3, rules 3–7 of §3.5.2.3, Table 4.1, eq. 4.18), with r1 the
   first revolute joint from the base and r2 the first one not parallel to it (for each
   branch of a tree):

   - a link before r1 only translates: its MX, MY, MZ have no effect;
   - a revolute link j parallel to r1 (r1 ≤ j < r2): XX, XY, XZ, YZ have no effect; MX, MY
     too when Oj stays on the axis of r1 and the axes are along the gravity;
   - a prismatic link j between r1 and r2, along the axis of r1: MZj has no effect, MXj and
     MYj move to a(j) (eq. 4.18, whose ZZRs term appears when a(j)'s inertia reaches the
     revolute link s);  not along it: the component of MSj along the axis of r1 has no
     effect (Table 4.1);
5. **rotor inertias** (Theorem 4): ``ZZRj = ZZj + IAj`` when the antecedent's angular velocity
   is always perpendicular to the revolute axis j (the first revolute joints, and the joint
   after r1 when it is perpendicular to it); ``MRj = Mj + IAj`` for a prismatic joint on a
   still antecedent, perpendicular to the gravity;
6. **what is left on the first links** (those of rule 4, and the links of parallelogram
   loops): the energy functions of their remaining parameters are compared term by term
   in an exact canonical form (:mod:`symoro.parameters.dependencies`, eqs. 3.69–3.70):
   relations the rules above do not state (masses of prismatic chains, rotor inertias of
   prismatic joints, offsets) are found there;
7. **closed loops** (§4.5): at a cut joint the two aligned frames give three relations
   between the energy functions of the links on each side (six for a prismatic cut joint,
   eqs. 4.50–4.52), each grouping a parameter of the link of largest index; in a
   parallelogram (§4.5.2, eqs. 4.53–4.56) links that keep a constant relative orientation
   share their inertia tensors, the friction of passive joints whose velocities are
   proportional is grouped, and the exact analysis of rule 6 runs on the links of the loop
   with its (linear) closure substituted.

Examples
--------
>>> import symoro as sm
>>> base = sm.base_parameters(sm.robots.load("rx90"), friction=False)
>>> len(base.parameters), [p.name for p in base.parameters[:4]]
(40, ['ZZR1', 'XXR2', 'XY2', 'XZR2'])
>>> base.relations[sympy.Symbol("MYR5", real=True)]
MY5 + MZ6
"""

from __future__ import annotations

import dataclasses
import warnings
from typing import Mapping, Sequence

import sympy

from symoro.parameters.first_links import (
    _classify,
    _exact_analysis,
    _first_link_rules,
    _fixed_points,
)
from symoro.parameters.grouping import INERTIA_FIELDS, clean, frame_position, frame_rotation
from symoro.parameters.loop_rules import (
    _cut_joint_rules,
    _linear_loops,
    _loop_friction,
    _loop_rules,
)
from symoro.parameters.report import BaseParameters
from symoro.parameters.slots import _Slots
from symoro.parameters.standard import (
    INERTIAL,
    Parameter,
    check_identifiable_robot,
    standard_parameters,
)
from symoro.robot import Robot, RobotWarning, indexed_name

__all__ = ["base_parameters", "base_robot"]

_ZERO = sympy.Integer(0)


def _general_rules(robot: Robot, slots: _Slots, j: int) -> None:
    """Theorems 1 and 2 and the fixed frames (guide eqs. 3.86–3.91, 4.14–4.16)."""
    frame = robot.frame(j)
    i = frame.ant
    where = f"link {j} into link {i}" if i else f"link {j}: grouped into the base"
    one = sympy.Integer(1)
    if frame.sigma == 0:
        # the body YYj diag(1, 1, 0) + MZj zj + Mj does not see the rotation about zj
        R, P = frame_rotation(frame, _ZERO), frame_position(frame)
        slots.move_body(f"revolute joint {j}, Theorem 1 (eq. 4.14): {where}", j, i,
                        ("YY", "MZ", "M"), R, P,
                        scale={"XX": {"YY": one}, "YY": {"YY": one}, "MZ": {"MZ": one},
                               "M": {"M": one}},
                        keep={"XX": {"YY": -one}})
    elif frame.sigma == 1:
        q = frame.q
        R, P = frame_rotation(frame), frame_position(frame, {q: 0})
        slots.move_body(f"prismatic joint {j}, Theorem 2 (eq. 4.16): {where}", j, i,
                        INERTIA_FIELDS, R, P)
    else:
        R, P = frame_rotation(frame), frame_position(frame)
        slots.move_body(f"fixed frame {j} (sigma = 2): {where}", j, i, INERTIAL, R, P)


def _fresh(taken: set[str], name: str) -> str:
    candidate, k = name, 1
    while candidate in taken:
        k += 1
        candidate = f"{name}_{k}"
    taken.add(candidate)
    return candidate


def _finish(robot: Robot, slots: _Slots, standard: Sequence[Parameter],
            fields: Sequence[str]) -> BaseParameters:
    """The result: one base parameter per slot left, a fresh name (``XXR2``…) for each
    grouped one, the robot of base parameters, and the standard ones grouped or without
    effect."""
    entry = {p.symbol: p.value for p in standard}
    plain = all(v == k for k, v in entry.items())  # the table holds the default symbols
    taken = set(robot.symbol_names())
    parameters: list[Parameter] = []
    relations: dict[sympy.Symbol, sympy.Expr] = {}
    rules_of: dict[str, tuple[str, ...]] = {}
    table: dict[int, dict[str, sympy.Expr]] = {}
    for j in range(1, robot.nl + 1):
        row = {}
        for key in fields:
            base = _base_slot(robot, slots, entry, plain, taken, j, key)
            if base is None:
                row[key] = _ZERO
                continue
            parameter, row[key], regrouped = base
            if regrouped:
                relations[parameter.symbol] = parameter.value
            parameters.append(parameter)
            rules_of[parameter.symbol.name] = tuple(slots.steps[i].rule
                                             for i in slots.changed.get((j, key), []))
        table[j] = row
    links = tuple(dataclasses.replace(link, **table[link.j]) if link.j in table else link
                  for link in robot.links)
    with warnings.catch_warnings():
        # regrouped inertias (XXR2 = XX2 - YY2 ...) are often negative: not a mistake here
        warnings.simplefilter("ignore", RobotWarning)
        base_robot = robot.replace(links=links)
    grouped, no_effect = _left_out(slots, standard, parameters)
    return BaseParameters(robot=base_robot, parameters=tuple(parameters),
                          standard=tuple(standard), relations=relations,
                          no_effect=tuple(no_effect), grouped=tuple(grouped),
                          steps=tuple(slots.steps), rules_of=rules_of)


def _base_slot(robot: Robot, slots: _Slots, entry: Mapping[sympy.Symbol, sympy.Expr],
               plain: bool, taken: set[str], j: int, key: str
               ) -> tuple[Parameter, sympy.Expr, bool] | None:
    """The base parameter of slot ``(j, key)``, its entry in the table and whether it is
    regrouped, or None when the slot is empty or sums to zero.  A slot that is still its own
    standard parameter keeps its symbol; another gets a fresh name ``{key}R{j}``."""
    form = slots.form(j, key)
    if not form:
        return None
    if plain:  # coefficients already expanded by the rules
        actual = sympy.Add(*[c * s for s, c in form.items()])
    else:
        actual = clean(sympy.Add(*[c * entry[s] for s, c in form.items()]))
    if actual == 0:
        return None
    own = slots.symbol.get((j, key))
    if own is not None and form == {own: 1}:
        return Parameter(j, key, own, actual), entry[own], False
    symbol = sympy.Symbol(_fresh(taken, indexed_name(f"{key}R", j, wide=robot.wide)),
                          real=True)
    return Parameter(j, key, symbol, actual), actual if actual.is_Number else symbol, True


def _left_out(slots: _Slots, standard: Sequence[Parameter],
              parameters: Sequence[Parameter]) -> tuple[list[str], list[str]]:
    """The standard parameters that are not base ones: grouped into a base parameter, or
    without effect on the model."""
    kept = {(p.link, p.field) for p in parameters}
    present: set[sympy.Symbol] = set()
    for p in parameters:
        present |= set(slots.form(p.link, p.field))
    no_effect: list[str] = []
    grouped: list[str] = []
    for p in standard:
        if (p.link, p.field) in kept:
            continue
        (grouped if p.symbol in present else no_effect).append(p.name)
    return grouped, no_effect


def base_parameters(robot: Robot, *, friction: bool = True, rotor: bool = True,
                    ) -> BaseParameters:
    """The base inertial parameters by the symbolic method (guide §3.5.2.3, §4.5.3).

    Parameters
    ----------
    robot : Robot
        A fixed-base robot: serial, tree or closed loop.  For general loops the guide's
        rules give most base parameters (§4.5.1): check them with
        :func:`symoro.numeric_base_parameters` (SR400 and AKR-3000: complete).
    friction, rotor : bool
        Study ``FS``, ``FV`` and ``IA`` (when False they are left as they are in the table).

    Returns
    -------
    BaseParameters
        ``robot`` is the robot of base parameters; ``relations`` the regrouping relations.

    Examples
    --------
    >>> import symoro as sm
    >>> result = sm.base_parameters(sm.robots.load("planar2r"))
    >>> [p.name for p in result.parameters]
    ['ZZR1', 'MXR1', 'MY1', 'FS1', 'FV1', 'ZZ2', 'MX2', 'MY2', 'IA2', 'FS2', 'FV2']
    >>> len(result.standard), len(result.no_effect), result.grouped     # 26 = 11 + 13 + 2
    (26, 13, ('IA1', 'M2'))
    """
    check_identifiable_robot(robot, "base_parameters")
    standard = standard_parameters(robot, friction=friction, rotor=rotor)
    slots = _Slots(robot, standard)
    info = _classify(robot)
    fixed = _fixed_points(robot)
    loops = _linear_loops(robot)
    for j in range(robot.nl, 0, -1):
        if robot.n_loops:
            _cut_joint_rules(robot, slots, j)
        if loops is not None:
            _loop_rules(robot, slots, loops, j)
        _general_rules(robot, slots, j)
        _first_link_rules(robot, slots, info, j, fixed)
    first = {j for j in range(1, robot.nl + 1) if info[j].kind != "C2"}
    if loops is not None:
        if friction:
            _loop_friction(robot, slots, loops)
        first |= loops.links
        constraints = {**loops.angles, **loops.velocities}
    else:
        constraints = {}
    _exact_analysis(robot, slots, sorted(first), constraints, rotor=rotor)
    fields = INERTIAL + (("IA",) if rotor else ()) + (("FS", "FV") if friction else ())
    return _finish(robot, slots, standard, fields)


def base_robot(robot: Robot, *, tree: bool = False) -> Robot:
    """The robot of base parameters, for the dynamic models (``sm.idm(robot, base=True)``).

    A closed loop's base parameters hold on its closed configurations only: the model of
    the equivalent tree (``tree=True``) cannot use them.

    >>> import symoro as sm
    >>> base_robot(sm.robots.load("rx90")).link(2).XX
    XXR2
    """
    if tree and robot.n_loops:
        raise ValueError(f"{robot.name}: the base parameters of a closed loop do not hold on "
                         "its equivalent tree (tree=True): use the model of the loops")
    return base_parameters(robot).robot
