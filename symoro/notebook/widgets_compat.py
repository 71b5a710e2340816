"""ipywidgets 7 and 8 behind one set of names: Colab ships ipywidgets 7.7, JupyterLab 4 uses 8.

The widgets of this package are written for ipywidgets 8; what 7 spells differently is here,
once:

- the styles of the text widgets (8: ``TextStyle``, ``HTMLStyle``; 7: ``DescriptionStyle``);
- the titles of a :class:`~ipywidgets.Tab` (8: the ``titles`` trait; 7: ``set_title``);
- what a :class:`~ipywidgets.FileUpload` holds (8: a tuple of ``{"name", "content"…}``; 7: a
  dict ``name -> {"metadata", "content"}``);
- how a widget is displayed (8: ``_repr_mimebundle_``; 7: ``_ipython_display_``), so that
  :class:`Snapshot` adds the same static HTML to the output with either.

Examples
--------
>>> tabs = tab([widgets.HTML("a"), widgets.HTML("b")], ("A", "B"))
>>> len(tabs.children), tabs.selected_index
(2, 0)
>>> uploaded({"robot.par": {"metadata": {"name": "robot.par"}, "content": b"x"}})
[{'name': 'robot.par', 'content': b'x'}]
"""

from __future__ import annotations

from typing import Any, Sequence

import ipywidgets as widgets

try:   # ipywidgets 8
    from ipywidgets.widgets.widget_string import HTMLStyle, TextStyle
except ImportError:   # ipywidgets 7: one style for every widget with a description
    from ipywidgets.widgets.widget_description import DescriptionStyle as HTMLStyle
    from ipywidgets.widgets.widget_description import DescriptionStyle as TextStyle

__all__ = ["MAJOR", "HTMLStyle", "TextStyle", "Snapshot", "tab", "uploaded",
           "forget_upload"]

#: The major version of the installed ipywidgets.
MAJOR = int(widgets.__version__.split(".")[0])


def tab(children: Sequence[widgets.Widget], titles: Sequence[str]) -> widgets.Tab:
    """A Tab of ``children`` with ``titles``, its first page selected."""
    if MAJOR >= 8:
        return widgets.Tab(children=tuple(children), titles=tuple(titles), selected_index=0)
    tabs = widgets.Tab(children=tuple(children), selected_index=0)
    for index, title in enumerate(titles):
        tabs.set_title(index, title)
    return tabs


def uploaded(value: Any) -> list[dict[str, Any]]:
    """The files of a FileUpload's value, each ``{"name": ..., "content": bytes-like}``."""
    if isinstance(value, dict):      # ipywidgets 7
        return [{"name": item.get("metadata", {}).get("name", name),
                 "content": item["content"]} for name, item in value.items()]
    return [dict(item) for item in value or ()]


def forget_upload(upload: widgets.FileUpload, item: dict[str, Any]) -> None:
    """Drop the bytes an upload holds but keep its file (ipywidgets 8: the button's counter
    then reads 1, and the same file uploaded again is read again); ipywidgets 7 keeps them."""
    if MAJOR >= 8:
        upload.value = ({**item, "content": memoryview(b"")},)


class Snapshot:
    """Mixin of a widget whose output also holds a static HTML snapshot (``snapshot_html``):
    what a notebook saved without widget state shows untrusted or without a kernel."""

    def snapshot_html(self) -> str:
        raise NotImplementedError

    def _repr_mimebundle_(self, **kwargs: Any) -> Any:
        bundle = super()._repr_mimebundle_(**kwargs)  # type: ignore[misc]
        if isinstance(bundle, dict):
            bundle["text/html"] = self.snapshot_html()
        return bundle

    if MAJOR < 8:
        def _ipython_display_(self, **kwargs: Any) -> None:
            from IPython.display import display

            display({"text/plain": repr(self), "text/html": self.snapshot_html(),
                     "application/vnd.jupyter.widget-view+json": {
                         "version_major": 2, "version_minor": 0,
                         "model_id": self.model_id}},  # type: ignore[attr-defined]
                    raw=True)
