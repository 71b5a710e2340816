"""The generated C and Python of IDM, A, H and the DDM compile, run and give the numbers.

C is compiled once (``gcc -std=c99 -Wall -Wextra -Werror -O2``) into a shared library called
through ctypes; the Python module is written to a file and imported.  Both are compared with
:meth:`Model.evaluate` and, for the RX-90 with its numeric set, with Pinocchio.
"""

from __future__ import annotations

import ctypes
import importlib.util
import shutil
import subprocess

import numpy as np
import pytest
from dyn_reference import PinRobot, relative_error, robots

import symoro as sm
from symoro.dynamics.closed_loop import (
    closed_loop_ccg,
    closed_loop_ddm,
    closed_loop_idm,
    closed_loop_inertia_matrix,
)

pytestmark = pytest.mark.skipif(shutil.which("gcc") is None, reason="gcc is not installed")

FLAGS = ["-std=c99", "-Wall", "-Wextra", "-Werror", "-O2"]


def _models():
    rx90 = sm.robots.load("rx90")
    tree = robots()[7]        # a random tree of 6 links, prismatic joints and offsets
    models = {f"{kind}_{label}": builder(robot)
              for label, robot in (("rx90", rx90), ("tree", tree))
              for kind, builder in (("idm", sm.idm), ("inm", sm.inertia_matrix),
                                    ("ccg", sm.ccg), ("ddm", sm.ddm))}
    sr400 = sm.robots.load("sr400")
    models.update({f"{kind}_sr400": builder(sr400) for kind, builder in (
        ("idm", closed_loop_idm), ("inm", closed_loop_inertia_matrix),
        ("ccg", closed_loop_ccg), ("ddm", closed_loop_ddm))})
    return models


@pytest.fixture(scope="module")
def generated(tmp_path_factory):
    folder = tmp_path_factory.mktemp("dynamics_c")
    models = _models()
    source = "\n".join(model.to_c(name=key) for key, model in models.items())
    (folder / "models.c").write_text(source)
    library = folder / "libdynamics.so"
    done = subprocess.run(["gcc", *FLAGS, "-shared", "-fPIC", str(folder / "models.c"), "-o",
                           str(library), "-lm"], capture_output=True, text=True)
    assert done.returncode == 0 and not done.stderr, done.stderr
    lib = ctypes.CDLL(str(library))
    c_functions, py_functions = {}, {}
    for key, model in models.items():
        function = getattr(lib, key)
        function.restype = None
        function.argtypes = [ctypes.POINTER(ctypes.c_double), ctypes.POINTER(ctypes.c_double)]
        c_functions[key] = function
        path = folder / f"gen_{key}.py"
        path.write_text(model.to_python(name=key))
        spec = importlib.util.spec_from_file_location(f"gen_{key}", path)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        py_functions[key] = getattr(module, key)
    return models, c_functions, py_functions


def _call_c(function, model, values: dict) -> np.ndarray:
    inputs = (ctypes.c_double * max(len(model.inputs), 1))(
        *[values[s.name] for s in model.inputs])
    outputs = (ctypes.c_double * len(model.outputs))()
    function(inputs, outputs)
    return np.array(list(outputs))


def _values(model, rng, fixed: dict | None = None) -> dict:
    values = {s.name: float(rng.uniform(-1.5, 1.5)) for s in model.inputs}
    values.update({k: v for k, v in (fixed or {}).items() if k in values})
    return values


@pytest.mark.parametrize("kind", ["idm", "inm", "ccg", "ddm"])
@pytest.mark.parametrize("label", ["rx90", "tree", "sr400"])
def test_c_and_python_agree_with_evaluate(generated, kind, label):
    models, c_functions, py_functions = generated
    key = f"{kind}_{label}"
    model = models[key]
    rng = np.random.default_rng(len(key))
    parameters = sm.robots.values(label) if label in ("rx90", "sr400") else {}
    for _ in range(4):
        values = _values(model, rng, parameters)
        expected = model.evaluate(values)
        expected = np.array([expected[s.name] for s in model.outputs])
        got_c = _call_c(c_functions[key], model, values)
        out = py_functions[key](**{s.name: values[s.name] for s in model.inputs})
        got_py = np.array([out[s.name] for s in model.outputs])
        assert relative_error(got_c, expected) < 1e-12
        assert relative_error(got_py, expected) < 1e-12


def test_c_idm_of_the_rx90_equals_pinocchio(generated):
    models, c_functions, _ = generated
    model = models["idm_rx90"]
    numeric = sm.robots.load("rx90").subs(sm.robots.values("rx90"))
    reference = PinRobot(numeric)
    rng = np.random.default_rng(7)
    for _ in range(5):
        values = _values(model, rng, sm.robots.values("rx90"))
        values.setdefault("th1", 0.7)   # joint 1's angle does not enter the model
        got = _call_c(c_functions["idm_rx90"], model, values)
        assert relative_error(got, reference.rnea(values)) < 1e-9


@pytest.mark.parametrize("printer", ["to_text", "to_latex", "to_matlab"])
def test_every_printer_prints_the_dynamic_models(generated, printer):
    models, _, _ = generated
    for key, model in models.items():
        text = getattr(model, printer)()
        assert all(s.name in text or printer == "to_latex" for s in model.outputs), key
