"""The tutorials as an nbgrader course: their cells, the release, the autograder, the leaks.

The autograde test hands in three students' notebooks for every tutorial (split in two
halves, so that ``pytest -n 2`` runs them side by side): the solution notebook, which must
score every point; the release notebook as it is, which must score 0 on every exercise; and
the release notebook with exercise 1 answered (its answer cell copied from the solution),
which must score exactly exercise 1's points, none of the exercises that follow it.
"""

from __future__ import annotations

import ast
import csv
import json
import re
from collections import defaultdict
from pathlib import Path

import pytest

nbformat = pytest.importorskip("nbformat")
pytest.importorskip("nbgrader")

from symoro.notebook.course import (  # noqa: E402
    CourseError,
    assignments,
    grade,
    main,
    release,
    write_course,
)
from tests.notebook.answers import answers, region, said  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
NOTEBOOKS = assignments(ROOT / "notebooks")
HALVES = {"00-03": [p.stem for p in NOTEBOOKS[:4]], "04-07": [p.stem for p in NOTEBOOKS[4:]]}


def _nbgrader(cell) -> dict:
    return cell.metadata.get("nbgrader", {})


def _assigned(solution: str) -> list[str]:
    names = []
    for node in ast.parse(solution).body:
        targets = node.targets if isinstance(node, ast.Assign) else [getattr(node, "target",
                                                                              None)]
        for t in targets:
            names += [n.id for n in (t.elts if isinstance(t, ast.Tuple) else [t])
                      if isinstance(n, ast.Name)]
    return names


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_each_exercise_is_an_answer_cell_then_a_graded_test_cell(path):
    nb = nbformat.read(path, as_version=4)
    cells = nb.cells
    answer_cells = [i for i, c in enumerate(cells) if _nbgrader(c).get("solution")]
    assert answer_cells, "a tutorial without exercises"
    for number, i in enumerate(answer_cells, start=1):
        meta = _nbgrader(cells[i])
        assert meta["grade_id"] == f"ex{number}_answer" and not meta["grade"]
        before = cells[i].source.split("### BEGIN SOLUTION\n")[0]
        # every answer name is defined before the solution: the release's cell still runs
        for name in _assigned(region(cells[i])):
            assert re.search(rf"^{name} = \.\.\.", before, re.M), (path.name, name)
        test = next(c for c in cells[i + 1:] if _nbgrader(c).get("grade"))
        meta = _nbgrader(test)
        assert meta["grade_id"] == f"ex{number}" and meta["locked"] and meta["points"] > 0
        hidden = test.source.split("### BEGIN HIDDEN TESTS\n")[1].split("### END HIDDEN")[0]
        assert "grade(" in hidden
    # the markers only in the cells nbgrader reads them in
    for c in cells:
        if not _nbgrader(c).get("solution"):
            assert "BEGIN SOLUTION" not in c.source
        if not _nbgrader(c).get("grade"):
            assert "HIDDEN TESTS" not in c.source


@pytest.fixture(scope="module")
def course(tmp_path_factory):
    """The whole course released once (nbgrader's generate_assignment)."""
    root = tmp_path_factory.mktemp("course")
    release(ROOT / "notebooks", root)
    return root


def _check_texts(source: str) -> list[str]:
    """The hint= and explain= texts of the checks of a cell (their literal parts)."""
    texts = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Call) and getattr(node.func, "id", "") in (
                "check", "check_form", "grade"):
            for keyword in node.keywords:
                if keyword.arg in ("hint", "explain"):
                    texts += [c.value for c in ast.walk(keyword.value)
                              if isinstance(c, ast.Constant) and isinstance(c.value, str)]
    return texts


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_release_gives_no_answer_away(course, path):
    """No solution line anywhere in the release; no answer of an exercise in a hint or an
    explain= text (but a value its own statement gives), no output, no widget state."""
    released = nbformat.read(course / "release" / path.stem / path.name, as_version=4)
    assert "widgets" not in released.metadata
    for cell in released.cells:
        assert not cell.get("outputs"), "the release is run by the student, not shipped run"
        assert "BEGIN SOLUTION" not in cell.source and "HIDDEN TESTS" not in cell.source
    flat = json.dumps(released, ensure_ascii=False)
    texts = "\n".join(t for c in released.cells if c.cell_type == "code"
                      for t in _check_texts(c.source))
    solution = nbformat.read(path, as_version=4).cells
    statement: list[str] = []          # the markdown since the previous exercise
    leaks = []
    for cell in solution:
        if cell.cell_type == "markdown":
            statement.append(cell.source)
        if not _nbgrader(cell).get("solution"):
            continue
        for line in region(cell).splitlines():
            code = line.split("#")[0].strip()
            if len(code) > 8 and code in flat:
                leaks.append(code)
        given = "\n".join(statement)
        leaks += [v for v in answers(cell) if said(v, texts) and not said(v, given)]
        statement = []
    assert not leaks, f"{path.name}: the release shows {leaks}"


def _submit(course: Path, folder: Path, notebooks: list[Path]) -> None:
    """Three students, one notebook of each tutorial each (see the module's text)."""
    for path in notebooks:
        released = course / "release" / path.stem / path.name
        for student in ("solution", "blank", "first"):
            (folder / student).mkdir(parents=True, exist_ok=True)
        (folder / "solution" / path.name).write_bytes(path.read_bytes())
        (folder / "blank" / path.name).write_bytes(released.read_bytes())
        answers = {_nbgrader(c)["grade_id"]: c.source
                   for c in nbformat.read(path, as_version=4).cells
                   if _nbgrader(c).get("solution")}
        nb = nbformat.read(released, as_version=4)
        for cell in nb.cells:
            if _nbgrader(cell).get("grade_id") == "ex1_answer":
                cell.source = answers["ex1_answer"]
        nbformat.write(nb, folder / "first" / path.name)


@pytest.mark.parametrize("half", HALVES, ids=str)
def test_autograde_scores_the_answers_and_only_them(tmp_path, half):
    course = tmp_path / "course"
    notebooks = tmp_path / "notebooks"
    notebooks.mkdir()
    for name in HALVES[half]:
        (notebooks / f"{name}.ipynb").write_bytes((ROOT / "notebooks" / f"{name}.ipynb")
                                                  .read_bytes())
    release(notebooks, course)
    _submit(course, tmp_path / "submissions", assignments(notebooks))
    table = grade(tmp_path / "submissions", course, notebooks)
    points: dict[tuple[str, str], dict[str, tuple[float, float]]] = defaultdict(dict)
    with table.open(encoding="utf-8") as rows:
        for row in csv.DictReader(rows):
            points[row["student"], row["assignment"]][row["exercise"]] = (
                float(row["points"]), float(row["max_points"]))
    for name in HALVES[half]:
        solution, blank = points["solution", name], points["blank", name]
        first = points["first", name]
        assert solution and set(solution) == set(blank) == set(first)
        assert all(p == most > 0 for p, most in solution.values()), (name, solution)
        assert all(p == 0 for p, _ in blank.values()), (name, blank)
        assert first["ex1"][0] == first["ex1"][1], (name, first)
        assert all(p == 0 for e, (p, _) in first.items() if e != "ex1"), (name, first)
        feedback = course / "feedback" / "first" / name / f"{name}.html"
        assert feedback.is_file() and "ex1" in feedback.read_text(encoding="utf-8")


def test_course_errors_name_what_is_missing(tmp_path, capsys):
    with pytest.raises(CourseError, match="no tutorial notebook"):
        write_course(tmp_path, tmp_path / "course")
    with pytest.raises(CourseError, match="no notebook 99_none"):
        release(ROOT / "notebooks", tmp_path / "course", ["99_none"])
    with pytest.raises(CourseError, match="no such directory"):
        grade(tmp_path / "nobody", tmp_path / "course", ROOT / "notebooks")
    assert main(["grade", str(tmp_path / "nobody"), str(tmp_path / "course")]) == 2
    assert "no such directory" in capsys.readouterr().err
