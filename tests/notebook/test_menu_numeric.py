"""The model menu's numeric panel, the Jacobian as a matrix, the non-square inverse Jacobian."""

import numpy as np
import pytest

import symoro as sm
from symoro.notebook.editor import RobotEditor
from symoro.notebook.menu import ModelMenu, parse_values

POSE = "th1 = 0.1, th2 = 0, th3 = 0.3; th4 = 0\nth5 = 0, th6 = 0"


def test_parse_values_reads_pairs_without_running_code():
    assert parse_values("th1 = pi/2, D3 = 0.45; th2 = atan2(1, 1)\n") == pytest.approx(
        {"th1": np.pi / 2, "D3": 0.45, "th2": np.pi / 4})
    assert parse_values("") == {}
    for text, fragment in [("th1 = __import__('os')", "reserved"),
                           ("th1", "expected name = value"),
                           ("1x = 2", "not a symbol name"),
                           ("th1 = th2 + 1", "must be a number, it has th2"),
                           ("th1 = sqrt(-1)", "not a real number"), ("th1 = (", "cannot parse")]:
        with pytest.raises(ValueError, match="values, ") as info:
            parse_values(text)
        assert fragment in str(info.value)


def test_evaluate_a_transform_at_typed_values_and_the_parameter_set():
    robot = sm.robots.load("rx90")
    menu = ModelMenu(robot)
    menu.select("Geometric", "Transformation matrix", i=0, j=6)
    menu.values_text.value = POSE
    menu._evaluate.click()  # computes the chosen model first
    values = {**sm.robots.values("rx90"), **parse_values(POSE)}
    expected = sm.transform(robot, 0, 6).numeric(values)
    np.testing.assert_allclose(menu.numbers, expected, atol=1e-12)
    assert menu.numbers.shape == (4, 4)
    shown = menu.numeric_view.value
    assert "symoro-numeric" in shown and shown.count("<tr>") == 4
    far = expected[np.unravel_index(np.argmax(np.abs(expected[:3, 3])), (3,))[0], 3]
    assert abs(far) > 0.1 and f">{far:.6g}<" in shown
    # typed values win over the set
    menu.values_text.value = POSE + ", D3 = 1"
    menu._evaluate.click()
    assert not np.allclose(menu.numbers, expected)


def test_missing_values_are_one_message_naming_them():
    robot = sm.robots.load("rx90")
    menu = ModelMenu(robot)
    menu.select("Geometric", "Transformation matrix", i=0, j=6)
    menu.values_text.value = "th1 = 0"
    assert menu.evaluate() is None and menu.numbers is None
    message = menu.numeric_view.value
    assert "no value for th2, th3, th4, th5, th6" in message and "Traceback" not in message
    menu._use_set.value = False  # without the parameter set, D3 and RL4 are missing too
    menu._evaluate.click()
    assert "D3" in menu.numeric_view.value and "RL4" in menu.numeric_view.value
    menu.values_text.value = "th1 = os.system"
    menu._evaluate.click()
    assert "values, &#x27;th1 = os.system&#x27;" in menu.numeric_view.value


def test_values_given_to_the_menu_and_an_editor_robot():
    editor = RobotEditor(sm.robots.load("planar2r"))
    editor.set_cell("frame", 2, "d", "L")  # not a sample robot's symbol any more
    menu = ModelMenu(editor, values={"L": 2.0})
    menu.select("Geometric", "Transformation matrix", i=0, j=2)
    menu.values_text.value = "th1 = 0, th2 = 0"
    numbers = menu.evaluate()
    assert numbers is not None and numbers[0, 3] == pytest.approx(2.0)
    editor.set_cell("frame", 2, "d", "3")
    assert menu.evaluate()[0, 3] == pytest.approx(3.0)  # recomputed for the new robot


def test_the_jacobian_shows_as_a_matrix_and_evaluates():
    robot = sm.robots.load("rx90")
    menu = ModelMenu(robot)
    menu.select("Kinematic", "Jacobian matrix", n=6, i=3, j=4)
    model = menu.compute()
    shown = menu.equations.value
    assert "symoro-matrix" in shown and "\\begin{matrix}" in shown
    assert shown.index("symoro-matrix") < shown.index("\\begin{aligned}")  # and the elements
    menu.values_text.value = "th2 = 0.3, th3 = 0.2, th4 = 0.1, th5 = 0.4"
    numbers = menu.evaluate()
    values = {**sm.robots.values("rx90"), **parse_values(menu.values_text.value)}
    np.testing.assert_allclose(numbers, model.numeric(values), atol=1e-12)
    assert numbers.shape == (6, 6)


def test_the_inverse_of_a_non_square_jacobian_explains_and_gives_the_pseudo_inverse():
    robot = sm.robots.load("planar2r")
    menu = ModelMenu(robot)
    menu.select("Kinematic", "Inverse of a Jacobian")
    model = menu.compute()
    label = menu.ops_label.value
    assert "not square, so it has no inverse" in label and "Error" not in label
    assert "6 &times; 2" in label and model.result.shape == (6, 2)
    menu.values_text.value = "th1 = 0.3, th2 = 0.5"
    numbers = menu.evaluate()
    values = {**sm.robots.values("planar2r"), "th1": 0.3, "th2": 0.5}
    jacobian = sm.jacobian(robot, *[menu.options[k] for k in ("n", "i", "j")])
    np.testing.assert_allclose(numbers, np.linalg.pinv(jacobian.numeric(values)), atol=1e-12)
    assert numbers.shape == (2, 6) and "pseudo-inverse" in menu.numeric_view.value
    # a square one is still inverted symbolically
    menu = ModelMenu(sm.robots.load("rx90"))
    menu.select("Kinematic", "Inverse of a Jacobian", n=6, i=3, j=4)
    assert menu.compute().name == sm.inverse_jacobian(menu.robot, 6, 3, 4).name
    assert "not square" not in menu.ops_label.value


def test_a_report_without_numbers_says_so():
    menu = ModelMenu(sm.robots.load("planar2r"))
    menu.select("Identification", "Base inertial parameters")
    menu.compute()
    assert menu.evaluate() is None
    assert "no numeric form" in menu.numeric_view.value


# -- the defects of issue 19, item 7 --------------------------------------------------------

def test_the_placeholder_of_a_computed_model_evaluates():
    """The numeric panel's example is the model's own inputs without a value: typed as it is,
    it evaluates (the fixed example "th1 = 0.1, th2 = pi/4" lacked r3, th4… for the
    Stanford arm)."""
    menu = ModelMenu(sm.robots.load("stanford"))
    menu.select("Geometric", "Transformation matrix", i=0, j=6)
    menu.compute()
    placeholder = menu.values_text.placeholder
    assert "r3 = 0.1" in placeholder and "th6 = 0.1" in placeholder
    menu.values_text.value = placeholder
    numbers = menu.evaluate()
    assert numbers is not None and numbers.shape == (4, 4)
    assert np.isfinite(numbers).all()


def test_an_unknown_name_is_refused_not_ignored():
    menu = ModelMenu(sm.robots.load("rx90"))
    menu.select("Geometric", "Transformation matrix", i=0, j=6)
    menu.values_text.value = POSE + ", foo = 1"
    assert menu.evaluate() is None and menu.numbers is None
    assert "foo: not a symbol of" in menu.numeric_view.value
    menu.values_text.value = POSE + ", D3 = 0.5"  # a parameter of the robot: accepted
    assert menu.evaluate() is not None


def test_the_languages_offered_are_those_the_model_prints_in():
    """Base inertial parameters print as text and LaTeX: with C chosen, the menu offers
    those two instead of showing a ValueError, and C comes back for the next model."""
    menu = ModelMenu(sm.robots.load("rx90"))
    assert menu._language.value == "C"
    menu.select("Identification", "Base inertial parameters")
    menu.compute()
    assert list(menu._language.options) == ["text", "LaTeX"]
    assert "ValueError" not in menu.code_view.value and "<pre" in menu.code_view.value
    menu.select("Dynamic", "Inverse dynamic model (Newton-Euler)")
    menu.compute()
    assert menu._language.value == "C" and "void" in menu.code_view.value
