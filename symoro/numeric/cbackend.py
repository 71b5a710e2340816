"""Deprecated: moved to :mod:`symoro.runtime.cbackend` (the runtime layer); its names still
work for one release, with a DeprecationWarning."""

from __future__ import annotations

from symoro.deprecation import moved
from symoro.runtime import cbackend

__all__: list[str] = []

__getattr__ = moved("symoro.numeric.cbackend", {
    cbackend: ["CBatchModel", "CompilerError", "CompilerNotFoundError", "FLAGS",
        "cache_directory", "compile_c", "find_compiler"],
})
