"""The Jupyter layer: the parameter-table editor, the model menu, the 3-D viewer and plots
(see the documentation's Tutorials).

- :mod:`.editor` (``RobotEditor``), :mod:`.menu` (``ModelMenu``);
- :mod:`.viewer` (``RobotViewer``, the widget), built on :mod:`.scene` (the meshcat scene, its
  recorder and static page) and :mod:`.server` (the meshcat server process); its numbers come
  from :mod:`symoro.numeric`;
- :mod:`.exercises` (``check``, the friendly self-check of the tutorials' exercises) and
  :mod:`.student` (the student versions of the tutorials, ``make student``);
- :mod:`.plots` (matplotlib figures); :mod:`.display` re-exports the HTML/LaTeX display, which
  lives with the printers (:mod:`symoro.codegen.html`).

The widgets need the ``notebook`` extra (ipywidgets, meshcat, matplotlib); they are imported
on first use, so that ``import symoro`` stays light.

>>> import symoro.notebook as nb
>>> sorted(nb.__all__)[:3]
['ModelMenu', 'RobotEditor', 'RobotViewer']
"""

from __future__ import annotations

import importlib
from typing import Any

__all__ = ["RobotEditor", "ModelMenu", "RobotViewer", "plots", "display", "check"]

_LAZY = {"RobotEditor": "symoro.notebook.editor", "ModelMenu": "symoro.notebook.menu",
         "RobotViewer": "symoro.notebook.viewer", "plots": "symoro.notebook.plots",
         "display": "symoro.notebook.display", "check": "symoro.notebook.exercises"}


def __getattr__(name: str) -> Any:
    if name not in _LAZY:
        raise AttributeError(f"module 'symoro.notebook' has no attribute {name!r}")
    module = importlib.import_module(_LAZY[name])
    return module if module.__name__.endswith(name) else getattr(module, name)


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
