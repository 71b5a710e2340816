"""The runtime: printed models turned into callables (above the printers, below the models).

- :mod:`.compiled` — :class:`CompiledModel`, the printed Python module loaded from memory;
  :meth:`Model.compile() <symoro.core.model.Model.compile>` builds it once per model;
- :mod:`.cbackend` — :class:`CBatchModel`, the model's C and a loop over states in a shared
  library built once (cached by the hash of its source, checked before loading) and called
  through ctypes: ``model.compile(backend="c")``;
- :mod:`.result` — :class:`ResultFunction`, inputs -> the array of ``model.result``
  (broadcast axes first), constant parameters bound once;
- :mod:`.values` — :func:`number` (a parameter as a float) and :class:`MissingValueError`.

Importing this package provides ``compile.numpy``, ``compile.c`` and ``compile.result`` to
:class:`~symoro.core.model.Model` through :mod:`symoro.services`.

>>> import symoro as sm
>>> from symoro.runtime import ResultFunction
>>> robot = sm.robots.load("planar2r")
>>> T = ResultFunction(sm.fast_dgm(robot), sm.robots.values("planar2r"))
>>> T({"th1": 0.0, "th2": 0.0}).shape
(4, 4)
"""

from symoro import services
from symoro.runtime.cbackend import CBatchModel, CompilerError, CompilerNotFoundError, compile_c
from symoro.runtime.compiled import CompiledModel, compile_model
from symoro.runtime.result import ResultFunction
from symoro.runtime.values import MissingValueError, number

__all__ = ["CompiledModel", "compile_model", "CBatchModel", "CompilerError",
           "CompilerNotFoundError", "ResultFunction", "MissingValueError", "number"]

services.provide("compile.numpy")(compile_model)
services.provide("compile.c")(compile_c)
services.provide("compile.result")(ResultFunction)
