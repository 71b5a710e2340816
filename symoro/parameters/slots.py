"""The grouped parameters as linear forms of the standard ones (guide §3.5.2, eqs. 3.83–3.84).

Every rule of :mod:`symoro.parameters.base` is a regrouping: some parameters of a link are
emptied into others, of the same link or of its antecedent, with coefficients that depend on
the geometry only (guide §3.5.2.3, §4.5.3).  ``_Slots`` holds, for each slot ``(j,
field)``, the grouped parameter multiplying the energy function of that slot, and records
each regrouping as a :class:`~symoro.parameters.report.Step`.

Examples
--------
>>> import symoro as sm
>>> import sympy
>>> from symoro.parameters.slots import _Slots
>>> from symoro.parameters.standard import standard_parameters
>>> robot = sm.robots.load("planar2r")
>>> slots = _Slots(robot, standard_parameters(robot))
>>> slots.move("rule", 1, {"XX": {"YY": sympy.Integer(-1)}}, ["YY"])
>>> slots.get(1, "XX"), slots.has(1, "YY"), slots.steps[0].moved
(XX1 - YY1, False, ('YY1',))
"""

from __future__ import annotations

from typing import Mapping, Sequence

import sympy

from symoro.parameters.grouping import body_matrix, clean
from symoro.parameters.report import Step
from symoro.parameters.standard import Parameter
from symoro.robot import Robot, indexed_name

__all__: list[str] = []

_ZERO = sympy.Integer(0)

Slot = tuple[int, str]
Form = dict[sympy.Symbol, sympy.Expr]   # a linear form of the standard parameters


class _Slots:
    """The grouped parameters of every link, as linear forms of the standard ones.

    Slot ``(j, "XX")`` holds ``{XX2: 1, YY2: -1, M3: D3**2, …}``: the grouped parameter
    that multiplies the energy function of the slot.  Every rule is a :meth:`regroup`:
    some slots emptied into others with coefficients that depend on the geometry only.
    """

    def __init__(self, robot: Robot, parameters: Sequence[Parameter]) -> None:
        self.robot = robot
        self.forms: dict[Slot, Form] = {}
        self.symbol: dict[Slot, sympy.Symbol] = {}
        for p in parameters:
            self.forms[(p.link, p.field)] = {p.symbol: sympy.Integer(1)}
            self.symbol[(p.link, p.field)] = p.symbol
        self.steps: list[Step] = []
        self.changed: dict[Slot, list[int]] = {}

    def name(self, j: int, key: str) -> str:
        return indexed_name(key, j, wide=self.robot.wide)

    def form(self, j: int, key: str) -> Form:
        return self.forms.get((j, key), {})

    def has(self, j: int, key: str) -> bool:
        return bool(self.forms.get((j, key)))

    def get(self, j: int, key: str) -> sympy.Expr:
        """The slot as an expression of the standard parameters."""
        return sympy.Add(*[c * s for s, c in self.form(j, key).items()])

    def regroup(self, rule: str, moved: Sequence[Slot],
                moves: Mapping[Slot, Mapping[Slot, sympy.Expr]]) -> None:
        """``target += Σ coefficient · source`` for each target, then ``moved`` emptied.

        Link 0 (the base) absorbs what reaches it: those parameters have no effect.
        """
        moved = [m for m in moved if self.has(*m)]
        if not moved:
            return
        into = []
        for target, sources in moves.items():
            if target[0] == 0:
                continue
            form = self._added(target, sources)
            if form is not None:
                self.forms[target] = form
                into.append(target)
        for m in moved:
            if m not in moves:
                self.forms.pop(m, None)
        index = len(self.steps)
        for slot in list(moved) + into:
            self.changed.setdefault(slot, []).append(index)
        self.steps.append(Step(rule, tuple(self.name(*m) for m in moved),
                               tuple(self.name(*t) for t in into)))

    def _added(self, target: Slot, sources: Mapping[Slot, sympy.Expr]) -> Form | None:
        """``target + Σ coefficient · source`` cleaned, or None when no source adds to it."""
        acc = dict(self.form(*target))
        touched = False
        for source, coefficient in sources.items():
            coefficient = clean(coefficient)
            if coefficient == 0:
                continue
            for symbol, c in self.form(*source).items():
                acc[symbol] = acc.get(symbol, _ZERO) + coefficient * c
                touched = True
        if not touched:
            return None
        return {k: v for k, v in ((k, clean(v)) for k, v in acc.items()) if v != 0}

    def eliminate(self, rule: str, j: int, keys: Sequence[str]) -> None:
        self.regroup(rule, [(j, k) for k in keys], {})

    def move(self, rule: str, j: int, into: Mapping[str, Mapping[str, sympy.Expr]],
             moved: Sequence[str]) -> None:
        """Within link j: ``into = {target field: {source field: coefficient}}``."""
        self.regroup(rule, [(j, k) for k in moved],
                     {(j, t): {(j, f): c for f, c in row.items()} for t, row in into.items()})

    def move_body(self, rule: str, j: int, i: int, keys: Sequence[str],
                  R: sympy.Matrix, P: sympy.Matrix, *,
                  scale: Mapping[str, Mapping[str, sympy.Expr]] | None = None,
                  keep: Mapping[str, Mapping[str, sympy.Expr]] | None = None,
                  targets: Sequence[str] | None = None) -> None:
        """The slots ``keys`` of link j carried to link i by ``iλj`` (``R``, ``P``).

        ``scale`` maps a unit body to the slots that make it (Theorem 1's body is
        ``YYj diag(1, 1, 0)``: ``{"XX": {"YY": 1}, "YY": {"YY": 1}}``); ``keep`` adds to
        link j's own slots; ``targets`` restricts the slots of link i that receive.
        """
        moved = [(j, k) for k in keys if self.has(j, k)]
        if not moved:
            return
        scale = scale or {k: {k: sympy.Integer(1)} for k in keys}
        columns = body_matrix(R, P, list(scale))
        moves: dict[Slot, dict[Slot, sympy.Expr]] = {}
        for unit, makers in scale.items():
            for target, coefficient in columns[unit].items():
                if targets is not None and target not in targets:
                    continue
                row = moves.setdefault((i, target), {})
                for source, c in makers.items():
                    row[(j, source)] = row.get((j, source), _ZERO) + coefficient * c
        for field_name, own in (keep or {}).items():
            slot_row = moves.setdefault((j, field_name), {})
            for source, c in own.items():
                slot_row[(j, source)] = slot_row.get((j, source), _ZERO) + c
        self.regroup(rule, moved, moves)
