"""The robot viewer widget: a meshcat scene of the MDH frames, with one slider per joint.

It puts together the pieces of the other layers:

* the numbers: :class:`symoro.numeric.kinematics.FrameKinematics` (the transforms
  ``sm.transform(robot, 0, j)`` compiled once, so moving a slider only evaluates a few dozen
  products) and, for closed loops (guide §1.5), :class:`symoro.numeric.loops.LoopSolver`,
  which solves the passive joints from the active ones so that each cut frame k and its
  closing frame k + B coincide (guide eq. 1.7) — when the loops cannot close at the initial
  values (actuators of zero length), the viewer looks for active values well inside the
  assembly region;
* the scene: :class:`symoro.notebook.scene.RobotScene` (triads, joints, link polylines,
  floor, and a URDF robot's visual meshes under its frames, ``urdf=``), kept as meshcat
  commands, shown two ways:

  - :meth:`RobotViewer.render_static` — a self-contained HTML page (the three.js viewer
    shipped in the meshcat wheel plus the scene), which needs no server and is saved with the
    notebook;
  - :meth:`RobotViewer.show` — a live view served by a meshcat server that this viewer starts
    (:class:`symoro.notebook.server.MeshcatServer`) and stops (:meth:`RobotViewer.close`, or
    a ``with`` block), with sliders; the server dies with the kernel.  The page reaches it
    through the Jupyter server (``jupyter-server-proxy``) when it can, so that the view works
    on a JupyterHub too (:func:`symoro.notebook.server.viewer_url`).

  Both outputs carry a PNG picture of the scene (:meth:`RobotScene.snapshot_png`, drawn by
  matplotlib in the kernel): JupyterLab shows a notebook's HTML only sanitised, without its
  iframe and scripts, until the notebook is trusted, and widgets only with a kernel.  The
  static scene's HTML holds the picture under its iframe (what an untrusted notebook shows)
  and its output also has it as ``image/png``; the live view's output has it as ``image/png``
  beside the widget (what JupyterLab shows when it cannot show the widget), and under the
  iframe in the widget's saved state.

Examples
--------
>>> from symoro.robot import Robot
>>> robot = Robot.serial(2, d=[0, 1])
>>> viewer = RobotViewer(robot)
>>> viewer.joint_names
('th1', 'th2')
>>> viewer.set_configuration({"th2": 1.5707963267948966})
>>> viewer.frame_transforms()[2][:3, 3].round(6).tolist()   # origin of frame 2 (index 2)
[1.0, 0.0, 0.0]
>>> "symoro/frames/2/joint" in viewer.scene_paths()
True
"""

from __future__ import annotations

import base64
import math
import time
import weakref
from typing import Any, Mapping, Sequence

import ipywidgets as widgets
import numpy as np
import sympy
from IPython.display import HTML

from symoro.io.urdf_mdh import UrdfMapping
from symoro.notebook.scene import (
    MESHCAT_MISSING,
    RobotScene,
    ViewerError,
    frame_geometry,
    missing_symbols,
    require_meshcat,
    scene_html,
    urdf_visuals,
)
from symoro.notebook.server import MeshcatServer, viewer_url
from symoro.numeric.kinematics import FrameKinematics
from symoro.numeric.loops import LoopSolver
from symoro.robot import Robot
from symoro.runtime.values import MissingValueError, names_to_values

__all__ = ["RobotViewer", "ViewerError", "MissingValuesError", "MeshcatServer", "scene_html",
           "StaticScene", "REVOLUTE_STEP"]

REVOLUTE_STEP = 0.001  # rad: finer than a degree, and 0.5 rad stays 0.5 rad on the grid
_MESH_OPTIONS = ("frames only", "meshes")  # the toggle's labels: False, True


class MissingValuesError(ViewerError, MissingValueError):
    """Numbers are missing for symbols of the geometric table: one message naming them all.

    A :class:`~symoro.runtime.values.MissingValueError` too, the one exception for a missing
    number (``except MissingValueError`` catches it as it catches the models' own), and a
    :class:`ViewerError`, as every failure of the viewer.

    In IPython the error shows as its message alone, without a traceback (the user's fix is
    in the message, not in symoro's code): ``_render_traceback_`` is IPython's hook for that.
    """

    def __init__(self, message: str, lengths: Sequence[str], angles: Sequence[str]) -> None:
        super().__init__(message)
        self.lengths, self.angles = list(lengths), list(angles)

    def _render_traceback_(self) -> list[str]:
        return [f"\x1b[0;31m{type(self).__name__}\x1b[0m: {self}"]


def _missing_message(name: str, lengths: Sequence[str], angles: Sequence[str]) -> str:
    parts = []
    if lengths:
        parts.append(f"the length(s) {', '.join(lengths)}")
    if angles:
        parts.append(f"the angle(s) {', '.join(angles)}")
    example = ", ".join(f"{n!r}: ..." for n in (list(lengths) + list(angles))[:3])
    message = (f"RobotViewer of {name!r}: no numeric value for {' and '.join(parts)}. "
               f"Pass them as values={{{example}}}")
    if lengths:
        message += (", or default_length=1.0 to draw every missing length as 1.0"
                    + (" (the angles are still needed)" if angles else ""))
    return message + "."


def _png_base64(png: bytes) -> str:
    return base64.b64encode(png).decode("ascii")


class StaticScene(HTML):  # type: ignore[misc]
    """The notebook output of :meth:`RobotViewer.render_static`: HTML and a PNG picture.

    ``data`` is the HTML: the self-contained scene in an ``<iframe srcdoc>`` stacked over an
    ``<img>`` of the picture (an untrusted notebook shows the HTML without its iframe: the
    picture remains).  The output bundle has the picture as ``image/png`` too, for the
    front ends and converters that show a PNG rather than HTML.
    """

    def __init__(self, html: str, png: bytes, name: str) -> None:
        super().__init__(html)
        self.png, self.name = png, name

    def _repr_png_(self) -> bytes:
        return self.png

    def __repr__(self) -> str:
        return f"<RobotViewer scene of {self.name!r}>"


class _LiveView(widgets.HBox):  # type: ignore[misc]
    """The live scene and its sliders, with a picture and a text form for saved notebooks."""

    viewer: Any = None
    snapshot: bytes | None = None

    def _repr_mimebundle_(self, **kwargs: Any) -> Any:
        # the picture at the time of display: what a notebook opened without a kernel (or
        # untrusted) shows instead of the widget, which needs both
        bundle = super()._repr_mimebundle_(**kwargs)
        if self.snapshot is not None and isinstance(bundle, dict):
            bundle["image/png"] = _png_base64(self.snapshot)
        return bundle

    def __repr__(self) -> str:
        viewer = self.viewer() if self.viewer is not None else None
        if viewer is None:
            return "<RobotViewer live view (closed)>"
        return (f"<RobotViewer live view of {viewer.robot.name!r}: "
                f"{len(viewer.joint_names)} sliders>")


class RobotViewer:
    """The MDH frames of a robot in a meshcat scene, with joint sliders.

    Parameters
    ----------
    robot : Robot
    values : mapping, optional
        Numbers for the symbolic parameters of the geometric table and of ``Z`` (a parameter
        set such as :func:`symoro.robots.values`); joint variables found there set the
        initial configuration.
    q : mapping, optional
        Initial joint values by name (``{"th2": 0.5}``); the others are 0.
    scale : float, optional
        Length of the frame axes; by default 0.22 × the reach of the initial configuration
        (the farthest frame origin from the base).
    default_length : float, optional
        The number for every length (a symbol of ``b``, ``d``, ``r`` or of the position of
        ``Z``) missing from ``values``, e.g. 1.0 to look at a new table before its numbers
        are known.  Without it, missing values raise :class:`MissingValuesError`, one message
        naming every symbol missing.
    urdf : UrdfMapping, optional
        The robot as read from a URDF (:func:`symoro.io.urdf_mdh.read_urdf`, whose
        ``mapping.robot`` is ``robot``; its ``values`` are used when ``values`` is not
        given): its links' visual meshes are drawn under the MDH frames
        (:func:`symoro.notebook.scene.urdf_visuals`), with a toggle "frames only" /
        "meshes" beside the sliders (:meth:`mesh_toggle`, :attr:`meshes`).
    meshes : bool
        Show the meshes at first (``True``) or the frames only.
    geometry : {"visual", "collision"}
        Which of the URDF's geometries to draw: the ``<visual>`` ones (default), or the
        ``<collision>`` ones, often much lighter meshes (STL) — a static page
        (:meth:`render_static`) then stays small, and its picture shows them too.
    package_dirs : mapping, optional
        ``package://NAME`` -> folder, for the meshes (:func:`symoro.io.urdf.resolve_mesh`).

    Notes
    -----
    The camera of meshcat orbits about the world origin, so the view is centred by shifting
    the whole scene and the floor grid together (distances are unchanged).

    Building the viewer builds the scene in memory only.  :meth:`render_static` shows it
    without a server; :meth:`show` starts a meshcat server (once) and returns the live view
    with sliders; :meth:`close` stops it.  ``with RobotViewer(robot) as viewer:`` closes it
    at the end of the block.
    """

    def __init__(self, robot: Robot, values: Mapping[str | sympy.Symbol, float] | None = None,
                 *, q: Mapping[str, float] | None = None, scale: float | None = None,
                 default_length: float | None = None, urdf: UrdfMapping | None = None,
                 meshes: bool = True, geometry: str = "visual",
                 package_dirs: Mapping[str, str] | None = None) -> None:
        if values is None and urdf is not None:
            values = urdf.values
        self.values = {k: float(v) for k, v in names_to_values(values).items()}
        self.default_length = default_length
        # the visuals belong to the URDF's robot: another robot (set_robot) is drawn without
        self._visuals = (urdf_visuals(urdf, package_dirs, geometry=geometry)
                         if urdf is not None else [])
        self._visual_robot = robot if urdf is not None else None
        self._meshes = bool(meshes)
        self._mesh_toggle: Any = None
        self.scene = RobotScene()
        self.server: MeshcatServer | None = None
        self._sliders: dict[str, Any] = {}
        self._values: dict[str, Any] = {}
        self._slider_box: Any = None
        self._loop_status: Any = None
        self._syncing = False
        self._widget: Any = None
        self._build(robot, q, scale)

    # -- building ------------------------------------------------------------------------
    def _numbers(self, robot: Robot) -> dict[str, float]:
        """``values``, with ``default_length`` for the missing lengths; else one error."""
        lengths, angles = missing_symbols(robot, self.values)
        values = dict(self.values)
        if self.default_length is not None:
            values.update({name: float(self.default_length) for name in lengths})
            lengths = []
        if lengths or angles:
            raise MissingValuesError(_missing_message(robot.name, lengths, angles),
                                     lengths, angles)
        return values

    def _build(self, robot: Robot, q: Mapping[str, float] | None, scale: float | None) -> None:
        values = self._numbers(robot)
        try:
            kinematics = FrameKinematics(robot, values)
            solver = LoopSolver(robot, values)
        except MissingValueError as exc:
            raise ViewerError(str(exc)) from None
        geometry = frame_geometry(robot, values)
        self.robot, self.kinematics, self.solver = robot, kinematics, solver
        self.joint_names = tuple(n for n in kinematics.joint_names if n not in solver.passive)
        start = {n: self.values.get(n, 0.0) for n in kinematics.joint_names}
        start.update(q or {})
        self._q = solver.solve({n: start[n] for n in self.joint_names},
                               guess={n: start[n] for n in solver.passive})
        if solver.residual > 1e-6:  # cannot close there: move the unspecified actuators
            free = [n for n in self.joint_names if n not in (q or {}) and n not in self.values]
            if free:
                self._q = self._assemble(free, geometry)
        visuals = self._visuals if robot is self._visual_robot else []
        self.scene.build(robot, kinematics, geometry, self._q, scale, visuals=visuals,
                         meshes=self._meshes)

    def _assemble(self, free: Sequence[str], geometry: Mapping[int, Mapping[str, Any]],
                  ) -> dict[str, float]:
        """A configuration where the loops close, moving only the joints in ``free``."""
        span = sum(abs(g["params"][k]) for g in geometry.values() for k in ("b", "d", "r"))
        span = span if span > 1e-9 else 1.0
        kinds = {f.q.name: f.sigma for f in self.robot.frames if f.q is not None}
        start = None
        for low in (0.0, -span):  # jacks of positive length first, then any
            ranges = {n: (-math.pi, math.pi) if kinds[n] == 0 else (low, span) for n in free}
            start = self.solver.feasible_start(self._q, ranges)
            if start is not None:
                break
        if start is not None:
            q = dict(self._q)
            q.update(start)
            self.solver.last = {}
            solved = self.solver.solve({n: q[n] for n in self.joint_names})
            if self.solver.residual < 1e-8:
                return solved
        return self.solver.assemble(self._q, free)

    @property
    def scale(self) -> float:
        """The length of the frame axes."""
        return self.scene.scale

    # -- configuration -------------------------------------------------------------------
    @property
    def q(self) -> dict[str, float]:
        """The current value of every joint variable (passive ones solved)."""
        return dict(self._q)

    @property
    def loop_residual(self) -> float:
        """How far the loops are from closed: the largest entry of ``|k+BTk - I4|``."""
        return self.solver.residual

    def frame_transforms(self, q: Mapping[str, float] | None = None) -> np.ndarray:
        """World transforms of frames 0..NF for ``q`` (default: the current configuration)."""
        return self.kinematics.world(self._q if q is None else q)

    def set_configuration(self, q: Mapping[str, float] | Sequence[float]) -> None:
        """Move to ``q`` (by name, or a sequence in the order of :attr:`joint_names`)."""
        if not isinstance(q, Mapping):
            if len(q) != len(self.joint_names):
                raise ViewerError(f"a configuration needs {len(self.joint_names)} values "
                                  f"({', '.join(self.joint_names)}), got {len(q)}")
            q = dict(zip(self.joint_names, q, strict=True))
        unknown = set(q) - set(self.kinematics.joint_names)
        if unknown:
            raise ViewerError(f"unknown joint variable(s): {', '.join(sorted(unknown))}")
        active = {n: float(q.get(n, self._q[n])) for n in self.joint_names}
        self._q = self.solver.solve(active)
        self.scene.update(self._q)
        self._show_loop_status()
        self._syncing = True  # moving the sliders to match must not move the robot again
        try:
            for name, box in self._values.items():
                if abs(box.value - self._q[name]) > 1e-12:
                    box.value = self._q[name]  # and the slider, linked to it
        finally:
            self._syncing = False

    # -- meshes --------------------------------------------------------------------------
    @property
    def has_meshes(self) -> bool:
        """Whether the scene holds visual geometry (a URDF robot's, ``urdf=``)."""
        return bool(self.scene.visuals)

    @property
    def meshes(self) -> bool:
        """Whether the URDF meshes are shown (``False``: the frames only)."""
        return self._meshes

    @meshes.setter
    def meshes(self, shown: bool) -> None:
        self._meshes = bool(shown)
        self.scene.show_meshes(self._meshes)
        if self._mesh_toggle is not None:
            self._mesh_toggle.value = _MESH_OPTIONS[self._meshes]

    def mesh_toggle(self) -> Any:
        """The toggle between "frames only" and "meshes" (sets :attr:`meshes`)."""
        if self._mesh_toggle is None:
            self._mesh_toggle = widgets.ToggleButtons(
                options=list(_MESH_OPTIONS), value=_MESH_OPTIONS[self._meshes],
                style={"button_width": "7.5em"})
            self._mesh_toggle.add_class("symoro-mesh-toggle")

            def toggled(change: Mapping[str, Any]) -> None:
                shown = change["new"] == _MESH_OPTIONS[1]
                if shown != self._meshes:
                    self.meshes = shown

            self._mesh_toggle.observe(toggled, names="value")
        return self._mesh_toggle

    # -- views ---------------------------------------------------------------------------
    def scene_paths(self) -> list[str]:
        """The meshcat paths of the objects drawn (for tests and curious users)."""
        return self.scene.paths()

    def static_html(self) -> str:
        """The scene as a self-contained HTML page (no server needed)."""
        return self.scene.static_html()

    def snapshot_png(self) -> bytes:
        """A PNG picture of the scene in its current configuration (no browser needed)."""
        return self.scene.snapshot_png()

    def render_static(self, height: int = 420) -> StaticScene:
        """The scene as notebook output that needs no kernel: an ``<iframe srcdoc>``.

        The output also holds a PNG picture of the scene (under the iframe, and as
        ``image/png``): what a notebook that is not trusted shows (JupyterLab removes the
        iframe of an untrusted HTML output).
        """
        png = self.snapshot_png()
        if MESHCAT_MISSING is not None:   # the picture, and what to install for the 3-D view
            html = (_over_picture("", png, height, self.robot.name, "symoro-viewer")
                    + f'<p class="symoro-viewer-note"><em>{_attribute(MESHCAT_MISSING)}'
                    "</em></p>")
            return StaticScene(html, png, self.robot.name)
        page = self.static_html().replace("&", "&amp;").replace('"', "&quot;")
        html = _over_picture(f'<iframe srcdoc="{page}" style="grid-area: 1 / 1; width: 100%; '
                             f'height: {height}px; border: none"></iframe>', png, height,
                             self.robot.name, "symoro-viewer")
        return StaticScene(html, png, self.robot.name)

    def start(self) -> "RobotViewer":
        """Start the meshcat server (once) and send it the scene."""
        require_meshcat()
        if self.server is None or not self.server.running:
            self.server = MeshcatServer()
            self.scene.recorder.server = self.server
            self.scene.recorder.replay()
        return self

    @property
    def url(self) -> str:
        """The live viewer's direct address, ``http://127.0.0.1:PORT/static/`` (starts the
        server); :meth:`frame_url` is the address the notebook page is given."""
        return self.start().server.web_url  # type: ignore[union-attr]

    def frame_url(self, connection: str | None = None) -> str:
        """The address of the live view for the notebook's page (starts the server).

        ``connection``: ``"proxy"`` (through the Jupyter server, ``{base_url}proxy/PORT/
        static/``: needs ``jupyter-server-proxy``), ``"direct"`` (:attr:`url`) or
        ``"auto"``; the default is the environment variable ``SYMORO_VIEWER_CONNECTION``, else
        ``"auto"``: the proxy when it is installed and the Jupyter server's base URL is known
        (:func:`symoro.notebook.server.viewer_url`).
        """
        return viewer_url(self.url, connection)

    def sliders(self) -> Any:
        """One slider per joint variable, with a number box beside it.

        Revolute joints move by steps of 0.001 rad (finer than a degree, 0.0175 rad) over
        ±π, prismatic joints by a decimal step of at most 1/500 of the robot's size over ±
        its size; a number typed in the box (any value in the range) moves the robot too.
        The slider counts whole steps (an integer slider): a slider of floats would snap
        to ``min + k·step`` in the page and send back 0.7290000000000001 for 0.729.
        Passive joints of loops are solved, not slid.
        """
        if self._slider_box is None:
            self._slider_box = widgets.VBox(layout=widgets.Layout(width="100%"))
        if not self._values:
            rows = [self._slider(name) for name in self.joint_names]
            self._loop_status = widgets.HTML() if self.robot.n_loops else None
            self._slider_box.children = tuple(rows) + (
                (self._loop_status,) if self._loop_status is not None else ())
            self._show_loop_status()
        return self._slider_box

    @property
    def joint_values(self) -> dict[str, Any]:
        """The number box of each joint variable, by name: its ``value`` is the joint's, in
        rad or m (built by :meth:`sliders`; setting it moves the robot)."""
        self.sliders()
        return dict(self._values)

    @property
    def joint_sliders(self) -> dict[str, Any]:
        """The slider of each joint variable, by name: its ``value`` counts steps of
        :meth:`joint_step` (built by :meth:`sliders`)."""
        self.sliders()
        return dict(self._sliders)

    def joint_step(self, name: str) -> float:
        """The step of joint ``name``'s slider: 0.001 rad, or a power of ten in m."""
        frame = next(f for f in self.robot.frames if f.q is not None and f.q.name == name)
        if frame.sigma == 0:
            return REVOLUTE_STEP
        return 10.0 ** math.floor(math.log10(self.scene.size / 500))

    def _slider(self, name: str) -> Any:
        step = self.joint_step(name)
        span = math.pi if step == REVOLUTE_STEP else self.scene.size
        count = math.ceil(round(span / step, 6))  # steps from 0 to either end
        digits = max(0, -math.floor(math.log10(step)))
        value = min(max(self._q[name], -count * step), count * step)
        box = widgets.BoundedFloatText(value=value, min=-count * step, max=count * step,
                                       step=step, layout=widgets.Layout(width="6.5em"))
        slider = widgets.IntSlider(
            value=round(value / step), min=-count, max=count, description=name,
            readout=False, continuous_update=True,
            layout=widgets.Layout(flex="1 1 auto", min_width="360px"))
        box.add_class("symoro-joint-value")
        widgets.link((slider, "value"), (box, "value"),
                     transform=(lambda k: round(k * step, digits), lambda x: round(x / step)))
        box.observe(lambda change: self._on_value(name, change["new"]), names="value")
        self._sliders[name], self._values[name] = slider, box
        row = widgets.HBox([slider, box], layout=widgets.Layout(width="100%"))
        row.add_class("symoro-joint")
        return row

    def _show_loop_status(self) -> None:
        if self._loop_status is None or not self.robot.n_loops:
            return
        residual = self.loop_residual
        self._loop_status.value = (
            "<small>loops closed</small>" if residual < 1e-6 else
            f"<small style='color: #d62728'>loops open by {residual:.3g}: no assembly for "
            f"these active joint values</small>")

    def _on_value(self, name: str, value: float) -> None:
        if not self._syncing:
            self.set_configuration({name: value})

    def show(self, height: int = 420, *, connection: str | None = None) -> Any:
        """The live view: the meshcat page served by this kernel, and the sliders.

        ``connection`` chooses how the page reaches the kernel's meshcat server (see
        :meth:`frame_url`): through the Jupyter server by default when it can.  The output
        also holds a PNG picture of the scene as it is now, shown where the widget cannot be
        (a saved notebook opened without its kernel).  Without meshcat it is
        :meth:`render_static`'s picture, with a line saying what to install.
        """
        if MESHCAT_MISSING is not None:
            return self.render_static(height)
        url = self.frame_url(connection)
        png = self.snapshot_png()
        # saved with the widget's state: a notebook reopened trusted but without its kernel
        # gets an error page from the proxy; then the iframe (same origin, so its document
        # is readable) hides and the picture under it shows.  A direct, cross-origin iframe
        # has no readable document and stays.
        frame = widgets.HTML(_over_picture(
            f'<iframe class="symoro-meshcat" src="{_attribute(url)}" style="grid-area: 1 / 1; '
            f'width: 100%; height: {height}px; border: none" onload="var d = null; '
            "try { d = this.contentDocument; } catch (e) {} "
            "if (d &amp;&amp; !d.getElementById('meshcat-pane')) "
            "this.style.visibility = 'hidden';\"></iframe>", png, height, self.robot.name),
            layout=widgets.Layout(width="100%"))
        self._widget = _LiveView(
            [widgets.Box([frame], layout=widgets.Layout(flex="3 1 480px")),
             # at least 560 px: a slider track of about 400 px; below the scene if narrower
             widgets.Box([widgets.VBox([self.mesh_toggle(), self.sliders()])
                          if self.has_meshes else self.sliders()],
                         layout=widgets.Layout(flex="2 1 560px"))],
            layout=widgets.Layout(width="100%", flex_flow="row wrap"))
        self._widget.viewer = weakref.ref(self)
        self._widget.snapshot = png
        self._widget.add_class("symoro-viewer-live")
        return self._widget

    def play(self, trajectory: Mapping[str, Sequence[float]] | np.ndarray,
             dt: float = 0.04, *, realtime: bool = True) -> None:
        """Move along a trajectory: live, one configuration every ``dt`` seconds.

        ``trajectory`` is an array of shape (n_steps, len(joint_names)) or a mapping from
        joint names to arrays.  The path is also stored as a meshcat animation, so that
        :meth:`render_static` afterwards shows it with the viewer's play controls.
        """
        steps = self._steps(trajectory)
        if MESHCAT_MISSING is not None:   # no scene to animate: the picture shows the end
            self.set_configuration(steps[-1])
            return
        self.animate(steps, fps=1.0 / dt)
        if self.server is not None and self.server.running:
            for row in steps:
                begin = time.monotonic()
                self.set_configuration(row)
                if realtime:
                    time.sleep(max(0.0, dt - (time.monotonic() - begin)))
        else:
            self.set_configuration(steps[-1])

    def _steps(self, trajectory: Mapping[str, Sequence[float]] | np.ndarray,
               ) -> list[dict[str, float]]:
        if isinstance(trajectory, Mapping):
            columns = {n: np.atleast_1d(np.asarray(v, dtype=float))
                       for n, v in trajectory.items()}
            length = max(len(v) for v in columns.values())
            return [{n: float(np.broadcast_to(v, (length,))[i]) for n, v in columns.items()}
                    for i in range(length)]
        array = np.atleast_2d(np.asarray(trajectory, dtype=float))
        if array.shape[1] != len(self.joint_names):
            raise ViewerError(f"a trajectory needs {len(self.joint_names)} columns "
                              f"({', '.join(self.joint_names)}), got {array.shape[1]}")
        return [dict(zip(self.joint_names, row, strict=True)) for row in array]

    def animate(self, steps: Sequence[Mapping[str, float]], fps: float = 25.0,
                repetitions: int = 1) -> None:
        """Store ``steps`` as a meshcat animation clip (plays in live and static views)."""
        saved = self.solver.last
        configurations = [self.solver.solve({n: float(step.get(n, self._q[n]))
                                             for n in self.joint_names}) for step in steps]
        self.solver.last = saved
        self.scene.animate(configurations, fps=fps, repetitions=repetitions)

    def set_robot(self, robot: Robot, values: Mapping[str, float] | None = None) -> None:
        """Redraw for another robot (e.g. ``editor.robot`` after an edit)."""
        if values is not None:
            self.values = {k: float(v) for k, v in names_to_values(values).items()}
        self._sliders, self._values = {}, {}
        self._build(robot, {n: v for n, v in self._q.items()}, None)
        if self._slider_box is not None:
            self.sliders()  # the displayed box gets the new robot's sliders

    def link(self, editor: Any) -> Any:
        """Follow a :class:`~symoro.notebook.editor.RobotEditor`: redraw when its robot changes.

        Returns the handler (pass it to ``editor.unobserve`` to stop following).
        """
        def redraw(change: Mapping[str, Any]) -> None:
            try:
                self.set_robot(change["new"])
            except ViewerError as exc:
                editor.report(f"viewer: {exc}")

        editor.observe(redraw, names="robot")
        return redraw

    # -- life cycle ----------------------------------------------------------------------
    @property
    def running(self) -> bool:
        return self.server is not None and self.server.running

    def close(self) -> None:
        """Stop the meshcat server, if one was started (idempotent)."""
        if self.server is not None:
            self.server.close()
        self.scene.recorder.server = None

    def __enter__(self) -> "RobotViewer":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __repr__(self) -> str:
        state = f"live at {self.server.web_url}" if self.server and self.running else "static"
        return (f"<RobotViewer {self.robot.name!r}: {self.robot.nf} frames, "
                f"{len(self.joint_names)} sliders, {state}>")


def _over_picture(iframe: str, png: bytes, height: int, name: str, css_class: str = "") -> str:
    """``iframe`` over a picture of the scene, in one grid cell: the iframe, later in the
    page, covers the picture once it draws; without it (sanitised away in an untrusted
    notebook, hidden) the picture shows."""
    return (f'<div class="{css_class}" style="height: {height}px; width: 100%; '
            f'display: grid; overflow: hidden;">'
            f'<img class="symoro-snapshot" alt="the frames of {_attribute(name)}"'
            f' src="data:image/png;base64,{_png_base64(png)}" style="grid-area: 1 / 1; '
            f'max-height: {height}px; max-width: 100%; justify-self: center;">'
            f'{iframe}</div>')


def _attribute(text: str) -> str:
    """``text`` safe inside a double-quoted HTML attribute."""
    return text.replace("&", "&amp;").replace('"', "&quot;").replace("<", "&lt;")
