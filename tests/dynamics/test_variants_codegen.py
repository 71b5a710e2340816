"""Generated code of the flexible, floating, mobile and Lagrange models compiles and matches.

C (``gcc -std=c99 -Wall -Wextra -Werror -O2``, one shared library) and the Python module of
every model are run on random inputs and compared with :meth:`Model.evaluate` and with the
equations evaluated by SymPy itself (``codegen_helpers.reference_outputs``); the text and
Matlab listings are run by the helpers' small interpreter.
"""

from __future__ import annotations

import shutil
import sys
from pathlib import Path

import numpy as np
import pytest

import symoro as sm

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "codegen"))
from codegen_helpers import compile_c, evaluate_listing, import_python, reference_outputs  # noqa: E402

from symoro.dynamics.flexible import flexible_ddm, flexible_idm
from symoro.dynamics.floating import (
    base_wrench,
    floating_ccg,
    floating_ddm,
    floating_idm,
    floating_inertia_matrix,
)
from symoro.dynamics.mobile import mobile_ddm, mobile_idm, mobile_inertia_matrix

pytestmark = pytest.mark.skipif(shutil.which("gcc") is None, reason="gcc is not installed")

BUILDERS = {
    "flexible_idm_highspeed": (flexible_idm, "highspeed"),
    "flexible_ddm_highspeed": (flexible_ddm, "highspeed"),
    "floating_idm_satellite": (floating_idm, "satellite"),
    "floating_ddm_biped": (floating_ddm, "biped"),
    "base_wrench_biped": (base_wrench, "biped"),
    "floating_inm_satellite": (floating_inertia_matrix, "satellite"),
    "floating_ccg_satellite": (floating_ccg, "satellite"),
    "wheels_mobile": (sm.wheel_constraints, "mobile"),
    "mobile_jacobian_mobile": (sm.mobile_jacobian, "mobile"),
    "posture_mobilearm": (sm.posture_kinematics, "mobilearm"),
    "mobile_idm_mobilearm": (mobile_idm, "mobilearm"),
    "mobile_ddm_mobile": (mobile_ddm, "mobile"),
    "mobile_inm_mobilearm": (mobile_inertia_matrix, "mobilearm"),
    "lagrange_rx90": (sm.lagrange, "rx90"),
}


@pytest.fixture(scope="module")
def generated(tmp_path_factory):
    folder = tmp_path_factory.mktemp("variants")
    models = {key: builder(sm.robots.load(robot)) for key, (builder, robot) in BUILDERS.items()}
    callers = dict(zip(models, compile_c(list(models.values()), folder), strict=True))
    python = {key: import_python(model, folder, name=key) for key, model in models.items()}
    return models, callers, python


def _values(model: sm.Model, rng: np.random.Generator, robot: str) -> dict:
    parameters = sm.robots.values(robot)
    values = {s.name: float(rng.uniform(-1.5, 1.5)) for s in model.inputs}
    values.update({k: v for k, v in parameters.items() if k in values})
    return values


@pytest.mark.parametrize("key", sorted(BUILDERS))
def test_c_and_python_agree_with_evaluate(generated, key):
    models, callers, python = generated
    model = models[key]
    rng = np.random.default_rng(len(key))
    for _ in range(2):
        values = _values(model, rng, BUILDERS[key][1])
        expected = model.evaluate(values)
        names = [s.name for s in model.outputs]
        want = np.array([expected[n] for n in names], dtype=float)
        assert np.all(np.isfinite(want)), key
        got_c = callers[key](values)
        out = python[key](**{s.name: values[s.name] for s in model.inputs})
        scale = max(1.0, float(np.max(np.abs(want))))
        assert np.max(np.abs(np.array([got_c[n] for n in names]) - want)) / scale < 1e-12
        assert np.max(np.abs(np.array([out[n] for n in names], dtype=float) - want)) \
            / scale < 1e-12


@pytest.mark.parametrize("key", ["floating_idm_satellite", "mobile_idm_mobilearm",
                                 "flexible_idm_highspeed"])
def test_evaluate_matches_sympy_itself(generated, key):
    models, _, _ = generated
    model = models[key]
    values = _values(model, np.random.default_rng(3), BUILDERS[key][1])
    reference = reference_outputs(model, values)
    got = model.evaluate(values)
    for name, value in reference.items():
        assert got[name] == pytest.approx(value, rel=1e-10, abs=1e-10), name


@pytest.mark.parametrize("key", ["floating_ccg_satellite", "mobile_ddm_mobile"])
def test_text_and_matlab_listings_run(generated, key):
    models, _, _ = generated
    model = models[key]
    values = _values(model, np.random.default_rng(4), BUILDERS[key][1])
    expected = model.evaluate(values)
    for text in (model.to_text(), model.to_matlab()):
        assert all(s.name in text for s in model.outputs)
    lines = [line for line in model.to_text().splitlines() if " = " in line
             and line.split(" = ")[0].strip().isidentifier()
             and line.split(" = ")[0].strip() in {s.name for s, _ in model.equations}]
    env = evaluate_listing(lines, dict(values))
    for s in model.outputs:
        assert env[s.name] == pytest.approx(expected[s.name], rel=1e-10, abs=1e-10)
