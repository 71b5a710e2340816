"""The self-check of the exercises and the rule that makes the student notebooks."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import sympy

from symoro.notebook.exercises import NOT_YET, RIGHT, check, is_right
from symoro.notebook.student import (
    StudentError,
    blank_source,
    main,
    solution_blocks,
    write_students,
)

x = sympy.Symbol("x", real=True)


class Hostile:
    """An answer whose comparisons all raise."""

    def __eq__(self, other):
        raise RuntimeError("no")

    __hash__ = object.__hash__

    def __float__(self):
        raise RuntimeError("no")


@pytest.mark.parametrize("answer, expected", [
    (2, 2), (2.0, 2), (np.float64(0.1 + 0.2), 0.3), (0.5, sympy.Rational(1, 2)),
    ([0.0, 0.0, 0.1], np.array([0.0, 0.0, 0.1])), ((1, 2), [1, 2]),
    (np.eye(2), [[1.0, 0.0], [0.0, 1.0]]),
    (sympy.sin(x) ** 2 + sympy.cos(x) ** 2 + x, 1 + x),
    (2 * sympy.sin(x) * sympy.cos(x), sympy.sin(2 * x)),
    (sympy.Matrix([[x, 1]]), sympy.Matrix([[x, 1]])),
    (" Newton-Euler ", "newton-euler"), ({"zz1", "IA1"}, {"IA1", "ZZ1"}), ({3, 4}, {4, 3}),
    ({"a": 1.0, "b": [1, 2]}, {"a": 1, "b": (1, 2)}), (True, True),
])
def test_right_answers(answer, expected, capsys):
    assert is_right(answer, expected)
    check(answer, expected, hint="look again")
    assert capsys.readouterr().out.strip() == RIGHT


#: (answer, expected, what check says): the hint for an answer of the right kind, else what
#: kind or shape was expected (never a value of the expected answer).
NOT_YET_CASES = [
    (..., 2, None), (None, 2, None), (3, 2, None), (2.1, 2, None),
    ("2", 2, "expected a number, got a string"), (True, 1, "expected a number, got True"),
    (1, True, "expected True or False, got a number"), (float("nan"), 1.0, None),
    ([0.0, 0.1], [0.0, 0.1, 0.0], "expected 3 numbers, got a list of 2"),
    ([[1, 0]], [1, 0], "expected 2 numbers, got a list of 1"), (..., np.zeros(3), None),
    ("abc", np.zeros(3), "expected 3 numbers, got a string"),
    (["a", "b"], [1, 2], "expected 2 numbers, got a list of 2 that are not all numbers"),
    ("sin(x)", sympy.sin(x), "expected a SymPy expression, got a string"),
    (sympy.cos(x), sympy.sin(x), None),
    (sympy.Matrix([x]), x, "expected a SymPy expression, got a 1×1 SymPy matrix"),
    (x, sympy.Matrix([x]), "expected a 1×1 matrix, got a SymPy expression"),
    ("[1, 2]", sympy.zeros(6, 1), "expected a 6×1 matrix, got a string"),
    ([0] * 5, sympy.zeros(6, 1), "expected a 6×1 matrix, got a list of 5"),
    (np.zeros((6, 1)), sympy.zeros(6, 1),
     "expected a 6×1 matrix, got a NumPy array of shape (6, 1)"),
    (..., "newton-euler", None), (3, "3", "expected a string, got a number"),
    ({3}, {3, 4}, None), ("34", {3, 4}, "expected a set, got a string"),
    ({"a": 1}, {"a": 2}, None), ({"a": 1}, {"b": 1}, None),
    ([1, 2], {"a": 1}, "expected a dict, got a list of 2"),
    (Hostile(), 1.0, "expected a number, got a Hostile"), (Hostile(), {1}, "expected a set"),
    (Hostile(), object(), None), (..., [..., 2], None),
]


@pytest.mark.parametrize("answer, expected, says", NOT_YET_CASES)
def test_not_yet_never_raises_and_says_what_kind_was_expected(answer, expected, says, capsys):
    assert not is_right(answer, expected)
    check(answer, expected, hint="the torques above")
    out = capsys.readouterr().out.strip()
    assert out.startswith(f"{NOT_YET}: ")
    assert out == f"{NOT_YET}: the torques above" if says is None else says in out


def test_tolerance_is_relative_to_large_values():
    assert is_right(1000.0 + 1e-7, 1000.0, tol=1e-9)
    assert not is_right(1.0 + 1e-7, 1.0, tol=1e-9)
    assert is_right(1.0 + 1e-4, 1.0, tol=1e-3)


def test_the_verdict_does_not_show_the_expected_value(capsys):
    expected = 0.7316284
    for answer in (..., 0.5, "0.5", [0.7316284]):
        check(answer, expected, hint="read the table")
    out = capsys.readouterr().out
    assert "0.73" not in out and out.count(NOT_YET) == 4
    check(expected, expected, hint="read the table", explain="the reason")
    assert capsys.readouterr().out.strip() == f"{RIGHT}: the reason"


def test_blank_keeps_the_targets():
    source = ("setup = 1\n"
              "### BEGIN SOLUTION\n"
              "a, (b, c) = 1, (2, 3)   # a comment\n"
              "d: int = 4\n"
              "e += 5\n"
              "print(a)\n"
              "frame[0] = 1\n"
              "values = {\n    'x': 1,\n}\n"
              "### END SOLUTION\n"
              "check(a, 1, hint='h')")
    assert blank_source(source).splitlines() == [
        "setup = 1", "a = ...  # your answer", "b = ...  # your answer",
        "c = ...  # your answer", "d = ...  # your answer", "e = ...  # your answer",
        "frame[0] = ...  # your answer", "values = ...  # your answer", "check(a, 1, hint='h')"]


def test_blank_keeps_the_indentation_and_a_block_without_assignment():
    source = "if True:\n    ### BEGIN SOLUTION\n    x = 1\n    ### END SOLUTION\n"
    assert blank_source(source) == "if True:\n    x = ...  # your answer"
    assert blank_source("### BEGIN SOLUTION\nprint(1)\n### END SOLUTION") == "...  # your answer"
    assert blank_source("a\n### BEGIN SOLUTION\n**2**\n### END SOLUTION", markdown=True) == \
        "a\n*Your answer here.*"
    assert solution_blocks(source) == ["x = 1"]


@pytest.mark.parametrize("source, message", [
    ("### BEGIN SOLUTION\nx = 1", "line 1: ### BEGIN SOLUTION without ### END SOLUTION"),
    ("x = 1\n### END SOLUTION", "line 2: ### END SOLUTION without ### BEGIN SOLUTION"),
    ("### BEGIN SOLUTION\n### BEGIN SOLUTION\n", "line 2: ### BEGIN SOLUTION inside"),
    ("### BEGIN SOLUTION\nx = = 1\n### END SOLUTION", "block from line 1, line 1 of the "
                                                      "solution block: not valid Python"),
])
def test_bad_markers_name_the_cell_and_line(source, message):
    with pytest.raises(StudentError, match="nb.ipynb, cell 3, "):
        blank_source(source, where="nb.ipynb, cell 3")
    with pytest.raises(StudentError) as info:
        blank_source(source, where="here")
    assert message in str(info.value)


def _notebook(path, cells):
    nbformat = pytest.importorskip("nbformat")
    notebook = nbformat.v4.new_notebook()
    notebook.cells = cells
    nbformat.write(notebook, path)


def test_write_students_and_the_command_line(tmp_path, capsys):
    nbformat = pytest.importorskip("nbformat")
    source, output = tmp_path / "notebooks", tmp_path / "student"
    source.mkdir()
    cell = nbformat.v4.new_code_cell("### BEGIN SOLUTION\nanswer = 42\n### END SOLUTION")
    cell.outputs = [nbformat.v4.new_output("stream", text="42\n")]
    cell.execution_count = 3
    _notebook(source / "00_first.ipynb", [nbformat.v4.new_markdown_cell("# Title"), cell])
    _notebook(source / "notes.ipynb", [])                    # not a tutorial: skipped
    with pytest.warns(DeprecationWarning, match="symoro.notebook.course.release"):
        assert main([str(source), str(output)]) == 0
    assert capsys.readouterr().out.strip().endswith("00_first.ipynb")
    assert sorted(p.name for p in output.iterdir()) == ["00_first.ipynb"]
    written = nbformat.read(output / "00_first.ipynb", as_version=4)
    assert written.cells[0].source == "# Title"
    assert written.cells[1].source == "answer = ...  # your answer"
    assert written.cells[1].outputs == [] and written.cells[1].execution_count is None
    original = nbformat.read(source / "00_first.ipynb", as_version=4)
    assert original.cells[1].outputs                      # the solution is left as it was

    bad = nbformat.v4.new_code_cell("### BEGIN SOLUTION\nanswer = 42")
    _notebook(source / "01_bad.ipynb", [bad])
    with pytest.warns(DeprecationWarning):
        assert main([str(source), str(output)]) == 1
    assert "01_bad.ipynb, cell 0, line 1" in capsys.readouterr().err
    with pytest.raises(StudentError, match="no tutorial notebook"), \
            pytest.warns(DeprecationWarning):
        write_students(tmp_path / "empty", output)


def test_make_student_on_the_tutorials(tmp_path):
    """What ``make student`` does, on the shipped notebooks: one student file per tutorial,
    no marker and no output left, and every answer blanked."""
    nbformat = pytest.importorskip("nbformat")
    notebooks = Path(__file__).resolve().parents[2] / "notebooks"
    with pytest.warns(DeprecationWarning):
        written = write_students(notebooks, tmp_path)
    assert [p.name for p in written] == sorted(p.name for p in notebooks.glob("[0-9][0-9]_*.ipynb"))
    assert len(written) >= 8
    for path in written:
        cells = nbformat.read(path, as_version=4).cells
        code = [c for c in cells if c.cell_type == "code"]
        assert not any(c.outputs or c.execution_count for c in code), path.name
        text = "\n".join(c.source for c in cells)
        assert "### BEGIN SOLUTION" not in text.replace("`### BEGIN SOLUTION`", ""), path.name
        assert text.count("...  # your answer") >= 2, path.name


# -- the checks judge what the answer means (issue 19, item 2) --------------------------------

def test_a_formula_counts_by_its_value_with_the_students_own_symbols():
    from symoro.notebook.exercises import verdict

    L1, th1 = sympy.symbols("L1 th1", real=True)
    expected = L1 * sympy.cos(th1)
    mine = sympy.Symbol("L1") * sympy.cos(sympy.Symbol("th1"))      # no real=True
    assert is_right(mine, expected)
    assert is_right(L1 * sympy.sin(th1 + sympy.pi / 2), expected)
    assert not is_right(L1 * sympy.sin(th1), expected)
    right, message = verdict(sympy.Symbol("x") * sympy.cos(th1), expected, hint="look")
    assert not right and message == f"{NOT_YET}: your formula uses x: write it with the " \
                                     "notebook's names"
    assert is_right(sympy.Matrix([mine, 0]), sympy.Matrix([expected, 0]))


def _arm(alpha=(0, 0, 0), d=(0, "L1", "L2"), r=(0, 0, "r3"), theta=("th1", "th2", 0),
         sigma=(0, 0, 1)):
    from symoro.notebook.editor import RobotEditor

    editor = RobotEditor()
    assert editor.set_table({"sigma": list(sigma), "alpha": list(alpha), "d": list(d),
                             "theta": list(theta), "r": list(r)}), editor.errors
    return editor.robot


def test_a_robot_counts_by_its_motion_in_every_valid_convention():
    scara = _arm()
    polar = _arm(alpha=(0, "-pi/2", "pi/2"), d=(0, 0, 0), r=("L1", 0, "r3"))
    # the cases: each sign of the two right angles of the polar arm, a SCARA whose
    # slide points down, an offset on a joint variable
    for alpha in (("0", "pi/2", "-pi/2"), ("0", "pi/2", "pi/2"), ("0", "-pi/2", "-pi/2")):
        assert is_right(_arm(alpha=alpha, d=(0, 0, 0), r=("L1", 0, "r3")), polar), alpha
    assert is_right(_arm(alpha=(0, 0, "pi")), scara)
    assert is_right(_arm(theta=("th1 + pi/2", "th2", 0)), scara)
    assert is_right(_arm(r=(0, 0, "r3 + L1")), scara)
    # wrong: the lengths swapped, the other robot, a length on the wrong axis
    assert not is_right(_arm(d=(0, "L2", "L1")), scara)
    assert not is_right(scara, polar) and not is_right(polar, scara)
    assert not is_right(_arm(d=(0, "L1", 0), r=("L2", 0, "r3")), scara)


@pytest.mark.parametrize("answer, says", [
    (None, "look at the table"), ([0, 0, 1], "expected a robot (a table of parameters), "
                                             "got a list"),
    ("scara", "expected a robot (a table of parameters), got a str"),
])
def test_a_robot_answer_of_the_wrong_kind_is_told_so(answer, says, capsys):
    check(answer, _arm(), hint="look at the table")
    assert capsys.readouterr().out.strip() == f"{NOT_YET}: {says}"


def test_a_robot_with_other_joints_is_told_which_the_statement_wants(capsys):
    from symoro.notebook.editor import RobotEditor

    editor = RobotEditor()
    editor.set_table({"sigma": [0, 0]})
    check(editor.robot, _arm(), hint="look")
    assert capsys.readouterr().out.strip() == (
        f"{NOT_YET}: expected a robot with 3 moving joints, got 2")
    check(_arm(sigma=(0, 1, 0), theta=("th1", 0, "th3"), r=(0, "r2", 0)), _arm(), hint="look")
    assert "expected joints of the types revolute, revolute, prismatic" in \
        capsys.readouterr().out


@pytest.mark.parametrize("table", [
    [[0, 0, 1]],                                             # a list, not a dict of columns
    {"sigma": [0, 0, 1], "d": [0, "L1"]},                    # columns of two lengths
    {"sigma": [0, 0, 1], "d": [0, "L1", "L2**"]},            # an invalid cell
    {"sigma": [0, 0, 1], "length": [0, 1, 2]},               # not a field of the table
])
def test_a_wrong_table_leaves_no_robot_of_an_earlier_one(table):
    """07, Exercise 1: the editor kept its last valid robot, so a wrong table stayed right."""
    from symoro.notebook.editor import RobotEditor

    editor = RobotEditor()
    assert editor.set_table({"sigma": [0, 0, 1], "d": [0, "L1", "L2"], "r": [0, 0, "r3"]})
    right = editor.robot
    assert not editor.set_table(table)
    assert editor.robot != right and not is_right(editor.robot, right)


def test_grade_raises_what_check_prints_and_check_form_judges_only_the_form(capsys):
    from symoro.notebook.exercises import WELL_FORMED, check_form, grade

    grade([1.0, 2.0], [1, 2])
    with pytest.raises(AssertionError, match="expected 2 numbers, got a list of 3"):
        grade([1, 2, 3], [1, 2])
    check([1, 2, 3], [1, 2], hint="two")
    assert capsys.readouterr().out.strip() == f"{NOT_YET}: expected 2 numbers, got a list of 3"
    check_form([5.0, 6.0], [1, 2], hint="two numbers")
    assert capsys.readouterr().out.startswith(WELL_FORMED)
    check_form("ab", [1, 2], hint="two numbers")
    assert capsys.readouterr().out.strip() == f"{NOT_YET}: expected 2 numbers, got a string"


def test_a_stale_value_is_not_an_answer():
    """The answer cells start with ``name = ...``: a cell that raises before the answer (or
    an answer deleted) leaves the blank, not the value of an earlier run."""
    namespace: dict = {"largest_gravity_joint": 2}            # right, from an earlier run
    with pytest.raises(NameError):
        exec("largest_gravity_joint = ...  # your answer\nlargest_gravity_joint = undefined",
             namespace)
    assert not is_right(namespace["largest_gravity_joint"], 2)
