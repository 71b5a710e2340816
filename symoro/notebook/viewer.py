"""A meshcat 3-D scene of a robot's MDH frames, with one slider per joint variable.

Every frame j of the table (guide §1.3–1.5) is drawn where ``Z · 0Tj`` puts it:

* a triad, x red, y green, z blue, with z along the joint axis;
* the joint: a cylinder along z for a revolute joint, a box along z for a prismatic joint,
  a small sphere for a fixed frame (σ = 2); active joints orange, passive joints grey;
* the link from frame a(j) to frame j as the polyline of its parameters (guide eq. 1.3):
  origin of a(j) → ``bj`` along z_a(j) → ``dj`` along the common normal x (after γj and αj)
  → ``rj`` along zj → origin of j, so that a wrong parameter shows as a wrong segment;
* the world frame (-1) and the base frame 0 at ``Z`` (guide §2.2.4).

Closed loops (guide §1.5) are drawn closed: the passive joints are solved from the active
ones so that each cut frame k and its closing frame k + B coincide (guide eq. 1.7,
``k+BT a(k+B) … a(k)Tk = I4``), by the loop solvers of :mod:`symoro.geometry.loops` (closed
form, else numeric) with a least-squares fallback (:class:`LoopSolver`).  When the loops
cannot close at the initial values (actuators of zero length), the viewer looks for active
values well inside the assembly region.

Numbers come from the symbolic transforms ``sm.transform(robot, 0, j)`` compiled once to
NumPy (:meth:`symoro.core.model.Model.compile`), so moving a slider only evaluates a few
dozen products.

The scene is kept in Python as the list of meshcat commands it is made of, so it can be
shown two ways:

* :meth:`RobotViewer.render_static` — a self-contained HTML page (the three.js viewer
  shipped in the meshcat wheel plus the scene), which needs no server and is saved with the
  notebook;
* :meth:`RobotViewer.show` — a live view served by a meshcat server that this viewer starts
  (:class:`MeshcatServer`) and stops (:meth:`RobotViewer.close`, or a ``with`` block), with
  sliders; the server dies with the kernel.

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
import json
import math
import os
import select
import subprocess
import sys
import time
import uuid
import weakref
from pathlib import Path
from typing import Any, Callable, Iterable, Mapping, Sequence

import ipywidgets as widgets
import numpy as np
import sympy

from symoro.geometry.transforms import mdh_matrix
from symoro.robot import Robot

__all__ = ["RobotViewer", "MeshcatServer", "ViewerError", "LoopSolver", "FrameKinematics",
           "scene_html"]

# Colours: axes as in every robotics text; joints stand out from the links.
X_COLOR, Y_COLOR, Z_COLOR = 0xD62728, 0x2CA02C, 0x1F77B4
ACTIVE_COLOR, PASSIVE_COLOR, FIXED_COLOR = 0xFF8C1A, 0xB0B0B0, 0x808080
LINK_COLOR, BASE_COLOR = 0x3C3C3C, 0x6B6B6B
ROOT = "symoro"  # under meshcat's own root, /meshcat
_UUID_NAMESPACE = uuid.UUID("5d1f2b9e-0c4e-4b7a-9a62-6f3e1d2c8b10")


class ViewerError(RuntimeError):
    """The scene cannot be built or shown (missing numeric values, server failure…)."""


# -- numbers ---------------------------------------------------------------------------------
def _float(expr: object, values: Mapping[str, float], where: str) -> float:
    expr = sympy.Integer(0) if expr is None else expr
    if not isinstance(expr, sympy.Basic):
        return float(expr)  # type: ignore[arg-type]
    free = expr.free_symbols
    if free:
        expr = expr.xreplace({s: sympy.Float(values[s.name]) for s in free if s.name in values})
        missing = sorted(s.name for s in expr.free_symbols)
        if missing:
            raise ViewerError(f"{where}: no numeric value for {', '.join(missing)} "
                              f"(pass values={{...}}, e.g. symoro.robots.values(name))")
    return float(expr)


class FrameKinematics:
    """World transforms ``Z · 0Tj`` of every frame, from the compiled symbolic transforms.

    Parameters
    ----------
    robot : Robot
    values : mapping
        Numbers for every symbol of the geometric table that is not a joint variable.

    Examples
    --------
    >>> from symoro.robot import Robot
    >>> kin = FrameKinematics(Robot.serial(2, d=[0, 1]))
    >>> T = kin.world({"th1": 0.0, "th2": 0.0})
    >>> T.shape, float(T[2][0, 3])
    ((3, 4, 4), 1.0)
    """

    def __init__(self, robot: Robot, values: Mapping[str, float] | None = None) -> None:
        from symoro.geometry.transforms import transform

        self.robot = robot
        self.values = dict(values or {})
        self.joint_names = tuple(q.name for q in robot.joint_variables if q is not None)
        self.Z = np.array([_float(v, self.values, "Z") for v in robot.Z]).reshape(4, 4)
        self._frames: list[tuple[Callable[..., dict], list[tuple[str, Any]], tuple[str, ...],
                                 dict[str, float]]] = []
        joints = set(self.joint_names)
        for j in range(1, robot.nf + 1):
            model = transform(robot, 0, j)
            inputs = tuple(s.name for s in model.inputs)
            constants = {}
            for name in inputs:
                if name in joints:
                    continue
                if name not in self.values:
                    raise ViewerError(f"frame {j}: no numeric value for {name} "
                                      f"(pass values={{...}}, e.g. symoro.robots.values(name))")
                constants[name] = float(self.values[name])
            plan: list[tuple[str, Any]] = []
            outputs = {s.name for s in model.outputs}
            for entry in model.result:
                if entry.is_Symbol and entry.name in outputs:
                    plan.append(("out", entry.name))
                else:
                    plan.append(("const", _float(entry, self.values, f"0T{j}")))
            self._frames.append((model.compile(), plan, inputs, constants))

    def world(self, q: Mapping[str, Any]) -> np.ndarray:
        """World transforms of frames 0..NF, shape ``(..., NF + 1, 4, 4)`` (broadcast over q)."""
        shape = np.broadcast(*[np.asarray(q.get(n, 0.0)) for n in self.joint_names]).shape \
            if self.joint_names else ()
        out = np.empty(shape + (self.robot.nf + 1, 4, 4))
        out[..., 0, :, :] = self.Z
        for j, (function, plan, inputs, constants) in enumerate(self._frames, start=1):
            arguments = dict(constants)
            arguments.update({n: q.get(n, 0.0) for n in inputs if n not in constants})
            results = function(**arguments)
            entries = [np.broadcast_to(np.asarray(results[v] if kind == "out" else v,
                                                  dtype=float), shape)
                       for kind, v in plan]
            T = np.stack(entries, axis=-1).reshape(shape + (4, 4))
            out[..., j, :, :] = self.Z @ T
        return out


# -- closed loops ----------------------------------------------------------------------------
class LoopSolver:
    """Passive joint variables that close every loop, from the active ones (guide eq. 1.7).

    The loop solvers of :mod:`symoro.geometry.loops` come first, when they apply:

    1. the closed form :func:`~symoro.geometry.loops.loop_solution` (planar loops with three
       unknown revolute joints: the parallelogram of the SR400, the triangles of the
       AKR-3000), compiled once per assembly branch; the branch nearest to the previous
       solution is kept, so that a slider follows one assembly mode;
    2. the numeric :func:`~symoro.geometry.loops.solve_loops` from the previous solution;
    3. if the loops cannot be closed (active values out of reach), a least-squares
       Gauss–Newton iteration on the difference of the origins and of the x and z axes of
       ``0Tk`` and ``0Tk+B``, which stops at the nearest configuration, so the viewer still
       shows something; :attr:`residual` then says how far the loops are from closed.

    :attr:`method` says which one gave the last solution.

    Examples
    --------
    >>> from symoro import robots
    >>> robot = robots.load("sr400")
    >>> kin = FrameKinematics(robot, robots.values("sr400"))
    >>> solver = LoopSolver(kin)
    >>> q = solver.solve({"th2": 0.3, "th7": -0.2})
    >>> abs(q["th3"] - (math.pi / 2 - 0.3 - 0.2)) < 1e-9, abs(q["th8"] - 0.5) < 1e-9
    (True, True)
    >>> solver.method
    'closed form'
    """

    def __init__(self, kinematics: FrameKinematics, tolerance: float = 1e-11,
                 max_iterations: int = 60, *, use_library: bool = True) -> None:
        self.kinematics = kinematics
        robot = kinematics.robot
        self.loops = robot.loops
        self.passive = tuple(robot.frame(j).q.name for j in robot.passive_joints
                             if robot.frame(j).q is not None) if self.loops else ()
        self.tolerance = tolerance
        self.max_iterations = max_iterations
        self.last: dict[str, float] = {}
        self.residual = 0.0
        self.method = "none"
        self._closed: list[tuple[Callable[..., dict], tuple[str, ...]]] = []
        self._constraints: Any = None
        if self.passive and use_library:
            self._prepare_library()

    def _prepare_library(self) -> None:
        import itertools

        try:
            from symoro.geometry import loops
        except ImportError:  # an older symoro: the least squares below still work
            return
        robot = self.kinematics.robot
        for branch in itertools.product((1, -1), repeat=len(self.loops)):
            try:
                model = loops.loop_solution(robot, list(branch))
            except (loops.LoopError, ValueError, NotImplementedError):
                break  # no closed form for this robot
            if {s.name for s in model.outputs} != set(self.passive):
                break
            self._closed.append((model.compile(), tuple(s.name for s in model.inputs)))
        try:
            self._constraints = (loops.solve_loops, loops.loop_constraints(robot),
                                 loops.LoopError)
        except (ValueError, NotImplementedError):
            self._constraints = None

    def residuals(self, q: Mapping[str, Any]) -> np.ndarray:
        T = self.kinematics.world(q)
        parts = []
        for k, kb in self.loops:
            A, B = T[..., k, :, :], T[..., kb, :, :]
            parts.append(A[..., :3, 3] - B[..., :3, 3])
            # x and z axes (y follows): zero only when the frames coincide, unlike the
            # vee of R - Rᵀ, which also vanishes for a half turn
            parts.append(A[..., :3, 0] - B[..., :3, 0])
            parts.append(A[..., :3, 2] - B[..., :3, 2])
        return np.concatenate(parts, axis=-1)

    def _error(self, full: Mapping[str, float]) -> float:
        return float(np.max(np.abs(self.residuals(full))))

    def _distance(self, candidate: Mapping[str, float], start: Mapping[str, float]) -> float:
        # angles compared modulo 2π: a branch is "near" whatever the turn count
        gaps = [np.angle(np.exp(1j * (candidate[n] - start[n]))) for n in self.passive
                if n in start]
        return float(np.sum(np.square(gaps))) if gaps else 0.0

    def _from_closed_form(self, full: dict[str, float], start: Mapping[str, float],
                          ) -> dict[str, float] | None:
        values = dict(self.kinematics.values)
        values.update(full)
        best, best_distance = None, np.inf
        for function, inputs in self._closed:
            if any(n not in values for n in inputs):
                return None
            with np.errstate(invalid="ignore"):  # no assembly: sqrt of a negative number
                out = function(**{n: values[n] for n in inputs})
            candidate = dict(full)
            candidate.update({n: float(out[n]) for n in self.passive})
            if not all(np.isfinite(candidate[n]) for n in self.passive):
                continue
            if self._error(candidate) > 1e-8:
                continue
            distance = self._distance(candidate, start)
            if distance < best_distance:
                best, best_distance = candidate, distance
        return best

    def _from_solve_loops(self, full: dict[str, float], start: Mapping[str, float],
                          ) -> dict[str, float] | None:
        solve_loops, model, LoopError = self._constraints
        values = dict(self.kinematics.values)
        values.update(full)
        try:
            solved = solve_loops(self.kinematics.robot, values, start=dict(start),
                                 model=model, max_iterations=40)
        except (LoopError, KeyError, np.linalg.LinAlgError):
            return None
        candidate = dict(full)
        candidate.update(solved)
        return candidate if self._error(candidate) < 1e-8 else None

    def _least_squares(self, full: dict[str, float], start: Mapping[str, float],
                       ) -> dict[str, float]:
        x = np.array([start.get(n, full.get(n, 0.0)) for n in self.passive], dtype=float)
        h = 1e-7
        for _ in range(self.max_iterations):
            trial = np.vstack([x, x + h * np.eye(len(x))])  # row 0: x, then one per variable
            values = dict(full)
            values.update({n: trial[:, i] for i, n in enumerate(self.passive)})
            f = self.residuals(values)
            r, J = f[0], (f[1:] - f[0]).T / h
            if float(np.max(np.abs(r))) < self.tolerance:
                break
            step = np.linalg.lstsq(J, -r, rcond=1e-10)[0]
            scale = min(1.0, 0.5 / max(float(np.max(np.abs(step))), 1e-300))  # ≤ 0.5 rad
            x = x + scale * step
        candidate = dict(full)
        candidate.update({n: float(v) for n, v in zip(self.passive, x)})
        return candidate

    def feasible_start(self, q: Mapping[str, float], free: Mapping[str, tuple[float, float]],
                       samples: int = 25) -> dict[str, float] | None:
        """Values of the ``free`` active joints (name -> range) well inside the assembly region.

        With a closed-form loop solution, every point of a grid over the ranges is solved
        at once (the compiled solution broadcasts); among the points where the loops close,
        the one farthest from any point where they do not is chosen, so that the sliders
        start away from the edge of the workspace.  None without a closed form or when no
        grid point closes the loops.
        """
        inputs = set().union(*(set(i) for _, i in self._closed)) if self._closed else set()
        names = [n for n in free if n in inputs][:3]
        if not names:
            return None
        axes = [np.linspace(*free[n], samples) for n in names]
        grid = np.meshgrid(*axes, indexing="ij")
        values = dict(self.kinematics.values)
        values.update({n: float(v) for n, v in q.items()})
        values.update({n: g.ravel() for n, g in zip(names, grid)})
        closes = np.zeros(grid[0].size, dtype=bool)
        for function, needed in self._closed:
            with np.errstate(invalid="ignore"):
                out = function(**{n: values[n] for n in needed})
            trial = {n: values[n] for n in self.kinematics.joint_names if n in values}
            trial.update({n: np.broadcast_to(out[n], grid[0].size) for n in self.passive})
            with np.errstate(invalid="ignore"):
                error = np.max(np.abs(self.residuals(trial)), axis=-1)
            closes |= np.nan_to_num(error, nan=np.inf) < 1e-8
        if not closes.any():
            return None
        index = np.stack([g.ravel() for g in np.meshgrid(*[np.arange(samples)] * len(names),
                                                         indexing="ij")], axis=-1)
        if closes.all():
            best = int(np.argmin(np.sum((index - (samples - 1) / 2) ** 2, axis=-1)))
        else:
            gaps = np.min(np.sum((index[closes][:, None, :] - index[~closes][None]) ** 2,
                                 axis=-1), axis=1)
            best = int(np.flatnonzero(closes)[np.argmax(gaps)])
        return {n: float(axis[index[best][k]]) for k, (n, axis) in enumerate(zip(names, axes))}

    def assemble(self, q: Mapping[str, float], free: Sequence[str]) -> dict[str, float]:
        """An assembled configuration near ``q``, moving the ``free`` active joints as well.

        For a start where the loops cannot close (the AKR-3000's actuators at zero length),
        the least squares run over the passive *and* the free active variables; the steps
        of least norm leave the joints the loops do not depend on where they are.
        """
        names = tuple(self.passive) + tuple(n for n in free if n not in self.passive)
        saved, self.passive = self.passive, names
        try:
            solved = self._least_squares({n: float(v) for n, v in q.items()},
                                         {**q, **self.last})
        finally:
            self.passive = saved
        self.last = {n: solved[n] for n in self.passive}
        return self.solve({n: v for n, v in solved.items() if n not in self.passive})

    def solve(self, q: Mapping[str, float], guess: Mapping[str, float] | None = None,
              ) -> dict[str, float]:
        """All joint values: ``q`` plus the passive ones solved (``self.residual`` is left)."""
        full = {n: float(v) for n, v in q.items()}
        if not self.passive:
            return full
        start = dict(self.last)
        start.update(guess or {})
        for method, attempt in (("closed form", self._from_closed_form if self._closed
                                 else None),
                                ("solve_loops", self._from_solve_loops if self._constraints
                                 else None),
                                ("least squares", self._least_squares)):
            if attempt is None:
                continue
            solved = attempt(full, start)
            if solved is not None:
                self.method = method
                break
        self.residual = self._error(solved)
        self.last = {n: solved[n] for n in self.passive}
        return solved


# -- the scene as meshcat commands -------------------------------------------------------------
class _Recorder:
    """A meshcat "window" that keeps the scene tree and may forward commands to a server.

    meshcat's :class:`~meshcat.Visualizer` only calls ``window.send(command)``; keeping the
    packed commands here lets the scene be written as a static page without asking a server.
    """

    def __init__(self) -> None:
        self.nodes: dict[str, dict[str, Any]] = {}
        self.animation: bytes | None = None
        self.server: MeshcatServer | None = None

    def _node(self, path: str) -> dict[str, Any]:
        return self.nodes.setdefault(path, {"object": None, "properties": [],
                                            "transform": None})

    def send(self, command: Any) -> None:
        import umsgpack

        data = command.lower()
        packed = umsgpack.packb(data)
        kind, path = data["type"], data.get("path", "")
        if kind == "set_object":
            node = self._node(path)
            node["object"], node["properties"] = packed, []
        elif kind == "set_transform":
            self._node(path)["transform"] = packed
        elif kind == "set_property":
            self._node(path)["properties"].append(packed)
        elif kind == "set_animation":
            self.animation = packed
        elif kind == "delete":
            for p in [p for p in self.nodes if p == path or p.startswith(path + "/")]:
                del self.nodes[p]
        if self.server is not None and self.server.running:
            self.server.send(kind, path, packed)

    def commands(self) -> list[bytes]:
        out: list[bytes] = []
        for node in self.nodes.values():
            if node["object"] is not None:
                out.append(node["object"])
            out.extend(node["properties"])
            if node["transform"] is not None:
                out.append(node["transform"])
        if self.animation is not None:
            out.append(self.animation)
        return out

    def replay(self) -> None:
        """Send the whole scene to the server (after it started)."""
        import umsgpack

        assert self.server is not None
        for packed in self.commands():
            data = umsgpack.unpackb(packed)
            self.server.send(data["type"], data.get("path", ""), packed)


def scene_html(commands: Iterable[bytes], title: str = "symoro") -> str:
    """A self-contained HTML page: meshcat's three.js viewer and the packed commands."""
    import meshcat

    script = Path(meshcat.__file__).parent / "viewer" / "dist" / "main.min.js"
    blobs = json.dumps([base64.b64encode(c).decode("ascii") for c in commands])
    return (
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>"
        f"{title}</title><style>body {{margin: 0;}} #meshcat-pane {{width: 100vw; "
        "height: 100vh; overflow: hidden;}}</style></head><body>"
        "<div id=\"meshcat-pane\"></div>\n<script>\n" + script.read_text(encoding="utf-8")
        + "\n</script>\n<script>\n"
        "var viewer = new MeshCat.Viewer(document.getElementById('meshcat-pane'));\n"
        f"var commands = {blobs};\n"
        "for (var i = 0; i < commands.length; i++) {\n"
        "  var text = atob(commands[i]); var bytes = new Uint8Array(text.length);\n"
        "  for (var k = 0; k < text.length; k++) { bytes[k] = text.charCodeAt(k); }\n"
        "  viewer.handle_command_bytearray(bytes);\n"
        "}\n</script></body></html>\n")


# -- the server --------------------------------------------------------------------------------
class MeshcatServer:
    """A meshcat server process owned by this kernel; it dies with it.

    Started as ``python symoro/notebook/_meshcat_server.py`` (meshcat's own zmq/websocket
    bridge with a parent-death signal and a loopback-only web server), its output discarded,
    its addresses read from a pipe.  :meth:`close` stops it; so does garbage collection of
    the object and the end of the interpreter.

    Examples
    --------
    >>> server = MeshcatServer()                         # doctest: +SKIP
    >>> server.web_url                                   # doctest: +SKIP
    'http://127.0.0.1:7000/static/'
    >>> server.close()                                   # doctest: +SKIP
    """

    def __init__(self, timeout: float = 20.0) -> None:
        import zmq

        script = Path(__file__).with_name("_meshcat_server.py")
        read_fd, write_fd = os.pipe()
        try:
            self.process = subprocess.Popen(
                [sys.executable, str(script), "--ready-fd", str(write_fd),
                 "--parent-pid", str(os.getpid())],
                stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL, pass_fds=(write_fd,), close_fds=True,
                start_new_session=True)  # a Ctrl-C / kernel interrupt does not reach it
        finally:
            os.close(write_fd)
        self._finalizer = weakref.finalize(self, _stop_process, self.process)
        lines = _read_lines(read_fd, 2, timeout, self.process)
        info = dict(line.split("=", 1) for line in lines)
        self.zmq_url, self.web_url = info["zmq_url"], info["web_url"]
        self._context = zmq.Context.instance()
        self._socket = self._connect()

    def _connect(self) -> Any:
        import zmq

        socket = self._context.socket(zmq.REQ)
        socket.setsockopt(zmq.LINGER, 0)
        socket.setsockopt(zmq.RCVTIMEO, 10_000)
        socket.setsockopt(zmq.SNDTIMEO, 10_000)
        socket.connect(self.zmq_url)
        return socket

    @property
    def pid(self) -> int:
        return self.process.pid

    @property
    def running(self) -> bool:
        return self.process.poll() is None

    def send(self, kind: str, path: str, packed: bytes) -> None:
        import zmq

        try:
            self._socket.send_multipart([kind.encode(), path.encode(), packed])
            self._socket.recv()
        except zmq.ZMQError as exc:  # a REQ socket that timed out must be replaced
            self._socket.close(0)
            self._socket = self._connect()
            raise ViewerError(f"the meshcat server at {self.zmq_url} did not answer "
                              f"({exc}); running: {self.running}") from exc

    def close(self) -> None:
        """Stop the server and wait for it (idempotent)."""
        if getattr(self, "_socket", None) is not None:
            self._socket.close(0)
            self._socket = None
        self._finalizer()


def _read_lines(fd: int, count: int, timeout: float, process: subprocess.Popen) -> list[str]:
    buffer = b""
    deadline = time.monotonic() + timeout
    try:
        while buffer.count(b"\n") < count:
            remaining = deadline - time.monotonic()
            if remaining <= 0:
                _stop_process(process)
                raise ViewerError(f"the meshcat server gave no address within {timeout} s")
            ready, _, _ = select.select([fd], [], [], remaining)
            if ready:
                chunk = os.read(fd, 4096)
                if not chunk:
                    code = process.wait(timeout=5)
                    raise ViewerError(f"the meshcat server exited (code {code}) before "
                                      "reporting its address; is meshcat installed?")
                buffer += chunk
    finally:
        os.close(fd)
    return buffer.decode().splitlines()[:count]


def _stop_process(process: subprocess.Popen) -> None:
    if process.poll() is None:
        process.terminate()
        try:
            process.wait(timeout=5)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait(timeout=5)


# -- the viewer --------------------------------------------------------------------------------
def _segment_transform(start: np.ndarray, end: np.ndarray) -> np.ndarray:
    """Place a unit-height three.js cylinder (axis y) from ``start`` to ``end``."""
    axis = end - start
    length = float(np.linalg.norm(axis))
    y = axis / length
    helper = np.array([1.0, 0, 0]) if abs(y[0]) < 0.9 else np.array([0, 0, 1.0])
    x = np.cross(y, helper)
    x /= np.linalg.norm(x)
    z = np.cross(x, y)
    T = np.eye(4)
    T[:3, 0], T[:3, 1], T[:3, 2] = x, y * length, z
    T[:3, 3] = (start + end) / 2
    return T


_Y_TO_Z = np.array([[1.0, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 0], [0, 0, 0, 1]])  # Rx(+90°)


class _LiveView(widgets.HBox):
    """The live scene and its sliders, with a short text form for saved notebooks."""

    viewer: Any = None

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
                 *, q: Mapping[str, float] | None = None, scale: float | None = None) -> None:
        import meshcat

        self.values = {(k if isinstance(k, str) else k.name): float(v)
                       for k, v in (values or {}).items()}
        self._recorder = _Recorder()
        self._vis = meshcat.Visualizer(window=self._recorder)
        self.server: MeshcatServer | None = None
        self._sliders: dict[str, Any] = {}
        self._slider_box: Any = None
        self._loop_status: Any = None
        self._syncing = False
        self._widget: Any = None
        self._build(robot, q, scale)

    # -- building ------------------------------------------------------------------------
    def _build(self, robot: Robot, q: Mapping[str, float] | None, scale: float | None) -> None:
        self.robot = robot
        self.kinematics = FrameKinematics(robot, self.values)
        self.solver = LoopSolver(self.kinematics)
        self.joint_names = tuple(n for n in self.kinematics.joint_names
                                 if n not in self.solver.passive)
        start = {n: self.values.get(n, 0.0) for n in self.kinematics.joint_names}
        start.update(q or {})
        self._geometry = self._frame_geometry()
        self._q = self.solver.solve({n: start[n] for n in self.joint_names},
                                    guess={n: start[n] for n in self.solver.passive})
        if self.solver.residual > 1e-6:  # cannot close there: move the unspecified actuators
            free = [n for n in self.joint_names if n not in (q or {}) and n not in self.values]
            if free:
                self._q = self._assemble(free)
        self._size = self._robot_size()
        self.scale = scale if scale is not None else 0.22 * self._size
        self._draw()
        self._update()
        self._camera()

    def _assemble(self, free: Sequence[str]) -> dict[str, float]:
        """A configuration where the loops close, moving only the joints in ``free``."""
        span = sum(abs(g["params"][k]) for g in self._geometry.values() for k in ("b", "d", "r"))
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

    def _frame_geometry(self) -> dict[int, dict[str, Any]]:
        """Numeric γ, b, α, d, θ0, r0 of each frame and the points of its link polyline."""
        out = {}
        for frame in self.robot.frames:
            where = f"frame {frame.j}"
            q = frame.q
            zero = {q: sympy.Integer(0)} if q is not None else {}
            p = {key: _float(getattr(frame, key).xreplace(zero), self.values,
                             f"{key}, {where}")
                 for key in ("gamma", "b", "alpha", "d", "theta", "r")}
            a = np.zeros(3)
            b_end = np.array([0.0, 0.0, p["b"]])
            d_end = b_end + p["d"] * np.array([math.cos(p["gamma"]), math.sin(p["gamma"]), 0])
            T = mdh_matrix(p["gamma"], p["b"], p["alpha"], p["d"], p["theta"], p["r"])
            out[frame.j] = {"params": p, "points": [a, b_end, d_end, T[:3, 3]],
                            "prismatic": frame.sigma == 1}
        return out

    def _robot_size(self) -> float:
        """The reach of the initial configuration: the farthest frame origin from the base."""
        origins = self.frame_transforms()[:, :3, 3]
        reach = float(np.max(np.linalg.norm(origins - origins[0], axis=1)))
        longest = max(abs(g["params"][k]) for g in self._geometry.values()
                      for k in ("b", "d", "r"))
        size = max(reach, longest)
        return size if size > 1e-9 else 1.0

    def _path(self, *parts: object) -> Any:
        return self._vis["/".join([ROOT] + [str(p) for p in parts])]

    def _set(self, path: Any, geometry: Any, material: Any, transform: np.ndarray | None = None,
             ) -> None:
        import meshcat.geometry as g

        obj = g.Mesh(geometry, material)
        key = "/".join(path.path.entries)
        obj.uuid = str(uuid.uuid5(_UUID_NAMESPACE, key + "#object"))
        geometry.uuid = str(uuid.uuid5(_UUID_NAMESPACE, key + "#geometry"))
        material.uuid = str(uuid.uuid5(_UUID_NAMESPACE, key + "#material"))
        path.set_object(obj)
        if transform is not None:
            path.set_transform(transform)

    def _triad(self, node: Any, length: float) -> None:
        import meshcat.geometry as g

        radius = 0.06 * length
        # three.js cylinders lie along y: Rz(-90°) takes y to x, Rx(+90°) takes y to z
        for axis, color, rotation in (("x", X_COLOR, np.array([[0, 1.0, 0], [-1, 0, 0],
                                                                [0, 0, 1]])),
                                      ("y", Y_COLOR, np.eye(3)),
                                      ("z", Z_COLOR, _Y_TO_Z[:3, :3])):
            T = np.eye(4)
            T[:3, :3] = rotation
            T[:3, 3] = rotation[:, 1] * length / 2  # from the origin along the axis
            self._set(node[axis], g.Cylinder(length, radius),
                      g.MeshLambertMaterial(color=color), T)

    def _draw(self) -> None:
        import meshcat.geometry as g

        robot, s = self.robot, self.scale
        self._vis[ROOT].delete()  # a redraw (set_robot) starts from an empty scene
        self._vis["/Axes"].set_property("visible", False)  # our own world triad replaces it
        self._vis["/Grid"].set_property("visible", False)  # and our floor, in world z = 0
        self._floor(g)
        # world frame (-1) and the base frame 0 at Z
        self._triad(self._path("world"), 0.7 * s)
        if np.linalg.norm(self.kinematics.Z[:3, 3]) > 1e-9:
            self._set(self._path("world", "to_base"), g.Cylinder(1.0, 0.05 * s),
                      g.MeshLambertMaterial(color=BASE_COLOR, opacity=0.5),
                      _segment_transform(np.zeros(3), self.kinematics.Z[:3, 3]))
        base = self._path("frames", 0)
        self._triad(base["triad"], s)
        plate = _Y_TO_Z.copy()
        plate[2, 3] = -0.04 * s  # a thin disc just under the base frame
        self._set(base["plate"], g.Cylinder(0.08 * s, 0.9 * s),
                  g.MeshLambertMaterial(color=BASE_COLOR), plate)
        for frame in robot.frames:
            node = self._path("frames", frame.j)
            closing = frame.j > robot.nj
            self._triad(node["triad"], (0.7 if closing else 1.0) * s)
            color = (FIXED_COLOR if frame.sigma == 2 else
                     ACTIVE_COLOR if frame.mu == 1 else PASSIVE_COLOR)
            material = g.MeshLambertMaterial(color=color)
            if frame.sigma == 0:
                self._set(node["joint"], g.Cylinder(0.9 * s, 0.22 * s), material, _Y_TO_Z)
            elif frame.sigma == 1:
                self._set(node["joint"], g.Box([0.3 * s, 0.3 * s, 1.1 * s]), material)
            else:
                self._set(node["joint"], g.Sphere(0.12 * s), material)
            self._draw_link(frame.j)

    def _floor(self, g: Any) -> None:
        """A square grid in the world plane z = 0, sized on the robot's reach."""
        half = max(1.2 * self._size, 5 * self.scale)
        ticks = np.linspace(-half, half, 11)
        ends = [(np.array([t, -half, 0.0]), np.array([t, half, 0.0])) for t in ticks]
        ends += [(np.array([-half, t, 0.0]), np.array([half, t, 0.0])) for t in ticks]
        points = np.array([p for pair in ends for p in pair], dtype=np.float32).T
        path = self._path("world", "floor")
        key = "/".join(path.path.entries)
        geometry, material = g.PointsGeometry(points), g.LineBasicMaterial(color=0x9a9a9a)
        lines = g.LineSegments(geometry, material)
        for part, suffix in ((lines, "#object"), (geometry, "#geometry"), (material, "#material")):
            part.uuid = str(uuid.uuid5(_UUID_NAMESPACE, key + suffix))  # stable static pages
        path.set_object(lines)

    def _draw_link(self, j: int) -> None:
        import meshcat.geometry as g

        info, ant = self._geometry[j], self.robot.frame(j).ant
        points = info["points"]
        radius = 0.07 * self.scale
        material = g.MeshLambertMaterial(color=LINK_COLOR)
        last = 2 if info["prismatic"] else 3
        parent = self._path("frames", ant, f"link{j}")
        for n, (p, q) in enumerate(zip(points[:last], points[1:last + 1])):
            if np.linalg.norm(q - p) > 1e-9:
                self._set(parent[f"seg{n}"], g.Cylinder(1.0, radius), material,
                          _segment_transform(p, q))
        if info["prismatic"]:  # r varies: a unit segment along -z of frame j, scaled by r
            node = self._path("frames", j, "rlink")
            self._set(node["seg"], g.Cylinder(1.0, radius), material,
                      _segment_transform(np.array([0, 0, -1.0]), np.zeros(3)))

    # -- configuration -------------------------------------------------------------------
    @property
    def q(self) -> dict[str, float]:
        """The current value of every joint variable (passive ones solved)."""
        return dict(self._q)

    @property
    def loop_residual(self) -> float:
        """How far the loops are from closed (0 for open chains)."""
        return self.solver.residual

    def frame_transforms(self, q: Mapping[str, float] | None = None) -> np.ndarray:
        """World transforms of frames 0..NF for ``q`` (default: the current configuration)."""
        return self.kinematics.world(self._q if q is None else q)

    def set_configuration(self, q: Mapping[str, float] | Sequence[float]) -> None:
        """Move to ``q`` (by name, or a sequence in the order of :attr:`joint_names`)."""
        if not isinstance(q, Mapping):
            q = dict(zip(self.joint_names, q))
        unknown = set(q) - set(self.kinematics.joint_names)
        if unknown:
            raise ViewerError(f"unknown joint variable(s): {', '.join(sorted(unknown))}")
        active = {n: float(q.get(n, self._q[n])) for n in self.joint_names}
        self._q = self.solver.solve(active)
        self._update()
        self._show_loop_status()
        self._syncing = True  # moving the sliders to match must not move the robot again
        try:
            for name, slider in self._sliders.items():
                if abs(slider.value - self._q[name]) > 1e-12:
                    slider.value = self._q[name]
        finally:
            self._syncing = False

    def _node_transforms(self, q: Mapping[str, Any]) -> dict[str, np.ndarray]:
        T = self.kinematics.world(q)
        out = {f"frames/{j}": T[..., j, :, :] for j in range(self.robot.nf + 1)}
        for frame in self.robot.frames:
            if frame.sigma == 1:
                r = self._geometry[frame.j]["params"]["r"] + np.asarray(q[frame.q.name])
                r = np.where(np.abs(r) < 1e-6, 1e-6, r)  # a zero scale would be singular
                S = np.zeros(np.shape(r) + (4, 4))
                S[..., 0, 0] = S[..., 1, 1] = S[..., 3, 3] = 1.0
                S[..., 2, 2] = r
                out[f"frames/{frame.j}/rlink"] = S
        return out

    def _update(self) -> None:
        for path, T in self._node_transforms(self._q).items():
            self._path(path).set_transform(T)

    # -- views ---------------------------------------------------------------------------
    def scene_paths(self) -> list[str]:
        """The meshcat paths of the objects drawn (for tests and curious users)."""
        prefix = "/meshcat/"
        return [p[len(prefix):] if p.startswith(prefix) else p
                for p, node in self._recorder.nodes.items() if node["object"] is not None]

    def _camera(self) -> None:
        """Frame the robot: centre it on the orbit target, look from the front right, above.

        meshcat's camera orbits about the world origin, so the scene (``/meshcat``) and the
        floor grid are shifted together to put the middle of the robot there; distances
        between frames are unchanged.
        """
        origins = self.frame_transforms()[:, :3, 3]
        low, high = origins.min(axis=0), origins.max(axis=0)
        centre = (low + high) / 2
        radius = max(float(np.max(np.linalg.norm(origins - centre, axis=1))) + self.scale,
                     0.25 * self._size, 1e-3)
        shift = np.eye(4)
        shift[:3, 3] = -centre
        self._vis.set_transform(shift)
        direction = np.array([1.0, 1.0, 1.25])  # three.js y-up: (x, height, -y); about 35° above
        self._vis["/Cameras/default/rotated/<object>"].set_property(
            "position", list(1.7 * radius * direction / np.linalg.norm(direction)))

    def static_html(self) -> str:
        """The scene as a self-contained HTML page (no server needed)."""
        return scene_html(self._recorder.commands(), title=self.robot.name)

    def render_static(self, height: int = 420) -> Any:
        """The scene as notebook output that needs no kernel: an ``<iframe srcdoc>``."""
        from IPython.display import HTML

        page = self.static_html().replace("&", "&amp;").replace('"', "&quot;")
        return HTML(f'<div class="symoro-viewer" style="height: {height}px; width: 100%;">'
                    f'<iframe srcdoc="{page}" style="width: 100%; height: 100%; '
                    f'border: none"></iframe></div>')

    def start(self) -> "RobotViewer":
        """Start the meshcat server (once) and send it the scene."""
        if self.server is None or not self.server.running:
            self.server = MeshcatServer()
            self._recorder.server = self.server
            self._recorder.replay()
        return self

    @property
    def url(self) -> str:
        """The live viewer's address (starts the server)."""
        return self.start().server.web_url  # type: ignore[union-attr]

    def sliders(self) -> Any:
        """One slider per joint variable (passive joints of loops are solved, not slid)."""
        if self._slider_box is None:
            self._slider_box = widgets.VBox(layout=widgets.Layout(width="100%"))
        if not self._sliders:
            for name in self.joint_names:
                frame = next(f for f in self.robot.frames
                             if f.q is not None and f.q.name == name)
                if frame.sigma == 0:
                    low, high, step = -math.pi, math.pi, 0.01
                else:
                    low, high, step = -self._size, self._size, self._size / 200
                slider = widgets.FloatSlider(
                    value=self._q[name], min=low, max=high, step=step, description=name,
                    continuous_update=True, readout_format=".2f",
                    layout=widgets.Layout(width="98%"))
                slider.observe(self._on_slider, names="value")
                self._sliders[name] = slider
            self._loop_status = widgets.HTML() if self.robot.n_loops else None
            self._slider_box.children = tuple(self._sliders.values()) + (
                (self._loop_status,) if self._loop_status is not None else ())
            self._show_loop_status()
        return self._slider_box

    def _show_loop_status(self) -> None:
        if self._loop_status is None or not self.robot.n_loops:
            return
        residual = self.loop_residual
        self._loop_status.value = (
            "<small>loops closed</small>" if residual < 1e-6 else
            f"<small style='color: #d62728'>loops open by {residual:.3g}: no assembly for "
            f"these active joint values</small>")

    def _on_slider(self, change: Mapping[str, Any]) -> None:
        if self._syncing:
            return
        self.set_configuration({change["owner"].description: change["new"]})

    def show(self, height: int = 420) -> Any:
        """The live view: sliders and the meshcat page served by this kernel."""
        url = self.url
        frame = widgets.HTML(
            f'<iframe class="symoro-meshcat" src="{url}" style="width: 100%; '
            f'height: {height}px; border: none"></iframe>',
            layout=widgets.Layout(width="100%"))
        self._widget = _LiveView(
            [widgets.Box([frame], layout=widgets.Layout(flex="3 1 0%")),
             widgets.Box([self.sliders()], layout=widgets.Layout(flex="1 1 0%"))],
            layout=widgets.Layout(width="100%"))
        self._widget.viewer = weakref.ref(self)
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
        return [dict(zip(self.joint_names, row)) for row in array]

    def animate(self, steps: Sequence[Mapping[str, float]], fps: float = 25.0,
                repetitions: int = 1) -> None:
        """Store ``steps`` as a meshcat animation clip (plays in live and static views)."""
        import meshcat.animation as ma

        animation = ma.Animation(default_framerate=max(1, int(round(fps))))
        saved = self.solver.last
        for k, step in enumerate(steps):
            full = self.solver.solve({n: float(step.get(n, self._q[n]))
                                      for n in self.joint_names})
            with animation.at_frame(self._vis, k) as frame:
                for path, T in self._node_transforms(full).items():
                    frame[f"{ROOT}/{path}"].set_transform(T)
        self.solver.last = saved
        self._vis.set_animation(animation, play=False, repetitions=repetitions)

    def set_robot(self, robot: Robot, values: Mapping[str, float] | None = None) -> None:
        """Redraw for another robot (e.g. ``editor.robot`` after an edit)."""
        if values is not None:
            self.values = dict(values)
        self._sliders = {}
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
        self._recorder.server = None

    def __enter__(self) -> "RobotViewer":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __repr__(self) -> str:
        state = f"live at {self.server.web_url}" if self.running else "static"
        return (f"<RobotViewer {self.robot.name!r}: {self.robot.nf} frames, "
                f"{len(self.joint_names)} sliders, {state}>")
