"""Deprecated: moved to :mod:`symoro.identification.states` (a name that says what is inside
and is not confused with :mod:`symoro.numeric`); its names still work for one release, with a
DeprecationWarning."""

from __future__ import annotations

from symoro.deprecation import moved
from symoro.identification import states

__all__: list[str] = []

__getattr__ = moved("symoro.identification.numeric", {states: ["random_states"]})
