"""The tutorials as an nbgrader course: the student versions released, submissions graded.

The notebooks of ``notebooks/`` are already in nbgrader's format, so that a teacher can also
copy them into an nbgrader course of their own as they are: each exercise is an answer cell
(``"solution": true``), the answer between ``### BEGIN SOLUTION`` and ``### END SOLUTION``
after one placeholder line per answer name (``tip_x = ...``), followed by its self-check
cell, a locked autograded test cell with points whose ``### BEGIN HIDDEN TESTS`` region calls
:func:`~symoro.notebook.exercises.grade` on what the visible
:func:`~symoro.notebook.exercises.check` judged (the same verdict), or on more.

:func:`release` (``make release``) writes an nbgrader course directory::

    course/
        nbgrader_config.py          the stub, the timeouts (CONFIG below)
        source/NN_name/NN_name.ipynb
        release/NN_name/NN_name.ipynb   written by nbgrader's generate_assignment
        gradebook.db

and the release notebooks are the student versions: the solutions replaced by nbgrader's
stub (the placeholder lines stay, so an unanswered exercise says "not yet" and every later
cell runs), the hidden tests removed, the outputs cleared.  :func:`grade` (``make grade
SUBMISSIONS=dir``) runs nbgrader's ``autograde`` on the submitted notebooks —
``dir/<student>/NN_name.ipynb`` or nbgrader's own ``dir/<student>/NN_name/NN_name.ipynb`` —
then ``generate_feedback``, and writes ``course/grades.csv``: one row per student and
exercise, with its points and its maximum.  nbgrader is the ``course`` extra of the package
(``pip install "symoro[course]"``).

``python -m symoro.notebook.course release [NOTEBOOKS] [COURSE]`` and ``python -m
symoro.notebook.course grade SUBMISSIONS [COURSE]`` are the same from a shell.

Examples
--------
>>> print(CONFIG.splitlines()[0])
# The nbgrader configuration of the symoro course (written by symoro.notebook.course).
"""

from __future__ import annotations

import argparse
import copy
import csv
import os
import re
import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Sequence

from symoro.notebook.student import without_widget_state

__all__ = ["CONFIG", "CODE_STUB", "TEXT_STUB", "CourseError", "Score", "assignments",
           "student_version", "write_course", "release",
           "grade", "scores", "main"]

#: ``nbgrader_config.py`` of the course.  The stub keeps the cell runnable (the placeholder
#: line above it defines the answer's name); a cell may run minutes on a slow machine.
CODE_STUB = "# your answer: in place of the ... above"
TEXT_STUB = "*Your answer here.*"
CONFIG = f'''\
# The nbgrader configuration of the symoro course (written by symoro.notebook.course).
c = get_config()  # noqa: F821 (nbgrader's config loader defines it)
c.CourseDirectory.course_id = "symoro"
c.ClearSolutions.code_stub = {{"python": "{CODE_STUB}"}}
c.ClearSolutions.text_stub = "{TEXT_STUB}"
c.Execute.timeout = 600
c.Execute.interrupt_on_timeout = True
'''

_NAME = re.compile(r"^\d\d_[A-Za-z0-9_]+$")


class CourseError(RuntimeError):
    """A course that cannot be written or graded (nbgrader missing, a step that failed)."""


@dataclass(frozen=True)
class Score:
    """The points of one student on one exercise (one graded cell)."""

    student: str
    assignment: str
    exercise: str
    points: float
    max_points: float


def assignments(notebooks: Path) -> list[Path]:
    """The tutorial notebooks ``NN_name.ipynb`` of a directory, in order: one assignment each.

    >>> [p.stem for p in assignments(Path("notebooks"))][:2]
    ['00_quickstart', '01_describe_a_robot']
    """
    return sorted(p for p in Path(notebooks).glob("*.ipynb") if _NAME.match(p.stem))


def write_course(notebooks: Path, course: Path) -> list[str]:
    """Write ``course/nbgrader_config.py`` and ``course/source/NN_name/NN_name.ipynb``.

    Returns the assignment names.  An existing course directory is updated (its gradebook,
    releases and submissions are kept).
    """
    found = assignments(notebooks)
    if not found:
        raise CourseError(f"{notebooks}: no tutorial notebook NN_name.ipynb")
    course = Path(course)
    course.mkdir(parents=True, exist_ok=True)
    (course / "nbgrader_config.py").write_text(CONFIG, encoding="utf-8")
    for path in found:
        target = course / "source" / path.stem
        target.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(path, target / path.name)
    return [p.stem for p in found]


def student_version(notebook: Any) -> Any:
    """The release version of one ``nbformat`` notebook, in memory: what ``generate_assignment``
    writes (nbgrader's own preprocessors: solutions stubbed, hidden tests and outputs
    cleared), without a course directory."""
    _require_nbgrader()
    from nbgrader.preprocessors import ClearHiddenTests, ClearOutput, ClearSolutions

    student = copy.deepcopy(notebook)
    resources: dict[str, Any] = {}
    for step in (ClearSolutions(code_stub={"python": CODE_STUB}, text_stub=TEXT_STUB),
                 ClearHiddenTests(), ClearOutput()):
        student, resources = step.preprocess(student, resources)
    without_widget_state(student)
    return student


def _require_nbgrader() -> None:
    try:
        import nbgrader  # noqa: F401  (only to say how to install it)
    except ImportError:
        raise CourseError('the course needs nbgrader: pip install "symoro[course]"') from None


def _nbgrader(course: Path, *args: str) -> None:
    """Run one nbgrader command in the course directory; its output goes to the caller's."""
    _require_nbgrader()
    # nbgrader runs the alembic and jupyter commands of its own environment by name
    path = os.pathsep.join([str(Path(sys.executable).parent), os.environ.get("PATH", "")])
    done = subprocess.run([sys.executable, "-m", "nbgrader", *args], cwd=course,
                          env={**os.environ, "PATH": path}, stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, text=True)
    if done.returncode != 0:
        raise CourseError(f"nbgrader {' '.join(args)} failed in {course}:\n{done.stdout}")


def release(notebooks: Path = Path("notebooks"), course: Path = Path("course"),
            names: Sequence[str] | None = None) -> Path:
    """Write the course and its student versions (nbgrader's ``generate_assignment``).

    Parameters
    ----------
    notebooks : Path
        The directory of the solution notebooks.
    course : Path
        The course directory to write.
    names : sequence of str, optional
        Only these assignments (``"00_quickstart"``…); by default all.

    Returns
    -------
    Path
        ``course/release``: one ``NN_name/NN_name.ipynb`` per assignment.
    """
    course = Path(course).resolve()
    written = write_course(notebooks, course)
    unknown = sorted(set(names or ()) - set(written))
    if unknown:
        raise CourseError(f"{notebooks}: no notebook {', '.join(unknown)}.ipynb")
    for name in names or ["*"]:    # one nbgrader run for all: it starts in seconds
        _nbgrader(course, "generate_assignment", name, "--force")
    return course / "release"


def _collect(submissions: Path, course: Path, names: Sequence[str]) -> set[str]:
    """Copy ``<student>/NN_name.ipynb`` (or ``<student>/NN_name/NN_name.ipynb``) into
    ``course/submitted/<student>/NN_name/``; returns the assignments that were submitted."""
    if not Path(submissions).is_dir():
        raise CourseError(f"{submissions}: no such directory of submissions")
    submitted: set[str] = set()
    for student in sorted(p for p in Path(submissions).iterdir() if p.is_dir()):
        for name in names:
            for path in (student / f"{name}.ipynb", student / name / f"{name}.ipynb"):
                if path.is_file():
                    target = course / "submitted" / student.name / name
                    target.mkdir(parents=True, exist_ok=True)
                    shutil.copyfile(path, target / f"{name}.ipynb")
                    submitted.add(name)
                    break
    return submitted


def grade(submissions: Path, course: Path = Path("course"),
          notebooks: Path = Path("notebooks")) -> Path:
    """Autograde submitted notebooks, write their feedback and ``course/grades.csv``.

    The course is (re)written and its assignments generated first, so that grading needs
    only the solution notebooks and the submissions.

    Returns
    -------
    Path
        ``course/grades.csv``: ``student, assignment, exercise, points, max_points``.
    """
    course = Path(course).resolve()
    names = write_course(notebooks, course)
    if not _collect(submissions, course, names):
        raise CourseError(f"{submissions}: no submitted notebook <student>/NN_name.ipynb")
    for step in ("generate_assignment", "autograde", "generate_feedback"):
        _nbgrader(course, step, "*", "--force")
    table = course / "grades.csv"
    with table.open("w", newline="", encoding="utf-8") as out:
        writer = csv.writer(out)
        writer.writerow(["student", "assignment", "exercise", "points", "max_points"])
        for s in scores(course):
            writer.writerow([s.student, s.assignment, s.exercise, s.points, s.max_points])
    return table


def scores(course: Path) -> list[Score]:
    """Every autograded score in the course's gradebook, by student, assignment, exercise."""
    from nbgrader.api import Gradebook, MissingEntry

    found: list[Score] = []
    with Gradebook(f"sqlite:///{Path(course).resolve() / 'gradebook.db'}") as book:
        for student in sorted(s.id for s in book.students):
            for assignment in sorted(a.name for a in book.assignments):
                for notebook in book.find_assignment(assignment).notebooks:
                    for cell in sorted(notebook.grade_cells, key=lambda c: c.name):
                        try:
                            g = book.find_grade(cell.name, notebook.name, assignment, student)
                        except MissingEntry:   # this student did not submit it
                            continue
                        found.append(Score(student, assignment, cell.name,
                                           float(g.score), float(g.max_score)))
    return found


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m symoro.notebook.course release|grade …``."""
    parser = argparse.ArgumentParser(prog="python -m symoro.notebook.course",
                                     description=__doc__.split("\n")[0])
    commands = parser.add_subparsers(dest="command", required=True)
    out = commands.add_parser("release", help="write the course and its student versions")
    out.add_argument("notebooks", nargs="?", default="notebooks", type=Path)
    out.add_argument("course", nargs="?", default="course", type=Path)
    marks = commands.add_parser("grade", help="autograde submissions, write grades.csv")
    marks.add_argument("submissions", type=Path)
    marks.add_argument("course", nargs="?", default="course", type=Path)
    marks.add_argument("--notebooks", default="notebooks", type=Path)
    args = parser.parse_args(argv)
    try:
        if args.command == "release":
            print(f"student versions in {release(args.notebooks, args.course)}")
        else:
            print(f"points in {grade(args.submissions, args.course, args.notebooks)}, "
                  f"feedback in {args.course / 'feedback'}")
    except (CourseError, OSError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
