"""The model registry: every entry resolves, and the command, the menu and the text printer
read it (no second list of models or languages)."""

import ast
import inspect
from pathlib import Path

import pytest

import symoro as sm
from symoro import cli, models
from symoro.codegen import text
from symoro.notebook import menu

ROOT = Path(__file__).resolve().parents[1] / "symoro"


@pytest.mark.parametrize("spec", models.MODELS.values(), ids=list(models.MODELS))
def test_every_entry_resolves_to_a_callable_taking_its_options(spec):
    function = spec.resolve()
    assert callable(function) and function is getattr(sm, spec.function)
    parameters = inspect.signature(function).parameters
    for option in spec.options:  # what the menu offers, the function takes
        assert option.name in parameters, (spec.name, option.name)
    if spec.base not in (None, models.BASE_ROBOT):
        assert spec.base in parameters
    assert spec.call in models.CALLS and set(spec.languages) <= set(models.LANGUAGES)


def test_lookups():
    assert models.model_spec("dim").function == "dim"
    with pytest.raises(KeyError, match="unknown model 'nope'"):
        models.model_spec("nope")
    assert [s.menu for s in models.menu_entries()] == sorted(
        (s.menu for s in models.menu_entries()), key=models.MENUS.index)
    assert {s.menu for s in models.menu_entries("Identification")} == {"Identification"}
    with pytest.raises(ValueError, match="call 'frames'"):
        models.ModelSpec("x", "idm", "a model", call="frames")
    with pytest.raises(ValueError, match="base parameters are for dynamic models"):
        models.ModelSpec("x", "fast_dgm", "a model", base="base")
    with pytest.raises(TypeError):  # the registry cannot be changed behind its readers' backs
        models.MODELS["x"] = models.MODELS["idm"]  # type: ignore[index]


def test_the_readers_use_the_registry():
    assert cli.MODELS is models.MODELS
    assert menu.MENU == models.menu_entries()
    assert menu.Option is models.Option
    assert {"idm", "inm", "ccg", "ddm", "lag", "dim", "energy"} <= models.DYNAMIC_MODELS
    assert "fgm" not in models.DYNAMIC_MODELS
    # the text printer asks the registry (symoro.services), it keeps no list of its own
    robot = sm.robots.load("planar2r")
    assert "Inertial parameters" in text.print_model(sm.idm(robot))
    assert "Inertial parameters" not in text.print_model(sm.fast_dgm(robot))
    with pytest.warns(DeprecationWarning, match="dynamic_model_names"):
        assert text.DYNAMIC_MODELS == models.dynamic_model_names()


@pytest.mark.parametrize("module", ["cli.py", "notebook/menu.py", "codegen/text.py"])
def test_no_second_table_of_models_or_languages(module):
    """The readers build no literal table of model names or printer names of their own."""
    tree = ast.parse((ROOT / module).read_text())
    names = set(models.MODELS) | set(models.LANGUAGES)
    for node in ast.walk(tree):
        if isinstance(node, (ast.Dict, ast.Set, ast.Tuple, ast.List)):
            items = node.keys if isinstance(node, ast.Dict) else node.elts
            found = {k.value for k in items if isinstance(k, ast.Constant)
                     and isinstance(k.value, str)} & names
            assert len(found) < 3, (module, node.lineno, sorted(found))


def test_the_menu_has_an_identification_group():
    widget = menu.ModelMenu(sm.robots.load("planar2r"))
    assert "Identification" in widget._menu.options
    widget.select("Identification", "Dynamic identification model")
    assert widget.options["base"] is True  # as sm.dim: base parameters by default
    model = widget.compute()
    assert model.equations == sm.dim(sm.robots.load("planar2r")).equations
    widget.select("Identification", "Dynamic identification model", base=False)
    assert widget.compute().equations == sm.dim(sm.robots.load("planar2r"),
                                                base=False).equations
    widget.select("Identification", "Base inertial parameters")
    result = widget.compute()
    assert isinstance(result, sm.BaseParameters) and "ZZR1" in widget.equations.value
    assert widget.code("text") == result.to_text()  # its languages: text and LaTeX
    assert widget.code("LaTeX") == result.to_latex()
    with pytest.raises(ValueError, match="prints as text or LaTeX, not C"):
        widget.code("C")
    widget._language.value = "text"
    assert 'download="Planar2R_base.txt"' in widget._download.value


def test_menu_options_follow_the_robot():
    """One entry per model for every robot; the options that apply to its structure only."""
    def menu_of(name, label="Inverse dynamic model (Newton-Euler)"):
        widget = menu.ModelMenu(sm.robots.load(name))
        widget.select("Dynamic", label)
        return [label for label, _ in widget._entry.options], set(widget.options)

    for name in ("planar2r", "sr400", "satellite", "mobile", "highspeed"):
        labels, _ = menu_of(name)
        assert labels[:4] == ["Inverse dynamic model (Newton-Euler)", "Inertia matrix",
                              "Centrifugal, Coriolis & gravity torques",
                              "Direct dynamic model"], name
    assert menu_of("planar2r")[1] == {"base"}
    assert menu_of("sr400")[1] == {"base", "tree"}
    assert menu_of("satellite")[1] == {"base", "tree", "world"}
    assert menu_of("mobile")[1] == {"base", "tree"}
    assert menu_of("highspeed")[1] == {"base", "reference"}
    assert "tree" not in menu_of("mobile", "Direct dynamic model")[1]  # no other DDM there




@pytest.mark.parametrize("name", ["planar2r", "sr400", "satellite", "mobile"])
def test_the_menu_offers_lagrange_exactly_where_it_builds(name):
    """The registry asks the builder (lagrange.refusal): offered iff it builds."""
    robot = sm.robots.load(name)
    try:
        sm.lagrange(robot)
        built = True
    except ValueError:
        built = False
    assert models.model_spec("lag").applies(robot) is built
