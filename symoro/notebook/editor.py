"""An ipywidgets editor of a robot's parameter tables, reading and writing ``.par`` files.

The editor plays the part of SYMORO+'s main window and its *Robot* menu (guide §5.4): *New*
asks for the number of links and joints, the structure (simple, tree, closed loop) and
whether the base floats or rolls, and fills the tables with the defaults of guide §5.4.1
(revolute joints, zero geometric parameters except the joint variables, a(j) and μj, general
symbolic dynamic parameters).  Then every cell of the geometric, dynamic, joint and base
tables can be edited.

Every cell is read by the restricted expression grammar of
:func:`symoro.io.expr.parse_expression` as it is typed — a cell can never run code.  A cell
that does not parse, or that would make an invalid robot (a(j) ≥ j, a revolute joint without
a joint variable…), is outlined in red (CSS class ``symoro-invalid``) with the error message
in its tooltip and in the status line, and the robot stays as it was.  Otherwise
:attr:`RobotEditor.robot` (a ``traitlets`` trait: ``editor.observe(callback, names="robot")``)
becomes the new, validated robot.

Examples
--------
>>> from symoro.robot import Robot
>>> editor = RobotEditor(Robot.serial(2, name="RR"))
>>> editor.set_cell("frame", 2, "d", "L1")
True
>>> editor.robot.frame(2).d
L1
>>> editor.set_cell("frame", 2, "d", "__import__('os')")
False
>>> print(editor.errors[("frame", 2, "d")])
d, frame 2: cannot parse "__import__('os')" at column 1: name '__import__' is reserved
>>> editor.robot.frame(2).d                  # unchanged
L1
"""

from __future__ import annotations

import base64
import dataclasses
import html
from pathlib import Path
from typing import Any, Mapping

import ipywidgets as widgets
import traitlets

from symoro.io.expr import ExpressionError, parse_expression
from symoro.io.par import ParError, dumps_par, load_par, loads_par, read_text, save_par
from symoro.notebook.display import format_value, robot_html
from symoro.notebook.widgets_compat import (
    HTMLStyle,
    Snapshot,
    TextStyle,
    forget_upload,
    tab,
    uploaded,
)
from symoro.robot import (
    BASE_FIELDS,
    BASE_MOTION_FIELDS,
    DYNAMIC_FIELDS,
    GEOMETRIC_FIELDS,
    JOINT_FIELDS,
    STRUCTURE_FIELDS,
    Frame,
    Joint,
    Link,
    Robot,
    RobotError,
    Structure,
    check_sizes,
    check_structure,
    indexed_name,
)

__all__ = ["RobotEditor", "new_robot", "CellKey"]

#: A cell: ``(table, index, field)`` — table "frame", "link", "joint" or "base"; for the
#: base, index is the component (0-based) and field the vector ("G", "Z", "W0"…).
CellKey = tuple[str, Any, str]

#: The *New* button, and the same button asking to confirm.
_NEW, _CONFIRM = "New robot", "Replace the tables?"

_INTEGER_FIELDS = {*STRUCTURE_FIELDS, "eta"}
_BASE_SIZES = {name: 16 if name == "Z" else 3 for name in BASE_FIELDS}
# Invalid cells get this class; the rule lives in the editor (an HTML widget's <style>), so
# that the hundreds of cells share one Layout and one style model instead of one each.
_CSS = ("<style>.symoro-editor .symoro-invalid input {border: 2px solid #d62728 !important;"
        " background: #fdecea;}</style>")
_STRUCTURES = [("simple (serial)", 0), ("tree", 1), ("closed loop", 2)]
_TAB_TITLES = ("Geometric", "Dynamic", "Joints", "Base")
_HEADERS = {"ant": "a(j)", "sigma": "σ", "mu": "μ", "gamma": "γ", "b": "b", "alpha": "α",
            "d": "d", "theta": "θ", "r": "r", "eta": "η", "k": "k"}


def new_robot(nl: int, nj: int | None = None, structure: int | Structure = 0, *,
              is_floating: bool = False, is_mobile: bool = False,
              name: str = "robot") -> Robot:
    """The default robot of SYMORO+'s *Robot → New* (guide §5.4.1).

    All joints revolute, geometric parameters zero except the joint variables ``thj``, a(j)
    and μj; for closed loops (NJ > NL, NF = NL + 2B) the cut joints NL+1..NJ hang on link NL
    and are passive, and the closing frames NJ+1..NF are fixed frames on the base, to be
    edited.  Dynamic parameters are general symbols.

    >>> new_robot(3, 4, 2)
    <Robot 'robot': closed loop, NL=3, NJ=4, NF=5>
    >>> new_robot(2, structure=1).structure
    <Structure.TREE: 1>
    """
    nj = nl if nj is None else nj
    loops = nj - nl
    nf = nj + loops
    # the robot's own checks, before the tables are built from the sizes
    check_sizes(nl, nj, nf)
    check_structure(structure, nl, nj, range(nf))
    ant = list(range(nf))
    sigma, mu = [0] * nf, [1] * nf
    for k in range(nl + 1, nj + 1):   # cut joints: passive, hung on the last link
        ant[k - 1], mu[k - 1] = nl, 0
    for k in range(nj + 1, nf + 1):   # closing frames: fixed, on the base until edited
        ant[k - 1], sigma[k - 1], mu[k - 1] = 0, 2, 0
    return Robot.from_table(name, ant=ant, sigma=sigma, mu=mu, nl=nl, nj=nj,
                            structure=structure, is_floating=is_floating,
                            is_mobile=is_mobile)


def _parse(text: str, integer: bool, where: str) -> Any:
    try:
        value = parse_expression(text)
    except ExpressionError as exc:
        raise ValueError(f"{where}: {exc}") from None
    if integer:
        if not value.is_Integer:
            raise ValueError(f"{where}: expected an integer, got {text.strip()!r}")
        return int(value)
    return value


def _where(key: CellKey) -> str:
    table, index, field = key
    if table == "base":
        return f"{field}[{index + 1}]"
    return f"{field}, {table} {index}"


def _close_tree(widget: widgets.Widget) -> None:
    for child in getattr(widget, "children", ()):
        _close_tree(child)
    widget.close()


def _table_problem(columns: Any, fields: set[str]) -> str | None:
    """Why ``columns`` is not a geometric table of :meth:`RobotEditor.set_table`, or None."""
    if not isinstance(columns, Mapping) or not columns:
        return "the table must be a dict of columns: {field: [one entry per frame]}"
    unknown = sorted(set(map(str, columns)) - fields)
    if unknown:
        return (f"the geometric table has no field {', '.join(unknown)} "
                f"(its fields: {', '.join(sorted(fields))})")
    if not all(isinstance(c, (list, tuple)) for c in columns.values()) \
            or len({len(c) for c in columns.values()}) != 1:
        return "every column needs one entry per frame, the same number in each"
    return None


class RobotEditor(Snapshot, widgets.VBox):
    """The parameter tables of a robot as editable cells (guide §5.4).

    Parameters
    ----------
    robot : Robot, optional
        The robot to edit; by default a new 3-joint serial robot.

    Attributes
    ----------
    robot : Robot
        The current valid robot (a trait: observe it to follow the edits).
    errors : dict
        ``{cell key: message}`` of the cells that are invalid right now.
    """

    robot = traitlets.Instance(Robot)
    errors: traitlets.Dict[CellKey, str] = traitlets.Dict()

    def __init__(self, robot: Robot | None = None, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self._cells: dict[CellKey, widgets.Text] = {}
        self._values: dict[CellKey, Any] = {}
        self._quiet = False          # True while the editor itself rewrites cells
        self._from_cells = False     # True while the robot is set from the cells
        self._status = widgets.HTML()
        self._cell_layout = widgets.Layout(width="auto", min_width="56px")
        self._cell_style = TextStyle()
        self._label_layout = widgets.Layout(align_self="center")
        self._label_style = HTMLStyle()
        self._summary = widgets.HTML()
        self._download = widgets.HTML()
        self._header = self._make_header()
        # The four pages stay for the editor's life and only their content is replaced: the
        # front end loses the tab selection (and shows a blank area) when a Tab's children
        # are replaced while its selected_index stays 0, which is what loading a .par did.
        self._pages = tuple(widgets.Box(layout=widgets.Layout(width="100%"))
                            for _ in _TAB_TITLES)
        self._tabs = tab(self._pages, _TAB_TITLES)
        self.children = (widgets.HTML(_CSS), self._header, self._summary, self._tabs,
                         self._status)
        self.add_class("symoro-editor")
        self.observe(self._on_robot, names="robot")
        self.robot = robot if robot is not None else new_robot(3, name="robot")

    # -- header: New / Load / Save ---------------------------------------------------------
    def _make_header(self) -> widgets.Widget:
        small = widgets.Layout(width="150px")
        self._name = widgets.Text(description="name", layout=widgets.Layout(width="220px"))
        self._name.observe(self._name_changed, names="value")
        self._nl = widgets.BoundedIntText(value=3, min=1, max=80, description="NL",
                                          layout=small)
        self._nj = widgets.BoundedIntText(value=3, min=1, max=100, description="NJ",
                                          layout=small)
        self._type = widgets.Dropdown(options=_STRUCTURES, value=0, description="type",
                                      layout=widgets.Layout(width="230px"))
        self._floating = widgets.Checkbox(description="floating base", indent=False,
                                          layout=widgets.Layout(width="120px"))
        self._mobile = widgets.Checkbox(description="mobile base", indent=False,
                                        layout=widgets.Layout(width="110px"))
        new = self._new_button = widgets.Button(
            description=_NEW, icon="file", tooltip="A new robot with these sizes (guide §5.4.1)")
        new.on_click(lambda _: self._new_clicked())
        self._upload = widgets.FileUpload(accept=".par", multiple=False,
                                          description="Load .par")
        self._forgetting = False  # True while the editor empties the upload's content
        self._upload.observe(self._uploaded, names="value")
        row1 = widgets.HBox([self._name, self._nl, self._nj, self._type])
        row2 = widgets.HBox([self._floating, self._mobile, new, self._upload, self._download],
                            layout=widgets.Layout(align_items="center"))
        return widgets.VBox([row1, row2])

    def _new_clicked(self) -> None:
        """The *New* button: the first click asks (the tables are replaced, not saved), the
        second one starts the new robot."""
        if self._new_button.description == _NEW:
            self._new_button.description, self._new_button.button_style = _CONFIRM, "warning"
            self.report(f"New robot: click \u201c{_CONFIRM}\u201d to replace the tables of "
                        f"{self.robot.name} (save them first with \u201cSave\u201d)")
            return
        self._reset_new_button()
        self.new(self._nl.value, self._nj.value, self._type.value,
                 is_floating=self._floating.value, is_mobile=self._mobile.value,
                 name=self._name.value or "robot")

    def _reset_new_button(self) -> None:
        if self._new_button.description != _NEW:
            self._new_button.description, self._new_button.button_style = _NEW, ""
            self._show_errors()

    def new(self, nl: int, nj: int | None = None, structure: int = 0, *,
            is_floating: bool = False, is_mobile: bool = False, name: str = "robot") -> None:
        """Start a new robot (the *New* button); an impossible shape is reported, not raised."""
        try:
            robot = new_robot(nl, nj, structure, is_floating=is_floating,
                              is_mobile=is_mobile, name=name)
        except RobotError as exc:
            self.report(f"New robot: {exc}")
            return
        self.robot = robot

    def load(self, source: str | Path, *, text: bool = False) -> None:
        """Read a ``.par`` file (a path, or its content with ``text=True``)."""
        try:
            robot = loads_par(str(source)) if text else load_par(source)
        except (ParError, OSError) as exc:
            self.report(str(exc))
            return
        self._show_robot(robot)

    def save(self, path: str | Path) -> None:
        """Write the current robot to a ``.par`` file."""
        save_par(self.robot, path)

    def par_text(self) -> str:
        """The ``.par`` text of the current robot."""
        return dumps_par(self.robot)

    def _uploaded(self, change: Mapping[str, Any]) -> None:
        files = uploaded(change["new"])
        if not files or self._forgetting:
            return
        item = files[0]
        data = bytes(item["content"])
        # Forget the bytes but keep the file: the button's counter (the number of files in
        # its value) then reads 1, and the same file uploaded again differs from this entry
        # (it has content), so it is read again (e.g. to undo the edits).
        self._forgetting = True
        try:
            forget_upload(self._upload, item)
        finally:
            self._forgetting = False
        try:
            robot = loads_par(read_text(data), filename=item.get("name", "<upload>"))
        except ParError as exc:
            self.report(str(exc))
            return
        self._show_robot(robot)

    def _show_robot(self, robot: Robot) -> None:
        """A robot read from a file, shown from its geometric table.  The same robot read
        again (to undo the edits) rebuilds the tables: the trait does not fire for an equal
        value, and the invalid cells and their messages must go."""
        if robot == self.robot:
            self._build_tables(robot)
        else:
            self.robot = robot
        self._tabs.selected_index = 0

    def _refresh_download(self) -> None:
        try:
            content = self.par_text()
        except ValueError as exc:  # a name that a .par header cannot hold
            self._download.value = f"<i>{html.escape(str(exc))}</i>"
            return
        data = base64.b64encode(content.encode("utf-8")).decode("ascii")
        filename = html.escape(f"{self.robot.name}.par")
        self._download.value = (
            f'<a download="{filename}" href="data:text/plain;charset=utf-8;base64,{data}" '
            f'class="symoro-download" style="margin-left: 1em">&#x2B07; Save {filename}</a>')

    # -- tables ----------------------------------------------------------------------------
    def _on_robot(self, change: Mapping[str, Any]) -> None:
        robot: Robot = change["new"]
        self._reset_new_button()  # a question about the tables shown before
        if not self._from_cells:
            self._build_tables(robot)
        self._summary.value = (
            f"<span class='symoro-summary'>{html.escape(repr(robot))}</span>")
        self._refresh_download()

    def _build_tables(self, robot: Robot) -> None:
        for page in self._pages:  # free the old cells' comms in the front end
            for child in page.children:
                _close_tree(child)
        self._cells, self._values = {}, {}
        self.errors = {}
        self._quiet = True
        try:
            self._name.value = robot.name
            self._nl.value, self._nj.value = robot.nl, robot.nj
            self._type.value = int(robot.structure)
            self._floating.value, self._mobile.value = robot.is_floating, robot.is_mobile
        finally:
            self._quiet = False
        geometric = self._grid("frame", [(f.j, f) for f in robot.frames], GEOMETRIC_FIELDS)
        dynamic = self._grid("link", [(link.j, link) for link in robot.links], DYNAMIC_FIELDS)
        joints = self._grid("joint", [(jt.j, jt) for jt in robot.joints], JOINT_FIELDS)
        base = self._base_grid(robot)
        for page, table in zip(self._pages, (geometric, dynamic, joints, base), strict=True):
            page.children = (table,)
        self._show_errors()

    def _text(self, key: CellKey, value: Any) -> widgets.Text:
        text = format_value(value)
        cell = widgets.Text(value=text, continuous_update=True, layout=self._cell_layout,
                            style=self._cell_style)
        cell.observe(lambda change, key=key: self._edited(key, change["new"]), names="value")
        self._cells[key] = cell
        self._values[key] = value
        return cell

    def _label(self, text: str) -> widgets.HTML:
        return widgets.HTML(f"<b>{text}</b>", layout=self._label_layout,
                            style=self._label_style)

    def _grid(self, table: str, rows: list[tuple[int, Any]], fields: tuple[str, ...],
              ) -> widgets.Widget:
        labels = [self._label(_HEADERS.get(f, f)) for f in ("j",) + fields]
        items: list[widgets.Widget] = labels
        for j, row in rows:
            items.append(self._label(str(j)))
            items.extend(self._text((table, j, f), getattr(row, f)) for f in fields)
        width = "64px" if len(fields) > 10 else "minmax(64px, 1fr)"
        grid = widgets.GridBox(items, layout=widgets.Layout(
            grid_template_columns=f"28px repeat({len(fields)}, {width})",
            grid_gap="2px 4px", width="100%" if len(fields) <= 10 else "auto"))
        grid.add_class(f"symoro-{table}-table")
        return widgets.Box([grid], layout=widgets.Layout(overflow="auto", width="100%"))

    def _base_grid(self, robot: Robot) -> widgets.Widget:
        rows = []
        for name in ("G", *BASE_MOTION_FIELDS):
            cells = [self._text(("base", i, name), v) for i, v in enumerate(getattr(robot, name))]
            rows.append(widgets.HBox([widgets.HTML(f"<b>{name}</b>",
                                                   layout=widgets.Layout(width="40px"))]
                                     + cells))
        z_cells = [self._text(("base", i, "Z"), v) for i, v in enumerate(robot.Z)]
        z_grid = widgets.GridBox(z_cells, layout=widgets.Layout(
            grid_template_columns="repeat(4, 80px)", grid_gap="2px 4px"))
        return widgets.HBox([
            widgets.VBox([widgets.HTML("<b>Gravity and base motion</b> (x, y, z)")] + rows),
            widgets.VBox([widgets.HTML("<b>Z</b> = <sup>-1</sup>T<sub>0</sub> (row-major)"),
                          z_grid])], layout=widgets.Layout(grid_gap="2em"))

    def cell(self, table: str, index: Any, field: str) -> widgets.Text:
        """The Text widget of a cell (``editor.cell("frame", 3, "d")``)."""
        return self._cells[(table, index, field)]

    def set_cell(self, table: str, index: Any, field: str, text: str) -> bool:
        """Type ``text`` into a cell, as a user would; True if the robot accepted it."""
        self.cell(table, index, field).value = text
        return (table, index, field) not in self.errors

    def set_table(self, columns: Any) -> bool:
        """Type a whole geometric table into a new robot of its size; True if all was accepted.

        ``columns`` maps fields of the geometric table (``"sigma"``, ``"alpha"``, ``"d"``,
        ``"theta"``, ``"r"``…) to one entry per frame, each a number or the text a cell
        reads.  The editor first starts a new serial robot with one joint per entry, so that
        nothing of the previous robot survives a table that is wrong; then each cell is typed
        in, as :meth:`set_cell` does.  Anything but a dict of columns of one length and of
        known fields is refused with one message in the status line; a refused cell is red,
        with its message in :attr:`errors`.

        >>> editor = RobotEditor()
        >>> editor.set_table({"sigma": [0, 1], "d": [0, "L1"]})
        True
        >>> editor.set_table([[0, 0, 0]]), editor.robot.nl
        (False, 2)
        >>> editor.set_table({"d": [0, "L2**"]}), list(editor.errors.values())
        (False, ["d, frame 2: cannot parse 'L2**' at column 5: unexpected end of text"])
        """
        problem = _table_problem(columns, {key[2] for key in self._cells if key[0] == "frame"})
        size = len(next(iter(columns.values()))) if problem is None else self.robot.nl
        self.new(max(size, 1), name=self.robot.name)
        if problem is not None or size == 0:
            self.report(f"table: {problem or 'a robot needs at least one frame'}")
            return False
        for field, column in columns.items():
            for j, text in enumerate(column, start=1):
                self.set_cell("frame", j, field, str(text))
        return not self.errors

    # -- editing ---------------------------------------------------------------------------
    def _name_changed(self, change: Mapping[str, Any]) -> None:
        if self._quiet:
            return
        name = change["new"].strip()
        if not name:
            self.report("name: the robot needs a name")
            return
        self._accept(dataclasses.replace(self.robot, name=name))

    def _edited(self, key: CellKey, text: str) -> None:
        if self._quiet:
            return
        self._reset_new_button()  # asked about the tables before this edit
        errors: dict[CellKey, str] = dict(self.errors)
        try:
            value = _parse(text, key[2] in _INTEGER_FIELDS, _where(key))
        except ValueError as exc:
            errors[key] = str(exc)
            self._set_errors(errors)
            return
        previous = self._values[key]
        self._values[key] = value
        errors.pop(key, None)
        if key[2] == "sigma" and value != previous:
            self._swap_joint_variable(key[1], previous, value)
        try:
            robot = self._robot_from_cells()
        except (RobotError, ValueError, TypeError) as exc:
            # the robot's message names its own field; another message gets the cell's name
            named = isinstance(exc, RobotError) and exc.field == key[2]
            errors[key] = str(exc) if named else f"{_where(key)}: {exc}"
            self._set_errors(errors)
            return
        # the robot is valid: errors that only a whole-table check found are gone
        self._set_errors({k: m for k, m in errors.items() if self._is_parse_error(k)})
        self._accept(robot)

    def _is_parse_error(self, key: CellKey) -> bool:
        try:
            _parse(self._cells[key].value, key[2] in _INTEGER_FIELDS, _where(key))
        except ValueError:
            return True
        return False

    def _swap_joint_variable(self, j: int, old: int, new: int) -> None:
        """Changing σ moves the default joint variable between θ and r (guide §5.4.1)."""
        theta, r = self._cells[("frame", j, "theta")], self._cells[("frame", j, "r")]
        wide = self.robot.wide  # the names of Robot.from_table's defaults
        names = {0: indexed_name("th", j, wide=wide), 1: indexed_name("r", j, wide=wide)}
        current = {0: theta.value.strip(), 1: r.value.strip()}
        if old in names and current.get(old) == names[old]:
            self._write(("frame", j, "theta" if old == 0 else "r"), "0")
        if new in names and current.get(new) in ("0", ""):
            self._write(("frame", j, "theta" if new == 0 else "r"), names[new])

    def _write(self, key: CellKey, text: str) -> None:
        self._quiet = True
        try:
            self._cells[key].value = text
        finally:
            self._quiet = False
        self._values[key] = _parse(text, key[2] in _INTEGER_FIELDS, _where(key))

    def _robot_from_cells(self) -> Robot:
        robot = self.robot
        v = self._values

        def row(cls: type, table: str, j: int, fields: tuple[str, ...]) -> Any:
            return cls(j=j, **{f: v[(table, j, f)] for f in fields})

        frames = tuple(row(Frame, "frame", f.j, GEOMETRIC_FIELDS) for f in robot.frames)
        links = tuple(row(Link, "link", link.j, DYNAMIC_FIELDS) for link in robot.links)
        joints = tuple(row(Joint, "joint", jt.j, JOINT_FIELDS) for jt in robot.joints)
        base = {name: tuple(v[("base", i, name)] for i in range(size))
                for name, size in _BASE_SIZES.items()}
        return robot.replace(frames=frames, links=links, joints=joints, **base)

    def _accept(self, robot: Robot) -> None:
        self._from_cells = True
        try:
            self.robot = robot
        finally:
            self._from_cells = False

    # -- errors ----------------------------------------------------------------------------
    def _set_errors(self, errors: dict[CellKey, str]) -> None:
        for key, cell in self._cells.items():
            message = errors.get(key)
            cell.tooltip = message
            if message:
                cell.add_class("symoro-invalid")
            else:
                cell.remove_class("symoro-invalid")
        self.errors = errors
        self._show_errors()

    def _show_errors(self, extra: str | None = None) -> None:
        lines = [html.escape(m) for m in self.errors.values()]
        if extra:
            lines.append(html.escape(extra))
        if lines:
            self._status.value = ("<div class='symoro-errors' style='color: #d62728'>"
                                  + "<br>".join(lines) + "</div>")
        else:
            self._status.value = ("<div class='symoro-ok' style='color: #2ca02c'>"
                                  "&#x2714; valid</div>")

    def snapshot_html(self) -> str:
        """The tables as HTML: what a notebook saved without widget state shows in place of
        the editor, untrusted or without a kernel."""
        return (f"<div class='symoro-editor-snapshot'><p><i>The editor of "
                f"{html.escape(self.robot.name)} (run the notebook to edit it)</i></p>"
                f"{robot_html(self.robot)}</div>")

    def report(self, message: str) -> None:
        """Show a message in the status line (load errors, viewer errors…)."""
        self._show_errors(message)

    def __repr__(self) -> str:
        return f"<RobotEditor {self.robot!r}, {len(self.errors)} invalid cell(s)>"
