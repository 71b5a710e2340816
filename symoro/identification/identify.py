"""Identification of the base parameters from data: weighted least squares (guide §3.6.3, §5.8).

The identification model, sampled along a trajectory, gives an over-determined linear
system ``Y = W χ + ρ`` (guide eq. 3.107).  Gautier and Khalil's weighted least squares:

1. for each joint j, the rows of joint j alone give an ordinary least-squares estimate and
   the standard deviation of its error ``σρj² = ‖Yj − Wj χj‖² / (rj − cj)``;
2. each row of joint j is divided by σρj and the whole system is solved by least squares:
   ``χ̂ = (Wᵀ W)⁻¹ Wᵀ Y`` on the weighted system;
3. ``σρ² = ‖Y − W χ̂‖² / (r − c)``, ``Cχ̂ = σρ² (Wᵀ W)⁻¹``, the standard deviations
   ``σχ̂i = √Cii`` and the relative ones ``%σχ̂i = 100 σχ̂i / |χ̂i|``.

Nothing of size r × c is kept: W is evaluated chunk by chunk (the compiled NumPy model, or
with ``backend="c"`` the C batch library) and reduced at once to its normal equations,
one set per joint — the weighted system's are their sum divided by σρj².  They are solved
with the columns scaled to unit norm (an eigendecomposition of the scaled c × c matrix),
which also gives the rank, the condition number of W (raw, and with unit columns) and the
residual.  A badly excited trajectory is reported with a warning: a rank-deficient W
(parameters the data cannot separate, named), a huge condition number, parameters with a
large %σ.

The residual of the normal equations (``‖y‖² − 2 χ̂ᵀWᵀy + χ̂ᵀWᵀWχ̂``) is exact only to
about 10⁻⁸ of ‖y‖: when it is that small (simulated data), a second pass over the data
computes it directly.

The observations depend on the model (:class:`~symoro.identification.regressor.
RegressorModel`):

- ``dim``: ``Γ = W(q, q̇, q̈) χ`` at every sample (rows: the joints); optional parallel
  decimation of W and Γ (:func:`symoro.identification.signals.decimate`);
- ``energy``: ``H(tk+1) − H(tk) = ∫ Γᵀ q̇ dt`` between consecutive instants of a coarser grid
  (one row per interval, trapezoidal rule); the friction columns ``∫|q̇j| dt`` and
  ``∫ q̇j² dt`` are added when asked;
- ``filtered``: ``F(Γ) = F'(D1) χ + F(D2) χ`` with the guide's filter ``F(s) = a²/(s+a)²``,
  ``F'(s) = s F(s)`` (eq. A5-7), applied by convolution with their impulse responses.

Examples
--------
>>> import numpy as np
>>> import symoro as sm
>>> robot = sm.Robot.serial(1, G=[0, -9.81, 0]).subs({"ZZ1": 0.5, "MX1": 0.2, "MY1": 0.0,
...     "IA1": 0.1, "FS1": 0.0, "FV1": 0.3})
>>> t = np.linspace(0.0, 4.0, 401)
>>> samples = {"th1": np.sin(t), "QP1": np.cos(t), "QDP1": -np.sin(t)}
>>> W = sm.dim(robot)
>>> torques = identification_torques(W, samples)
>>> result = identify(W, samples, torques)
>>> [round(float(v), 6) for v in result.estimates]
[0.6, 0.2, 0.3]
>>> result.parameters
('ZZR1', 'MX1', 'FV1')
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from typing import Any, Iterator, Literal, Mapping, Sequence

import numpy as np

from symoro.identification.regressor import RegressorModel, regressor_values
from symoro.identification.signals import fir_lowpass
from symoro.robot import indexed_name
from symoro.runtime.result import ResultFunction
from symoro.runtime.values import MissingValueError

__all__ = ["identify", "Identification", "IdentificationWarning", "identification_torques"]

Array = np.ndarray


class IdentificationWarning(UserWarning):
    """The data do not identify the parameters well (rank, conditioning, large %σ).

    Examples
    --------
    >>> import warnings
    >>> import numpy as np
    >>> import symoro as sm
    >>> W = sm.dim(sm.robots.load("planar2r").subs(sm.robots.values("planar2r")))
    >>> t = np.linspace(0.0, 4.0, 401)
    >>> still = {"th1": np.sin(t), "QP1": np.cos(t), "QDP1": -np.sin(t),
    ...          "th2": 0 * t, "QP2": 0 * t, "QDP2": 0 * t}          # joint 2 never moves
    >>> with warnings.catch_warnings():
    ...     warnings.simplefilter("error", sm.IdentificationWarning)
    ...     sm.identify(W, still, identification_torques(W, still))
    Traceback (most recent call last):
    ...
    symoro.identification.identify.IdentificationWarning: W has rank 6 < 9 parameters: the data
    do not separate IA2, FS2, FV2 (badly excited trajectory: ...)
    """


@dataclass(frozen=True)
class Identification:
    """What :func:`identify` found.

    Attributes
    ----------
    parameters : tuple of str
        The columns of W, in order.
    estimates, sigma, relative_sigma : ndarray
        χ̂, σχ̂ and %σχ̂ (``inf`` for a parameter the data do not determine).
    condition, condition_scaled : float
        Condition number of the (weighted) observation matrix, raw and with unit columns.
    residual, relative_residual : float
        ‖Y − W χ̂‖ of the weighted system and ``‖Y − Wχ̂‖ / ‖Y‖``.
    sigma_rows : ndarray
        σρj of each row group (joint), the weights' inverses.
    rank, rows : int
        Numerical rank of W and number of observations.
    warnings : tuple of str
    """

    parameters: tuple[str, ...]
    estimates: Array
    sigma: Array
    relative_sigma: Array
    condition: float
    condition_scaled: float
    residual: float
    relative_residual: float
    sigma_rows: Array
    rank: int
    rows: int
    warnings: tuple[str, ...] = ()
    covariance: Array = field(default_factory=lambda: np.zeros((0, 0)), repr=False)

    def as_dict(self) -> dict[str, float]:
        return dict(zip(self.parameters, (float(v) for v in self.estimates), strict=False))

    def best(self, count: int) -> tuple[str, ...]:
        """The ``count`` parameters with the smallest %σ (the best excited)."""
        order = np.argsort(self.relative_sigma, kind="stable")
        return tuple(self.parameters[i] for i in order[:count])

    def to_text(self) -> str:
        lines = [f"{'parameter':<10} {'estimate':>14} {'sigma':>12} {'%sigma':>9}"]
        for name, v, s, r in zip(self.parameters, self.estimates, self.sigma,
                                 self.relative_sigma, strict=False):
            lines.append(f"{name:<10} {v:>14.6g} {s:>12.3g} {r:>9.3g}")
        lines.append(f"{self.rows} observations, rank {self.rank}, condition number "
                     f"{self.condition:.3g} ({self.condition_scaled:.3g} with unit columns), "
                     f"relative residual {self.relative_residual:.3g}")
        lines += [f"warning: {w}" for w in self.warnings]
        return "\n".join(lines)

    def __repr__(self) -> str:
        return (f"<Identification of {len(self.parameters)} parameters from {self.rows} "
                f"observations: rank {self.rank}, condition {self.condition_scaled:.3g}, "
                f"{len(self.warnings)} warning(s)>")


# -- observations ----------------------------------------------------------------------------

def _as_samples(samples: Mapping[Any, Any]) -> dict[str, Array]:
    return {k if isinstance(k, str) else k.name: np.asarray(v, dtype=float)
            for k, v in samples.items()}


def _length(samples: Mapping[str, Array]) -> int:
    sizes = {np.size(v) for v in samples.values() if np.ndim(v)}
    if len(sizes) != 1:
        raise ValueError(f"the samples must all have the same length, got {sorted(sizes)}")
    return sizes.pop()


def _torques(model: RegressorModel, torques: Any, count: int) -> Array:
    """Γ as an array ``(samples, rows)`` from an array or a mapping ``{GAMj: values}``."""
    robot = model.robot
    if isinstance(torques, Mapping):
        given = _as_samples(torques)
        names = [robot.joint(j).GAM.name for j in model.rows]
        missing = [n for n in names if n not in given]
        if missing:
            raise MissingValueError(f"identify: no torques for {', '.join(missing)}")
        out = np.stack([given[n] for n in names], axis=1)
    else:
        out = np.asarray(torques, dtype=float)
        if out.ndim == 1 and len(model.rows) == 1:
            out = out[:, None]
    if out.shape != (count, len(model.rows)):
        raise ValueError(f"identify: torques of shape {out.shape}, expected "
                         f"{(count, len(model.rows))} (samples × joints {list(model.rows)})")
    return out


def _chunks(count: int, size: int) -> Iterator[slice]:
    for start in range(0, count, size):
        yield slice(start, min(count, start + size))


def _take(samples: Mapping[str, Array], part: slice | Array) -> dict[str, Array]:
    return {k: (v[part] if np.ndim(v) else v) for k, v in samples.items()}


def _dim_blocks(model: RegressorModel, f: ResultFunction, samples: dict[str, Array], Y: Array,
                chunk: int, decimation: int | None) -> Iterator[tuple[Array, Array]]:
    """``(W, Y)`` blocks of shape ``(n, rows, c)`` and ``(n, rows)`` of the dynamic model."""
    count = len(Y)
    if not decimation or decimation == 1:
        for part in _chunks(count, chunk):
            yield f(_take(samples, part)), Y[part]
        return
    taps = fir_lowpass(0.4 / decimation, 1.0)
    half = len(taps) // 2
    outputs = np.arange(half, count - half, decimation)
    step = max(1, chunk // decimation)
    for k in range(0, len(outputs), step):
        index = outputs[k:k + step]
        lo, hi = index[0] - half, index[-1] + half + 1
        W = f(_take(samples, slice(lo, hi)))
        local = index - lo - half
        windows = np.lib.stride_tricks.sliding_window_view(W, len(taps), axis=0)[local]
        wy = np.lib.stride_tricks.sliding_window_view(Y[lo:hi], len(taps), axis=0)[local]
        yield windows @ taps, wy @ taps


def _energy_blocks(model: RegressorModel, f: ResultFunction, samples: dict[str, Array], Y: Array,
                   t: Array, interval: int, friction: bool) -> Iterator[tuple[Array, Array]]:
    """One row per interval: ``[h(tk+1) − h(tk) | ∫|q̇| | ∫q̇²]``, ``∫ Γᵀ q̇ dt``."""
    robot = model.robot
    qp = np.stack([samples[robot.joint(j).QP.name] for j in model.rows], axis=1)
    bounds = np.arange(0, len(t), interval)
    if bounds[-1] != len(t) - 1:
        bounds = np.append(bounds, len(t) - 1)
    h = f(_take(samples, bounds))[:, 0, :]
    power = np.sum(Y * qp, axis=1)
    rows_W, rows_y = [], []
    for a, b in zip(bounds[:-1], bounds[1:], strict=False):
        span = slice(a, b + 1)
        row = [h[np.searchsorted(bounds, b)] - h[np.searchsorted(bounds, a)]]
        if friction:
            row.append(_integral(np.abs(qp[span]), t[span]))   # FS
            row.append(_integral(qp[span] ** 2, t[span]))      # FV
        rows_W.append(np.concatenate(row))
        rows_y.append(_integral(power[span], t[span]))
    yield np.array(rows_W)[:, None, :], np.array(rows_y)[:, None]


def _integral(y: Array, t: Array) -> Array:
    """∫ y dt along the first axis: Simpson's rule on an even number of equal steps, else the
    trapezoidal rule."""
    steps = len(t) - 1
    h = np.diff(t)
    if steps >= 2 and steps % 2 == 0 and np.allclose(h, h[0], rtol=1e-9, atol=0):
        weights = np.ones(len(t))
        weights[1:-1:2], weights[2:-1:2] = 4.0, 2.0
        return np.tensordot(weights * h[0] / 3, y, axes=(0, 0))
    return np.trapezoid(y, t, axis=0)


def _second_order(a: float, dt: float, substeps: int = 16) -> tuple[Array, Array]:
    """Discrete weights of ``a²/(s+a)²`` and ``a² s/(s+a)²`` (impulse responses
    ``a² τ e^(−aτ)`` and ``a² (1 − aτ) e^(−aτ)``) for a signal linear between samples:
    ``Σk w[k] x(t − k dt)`` is the convolution integral of the interpolated signal."""
    length = int(np.ceil(30.0 / (a * dt))) + 2
    fine = np.linspace(0.0, (length - 1) * dt, (length - 1) * substeps + 1)
    g = a * a * fine * np.exp(-a * fine)
    gd = a * a * (1.0 - a * fine) * np.exp(-a * fine)
    step = np.full(len(fine), fine[1] - fine[0])
    step[0] = step[-1] = step[0] / 2
    u = fine / dt
    out = []
    for kernel in (g, gd):
        weights = np.zeros(length)
        k = np.floor(u).astype(int)
        frac = u - k
        for shift, hat in ((0, 1.0 - frac), (1, frac)):  # the hats of samples k and k + 1
            idx = np.minimum(k + shift, length - 1)
            np.add.at(weights, idx, kernel * hat * step)
        out.append(weights)
    return out[0], out[1]


def _filtered_blocks(model: RegressorModel, f: ResultFunction, samples: dict[str, Array], Y: Array,
                     dt: float, bandwidth: float, decimation: int | None,
                     ) -> Iterator[tuple[Array, Array]]:
    """``(F'(D1) + F(D2), F(Γ))`` at the samples where the causal filter has its full past."""
    g, gd = _second_order(bandwidth, dt)
    M = f(samples)
    c = M.shape[2] // 2
    D1, D2 = M[:, :, :c], M[:, :, c:]
    L = len(g)
    step = decimation or 1
    index = np.arange(L - 1, len(Y), step)

    size = 1 << int(np.ceil(np.log2(len(Y) + L)))

    def causal(x: Array, taps: Array) -> Array:  # convolution by FFT along the time axis
        spectrum = np.fft.rfft(x, size, axis=0)
        kernel = np.fft.rfft(taps, size).reshape((-1,) + (1,) * (x.ndim - 1))
        return np.fft.irfft(spectrum * kernel, size, axis=0)[index]

    yield causal(D1, gd) + causal(D2, g), causal(Y, g)


# -- least squares ---------------------------------------------------------------------------

class _Factor:
    """The normal equations of a row group, summed chunk by chunk: ``WᵀW``, ``Wᵀy``, ‖y‖².

    Matrix products are what BLAS does fastest, on any number of cores; the solution is
    computed with the columns scaled to unit norm (below), so that the rounding error grows
    with the square of the *scaled* condition number — which :func:`identify` reports and
    warns about beyond 10⁴.
    """

    def __init__(self, columns: int) -> None:
        self.G = np.zeros((columns, columns))
        self.b = np.zeros(columns)
        self.yy = 0.0
        self.rows = 0

    def add(self, W: Array, y: Array) -> None:
        self.G += W.T @ W
        self.b += W.T @ y
        self.yy += float(y @ y)
        self.rows += len(y)


@dataclass
class _Normal:
    """``G x = b`` solved with unit columns: eigenvalues of ``D⁻¹ G D⁻¹`` (the squared
    singular values of W with its columns scaled), rank, solution and inverse."""

    G: Array
    b: Array
    yy: float
    rows: int

    def __post_init__(self) -> None:
        norms = np.sqrt(np.maximum(np.diag(self.G), 0.0))
        self.norms = np.where(norms > 0, norms, 1.0)
        scaled = self.G / np.outer(self.norms, self.norms)
        self.eigenvalues, self.vectors = np.linalg.eigh(scaled)
        top = max(float(self.eigenvalues[-1]), 0.0)
        # eigenvalues known to ε·λmax: singular values below √(c ε) σmax are not resolved
        self.tolerance = len(self.b) * np.finfo(float).eps * top * 10
        self.keep = self.eigenvalues > self.tolerance
        self.rank = int(np.sum(self.keep))

    def solve(self) -> Array:
        V, lam = self.vectors[:, self.keep], self.eigenvalues[self.keep]
        return (V @ ((V.T @ (self.b / self.norms)) / lam)) / self.norms

    def residual2(self, x: Array) -> float:
        return max(self.yy - 2 * float(x @ self.b) + float(x @ self.G @ x), 0.0)

    def inverse(self) -> Array:
        V, lam = self.vectors, self.eigenvalues
        return (V / lam) @ V.T / np.outer(self.norms, self.norms)

    def null_names(self, names: Sequence[str]) -> list[str]:
        null = self.vectors[:, ~self.keep]
        weight = np.max(np.abs(null), axis=1) if null.shape[1] else np.zeros(len(names))
        return [n for n, w in zip(names, weight, strict=False) if w > 1e-6]


def _group_sigmas(groups: list[_Factor]) -> np.ndarray:
    """σ of each group's errors, from its own least-squares residual (the weights of
    weighted least squares: each group of rows divided by its σ)."""
    sigma_rows = np.ones(len(groups))
    for k, group in enumerate(groups):
        if not group.rows or not np.any(group.G):
            continue
        alone = _Normal(group.G, group.b, group.yy, group.rows)
        residual = alone.residual2(alone.solve())
        # a floor relative to the group's data: exact data (a simulation) have errors at
        # the round-off level, whose ratios would be arbitrary weights
        floor = 1e-8 * np.sqrt(group.yy / group.rows)
        if group.rows > alone.rank:
            sigma_rows[k] = max(np.sqrt(residual / (group.rows - alone.rank)), floor)
    return sigma_rows


def _diagnoses(system: _Normal, names: Sequence[str], relative: np.ndarray,
               condition_scaled: float, percent: float, conditioning: float) -> list[str]:
    """What is wrong with the data, one message each: a rank lost, a bad conditioning,
    parameters of large relative σ."""
    c, rank = len(names), system.rank
    if rank < c:
        return [f"W has rank {rank} < {c} parameters: the data do not separate "
                f"{', '.join(system.null_names(names))} (badly excited trajectory: give "
                "these joints motion, or fix these parameters)"]
    messages = []
    if condition_scaled > conditioning:
        messages.append(f"badly conditioned observation matrix: condition number "
                        f"{condition_scaled:.3g} with unit columns (> {conditioning:g})")
    poor = [n for n, r in zip(names, relative, strict=False) if r > percent]
    if poor:
        messages.append(f"%sigma above {percent:g}% for {', '.join(poor)}: these parameters "
                        "are poorly identified by these data (or negligible)")
    return messages


def _conditions(system: _Normal) -> tuple[float, float]:
    """The condition numbers of W, as it is and with unit columns."""
    lam = np.maximum(system.eigenvalues, 0.0)
    condition_scaled = float(np.sqrt(lam[-1] / lam[0])) if lam[0] > 0 else float("inf")
    raw = np.linalg.eigvalsh(system.G)
    condition = float(np.sqrt(raw[-1] / raw[0])) if raw[0] > 0 else float("inf")
    return condition, condition_scaled


def _solve(groups: list[_Factor], names: Sequence[str], weighted: bool,
           percent: float, conditioning: float,
           exact: Any = None) -> Identification:
    c = len(names)
    rows = sum(g.rows for g in groups)
    if rows <= c:
        raise ValueError(f"identify: {rows} observations for {c} parameters: more data needed")
    sigma_rows = _group_sigmas(groups) if weighted and len(groups) > 1 \
        else np.ones(len(groups))
    w = 1.0 / sigma_rows ** 2
    system = _Normal(sum(g.G * wk for g, wk in zip(groups, w, strict=False)),
                     sum(g.b * wk for g, wk in zip(groups, w, strict=False)),
                     sum(g.yy * wk for g, wk in zip(groups, w, strict=False)), rows)
    rank = system.rank
    condition, condition_scaled = _conditions(system)
    x = system.solve()
    residual2 = system.residual2(x)
    if exact is not None and residual2 <= 1e-12 * system.yy:  # below what G can resolve
        residual2 = float(sum(wk * r for wk, r in zip(w, exact(x), strict=False)))
    if rank < c:
        sigma = np.full(c, np.inf)
        covariance = np.full((c, c), np.inf)
    else:
        covariance = residual2 / (rows - c) * system.inverse()
        sigma = np.sqrt(np.maximum(np.diag(covariance), 0.0))
    with np.errstate(divide="ignore", invalid="ignore"):
        relative = np.where(np.abs(x) > 0, 100.0 * sigma / np.abs(x), np.inf)
    messages = _diagnoses(system, names, relative, condition_scaled, percent, conditioning)
    for message in messages:
        warnings.warn(message, IdentificationWarning, stacklevel=3)
    total = np.sqrt(system.yy)
    return Identification(parameters=tuple(names), estimates=x, sigma=sigma,
                          relative_sigma=relative, condition=condition,
                          condition_scaled=condition_scaled,
                          residual=float(np.sqrt(residual2)),
                          relative_residual=float(np.sqrt(residual2) / total) if total
                          else 0.0, sigma_rows=sigma_rows, rank=rank, rows=rows,
                          warnings=tuple(messages), covariance=covariance)


def identify(model: RegressorModel, samples: Mapping[Any, Any], torques: Any, *,
             values: Mapping[str, float] | None = None, weighted: bool = True,
             decimation: int | None = None, interval: int = 20, friction: bool = True,
             bandwidth: float | None = None, chunk: int = 4096, percent: float = 10.0,
             conditioning: float = 1e4,
             backend: Literal["numpy", "c", "auto"] = "numpy") -> Identification:
    """Identify the parameters of ``model`` from sampled data (guide §3.6.3, §5.8).

    Parameters
    ----------
    model : RegressorModel
        :func:`symoro.dim`, :func:`symoro.energy_model` or :func:`symoro.filtered_model`.
    samples : mapping
        Name -> array of every state input of the model (``th1``, ``QP1``, ``QDP1`` for
        the dynamic model; positions and velocities for the others) and ``t`` (the times)
        for the energy and filtered models.
    torques : array or mapping
        ``(samples, joints)`` in the order of ``model.rows``, or ``{GAMj: values}``.
    values : mapping, optional
        Numbers for the other inputs (lengths, gravity).
    weighted : bool
        Weight the rows of each joint by the inverse of its error's standard deviation
        (Gautier's weighted least squares), else ordinary least squares.
    decimation : int, optional
        Parallel decimation of W and Γ (dynamic and filtered models).
    interval : int
        Samples per interval of the energy model.
    friction : bool
        Energy model: add the friction columns ``FSj``, ``FVj``.
    bandwidth : float, optional
        ``a`` (rad/s) of the filter of the filtered model (default ``0.05 / dt``: a
        twentieth of the sampling rate).
    chunk : int
        Samples evaluated at once (memory ~ chunk × rows × columns doubles).
    percent, conditioning : float
        Thresholds of the warnings on %σ and on the scaled condition number.
    backend : {"numpy", "c", "auto"}
        What evaluates W (:class:`~symoro.runtime.result.ResultFunction`): the NumPy model
        (default), the C batch library (``"c"``; ``"auto"``: when a C compiler exists), the
        same estimates.  For the RX-90's 52 columns over 10⁵ samples the two take the same
        time (W is half of it, the normal equations the rest), and C costs a first build.

    Returns
    -------
    Identification
        Warnings are also issued as :class:`IdentificationWarning`.

    Examples
    --------
    >>> import numpy as np
    >>> import symoro as sm
    >>> W = sm.dim(sm.robots.load("planar2r").subs(sm.robots.values("planar2r")))
    >>> t = np.linspace(0.0, 4.0, 401)
    >>> samples = {"th1": np.sin(t), "QP1": np.cos(t), "QDP1": -np.sin(t),
    ...            "th2": np.sin(2 * t), "QP2": 2 * np.cos(2 * t), "QDP2": -4 * np.sin(2 * t)}
    >>> result = identify(W, samples, identification_torques(W, samples))   # exact torques
    >>> result.rank, [round(float(v), 4) for v in result.estimates][:4]
    (9, [0.4365, 1.0, 0.2, 0.1])
    """
    given = _as_samples(samples)
    Y = _torques(model, torques, _length(given))
    f = ResultFunction(model, values, backend=backend)
    names = [p.name for p in model.parameters]
    if model.kind == "energy" and friction:
        names += [indexed_name(key, j, wide=model.robot.wide) for key in ("FS", "FV")
                  for j in model.rows]
    blocks = _observations(model, f, given, Y, chunk=chunk, decimation=decimation,
                           interval=interval, friction=friction, bandwidth=bandwidth)
    groups = [_Factor(len(names)) for _ in (model.rows if model.kind != "energy" else [0])]
    for W, y in blocks():
        for k, group in enumerate(groups):
            group.add(W[:, k, :], y[:, k])

    def exact(x: Array) -> list[float]:  # a second pass: ‖yk − Wk x‖² of each group
        sums = np.zeros(len(groups))
        for W, y in blocks():
            sums += np.sum((y - W @ x) ** 2, axis=0)
        return list(sums)

    return _solve(groups, names, weighted, percent, conditioning, exact)


def _observations(model: RegressorModel, f: ResultFunction, given: dict[str, Array], Y: Array,
                  *, chunk: int, decimation: int | None, interval: int, friction: bool,
                  bandwidth: float | None) -> Any:
    """A function giving the ``(W, y)`` blocks of the model's kind (called once per pass)."""
    kind = model.kind
    if kind == "dim":
        return lambda: _dim_blocks(model, f, given, Y, chunk, decimation)
    if kind == "energy":
        t = _time(given)
        return lambda: _energy_blocks(model, f, given, Y, t, interval, friction)
    if kind == "filtered":
        dt = float(np.mean(np.diff(_time(given))))
        a = bandwidth if bandwidth is not None else 0.05 / dt
        return lambda: _filtered_blocks(model, f, given, Y, dt, a, decimation)
    raise ValueError(f"identify: model kind {kind!r} is not an identification model")


def _time(samples: Mapping[str, Array]) -> Array:
    if "t" not in samples:
        raise MissingValueError("identify: this model needs the times of the samples, samples['t']")
    return samples["t"]


def identification_torques(model: RegressorModel, samples: Mapping[Any, Any],
                           values: Mapping[str, float] | None = None) -> Array:
    """``W χ`` at the samples, χ the model's parameters in the robot's table: the torques
    a simulation gives (``(samples, rows)``), to try :func:`identify` on."""
    if model.kind != "dim":
        raise ValueError("identification_torques: the torques come from the dynamic model "
                         "(symoro.dim)")
    chi = np.array(regressor_values(model, values))
    W = ResultFunction(model, values)(_as_samples(samples))
    return W @ chi
