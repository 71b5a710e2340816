"""Numeric callables from models: the generated Python module, loaded.

The source comes from :func:`symoro.codegen.python.print_model`, built from SymPy trees whose
symbol names are identifiers (checked by :func:`symoro.codegen.names.safe_name`): no user
text reaches it.  Loading it through :mod:`importlib` means the code users export is the very
code every test runs.
"""

from __future__ import annotations

import importlib.util
import itertools
import tempfile
from pathlib import Path
from typing import TYPE_CHECKING, Any, Callable

import numpy as np

from symoro.codegen import python
from symoro.codegen.names import safe_name

if TYPE_CHECKING:
    from symoro.core.model import Model

__all__ = ["load_python"]

_counter = itertools.count()


def load_python(model: "Model") -> Callable[..., dict[str, Any]]:
    """Compile ``model`` to a NumPy function ``f(**inputs) -> {output: value}``."""
    source = python.print_model(model)
    module_name = f"_symoro_generated_{next(_counter)}"
    with tempfile.TemporaryDirectory(prefix="symoro-") as folder:
        path = Path(folder) / f"{module_name}.py"
        path.write_text(source)
        spec = importlib.util.spec_from_file_location(module_name, path)
        assert spec is not None and spec.loader is not None
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
    generated = getattr(module, python.function_name(model))
    names = {s.name: safe_name(s.name) for s in model.inputs}

    def evaluate(**values: Any) -> dict[str, Any]:
        missing = [n for n in names if n not in values]
        if missing:
            raise KeyError(f"{model.name}: missing input value(s): {', '.join(missing)}")
        arguments = {names[n]: np.asarray(values[n], dtype=float) if np.ndim(values[n])
                     else float(values[n]) for n in names}
        return generated(**arguments)

    evaluate.__name__ = python.function_name(model)
    evaluate.__doc__ = module.__doc__
    return evaluate
