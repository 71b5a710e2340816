"""Student versions of the tutorial notebooks: the solutions blanked, the outputs cleared.

The student versions to hand out are now nbgrader's release (:mod:`symoro.notebook.course`,
``make release``), which also removes the hidden tests: :func:`write_students` and
:func:`student_notebook` are deprecated and go in the next release.  What stays is
:func:`without_widget_state` (``make notebooks``).

An exercise's answer is written, in the solution notebook, between two marker lines (the
convention of nbgrader)::

    ### BEGIN SOLUTION
    largest_gravity_joint = 2
    ### END SOLUTION

The rule that makes the student version keeps every name the answer defines, so the cells
after it (the self-check, and the rest of the notebook) still run:

- each top-level assignment of the block becomes ``<target> = ...  # your answer``, one line
  per target: ``a, b = 1, 2`` gives ``a = ...`` and ``b = ...`` (unpacking ``...`` would fail);
  an annotated or augmented assignment gives its target the same way;
- every other statement of the block (and its comments) is dropped; a block with no
  assignment becomes ``...  # your answer``;
- the marker lines go; the indentation of the ``### BEGIN SOLUTION`` line is kept, so a block
  may sit inside an ``if`` or a function;
- in a Markdown cell the lines between the markers become ``*Your answer here.*``;
- every code cell loses its outputs and execution count, and the notebook its saved widget
  state (which holds the widgets' values: the answers typed into an editor).

``python -m symoro.notebook.student [SOURCE_DIR] [OUTPUT_DIR]`` (``make student``) writes
``OUTPUT_DIR/NN_*.ipynb`` for each ``SOURCE_DIR/NN_*.ipynb`` (defaults: ``notebooks`` and
``student``).  Unbalanced markers, or a block that is not valid Python, stop it with an error
naming the notebook, the cell and the line.  ``python -m symoro.notebook.student
--strip-widget-state FILE...`` removes the saved widget state of notebooks in place (``make
notebooks``: a saved editor or menu then shows its HTML snapshot).

>>> print(blank_source("x = 1\\n### BEGIN SOLUTION\\na, b = 2, 3  # why\\nprint(a)\\n"
...                    "### END SOLUTION\\ncheck(a)"))
x = 1
a = ...  # your answer
b = ...  # your answer
check(a)
"""

from __future__ import annotations

import argparse
import ast
import copy
import sys
import textwrap
from pathlib import Path
from typing import Any, Sequence

import nbformat

from symoro.deprecation import warn

__all__ = ["BEGIN", "END", "StudentError", "blank_source", "solution_blocks", "student_notebook",
           "without_widget_state",
           "write_students", "main"]

BEGIN = "### BEGIN SOLUTION"
END = "### END SOLUTION"
BLANK = "...  # your answer"
MARKDOWN_BLANK = "*Your answer here.*"


class StudentError(ValueError):
    """A solution block that cannot be blanked (unbalanced markers, invalid Python)."""


def _targets(target: ast.expr) -> list[str]:
    if isinstance(target, (ast.Tuple, ast.List)):
        return [name for element in target.elts for name in _targets(element)]
    if isinstance(target, ast.Starred):
        return _targets(target.value)
    return [ast.unparse(target)]


def _blank_block(lines: list[str], indent: str, where: str) -> list[str]:
    code = textwrap.dedent("\n".join(lines))
    try:
        tree = ast.parse(code)
    except SyntaxError as exc:
        raise StudentError(f"{where}, line {exc.lineno} of the solution block: "
                           f"not valid Python ({exc.msg})") from None
    names: list[str] = []
    for statement in tree.body:
        if isinstance(statement, ast.Assign):
            for target in statement.targets:
                names += _targets(target)
        elif isinstance(statement, (ast.AnnAssign, ast.AugAssign)):
            names += _targets(statement.target)
    if not names:
        return [indent + BLANK]
    return [f"{indent}{name} = {BLANK}" for name in dict.fromkeys(names)]


def blank_source(source: str, *, markdown: bool = False, where: str = "cell") -> str:
    """The source of one cell with each solution block blanked (the rule of this module).

    Parameters
    ----------
    source : str
        The cell's text.
    markdown : bool
        A Markdown cell: the block becomes ``*Your answer here.*``.
    where : str
        Named in the error message (notebook and cell).
    """
    out: list[str] = []
    block: list[str] | None = None
    indent = ""
    start = 0
    for number, line in enumerate(source.splitlines(), start=1):
        marker = line.strip()
        if marker == BEGIN:
            if block is not None:
                raise StudentError(f"{where}, line {number}: {BEGIN} inside another block")
            block, indent, start = [], line[:len(line) - len(line.lstrip())], number
        elif marker == END:
            if block is None:
                raise StudentError(f"{where}, line {number}: {END} without {BEGIN}")
            out += ([indent + MARKDOWN_BLANK] if markdown
                    else _blank_block(block, indent, f"{where}, block from line {start}"))
            block = None
        elif block is not None:
            block.append(line)
        else:
            out.append(line)
    if block is not None:
        raise StudentError(f"{where}, line {start}: {BEGIN} without {END}")
    return "\n".join(out)


def solution_blocks(source: str) -> list[str]:
    """The code of each solution block of a cell, dedented (to run it on its own).

    >>> solution_blocks("x = 1\\n    ### BEGIN SOLUTION\\n    y = 2\\n    ### END SOLUTION")
    ['y = 2']
    """
    blocks: list[str] = []
    block: list[str] | None = None
    for line in source.splitlines():
        if line.strip() == BEGIN:
            block = []
        elif line.strip() == END and block is not None:
            blocks.append(textwrap.dedent("\n".join(block)))
            block = None
        elif block is not None:
            block.append(line)
    return blocks


def without_widget_state(notebook: Any) -> bool:
    """Remove the saved widget state (``metadata.widgets``) of an ``nbformat`` notebook, in
    place; whether there was one.

    Examples
    --------
    >>> import nbformat
    >>> notebook = nbformat.v4.new_notebook(metadata={"widgets": {"state": {}}})
    >>> without_widget_state(notebook), "widgets" in notebook.metadata
    (True, False)
    """
    return notebook.metadata.pop("widgets", None) is not None


def student_notebook(notebook: Any, name: str = "notebook") -> Any:
    """A copy of an ``nbformat`` notebook, solutions blanked, code outputs and widget state
    cleared.

    .. deprecated::
        The student versions are nbgrader's release, which also removes the hidden tests:
        :func:`symoro.notebook.course.student_version`, :func:`symoro.notebook.course.release`
        (``make release``).  This goes in the next release.
    """
    warn("symoro.notebook.student.student_notebook", "symoro.notebook.course.student_version")
    return _blanked(notebook, name)


def _blanked(notebook: Any, name: str) -> Any:
    student = copy.deepcopy(notebook)
    without_widget_state(student)
    for index, cell in enumerate(student.cells):
        where = f"{name}, cell {index}"
        if cell.cell_type == "code":
            cell.source = blank_source(cell.source, where=where)
            cell.outputs = []
            cell.execution_count = None
            cell.metadata.pop("execution", None)
        elif cell.cell_type == "markdown":
            cell.source = blank_source(cell.source, markdown=True, where=where)
    return student


def write_students(source: str | Path = "notebooks", output: str | Path = "student") -> list[Path]:
    """Write ``output/NN_*.ipynb`` for each ``source/NN_*.ipynb``; returns the files written.

    .. deprecated::
        Use :func:`symoro.notebook.course.release` (``make release``); this goes in the next
        release.
    """
    warn("symoro.notebook.student.write_students", "symoro.notebook.course.release "
         "(make release)")
    source, output = Path(source), Path(output)
    files = sorted(source.glob("[0-9][0-9]_*.ipynb"))
    if not files:
        raise StudentError(f"{source}: no tutorial notebook (NN_*.ipynb) here")
    output.mkdir(parents=True, exist_ok=True)
    written = []
    for path in files:
        notebook = nbformat.read(path, as_version=4)
        target = output / path.name
        nbformat.write(_blanked(notebook, str(path)), target)
        written.append(target)
    return written


def main(argv: Sequence[str] | None = None) -> int:
    """The command line: ``python -m symoro.notebook.student [SOURCE_DIR] [OUTPUT_DIR]``."""
    parser = argparse.ArgumentParser(prog="python -m symoro.notebook.student",
                                     description="Write the student versions of the "
                                     "tutorial notebooks (solutions blanked, outputs cleared).")
    parser.add_argument("source", nargs="?", default="notebooks")
    parser.add_argument("output", nargs="?", default="student")
    parser.add_argument("--strip-widget-state", nargs="+", metavar="FILE",
                        help="remove the saved widget state of these notebooks, in place")
    args = parser.parse_args(argv)
    if args.strip_widget_state:
        for path in args.strip_widget_state:
            notebook = nbformat.read(path, as_version=4)
            if without_widget_state(notebook):
                nbformat.write(notebook, path)
                print(f"{path}: widget state removed")
        return 0
    try:
        written = write_students(args.source, args.output)
    except (StudentError, OSError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    for path in written:
        print(path)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
