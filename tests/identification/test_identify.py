"""Identification from data (guide §3.6.3, §5.8): weighted least squares on RX-90 data.

The torques come from the inverse dynamic model of the RX-90 with its numeric parameter set
(standard parameters, Pinocchio's rnea plus friction and armature: independent of the
identification model), along an exciting Fourier trajectory.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from dyn_reference import PinRobot

import symoro as sm
from symoro.parameters.standard import without_wrench

VALUES = sm.robots.values("rx90")
ROBOT = sm.robots.load("rx90")
NUMERIC = without_wrench(ROBOT.subs(VALUES))
BASE = sm.base_parameters(ROBOT)
TRUE = BASE.values(VALUES)


@pytest.fixture(scope="module")
def model():
    return sm.dim(ROBOT)


def _data(trajectory, t):
    samples = trajectory.samples(t)
    pin = PinRobot(NUMERIC)
    torques = np.array([pin.rnea({k: v[i] for k, v in samples.items()})
                        for i in range(len(t))])
    return samples, torques


@pytest.fixture(scope="module")
def exciting():
    trajectory = sm.excitation.fourier(ROBOT, harmonics=5, frequency=0.1, amplitude=1.2,
                                       seed=3)
    t = np.linspace(0.0, trajectory.period, 1000, endpoint=False)
    return trajectory, t, *_data(trajectory, t)


def _relative_errors(result):
    """|χ̂ − χ| / |χ|, with 1e-3 max|χ| for |χ| when smaller (parameters that are zero in
    the RX-90's set, MX3 and the like)."""
    true = np.array([TRUE[n] for n in result.parameters])
    scale = np.maximum(np.abs(true), 1e-3 * np.max(np.abs(true)))
    return np.abs(result.estimates - true) / scale, true


def test_noise_free_data_give_the_base_parameters(model, exciting):
    _, _, samples, torques = exciting
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sm.IdentificationWarning)  # the zero parameters
        result = sm.identify(model, samples, torques, values=VALUES)
    errors, _ = _relative_errors(result)
    assert result.parameters == BASE.names
    assert np.max(errors) < 1e-8
    assert result.rank == len(BASE) and result.relative_residual < 1e-7


def test_two_percent_noise(model, exciting):
    _, _, samples, torques = exciting
    rng = np.random.default_rng(20261216)
    noisy = torques + 0.02 * np.std(torques, axis=0) * rng.normal(size=torques.shape)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sm.IdentificationWarning)  # small ones: large %σ
        result = sm.identify(model, samples, noisy, values=VALUES)
    errors, true = _relative_errors(result)
    assert np.all(np.abs(result.estimates - true) <= 3 * result.sigma)
    best = [result.parameters.index(n) for n in result.best(10)]
    assert np.max(np.abs(result.estimates - true)[best] / np.abs(true[best])) < 0.02
    assert result.rank == len(BASE) and np.isfinite(result.condition_scaled)
    assert result.sigma_rows.shape == (6,) and np.all(result.sigma_rows > 0)


def test_a_still_joint_is_reported(model):
    """Joint 6 never moves: its parameters are not separated; the warning says so."""
    a = np.random.default_rng(1).normal(size=(6, 4))
    b = np.random.default_rng(2).normal(size=(6, 4))
    a[5] = b[5] = 0.0
    trajectory = sm.excitation.fourier(ROBOT, harmonics=4, frequency=0.1, a=a, b=b)
    t = np.linspace(0.0, trajectory.period, 400, endpoint=False)
    samples, torques = _data(trajectory, t)
    with pytest.warns(sm.IdentificationWarning, match="rank") as caught:
        result = sm.identify(model, samples, torques, values=VALUES)
    assert result.rank < len(BASE)
    message = str(caught[0].message)
    assert "IA6" in message and "FV6" in message and "badly excited" in message
    assert np.all(np.isinf(result.sigma))


def test_decimation_and_chunks(model, exciting):
    """Parallel decimation of W and Γ, and evaluation by small chunks, change nothing for
    exact data."""
    trajectory, _, _, _ = exciting
    t = np.linspace(0.0, trajectory.period, 3000, endpoint=False)
    samples, torques = _data(trajectory, t)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sm.IdentificationWarning)
        result = sm.identify(model, samples, torques, values=VALUES, decimation=5, chunk=700)
    errors, _ = _relative_errors(result)
    assert np.max(errors) < 1e-6
    assert result.rows < 3000 * 6 / 4


def test_energy_model_identifies_the_same_parameters(exciting):
    trajectory, _, _, _ = exciting
    t = np.linspace(0.0, trajectory.period, 4001)
    samples, torques = _data(trajectory, t)
    samples["t"] = t
    energy = sm.energy_model(ROBOT)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sm.IdentificationWarning)
        result = sm.identify(energy, samples, torques, values=VALUES, interval=10)
    true = {**TRUE, **{k: VALUES[k] for k in VALUES if k[:2] in ("FS", "FV")}}
    got = result.as_dict()
    assert set(got) == set(BASE.names)  # the inertial base parameters and FS, FV
    best = result.best(10)
    assert all(abs(got[n] - true[n]) < 1e-3 * abs(true[n]) for n in best)


def test_filtered_model_identifies_without_accelerations(exciting):
    trajectory, _, _, _ = exciting
    t = np.linspace(0.0, trajectory.period, 4000, endpoint=False)
    samples, torques = _data(trajectory, t)
    samples = {k: v for k, v in samples.items() if not k.startswith("QDP")}
    samples["t"] = t
    filtered = sm.filtered_model(ROBOT)
    assert not any(s.name.startswith("QDP") for s in filtered.inputs)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sm.IdentificationWarning)
        result = sm.identify(filtered, samples, torques, values=VALUES, bandwidth=20.0)
    got = result.as_dict()
    best = result.best(10)
    assert all(abs(got[n] - TRUE[n]) < 1e-3 * abs(TRUE[n]) for n in best)


def test_c_and_numpy_backends_give_the_same_estimates(model, exciting, c_compiler):
    _, _, samples, torques = exciting
    noise = np.random.default_rng(5).normal(size=torques.shape)
    torques = torques + 0.02 * np.std(torques, axis=0) * noise
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sm.IdentificationWarning)
        c, numpy = (sm.identify(model, samples, torques, values=VALUES, backend=backend)
                    for backend in ("c", "numpy"))
    assert c.parameters == numpy.parameters and c.rank == numpy.rank
    np.testing.assert_allclose(c.estimates, numpy.estimates, rtol=1e-10, atol=0)
    np.testing.assert_allclose(c.sigma, numpy.sigma, rtol=1e-10, atol=0)
    assert c.residual == pytest.approx(numpy.residual, rel=1e-10)


def test_bad_input_is_named(model, exciting):
    _, _, samples, torques = exciting
    with pytest.raises(ValueError, match="torques of shape"):
        sm.identify(model, samples, torques[:, :5], values=VALUES)
    with pytest.raises(KeyError, match="D3"):
        sm.identify(model, samples, torques)
    with pytest.raises(KeyError, match="samples\\['t'\\]"):
        sm.identify(sm.energy_model(ROBOT), samples, torques, values=VALUES)
