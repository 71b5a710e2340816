"""Deprecated: moved to :mod:`symoro.parameters.dependencies` (the
parameters layer); its names still work for one release, with a DeprecationWarning."""

from __future__ import annotations

from symoro.deprecation import moved
from symoro.parameters import dependencies

__all__: list[str] = []

__getattr__ = moved("symoro.identification.dependencies", {
    dependencies: ["canonical", "relations", "Canonical", "PolynomialForms"],
})
