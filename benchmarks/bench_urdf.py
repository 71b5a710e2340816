"""URDF → MDH conversion time (read, parse, lay the frames, build the Robot); prints tables.

Trees of n revolute and prismatic joints with random placements and inertias (a made-up
humanoid-like branching), and the real robots of example-robot-data when it is installed:
the read, then (without ``--quick``) the CPU time of loading and generating the IDM of the
largest robots (TALOS, TIAGo dual), the floating IDM of ANYmal and iCub, and
``compile(backend="c")`` of iCub's transforms of every frame.  Not a test: the numbers are
not asserted.

Run: ``.venv/bin/python benchmarks/bench_urdf.py [--quick]``.
"""

from __future__ import annotations

import argparse
import math
import os
import time
import warnings
from importlib import metadata
from pathlib import Path

import numpy as np

import symoro as sm

REAL = ("ur_description/urdf/ur5_robot.urdf", "panda_description/urdf/panda.urdf",
        "baxter_description/urdf/baxter.urdf", "talos_data/robots/talos_reduced.urdf",
        "tiago_description/robots/tiago_dual.urdf")
#: (name, file, floating): the models whose generation the second table times
MODELS = (("talos_full", "talos_data/robots/talos_full_v2.urdf", False),
          ("tiago_dual", "tiago_description/robots/tiago_dual.urdf", False),
          ("anymal_c", "anymal_c_simple_description/urdf/anymal.urdf", True),
          ("icub", "icub_description/robots/icub.urdf", True))


def tree_urdf(n: int, seed: int = 0) -> str:
    """A tree of n moving joints in branches of about six, each link with an inertial and
    a fixed sensor frame every third link."""
    rng = np.random.default_rng(seed)
    parts = [f'<robot name="tree{n}"><link name="l0"/>']
    for k in range(1, n + 1):
        parent = 0 if k % 6 == 1 else k - 1
        kind = "prismatic" if k % 7 == 0 else "revolute"
        xyz = " ".join(f"{v:.4f}" for v in rng.uniform(-0.3, 0.3, 3))
        rpy = " ".join(repr(float(v)) for v in rng.integers(-2, 3, 3) * math.pi / 2)
        parts.append(
            f'<link name="l{k}"><inertial><origin xyz="0.01 0.02 0.1"/><mass value="1.5"/>'
            '<inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/></inertial>'
            f'</link><joint name="j{k}" type="{kind}"><parent link="l{parent}"/>'
            f'<child link="l{k}"/><origin xyz="{xyz}" rpy="{rpy}"/><axis xyz="0 0 1"/>'
            '<limit lower="-1" upper="1" effort="1" velocity="1"/></joint>')
        if k % 3 == 0:
            parts.append(f'<link name="s{k}"/><joint name="f{k}" type="fixed">'
                         f'<parent link="l{k}"/><child link="s{k}"/>'
                         '<origin xyz="0 0 0.05" rpy="0.1 0.2 0.3"/></joint>')
    return "".join(parts) + "</robot>"


def measure(source, repeat: int = 3, **options) -> tuple[float, sm.UrdfMapping]:
    best, mapping = float("inf"), None
    for _ in range(repeat):
        start = time.perf_counter()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", sm.io.urdf_mdh.UrdfWarning)
            mapping = sm.read_urdf(source, mimic="independent", **options)
        best = min(best, time.perf_counter() - start)
    return best, mapping


def _share() -> Path | None:
    try:
        share = metadata.distribution("example-robot-data").locate_file(
            "cmeel.prefix/share/example-robot-data/robots")
    except metadata.PackageNotFoundError:
        return None
    return Path(str(share))


def _real_robots() -> list[Path]:
    share = _share()
    return [] if share is None else [share / name for name in REAL if (share / name).exists()]


def _cpu_seconds() -> float:
    t = os.times()  # the C compiler runs as a child process: its time counts too
    return t.user + t.system + t.children_user + t.children_system


def _cpu(action):
    start = _cpu_seconds()
    value = action()
    return _cpu_seconds() - start, value


def models_table() -> list[dict]:
    """CPU seconds: load, generate the IDM (floating where the robot floats), compile its
    C; and the transforms of every frame of iCub compiled as C."""
    share = _share()
    if share is None:
        print("(example-robot-data is not installed: no model table)")
        return []
    print(f"\n{'robot':<12} {'base':>8} {'frames':>6} {'load [s]':>9} {'IDM [s]':>8} "
          f"{'mul/add':>12} {'farthest [m]':>12} {'C [s]':>7}")
    rows = []
    for name, path, floating in MODELS:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            load, mapping = _cpu(lambda p=path, f=floating: sm.read_urdf(
                share / p, mimic="independent", floating=f))
        robot = mapping.numeric_robot
        generate, model = _cpu(lambda r=robot: sm.idm(r))
        far = max(abs(float(v.subs({f.q: 0}) if f.q is not None else v))
                  for f in robot.frames for v in (f.b, f.d, f.r))
        try:
            build, _ = _cpu(lambda m=model: m.compile(backend="c"))
        except Exception as error:  # no compiler: the column says so
            build = float("nan")
            print(f"  ({name}: no C: {error})")
        ops = model.ops()
        rows.append({"robot": name, "load": load, "idm": generate, "c": build,
                     "mul": ops.mul, "add": ops.add, "farthest": far})
        print(f"{name:<12} {'floating' if floating else 'fixed':>8} {robot.nf:>6} "
              f"{load:>9.2f} {generate:>8.2f} {f'{ops.mul}/{ops.add}':>12} {far:>12.3g} "
              f"{build:>7.2f}")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        icub = sm.read_urdf(share / "icub_description/robots/icub.urdf").numeric_robot
    frames = list(range(1, icub.nf + 1))
    generate, model = _cpu(lambda: sm.dgm(icub, frames))
    build, _ = _cpu(lambda: model.compile(backend="c"))
    print(f"iCub: the transforms 0Tj of its {len(frames)} frames: generated in "
          f"{generate:.2f} s, compiled as C in {build:.2f} s CPU ({model.ops().mul} mul)")
    rows.append({"robot": "icub transforms", "idm": generate, "c": build})
    return rows


def main(argv: list[str] | None = None) -> list[dict]:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true", help="small sizes only")
    args = parser.parse_args(argv)
    sizes = (6, 30) if args.quick else (6, 30, 100, 300)
    sources: list[tuple[str, object]] = [(f"tree{n}", tree_urdf(n)) for n in sizes]
    if not args.quick:
        sources += [(path.stem, path) for path in _real_robots()]
    print(f"{'robot':<16} {'joints':>6} {'frames':>6} {'read [ms]':>10} {'symbolic [ms]':>14}")
    rows = []
    for name, source in sources:
        seconds, mapping = measure(source)
        symbolic, _ = measure(source, symbolic=True)
        row = {"robot": name, "joints": len(mapping.joints), "frames": mapping.robot.nf,
               "seconds": seconds, "symbolic": symbolic}
        rows.append(row)
        print(f"{name:<16} {row['joints']:>6} {row['frames']:>6} {seconds * 1e3:>10.1f} "
              f"{symbolic * 1e3:>14.1f}")
    if not args.quick:
        rows += models_table()
    return rows


if __name__ == "__main__":
    main()
