"""The parameter-table editor: safe parsing, validation, the robot trait, .par round trip."""

import base64
import datetime
import re

import pytest
import sympy

import symoro as sm
from symoro.notebook.editor import RobotEditor, new_robot
from symoro.robot import indexed_name


@pytest.fixture
def editor():
    return RobotEditor(sm.robots.load("rx90"))


def test_tables_show_the_robot(editor):
    robot = editor.robot
    assert editor.cell("frame", 3, "d").value == "D3"
    assert editor.cell("frame", 4, "alpha").value == "-pi/2"
    assert editor.cell("link", 2, "MX").value == "MX2"
    assert editor.cell("joint", 5, "QDP").value == "QDP5"
    assert editor.cell("base", 2, "G").value == "G3"
    assert editor.cell("base", 15, "Z").value == "1"
    assert len([k for k in editor._cells if k[0] == "frame"]) == 9 * robot.nf


def test_valid_input_changes_the_robot_and_notifies(editor):
    seen = []
    editor.observe(lambda change: seen.append(change["new"]), names="robot")
    assert editor.set_cell("frame", 3, "d", "D3 + 0.05")
    assert editor.robot.frame(3).d == sympy.Symbol("D3", real=True) + sympy.Rational(1, 20)
    assert editor.set_cell("link", 2, "M", "2*M2")
    assert editor.robot.link(2).M == 2 * sympy.Symbol("M2", real=True)
    assert editor.set_cell("base", 2, "G", "-9.81")
    assert editor.robot.G[2] == sympy.Rational(-981, 100)
    assert [r.link(2).M for r in seen][-1] == editor.robot.link(2).M and len(seen) == 3
    assert editor.errors == {}
    assert "valid" in editor._status.value


def test_code_is_rejected_with_a_message_and_nothing_changes(editor):
    before = editor.robot
    seen = []
    editor.observe(lambda change: seen.append(change), names="robot")
    assert not editor.set_cell("frame", 3, "d", "__import__('os')")
    message = editor.errors[("frame", 3, "d")]
    assert message.startswith("d, frame 3: cannot parse") and "reserved" in message
    assert editor.robot is before and seen == []
    cell = editor.cell("frame", 3, "d")
    assert cell.tooltip == message and "symoro-invalid" in cell._dom_classes
    assert ".symoro-invalid input {border: 2px solid" in editor.children[0].value
    assert "reserved" in editor._status.value
    # other cells untouched, and still editable; the bad cell keeps its text
    assert editor.cell("frame", 4, "r").value == "RL4"
    assert editor.set_cell("frame", 4, "r", "RL4 + 0.1")
    assert editor.robot.frame(3).d == before.frame(3).d
    assert editor.cell("frame", 3, "d").value == "__import__('os')"
    assert ("frame", 3, "d") in editor.errors
    # fixing the cell clears the mark
    assert editor.set_cell("frame", 3, "d", "D3")
    assert editor.errors == {} and not editor.cell("frame", 3, "d")._dom_classes
    assert editor.cell("frame", 3, "d").tooltip is None


@pytest.mark.parametrize("key, text, fragment", [
    (("frame", 3, "ant"), "5", "the antecedents form a cycle 3 -> 5 -> 4 -> 3"),
    (("frame", 3, "ant"), "9", "a(3) = 9 is not a frame"),
    (("frame", 3, "sigma"), "7", "sigma of frame 3 is 7: expected 0 (revolute)"),
    (("frame", 2, "ant"), "1/2", "expected an integer"),
    (("frame", 2, "theta"), "2*th2", "expected th2 plus a constant"),
    (("link", 1, "XX"), "sin(", "cannot parse"),
    (("base", 0, "Z"), "os.system", "cannot parse"),
])
def test_invalid_robots_are_refused_with_the_reason(editor, key, text, fragment):
    before = editor.robot
    assert not editor.set_cell(*key, text)
    assert fragment in editor.errors[key]
    assert editor.robot is before


def test_changing_sigma_moves_the_default_joint_variable(editor):
    assert editor.set_cell("frame", 3, "sigma", "1")
    assert editor.robot.frame(3).is_prismatic
    assert editor.robot.frame(3).q == sympy.Symbol("r3", real=True)
    assert editor.cell("frame", 3, "theta").value == "0"
    assert editor.set_cell("frame", 3, "sigma", "0")
    assert editor.robot.frame(3).q == sympy.Symbol("th3", real=True)


def test_par_round_trip(editor, tmp_path):
    editor.set_cell("frame", 3, "d", "0.45")
    editor.set_cell("link", 6, "MZ", "0.024")
    editor.set_cell("frame", 1, "gamma", "pi/7")
    path = tmp_path / "edited.par"
    editor.save(path)
    other = RobotEditor()
    other.load(path)
    assert other.robot == editor.robot
    # the download link carries the same .par text
    match = re.search(r'download="RX90.par" href="data:text/plain;charset=utf-8;base64,([^"]+)"',
                      editor._download.value)
    text = base64.b64decode(match.group(1)).decode()
    assert text == editor.par_text() == path.read_text()
    assert sm.io.par.loads_par(text) == editor.robot
    # an upload is read the same way
    third = RobotEditor()
    third._upload.value = ({"name": "edited.par", "type": "", "size": len(text),
                            "content": memoryview(text.encode()),
                            "last_modified": datetime.datetime(2026, 1, 1)},)
    assert third.robot == editor.robot and third.cell("frame", 1, "gamma").value == "pi/7"


def test_a_bad_par_upload_is_reported(editor):
    before = editor.robot
    editor._upload.value = ({"name": "bad.par", "type": "", "size": 9,
                             "content": memoryview(b"NL = 2\nNJ = 2\nd = {0, 1, 2}"),
                             "last_modified": datetime.datetime(2026, 1, 1)},)
    assert editor.robot is before
    assert "bad.par, line 3, field &#x27;d&#x27;" in editor._status.value


def test_new_robot_shapes():
    editor = RobotEditor()
    editor.new(3, 4, 2, name="loop")
    robot = editor.robot
    assert (robot.nl, robot.nj, robot.nf, robot.n_loops) == (3, 4, 5, 1)
    assert robot.frame(4).mu == 0 and robot.frame(5).sigma == 2
    assert len([k for k in editor._cells if k[0] == "frame"]) == 9 * 5
    editor.new(2, 2, 0, is_floating=True, name="float")
    assert editor.robot.is_floating and editor.robot.link(0).M == sympy.Symbol("M0", real=True)
    before = editor.robot
    editor.new(3, 3, 2)  # a closed loop needs NJ > NL: reported, nothing changes
    assert editor.robot is before and "needs NJ &gt; NL" in editor._status.value
    assert new_robot(2, structure=1).structure == sm.Structure.TREE


def test_name_edit_and_repr(editor):
    editor._name.value = "MyRX"
    assert editor.robot.name == "MyRX"
    assert repr(editor) == ("<RobotEditor <Robot 'MyRX': simple, NL=6, NJ=6, NF=6>, "
                            "0 invalid cell(s)>")


def test_sigma_swap_on_a_wide_robot_names_the_joint_variable_like_the_robot():
    # issue 8: with ten frames or more the editor wrote r_12 where the robot says r12
    editor = RobotEditor(sm.Robot.serial(12))
    assert editor.set_cell("frame", 12, "sigma", "1")
    assert editor.cell("frame", 12, "r").value == indexed_name("r", 12, wide=True) == "r12"
    assert editor.robot.frame(12).q == sympy.Symbol("r12", real=True)
    assert editor.robot == sm.Robot.serial(12, sigma=[0] * 11 + [1])
    assert editor.set_cell("frame", 12, "sigma", "0")
    assert editor.cell("frame", 12, "theta").value == "th12"
    assert editor.robot == sm.Robot.serial(12)


def test_a_latin1_upload_is_read(editor):
    text = "(* Robotname = 'Bras à 2 axes' *)\nNL = 2\nNJ = 2\n"
    editor._upload.value = ({"name": "old.par", "type": "", "size": len(text),
                             "content": memoryview(text.encode("latin-1")),
                             "last_modified": datetime.datetime(2026, 1, 1)},)
    assert editor.robot.name == "Bras à 2 axes" and editor.robot.nl == 2


def _upload(editor, name, text):
    editor._upload.value = ({"name": name, "type": "", "size": len(text),
                             "content": memoryview(text.encode()),
                             "last_modified": datetime.datetime(2026, 1, 1)},)


def test_load_par_shows_the_first_table_and_counts_the_file(editor):
    """Issue 11: after *Load .par* the tables were blank with no tab selected."""
    text = sm.io.par.dumps_par(sm.robots.load("planar2r"))
    tabs = editor._tabs
    pages = tabs.children
    tabs.selected_index = 3  # the user was looking at the base table
    _upload(editor, "planar2r.par", text)
    assert editor.robot == sm.io.par.loads_par(text)
    # the Tab keeps its pages (replacing them lost the selection in the front end), the
    # first one is selected and every page holds the new robot's table
    assert tabs.children == pages and tabs.selected_index == 0
    assert tabs.titles == ("Geometric", "Dynamic", "Joints", "Base")
    assert all(len(page.children) == 1 for page in pages)
    grid = pages[0].children[0].children[0]
    assert "symoro-frame-table" in grid._dom_classes
    assert editor.cell("frame", 2, "d").value == "L1"
    assert editor.cell("frame", 2, "d") in grid.children
    # the button's counter is the number of files in its value: one file, its bytes gone
    assert len(editor._upload.value) == 1
    assert editor._upload.value[0]["name"] == "planar2r.par"
    assert bytes(editor._upload.value[0]["content"]) == b""


def test_the_same_par_uploaded_again_undoes_the_edits(editor):
    text = sm.io.par.dumps_par(sm.robots.load("planar2r"))
    _upload(editor, "planar2r.par", text)
    loaded = editor.robot
    assert editor.set_cell("frame", 2, "d", "3*L1")
    assert editor.robot != loaded
    _upload(editor, "planar2r.par", text)
    assert editor.robot == loaded and editor.cell("frame", 2, "d").value == "L1"


def test_load_from_a_path_selects_the_first_table(editor, tmp_path):
    path = tmp_path / "rr.par"
    sm.io.par.save_par(sm.robots.load("planar2r"), path)
    editor._tabs.selected_index = 2
    editor.load(path)
    assert editor._tabs.selected_index == 0
    assert editor.robot == sm.io.par.load_par(path)


def test_reading_the_same_file_again_undoes_the_edits_and_clears_the_errors(editor):
    """The same .par read again (to undo) rebuilds the tables: no red cell, no stale message
    (issue 19, item 7), and later edits are accepted."""
    text = editor.par_text()
    assert not editor.set_cell("frame", 2, "ant", "2")  # a cycle 2 -> 2
    assert "cycle" in editor._status.value
    editor.load(text, text=True)
    assert editor.errors == {} and "valid" in editor._status.value
    assert not any("symoro-invalid" in cell._dom_classes for cell in editor._cells.values())
    assert editor.cell("frame", 2, "ant").value == str(editor.robot.frame(2).ant)
    assert editor.set_cell("frame", 3, "d", "D3 + 0.05")


def test_new_robot_asks_before_it_replaces_the_tables(editor):
    """The New button replaces the tables only when clicked twice (issue 19, item 7)."""
    before = editor.robot
    editor._nl.value, editor._nj.value = 2, 2
    editor._new_button.click()
    assert editor.robot == before and "click" in editor._status.value
    assert editor._new_button.description == "Replace the tables?"
    assert editor.set_cell("frame", 3, "d", "D3 + 0.05")  # an edit withdraws the question
    assert editor._new_button.description == "New robot"
    editor._new_button.click()
    editor._new_button.click()
    assert editor.robot.nl == 2 and editor._new_button.description == "New robot"
    assert "valid" in editor._status.value
