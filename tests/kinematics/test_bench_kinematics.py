"""The kinematics benchmark runs (its numbers are not asserted: it is not a timed test)."""

import importlib.util
from pathlib import Path

BENCH = Path(__file__).resolve().parents[2] / "benchmarks" / "bench_kinematics.py"


def test_benchmark_prints_its_table(capsys):
    spec = importlib.util.spec_from_file_location("bench_kinematics", BENCH)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    module.main(["--quick"])
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].split() == ["robot", "model", "time", "(s)", "eqs", "mul", "add", "func"]
    assert any(line.startswith("rx90") and "igm (paul)" in line for line in lines)
