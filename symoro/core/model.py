"""A symbolic model: ordered equations, the outputs, and the natural result matrix.

Every model function of symoro (``sm.idm``, ``sm.fast_dgm``…) returns a :class:`Model`.  It is
immutable; ``pruned()`` and ``cse()`` return new models.

Examples
--------
>>> import sympy
>>> from symoro.core.equations import EquationSystem
>>> a, b = sympy.symbols("a b", real=True)
>>> es = EquationSystem()
>>> y = es.output("Y", es.assign("X", a*b) + a)
>>> dead = es.assign("Z", a + b)
>>> model = es.model("demo", sympy.Matrix([y]))
>>> [str(s) for s, _ in model.pruned().equations]
['X', 'Y']
>>> model.evaluate({"a": 2.0, "b": 3.0})
{'Y': 8.0}
>>> model.ops()
OpCount(add=2, mul=1, func=0)
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field, replace
from typing import Any, Callable, Iterable, Mapping, Protocol

import numpy as np
import sympy

from symoro import services
from symoro.core.ops import OpCount, count_equations
from symoro.deprecation import changing

__all__ = ["Model", "ModelFunction", "natural_key"]


class ModelFunction(Protocol):
    """What :meth:`Model.compile` returns, whatever the backend (:mod:`symoro.runtime`).

    ``f(**inputs) -> {output name: value}``; :attr:`inputs` are the model's input names in
    order, :attr:`arguments` the name each takes in the generated code, :meth:`check` names
    the missing ones, :meth:`call` takes the generated code's argument names directly.
    """

    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    arguments: dict[str, str]

    def __call__(self, **inputs: Any) -> dict[str, Any]: ...

    def check(self, values: Mapping[str, Any]) -> None: ...

    def call(self, arguments: Mapping[str, Any]) -> dict[str, Any]: ...


def _printer(service: str) -> Callable[..., str]:
    """The printer or display that an upper layer provides (:mod:`symoro.services`)."""
    return services.lookup(service)


def natural_key(symbol: sympy.Symbol | str) -> tuple[int | str, ...]:
    """Sort ``th2`` before ``th10``."""
    name = symbol if isinstance(symbol, str) else symbol.name
    return tuple(int(part) if part.isdigit() else part
                 for part in re.split(r"(\d+)", name))


@dataclass(frozen=True)
class Model:
    """A model in customised form.

    Attributes
    ----------
    name:
        Short name (``"idm"``, ``"fgm"``), used for generated function names.
    title:
        What the model is, for listings.
    equations:
        ``(symbol, expression)`` pairs in evaluation order.
    outputs:
        The symbols the user asked for.
    result:
        The natural result as a matrix whose entries are output symbols or constants: 4×4
        for a transform, n×1 for torques, n×n for an inertia matrix…
    robot:
        The robot the model was built for (for listings), or None.

    Examples
    --------
    >>> import symoro as sm
    >>> model = sm.fast_dgm(sm.robots.load("planar2r"))
    >>> model.result.shape, model.ops()
    ((4, 4), OpCount(add=2, mul=2, func=4))
    """

    name: str
    title: str
    equations: tuple[tuple[sympy.Symbol, sympy.Expr], ...]
    outputs: tuple[sympy.Symbol, ...]
    result: sympy.ImmutableMatrix
    robot: Any = field(default=None, compare=False)
    #: Outputs that are plain numbers (a massless link's ``GAM3 = 0``), by name: not
    #: equations, but returned by the compiled functions after the others.
    constants: tuple[tuple[str, sympy.Expr], ...] = ()

    # -- structure ----------------------------------------------------------------------
    @property
    def defined(self) -> frozenset[sympy.Symbol]:
        return frozenset(s for s, _ in self.equations)

    @property
    def inputs(self) -> tuple[sympy.Symbol, ...]:
        """Free symbols the model needs, in natural order of their names."""
        defined = self.defined
        free: set[sympy.Symbol] = set()
        for _, rhs in self.equations:
            free |= rhs.free_symbols
        free |= self.result.free_symbols
        return tuple(sorted(free - defined, key=natural_key))

    def __len__(self) -> int:
        return len(self.equations)

    def ops(self) -> OpCount:
        """The operation count of all equations (docs, Theory: counting operations)."""
        return count_equations(rhs for _, rhs in self.equations)

    # -- transformations ----------------------------------------------------------------
    def pruned(self) -> "Model":
        """Dead equations removed: only what the outputs and the result depend on is kept."""
        live = set(self.outputs) | self.result.free_symbols
        kept = []
        for symbol, rhs in reversed(self.equations):
            if symbol in live:
                kept.append((symbol, rhs))
                live |= rhs.free_symbols
        return replace(self, equations=tuple(reversed(kept)))

    def cse(self) -> "Model":
        """Common subexpressions of what is left factored out with SymPy's ``cse``.

        Each new variable is placed just before its first use; the new names are ``CSE1``…
        """
        taken = {s.name for s, _ in self.equations} | {s.name for s in self.inputs}
        names = (sympy.Symbol(f"CSE{k}", real=True) for k in range(1, 10**9)
                 if f"CSE{k}" not in taken)
        replacements, reduced = sympy.cse([rhs for _, rhs in self.equations], symbols=names,
                                          order="none")
        if not replacements:
            return self
        fresh = {s for s, _ in replacements}
        first_use: dict[sympy.Symbol, int] = {}
        for i, rhs in enumerate(reduced):
            for s in rhs.free_symbols & fresh:
                first_use.setdefault(s, i)
        for s, rhs in reversed(replacements):  # users come after what they use
            for dep in rhs.free_symbols & fresh:
                first_use[dep] = min(first_use.get(dep, first_use[s]), first_use[s])
        by_slot: dict[int, list[tuple[sympy.Symbol, sympy.Expr]]] = {}
        for s, rhs in replacements:
            by_slot.setdefault(first_use[s], []).append((s, rhs))
        equations = []
        for i, (symbol, _) in enumerate(self.equations):
            equations.extend(by_slot.get(i, []))
            equations.append((symbol, reduced[i]))
        return replace(self, equations=tuple(equations))

    def split(self, state: "Iterable[sympy.Symbol | str]") -> tuple["Model", "Model"]:
        """Separate what depends on the parameters only from what depends on the state.

        Equations whose right-hand sides involve no ``state`` symbol, directly or through
        earlier equations (``PISj = ZZj - YYj``, summed masses…), are constants of the robot:
        the guide computes them off-line (§3.5.1.2).  Returns ``(offline, online)``: the
        offline model's outputs are the constants the online model takes as inputs, so that
        ``online.evaluate(values | offline.evaluate(values))`` gives the outputs.

        >>> import sympy
        >>> from symoro.core.equations import EquationSystem
        >>> a, b, q = sympy.symbols("a b q", real=True)
        >>> es = EquationSystem()
        >>> y = es.output("Y", es.assign("K", a - b) * sympy.cos(q))
        >>> offline, online = es.model("demo", sympy.Matrix([y])).split([q])
        >>> offline.equations, online.inputs
        (((K, a - b),), (K, q))
        """
        live = {sympy.Symbol(s, real=True) if isinstance(s, str) else s for s in state}
        constant, varying = [], []
        for symbol, rhs in self.equations:
            if rhs.free_symbols & live or symbol in self.outputs:
                live.add(symbol)
                varying.append((symbol, rhs))
            else:
                constant.append((symbol, rhs))
        needed = set()
        for _, rhs in varying:
            needed |= rhs.free_symbols
        needed |= self.result.free_symbols
        exported = tuple(s for s, _ in constant if s in needed)
        offline = replace(self, name=f"{self.name}_offline", title=f"{self.title}: constants",
                          equations=tuple(constant), outputs=exported, constants=(),
                          result=sympy.ImmutableMatrix([list(exported)]) if exported
                          else sympy.ImmutableMatrix.zeros(1, 0)).pruned()
        online = replace(self, name=f"{self.name}_online", equations=tuple(varying))
        return offline, online

    # -- numbers ------------------------------------------------------------------------
    def compile(self, backend: str = "numpy") -> ModelFunction:
        """A function ``f(**inputs) -> {output name: value}``; scalars and arrays broadcast.

        Parameters
        ----------
        backend : {"numpy", "c"}
            ``"numpy"`` (the default): the module printed by :meth:`to_python`, compiled from
            memory (:class:`symoro.runtime.compiled.CompiledModel`).  ``"c"``: the C printed
            by :meth:`to_c` plus a loop over the states, built with the system C compiler
            into a shared library cached in the user's cache directory and loaded with
            ctypes (:class:`symoro.runtime.cbackend.CBatchModel`); it raises
            :class:`~symoro.runtime.cbackend.CompilerNotFoundError` when there is no C
            compiler.  Both are called alike and give the same numbers.

        Each backend's function is built once and kept on the model: later calls return the
        same object.

        >>> import sympy
        >>> from symoro.core.equations import EquationSystem
        >>> es = EquationSystem()
        >>> y = es.output("Y", sympy.Symbol("a", real=True) ** 2 + 1)
        >>> model = es.model("square", sympy.Matrix([y]))
        >>> model.compile() is model.compile(), model.compile()(a=3.0)
        (True, {'Y': 10.0})
        >>> model.compile(backend="c")(a=[1.0, 3.0])                        # doctest: +SKIP
        {'Y': array([ 2., 10.])}
        """
        if backend not in ("numpy", "c"):
            raise ValueError(f"{self.name}: unknown backend {backend!r} (use 'numpy' or 'c')")
        # kept in the instance's __dict__, not as a field: replace() and copies of the fields
        # (IGMModel) start without it, and a frozen model never changes after compiling
        key = "_compiled" if backend == "numpy" else f"_compiled_{backend}"
        compiled = self.__dict__.get(key)
        if compiled is None:
            # the runtime sits above the core: it provides the compilers (symoro.services)
            compiled = services.lookup(f"compile.{backend}")(self)
            object.__setattr__(self, key, compiled)
        compiled_function: ModelFunction = compiled
        return compiled_function

    def evaluate(self, values: Mapping[str | sympy.Symbol, Any]) -> dict[str, Any]:
        """Evaluate the outputs for numeric inputs; every input must be given.

        Raises :class:`~symoro.runtime.values.MissingValueError` (a :class:`KeyError`)
        naming the inputs without a value; other keys are ignored.
        """
        given = {(k if isinstance(k, str) else k.name): v for k, v in values.items()}
        function = self.compile()
        function.check(given)
        return function(**{name: given[name] for name in function.inputs})

    def numeric(self, values: Mapping[str | sympy.Symbol, Any], *,
                axes: str | None = None) -> np.ndarray:
        """The result matrix for numeric inputs, shaped like ``result`` (plus broadcast axes).

        ``axes`` says where the broadcast axes of array inputs go: ``"first"``,
        ``(..., rows, cols)``, the convention of NumPy and of
        :class:`symoro.runtime.result.ResultFunction`, or ``"last"``, ``(rows, cols, ...)``.
        Without it they come last, as in the first release, with a :class:`FutureWarning`
        when there are any: they come first in the next release.  A model of a robot
        with no moving joint (every frame fixed, ``sigma = 2``) is valid and empty: its
        ``result`` has no entry and this returns an empty array of the same shape, whatever
        the values.
        """
        if axes not in (None, "first", "last"):
            raise ValueError(f"axes={axes!r}: 'first' or 'last'")
        if 0 in self.result.shape:  # nothing to compute: no compiled function is needed
            return np.zeros(tuple(self.result.shape))
        function = self.__dict__.get("_result")  # kept like the compiled function
        if function is None:
            function = services.lookup("compile.result")(self)
            object.__setattr__(self, "_result", function)
        array = function(values)
        if array.ndim == 2 or axes == "first":
            return np.asarray(array)
        if axes is None:
            changing("Model.numeric of array inputs", "puts their axes last",
                     "will put them first, as ResultFunction does",
                     "pass axes='first' (or axes='last' to keep this shape)")
        return np.moveaxis(array, (-2, -1), (0, 1))

    # -- printers -----------------------------------------------------------------------
    def to_text(self, **options: Any) -> str:
        return _printer("print.text")(self, **options)

    def to_latex(self, **options: Any) -> str:
        return _printer("print.latex")(self, **options)

    def to_python(self, **options: Any) -> str:
        return _printer("print.python")(self, **options)

    def to_c(self, **options: Any) -> str:
        return _printer("print.c")(self, **options)

    def to_matlab(self, **options: Any) -> str:
        return _printer("print.matlab")(self, **options)

    def _repr_latex_(self) -> str:
        return _printer("display.model_latex")(self)

    def _repr_html_(self) -> str:
        return _printer("display.model_html")(self)

    def __getstate__(self) -> dict[str, Any]:
        state = dict(self.__dict__)
        for cached in ("_compiled", "_result"):  # generated code does not pickle: built again
            state.pop(cached, None)
        return state

    def __repr__(self) -> str:
        ops = self.ops()
        return (f"<Model {self.name}: {len(self.equations)} equations, "
                f"{len(self.outputs)} outputs, {ops.mul} mul, {ops.add} add, "
                f"{ops.func} func>")
