"""A student's first exercise in JupyterLab, on the version they are handed (issue 19).

The student version of notebook 00 — nbgrader's release, made by nbgrader's own
preprocessors (:func:`symoro.notebook.course.student_version`) — is opened in JupyterLab;
the answer of Exercise 1 is typed into its answer cell with the keyboard, under the
placeholder line, as a student would; then *Run All*: no cell raises, Exercise 1's
self-check says "✔ right" and Exercise 2's, left blank, "✘ not yet".  The first run, before
typing, says "not yet" for both.  Screenshot: ``00_student_flow.png`` in the artifacts.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.browser.lab import (
    ARTIFACTS,
    CLOSE,
    DONE,
    ERRORS,
    PANEL,
    RUN_ALL,
    chromium_page,
    goto_notebook,
    jupyterlab,
)

nbformat = pytest.importorskip("nbformat")
pytest.importorskip("nbgrader")

from symoro.notebook.course import student_version  # noqa: E402
from symoro.notebook.exercises import NOT_YET, RIGHT  # noqa: E402

pytestmark = pytest.mark.browser

ROOT = Path(__file__).resolve().parents[2]
NAME = "00_quickstart.ipynb"

# The text of a cell's stream outputs.
_OUTPUT = """([name, index]) => {
  const panel = (%s)(name);
  return panel.content.widgets[index].model.outputs.toJSON()
    .filter(o => o.output_type === 'stream').map(o => [].concat(o.text).join('')).join('');
}""" % PANEL

# Bring a cell into view and mark it, so that the page can click into its editor.
_MARK = """async ([name, index]) => {
  const panel = (%s)(name);
  panel.content.activeCellIndex = index;
  await panel.content.scrollToItem(index, 'center');
  panel.content.widgets[index].node.setAttribute('data-symoro-cell', String(index));
}""" % PANEL


def _cells(notebook) -> dict[str, int]:
    return {c.metadata["nbgrader"]["grade_id"]: i for i, c in enumerate(notebook.cells)
            if "nbgrader" in c.metadata}


def _run_all(page) -> None:
    page.evaluate(RUN_ALL, NAME)
    page.wait_for_function(DONE, arg=NAME, timeout=180_000, polling=500)
    assert page.evaluate(ERRORS, NAME) == []


def test_fill_an_answer_run_all_and_see_it_right(chromium, tmp_path):
    released = student_version(nbformat.read(ROOT / "notebooks" / NAME, as_version=4))
    cells = _cells(released)
    folder = tmp_path / "handed-out"
    folder.mkdir()
    nbformat.write(released, folder / NAME)
    (tmp_path / "lab").mkdir()
    with jupyterlab(tmp_path / "lab", [folder / NAME], "jupyterlab-student.log") as (url, token), \
            chromium_page(chromium, tmp_path / "chromium") as page:
        goto_notebook(page, url, token, NAME)
        _run_all(page)
        assert page.evaluate(_OUTPUT, [NAME, cells["ex1"]]).startswith(NOT_YET)
        assert page.evaluate(_OUTPUT, [NAME, cells["ex2"]]).startswith(NOT_YET)

        answer = cells["ex1_answer"]
        page.evaluate(_MARK, [NAME, answer])
        editor = page.locator(f'[data-symoro-cell="{answer}"] .cm-content')
        editor.click()
        page.keyboard.press("Control+End")
        page.keyboard.press("Enter")
        page.keyboard.type("largest_gravity_joint = 2")
        page.keyboard.press("Escape")
        _run_all(page)
        assert page.evaluate(_OUTPUT, [NAME, cells["ex1"]]).startswith(RIGHT)
        assert page.evaluate(_OUTPUT, [NAME, cells["ex2"]]).startswith(NOT_YET)
        page.evaluate(_MARK, [NAME, cells["ex1"]])
        ARTIFACTS.mkdir(parents=True, exist_ok=True)
        page.locator(f'[data-symoro-cell="{cells["ex1"]}"]').screenshot(
            path=str(ARTIFACTS / "00_student_flow.png"))
        page.evaluate(CLOSE, NAME)
