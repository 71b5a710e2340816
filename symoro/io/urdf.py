"""The URDF document: safe reading and writing of the XML, nothing of the MDH notation.

A URDF file describes a robot as a tree of ``<link>`` elements (a body: its ``<inertial>``
and its ``<visual>`` geometry) joined by ``<joint>`` elements (``revolute``, ``continuous``,
``prismatic``, ``fixed``…), each placing its child link's frame in its parent link's frame by
an ``<origin xyz rpy>`` and moving it about or along an ``<axis>``.  :func:`parse_urdf` reads
one into a :class:`UrdfDocument` of plain numbers (NumPy 4×4 placements); the conversion to
modified-DH frames is :mod:`symoro.io.urdf_mdh`.  :func:`format_urdf` writes a document back.

A URDF shared in a course or downloaded with a robot must not be able to do anything but
describe it: the XML goes through ``defusedxml`` with document type definitions refused, so
no entity is ever expanded (the "billion laughs") and no external reference is ever resolved
or fetched; nothing in a file is evaluated.  Numbers must be finite decimal numbers, files
and element counts are bounded (:data:`MAX_URDF_BYTES`, :data:`MAX_URDF_ELEMENTS`).  Each
mistake stops with one :class:`UrdfError` that names the file, the line and the element.

Checked here: the XML, the ``<robot>`` name, each element's required attributes and
children, numbers, unique link and joint names, joints naming existing links, a non-zero
axis, a non-negative mass.  The tree itself (one root, no cycle, a link with one parent) is
checked by :func:`UrdfDocument.tree`.

Examples
--------
>>> doc = parse_urdf('''<robot name="pendulum">
...   <link name="base"/>
...   <link name="arm"><inertial><mass value="2"/>
...     <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.01"/></inertial></link>
...   <joint name="hinge" type="continuous"><parent link="base"/><child link="arm"/>
...     <origin xyz="0 0 1" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/></joint>
... </robot>''')
>>> doc.name, list(doc.links), doc.joints["hinge"].type
('pendulum', ['base', 'arm'], 'continuous')
>>> doc.joints["hinge"].origin[:3, 3]
array([0., 0., 1.])
>>> parse_urdf('<robot name="x"><joint name="j" type="helical"/></robot>')
Traceback (most recent call last):
...
symoro.io.urdf.UrdfError: <string>, line 1, <joint name="j">: unknown joint type 'helical' \
(expected revolute, continuous, prismatic or fixed)
"""

from __future__ import annotations

import math
import os
import re
import warnings
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence

import numpy as np
from defusedxml import DefusedXmlException
from defusedxml.ElementTree import DefusedXMLParser

from symoro.core.frames import numeric_transform

__all__ = ["UrdfError", "UrdfWarning", "UrdfDocument", "UrdfLink", "UrdfJoint", "UrdfInertial",
           "UrdfVisual", "UrdfLimit", "parse_urdf", "format_urdf", "origin_matrix", "rpy_angles",
           "resolve_mesh", "MAX_URDF_BYTES", "MAX_URDF_ELEMENTS", "MAX_MESH_BYTES",
           "MESH_TYPES", "JOINT_TYPES", "SYMORO_NAMESPACE", "MAX_LENGTH", "MAX_MASS",
           "MAX_INERTIA", "MAX_ANGLE", "SHAPES"]

#: Largest URDF file read, in bytes (real robots take well under 1 MB).
MAX_URDF_BYTES = 20_000_000
#: Most XML elements a URDF may hold (a 100-joint humanoid has about 2,000).
MAX_URDF_ELEMENTS = 200_000
#: Largest length (m) a URDF may give: no robot is a thousand kilometres long, and beyond
#: this the products of the conversion lose the robot's scale (or overflow).
MAX_LENGTH = 1e6
#: Largest mass (kg) and moment of inertia (kg m²) a URDF may give.
MAX_MASS = 1e9
MAX_INERTIA = 1e15
#: Largest angle (rad) of an ``rpy``: angles are taken modulo 2π, with every digit lost.
MAX_ANGLE = 1e6
#: The shapes of a ``<geometry>``; anything else inside one is ignored with a warning.
SHAPES = ("box", "cylinder", "sphere", "mesh", "capsule")
#: Largest mesh file read for the 3-D scene, in bytes.
MAX_MESH_BYTES = 50_000_000
#: Mesh files the scene draws (meshcat's STL, COLLADA and Wavefront geometries).
MESH_TYPES = (".stl", ".dae", ".obj")
#: Joint types that describe a tree of bodies joined by one-degree-of-freedom joints.
JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed")
#: URDF joint types that exist but have no place in a tree of one-DOF joints.
_UNSUPPORTED_TYPES = {"floating": "a free 6-DOF joint", "planar": "a 3-DOF planar joint"}
#: Namespace of the attributes symoro adds (the rotor inertia, which URDF lacks); other
#: URDF readers ignore them.
SYMORO_NAMESPACE = "urn:symoro:urdf"

_NUMBER = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?")


class UrdfWarning(UserWarning):
    """A URDF that converts, with something the user may want to change (e.g. ``tol``), or
    a defect of its visual description that is ignored (file, line and element named)."""


class UrdfError(ValueError):
    """A URDF that cannot be read or converted: ``file, line N, <element>: what is wrong``.

    Attributes
    ----------
    file : str
        The file name as given (``"<string>"`` for text).
    line : int or None
        1-based line of the offending element.
    element : str or None
        The element, as ``<joint name="elbow">``.
    reason : str
        The message without its location.

    Examples
    --------
    >>> import symoro as sm
    >>> try:
    ...     sm.load_urdf('''<robot name="r"><link name="a"/><link name="b"/>
    ... <joint name="j" type="planar"><parent link="a"/><child link="b"/></joint></robot>''')
    ... except sm.UrdfError as error:
    ...     print(error.line, error.element, error.reason)
    2 <joint name="j"> joint type 'planar' (a 3-DOF planar joint) is not supported: ...
    """

    def __init__(self, reason: str, *, file: str = "<string>", line: int | None = None,
                 element: str | None = None) -> None:
        self.reason, self.file, self.line, self.element = reason, file, line, element
        where = file + (f", line {line}" if line is not None else "")
        where += f", {element}" if element else ""
        super().__init__(f"{where}: {reason}")


# -- the document ---------------------------------------------------------------------------

@dataclass(frozen=True, eq=False)  # holds arrays: compared by identity
class UrdfInertial:
    """``<inertial>``: mass, placement of the centre-of-mass frame in the link frame, and the
    inertia tensor about the centre of mass in that frame (``ixx ixy …`` are tensor entries)."""

    mass: float
    origin: np.ndarray
    inertia: np.ndarray
    line: int | None = None


@dataclass(frozen=True, eq=False)  # holds arrays: compared by identity
class UrdfVisual:
    """``<visual>`` (or ``<collision>``): one geometry placed in the link frame.

    ``kind`` is ``"mesh"`` (``filename``, ``scale``), ``"box"`` (``size``: 3 sides),
    ``"cylinder"`` (``size``: radius, length, along z) or ``"sphere"`` (``size``: radius).
    """

    kind: str
    origin: np.ndarray
    size: tuple[float, ...] = ()
    filename: str | None = None
    scale: tuple[float, float, float] = (1.0, 1.0, 1.0)
    rgba: tuple[float, float, float, float] | None = None
    line: int | None = None


@dataclass(frozen=True, eq=False)  # holds arrays: compared by identity
class UrdfLink:
    name: str
    inertial: UrdfInertial | None = None
    visuals: tuple[UrdfVisual, ...] = ()
    line: int | None = None
    #: the ``<collision>`` geometries, read like the visuals (often lighter meshes)
    collisions: tuple[UrdfVisual, ...] = ()


@dataclass(frozen=True)
class UrdfLimit:
    """``<limit>``: position bounds (None when absent), effort and velocity bounds."""

    lower: float | None = None
    upper: float | None = None
    effort: float | None = None
    velocity: float | None = None


@dataclass(frozen=True, eq=False)  # holds arrays: compared by identity
class UrdfJoint:
    """``<joint>``: the child link's frame in the parent link's frame is ``origin`` times the
    joint's motion about or along ``axis`` (a unit vector of the child frame)."""

    name: str
    type: str
    parent: str
    child: str
    origin: np.ndarray
    axis: np.ndarray
    limit: UrdfLimit | None = None
    mimic: str | None = None
    damping: float = 0.0
    friction: float = 0.0
    armature: float = 0.0
    line: int | None = None

    @property
    def moving(self) -> bool:
        return self.type != "fixed"


@dataclass(frozen=True, eq=False)  # holds arrays: compared by identity
class UrdfDocument:
    """A parsed URDF: links and joints by name, in the file's order."""

    name: str
    links: Mapping[str, UrdfLink]
    joints: Mapping[str, UrdfJoint]
    file: str = "<string>"
    directory: str | None = None
    text: str = field(default="", repr=False)

    def error(self, reason: str, item: UrdfLink | UrdfJoint | None = None) -> UrdfError:
        """An error located at a link or joint of this document."""
        if item is None:
            return UrdfError(reason, file=self.file)
        kind = "joint" if isinstance(item, UrdfJoint) else "link"
        return UrdfError(reason, file=self.file, line=item.line,
                         element=f'<{kind} name="{item.name}">')

    def tree(self) -> tuple[str, dict[str, list[UrdfJoint]]]:
        """The root link and each link's child joints (file order), the tree checked.

        Raises :class:`UrdfError` for a link with two parent joints (a closed chain), no root
        or two roots, and links out of reach of the root (a joint cycle).
        """
        parent_joint: dict[str, UrdfJoint] = {}
        children: dict[str, list[UrdfJoint]] = {name: [] for name in self.links}
        for joint in self.joints.values():
            if joint.child in parent_joint:
                other = parent_joint[joint.child].name
                raise self.error(
                    f"link '{joint.child}' is already the child of joint '{other}': a link "
                    "with two parents closes a loop, and URDF describes trees only", joint)
            parent_joint[joint.child] = joint
            children[joint.parent].append(joint)
        roots = [name for name in self.links if name not in parent_joint]
        if not roots:
            raise self.error("every link is the child of a joint: the joints form a cycle")
        if len(roots) > 1:
            raise self.error(f"the links form {len(roots)} separate trees (roots "
                             f"{', '.join(repr(r) for r in roots[:5])}): a robot has one root",
                             self.links[roots[1]])
        reached, stack = {roots[0]}, [roots[0]]
        while stack:
            for joint in children[stack.pop()]:
                reached.add(joint.child)
                stack.append(joint.child)
        lost = [name for name in self.links if name not in reached]
        if lost:
            joint = parent_joint[lost[0]]
            raise self.error(f"joint cycle: link '{lost[0]}' cannot be reached from the root "
                             f"'{roots[0]}'", joint)
        return roots[0], children


# -- placements -------------------------------------------------------------------------------

def origin_matrix(xyz: Sequence[float] = (0.0, 0.0, 0.0),
                  rpy: Sequence[float] = (0.0, 0.0, 0.0)) -> np.ndarray:
    """The 4×4 placement of an ``<origin>``: ``Trans(xyz) Rz(yaw) Ry(pitch) Rx(roll)``.

    URDF's roll, pitch, yaw are rotations about the fixed x, y, z axes; ``Ry(p)`` is written
    ``Rx(-π/2) Rz(p) Rx(π/2)`` so that the one numeric transform of
    :func:`symoro.core.frames.numeric_transform` serves (zero angles are skipped: exact).

    >>> np.round(origin_matrix((1, 2, 3), (0, 0, np.pi / 2)), 12)[:3]
    array([[ 0., -1.,  0.,  1.],
           [ 1.,  0.,  0.,  2.],
           [ 0.,  0.,  1.,  3.]])
    """
    roll, pitch, yaw = (float(a) for a in rpy)
    ops: list[tuple[str, float]] = [("Rz", yaw)]
    if pitch:
        ops += [("Rx", -math.pi / 2), ("Rz", pitch), ("Rx", math.pi / 2)]
    ops.append(("Rx", roll))
    T = numeric_transform([(kind, value) for kind, value in ops if value])
    T[:3, 3] = [float(v) for v in xyz]
    return T


def rpy_angles(R: np.ndarray) -> tuple[float, float, float]:
    """Roll, pitch, yaw of a rotation matrix, the inverse of :func:`origin_matrix`.

    >>> R = origin_matrix(rpy=(0.1, -0.2, 0.3))[:3, :3]
    >>> np.allclose(rpy_angles(R), (0.1, -0.2, 0.3))
    True
    """
    # yaw first, then pitch and roll from Rz(-yaw) R = Ry(pitch) Rx(roll), whose entries
    # stay well-conditioned near the gimbal lock (pitch = ±π/2): the three angles give R
    # back to round-off whatever the pitch (the textbook atan2 of the third row loses
    # digits as 1/cos(pitch))
    yaw = math.atan2(R[1, 0], R[0, 0]) if math.hypot(R[0, 0], R[1, 0]) > 1e-300 else 0.0
    c, s = math.cos(yaw), math.sin(yaw)
    pitch = math.atan2(-R[2, 0], c * R[0, 0] + s * R[1, 0])
    roll = math.atan2(s * R[0, 2] - c * R[1, 2], c * R[1, 1] - s * R[0, 1])
    return roll, pitch, yaw


# -- reading ----------------------------------------------------------------------------------

class _LineBuilder(ET.TreeBuilder):
    """A tree builder that records the line of each element's start tag."""

    def __init__(self) -> None:
        super().__init__()
        self.lines: dict[ET.Element, int] = {}
        self.count = 0
        self.parser: DefusedXMLParser | None = None

    def start(self, tag: str | Callable[..., Any], attrs: dict[str, str]) -> ET.Element:
        element = super().start(tag, attrs)
        self.count += 1
        if self.count > MAX_URDF_ELEMENTS:
            raise UrdfError(f"more than {MAX_URDF_ELEMENTS} XML elements")
        assert self.parser is not None
        self.lines[element] = self.parser.parser.CurrentLineNumber
        return element


def _source(source: str | os.PathLike[str] | bytes) -> tuple[bytes, str, str | None]:
    """The bytes of a URDF given as text or as a path, its display name and directory."""
    if isinstance(source, bytes):
        return source, "<string>", None
    if isinstance(source, str) and source.lstrip("\ufeff \t\r\n").startswith("<"):
        # a text read elsewhere may keep its byte-order mark: a text, not a path
        return source.lstrip("\ufeff").encode("utf-8"), "<string>", None
    path = Path(source)
    try:
        size = path.stat().st_size
        if size > MAX_URDF_BYTES:
            raise UrdfError(f"the file has {size} bytes, more than the {MAX_URDF_BYTES} "
                            "read (symoro.io.urdf.MAX_URDF_BYTES)", file=str(source))
        data = path.read_bytes()
    except OSError as error:
        raise UrdfError(f"cannot read the file: {error.strerror or error}",
                        file=str(source)) from None
    return data, str(source), str(path.resolve().parent)


_DECLARATION = re.compile(rb"(\xef\xbb\xbf)?([ \t\r\n]+)(<\?xml[^>]*\?>)")
_UTF8 = re.compile(rb"""encoding\s*=\s*["'](utf-?8|us-ascii|ascii)["']""", re.IGNORECASE)


def _declaration_first(data: bytes, file: str) -> bytes:
    """The text with blank lines before its ``<?xml …?>`` declaration made harmless.

    Expat refuses a declaration that does not open the text; urdfdom reads such files.
    The declaration is blanked out (its line kept, so the lines of errors stay right)
    when it declares UTF-8 or nothing, which the text then is read as; another encoding
    is refused, as it could not be honoured.
    """
    match = _DECLARATION.match(data)
    if match is None:
        return data
    declaration = match.group(3)
    if b"encoding" in declaration and not _UTF8.search(declaration):
        raise UrdfError("the XML declaration does not open the text and names an encoding "
                        "other than UTF-8: remove what comes before it", file=file, line=1)
    line = data[:match.start(3)].count(b"\n") + 1
    warnings.warn(f"{file}, line {line}: blank text before the XML declaration, ignored",
                  UrdfWarning, stacklevel=5)
    start = match.start(2)
    return data[:start] + match.group(2) + b" " * len(declaration) + data[match.end(3):]


def _same_element(a: ET.Element, b: ET.Element) -> bool:
    """The same tag, attributes, text and children, recursively (a duplicated element)."""
    return (a.tag == b.tag and a.attrib == b.attrib and (a.text or "").strip()
            == (b.text or "").strip() and len(a) == len(b)
            and all(_same_element(x, y) for x, y in zip(a, b, strict=True)))


def _parse_xml(data: bytes, file: str) -> tuple[ET.Element, dict[ET.Element, int]]:
    if len(data) > MAX_URDF_BYTES:
        raise UrdfError(f"the text has {len(data)} bytes, more than the {MAX_URDF_BYTES} read",
                        file=file)
    data = _declaration_first(data, file)
    builder = _LineBuilder()
    parser = DefusedXMLParser(target=builder, forbid_dtd=True, forbid_entities=True,
                              forbid_external=True)
    builder.parser = parser
    try:
        parser.feed(data)
        root = parser.close()
    except DefusedXmlException as error:
        line = parser.parser.CurrentLineNumber
        raise UrdfError(f"refused: {type(error).__name__} — symoro reads no document type "
                        "definition, expands no entity and follows no external reference",
                        file=file, line=line) from None
    except ET.ParseError as error:
        raise UrdfError(f"not well-formed XML: {error}", file=file,
                        line=error.position[0]) from None
    except (LookupError, ValueError) as error:  # an unknown encoding= in the declaration
        raise UrdfError(f"cannot decode the text: {error}", file=file,
                        line=parser.parser.CurrentLineNumber) from None
    except UrdfError as error:
        raise UrdfError(error.reason, file=file,
                        line=parser.parser.CurrentLineNumber) from None
    return root, builder.lines


class _Reader:
    """Turns the XML tree into a :class:`UrdfDocument`, naming each element in errors."""

    def __init__(self, root: ET.Element, lines: dict[ET.Element, int], file: str) -> None:
        self.root, self.lines, self.file = root, lines, file
        self.materials: dict[str, tuple[float, float, float, float]] = {}

    def error(self, reason: str, element: ET.Element, owner: ET.Element | None = None
              ) -> UrdfError:
        owner = owner if owner is not None else element
        name = owner.get("name")
        label = f'<{owner.tag} name="{name}">' if name is not None else f"<{owner.tag}>"
        if owner is not element:
            label += f" <{element.tag}>"
        return UrdfError(reason, file=self.file, line=self.lines.get(element), element=label)

    def warn(self, reason: str, element: ET.Element, owner: ET.Element | None = None) -> None:
        """A :class:`UrdfWarning` for a defect that touches neither kinematics nor inertia
        (what urdfdom reads without a word), located like an error."""
        warnings.warn(str(self.error(reason, element, owner)), UrdfWarning, stacklevel=6)

    def numbers(self, element: ET.Element, key: str, count: int, owner: ET.Element,
                default: Sequence[float] | None = None,
                bound: tuple[float, str] | None = None) -> tuple[float, ...]:
        text = element.get(key)
        if text is None:
            if default is None:
                raise self.error(f"attribute '{key}' is missing", element, owner)
            return tuple(default)
        items = text.split()
        if len(items) != count:
            raise self.error(f"attribute {key}=\"{text[:60]}\": expected {count} number(s), "
                             f"got {len(items)}", element, owner)
        values = []
        for item in items:
            if not _NUMBER.fullmatch(item):
                raise self.error(f"attribute {key}=\"{text[:60]}\": '{item[:30]}' is not a "
                                 "decimal number", element, owner)
            value = float(item)
            if not math.isfinite(value):
                raise self.error(f"attribute {key}=\"{text[:60]}\": {item[:30]} is out of "
                                 "range", element, owner)
            if bound is not None and abs(value) > bound[0]:
                raise self.error(f"attribute {key}=\"{text[:60]}\": {item[:30]} is more "
                                 f"than the {bound[0]:g} {bound[1]} any robot has", element,
                                 owner)
            values.append(value)
        return tuple(values)

    def number(self, element: ET.Element, key: str, owner: ET.Element,
               default: float | None = None, bound: tuple[float, str] | None = None
               ) -> float:
        return self.numbers(element, key, 1, owner,
                            None if default is None else (default,), bound)[0]

    def child(self, element: ET.Element, tag: str, required: bool = False
              ) -> ET.Element | None:
        found = element.findall(tag)
        if len(found) > 1:
            if all(_same_element(found[0], other) for other in found[1:]):
                self.warn(f"<{tag}> appears {len(found)} times, identically: one is read",
                          found[1], element)
                return found[0]
            raise self.error(f"more than one <{tag}>", found[1], element)
        if not found and required:
            raise self.error(f"<{tag}> is missing", element)
        return found[0] if found else None

    def origin(self, element: ET.Element, owner: ET.Element) -> np.ndarray:
        origin = self.child(element, "origin")
        if origin is None:
            return np.eye(4)
        xyz = self.numbers(origin, "xyz", 3, owner, (0.0, 0.0, 0.0), (MAX_LENGTH, "m"))
        rpy = self.numbers(origin, "rpy", 3, owner, (0.0, 0.0, 0.0), (MAX_ANGLE, "rad"))
        return origin_matrix(xyz, rpy)

    def name(self, element: ET.Element) -> str:
        name = element.get("name")
        if not name or not name.strip():
            raise self.error("attribute 'name' is missing or empty", element)
        if len(name) > 200 or any(ord(c) < 32 for c in name):
            raise self.error("the name is longer than 200 characters or holds control "
                             "characters", element)
        return name

    # -- elements ---------------------------------------------------------------------------
    def inertial(self, link: ET.Element) -> UrdfInertial | None:
        element = self.child(link, "inertial")
        if element is None:
            return None
        mass_element = self.child(element, "mass")
        inertia = self.child(element, "inertia")
        if mass_element is None or inertia is None:
            missing = "<mass>" if mass_element is None else "<inertia>"
            raise self.error(f"<inertial> without {missing}: give both, or leave out "
                             "<inertial> for a massless link", element, link)
        mass = self.number(mass_element, "value", link, bound=(MAX_MASS, "kg"))
        if mass < 0:
            raise self.error(f"negative mass {mass}", mass_element, link)
        xx, xy, xz, yy, yz, zz = (self.number(inertia, key, link, bound=(MAX_INERTIA, "kg m²"))
                                  for key in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz"))
        tensor = np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])
        if min(xx, yy, zz) < -max(1e-15, 1e-9 * max(xx, yy, zz)):  # not round-off
            raise self.error(f"negative moment of inertia ({xx}, {yy}, {zz})", inertia, link)
        return UrdfInertial(mass=mass, origin=self.origin(element, link), inertia=tensor,
                            line=self.lines.get(element))

    def color(self, material: ET.Element | None, link: ET.Element
              ) -> tuple[float, float, float, float] | None:
        if material is None:
            return None
        color = material.find("color")
        if color is not None:
            if len((color.get("rgba") or "").split()) != 4:
                self.warn("<color> without 4 numbers in rgba: no colour", color, link)
                return None
            rgba = self.numbers(color, "rgba", 4, link)
            if material.get("name"):
                self.materials.setdefault(material.get("name", ""), rgba)  # type: ignore
            return rgba  # type: ignore[return-value]
        return self.materials.get(material.get("name", ""))

    def visual(self, element: ET.Element, link: ET.Element) -> UrdfVisual | None:
        geometry = self.child(element, "geometry")
        if geometry is None:
            self.warn(f"<{element.tag}> without <geometry>: not drawn", element, link)
            return None
        shapes = [child for child in geometry if child.tag in SHAPES]
        for other in (child for child in geometry if child.tag not in SHAPES):
            self.warn(f"<{other.tag}> inside <geometry> is not a shape: ignored", other, link)
        if not shapes:
            self.warn("<geometry> holds no shape: not drawn", geometry, link)
            return None
        if len(shapes) > 1:  # urdfdom reads the first
            self.warn(f"<geometry> holds {len(shapes)} shapes: the first is drawn",
                      shapes[1], link)
        shape = shapes[0]
        origin, line = self.origin(element, link), self.lines.get(element)
        rgba = self.color(self.child(element, "material"), link)
        if shape.tag == "mesh":
            filename = shape.get("filename")
            if not filename:
                raise self.error("<mesh> without filename", shape, link)
            scale = self.mesh_scale(shape, link)
            return UrdfVisual("mesh", origin, filename=filename, scale=scale,  # type: ignore
                              rgba=rgba, line=line)
        sizes = {"box": ("size", 3), "cylinder": ("radius", 1), "sphere": ("radius", 1)}
        if shape.tag not in sizes:
            return None  # e.g. <capsule> of some tools: not drawn
        key, count = sizes[shape.tag]
        size = self.numbers(shape, key, count, link)
        if shape.tag == "cylinder":
            size += (self.number(shape, "length", link),)
        return UrdfVisual(shape.tag, origin, size=size, rgba=rgba, line=line)

    def mesh_scale(self, shape: ET.Element, link: ET.Element) -> tuple[float, ...]:
        """A mesh's ``scale``: three numbers; one is taken for all three axes, and any
        other count (``1 1 1 1``) for no scaling, with a warning (only the drawing uses it)."""
        if shape.get("scale") is None:
            return (1.0, 1.0, 1.0)
        items = shape.get("scale", "").split()
        if len(items) == 3:
            return self.numbers(shape, "scale", 3, link, bound=(MAX_LENGTH, "(scale)"))
        if len(items) == 1:
            value = self.number(shape, "scale", link, bound=(MAX_LENGTH, "(scale)"))
            return (value, value, value)
        self.warn(f"mesh scale=\"{' '.join(items)[:60]}\" has {len(items)} numbers, not 3: "
                  "drawn unscaled", shape, link)
        return (1.0, 1.0, 1.0)

    def link(self, element: ET.Element) -> UrdfLink:
        visuals, collisions = (
            tuple(v for v in (self.visual(e, element) for e in element.findall(tag))
                  if v is not None) for tag in ("visual", "collision"))
        return UrdfLink(name=self.name(element), inertial=self.inertial(element),
                        visuals=visuals, line=self.lines.get(element), collisions=collisions)

    def joint(self, element: ET.Element) -> UrdfJoint:
        name = self.name(element)
        kind = element.get("type")
        if kind in _UNSUPPORTED_TYPES:
            raise self.error(f"joint type '{kind}' ({_UNSUPPORTED_TYPES[kind]}) is not "
                             "supported: a tree of revolute, continuous, prismatic and fixed "
                             "joints is", element)
        if kind not in JOINT_TYPES:
            raise self.error(f"unknown joint type {kind!r} (expected "
                             f"{', '.join(JOINT_TYPES[:-1])} or {JOINT_TYPES[-1]})"
                             if kind else "attribute 'type' is missing", element)
        links = self.joint_links(element)
        axis, norm = self.joint_axis(element, kind)
        limit = self.joint_limit(element)
        mimic = self.child(element, "mimic")
        if mimic is not None and not mimic.get("joint"):
            raise self.error("<mimic> without joint", mimic, element)
        damping, friction, armature = self.joint_dynamics(element)
        return UrdfJoint(name=name, type=kind, parent=links[0], child=links[1],
                         origin=self.origin(element, element),
                         axis=axis, limit=limit,
                         mimic=mimic.get("joint") if mimic is not None else None,
                         damping=damping, friction=friction, armature=armature,
                         line=self.lines.get(element))

    def joint_links(self, element: ET.Element) -> list[str]:
        """The parent and child links of a ``<joint>``."""
        links = []
        for tag in ("parent", "child"):
            item = self.child(element, tag, required=True)
            assert item is not None
            link = item.get("link")
            if not link:
                raise self.error(f"<{tag}> without link", item, element)
            links.append(link)
        return links

    def joint_axis(self, element: ET.Element, kind: str) -> tuple[np.ndarray, float]:
        """The ``<axis>`` of a joint (x by default) as a unit vector, and the length it was
        given, not zero if the joint moves."""
        axis_element = self.child(element, "axis")
        axis = np.array(self.numbers(axis_element, "xyz", 3, element, (1.0, 0.0, 0.0))
                        if axis_element is not None else (1.0, 0.0, 0.0))
        largest = float(np.abs(axis).max())  # scaled first: 1e308 components do not overflow
        scaled = axis / largest if largest > 0 else axis
        norm = float(np.linalg.norm(scaled)) * largest
        if norm > 0:
            axis = scaled / float(np.linalg.norm(scaled))
        if kind != "fixed" and norm < 1e-9:
            raise self.error(f"the axis {tuple(float(a) for a in axis)} has zero length",
                             axis_element if axis_element is not None else element, element)
        return axis, norm

    def joint_limit(self, element: ET.Element) -> UrdfLimit | None:
        """The ``<limit>`` of a joint, its missing bounds None."""
        limit_element = self.child(element, "limit")
        if limit_element is None:
            return None
        values = {key: (self.number(limit_element, key, element)
                        if limit_element.get(key) is not None else None)
                  for key in ("lower", "upper", "effort", "velocity")}
        return UrdfLimit(**values)

    def joint_dynamics(self, element: ET.Element) -> tuple[float, float, float]:
        """Damping, friction and ``symoro:armature`` of a joint's ``<dynamics>`` (0 if none)."""
        dynamics = self.child(element, "dynamics")
        if dynamics is None:
            return 0.0, 0.0, 0.0
        bound = (MAX_MASS, "(SI units)")
        return (self.number(dynamics, "damping", element, 0.0, bound),
                self.number(dynamics, "friction", element, 0.0, bound),
                self.number(dynamics, f"{{{SYMORO_NAMESPACE}}}armature", element, 0.0, bound))

    def document(self, directory: str | None, text: str) -> UrdfDocument:
        root = self.root
        if root.tag != "robot":
            raise self.error(f"the root element is <{root.tag}>, expected <robot>", root)
        name = self.name(root)
        for material in root.findall("material"):
            self.color(material, root)
        links: dict[str, UrdfLink] = {}
        for element in root.findall("link"):
            link = self.link(element)
            if link.name in links:
                raise self.error(f"a second link named '{link.name}'", element)
            links[link.name] = link
        joints: dict[str, UrdfJoint] = {}
        for element in root.findall("joint"):
            joint = self.joint(element)
            if joint.name in joints:
                raise self.error(f"a second joint named '{joint.name}'", element)
            for which in ("parent", "child"):
                if getattr(joint, which) not in links:
                    raise self.error(f"the {which} link '{getattr(joint, which)}' is not a "
                                     "<link> of the robot", element)
            if joint.parent == joint.child:
                raise self.error(f"link '{joint.child}' is its own parent", element)
            joints[joint.name] = joint
        if not links:
            raise self.error("the robot has no <link>", root)
        return UrdfDocument(name=name, links=links, joints=joints, file=self.file,
                            directory=directory, text=text)


def parse_urdf(source: str | os.PathLike[str] | bytes) -> UrdfDocument:
    """Read a URDF from a path or from its text (a string starting with ``<``).

    Raises
    ------
    UrdfError
        For anything that is not a well-formed, safe URDF description (see the module).
    """
    data, file, directory = _source(source)
    root, lines = _parse_xml(data, file)
    return _Reader(root, lines, file).document(directory, data.decode("utf-8", "replace"))


# -- meshes ---------------------------------------------------------------------------------

def _package_root(name: str, directory: Path) -> Path | None:
    """The directory named ``name`` among ``directory`` and its ancestors (a ROS package or
    the share folder of a robot-data package)."""
    for folder in (directory, *directory.parents):
        if folder.name == name:
            return folder
    return None


def resolve_mesh(filename: str, document: UrdfDocument,
                 package_dirs: Mapping[str, str | os.PathLike[str]] | None = None) -> Path:
    """The local file of a ``<mesh filename>``, checked before anything reads it.

    ``package://NAME/rest`` is looked for under ``package_dirs[NAME]``, else under the folder
    named NAME among the URDF file's ancestors; ``file://`` and plain paths (relative to the
    URDF's folder) must lie within the URDF's folder or its parent, or a package folder.
    Nothing is fetched: any other URL scheme is refused, and so are files outside those
    folders (a URDF must not be able to show what it likes of the disk), types other than
    :data:`MESH_TYPES` and files over :data:`MAX_MESH_BYTES`.

    Raises
    ------
    UrdfError
        Naming the file name and what is wrong.
    """
    def refuse(reason: str) -> UrdfError:
        return UrdfError(f"mesh '{filename[:200]}': {reason}", file=document.file)

    base = Path(document.directory) if document.directory else None
    packages = {name: Path(path) for name, path in (package_dirs or {}).items()}
    path, roots = _mesh_path(filename, base, packages, refuse)
    path = path.resolve()
    if not any(path.is_relative_to(root) for root in roots):
        raise refuse("outside the robot's folders (pass its folder in package_dirs)")
    if path.suffix.lower() not in MESH_TYPES:
        raise refuse(f"not a mesh symoro draws ({', '.join(MESH_TYPES)})")
    if not path.is_file():
        raise refuse(f"no such file {path}")
    if path.stat().st_size > MAX_MESH_BYTES:
        raise refuse(f"larger than {MAX_MESH_BYTES} bytes")
    return path


def _mesh_path(filename: str, base: Path | None, packages: Mapping[str, Path],
               refuse: Callable[[str], UrdfError]) -> tuple[Path, list[Path]]:
    """The path a mesh's file name points to (not resolved) and the folders it may lie in."""
    roots = [p.resolve() for p in packages.values()]
    if filename.startswith("package://"):
        name, _, rest = filename[len("package://"):].partition("/")
        root = packages.get(name) or (_package_root(name, base) if base else None)
        if root is None:
            raise refuse(f"package '{name}' not found (pass package_dirs={{'{name}': ...}})")
        path, roots = root / rest, roots + [root.resolve()]
    elif "://" in filename and not filename.startswith("file://"):
        raise refuse("only package:// and file:// meshes are read (nothing is fetched)")
    else:
        local = Path(filename[len("file://"):] if filename.startswith("file://") else filename)
        if not local.is_absolute():
            if base is None:
                raise refuse("a relative path needs the URDF read from a file")
            local = base / local
        path = local
        if base is not None:
            roots += [base.resolve(), base.resolve().parent]
    return path, roots


# -- writing ----------------------------------------------------------------------------------

def _format(value: float) -> str:
    text = repr(float(value))
    return "0" if text in ("0.0", "-0.0") else text


def _origin_element(parent: ET.Element, T: np.ndarray) -> None:
    if np.array_equal(T, np.eye(4)):
        return
    rpy = rpy_angles(T[:3, :3])
    ET.SubElement(parent, "origin", xyz=" ".join(_format(v) for v in T[:3, 3]),
                  rpy=" ".join(_format(v) for v in rpy))


def _inertial_element(parent: ET.Element, inertial: UrdfInertial) -> None:
    element = ET.SubElement(parent, "inertial")
    _origin_element(element, inertial.origin)
    ET.SubElement(element, "mass", value=_format(inertial.mass))
    J = inertial.inertia
    ET.SubElement(element, "inertia", ixx=_format(J[0, 0]), ixy=_format(J[0, 1]),
                  ixz=_format(J[0, 2]), iyy=_format(J[1, 1]), iyz=_format(J[1, 2]),
                  izz=_format(J[2, 2]))


def _joint_element(parent: ET.Element, joint: UrdfJoint) -> None:
    element = ET.SubElement(parent, "joint", name=joint.name, type=joint.type)
    _origin_element(element, joint.origin)
    ET.SubElement(element, "parent", link=joint.parent)
    ET.SubElement(element, "child", link=joint.child)
    if joint.moving:
        ET.SubElement(element, "axis", xyz=" ".join(_format(v) for v in joint.axis))
    if joint.limit is not None:
        ET.SubElement(element, "limit", {key: _format(getattr(joint.limit, key))
                                         for key in ("lower", "upper", "effort", "velocity")
                                         if getattr(joint.limit, key) is not None})
    if joint.damping or joint.friction or joint.armature:
        attributes = {"damping": _format(joint.damping), "friction": _format(joint.friction)}
        if joint.armature:
            attributes[f"{{{SYMORO_NAMESPACE}}}armature"] = _format(joint.armature)
        ET.SubElement(element, "dynamics", attributes)


def format_urdf(document: UrdfDocument, comment: str | None = None) -> str:
    """The XML text of a document (links first, then joints, in the document's order).

    >>> doc = parse_urdf('<robot name="one"><link name="a"/></robot>')
    >>> print(format_urdf(doc))
    <?xml version="1.0" encoding="utf-8"?>
    <robot name="one">
      <link name="a" />
    </robot>
    <BLANKLINE>
    """
    ET.register_namespace("symoro", SYMORO_NAMESPACE)
    root = ET.Element("robot", name=document.name)
    for link in document.links.values():
        element = ET.SubElement(root, "link", name=link.name)
        if link.inertial is not None:
            _inertial_element(element, link.inertial)
    for joint in document.joints.values():
        _joint_element(root, joint)
    ET.indent(root)
    body = ET.tostring(root, encoding="unicode")
    head = '<?xml version="1.0" encoding="utf-8"?>\n'
    if comment:
        head += f"<!-- {comment.replace('--', '- -')} -->\n"
    return head + body + "\n"

