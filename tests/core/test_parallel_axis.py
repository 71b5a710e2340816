"""The numeric parallel-axis transfer, written once (issue 18, item 4)."""

import inspect

import numpy as np

from symoro.core import parallel_axis
from symoro.core.parallel_axis import inertia_about_com, inertia_about_origin, parallel_axis_term


def test_the_transfer_is_the_guides_equation_3_12():
    rng = np.random.default_rng(3)
    A = rng.normal(size=(3, 3))
    inertia_c = A @ A.T
    com = rng.normal(size=3)
    R, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    hat = np.array([[0, -com[2], com[1]], [com[2], 0, -com[0]], [-com[1], com[0], 0]])
    expected = R @ inertia_c @ R.T - 2.5 * hat @ hat
    assert np.allclose(inertia_about_origin(2.5, com, inertia_c, R), expected)
    assert np.allclose(parallel_axis_term(2.5, com), -2.5 * hat @ hat)
    assert np.allclose(inertia_about_com(2.5, com, expected), R @ inertia_c @ R.T)


def test_the_urdf_mapping_and_the_pinocchio_twin_call_it():
    """The URDF reader (its inertials), the URDF writer and the Pinocchio twin transfer an
    inertia through core.parallel_axis; no module of the URDF mapping writes it again."""
    from pathlib import Path

    from symoro.interop import pinocchio
    from symoro.io import urdf_inertials, urdf_write

    for module in (urdf_inertials, urdf_write, pinocchio):
        assert "parallel_axis" in inspect.getsource(module), module.__name__
    io = Path(urdf_write.__file__).parent
    for path in [*io.glob("urdf*.py"), Path(pinocchio.__file__)]:
        assert "np.outer" not in path.read_text(encoding="utf-8"), path.name
    assert "np.outer" in inspect.getsource(parallel_axis)
