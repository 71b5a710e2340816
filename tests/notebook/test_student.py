"""The student versions of the tutorials (nbgrader's release, ``make release``), executed.

One test per tutorial (so ``pytest -n 2`` spreads them): the notebook's student version is
made in memory by nbgrader's own preprocessors
(:func:`symoro.notebook.course.student_version`), then run cell by cell in one kernel.
Every self-check cell must print
"✘ not yet" once per ``check(...)`` call and nothing must raise.  Right after it, the cells
from the first answer cell since the previous self-check to this self-check are run again in
the same kernel, each answer cell in its solution version: the self-check must now say
"✔ right" for every call.  The answer cells are then run again in their student version, so
the answers are blank again for the rest of the notebook (what other cells did with the
solution stays: notebook 07's editor keeps the table the solution typed in).
"""

from __future__ import annotations

import ast
import os
from pathlib import Path

import pytest

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")
pytest.importorskip("nbgrader")

from symoro.notebook.course import student_version  # noqa: E402
from symoro.notebook.exercises import NOT_YET, RIGHT  # noqa: E402
from symoro.notebook.student import BEGIN, END, solution_blocks  # noqa: E402
from tests.notebook.answers import answers, said  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
NOTEBOOKS = sorted((ROOT / "notebooks").glob("[0-9][0-9]_*.ipynb"))
TIMEOUT = 300          # seconds per cell: a bound for a hung kernel, not a speed test


def _check_calls(source: str) -> list[ast.Call]:
    """The ``check(...)`` calls of a cell."""
    try:
        tree = ast.parse(source)
    except SyntaxError:          # IPython magics: not a self-check cell
        return []
    return [node for node in ast.walk(tree) if isinstance(node, ast.Call)
            and isinstance(node.func, ast.Name) and node.func.id == "check"]


def _text(cell) -> str:
    return "".join(o.get("text", "") for o in cell.outputs if o.output_type == "stream")


def _run(client, source: str, index: int):
    cell = nbformat.v4.new_code_cell(source)
    client.execute_cell(cell, index)
    return cell


def test_the_tutorials_are_found():
    assert len(NOTEBOOKS) >= 7, [p.name for p in NOTEBOOKS]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_two_exercises_with_hints(path):
    notebook = nbformat.read(path, as_version=4)
    code = [c.source for c in notebook.cells if c.cell_type == "code"]
    blocks = [b for source in code for b in solution_blocks(source)]
    calls = [call for source in code for call in _check_calls(source)]
    assert len(blocks) >= 2 and len(calls) >= 2, (len(blocks), len(calls))
    for call in calls:
        hints = [k.value for k in call.keywords if k.arg == "hint"]
        assert hints and not (isinstance(hints[0], ast.Constant) and not hints[0].value), \
            ast.unparse(call)


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_student_notebook_runs_blank_and_right_with_the_solution(path, monkeypatch):
    solution = nbformat.read(path, as_version=4)
    student = student_version(solution)
    assert len(student.cells) == len(solution.cells)
    assert not any(line.strip() in (BEGIN, END) for c in student.cells
                   for line in c.source.splitlines())
    assert not any(c.get("outputs") for c in student.cells if c.cell_type == "code")

    # the kernel imports this checkout's symoro, whatever the venv's editable install says
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join(
        [str(ROOT), *filter(None, [os.environ.get("PYTHONPATH")])]))
    client = nbclient.NotebookClient(student, timeout=TIMEOUT, kernel_name="python3",
                                     resources={"metadata": {"path": str(path.parent)}})
    checked = 0
    with client.setup_kernel():
        first = None                # the first cell with a solution since the last self-check
        for index, cell in enumerate(student.cells):
            if cell.cell_type != "code":
                continue
            client.execute_cell(cell, index)        # raises on any error in the cell
            if first is None and solution_blocks(solution.cells[index].source):
                first = index
            calls = len(_check_calls(cell.source))
            if not calls:
                continue
            blank = _text(cell)
            assert blank.count(NOT_YET) == calls and RIGHT not in blank, (index, blank)
            assert first is not None, f"cell {index}: a self-check with no answer before it"
            # the solution cells inserted back: the cells from the first answer to this
            # self-check run again, each answer cell in its solution version, and the
            # self-check with its hidden tests (which raise unless the answer is right)
            code = [k for k in range(first, index + 1) if student.cells[k].cell_type == "code"]
            for k in code:
                again = _run(client, solution.cells[k].source, k)
            text = _text(again)
            assert text.count(RIGHT) == calls and NOT_YET not in text, (index, text)
            # "✔ right" gives away no answer of another exercise
            others = [v for k, c in enumerate(solution.cells) if not first <= k <= index
                      and solution_blocks(c.source) for v in answers(c)]
            assert not [v for v in others if said(v, text)], (index, text)
            for k in code[:-1]:                     # and the student's blanks again
                if solution_blocks(solution.cells[k].source):
                    _run(client, student.cells[k].source, k)
            first = None
            checked += calls
    assert checked >= 2


# -- saved widget state (issue 19, item 5) ---------------------------------------------------

def test_no_shipped_or_student_notebook_keeps_widget_state():
    """The widgets' saved state held the answers typed into an editor (the SCARA table of
    07) and most of 01's bytes: neither the tutorials nor their student versions keep it."""
    from symoro.notebook.student import without_widget_state

    for path in NOTEBOOKS:
        notebook = nbformat.read(path, as_version=4)
        assert "widgets" not in notebook.metadata, path.name
        notebook.metadata["widgets"] = {"application/vnd.jupyter.widget-state+json": {}}
        assert "widgets" not in student_version(notebook).metadata
        assert without_widget_state(notebook) and not without_widget_state(notebook)


def test_a_saved_editor_or_menu_shows_an_html_snapshot():
    """Opened untrusted or without a kernel, a saved editor shows its robot's tables and a
    saved menu the model it showed (HTML beside the widget view in the output)."""
    path = ROOT / "notebooks" / "01_describe_a_robot.ipynb"
    kinds = []
    for cell in nbformat.read(path, as_version=4).cells:
        for output in cell.get("outputs", []):
            data = output.get("data", {})
            if "application/vnd.jupyter.widget-view+json" in data and "text/html" in data:
                html = data["text/html"]
                kinds += [kind for kind in ("editor", "menu") if f"symoro-{kind}-snapshot" in html]
    assert "editor" in kinds and "menu" in kinds
