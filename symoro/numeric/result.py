"""Deprecated: moved to :mod:`symoro.runtime.result` (the runtime layer); its names still
work for one release, with a DeprecationWarning."""

from __future__ import annotations

from symoro.deprecation import moved
from symoro.runtime import result

__all__: list[str] = []

__getattr__ = moved("symoro.numeric.result", {
    result: ["ResultFunction"],
})
