"""The equation system: the customised symbolic method of SYMORO (guide §3.5.1).

Every step of a recursion (a rotation, ω, ω̇, a wrench…) is written as short equations whose
non-trivial right-hand sides are replaced by fresh named symbols, so that expressions never
grow and the cost of a model grows linearly with the number of links.  Exact zeros and ±1 of
the parameters simply vanish from the products SymPy forms.

:class:`EquationSystem` is the builder used by every model; it produces a
:class:`symoro.core.model.Model`.

Examples
--------
>>> import sympy
>>> a, b = sympy.symbols("a b", real=True)
>>> es = EquationSystem()
>>> x = es.assign("X1", a*b + 1)
>>> es.assign("X2", a*b + 1) is x          # the same expression reuses the same name
True
>>> es.assign("X3", -a*b - 1)              # so does its opposite
-X1
>>> es.assign("X4", -b)                    # atoms and ±atoms stay unnamed
-b
>>> es.equations
[(X1, a*b + 1)]
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Iterable, Mapping, Sequence

import sympy

from symoro.core.model import Model
from symoro.core.trig import TrigNamer
from symoro.robot import indexed_name, parameter_places

if TYPE_CHECKING:
    from symoro.robot import Robot

__all__ = ["EquationSystem", "new_system", "as_basic", "is_trivial"]


def as_basic(value: object) -> sympy.Basic:
    """SymPy objects pass through; Python ints and floats become SymPy numbers."""
    if isinstance(value, sympy.Basic):
        return value
    if isinstance(value, bool):
        return sympy.Integer(int(value))
    if isinstance(value, int):
        return sympy.Integer(value)
    if isinstance(value, float):
        return sympy.Float(value)
    raise TypeError(f"expected a SymPy expression or a number, got {value!r}")


def is_trivial(expr: sympy.Basic) -> bool:
    """Numbers, symbols and their opposites are never given a name of their own."""
    if expr.is_Atom:
        return True
    if expr.is_Mul and len(expr.args) == 2:
        first, second = expr.args
        return bool(first == -1 and second.is_Atom)
    return False


class EquationSystem:
    """An ordered list of ``symbol = expression`` built during a recursion.

    Parameters
    ----------
    joint_index:
        Joint variable -> joint number, so that ``cos(th2 + th3)`` is named ``C23``.
    wide:
        Use a separator in indexed names (robots of ten frames or more).
    reserved:
        Names already taken by the model's inputs: intermediate variables never shadow them.
    """

    def __init__(self, joint_index: Mapping[sympy.Symbol, int] | None = None, *,
                 wide: bool = False, reserved: Iterable[str] = ()) -> None:
        self.wide = wide
        self.equations: list[tuple[sympy.Symbol, sympy.Expr]] = []
        self.outputs: list[sympy.Symbol] = []
        self.constants: list[tuple[str, sympy.Expr]] = []  # outputs that are plain numbers
        self._known: dict[sympy.Expr, sympy.Symbol] = {}
        self._names: set[str] = set(reserved)
        self._asked: dict[sympy.Symbol, str] = {}  # symbol -> the name asked for
        self._trig = TrigNamer(joint_index, wide)

    # -- names --------------------------------------------------------------------------
    def reserve(self, names: Iterable[str]) -> None:
        self._names.update(names)

    def fresh(self, name: str) -> sympy.Symbol:
        """A new symbol named ``name``, or ``name_2``… if that name is taken."""
        candidate, k = name, 1
        while candidate in self._names:
            k += 1
            candidate = f"{name}_{k}"
        self._names.add(candidate)
        symbol = sympy.Symbol(candidate, real=True)
        self._asked[symbol] = name
        return symbol

    def asked(self, symbol: sympy.Symbol) -> str:
        """The name ``symbol`` was asked for (``GAM1`` for ``GAM1_2``), else its own name."""
        return self._asked.get(symbol, str(symbol.name))

    def sort_outputs(self, order: Sequence[str]) -> None:
        """Put the outputs in the order of the names asked for (``fresh`` may have suffixed
        one: ``A11_2`` sorts as ``A11``)."""
        position = {name: k for k, name in enumerate(order)}
        self.outputs.sort(key=lambda symbol: position[self.asked(symbol)])

    def name(self, base: str, *indices: int) -> str:
        return indexed_name(base, *indices, wide=self.wide)

    # -- building -----------------------------------------------------------------------
    def assign(self, name: str, expr: sympy.Expr) -> sympy.Expr:
        """An expression equal to ``expr``: itself if trivial, else a (re)used symbol."""
        expr = as_basic(expr)
        if is_trivial(expr):
            return expr
        known = self._known.get(expr)
        if known is not None:
            return known
        known = self._known.get(-expr)
        if known is not None:
            return -known
        return self._define(self.fresh(name), expr)

    def define(self, name: str, expr: sympy.Expr) -> sympy.Symbol:
        """Always write an equation ``name = expr`` (for quantities the user asked for)."""
        return self._define(self.fresh(name), as_basic(expr))

    def _define(self, symbol: sympy.Symbol, expr: sympy.Expr) -> sympy.Symbol:
        self.equations.append((symbol, expr))
        if not is_trivial(expr):
            self._known.setdefault(expr, symbol)
        return symbol

    def output(self, name: str, expr: sympy.Expr) -> sympy.Expr:
        """Declare an output: named by an equation unless it is a plain number, which is
        kept by name in :attr:`constants` (the compiled functions return it too)."""
        expr = as_basic(expr)
        if expr.is_Number:
            self.constants.append((self.fresh(name).name, expr))
            return expr
        symbol = self.define(name, expr)
        self.outputs.append(symbol)
        return symbol

    def assign_vector(self, base: str, index: int, vector: sympy.Matrix) -> sympy.Matrix:
        """Components named ``{base}{c}{index}``, c = 1, 2, 3 (``W12`` = ωx of link 2)."""
        return sympy.Matrix([self.assign(self.name(base, c, index), v)
                             for c, v in enumerate(vector, start=1)])

    def assign_matrix(self, base: str, index: int | None, matrix: sympy.Matrix) -> sympy.Matrix:
        """Elements named ``{base}{r}{c}{index}``."""
        extra = () if index is None else (index,)
        rows, cols = matrix.shape
        return sympy.Matrix(rows, cols, [
            self.assign(self.name(base, r + 1, c + 1, *extra), matrix[r, c])
            for r in range(rows) for c in range(cols)])

    # -- trigonometry -------------------------------------------------------------------
    def cos(self, angle: sympy.Expr) -> sympy.Expr:
        return self.trig(sympy.cos(angle))

    def sin(self, angle: sympy.Expr) -> sympy.Expr:
        return self.trig(sympy.sin(angle))

    def trig(self, expr: sympy.Expr) -> sympy.Expr:
        """Replace each ``cos``/``sin`` of a non-constant angle in ``expr`` by its C/S name."""
        mapping = {}
        for f in expr.atoms(sympy.cos, sympy.sin):
            if not f.args[0].free_symbols:
                continue
            prefix = "C" if isinstance(f, sympy.cos) else "S"
            known = self._known.get(f)
            mapping[f] = known if known is not None else self._define(
                self.fresh(self._trig.name(prefix, f.args[0])), f)
        return expr.xreplace(mapping) if mapping else expr

    # -- results ------------------------------------------------------------------------
    def model(self, name: str, result: sympy.Matrix, *, robot: object = None,
              title: str = "") -> Model:
        return Model(name=name, title=title or name, robot=robot,
                     equations=tuple(self.equations), outputs=tuple(self.outputs),
                     result=sympy.ImmutableMatrix(result), constants=tuple(self.constants))


def new_system(robot: "Robot", outputs: Iterable[str] = ()) -> EquationSystem:
    """The equation system of a model of ``robot``: the one factory every model uses.

    It knows the joint variables (so that ``cos(th2 + th3)`` is named ``C23``), uses a
    separator in names for robots of ten frames or more, and reserves every name the robot
    uses, so that no intermediate variable shadows a user's symbol: every generated name
    (``C1``, ``W31``, ``GAM1``…) goes through :meth:`EquationSystem.fresh`, which suffixes
    ``_2`` to a taken name, so no list of the models' names is needed.

    ``outputs`` are names the model defines although the robot may use them as the *state*
    it computes (``GAMj`` of the joints in the inverse dynamic model, ``QDPj`` in the direct
    one): those are free.  The rule for every model: a name in a parameter field (geometry,
    dynamics, ``k``, ``Z``, ``G``) always stays an input; an output of that name is renamed
    (``A11_2``: the model's ``outputs`` list it).  A parameter named like a state symbol
    (``d3 = GAM1``) is refused when the robot is made
    (:func:`symoro.robot.parameter_places`).

    >>> import sympy
    >>> from symoro.robot import Robot
    >>> robot = Robot.serial(2, d=[0, sympy.Symbol("C1", real=True)])  # a length named C1
    >>> es = new_system(robot)
    >>> es.cos(robot.frame(1).theta), es.cos(robot.frame(2).theta)
    (C1_2, C2)
    """
    index = {q: j for j, q in enumerate(robot.joint_variables, start=1) if q is not None}
    # the state the model computes may keep its name; a parameter's name never (the Robot
    # refuses QP, QDP, GAM as parameters; this also covers a joint variable used as one)
    parameters = {s.name for _, _, symbols in parameter_places(robot) for s in symbols}
    free = (set(outputs) & {s.name for s in robot.state_symbols()}) - parameters
    return EquationSystem(index, wide=robot.wide, reserved=robot.symbol_names() - free)
