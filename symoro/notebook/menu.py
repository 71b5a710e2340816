"""The model menu: SYMORO+'s Geometric, Kinematic, Dynamic and Identification menus as widgets.

Each entry of the original menus (guide §5.5–5.8) is a model of the registry
:mod:`symoro.models`: a function of symoro taking a robot and returning a
:class:`~symoro.core.model.Model` (or a report such as the base parameters).
:class:`ModelMenu` lists the entries that apply to the robot (loops, floating or mobile base,
flexible joints), shows the options the function takes (frames, projection frame, method,
base parameters…), computes the model for the robot of a
:class:`~symoro.notebook.editor.RobotEditor` (or a fixed robot), and shows the equations in
LaTeX (a matrix result, such as a Jacobian, also as the matrix), the operation count (SPEC
§4) and the code in the language of any printer, with a download link.  Its numeric panel
evaluates the model shown at values typed as ``name = value`` pairs (read by
:func:`symoro.io.expr.parse_expression`, never run) on top of the robot's parameter set.

Examples
--------
>>> from symoro import robots
>>> menu = ModelMenu(robots.load("rx90"))
>>> menu.select("Geometric", "Fast geometric model")
>>> model = menu.compute()
>>> model.name, "multiplications" in menu.ops_label.value
('fgm', True)
>>> "void fgm(" in menu.code("C")
True
>>> menu.values_text.value = "th1 = 0, th2 = 0, th3 = pi/2, th4 = 0, th5 = 0, th6 = 0"
>>> menu.evaluate().shape
(4, 4)
"""

from __future__ import annotations

import base64
import html
import inspect
import re
import time
from typing import Any, Callable, Mapping

import ipywidgets as widgets
import numpy as np

from symoro import deprecation
from symoro import models as registry
from symoro import robots as samples
from symoro.codegen.latex import latex_matrix
from symoro.core.model import Model
from symoro.identification import base_robot
from symoro.io.expr import ExpressionError, parse_expression
from symoro.models import MENUS, ModelSpec, Option
from symoro.notebook.display import model_html, ops_text
from symoro.notebook.widgets_compat import Snapshot
from symoro.robot import Robot

__all__ = ["ModelMenu", "Option", "MENU", "available_entries", "parse_values"]

#: The entries of the four menus of SYMORO+ (guide §5.4–5.8), in the original order: the
#: models of :data:`symoro.models.MODELS` that have a menu entry.
MENU: tuple[ModelSpec, ...] = registry.menu_entries()

# one name for the registry's entry type, one table of languages: those of symoro.models
__getattr__ = deprecation.module_getattr("symoro.notebook.menu", {
    "MenuEntry": (lambda: ModelSpec, "symoro.models.ModelSpec"),
    "LANGUAGES": (lambda: {lang.label: (lang.method, lang.extension)
                           for lang in registry.LANGUAGES.values()},
                  "symoro.models.LANGUAGES (by name; .label, .method, .extension)"),
})

_BY_LABEL = {lang.label: lang for lang in registry.LANGUAGES.values()}

#: The option of a model computed on the robot of base parameters (``ModelSpec.base`` is
#: :data:`symoro.models.BASE_ROBOT`): applied by the menu, not passed to the function.
_VIA_BASE_ROBOT = "base inertial parameters"


def _base_option(entry: ModelSpec) -> Option | None:
    if entry.base is None:
        return None
    name = _VIA_BASE_ROBOT if entry.base == registry.BASE_ROBOT else entry.base
    # the identification models are given in base parameters by default, as their functions
    default = entry.menu == "Identification"
    return Option(name, "base inertial parameters", "bool", lambda robot: default)


def available_entries(menu: str | None = None) -> list[ModelSpec]:
    """The entries of ``menu`` (of every menu if None), in the menus' order."""
    return list(registry.menu_entries(menu))


def _languages() -> list[str]:
    return [lang.label for lang in registry.LANGUAGES.values()]


#: The numeric panel's placeholder before a model is computed (then: the model's inputs).
_PLACEHOLDER = "name = value, one per input; commas, semicolons or lines (th1 = pi/4)"

_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")


def _items(text: str) -> list[str]:
    """Split at newlines, semicolons and the commas outside parentheses (``atan2(1, 2)``)."""
    items, depth, start = [], 0, 0
    for k, char in enumerate(text):
        depth += (char == "(") - (char == ")")
        if char in "\n;" or (char == "," and depth <= 0):
            items.append(text[start:k])
            start = k + 1
    items.append(text[start:])
    return [item.strip() for item in items if item.strip()]


def parse_values(text: str) -> dict[str, float]:
    """Numbers typed as ``name = value`` pairs (separated by commas, semicolons or lines).

    Each value is read by :func:`symoro.io.expr.parse_expression` (it can never run code)
    and must be a number (``pi/2``, ``0.45``, ``sqrt(2)/2``).  :class:`ValueError` names the
    pair that is wrong.

    >>> parse_values("th1 = pi/2, D3 = 0.45; th2 = atan2(1, 1)")
    {'th1': 1.5707963267948966, 'D3': 0.45, 'th2': 0.7853981633974483}
    >>> parse_values("th1 = th2")
    Traceback (most recent call last):
    ...
    ValueError: values, 'th1 = th2': the value must be a number, it has th2
    """
    values: dict[str, float] = {}
    for item in _items(text):
        where = f"values, {item!r}"
        name, equal, value = item.partition("=")
        name = name.strip()
        if not equal:
            raise ValueError(f"{where}: expected name = value")
        if not _NAME.match(name):
            raise ValueError(f"{where}: {name!r} is not a symbol name")
        try:
            expr = parse_expression(value)
        except ExpressionError as exc:
            raise ValueError(f"{where}: {exc}") from None
        if expr.free_symbols:
            names = ", ".join(sorted(str(s) for s in expr.free_symbols))
            raise ValueError(f"{where}: the value must be a number, it has {names}")
        try:
            values[name] = float(expr)
        except TypeError:  # a complex number
            raise ValueError(f"{where}: {expr} is not a real number") from None
    return values


def _sample_values(robot: Robot) -> dict[str, float]:
    """The parameter set of a sample robot of :mod:`symoro.robots`, else nothing."""
    try:
        return samples.values(robot.name)
    except (FileNotFoundError, KeyError, ValueError):  # not a sample robot
        return {}


def _number(x: float) -> str:
    return "0" if abs(x) < 1e-12 else f"{x:.6g}"


def _numeric_html(array: np.ndarray, title: str) -> str:
    rows = np.atleast_2d(array)
    cells = "".join("<tr>" + "".join(f"<td style='text-align: right; padding: 0 0.6em'>"
                                     f"{_number(float(x))}</td>" for x in row) + "</tr>"
                    for row in rows)
    return (f"<div class='symoro-numeric'><b>{html.escape(title)}</b>"
            f"<table style='border-left: 1px solid; border-right: 1px solid'>{cells}"
            "</table></div>")


def _note(message: str) -> str:
    return f"<span class='symoro-note' style='color: #d62728'>{html.escape(message)}</span>"


def _matrix_html(model: Model) -> str:
    """The result as a matrix (a Jacobian, a transform…), above its element equations."""
    rows, cols = model.result.shape
    if rows < 2 or cols < 2 or rows * cols > 144:
        return ""
    latex = html.escape(latex_matrix(model), quote=False)
    return f"<div class='symoro-matrix'>$$ {latex} $$</div>"


def _parameters(function: Callable[..., Any]) -> set[str]:
    try:
        return set(inspect.signature(function).parameters)
    except (TypeError, ValueError):
        return set()


class ModelMenu(Snapshot, widgets.VBox):
    """Choose a model, compute it for the robot, read its equations and export its code.

    Parameters
    ----------
    source : RobotEditor or Robot
        Where the robot comes from; with an editor, the menu always uses the editor's
        current robot (and says when the model shown is older than the robot).
    values : mapping, optional
        The robot's parameter set (name or symbol -> number) for the numeric panel; by
        default that of the sample robot of the same name (:func:`symoro.robots.values`),
        if there is one.

    Attributes
    ----------
    values_text : ipywidgets.Textarea
        The ``name = value`` pairs typed for the numeric panel (they win over the set).
    numeric_view : ipywidgets.HTML
        The numbers of the last evaluation, or why there are none.
    """

    def __init__(self, source: Any, values: Mapping[Any, Any] | None = None,
                 **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self._source = source
        self._given = None if values is None else {
            (k if isinstance(k, str) else k.name): v for k, v in values.items()}
        self.model: Model | None = None
        self.result: Any = None
        self.numbers: np.ndarray | None = None  # the last evaluation
        self._pseudo_inverse = False  # the model shown is a non-square J, to invert numerically
        self._computed: tuple[Any, ...] | None = None  # the _choice() of the last compute
        self._shown: ModelSpec | None = None  # the entry of the model shown
        self._options: dict[str, widgets.Widget] = {}
        menus = [m for m in MENUS if available_entries(m)]
        self._menu = widgets.ToggleButtons(options=menus, value=menus[0] if menus else None,
                                           style={"button_width": "120px"})
        self._entry = widgets.Dropdown(description="model",
                                       layout=widgets.Layout(width="420px"))
        self._option_box = widgets.HBox(layout=widgets.Layout(flex_flow="row wrap"))
        self._language = widgets.Dropdown(options=_languages(), value="C"
                                          if "C" in _languages() else None,
                                          description="code", layout=widgets.Layout(
                                              width="180px"))
        self._compute = widgets.Button(description="Compute", button_style="primary",
                                       icon="play")
        self.ops_label = widgets.HTML()
        self.equations = widgets.HTMLMath(layout=widgets.Layout(max_height="340px",
                                                                overflow="auto"))
        self.code_view = widgets.HTML(layout=widgets.Layout(max_height="260px",
                                                            overflow="auto"))
        self._download = widgets.HTML()
        self._wanted_language = self._language.value  # what the user chose last
        self._offering = False  # the menu, not the user, is changing the languages
        self.values_text = widgets.Textarea(
            placeholder=_PLACEHOLDER,
            layout=widgets.Layout(width="520px", height="56px"))
        self._use_set = widgets.Checkbox(value=True, indent=False,
                                         description="and the robot's parameter set")
        self._evaluate = widgets.Button(description="Evaluate", icon="calculator",
                                        tooltip="The model shown at these values")
        self._evaluate.on_click(lambda _: self.evaluate())
        self.numeric_view = widgets.HTML(layout=widgets.Layout(overflow="auto"))
        numeric = widgets.VBox([
            widgets.HTML("<b>Numeric values</b>"),
            widgets.HBox([self.values_text, widgets.VBox([self._use_set, self._evaluate])]),
            self.numeric_view])
        numeric.add_class("symoro-numeric-panel")
        self._menu.observe(lambda _: self._fill_entries(), names="value")
        self._entry.observe(lambda _: self._fill_options(), names="value")
        self._language.observe(self._language_chosen, names="value")
        self._compute.on_click(lambda _: self.compute())
        self.children = (
            self._menu, widgets.HBox([self._entry, self._compute]), self._option_box,
            self.ops_label, self.equations, numeric,
            widgets.HBox([self._language, self._download],
                         layout=widgets.Layout(align_items="center")),
            self.code_view)
        self.add_class("symoro-menu")
        if hasattr(source, "observe"):
            source.observe(self._robot_changed_outside, names="robot")
        self._fill_entries()

    # -- the robot ---------------------------------------------------------------------
    @property
    def robot(self) -> Robot:
        robot = getattr(self._source, "robot", self._source)
        if not isinstance(robot, Robot):
            raise TypeError(f"ModelMenu needs a Robot or a RobotEditor, got {robot!r}")
        return robot

    def _robot_changed_outside(self, change: Mapping[str, Any]) -> None:
        self._fill_entries(keep=True)
        if self.model is not None:
            self.ops_label.value += (" <span style='color: #d62728'>(robot changed: press "
                                     "Compute)</span>")

    # -- choosing ----------------------------------------------------------------------
    def _fill_entries(self, keep: bool = False) -> None:
        robot = self.robot
        entries = [e for e in available_entries(self._menu.value) if e.applies(robot)]
        current = self._entry.value
        self._entry.options = [(e.label, e) for e in entries]
        if keep and current in entries:
            self._entry.value = current
        elif entries:
            self._entry.value = entries[0]
        self._fill_options()

    def _fill_options(self) -> None:
        entry: ModelSpec | None = self._entry.value
        self._options = {}
        if entry is None:
            self._option_box.children = ()
            return
        robot = self.robot
        accepted = _parameters(entry.resolve())
        base = _base_option(entry)
        for option in entry.options + ((base,) if base is not None else ()):
            if not option.applies(robot):  # e.g. "tree" for a robot that is its own tree
                continue
            if option.name in accepted or option.name == _VIA_BASE_ROBOT:
                self._options[option.name] = self._option_widget(option, robot)
        self._option_box.children = tuple(self._options.values())

    def _option_widget(self, option: Option, robot: Robot) -> widgets.Widget:
        value = option.default(robot)
        style = {"description_width": "initial"}
        if option.kind in ("frame", "frame_or_world"):
            low = -1 if option.kind == "frame_or_world" else 0
            return widgets.BoundedIntText(value=value, min=low, max=robot.nf,
                                          description=option.label, style=style,
                                          layout=widgets.Layout(width="210px"))
        if option.kind == "choice":
            return widgets.Dropdown(options=option.choices, value=value,
                                    description=option.label, style=style,
                                    layout=widgets.Layout(width="220px"))
        return widgets.Checkbox(value=bool(value), description=option.label, indent=False)

    def select(self, menu: str, label: str, **options: Any) -> None:
        """Choose an entry (``menu.select("Kinematic", "Jacobian matrix", n=6, i=3, j=4)``)."""
        if menu not in self._menu.options:
            raise ValueError(f"no menu {menu!r}; available: {', '.join(self._menu.options)}")
        self._menu.value = menu
        labels = {e.label: e for _, e in self._entry.options}
        if label not in labels:
            raise ValueError(f"no entry {label!r} in {menu}; available: "
                             f"{', '.join(labels)}")
        self._entry.value = labels[label]
        for name, value in options.items():
            if name not in self._options:
                raise ValueError(f"{label} takes no option {name!r}; options: "
                                 f"{', '.join(self._options) or 'none'}")
            self._options[name].value = value

    @property
    def options(self) -> dict[str, Any]:
        return {name: w.value for name, w in self._options.items()}

    # -- computing ---------------------------------------------------------------------
    def compute(self) -> Any:
        """Compute the chosen model for the current robot and show it."""
        entry: ModelSpec | None = self._entry.value
        if entry is None:
            self.ops_label.value = "<i>no model available in this menu yet</i>"
            return None
        self._computed = self._choice()
        function = entry.resolve()
        start = time.perf_counter()
        options = self.options
        robot = self.robot
        try:
            if options.pop(_VIA_BASE_ROBOT, False):
                robot = base_robot(robot)
            result = function(robot, **options)
        except Exception as exc:  # any model error is shown in the menu, with its type
            self.model, self.result, self._shown = None, None, None
            self._pseudo_inverse, self.numbers, self.numeric_view.value = False, None, ""
            jacobian = self._non_square_jacobian(entry, robot, options)
            if jacobian is not None:
                return self._show_non_square(entry, jacobian)
            label = html.escape(entry.label or entry.name)
            self.ops_label.value = (f"<span style='color: #d62728'>{label}"
                                    f": {type(exc).__name__}: {html.escape(str(exc))}</span>")
            self.equations.value, self.code_view.value, self._download.value = "", "", ""
            return None
        elapsed = time.perf_counter() - start
        self.result, self._shown = result, entry
        self._offer_languages(entry)
        self._pseudo_inverse, self.numbers, self.numeric_view.value = False, None, ""
        self.model = result if isinstance(result, Model) else getattr(result, "model", None)
        if isinstance(self.model, Model):
            self.ops_label.value = (
                f"<b>{html.escape(self.model.title)}</b>: {len(self.model.equations)} "
                f"equations, <span class='symoro-ops'>{html.escape(ops_text(self.model))}"
                f"</span> <small>(computed in {elapsed:.2f} s)</small>")
            self.equations.value = (_matrix_html(self.model)
                                    + model_html(self.model, max_equations=20, header=False))
            self.values_text.placeholder = self._example_values(self.model)
        else:
            self.ops_label.value = f"<b>{html.escape(entry.label or entry.name)}</b>"
            shown = getattr(result, "_repr_html_", None)
            self.equations.value = shown() if callable(shown) else \
                f"<pre>{html.escape(repr(result))}</pre>"
        self._show_code()
        return result

    @staticmethod
    def _non_square_jacobian(entry: ModelSpec, robot: Robot,
                             options: Mapping[str, Any]) -> Model | None:
        """For the inverse Jacobian that failed, the Jacobian if it is not square."""
        if entry.name != "ijac":
            return None
        try:
            jacobian: Model = registry.model_spec("jac").resolve()(robot, **options)
        except Exception:  # the Jacobian fails too: its own error is the one to show
            return None
        rows, cols = jacobian.result.shape
        return jacobian if rows != cols else None

    def _show_non_square(self, entry: ModelSpec, jacobian: Model) -> Model:
        """A non-square Jacobian has no inverse: say so in one line, show J, offer J⁺."""
        rows, cols = jacobian.result.shape
        self.model, self.result, self._shown = jacobian, jacobian, registry.model_spec("jac")
        self._pseudo_inverse = True
        self.ops_label.value = (
            f"<span class='symoro-note'><b>{html.escape(entry.label or entry.name)}</b>: "
            f"{html.escape(jacobian.title)} is {rows} &times; {cols}, not square, so it has "
            "no inverse; shown: the Jacobian, and <i>Evaluate</i> gives its pseudo-inverse "
            "J<sup>+</sup> at the values.</span>")
        self.equations.value = (_matrix_html(jacobian)
                                + model_html(jacobian, max_equations=20, header=False))
        self._show_code()
        return jacobian

    # -- numbers -----------------------------------------------------------------------
    def _choice(self) -> tuple[Any, ...]:
        """What a computation depends on: the entry, its options and the robot."""
        return (self._entry.value, self.options, self.robot)

    def parameter_set(self) -> dict[str, float]:
        """The values the menu was given, else the sample robot's (empty if neither)."""
        return dict(self._given) if self._given is not None else _sample_values(self.robot)

    def evaluate(self) -> np.ndarray | None:
        """The model shown (computed first if there is none) at the values typed, on top of
        the robot's parameter set; shown in :attr:`numeric_view`.  A missing value, a bad
        pair or a model without numbers is one message there, not an exception."""
        self.numbers = None
        if self._computed != self._choice():  # the entry, its options or the robot changed
            self.compute()
        if self.model is None and self.result is None:
            self.numeric_view.value = _note("nothing to evaluate: the model did not compute")
            return None
        model = self.model
        if model is None:
            self.numeric_view.value = _note(f"{self.result.__class__.__name__} has no "
                                            "numeric form")
            return None
        typed = self._typed(model)
        if typed is None:
            return None
        values = {**(self.parameter_set() if self._use_set.value else {}), **typed}
        missing = [s.name for s in model.inputs if s.name not in values]
        if missing:
            self.numeric_view.value = _note(
                f"{model.name}: no value for {', '.join(missing)} — type them as "
                "name = value")
            return None
        try:
            numbers = np.asarray(model.numeric(values), dtype=float)
            if self._pseudo_inverse:
                numbers = np.linalg.pinv(numbers)
        except Exception as exc:  # a model that cannot be evaluated says why, in one line
            self.numeric_view.value = _note(f"{model.name}: {type(exc).__name__}: {exc}")
            return None
        title = (f"pseudo-inverse J+ of {model.title}" if self._pseudo_inverse
                 else model.title)
        self.numbers = numbers
        self.numeric_view.value = _numeric_html(numbers, title)
        return numbers

    def _typed(self, model: Model) -> dict[str, float] | None:
        """The values typed, or None with the reason shown: a bad pair, or a name that is no
        symbol of the model or the robot (a typo would otherwise be ignored)."""
        try:
            typed = parse_values(self.values_text.value)
        except ValueError as exc:
            self.numeric_view.value = _note(str(exc))
            return None
        known = {s.name for s in model.inputs} | set(self.robot.symbol_names()) \
            | set(self.parameter_set())
        unknown = [name for name in typed if name not in known]
        if unknown:
            self.numeric_view.value = _note(
                f"{', '.join(unknown)}: not a symbol of {model.name} or of {self.robot.name}")
            return None
        return typed

    def _example_values(self, model: Model) -> str:
        """A placeholder that evaluates: ``name = 0.1`` for each input without a value."""
        given = self.parameter_set() if self._use_set.value else {}
        needed = [s.name for s in model.inputs if s.name not in given]
        return ", ".join(f"{name} = 0.1" for name in needed) if needed else _PLACEHOLDER

    def _offer_languages(self, entry: ModelSpec) -> None:
        """Only the languages the entry prints in; the user's last choice where it can."""
        labels = [registry.LANGUAGES[name].label for name in entry.languages]
        if list(self._language.options) == labels:
            return
        self._offering = True
        try:
            self._language.options = labels
            self._language.value = (self._wanted_language if self._wanted_language in labels
                                    else labels[0] if labels else None)
        finally:
            self._offering = False

    def _language_chosen(self, change: Mapping[str, Any]) -> None:
        if not self._offering:
            self._wanted_language = change["new"]
        self._show_code()

    def code(self, language: str | None = None) -> str:
        """The code (or listing) of the model shown, in ``language`` (default: the one
        chosen), one of the labels of :data:`symoro.models.LANGUAGES`."""
        target = self.model if self.model is not None else self.result
        if target is None or self._shown is None:
            raise ValueError("no model computed yet: call compute()")
        lang = _BY_LABEL[language or self._language.value]
        if lang.name not in self._shown.languages:
            labels = [registry.LANGUAGES[name].label for name in self._shown.languages]
            raise ValueError(f"{self._shown.label} prints as {' or '.join(labels)}, "
                             f"not {lang.label}")
        source: str = getattr(target, lang.method)()
        return source

    def _show_code(self) -> None:
        if self._shown is None or self._language.value is None:
            self.code_view.value, self._download.value = "", ""
            return
        try:
            source = self.code()
        except Exception as exc:  # a printer that cannot write this model says why
            self.code_view.value = (f"<span style='color: #d62728'>{type(exc).__name__}: "
                                    f"{html.escape(str(exc))}</span>")
            self._download.value = ""
            return
        extension = _BY_LABEL[self._language.value].extension
        name = self.model.name if self.model is not None else self._shown.name
        filename = html.escape(f"{self.robot.name}_{name}.{extension}")
        data = base64.b64encode(source.encode("utf-8")).decode("ascii")
        self._download.value = (
            f'<a download="{filename}" href="data:text/plain;charset=utf-8;base64,{data}" '
            f'class="symoro-download" style="margin-left: 1em">&#x2B07; Download '
            f'{filename}</a>')
        self.code_view.value = (f"<pre style='font-size: 85%; line-height: 1.25'>"
                                f"{html.escape(source)}</pre>")

    def snapshot_html(self) -> str:
        """The model shown, as HTML: what a notebook saved without widget state shows in
        place of the menu, untrusted or without a kernel."""
        shown = (model_html(self.model, max_equations=20) if self.model is not None
                 else "<p>no model computed yet</p>")
        return (f"<div class='symoro-menu-snapshot'><p><i>The model menu of "
                f"{html.escape(self.robot.name)} (run the notebook to choose a model)</i></p>"
                f"{shown}</div>")

    def __repr__(self) -> str:
        entry = self._entry.value
        shown = f", showing {self.model.name}" if self.model is not None else ""
        return (f"<ModelMenu {self._menu.value} / {entry.label if entry else '-'} for "
                f"{self.robot.name}{shown}>")
