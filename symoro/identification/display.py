"""Deprecated: moved to :mod:`symoro.parameters.report` (the
parameters layer); its names still work for one release, with a DeprecationWarning."""

from __future__ import annotations

from symoro.deprecation import moved
from symoro.parameters import report

__all__: list[str] = []

__getattr__ = moved("symoro.identification.display", {
    report: ["base_text", "base_latex", "base_html"],
})
