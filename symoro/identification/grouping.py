"""Deprecated: moved to :mod:`symoro.parameters.grouping` (the
parameters layer); its names still work for one release, with a DeprecationWarning."""

from __future__ import annotations

from symoro.deprecation import moved
from symoro.parameters import grouping

__all__: list[str] = []

__getattr__ = moved("symoro.identification.grouping", {
    grouping: ["body_matrix", "frame_rotation", "frame_position", "is_zero", "clean",
        "INERTIA_FIELDS", "MOMENT_FIELDS", "TOLERANCE"],
})
