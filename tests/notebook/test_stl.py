"""The STL reader of the scene's picture: binary and ASCII files, and the files it refuses."""

import struct

import numpy as np
import pytest

from symoro.notebook.stl import StlError, stl_triangles

TRIANGLES = np.array([[[0, 0, 0], [1, 0, 0], [0, 1, 0]],
                      [[0.5, -2, 3], [1e-3, 4, 5], [6, 7, -8.25]]])


def _binary(triangles, count=None):
    body = b"".join(struct.pack("<12fH", 0, 0, 0, *t.reshape(-1), 0) for t in triangles)
    return b"solid but binary".ljust(80, b"\0") + struct.pack(
        "<I", len(triangles) if count is None else count) + body


def _ascii(triangles):
    lines = ["solid s"]
    for t in triangles:
        lines += ["facet normal 0 0 1", "outer loop"]
        lines += [f"  vertex {x!r} {y!r} {z!r}" for x, y, z in t.tolist()]
        lines += ["endloop", "endfacet"]
    return ("\n".join(lines + ["endsolid s"]) + "\n").encode()


def test_binary_and_ascii_give_the_same_triangles(tmp_path):
    (tmp_path / "b.stl").write_bytes(_binary(TRIANGLES))  # its header starts with "solid"
    (tmp_path / "a.stl").write_bytes(_ascii(TRIANGLES))
    binary, text = stl_triangles(tmp_path / "b.stl"), stl_triangles(tmp_path / "a.stl")
    assert binary.shape == text.shape == (2, 3, 3)
    assert np.allclose(binary, TRIANGLES, atol=1e-6)  # float32 in the binary file
    assert np.array_equal(text, TRIANGLES)


@pytest.mark.parametrize("data, message", [
    (_binary(TRIANGLES, count=3), "neither a binary STL"),
    (b"\x00" * 10, "neither a binary STL"),
    (b"solid s\n vertex 1 2 3\n vertex 4 5 6\nendsolid", "2 vertices, not a multiple of 3"),
])
def test_malformed_files_are_refused_naming_the_file(tmp_path, data, message):
    (tmp_path / "bad.stl").write_bytes(data)
    with pytest.raises(StlError, match=f"bad.stl: {message}"):
        stl_triangles(tmp_path / "bad.stl")


def test_too_many_triangles_and_non_finite_vertices_are_refused(tmp_path):
    (tmp_path / "big.stl").write_bytes(_binary(TRIANGLES))
    with pytest.raises(StlError, match="big.stl: 2 triangles, more than 1 to draw"):
        stl_triangles(tmp_path / "big.stl", max_triangles=1)
    bad = TRIANGLES.copy()
    bad[1, 2, 0] = np.nan
    (tmp_path / "nan.stl").write_bytes(_binary(bad))
    with pytest.raises(StlError, match="not a finite number"):
        stl_triangles(tmp_path / "nan.stl")


def test_zero_normals_are_computed_for_meshcat_and_others_kept(tmp_path):
    from symoro.notebook.stl import stl_with_normals

    data = _binary(TRIANGLES)  # every normal written as 0 0 0
    (tmp_path / "z.stl").write_bytes(data)
    fixed = stl_with_normals(tmp_path / "z.stl")
    assert len(fixed) == len(data) and fixed[:84] == data[:84]
    normals = [struct.unpack_from("<3f", fixed, 84 + 50 * k) for k in range(2)]
    assert np.allclose(normals[0], (0, 0, 1))  # counter-clockwise in the x-y plane
    v = TRIANGLES[1]
    n = np.cross(v[1] - v[0], v[2] - v[0])
    assert np.allclose(normals[1], n / np.linalg.norm(n), atol=1e-6)
    assert stl_triangles(tmp_path / "z.stl").tolist() == stl_triangles_of(fixed, tmp_path)
    (tmp_path / "f.stl").write_bytes(fixed)
    assert stl_with_normals(tmp_path / "f.stl") == fixed  # normals there: unchanged
    (tmp_path / "a.stl").write_bytes(_ascii(TRIANGLES))
    assert stl_with_normals(tmp_path / "a.stl") == _ascii(TRIANGLES)


def stl_triangles_of(data, folder):
    (folder / "tmp.stl").write_bytes(data)
    return stl_triangles(folder / "tmp.stl").tolist()
