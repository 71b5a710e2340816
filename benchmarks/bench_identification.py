"""Identification: base parameters, identification models and least squares (prints tables).

Run: ``.venv/bin/python benchmarks/bench_identification.py [--quick]`` (not a test; ``--quick``
keeps the sizes small for the smoke test).  Counting rule SPEC §4, dead equations removed.

1. Base parameters of the sample robots: symbolic count, numeric rank (QR of the regressor,
   guide Appendix 4.3), generation times.
2. The inverse dynamic model in base parameters: RX-90 (every parameter symbolic, FS FV IA,
   the wrench on link 6 only) and Stanford, against the anchors: the guide's general formula
   for n = 6 (92n − 127 mul, 81n − 117 add: 425 / 369), symoro's IDM on OpenSYMORO's grouped
   RX-90 table (263 / 251), the target (200 / 170) and the aim (160 / 120).
3. The identification models: DIM, energy and filtered models; the filtered model against
   the guide's PUMA (720 mul / 635 add) and Stanford (612 / 524) figures.
4. Base parameters of n-link chains: generation time against n.
5. Weighted least squares on 10⁵ samples of the RX-90 (6 × 10⁵ rows): time, and peak memory
   in a second run (``tracemalloc``, which traces NumPy's buffers), the regressor evaluated
   chunk by chunk, by the NumPy backend and by the C batch library (when a C compiler
   exists), each compiled beforehand and timed apart.
"""

from __future__ import annotations

import argparse
import sys
import time
import tracemalloc
import warnings
from pathlib import Path

import numpy as np
import sympy

import symoro as sm
from symoro.runtime import ResultFunction
from symoro.runtime.cbackend import find_compiler

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_dynamics import rx90_tip_wrench  # noqa: E402  (the same RX-90 variant)
from bench_geometry import chain  # noqa: E402  (the same n-link chains)

GUIDE_IDM = (92 * 6 - 127, 81 * 6 - 117)
OPENSYMORO_GROUPED = (263, 251)
TARGET, AIM = (200, 170), (160, 120)
GUIDE_FILTERED = {"PUMA 560": (720, 635), "Stanford": (612, 524)}


def puma560() -> sm.Robot:
    """The PUMA 560 in the modified DH notation (Khalil–Kleinfinger table: D3, RL3, D4, RL4)."""
    s = lambda name: sympy.Symbol(name, real=True)  # noqa: E731
    half = sympy.pi / 2
    return sm.Robot.serial(6, name="PUMA560", alpha=[0, -half, 0, -half, half, -half],
                           d=[0, 0, s("D3"), s("D4"), 0, 0], r=[0, 0, s("RL3"), s("RL4"), 0, 0])


def _timed(function, *args, **kwargs):
    start = time.perf_counter()
    out = function(*args, **kwargs)
    return time.perf_counter() - start, out


def table_base(quick: bool) -> dict:
    print("Base inertial parameters (friction included unless said; gravity along z0)")
    print(f"{'robot':<24} {'symbolic':>8} {'numeric':>8} {'symbolic [s]':>13} "
          f"{'numeric [s]':>12}")
    cases = [("rx90", {"friction": False}), ("rx90", {"friction": False, "rotor": False}),
             ("rx90", {}), ("stanford", {"friction": False}), ("stanford", {}),
             ("sr400", {})]
    if not quick:
        cases += [("stanford", {"friction": False, "rotor": False}),
                  ("sr400", {"friction": False}), ("akr3000", {})]
    rows = {}
    for name, options in cases:
        robot = sm.robots.load(name)
        t_sym, base = _timed(sm.base_parameters, robot, **options)
        t_num, numeric = _timed(sm.numeric_base_parameters, robot, sm.robots.values(name),
                                **options)
        label = name + ("" if not options else " (" + ", ".join(
            f"no {k.replace('rotor', 'IA')}" for k in options) + ")")
        rows[label] = (len(base), numeric.rank, t_sym, t_num)
        print(f"{label:<24} {len(base):>8} {numeric.rank:>8} {t_sym:>13.2f} {t_num:>12.2f}")
    return rows


def table_idm() -> dict:
    print()
    print("IDM in base parameters (symbolic, FS FV IA, wrench on link 6), pruned")
    print(f"{'model':<28} {'equations':>9} {'mul':>6} {'add':>6} {'func':>5} {'time [s]':>9} "
          f"{'per state*':>18}")
    out = {}
    stanford = sm.robots.load("stanford")
    for j in range(1, 6):
        stanford = stanford.replace_link(j, FX=0, FY=0, FZ=0, CX=0, CY=0, CZ=0)
    for label, robot in (("RX-90 standard", rx90_tip_wrench()), ("RX-90 base", None),
                         ("Stanford standard", stanford), ("Stanford base", None)):
        if robot is None:
            robot = rx90_tip_wrench() if label.startswith("RX") else stanford
            seconds, model = _timed(sm.idm, robot, base=True)
        else:
            seconds, model = _timed(sm.idm, robot)
        ops = model.ops()
        online = model.split(robot.state_symbols())[1].ops()
        out[label] = (ops, seconds, online)
        print(f"{label:<28} {len(model.equations):>9} {ops.mul:>6} {ops.add:>6} "
              f"{ops.func:>5} {seconds:>9.3f}   {online.mul:>6} mul {online.add:>6} add")
    print(f"{'guide, 92n-127 / 81n-117':<28} {'':>9} {GUIDE_IDM[0]:>6} {GUIDE_IDM[1]:>6}")
    print(f"{'OpenSYMORO grouped RX-90':<28} {'':>9} {OPENSYMORO_GROUPED[0]:>6} "
          f"{OPENSYMORO_GROUPED[1]:>6}")
    ops = out["RX-90 base"][0]
    print("* without the equations of parameters only (computed off-line, guide §3.5.1.2)")
    print(f"target {TARGET[0]} mul / {TARGET[1]} add: mul "
          f"{'met' if ops.mul <= TARGET[0] else 'NOT met'}, add "
          f"{'met' if ops.add <= TARGET[1] else 'NOT met'}; aim {AIM[0]} / {AIM[1]}")
    return out


def table_models(quick: bool) -> dict:
    print()
    print("Identification models (base parameters, friction and IA), pruned")
    print(f"{'model':<32} {'columns':>7} {'equations':>9} {'mul':>6} {'add':>6} {'func':>5} "
          f"{'time [s]':>9}")
    robots = {"RX-90": sm.robots.load("rx90"), "Stanford": sm.robots.load("stanford"),
              "PUMA 560": puma560()}
    jobs = [("DIM", sm.dim, "RX-90"), ("DIM", sm.dim, "Stanford"),
            ("energy", sm.energy_model, "RX-90"), ("filtered", sm.filtered_model, "RX-90"),
            ("filtered", sm.filtered_model, "Stanford"),
            ("filtered", sm.filtered_model, "PUMA 560")]
    if quick:
        jobs = jobs[:1] + jobs[4:5]
    out = {}
    for kind, builder, name in jobs:
        seconds, model = _timed(builder, robots[name])
        ops = model.ops()
        out[(kind, name)] = (ops, seconds)
        print(f"{kind + ' ' + name:<32} {len(model.parameters):>7} {len(model.equations):>9} "
              f"{ops.mul:>6} {ops.add:>6} {ops.func:>5} {seconds:>9.2f}")
    for name, (mul, add) in GUIDE_FILTERED.items():
        print(f"{'guide filtered ' + name:<32} {'':>7} {'':>9} {mul:>6} {add:>6}")
        if ("filtered", name) in out:
            ops = out[("filtered", name)][0]
            print(f"  -> symoro {ops.mul} / {ops.add}: "
                  f"{'fewer' if ops.mul < mul and ops.add < add else 'NOT fewer'}")
    return out


def table_chains(sizes) -> list:
    print()
    print("Base parameters of n-link chains (bench_geometry's chains)")
    print(f"{'n':>4} {'base params':>11} {'terms*':>7} {'time [s]':>9} {'time/n [ms]':>12}")
    rows = []
    for n in sizes:
        seconds, base = _timed(sm.base_parameters, chain(n))
        terms = sum(len(sympy.Add.make_args(p.value)) for p in base.parameters)
        rows.append((n, len(base), seconds))
        print(f"{n:>4} {len(base):>11} {terms:>7} {seconds:>9.3f} {1000 * seconds / n:>12.1f}")
    print("* terms of the regrouping relations: sums over the links beyond, O(n²) in all")
    return rows


def table_least_squares(samples: int) -> dict:
    print()
    print(f"Weighted least squares, RX-90 base parameters, {samples} samples "
          f"({6 * samples} rows), 2 % noise")
    robot = sm.robots.load("rx90")
    values = sm.robots.values("rx90")
    model = sm.dim(robot)
    trajectory = sm.excitation.fourier(robot, harmonics=5, frequency=0.1, amplitude=1.2,
                                       seed=3)
    t = np.linspace(0.0, 10 * trajectory.period, samples, endpoint=False)
    data = trajectory.samples(t)
    from symoro.identification.identify import identification_torques

    torques = identification_torques(model, data, values)
    rng = np.random.default_rng(0)
    torques = torques + 0.02 * np.std(torques, axis=0) * rng.normal(size=torques.shape)
    backends = ["numpy"] + (["c"] if find_compiler() else [])
    times = {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sm.IdentificationWarning)
        for backend in backends:
            # compiled once per model (kept on it), before the timed run
            compile_seconds, _ = _timed(ResultFunction, model, values, backend=backend)
            seconds, result = _timed(sm.identify, model, data, torques, values=values,
                                     backend=backend)
            times[backend] = (seconds, compile_seconds)
            print(f"least squares, W by the {backend} backend: {seconds:.2f} s (target 2 s: "
                  f"{'met' if seconds < 2 else 'NOT met'}); compiling W's model "
                  f"{compile_seconds:.2f} s, once per model, before")
        tracemalloc.start()  # a second run for the memory: tracing slows it down
        sm.identify(model, data, torques, values=values)
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
    seconds, compile_seconds = times["numpy"]
    stored = 6 * samples * len(model.parameters) * 8
    print(f"peak memory {peak / 2**20:.1f} MiB (W itself would be {stored / 2**20:.0f} MiB), "
          f"condition number {result.condition_scaled:.3g} (unit columns), rank "
          f"{result.rank}")
    true = sm.base_parameters(robot).values(values)
    best = result.best(10)
    worst = max(abs(result.as_dict()[n] - true[n]) / abs(true[n]) for n in best)
    print(f"10 best-excited parameters: largest relative error {100 * worst:.3f} %")
    return {"seconds": seconds, "solve": seconds, "peak": peak, "result": result,
            "backends": times, "compile": compile_seconds}


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="small sizes")
    args = parser.parse_args(argv)
    base = table_base(args.quick)
    idm = table_idm()
    models = table_models(args.quick)
    chains = table_chains((6, 12) if args.quick else (6, 12, 24, 48))
    ls = table_least_squares(2_000 if args.quick else 100_000)
    return {"base": base, "idm": idm, "models": models, "chains": chains, "ls": ls}


if __name__ == "__main__":
    main()
