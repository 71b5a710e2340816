"""A model's printed Python module, loaded as a callable without writing a file.

:meth:`symoro.core.model.Model.compile` returns a :class:`CompiledModel`, built once per model
and kept on it.  The code that runs is exactly the module :meth:`~symoro.core.model.Model.
to_python` prints (the one users export), compiled from memory under a file name of its own,
so tracebacks and :func:`inspect.getsource` show its lines.  That source is generated from
SymPy trees whose symbol names are identifiers made safe by
:func:`symoro.codegen.names.rename_map`: no text a user typed is ever compiled.

Examples
--------
>>> import sympy
>>> from symoro.core.equations import EquationSystem
>>> a, b = sympy.symbols("a b", real=True)
>>> es = EquationSystem()
>>> y = es.output("Y", a * b + 1)
>>> f = compile_model(es.model("demo", sympy.Matrix([y])))
>>> f(a=2.0, b=3.0)
{'Y': 7.0}
>>> f.inputs, f.outputs
(('a', 'b'), ('Y',))
>>> "def demo(a, b):" in f.source
True
"""

from __future__ import annotations

import hashlib
import importlib.abc
import importlib.util
from typing import TYPE_CHECKING, Any, Callable, Mapping

import numpy as np

from symoro.codegen import python
from symoro.codegen.names import rename_map
from symoro.runtime.values import MissingValueError

if TYPE_CHECKING:
    from symoro.core.model import Model

__all__ = ["CompiledModel", "compile_model", "as_input"]


class _SourceLoader(importlib.abc.InspectLoader):
    """Serves one generated module from memory (``get_source`` also feeds tracebacks)."""

    def __init__(self, source: str, filename: str) -> None:
        self.source, self.filename = source, filename

    def get_source(self, fullname: str) -> str:
        return self.source

    def get_code(self, fullname: str) -> Any:
        return compile(self.source, self.filename, "exec", dont_inherit=True)

    def is_package(self, fullname: str) -> bool:
        return False


def _load(source: str, function_name: str) -> tuple[Any, Callable[..., dict[str, Any]]]:
    # the file name carries a digest of the source: tracebacks of two models never mix
    digest = hashlib.sha1(source.encode()).hexdigest()[:12]
    module_name = f"symoro_generated_{function_name}_{digest}"
    loader = _SourceLoader(source, f"symoro-generated/{module_name}.py")
    spec = importlib.util.spec_from_loader(module_name, loader)
    assert spec is not None
    module = importlib.util.module_from_spec(spec)
    loader.exec_module(module)  # not put in sys.modules: nothing global is kept
    return module, getattr(module, function_name)


class CompiledModel:
    """``f(**inputs) -> {output name: value}``: the generated NumPy function of a model.

    Inputs are passed by the names of the model's symbols (``th1``, ``lambda``…), whatever
    the generated code calls them; scalars come back as floats, arrays broadcast.

    Attributes
    ----------
    source : str
        The module :meth:`~symoro.core.model.Model.to_python` prints.
    function : callable
        The generated function itself, taking the safe names of the inputs.
    inputs, outputs : tuple of str
        The names of the model's inputs (natural order) and outputs.
    arguments : dict
        Input name -> the generated function's argument name.
    """

    def __init__(self, model: "Model") -> None:
        self.source = python.print_model(model)
        self.__name__ = python.function_name(model)
        module, self.function = _load(self.source, self.__name__)
        self.__doc__ = module.__doc__
        self.model_name = model.name
        self.inputs = tuple(s.name for s in model.inputs)
        self.outputs = (*(s.name for s in model.outputs), *(name for name, _ in model.constants))
        # the printer's own mapping: two names made safe may need a suffix (if, if_)
        renames = rename_map(set(model.inputs) | model.defined)
        self.arguments = {s.name: renames.get(s, s).name for s in model.inputs}

    def check(self, values: Mapping[str, Any]) -> None:
        """Raise :class:`~symoro.runtime.values.MissingValueError` naming absent inputs."""
        missing = [name for name in self.inputs if name not in values]
        if missing:
            raise MissingValueError(f"{self.model_name}: missing input value(s): "
                                    f"{', '.join(missing)}")

    def call(self, arguments: Mapping[str, Any]) -> dict[str, Any]:
        """The generated function on already converted values, by argument name."""
        return self.function(**arguments)

    def __call__(self, **values: Any) -> dict[str, Any]:
        self.check(values)
        return self.function(**{self.arguments[name]: as_input(values[name])
                                for name in self.inputs})

    def __repr__(self) -> str:
        return (f"<CompiledModel {self.__name__}({', '.join(self.inputs)}) -> "
                f"{len(self.outputs)} outputs>")


def as_input(value: Any) -> Any:
    """A float for a scalar, a float array otherwise (what the generated code expects)."""
    return np.asarray(value, dtype=float) if np.ndim(value) else float(value)


def compile_model(model: "Model") -> CompiledModel:
    """Compile ``model`` (prefer :meth:`Model.compile`, which keeps the result)."""
    return CompiledModel(model)
