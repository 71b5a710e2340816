"""The meshcat scene of a robot's MDH frames, kept in Python as the commands it is made of.

Every frame j of the table (guide §1.3–1.5) is drawn where ``Z · 0Tj`` puts it
(:class:`symoro.numeric.kinematics.FrameKinematics`):

* a triad, x red, y green, z blue, with z along the joint axis;
* the joint: a cylinder along z for a revolute joint, a box along z for a prismatic joint,
  a small sphere for a fixed frame (σ = 2); active joints orange, passive joints grey;
* the link from frame a(j) to frame j as the polyline of its parameters (guide eq. 1.3):
  origin of a(j) → ``bj`` along z_a(j) → ``dj`` along the common normal x (after γj and αj)
  → ``rj`` along zj → origin of j, so that a wrong parameter shows as a wrong segment;
* the world frame (-1), the base frame 0 at ``Z`` (guide §2.2.4) and a floor in world z = 0;
* for a robot read from a URDF (:func:`symoro.io.urdf_mdh.read_urdf`), its links' visual
  geometry (STL, COLLADA and Wavefront meshes, boxes, cylinders, spheres) under the MDH frame
  each link is fixed to (:func:`urdf_visuals`), shown or hidden as a whole
  (:meth:`RobotScene.show_meshes`: "frames only" or "meshes").

:class:`SceneRecorder` is the meshcat "window" that keeps the packed commands, so the scene is
written as a self-contained page (:func:`scene_html`, no server needed) or replayed to a live
server (:class:`symoro.notebook.server.MeshcatServer`).  :meth:`RobotScene.snapshot_png` draws
the same triads, joints, links and floor with matplotlib (Agg, no browser, any kernel): the
picture a saved notebook shows where its HTML scene cannot run (an untrusted notebook, a
viewer without JavaScript).

Examples
--------
>>> from symoro.numeric.kinematics import FrameKinematics
>>> from symoro.robot import Robot
>>> robot = Robot.serial(2, d=[0, 1])
>>> scene = RobotScene()
>>> scene.build(robot, FrameKinematics(robot), frame_geometry(robot, {}), {"th1": 0, "th2": 0})
>>> "symoro/frames/2/joint" in scene.paths()
True
>>> "MeshCat.Viewer" in scene.static_html()
True
"""

from __future__ import annotations

import base64
import html
import io
import json
import math
import uuid
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterable, Mapping, Sequence

import numpy as np
import sympy

try:   # the 3-D scene; without it, only the picture (matplotlib) of the same frames
    import meshcat
    import meshcat.animation as ma
    import meshcat.geometry as g
    import umsgpack
except ModuleNotFoundError as missing:   # the student install without meshcat
    meshcat = ma = g = umsgpack = None  # type: ignore[assignment]
    MESHCAT_MISSING: str | None = (f"the 3-D view needs meshcat ({missing.name} is not "
                                   "installed): pip install meshcat, or pip install "
                                   "'symoro[notebook]'")
else:
    MESHCAT_MISSING = None

from symoro.core.frames import mdh_matrix
from symoro.io.urdf import UrdfError, UrdfVisual, resolve_mesh
from symoro.io.urdf_mdh import UrdfMapping, UrdfWarning
from symoro.notebook.stl import StlError, stl_triangles, stl_with_normals
from symoro.numeric.kinematics import FrameKinematics
from symoro.robot import TRANSFORM_FIELDS, Frame, Robot
from symoro.runtime.values import MissingValueError, number

__all__ = ["RobotScene", "SceneRecorder", "ViewerError", "FrameVisual", "frame_geometry",
           "missing_symbols", "scene_html", "segment_transform", "urdf_visuals", "ROOT",
           "MESH_COLOR", "MESH_OPACITY"]

# Colours: axes as in every robotics text; joints stand out from the links.
X_COLOR, Y_COLOR, Z_COLOR = 0xD62728, 0x2CA02C, 0x1F77B4
ACTIVE_COLOR, PASSIVE_COLOR, FIXED_COLOR = 0xFF8C1A, 0xB0B0B0, 0x808080
LINK_COLOR, BASE_COLOR = 0x3C3C3C, 0x6B6B6B
#: Colour of a URDF visual without a ``<material><color>``.
MESH_COLOR = 0xC8C8C8
#: Opacity of the URDF visuals: the frames inside a link stay visible through its mesh.
MESH_OPACITY = 0.6
ROOT = "symoro"  # under meshcat's own root, /meshcat
SNAPSHOT_SIZE, SNAPSHOT_DPI = (5.6, 4.2), 80  # inches, dots per inch: a 448 x 336 picture
# How much the picture enlarges the view box (matplotlib's zoom): more cuts the floor's corners
# and the triads at the edge of the reach.
SNAPSHOT_ZOOM = 1.2
_UUID_NAMESPACE = uuid.UUID("5d1f2b9e-0c4e-4b7a-9a62-6f3e1d2c8b10")
_CAMERA = (1.0, 1.0, 1.25)  # meshcat camera direction, three.js axes (x, height, -y)
_Y_TO_Z = np.array([[1.0, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 0], [0, 0, 0, 1]])  # Rx(+90°)


class ViewerError(RuntimeError):
    """The scene cannot be built or shown (missing numeric values, server failure…)."""


# -- the scene as meshcat commands -----------------------------------------------------------
class SceneRecorder:
    """A meshcat "window" that keeps the scene tree and may forward commands to a server.

    meshcat's :class:`~meshcat.Visualizer` only calls ``window.send(command)``; keeping the
    packed commands here lets the scene be written as a static page without asking a server.
    ``server`` is anything with ``running`` and ``send(kind, path, packed)``.
    """

    def __init__(self) -> None:
        self.nodes: dict[str, dict[str, Any]] = {}
        self.animation: bytes | None = None
        self.server: Any = None

    def _node(self, path: str) -> dict[str, Any]:
        return self.nodes.setdefault(path, {"object": None, "properties": [],
                                            "transform": None})

    def send(self, command: Any) -> None:
        data = command.lower()
        packed = umsgpack.packb(data)
        kind, path = data["type"], data.get("path", "")
        if kind == "set_object":
            node = self._node(path)
            node["object"], node["properties"] = packed, []
        elif kind == "set_transform":
            self._node(path)["transform"] = packed
        elif kind == "set_property":  # the last value of a property is the one that counts
            properties = self._node(path)["properties"]
            properties[:] = [p for p in properties
                             if umsgpack.unpackb(p)["property"] != data["property"]]
            properties.append(packed)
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
        assert self.server is not None
        for packed in self.commands():
            data = umsgpack.unpackb(packed)
            self.server.send(data["type"], data.get("path", ""), packed)


def require_meshcat() -> None:
    """Raise :class:`ViewerError` saying what to install when meshcat is missing."""
    if MESHCAT_MISSING is not None:
        raise ViewerError(MESHCAT_MISSING)


def scene_html(commands: Iterable[bytes], title: str = "symoro") -> str:
    """A self-contained HTML page: meshcat's three.js viewer and the packed commands."""
    require_meshcat()
    script = Path(meshcat.__file__).parent / "viewer" / "dist" / "main.min.js"
    blobs = json.dumps([base64.b64encode(c).decode("ascii") for c in commands])
    return (
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>"
        f"{html.escape(title)}</title><style>body {{margin: 0;}} #meshcat-pane {{width: 100vw; "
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


# -- the picture (matplotlib) ------------------------------------------------------------------
def _segment(ax: Any, a: np.ndarray, b: np.ndarray, color: int, width: float, **kw: Any) -> None:
    ax.plot(*np.column_stack([a, b]), color=f"#{color:06x}", lw=width, solid_capstyle="butt",
            **kw)


def _point(M: np.ndarray, p: Sequence[float] | np.ndarray) -> np.ndarray:
    return M[:3, :3] @ np.asarray(p, dtype=float) + M[:3, 3]


def _triad(ax: Any, M: np.ndarray, length: float) -> None:
    for column, color in enumerate((X_COLOR, Y_COLOR, Z_COLOR)):
        _segment(ax, M[:3, 3], M[:3, 3] + length * M[:3, column], color, 2.0)


# -- geometry ----------------------------------------------------------------------------------
_LENGTHS, _ANGLES = ("b", "d", "r"), ("gamma", "alpha", "theta")


def missing_symbols(robot: Robot, values: Mapping[str, float]) -> tuple[list[str], list[str]]:
    """The symbols of the geometric table and of ``Z`` without a number: (lengths, angles).

    Lengths are the symbols of ``b``, ``d``, ``r`` and of the translation of ``Z``; angles
    those of ``γ``, ``α``, ``θ`` and of the rotation of ``Z``.  Joint variables are not
    missing (the viewer moves them).  Each list is sorted by name, without repeats.

    >>> robot = Robot.from_table("arm", sigma=[0, 0], d=[0, sympy.Symbol("L1")],
    ...                         r=[sympy.Symbol("H"), 0])
    >>> missing_symbols(robot, {"H": 0.3})
    (['L1'], [])
    """
    joints = {q.name for q in robot.joint_variables if q is not None}
    lengths: set[str] = set()
    angles: set[str] = set()
    for frame in robot.frames:
        for keys, found in ((_LENGTHS, lengths), (_ANGLES, angles)):
            for key in keys:
                found |= {s.name for s in getattr(frame, key).free_symbols}
    for k, value in enumerate(robot.Z):
        (lengths if k % 4 == 3 else angles).update(s.name for s in value.free_symbols)
    known = joints | set(values)
    return sorted(lengths - known), sorted(angles - known - lengths)


def frame_geometry(robot: Robot, values: Mapping[str, float]) -> dict[int, dict[str, Any]]:
    """Numeric γ, b, α, d, θ0, r0 of each frame and the points of its link polyline.

    The points, in frame a(j): the origin, the end of ``b`` along z, the end of ``d`` along
    the common normal, the origin of frame j (guide eq. 1.3, joint variable at zero).
    Raises :class:`ViewerError` naming the parameter and frame without a number.
    """
    out = {}
    for frame in robot.frames:
        where = f"frame {frame.j}"
        q = frame.q
        zero = {q: sympy.Integer(0)} if q is not None else {}
        try:
            p = {key: number(getattr(frame, key).xreplace(zero), values, f"{key}, {where}")
                 for key in TRANSFORM_FIELDS}
        except MissingValueError as exc:
            raise ViewerError(str(exc)) from None
        b_end = np.array([0.0, 0.0, p["b"]])
        d_end = b_end + p["d"] * np.array([math.cos(p["gamma"]), math.sin(p["gamma"]), 0])
        T = mdh_matrix(p["gamma"], p["b"], p["alpha"], p["d"], p["theta"], p["r"])
        out[frame.j] = {"params": p, "points": [np.zeros(3), b_end, d_end, T[:3, 3]],
                        "prismatic": frame.sigma == 1}
    return out


def segment_transform(start: np.ndarray, end: np.ndarray) -> np.ndarray:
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


# -- URDF visuals ------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)  # holds an array: compared by identity
class FrameVisual:
    """One visual geometry of a URDF link, placed in the MDH frame the link is fixed to.

    Attributes
    ----------
    frame : int
        The MDH frame (0 for the base) the link's body is.
    placement : ndarray
        4 × 4 placement of the visual's ``<origin>`` in that frame: the link's offset
        (:class:`symoro.io.urdf_mdh.LinkPlacement`) times the visual origin.
    visual : UrdfVisual
        The ``<visual>`` read (kind, size, scale, colour).
    file : Path or None
        The mesh file, resolved and checked (:func:`symoro.io.urdf.resolve_mesh`).
    name : str
        ``link.k``: the URDF link and the index of the visual in it (its meshcat node).
    """

    frame: int
    placement: np.ndarray
    visual: UrdfVisual
    file: Path | None = None
    name: str = ""


def urdf_visuals(mapping: UrdfMapping,
                 package_dirs: Mapping[str, str | Path] | None = None, *,
                 geometry: str = "visual") -> list[FrameVisual]:
    """The visual (or collision) geometry of a URDF robot, each piece placed in its MDH frame.

    A mesh that cannot be read (a package not found, a file outside the robot's folders, a
    type meshcat does not draw…) is left out with a :class:`~symoro.io.urdf_mdh.UrdfWarning`
    naming it: the frames can still be shown.

    Parameters
    ----------
    mapping : UrdfMapping
        From :func:`symoro.io.urdf_mdh.read_urdf` (it keeps the URDF document).
    package_dirs : mapping, optional
        ``package://NAME`` -> folder, as :func:`symoro.io.urdf.resolve_mesh` takes it.
    geometry : {"visual", "collision"}
        The links' ``<visual>`` elements, or their ``<collision>`` ones.
    """
    if geometry not in ("visual", "collision"):
        raise ValueError(f"geometry must be 'visual' or 'collision', not {geometry!r}")
    document = mapping.document
    if document is None:
        return []
    out = []
    for name, link in document.links.items():
        placement = mapping.links.get(name)
        if placement is None:
            continue
        for k, visual in enumerate(link.visuals if geometry == "visual" else link.collisions):
            file = None
            if visual.kind == "mesh":
                try:
                    file = resolve_mesh(visual.filename or "", document, package_dirs)
                except UrdfError as error:
                    warnings.warn(f"link '{name}' drawn without its mesh: {error}", UrdfWarning,
                                  stacklevel=2)
                    continue
            node = f"{name}.{k}".replace("/", "_")  # a meshcat path separates at '/'
            out.append(FrameVisual(placement.frame, placement.offset @ visual.origin, visual,
                                   file, node))
    return out


_MESH_READERS = {} if g is None else {
    ".stl": lambda path: g.StlMeshGeometry.from_stream(
        io.BytesIO(stl_with_normals(path))),  # zero normals would draw black
    ".dae": g.DaeMeshGeometry.from_file, ".obj": g.ObjMeshGeometry.from_file}


def _visual_geometry(item: FrameVisual) -> tuple[Any, np.ndarray]:
    """The meshcat geometry of a visual and its placement in the visual's origin frame."""
    visual, shape = item.visual, np.eye(4)
    if visual.kind == "mesh":
        assert item.file is not None
        geometry = _MESH_READERS[item.file.suffix.lower()](str(item.file))
        shape = np.diag([*visual.scale, 1.0])
    elif visual.kind == "box":
        geometry = g.Box(list(visual.size))
    elif visual.kind == "cylinder":  # URDF: along z; three.js: along y
        geometry, shape = g.Cylinder(visual.size[1], visual.size[0]), _Y_TO_Z
    else:
        geometry = g.Sphere(visual.size[0])
    return geometry, shape


# -- the scene ---------------------------------------------------------------------------------
class RobotScene:
    """The frames, joints and links of a robot as a meshcat scene, and their motion.

    One scene (one :class:`SceneRecorder`, one meshcat visualizer) lives as long as its
    viewer: :meth:`build` draws a robot, again after an edit, on the same recorder, so a
    live server keeps receiving the commands.
    """

    def __init__(self) -> None:
        self.recorder = SceneRecorder()
        # without meshcat the scene keeps its numbers only: its picture, not its 3-D view
        self.vis: Any = (meshcat.Visualizer(window=self.recorder) if MESHCAT_MISSING is None
                         else None)
        self.robot: Robot | None = None
        self.scale = 1.0
        self.size = 1.0
        self.q: dict[str, Any] = {}
        self.view_centre, self.view_radius = np.zeros(3), 1.0
        self.visuals: list[FrameVisual] = []
        self.meshes = True

    def build(self, robot: Robot, kinematics: FrameKinematics,
              geometry: Mapping[int, Mapping[str, Any]], q: Mapping[str, float],
              scale: float | None = None, *, visuals: Sequence[FrameVisual] = (),
              meshes: bool = True) -> None:
        """Draw ``robot`` at the joint values ``q`` (every joint variable, by name).

        ``scale`` is the length of the frame axes; by default 0.22 × the robot's size (the
        reach at ``q``, at least its longest parameter).  ``visuals`` (:func:`urdf_visuals`)
        are drawn under their frames, shown if ``meshes`` (:meth:`show_meshes`).
        """
        for item in visuals:
            if not 0 <= item.frame <= robot.nf:
                raise ViewerError(f"visual '{item.name}' hangs under frame {item.frame}, but "
                                  f"{robot.name!r} has frames 0..{robot.nf}")
        self.robot, self.kinematics, self.geometry = robot, kinematics, geometry
        self.visuals, self.meshes = list(visuals), meshes
        origins = kinematics.world(q)[:, :3, 3]
        reach = float(np.max(np.linalg.norm(origins - origins[0], axis=1)))
        longest = max(abs(info["params"][k]) for info in geometry.values()
                      for k in ("b", "d", "r"))
        size = max(reach, longest)
        self.size = size if size > 1e-9 else 1.0
        self.scale = scale if scale is not None else 0.22 * self.size
        if self.vis is not None:
            self._draw()
        self.update(q)
        self._camera(origins)

    def _path(self, *parts: object) -> Any:
        return self.vis["/".join([ROOT] + [str(p) for p in parts])]

    def _set(self, path: Any, geometry: Any, material: Any, transform: np.ndarray | None = None,
             ) -> None:
        obj = g.Mesh(geometry, material)
        key = "/".join(path.path.entries)
        obj.uuid = str(uuid.uuid5(_UUID_NAMESPACE, key + "#object"))  # stable static pages
        geometry.uuid = str(uuid.uuid5(_UUID_NAMESPACE, key + "#geometry"))
        material.uuid = str(uuid.uuid5(_UUID_NAMESPACE, key + "#material"))
        path.set_object(obj)
        if transform is not None:
            path.set_transform(transform)

    def _triad(self, node: Any, length: float) -> None:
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
        robot, s = self.robot, self.scale
        assert robot is not None
        self.vis[ROOT].delete()  # a redraw (another robot) starts from an empty scene
        self.vis["/Axes"].set_property("visible", False)  # our own world triad replaces it
        self.vis["/Grid"].set_property("visible", False)  # and our floor, in world z = 0
        self._floor()
        # world frame (-1) and the base frame 0 at Z
        self._triad(self._path("world"), 0.7 * s)
        if np.linalg.norm(self.kinematics.Z[:3, 3]) > 1e-9:
            self._set(self._path("world", "to_base"), g.Cylinder(1.0, 0.05 * s),
                      g.MeshLambertMaterial(color=BASE_COLOR, opacity=0.5),
                      segment_transform(np.zeros(3), self.kinematics.Z[:3, 3]))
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
        self._draw_visuals()

    def _draw_visuals(self) -> None:
        """The URDF visuals under ``frames/j/visual``: they move with frame j."""
        for item in self.visuals:
            geometry, shape = _visual_geometry(item)
            rgba = item.visual.rgba
            color = (MESH_COLOR if rgba is None else
                     int(round(255 * rgba[0])) << 16 | int(round(255 * rgba[1])) << 8
                     | int(round(255 * rgba[2])))
            opacity = MESH_OPACITY * (1.0 if rgba is None else rgba[3])
            self._set(self._path("frames", item.frame, "visual", item.name), geometry,
                      g.MeshLambertMaterial(color=color, opacity=opacity, transparent=True),
                      item.placement @ shape)
        self.show_meshes(self.meshes)

    def visual_paths(self) -> list[str]:
        """The meshcat group of each frame's visuals, ``symoro/frames/j/visual``."""
        return sorted({f"{ROOT}/frames/{item.frame}/visual" for item in self.visuals})

    def show_meshes(self, meshes: bool = True) -> None:
        """Show the URDF visuals (``True``, "meshes") or only the frames (``False``)."""
        self.meshes = bool(meshes)
        if self.vis is None:
            return
        for path in self.visual_paths():
            self.vis[path].set_property("visible", self.meshes)

    def _floor_lines(self) -> list[tuple[np.ndarray, np.ndarray]]:
        """The ends of the floor grid's lines, in the world plane z = 0."""
        half = max(1.2 * self.size, 5 * self.scale)
        ticks = np.linspace(-half, half, 11)
        ends = [(np.array([t, -half, 0.0]), np.array([t, half, 0.0])) for t in ticks]
        ends += [(np.array([-half, t, 0.0]), np.array([half, t, 0.0])) for t in ticks]
        return ends

    def _floor(self) -> None:
        """A square grid in the world plane z = 0, sized on the robot's reach."""
        ends = self._floor_lines()
        points = np.array([p for pair in ends for p in pair], dtype=np.float32).T
        path = self._path("world", "floor")
        key = "/".join(path.path.entries)
        geometry, material = g.PointsGeometry(points), g.LineBasicMaterial(color=0x9a9a9a)
        lines = g.LineSegments(geometry, material)
        for part, suffix in ((lines, "#object"), (geometry, "#geometry"), (material, "#material")):
            part.uuid = str(uuid.uuid5(_UUID_NAMESPACE, key + suffix))  # stable static pages
        path.set_object(lines)

    def _link_points(self, j: int) -> list[np.ndarray]:
        """The fixed part of link j's polyline, in frame a(j): up to ``d`` when r moves."""
        info = self.geometry[j]
        return list(info["points"][:3 if info["prismatic"] else 4])

    def _draw_link(self, j: int) -> None:
        assert self.robot is not None
        info, ant = self.geometry[j], self.robot.frame(j).ant
        points = self._link_points(j)
        radius = 0.07 * self.scale
        material = g.MeshLambertMaterial(color=LINK_COLOR)
        parent = self._path("frames", ant, f"link{j}")
        for n, (p, q) in enumerate(zip(points[:-1], points[1:], strict=True)):
            if np.linalg.norm(q - p) > 1e-9:
                self._set(parent[f"seg{n}"], g.Cylinder(1.0, radius), material,
                          segment_transform(p, q))
        if info["prismatic"]:  # r varies: a unit segment along -z of frame j, scaled by r
            node = self._path("frames", j, "rlink")
            self._set(node["seg"], g.Cylinder(1.0, radius), material,
                      segment_transform(np.array([0, 0, -1.0]), np.zeros(3)))

    def _camera(self, origins: np.ndarray) -> None:
        """Frame the robot: centre it on the orbit target, look from the front right, above.

        meshcat's camera orbits about the world origin, so the scene (``/meshcat``) and the
        floor grid are shifted together to put the middle of the robot there; distances
        between frames are unchanged.
        """
        low, high = origins.min(axis=0), origins.max(axis=0)
        centre = (low + high) / 2
        radius = max(float(np.max(np.linalg.norm(origins - centre, axis=1))) + self.scale,
                     0.25 * self.size, 1e-3)
        self.view_centre, self.view_radius = centre, radius  # the picture frames it alike
        if self.vis is None:
            return
        shift = np.eye(4)
        shift[:3, 3] = -centre
        self.vis.set_transform(shift)
        direction = np.array(_CAMERA)  # three.js y-up: (x, height, -y); about 32° above
        self.vis["/Cameras/default/rotated/<object>"].set_property(
            "position", list(1.7 * radius * direction / np.linalg.norm(direction)))

    # -- motion --------------------------------------------------------------------------
    def node_transforms(self, q: Mapping[str, Any]) -> dict[str, np.ndarray]:
        """The transform of every moving node (path -> 4 × 4) for joint values ``q``."""
        assert self.robot is not None
        T = self.kinematics.world(q)
        out = {f"frames/{j}": T[..., j, :, :] for j in range(self.robot.nf + 1)}
        for frame in self.robot.frames:
            if frame.sigma == 1 and frame.q is not None:
                r = self.geometry[frame.j]["params"]["r"] + np.asarray(q[frame.q.name])
                r = np.where(np.abs(r) < 1e-6, 1e-6, r)  # a zero scale would be singular
                S = np.zeros(np.shape(r) + (4, 4))
                S[..., 0, 0] = S[..., 1, 1] = S[..., 3, 3] = 1.0
                S[..., 2, 2] = r
                out[f"frames/{frame.j}/rlink"] = S
        return out

    def update(self, q: Mapping[str, Any]) -> None:
        """Move the scene to the joint values ``q``."""
        self.q = dict(q)
        if self.vis is None:
            return
        for path, T in self.node_transforms(q).items():
            self._path(path).set_transform(T)

    def animate(self, configurations: Sequence[Mapping[str, float]], fps: float = 25.0,
                repetitions: int = 1) -> None:
        """Store the configurations as a meshcat animation clip (live and static views)."""
        require_meshcat()
        animation = ma.Animation(default_framerate=max(1, int(round(fps))))
        for k, q in enumerate(configurations):
            with animation.at_frame(self.vis, k) as frame:
                for path, T in self.node_transforms(q).items():
                    frame[f"{ROOT}/{path}"].set_transform(T)
        self.vis.set_animation(animation, play=False, repetitions=repetitions)

    # -- views ---------------------------------------------------------------------------
    def paths(self) -> list[str]:
        """The meshcat paths of the objects drawn (for tests and curious users)."""
        prefix = "/meshcat/"
        return [p[len(prefix):] if p.startswith(prefix) else p
                for p, node in self.recorder.nodes.items() if node["object"] is not None]

    def snapshot_png(self, q: Mapping[str, Any] | None = None, *,
                     size: tuple[float, float] = SNAPSHOT_SIZE, dpi: int = SNAPSHOT_DPI,
                     ) -> bytes:
        """A PNG picture of the scene at ``q`` (default: where it was last moved).

        Drawn with matplotlib's Agg canvas (no browser, no display): the same triads (x red,
        y green, z blue), joints, link polylines, base and floor as the meshcat scene, from
        the same numbers (:meth:`node_transforms`, the link polylines of
        :func:`frame_geometry`), seen from meshcat's camera direction.  The bytes depend only
        on the scene and ``q`` (fixed size and resolution, no metadata), so a saved notebook
        does not change when it is re-executed.
        """
        assert self.robot is not None, "build() the scene first"
        # why: imported here, so that the viewer costs matplotlib only when a picture is drawn
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure

        q = self.q if q is None else q
        figure = Figure(figsize=size, dpi=dpi, facecolor="white")
        FigureCanvasAgg(figure)
        ax = figure.add_subplot(projection="3d")
        figure.subplots_adjust(0, 0, 1, 1)
        self._plot(ax, self.node_transforms(q))
        x, height, minus_y = _CAMERA
        ax.view_init(elev=math.degrees(math.atan2(height, math.hypot(x, minus_y))),
                     azim=math.degrees(math.atan2(-minus_y, x)))
        centre, radius = self.view_centre, 0.8 * self.view_radius
        ax.set(xlim=(centre[0] - radius, centre[0] + radius),
               ylim=(centre[1] - radius, centre[1] + radius),
               zlim=(centre[2] - radius, centre[2] + radius))
        ax.set_box_aspect((1, 1, 1), zoom=SNAPSHOT_ZOOM)
        ax.set_axis_off()
        buffer = io.BytesIO()
        figure.savefig(buffer, format="png", metadata={"Software": None})
        return buffer.getvalue()

    def _plot(self, ax: Any, T: Mapping[str, np.ndarray]) -> None:
        """Draw the scene on matplotlib 3-D axes, the nodes placed by ``T`` (world frame)."""
        assert self.robot is not None
        s = self.scale
        centre, radius = self.view_centre, 0.8 * self.view_radius
        for a, b in self._floor_lines():  # only what lies in the picture's box
            a, b = (np.clip(p, centre - radius, centre + radius) for p in (a, b))
            if np.linalg.norm(b - a) > 1e-9 and abs(a[2] - centre[2]) <= radius:
                _segment(ax, a, b, 0x9A9A9A, 0.6)
        _triad(ax, np.eye(4), 0.7 * s)
        if self.meshes:
            self._plot_meshes(ax, T)
        Z = self.kinematics.Z
        if np.linalg.norm(Z[:3, 3]) > 1e-9:
            _segment(ax, np.zeros(3), Z[:3, 3], BASE_COLOR, 2.5, alpha=0.5)
        base = T["frames/0"]
        _segment(ax, _point(base, [0, 0, -0.08 * s]), base[:3, 3], BASE_COLOR, 14)
        _triad(ax, base, s)
        for frame in self.robot.frames:
            self._plot_frame(ax, T, frame)

    def _plot_frame(self, ax: Any, T: Mapping[str, np.ndarray], frame: Frame) -> None:
        """Link j from its antecedent's frame, its joint (a bar along z, a dot if fixed) and
        its triad."""
        assert self.robot is not None
        s = self.scale
        M, ant = T[f"frames/{frame.j}"], T[f"frames/{frame.ant}"]
        points = [_point(ant, p) for p in self._link_points(frame.j)]
        if frame.sigma == 1:  # the moving part of r: along -z of frame j, scaled by r
            points += [_point(M, [0, 0, -T[f"frames/{frame.j}/rlink"][2, 2]]), M[:3, 3]]
        for a, b in zip(points[:-1], points[1:], strict=True):
            if np.linalg.norm(b - a) > 1e-9:
                _segment(ax, a, b, LINK_COLOR, 3.0)
        color = (FIXED_COLOR if frame.sigma == 2 else
                 ACTIVE_COLOR if frame.mu == 1 else PASSIVE_COLOR)
        if frame.sigma == 2:
            ax.plot(*M[:3, 3:4], "o", color=f"#{color:06x}", ms=5)
        else:  # revolute: a thick short bar along z; prismatic: a longer, thinner one
            half = (0.45 if frame.sigma == 0 else 0.55) * s
            _segment(ax, _point(M, [0, 0, -half]), _point(M, [0, 0, half]), color,
                     8 if frame.sigma == 0 else 6)
        _triad(ax, M, (0.7 if frame.j > self.robot.nj else 1.0) * s)

    def _plot_meshes(self, ax: Any, T: Mapping[str, np.ndarray]) -> None:
        """The STL meshes of the URDF visuals, shaded by their facing of the camera.

        Other mesh formats are drawn by meshcat only (:mod:`symoro.notebook.stl`); a mesh
        that cannot be read is left out of the picture with a warning naming it.
        """
        # why: imported here, like the rest of matplotlib, only when a picture is drawn
        from mpl_toolkits.mplot3d.art3d import Poly3DCollection

        pieces, colours = [], []
        x, height, minus_y = _CAMERA  # light from the camera: faces seen edge-on are darker
        light = np.array([x, -minus_y, height]) / math.hypot(x, minus_y, height)
        for item in self.visuals:
            if item.visual.kind != "mesh" or item.file is None \
                    or item.file.suffix.lower() != ".stl":
                continue
            try:
                triangles = stl_triangles(item.file)
            except (StlError, OSError) as error:
                warnings.warn(f"{item.name} left out of the picture: {error}", UrdfWarning,
                              stacklevel=3)
                continue
            M = T[f"frames/{item.frame}"] @ item.placement @ np.diag([*item.visual.scale, 1.0])
            world = triangles @ M[:3, :3].T + M[:3, 3]
            normals = np.cross(world[:, 1] - world[:, 0], world[:, 2] - world[:, 0])
            length = np.linalg.norm(normals, axis=1)
            keep = length > 0
            world, normals = world[keep], normals[keep] / length[keep, None]
            rgba = item.visual.rgba
            colour = (np.array([(MESH_COLOR >> k & 0xFF) / 255 for k in (16, 8, 0)])
                      if rgba is None else np.array(rgba[:3]))
            shade = 0.45 + 0.55 * np.abs(normals @ light)
            alpha = MESH_OPACITY * (1.0 if rgba is None else rgba[3])
            pieces.append(world)
            colours.append(np.column_stack([shade[:, None] * colour,
                                            np.full(len(world), alpha)]))
        if pieces:
            ax.add_collection3d(Poly3DCollection(np.concatenate(pieces),
                                                 facecolors=np.concatenate(colours),
                                                 edgecolors="none"))

    def static_html(self) -> str:
        """The scene as a self-contained HTML page (no server needed)."""
        return scene_html(self.recorder.commands(),
                          title=self.robot.name if self.robot is not None else "symoro")
