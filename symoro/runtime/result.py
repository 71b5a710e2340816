"""The one adapter from a model's compiled outputs to the array of its result.

A :class:`~symoro.core.model.Model` computes named outputs (``T0_6_11``, ``GAM1``…) and says
where they go in its natural result (``model.result``: 4 × 4 for a transform, n × 1 for
torques…), whose other entries are numbers.  :class:`ResultFunction` turns inputs into that
array: NumPy arrays among the inputs broadcast, their shape leading (``(..., rows, cols)``,
the layout of :mod:`numpy.linalg`), and the values of constant parameters are bound once.

Every numeric user of a model goes through it: :meth:`Model.numeric
<symoro.core.model.Model.numeric>`, the frames of :class:`~symoro.numeric.kinematics.
FrameKinematics`, the loop residual of :mod:`symoro.numeric.loops`, the DGM of the
inverse geometric model's numeric checks (:mod:`symoro.geometry.igm`) and the observation
matrices of identification over N samples (``(N, rows, cols)``, :mod:`symoro.identification`,
whose ``identify(..., backend=...)`` passes its choice here).

Examples
--------
>>> import numpy as np
>>> import symoro as sm
>>> robot = sm.Robot.serial(2, d=[0, sympy.Symbol("L", real=True)])
>>> T = ResultFunction(sm.fast_dgm(robot), {"L": 0.5})
>>> T.variables
('th1', 'th2')
>>> T({"th1": 0.0, "th2": 0.0})[:3, 3].tolist()
[0.5, 0.0, 0.0]
>>> T({"th1": np.zeros(7), "th2": 0.0}).shape         # broadcast axes first
(7, 4, 4)
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Iterable, Literal, Mapping, Sequence

import numpy as np
import sympy

from symoro.runtime.cbackend import CompilerNotFoundError
from symoro.runtime.compiled import as_input
from symoro.runtime.values import MissingValueError, names_to_values

if TYPE_CHECKING:
    from symoro.core.model import Model, ModelFunction

__all__ = ["ResultFunction"]

_OUTPUT, _CONSTANT, _INPUT, _EXPRESSION = range(4)


def _variables(inputs: Sequence[str], given: Mapping[str, Any],
               variables: Iterable[str] | None, where: str) -> tuple[str, ...]:
    """The inputs given at each call: ``variables``, or those without a constant value;
    :class:`MissingValueError` for an input that is neither."""
    if variables is None:
        return tuple(n for n in inputs if n not in given)
    wanted = set(variables)
    missing = [n for n in inputs if n not in wanted and n not in given]
    if missing:
        raise MissingValueError(f"{where}: no numeric value for {', '.join(missing)} (pass "
                                "values={...}, e.g. symoro.robots.values(name))")
    return tuple(n for n in inputs if n in wanted)


class ResultFunction:
    """``values -> array shaped like model.result`` (broadcast axes first).

    Parameters
    ----------
    model : Model
    constants : mapping, optional
        Values bound once, by name or symbol (numbers, or arrays that broadcast with the
        inputs of each call).  Keys that are not inputs of the model are ignored, so a whole
        parameter set (``symoro.robots.values(name)``) can be passed.
    variables : iterable of str, optional
        The inputs given at each call.  By default, every input not in ``constants``.  When
        given, ``constants`` must hold every other input (else
        :class:`~symoro.runtime.values.MissingValueError` names them, after ``where``) and
        its values for ``variables`` are ignored.
    where : str, optional
        What the model is, for error messages (default: its name).
    backend : {"numpy", "c", "auto"}
        The compiled model that computes the outputs (:meth:`Model.compile
        <symoro.core.model.Model.compile>`): ``"numpy"`` (the default), ``"c"`` (the C batch
        library; :class:`~symoro.runtime.cbackend.CompilerNotFoundError` without a C
        compiler) or ``"auto"``: C when a C compiler is found (and the library can be built
        in, or loaded from, the cache), else NumPy.  They give the same numbers
        (``benchmarks/bench_backends.py`` compares their speed).

    Notes
    -----
    Calling it with a mapping (or keywords) of the variables' values returns an array of
    shape ``broadcast(values) + model.result.shape`` (over arrays, a view whose entries'
    values along the broadcast axes are contiguous); values for names that are not
    variables are ignored.  Result entries that are neither outputs nor numbers must be
    expressions of the inputs; those that depend on variables are substituted at each call
    and need scalar values (the models symoro builds have none).
    """

    def __init__(self, model: "Model", constants: Mapping[Any, Any] | None = None, *,
                 variables: Iterable[str] | None = None, where: str | None = None,
                 backend: Literal["numpy", "c", "auto"] = "numpy") -> None:
        self.model = model
        self.where = where or model.name
        self.compiled = _compiled(model, backend)
        given = names_to_values(constants)
        inputs = self.compiled.inputs
        self.variables = _variables(inputs, given, variables, self.where)
        self.constants = {n: given[n] for n in inputs if n not in self.variables}
        arguments = self.compiled.arguments
        self._bound = {arguments[n]: as_input(v) for n, v in self.constants.items()}
        self._bound_shape = np.broadcast_shapes(*(np.shape(v) for v in self._bound.values()))
        self.shape = tuple(model.result.shape)
        names = set(self.compiled.outputs), set(self.compiled.inputs)
        self._plan = [self._entry(e, *names) for e in model.result.flat()]

    def _entry(self, entry: sympy.Expr, outputs: set[str], inputs: set[str],
               ) -> tuple[int, Any]:
        if entry.is_Symbol and entry.name in outputs:
            return _OUTPUT, entry.name
        if entry.is_Number:
            return _CONSTANT, float(entry)
        names = {s.name for s in entry.free_symbols}
        if not names <= inputs:
            raise ValueError(f"{self.where}: result entry {entry} is not an output")
        if names <= set(self.constants) and all(np.ndim(self.constants[n]) == 0
                                                for n in names):
            return _CONSTANT, float(entry.xreplace(
                {s: sympy.Float(float(self.constants[s.name])) for s in entry.free_symbols}))
        if entry.is_Symbol:
            return _INPUT, entry.name
        return _EXPRESSION, entry

    # -- evaluation -----------------------------------------------------------------------
    def arguments(self, values: Mapping[Any, Any]) -> dict[str, Any]:
        """The generated function's arguments: the constants and the variables' values."""
        values = names_to_values(values)
        missing = [n for n in self.variables if n not in values]
        if missing:
            raise MissingValueError(f"{self.where}: missing input value(s): "
                                    f"{', '.join(missing)}")
        arguments = dict(self._bound)
        names = self.compiled.arguments
        arguments.update({names[n]: as_input(values[n]) for n in self.variables})
        return arguments

    def outputs(self, values: Mapping[Any, Any] | None = None, /,
                **named: Any) -> dict[str, Any]:
        """The compiled outputs by name (what :meth:`Model.evaluate` returns)."""
        return self.compiled.call(self.arguments({**(values or {}), **named}))

    def __call__(self, values: Mapping[Any, Any] | None = None, /,
                 **named: Any) -> np.ndarray:
        given = {**names_to_values(values), **named}
        arguments = self.arguments(given)
        outputs = self.compiled.call(arguments)
        shape = np.broadcast_shapes(self._bound_shape,
                                    *(np.shape(arguments[self.compiled.arguments[n]])
                                      for n in self.variables))
        # entry-major: each entry's values over the broadcast axes are written contiguously
        # (over N samples, a row of N numbers per entry, zeros left as allocated)
        out = np.zeros((len(self._plan),) + shape)
        for k, (kind, payload) in enumerate(self._plan):
            if kind == _OUTPUT:
                out[k] = outputs[payload]
            elif kind == _CONSTANT:
                if payload:
                    out[k] = payload
            elif kind == _INPUT:
                out[k] = given[payload] if payload in self.variables \
                    else self.constants[payload]
            else:
                out[k] = self._substitute(payload, given)
        return np.moveaxis(out, 0, -1).reshape(shape + self.shape)

    def _substitute(self, entry: sympy.Expr, given: Mapping[str, Any]) -> float:
        values = {**self.constants, **{n: given[n] for n in self.variables}}
        if any(np.ndim(values[s.name]) for s in entry.free_symbols):
            raise ValueError(f"{self.where}: result entry {entry} is not an output and "
                             "cannot be evaluated over arrays")
        return float(entry.xreplace({s: sympy.Float(float(values[s.name]))
                                     for s in entry.free_symbols}))

    def __repr__(self) -> str:
        rows, cols = self.shape
        return (f"<ResultFunction {self.where}({', '.join(self.variables)}) -> "
                f"{rows}x{cols}, {len(self.constants)} constants bound>")


def _compiled(model: "Model", backend: str) -> ModelFunction:
    """The compiled model of ``backend``; ``"auto"``: C, else NumPy when C is not usable."""
    if backend != "auto":  # compile() checks the name
        return model.compile(backend=backend)
    try:
        return model.compile(backend="c")
    except (CompilerNotFoundError, OSError):  # no compiler, or a cache it cannot use
        return model.compile()
