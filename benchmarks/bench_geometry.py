"""Generation time, size and operation count of the fast DGM (prints a table; not a test).

Run: ``.venv/bin/python benchmarks/bench_geometry.py [--quick]``.
"""

from __future__ import annotations

import argparse
import time

import sympy

import symoro as sm


def chain(n: int) -> sm.Robot:
    """An n-link serial chain with alternating twists and symbolic lengths (generic)."""
    alphas = [0 if j % 3 == 0 else (sympy.pi / 2 if j % 3 == 1 else -sympy.pi / 2)
              for j in range(n)]
    wide = n >= 10
    d = [sympy.Symbol(f"D{'_' if wide else ''}{j + 1}", real=True) if j % 2 else 0
         for j in range(n)]
    r = [sympy.Symbol(f"RL{'_' if wide else ''}{j + 1}", real=True) if j % 2 == 0 and j else 0
         for j in range(n)]
    return sm.Robot.serial(n, name=f"chain{n}", alpha=alphas, d=d, r=r)


def measure(robot: sm.Robot, repeat: int = 3) -> tuple[float, sm.Model]:
    best = float("inf")
    model = None
    for _ in range(repeat):
        start = time.perf_counter()
        model = sm.fast_dgm(robot).pruned()
        best = min(best, time.perf_counter() - start)
    return best, model


def main(argv: list[str] | None = None) -> list[dict]:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true", help="small sizes only")
    args = parser.parse_args(argv)
    sizes = (6, 12) if args.quick else (6, 12, 24, 48, 96)
    rows = []
    robots = [sm.robots.load("rx90")] + [chain(n) for n in sizes]
    print(f"{'robot':<10} {'time [ms]':>10} {'equations':>10} {'mul':>7} {'add':>7} {'func':>6}")
    for robot in robots:
        seconds, model = measure(robot)
        ops = model.ops()
        rows.append({"robot": robot.name, "n": robot.nf, "seconds": seconds,
                     "equations": len(model.equations), "mul": ops.mul, "add": ops.add,
                     "func": ops.func})
        print(f"{robot.name:<10} {seconds * 1e3:>10.1f} {len(model.equations):>10} "
              f"{ops.mul:>7} {ops.add:>7} {ops.func:>6}")
    by_n = {row["n"]: row for row in rows[1:]}
    if 96 in by_n and 48 in by_n:
        t = by_n[96]["seconds"] / by_n[48]["seconds"]
        o = (by_n[96]["mul"] + by_n[96]["add"]) / (by_n[48]["mul"] + by_n[48]["add"])
        print(f"ratio 96/48: time {t:.2f}, operations {o:.2f}")
    return rows


if __name__ == "__main__":
    main()
