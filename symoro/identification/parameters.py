"""Deprecated: moved to :mod:`symoro.parameters.standard` (the
parameters layer); its names still work for one release, with a DeprecationWarning."""

from __future__ import annotations

from symoro.deprecation import moved
from symoro.parameters import standard

__all__: list[str] = []

__getattr__ = moved("symoro.identification.parameters", {
    standard: ["INERTIAL", "JOINT_PARAMETERS", "Parameter", "standard_parameters",
        "parameter_robot", "without_wrench", "check_identifiable_robot"],
})
