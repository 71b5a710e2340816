"""Dynamic models: operation counts against the anchors, generation time, evaluation speed.

Run: ``.venv/bin/python benchmarks/bench_dynamics.py [--quick]``.  Prints seven tables (not a
test; ``--quick`` keeps the sizes small for the smoke test):

1. RX-90 — every dynamic parameter symbolic, FS, FV, IA present, the wrench FX..CZ on link 6
   only — IDM, inertia matrix, CCG and DDM: equations, multiplications, additions, function
   calls (SPEC §4 rule, dead equations removed) and generation time, with the anchors
   measured by the same rule: OpenSYMORO's RX-90 IDM 349 mul / 306 add, SymPyBotics' PUMA
   IDM about 374 / 343.
2. n-link chains, n = 6, 12, 24, 48, 96: IDM and DDM generation time and operations per n.
3. Evaluation of the RX-90 IDM: the generated C compiled with ``-O2`` and called in a C loop
   (a driver written at run time to a temporary folder) against Pinocchio's ``rnea`` called
   in a Python loop; the compiled NumPy model over 10,000 states at once, per state.
4. Flexible joints, floating base, wheeled mobile robots (seed §IV-C to E): the models of the
   sample robots ``highspeed``, ``satellite``, ``biped``, ``mobile``, ``mobilearm`` — the
   first reference numbers for these models (no published counts exist).
5. Floating chains, n = 6, 12, 24, 48 (the n-link chains of table 2 on a floating base with
   every parameter symbolic): floating IDM and DDM per n, linear growth expected.
6. The Lagrange model (A, Christoffel C, Q) against Newton–Euler on the same robots.
7. Summary of the run, one row per RX-90 model (IDM, fast DGM, DDM): generation time,
   operations, the generated C per call, the C and NumPy batches per state, Pinocchio's
   C++ and Python ``rnea`` per call (IDM only) and the ratios to the C++ ``rnea``.

Generation times are the best of the repeats, wall clock and process (CPU) time: the machine
may be shared.
"""

from __future__ import annotations

import argparse
import shutil
import string
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import symoro as sm
from symoro.runtime import CompilerError, CompilerNotFoundError

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_geometry import chain  # noqa: E402  (the same n-link chains)

ANCHORS = {"OpenSYMORO RX-90 IDM": (349, 306), "SymPyBotics PUMA IDM": (374, 343)}
TARGET = (330, 290)


def rx90_tip_wrench() -> sm.Robot:
    """The sample RX-90 with the external wrench on link 6 only."""
    robot = sm.robots.load("rx90")
    for j in range(1, 6):
        robot = robot.replace_link(j, FX=0, FY=0, FZ=0, CX=0, CY=0, CZ=0)
    return robot


def timed(builder, robot, repeat: int = 1) -> tuple[float, sm.Model]:
    best, model = float("inf"), None
    for _ in range(repeat):
        start = time.perf_counter()
        model = builder(robot).pruned()
        best = min(best, time.perf_counter() - start)
    return best, model


def timed_cpu(builder, robot, repeat: int = 1) -> tuple[float, float, sm.Model]:
    """Best wall-clock and best process time of ``repeat`` builds."""
    wall, cpu, model = float("inf"), float("inf"), None
    for _ in range(repeat):
        start, start_cpu = time.perf_counter(), time.process_time()
        model = builder(robot).pruned()
        wall = min(wall, time.perf_counter() - start)
        cpu = min(cpu, time.process_time() - start_cpu)
    return wall, cpu, model


def state_ops(model: sm.Model, robot: sm.Robot) -> sm.OpCount:
    """The cost of the equations that depend on the state (q, q̇, q̈, Γ): ``Model.split``.

    The others use parameters only (``PISj = ZZj − YYj``, summed masses ``MTj``…): the guide
    computes them off-line (§3.5.1.2); they are counted in the total all the same.
    """
    return model.split(robot.state_symbols())[1].ops()


def table_counts(repeat: int) -> dict:
    robot = rx90_tip_wrench()
    print("RX-90, all dynamic parameters symbolic, FS FV IA, wrench on link 6 (pruned)")
    print(f"{'model':<22} {'equations':>9} {'mul':>6} {'add':>6} {'func':>5} {'time [s]':>9}"
          f"   {'per state*':>18}")
    rows = {}
    for label, builder in (("IDM (Newton-Euler)", sm.idm), ("inertia matrix", sm.inertia_matrix),
                           ("CCG (H)", sm.ccg), ("DDM (recursive)", sm.ddm)):
        seconds, model = timed(builder, robot, repeat)
        ops = model.ops()
        online = state_ops(model, robot)
        rows[label] = (ops, seconds, model, online)
        print(f"{label:<22} {len(model.equations):>9} {ops.mul:>6} {ops.add:>6} "
              f"{ops.func:>5} {seconds:>9.3f}   {online.mul:>6} mul {online.add:>6} add")
    for label, (mul, add) in ANCHORS.items():
        print(f"{label:<22} {'':>9} {mul:>6} {add:>6}")
    print("* without the equations of parameters only (PISj = ZZj - YYj, summed masses MTj…),"
          " which the guide computes off-line (§3.5.1.2)")
    ops, online = rows["IDM (Newton-Euler)"][0], rows["IDM (Newton-Euler)"][3]
    print(f"target for the IDM: at most {TARGET[0]} mul and {TARGET[1]} add -> "
          f"mul {'met' if ops.mul <= TARGET[0] else 'NOT met'}, "
          f"add {'met' if ops.add <= TARGET[1] else 'NOT met'} (whole model, SPEC §4); "
          f"per state {online.mul} mul, {online.add} add")
    return rows


def table_chains(sizes) -> list[dict]:
    print()
    print("n-link chains: generation time and operations")
    print(f"{'n':>4} {'IDM [s]':>8} {'IDM mul':>8} {'IDM add':>8} {'mul/n':>6} "
          f"{'DDM [s]':>8} {'DDM mul':>8} {'DDM add':>8} {'mul/n':>6}")
    rows = []
    for n in sizes:
        robot = chain(n)
        t_idm, idm = timed(sm.idm, robot)
        t_ddm, ddm = timed(sm.ddm, robot)
        a, b = idm.ops(), ddm.ops()
        rows.append({"n": n, "idm": (t_idm, a), "ddm": (t_ddm, b)})
        print(f"{n:>4} {t_idm:>8.3f} {a.mul:>8} {a.add:>8} {a.mul / n:>6.1f} "
              f"{t_ddm:>8.3f} {b.mul:>8} {b.add:>8} {b.mul / n:>6.1f}")
    if len(rows) >= 2:
        first, last = rows[0], rows[-1]
        k = last["n"] / first["n"]
        def growth(model: str) -> tuple[float, float]:
            ops = [row[model][1].mul + row[model][1].add for row in (first, last)]
            return last[model][0] / first[model][0], ops[1] / ops[0]

        (idm_time, idm_ops), (ddm_time, ddm_ops) = growth("idm"), growth("ddm")
        print(f"from n = {first['n']} to {last['n']} (x{k:.0f}): IDM time x{idm_time:.1f}, "
              f"ops x{idm_ops:.1f}; DDM time x{ddm_time:.1f}, ops x{ddm_ops:.1f}")
    return rows


_DRIVER = string.Template(r"""
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <time.h>
void rx90_idm(const double in[$nin], double out[$nout]);
static const double base[$nin] = {$values};
static const int vary[$nvary] = {$vary};
int main(void)
{
    double in[$nin], out[$nout], sink = 0.0;
    struct timespec t0, t1;
    for (int k = 0; k < $nin; ++k) in[k] = base[k];
    clock_gettime(CLOCK_MONOTONIC, &t0);
    for (long i = 0; i < ${calls}L; ++i) {
        /* the joint state changes from call to call: nothing can be hoisted */
        for (int k = 0; k < $nvary; ++k) in[vary[k]] = base[vary[k]] + 1e-9 * (double)(i & 1023);
        rx90_idm(in, out);
        sink += out[0];
    }
    clock_gettime(CLOCK_MONOTONIC, &t1);
    double ns = (double)(t1.tv_sec - t0.tv_sec) * 1e9 + (double)(t1.tv_nsec - t0.tv_nsec);
    printf("%.3f %.17g\n", ns / (double)${calls}L, sink);
    return 0;
}
""")


def _state_values(model: sm.Model, rng: np.random.Generator, count: int) -> dict:
    """The RX-90's parameters, and ``count`` states uniform in [-2, 2] of the other inputs
    (the joints' q, q̇, q̈, then, for a model that takes them, the torques of the DDM)."""
    values = dict(sm.robots.values("rx90"))
    states = {}
    for j in range(1, 7):
        for key in (f"th{j}", f"QP{j}", f"QDP{j}"):
            states[key] = rng.uniform(-2, 2, count)
    for s in model.inputs:
        if s.name not in values and s.name not in states:
            states[s.name] = rng.uniform(-2, 2, count)
    return values, states


def c_loop(model: sm.Model, calls: int, defines: tuple[str, ...] = ()) -> float | None:
    """ns per call of the generated C in a C loop, or None without gcc; ``defines``, e.g.
    ``("-DSYMORO_SERIES_TRIG",)``, are passed to gcc."""
    if shutil.which("gcc") is None:
        return None
    rng = np.random.default_rng(0)
    parameters, states = _state_values(model, rng, 1)
    values = {**parameters, **{k: float(v[0]) for k, v in states.items()}}
    inputs = [s.name for s in model.inputs]
    vary = [k for k, name in enumerate(inputs) if name in states]
    driver = _DRIVER.substitute(nin=len(inputs), nout=len(model.outputs), nvary=len(vary),
                                calls=calls, vary=", ".join(map(str, vary)),
                                values=", ".join(repr(float(values[n])) for n in inputs))
    with tempfile.TemporaryDirectory(prefix="symoro-bench-") as folder:
        folder = Path(folder)
        (folder / "idm.c").write_text(model.to_c(name="rx90_idm"))
        (folder / "driver.c").write_text(driver)
        subprocess.run(["gcc", "-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", *defines,
                        str(folder / "idm.c"), str(folder / "driver.c"), "-o",
                        str(folder / "bench"), "-lm"], check=True, capture_output=True)
        best = float("inf")
        for _ in range(3):  # the best of three runs: the machine is shared
            done = subprocess.run([str(folder / "bench")], check=True, capture_output=True,
                                  text=True)
            best = min(best, float(done.stdout.split()[0]))
    return best


def pinocchio_loop(calls: int) -> float | None:
    """ns per call of ``pin.rnea`` on the numeric RX-90, in a Python loop."""
    try:
        import pinocchio as pin
    except ImportError:
        return None
    from symoro.interop.pinocchio import to_pinocchio

    model = to_pinocchio(sm.robots.load("rx90"), sm.robots.values("rx90")).model
    data = model.createData()
    rng = np.random.default_rng(0)
    q, v, a = (rng.uniform(-2, 2, 6) for _ in range(3))
    best = float("inf")
    for _ in range(3):
        start = time.perf_counter()
        for _ in range(calls):
            pin.rnea(model, data, q, v, a)
        best = min(best, time.perf_counter() - start)
    return best / calls * 1e9


_CPP_DRIVER = string.Template(r"""
#include <pinocchio/multibody.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <chrono>
#include <cstdio>
int main() {
  pinocchio::Model model;
  model.gravity.linear() << $gravity;
  std::vector<pinocchio::JointIndex> ids{0};
  const double placement[][16] = {$placements};
  const double body[][10] = {$bodies};
  const int parent[] = {$parents};
  for (int j = 0; j < $n; ++j) {
    Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>> T(placement[j]);
    pinocchio::SE3 M(T.topLeftCorner<3, 3>(), T.topRightCorner<3, 1>());
    ids.push_back(model.addJoint(ids[parent[j]], pinocchio::JointModelRZ(), M,
                                 "j" + std::to_string(j)));
    const double *b = body[j];
    Eigen::Matrix3d I;
    I << b[4], b[5], b[6], b[5], b[7], b[8], b[6], b[8], b[9];
    pinocchio::Inertia inertia(b[0], Eigen::Vector3d(b[1], b[2], b[3]), I);
    model.appendBodyToJoint(ids.back(), inertia, pinocchio::SE3::Identity());
  }
  pinocchio::Data data(model);
  Eigen::VectorXd q = Eigen::VectorXd::Constant($n, 0.3);
  Eigen::VectorXd v = Eigen::VectorXd::Constant($n, -0.7), a = Eigen::VectorXd::Constant($n, 1.1);
  double sink = 0;
  auto t0 = std::chrono::steady_clock::now();
  for (long i = 0; i < $calls; ++i) {
    q[0] += 1e-9;
    sink += pinocchio::rnea(model, data, q, v, a)[0];
  }
  auto t1 = std::chrono::steady_clock::now();
  double ns = std::chrono::duration<double, std::nano>(t1 - t0).count();
  std::printf("%.3f %g\n", ns / $calls, sink);
}
""")


def cpp_pinocchio_loop(calls: int) -> float | None:
    """ns per call of Pinocchio's C++ ``rnea`` in a C++ loop, linked against the wheel's library.

    The wheel ships Pinocchio's headers and library but not Eigen's headers: this needs
    ``/usr/include/eigen3`` (Debian's libeigen3-dev) and g++; else None.
    """
    try:
        import pinocchio as pin
    except ImportError:
        return None
    prefix = Path(pin.__file__).resolve().parents[4]  # .../cmeel.prefix
    eigen = Path("/usr/include/eigen3")
    if shutil.which("g++") is None or not eigen.is_dir() or not (prefix / "include").is_dir():
        return None
    from symoro.interop.pinocchio import to_pinocchio

    model = to_pinocchio(sm.robots.load("rx90"), sm.robots.values("rx90")).model
    joints = range(1, model.njoints)
    placements = ", ".join("{" + ", ".join(repr(float(x)) for x in
                                           model.jointPlacements[i].homogeneous.ravel()) + "}"
                           for i in joints)
    bodies = []
    for i in joints:
        inertia = model.inertias[i]
        tensor = inertia.inertia
        numbers = [inertia.mass, *inertia.lever, tensor[0, 0], tensor[0, 1], tensor[0, 2],
                   tensor[1, 1], tensor[1, 2], tensor[2, 2]]
        bodies.append("{" + ", ".join(repr(float(x)) for x in numbers) + "}")
    source = _CPP_DRIVER.substitute(
        n=len(joints), calls=calls, placements=placements, bodies=", ".join(bodies),
        parents=", ".join(str(model.parents[i]) for i in joints),
        gravity=", ".join(repr(float(g)) for g in model.gravity.linear))
    with tempfile.TemporaryDirectory(prefix="symoro-bench-") as folder:
        folder = Path(folder)
        (folder / "rnea.cpp").write_text(source)
        built = subprocess.run(
            ["g++", "-O2", "-DNDEBUG", "-std=c++17", "-DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION",
             "-DBOOST_MPL_LIMIT_LIST_SIZE=30", "-DBOOST_MPL_LIMIT_VECTOR_SIZE=30",
             "-DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS", f"-I{prefix / 'include'}", f"-I{eigen}",
             str(folder / "rnea.cpp"), f"-L{prefix / 'lib'}", "-lpinocchio_default",
             f"-Wl,-rpath,{prefix / 'lib'}", "-o", str(folder / "rnea")],
            capture_output=True, text=True)
        if built.returncode != 0:
            print("C++ Pinocchio loop not built:", built.stderr.strip().splitlines()[-1:])
            return None
        best = float("inf")
        for _ in range(3):
            done = subprocess.run([str(folder / "rnea")], check=True, capture_output=True,
                                  text=True)
            best = min(best, float(done.stdout.split()[0]))
    return best


def numpy_batch(model: sm.Model, count: int, backend: str = "numpy") -> float:
    """ns per state of the compiled model (NumPy or C batch) over ``count`` states at once."""
    function = model.compile(backend=backend)
    parameters, states = _state_values(model, np.random.default_rng(1), count)
    arguments = {s.name: states.get(s.name, parameters.get(s.name)) for s in model.inputs}
    # the last outputs are kept while the next call runs, as a caller keeps its results: else
    # glibc hands their pages back to the system and every call pays to map them again
    outputs = function(**arguments)  # warm up
    best = float("inf")
    for _ in range(3):
        start = time.perf_counter()
        outputs = function(**arguments)
        best = min(best, time.perf_counter() - start)
    del outputs
    return best / count * 1e9


def c_batch(model: sm.Model, count: int) -> float | None:
    """ns per state of the C batch library over ``count`` states, or None without C."""
    try:
        return numpy_batch(model, count, backend="c")
    except (CompilerError, CompilerNotFoundError):
        return None


def table_speed(model: sm.Model, calls: int, states: int) -> dict:
    print()
    print("Evaluation of the RX-90 IDM")
    c_ns = c_loop(model, calls)
    series_ns = c_loop(model, calls, ("-DSYMORO_SERIES_TRIG",))
    pin_ns = pinocchio_loop(max(calls // 20, 1000))
    cpp_ns = cpp_pinocchio_loop(max(calls // 4, 1000))
    np_ns = numpy_batch(model, states)
    cb_ns = c_batch(model, states)
    print("(best of three runs each)")
    print(f"{'generated C, -O2, C loop':<44} {c_ns if c_ns is not None else float('nan'):>10.1f} "
          f"ns/call")
    print(f"{'the same, -DSYMORO_SERIES_TRIG (series sincos)':<44} "
          f"{series_ns if series_ns is not None else float('nan'):>10.1f} ns/call")
    print(f"{'pin.rnea, Python loop':<44} "
          f"{pin_ns if pin_ns is not None else float('nan'):>10.1f} ns/call")
    print(f"{'Pinocchio C++ rnea, C++ loop':<44} "
          f"{cpp_ns if cpp_ns is not None else float('nan'):>10.1f} ns/call"
          + ("" if cpp_ns is not None else "  (needs g++ and libeigen3-dev)"))
    print(f"{f'compiled NumPy model, {states} states at once':<44} {np_ns:>10.1f} ns/state")
    print(f"{f'compiled C batch, {states} states at once':<44} "
          f"{cb_ns if cb_ns is not None else float('nan'):>10.1f} ns/state")
    if c_ns and pin_ns:
        print(f"ratio pin.rnea / generated C: {pin_ns / c_ns:.1f}; "
              f"pin.rnea / NumPy batch: {pin_ns / np_ns:.1f}")
    if c_ns and cpp_ns:
        print(f"ratio generated C / C++ rnea: {c_ns / cpp_ns:.2f} (aim: at most 0.10)")
    if series_ns and cpp_ns:
        print(f"ratio generated C with the series sincos / C++ rnea: {series_ns / cpp_ns:.2f}")
    if cb_ns and cpp_ns:
        print(f"ratio C batch per state / C++ rnea: {cb_ns / cpp_ns:.2f}")
    return {"c": c_ns, "c_series": series_ns, "pinocchio": pin_ns, "pinocchio_cpp": cpp_ns,
            "numpy": np_ns, "c_batch": cb_ns}


VARIANTS = (
    ("highspeed", "flexible IDM (qdd f, G r)", "idm"),
    ("highspeed", "flexible DDM", "ddm"),
    ("highspeed", "rigid IDM (NE, eta = 0)", "rigid_idm"),
    ("satellite", "floating IDM", "idm"),
    ("satellite", "floating DDM", "ddm"),
    ("satellite", "base wrench (NE to link 0)", "idm_tree"),
    ("biped", "floating IDM", "idm"),
    ("biped", "floating DDM", "ddm"),
    ("biped", "base wrench (NE to link 0)", "idm_tree"),
    ("mobile", "projected IDM (G^T G)", "idm"),
    ("mobile", "DDM (Aa, Ha, LDL)", "ddm"),
    ("mobile", "q = G qa, accelerations", "mobile_jacobian"),
    ("mobilearm", "projected IDM (G^T G)", "idm"),
    ("mobilearm", "DDM (Aa, Ha, LDL)", "ddm"),
    ("mobilearm", "q = G qa, accelerations", "mobile_jacobian"),
)


def _builder(name: str):
    if name == "rigid_idm":
        return lambda robot: sm.idm(sm.rigid_robot(robot))
    if name == "idm_tree":  # the base wrench for a given base motion
        return lambda robot: sm.idm(robot, tree=True)
    return getattr(sm, name)


def table_variants(repeat: int) -> dict:
    print()
    print("Flexible joints, floating base, wheeled mobile robots: the sample robots, every "
          "parameter symbolic (pruned)")
    print(f"{'robot':<10} {'model':<28} {'equations':>9} {'mul':>6} {'add':>6} {'func':>5} "
          f"{'time [s]':>9} {'cpu [s]':>8}")
    rows = {}
    for robot_name, label, builder in VARIANTS:
        robot = sm.robots.load(robot_name)
        wall, cpu, model = timed_cpu(_builder(builder), robot, repeat)
        ops = model.ops()
        rows[(robot_name, builder)] = (ops, wall, cpu, len(model.equations))
        print(f"{robot_name:<10} {label:<28} {len(model.equations):>9} {ops.mul:>6} "
              f"{ops.add:>6} {ops.func:>5} {wall:>9.3f} {cpu:>8.3f}")
    return rows


def floating_chain(n: int) -> sm.Robot:
    """The n-link chain of table 2 on a floating base: link 0 and the base motion symbolic."""
    import sympy

    from symoro.robot import default_link

    robot = chain(n)
    names = ("WX WY WZ", "VX VY VZ", "WPX WPY WPZ", "VPX VPY VPZ", "G1 G2 G3")
    W0, V0, WP0, VP0, G = (tuple(sympy.Symbol(s, real=True) for s in group.split())
                           for group in names)
    return robot.replace(name=f"floating{n}", is_floating=True,
                         links=(default_link(0, wide=robot.wide), *robot.links),
                         W0=W0, V0=V0, WP0=WP0, VP0=VP0, G=G)


def table_floating_chains(sizes) -> list[dict]:
    print()
    print("Floating n-link chains: floating IDM and DDM (the fixed-base IDM for comparison)")
    print(f"{'n':>4} {'IDM mul':>8} {'IDM add':>8} {'mul/n':>6} {'[s]':>7} {'cpu':>6} "
          f"{'DDM mul':>8} {'DDM add':>8} {'mul/n':>6} {'[s]':>7} {'cpu':>6} "
          f"{'fixed IDM mul':>14}")
    rows = []
    for n in sizes:
        robot = floating_chain(n)
        w_idm, c_idm, idm = timed_cpu(sm.idm, robot)
        w_ddm, c_ddm, ddm = timed_cpu(sm.ddm, robot)
        fixed = sm.idm(chain(n)).ops()
        a, b = idm.ops(), ddm.ops()
        rows.append({"n": n, "idm": (w_idm, c_idm, a), "ddm": (w_ddm, c_ddm, b),
                     "fixed": fixed})
        print(f"{n:>4} {a.mul:>8} {a.add:>8} {a.mul / n:>6.1f} {w_idm:>7.3f} {c_idm:>6.3f} "
              f"{b.mul:>8} {b.add:>8} {b.mul / n:>6.1f} {w_ddm:>7.3f} {c_ddm:>6.3f} "
              f"{fixed.mul:>14}")
    if len(rows) >= 2:
        first, last = rows[0], rows[-1]
        k = last["n"] / first["n"]

        def total(op: sm.OpCount) -> int:
            return op.mul + op.add

        print(f"from n = {first['n']} to {last['n']} (x{k:.0f}): floating IDM ops x"
              f"{total(last['idm'][2]) / total(first['idm'][2]):.1f}, cpu x"
              f"{last['idm'][1] / first['idm'][1]:.1f}; floating DDM ops x"
              f"{total(last['ddm'][2]) / total(first['ddm'][2]):.1f}, cpu x"
              f"{last['ddm'][1] / first['ddm'][1]:.1f}")
    return rows


def table_lagrange(names) -> dict:
    print()
    print("Lagrange model (A, Christoffel C, Q) against Newton-Euler (every parameter "
          "symbolic)")
    print(f"{'robot':<10} {'n':>3} {'Lagrange mul':>13} {'add':>6} {'[s]':>7} "
          f"{'NE IDM mul':>11} {'add':>6} {'[s]':>7} {'A + H mul':>10} {'add':>6}")
    rows = {}
    for name in names:
        robot = sm.robots.load(name)
        w_lag, c_lag, lag = timed_cpu(sm.lagrange, robot)
        w_ne, c_ne, ne = timed_cpu(sm.idm, robot)
        a, h = sm.inertia_matrix(robot).ops(), sm.ccg(robot).ops()
        ol, on = lag.ops(), ne.ops()
        rows[name] = {"lagrange": (ol, w_lag, c_lag), "idm": (on, w_ne, c_ne),
                      "inm+ccg": a + h}
        print(f"{name:<10} {len(robot.moving_joints):>3} {ol.mul:>13} {ol.add:>6} "
              f"{w_lag:>7.3f} {on.mul:>11} {on.add:>6} {w_ne:>7.3f} {a.mul + h.mul:>10} "
              f"{a.add + h.add:>6}")
    return rows


def _cell(value: float | None, width: int, digits: int = 1) -> str:
    return f"{value:>{width}.{digits}f}" if value is not None else f"{'-':>{width}}"


def table_summary(counts: dict, speed: dict, calls: int, states: int, repeat: int) -> list:
    """One row per RX-90 model of this run: the IDM's numbers from tables 1 and 3, the fast
    DGM and the DDM generated and timed here by the same helpers."""
    robot = rx90_tip_wrench()
    idm_ops, idm_seconds, _, _ = counts["IDM (Newton-Euler)"]
    rows = [{"model": "IDM (Newton-Euler)", "generation": idm_seconds, "ops": idm_ops,
             "c": speed["c"], "c_batch": speed["c_batch"], "numpy": speed["numpy"],
             "cpp": speed["pinocchio_cpp"], "python": speed["pinocchio"]}]
    dgm_seconds, dgm = timed(sm.fast_dgm, robot, repeat)
    _, ddm_seconds, ddm, _ = counts["DDM (recursive)"]
    for label, seconds, model in (("fast DGM", dgm_seconds, dgm),
                                  ("DDM (recursive)", ddm_seconds, ddm)):
        rows.append({"model": label, "generation": seconds, "ops": model.ops(),
                     "c": c_loop(model, calls), "c_batch": c_batch(model, states),
                     "numpy": numpy_batch(model, states), "cpp": None, "python": None})
    print()
    print(f"Summary of this run: RX-90 (FS FV IA, wrench on link 6), generation best of "
          f"{repeat}, evaluation best of 3, batches of {states} states")
    print(f"{'model':<20} {'gen [s]':>8} {'mul':>5} {'add':>5} {'C ns/call':>10} "
          f"{'C batch ns/st':>14} {'NumPy ns/st':>12} {'C++ rnea ns':>12} "
          f"{'pin.rnea ns':>12} {'C/C++':>6} {'batch/C++':>10}")
    for r in rows:
        cpp = r["cpp"]
        r["c_over_cpp"] = r["c"] / cpp if r["c"] and cpp else None
        r["batch_over_cpp"] = r["c_batch"] / cpp if r["c_batch"] and cpp else None
        print(f"{r['model']:<20} {r['generation']:>8.3f} {r['ops'].mul:>5} {r['ops'].add:>5} "
              f"{_cell(r['c'], 10)} {_cell(r['c_batch'], 14)} {_cell(r['numpy'], 12)} "
              f"{_cell(cpp, 12)} {_cell(r['python'], 12)} {_cell(r['c_over_cpp'], 6, 2)} "
              f"{_cell(r['batch_over_cpp'], 10, 2)}")
    print("C ns/call: the generated C, -O2, in a C loop; batch: Model.compile() over "
          f"{states} states at once, per state; C++ rnea and pin.rnea (Python loop): "
          "Pinocchio on the numeric RX-90, the IDM only")
    return rows


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="small sizes, few calls")
    args = parser.parse_args(argv)
    counts = table_counts(repeat=1 if args.quick else 3)
    sizes = (6, 12) if args.quick else (6, 12, 24, 48, 96)
    chains = table_chains(sizes)
    idm = counts["IDM (Newton-Euler)"][2]
    calls, states = (20_000, 1_000) if args.quick else (2_000_000, 10_000)
    speed = table_speed(idm, calls=calls, states=states)
    variants = table_variants(repeat=1 if args.quick else 3)
    floating = table_floating_chains((6, 12) if args.quick else (6, 12, 24, 48))
    lagrange = table_lagrange(("planar2r",) if args.quick else ("planar2r", "stanford",
                                                                  "rx90"))
    summary = table_summary(counts, speed, calls, states, repeat=1 if args.quick else 3)
    return {"counts": counts, "chains": chains, "speed": speed, "variants": variants,
            "floating_chains": floating, "lagrange": lagrange, "summary": summary}


if __name__ == "__main__":
    main()
