"""Kinematic models and the IGM: generation time and operation count (prints a table).

Run: ``.venv/bin/python benchmarks/bench_kinematics.py [--quick]``.  Not a test.

For the RX-90 and the Stanford arm (sample robots, symbolic lengths): the Jacobian 0J6 of
the terminal frame (``jac``, and the simpler 3J6,4 of guide §2.4.4), its determinant in
factored form (``det``), the link velocities (``vel``) and accelerations (``acc``), J̇q̇
(``jpqp``) and the inverse geometric model with every solution branch (``igm``, Paul's
method; the count covers all eight solutions).  Operations by the rule of SPEC §4, dead
equations removed; time is the median of a few generations with SymPy's cache cleared
before each, so it is the time a user waits the first time.  The aim: each RX-90 model
under 0.5 s.
"""

from __future__ import annotations

import argparse
import statistics
import time
from typing import Callable

from sympy.core.cache import clear_cache

import symoro as sm

MODELS: dict[str, Callable[[sm.Robot], sm.Model]] = {
    "jac 0J6": lambda robot: sm.jacobian(robot, 6, 0, 6),
    "jac 3J6,4": lambda robot: sm.jacobian(robot, 6, 3, 4),
    "det": sm.jacobian_determinant,
    "vel": sm.velocities,
    "acc": sm.accelerations,
    "jpqp": sm.jdot_qdot,
    "igm (paul)": lambda robot: sm.igm(robot, "paul"),
    "igm (pieper)": lambda robot: sm.igm(robot, "pieper"),
}


def measure(build: Callable[[sm.Robot], sm.Model], robot: sm.Robot,
            repeats: int) -> tuple[float, sm.Model]:
    times = []
    model = None
    for _ in range(repeats):
        clear_cache()
        start = time.perf_counter()
        model = build(robot)
        times.append(time.perf_counter() - start)
    return statistics.median(times), model


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="one run of each, RX-90 only")
    args = parser.parse_args(argv)
    repeats = 1 if args.quick else 3
    robots = ["rx90"] if args.quick else ["rx90", "stanford"]
    header = f"{'robot':<9} {'model':<13} {'time (s)':>9} {'eqs':>5} {'mul':>5} {'add':>5} " \
             f"{'func':>5}"
    print(header)
    print("-" * len(header))
    for name in robots:
        robot = sm.robots.load(name)
        for label, build in MODELS.items():
            seconds, model = measure(build, robot, repeats)
            ops = model.ops()
            print(f"{name:<9} {label:<13} {seconds:>9.3f} {len(model.equations):>5} "
                  f"{ops.mul:>5} {ops.add:>5} {ops.func:>5}")


if __name__ == "__main__":
    main()
