"""Deprecated: moved to :mod:`symoro.parameters.base`, :mod:`symoro.parameters.report` (the
parameters layer); its names still work for one release, with a DeprecationWarning."""

from __future__ import annotations

from symoro.deprecation import moved
from symoro.parameters import base, report

__all__: list[str] = []

__getattr__ = moved("symoro.identification.base_params", {
    base: ["base_parameters", "base_robot"],
    report: ["BaseParameters", "Step"],
})
