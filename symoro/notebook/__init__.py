"""The Jupyter layer: the parameter-table editor, the model menu, the 3-D viewer and plots
(see the documentation's Tutorials).

- :mod:`.editor` (``RobotEditor``), :mod:`.menu` (``ModelMenu``);
- :mod:`.viewer` (``RobotViewer``, the widget), built on :mod:`.scene` (the meshcat scene, its
  recorder and static page) and :mod:`.server` (the meshcat server process); its numbers come
  from :mod:`symoro.numeric`;
- :mod:`.exercises` (``check``, the friendly self-check of the tutorials' exercises, and
  ``grade``, the graded test that shares its verdict; a robot table judged by its motion in
  :mod:`.same_robot`) and :mod:`.course` (the tutorials as an nbgrader course: ``make
  release``, ``make grade``); :mod:`.student` strips the saved widget state;
- :mod:`.plots` (matplotlib figures); :mod:`.display` re-exports the HTML/LaTeX display, which
  lives with the printers (:mod:`symoro.codegen.html`).

The widgets need the ``notebook`` extra (ipywidgets, meshcat, matplotlib); they are imported
on first use, so that ``import symoro`` stays light.

Examples
--------
>>> import symoro.notebook as nb
>>> sorted(nb.__all__)[:3]
['ModelMenu', 'RobotEditor', 'RobotViewer']
"""

from __future__ import annotations

from typing import Any

__all__ = ["RobotEditor", "ModelMenu", "RobotViewer", "plots", "display", "check", "course"]


def __getattr__(name: str) -> Any:
    # Written out (not importlib) so that the import graph, and import-linter, see them.
    if name == "RobotEditor":
        from .editor import RobotEditor
        return RobotEditor
    if name == "ModelMenu":
        from .menu import ModelMenu
        return ModelMenu
    if name == "RobotViewer":
        try:
            from .viewer import RobotViewer
        except ModuleNotFoundError as error:  # meshcat missing: editor and menu still work
            if (error.name or "symoro").startswith("symoro"):
                raise  # symoro's own module: a bug, not a missing dependency
            return _viewer_missing(error)
        return RobotViewer
    if name == "check":
        from .exercises import check
        return check
    if name == "course":
        import symoro.notebook.course as course
        return course
    if name == "plots":
        import symoro.notebook.plots as plots  # not "from .": that asks this __getattr__
        return plots
    if name == "display":
        import symoro.notebook.display as display
        return display
    raise AttributeError(f"module 'symoro.notebook' has no attribute {name!r}")


def _viewer_missing(error: ModuleNotFoundError) -> type:
    """A stand-in for :class:`RobotViewer` when its dependencies are not installed: the
    import line of a tutorial works, and a viewer cell shows one line that says what to
    install instead of the scene (every method returns the stand-in, so ``viewer.show()``
    or ``viewer.render_static()`` displays that line), never a traceback."""
    # (without meshcat alone the real viewer imports and draws its picture: see .scene)
    note = (f"The 3-D viewer needs {error.name}, which is not installed: "
            "pip install 'symoro[notebook]'")

    class RobotViewer:
        """The 3-D viewer without meshcat: one line saying what to install."""

        def __init__(self, *args: Any, **kwargs: Any) -> None:
            self.note = note

        def __getattr__(self, name: str) -> Any:
            if name.startswith("__"):
                raise AttributeError(name)
            return lambda *args, **kwargs: self

        def __enter__(self) -> "RobotViewer":
            return self

        def __exit__(self, *exc: Any) -> None:
            return None

        def __repr__(self) -> str:
            return self.note

        def _repr_html_(self) -> str:
            return f'<p class="symoro-viewer-missing"><em>{self.note}</em></p>'

    return RobotViewer


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
