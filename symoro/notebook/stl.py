"""The triangles of an STL mesh, for the scene's matplotlib picture.

meshcat draws a mesh from the file's bytes in the browser; the PNG picture of a scene
(:meth:`symoro.notebook.scene.RobotScene.snapshot_png`) is drawn without a browser, so it
needs the triangles themselves.  STL is the format of most URDFs' ``<collision>`` meshes
and simple to read safely: binary (a header, a count, 50 bytes per triangle) or ASCII
(``facet`` … ``vertex x y z`` …).  Other formats (DAE, OBJ) are drawn by meshcat only.

meshcat shades an STL with the normals the file holds; some exporters write zeros there,
which three.js draws black.  :func:`stl_with_normals` gives meshcat the file with those
normals computed from the vertices.

Examples
--------
>>> import struct, tempfile
>>> from pathlib import Path
>>> triangle = struct.pack("<12fH", 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0)
>>> path = Path(tempfile.mkdtemp()) / "one.stl"
>>> _ = path.write_bytes(b"\\0" * 80 + struct.pack("<I", 1) + triangle)
>>> stl_triangles(path).tolist()
[[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]]
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

__all__ = ["stl_triangles", "stl_with_normals", "StlError", "MAX_TRIANGLES"]

#: More triangles than this in one file are not drawn in a picture (an error): matplotlib
#: would take minutes, and the file is then no light collision mesh.
MAX_TRIANGLES = 200_000

_BINARY = np.dtype([("normal", "<f4", 3), ("vertices", "<f4", (3, 3)), ("attribute", "<u2")])
_NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
_VERTEX = re.compile(rf"vertex\s+({_NUMBER})\s+({_NUMBER})\s+({_NUMBER})")


class StlError(ValueError):
    """An STL file that cannot be read: it names the file and what is wrong."""


def stl_triangles(path: str | Path, max_triangles: int = MAX_TRIANGLES) -> np.ndarray:
    """The triangles of the STL file ``path``, an array ``(count, 3 vertices, xyz)``.

    Raises :class:`StlError` (naming the file) for a truncated or malformed file, or one of
    more than ``max_triangles`` triangles.
    """
    path = Path(path)
    data = path.read_bytes()
    count = _binary_count(data)
    if count is not None:
        _check_count(path, count, max_triangles)
        records = np.frombuffer(data, dtype=_BINARY, count=count, offset=84)
        return _finite(path, records["vertices"].astype(float))
    # a binary header may begin with "solid" too: a NUL byte tells it is no text
    if not data.lstrip().startswith(b"solid") or b"\0" in data:
        raise StlError(f"{path.name}: neither a binary STL (its size does not match its "
                       f"triangle count) nor an ASCII one (text that starts with 'solid')")
    text = data.decode("ascii", errors="replace")
    values = _VERTEX.findall(text)
    if len(values) % 3:
        raise StlError(f"{path.name}: {len(values)} vertices, not a multiple of 3")
    _check_count(path, len(values) // 3, max_triangles)
    return _finite(path, np.array(values, dtype=float).reshape(-1, 3, 3))


def stl_with_normals(path: str | Path) -> bytes:
    """The bytes of the STL file ``path``, a binary one's zero normals computed.

    A facet's normal is the unit vector of ``(v1 − v0) × (v2 − v0)`` (the right-hand rule
    of its vertices, as STL orders them).  Other files come back as they are.
    """
    data = Path(path).read_bytes()
    count = _binary_count(data)
    if count is None:
        return data
    records = np.frombuffer(data, dtype=_BINARY, count=count, offset=84).copy()
    zero = ~np.any(records["normal"], axis=1)
    if not zero.any():
        return data
    v = records["vertices"][zero].astype(float)
    normals = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])
    length = np.linalg.norm(normals, axis=1, keepdims=True)
    records["normal"][zero] = np.divide(normals, length, out=np.zeros_like(normals),
                                        where=length > 0)
    return data[:84] + records.tobytes()


def _binary_count(data: bytes) -> int | None:
    """The triangle count of a binary STL (its size is exact), or None for another file."""
    if len(data) < 84:
        return None
    count = int.from_bytes(data[80:84], "little")
    return count if len(data) == 84 + _BINARY.itemsize * count else None


def _check_count(path: Path, count: int, limit: int) -> None:
    if count > limit:
        raise StlError(f"{path.name}: {count} triangles, more than {limit} to draw")


def _finite(path: Path, triangles: np.ndarray) -> np.ndarray:
    if not np.isfinite(triangles).all():
        raise StlError(f"{path.name}: a vertex is not a finite number")
    return triangles
