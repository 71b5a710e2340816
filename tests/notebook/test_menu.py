"""The model menu: entries that exist, options, computing, the op count and the code."""

import base64
import re

import pytest

import symoro as sm
from symoro.notebook.editor import RobotEditor
from symoro.notebook.menu import MENU, ModelMenu, available_entries


def test_menus_follow_the_original_gui():
    assert [m for m in ("Geometric", "Kinematic", "Dynamic", "Identification")
            if any(e.menu == m for e in MENU)] == ["Geometric", "Kinematic", "Dynamic",
                                                   "Identification"]
    labels = [e.label for e in available_entries("Geometric")]
    assert labels[:2] == ["Transformation matrix", "Fast geometric model"]
    for entry in available_entries():  # everything listed can be called
        assert callable(entry.resolve())


def test_fgm_of_rx90_with_op_count_and_code():
    robot = sm.robots.load("rx90")
    menu = ModelMenu(robot)
    menu.select("Geometric", "Fast geometric model", i=0, j=6)
    model = menu.compute()
    reference = sm.fast_dgm(robot, 0, 6)
    assert model.equations == reference.equations
    ops = reference.ops()
    assert (f"{ops.mul} multiplications, {ops.add} additions, {ops.func} functions"
            in menu.ops_label.value)
    assert "$$\\begin{aligned}" in menu.equations.value
    menu._language.value = "C"
    code = menu.code()
    assert code == reference.to_c()
    link = re.search(r'download="RX90_fgm.c" href="data:text/plain;charset=utf-8;base64,([^"]+)"',
                     menu._download.value)
    assert base64.b64decode(link.group(1)).decode() == code
    for language in menu._language.options:  # every printer shown works on this model
        menu._language.value = language
        assert "symoro-download" in menu._download.value


def test_options_reach_the_model_function():
    robot = sm.robots.load("rx90")
    menu = ModelMenu(robot)
    menu.select("Geometric", "Transformation matrix", i=3, j=6)
    model = menu.compute()
    assert model.title == sm.transform(robot, 3, 6).title
    assert model.result.shape == (4, 4)
    with pytest.raises(ValueError, match="takes no option"):
        menu.select("Geometric", "Transformation matrix", method="paul")
    if "Jacobian matrix" in [e.label for e in available_entries("Kinematic")]:
        menu.select("Kinematic", "Jacobian matrix", n=6, i=3, j=4)
        assert menu.compute().equations == sm.jacobian(robot, 6, 3, 4).equations


def test_menu_follows_the_editor():
    editor = RobotEditor(sm.robots.load("planar2r"))
    menu = ModelMenu(editor)
    menu.select("Geometric", "Transformation matrix", i=0, j=2)
    first = menu.compute()
    editor.set_cell("frame", 2, "d", "2*L1")
    assert "robot changed" in menu.ops_label.value
    second = menu.compute()
    assert second.equations != first.equations
    assert menu.robot is editor.robot


def test_model_errors_are_shown_not_raised():
    menu = ModelMenu(sm.robots.load("rx90"))
    menu.select("Geometric", "Transformation matrix")
    menu._options["j"].max = 99
    menu._options["j"].value = 42  # frame 42 does not exist
    assert menu.compute() is None
    assert "ValueError" in menu.ops_label.value and "frame 42" in menu.ops_label.value


def test_base_parameter_option_uses_the_base_robot(monkeypatch):
    """Until a model takes the option itself, the menu runs it on the base robot."""
    robot = sm.robots.load("rx90")

    def fake_base_parameters(r):  # stands for grouping: here, drop link 1's XX..YZ
        return r.subs({"XX1": 0, "XY1": 0, "XZ1": 0, "YY1": 0, "YZ1": 0})

    if getattr(sm, "base_parameters", None) is None:
        monkeypatch.setattr(sm, "base_parameters", fake_base_parameters, raising=False)
    else:  # the real one exists: check only that the option is offered
        fake_base_parameters = None
    menu = ModelMenu(robot)
    menu.select("Dynamic", "Inverse dynamic model (Newton-Euler)")
    option = next(n for n in menu.options if "base" in n)
    if fake_base_parameters is None:
        return
    menu._options[option].value = True
    model = menu.compute()
    assert model.equations == sm.idm(fake_base_parameters(robot)).equations
    menu._options[option].value = False
    assert menu.compute().equations == sm.idm(robot).equations
