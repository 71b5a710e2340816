"""The shipped notebooks as a student first sees them: opened from disk, not run, not trusted.

For each notebook that shows a 3-D scene (a cell calling ``render_static(`` or a viewer's
``.show(``), open it in JupyterLab without running it and without trusting it, stop its
kernel, and check that every scene cell shows a picture: an ``<img>`` with a PNG data URL,
visible, whose decoded image is not uniform.  JupyterLab removes the iframe of an untrusted
HTML output and shows no widget without a kernel: the PNG the viewer saves in the output is
what remains (issue 11, item 2).

``SYMORO_BROWSER_NOTEBOOKS`` points the test at another folder of notebooks (e.g. freshly
executed copies); by default it reads ``notebooks/``.  Screenshots: ``*_saved_scene_*.png``
in the artifacts folder.
"""

from __future__ import annotations

import base64
import json
import os
import re
from pathlib import Path

import pytest

from tests.browser.lab import (
    ARTIFACTS,
    CLOSE,
    NOTEBOOKS,
    PANEL,
    chromium_page,
    goto_notebook,
    jupyterlab,
    pixels,
)

pytestmark = pytest.mark.browser

_SCENE_CALL = re.compile(r"\.render_static\(|(?<!plt)(?<!fig)\.show\(")


def _notebooks() -> list[Path]:
    folder = os.environ.get("SYMORO_BROWSER_NOTEBOOKS")
    if folder:
        return sorted(Path(folder).glob("[0-9][0-9]_*.ipynb"))
    return NOTEBOOKS


def scene_cells(notebook: Path) -> list[int]:
    """Indexes of the cells that display a viewer's scene (static or live)."""
    cells = json.loads(notebook.read_text(encoding="utf-8"))["cells"]
    if not any("RobotViewer(" in "".join(c["source"]) for c in cells):
        return []
    return [i for i, c in enumerate(cells)
            if c["cell_type"] == "code" and _SCENE_CALL.search("".join(c["source"]))]


WITH_SCENES = [n for n in _notebooks() if scene_cells(n)]


def test_some_shipped_notebook_shows_a_scene():
    assert WITH_SCENES, "no notebook calls render_static( or a viewer's .show( any more"


@pytest.fixture(scope="module")
def lab(tmp_path_factory, chromium):
    with jupyterlab(tmp_path_factory.mktemp("lab-saved"), WITH_SCENES,
                    "jupyterlab-saved.log") as server:
        yield server


@pytest.fixture(scope="module")
def page(lab, chromium, tmp_path_factory):
    with chromium_page(chromium, tmp_path_factory.mktemp("chromium-saved")) as page:
        yield page


# Stop the kernel JupyterLab started on opening: the outputs must not need it.
_NO_KERNEL = """async (name) => {
  const panel = (%s)(name);
  await panel.sessionContext.ready;
  await panel.sessionContext.shutdown();
  return panel.content.widgets.filter(c => c.model.type === 'code')
                              .map(c => c.model.trusted);
}""" % PANEL

# Bring cell i into view (JupyterLab renders only the cells near the viewport) and mark it.
_SHOW_CELL = """async ([name, index]) => {
  const panel = (%s)(name);
  const cell = panel.content.widgets[index];
  panel.content.activeCellIndex = index;
  await panel.content.scrollToItem(index, 'center');
  cell.node.setAttribute('data-symoro-cell', String(index));
  return cell.model.outputs.length;
}""" % PANEL


@pytest.mark.parametrize("notebook", [n.name for n in WITH_SCENES])
def test_saved_scene_shows_without_trust_and_kernel(page, lab, notebook):
    url, token = lab
    stem = Path(notebook).stem
    goto_notebook(page, url, token, notebook, kernel=False)
    trusted = page.evaluate(_NO_KERNEL, notebook)
    assert trusted and not any(trusted), "the notebook opened trusted: the test needs it not"
    path = next(n for n in WITH_SCENES if n.name == notebook)
    for index in scene_cells(path):
        outputs = page.evaluate(_SHOW_CELL, [notebook, index])
        assert outputs, f"{notebook} cell {index} was saved without its output: re-execute it"
        cell = page.locator(f'[data-symoro-cell="{index}"]')
        img = cell.locator('.jp-OutputArea-output img[src^="data:image/png;base64,"]').first
        try:
            img.wait_for(state="visible", timeout=20_000)
        except Exception:  # noqa: BLE001 - the screenshot says more than the timeout
            cell.screenshot(path=str(ARTIFACTS / f"{stem}_saved_scene_{index}_missing.png"))
            raise AssertionError(f"{notebook} cell {index}: no PNG picture of the scene is "
                                 "shown (re-execute the notebook with this symoro)") from None
        img.scroll_into_view_if_needed()
        size = img.evaluate("i => [i.naturalWidth, i.naturalHeight, i.clientWidth, "
                            "i.clientHeight]")
        assert min(size) > 100, f"{notebook} cell {index}: picture {size}"
        src = img.get_attribute("src")
        rgb = pixels(base64.b64decode(src.split(",", 1)[1]))
        colours = len({tuple(p) for p in rgb.reshape(-1, 3)[::7]})
        assert colours > 20 and rgb.std() > 5, f"{notebook} cell {index}: a blank picture"
        shot = cell.locator(".jp-OutputArea-output").first
        shot.screenshot(path=str(ARTIFACTS / f"{stem}_saved_scene_{index}.png"))
        assert pixels(img.screenshot()).std() > 5  # what the page shows is not blank either
    page.evaluate(CLOSE, notebook)


# -- the editor and the menu, saved (issue 19, item 5) ----------------------------------------

def _snapshot_cells(notebook: Path) -> list[tuple[int, str]]:
    """(cell index, "editor" or "menu") of the saved outputs with an HTML snapshot."""
    found = []
    for index, cell in enumerate(json.loads(notebook.read_text(encoding="utf-8"))["cells"]):
        for output in cell.get("outputs", []):
            html = "".join(output.get("data", {}).get("text/html", []))
            found += [(index, kind) for kind in ("editor", "menu")
                      if f"symoro-{kind}-snapshot" in html]
    return found


def test_a_saved_editor_and_menu_show_their_snapshot_without_trust_and_kernel(page, lab):
    """Notebook 01 from disk, untrusted, its kernel stopped: the editor shows its tables and
    the menu its equations, not "Loading widget..." or a bare repr."""
    url, token = lab
    notebook = next(n for n in WITH_SCENES if n.name.startswith("01_"))
    cells = _snapshot_cells(notebook)
    assert {kind for _, kind in cells} == {"editor", "menu"}
    goto_notebook(page, url, token, notebook.name, kernel=False)
    trusted = page.evaluate(_NO_KERNEL, notebook.name)
    assert trusted and not any(trusted)
    for index, kind in cells:
        page.evaluate(_SHOW_CELL, [notebook.name, index])
        cell = page.locator(f'[data-symoro-cell="{index}"]')
        snapshot = cell.locator(f".symoro-{kind}-snapshot").first
        snapshot.wait_for(state="visible", timeout=20_000)
        text = snapshot.inner_text()
        assert ("Geometric parameters" if kind == "editor" else "equations") in text
        assert "Loading widget" not in cell.inner_text()
        cell.locator(".jp-OutputArea-output").first.screenshot(
            path=str(ARTIFACTS / f"{notebook.stem}_saved_{kind}_{index}.png"))
    page.evaluate(CLOSE, notebook.name)
