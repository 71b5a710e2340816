"""Deprecated: moved to :mod:`symoro.runtime.values` (the runtime layer); its names still
work for one release, with a DeprecationWarning."""

from __future__ import annotations

from symoro.deprecation import moved
from symoro.runtime import values

__all__: list[str] = []

__getattr__ = moved("symoro.numeric.values", {
    values: ["MissingValueError", "names_to_values", "number"],
})
