"""The dynamics benchmark runs (quick mode) and reports the numbers it is about."""

from __future__ import annotations

import importlib.util
from pathlib import Path

BENCH = Path(__file__).resolve().parents[2] / "benchmarks" / "bench_dynamics.py"


def test_benchmark_runs_quick(capsys):
    spec = importlib.util.spec_from_file_location("bench_dynamics", BENCH)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    result = module.main(["--quick"])
    out = capsys.readouterr().out
    assert "OpenSYMORO RX-90 IDM" in out and "ns/call" in out
    ops = result["counts"]["IDM (Newton-Euler)"][0]
    assert ops.mul < 349                       # fewer multiplications than OpenSYMORO
    assert [row["n"] for row in result["chains"]] == [6, 12]
    assert result["speed"]["numpy"] > 0
    assert "Floating n-link chains" in out and "Lagrange model" in out
    variants = result["variants"]
    assert {name for name, _ in variants} == {"highspeed", "satellite", "biped", "mobile",
                                              "mobilearm"}
    assert all(ops.mul > 0 for ops, *_ in variants.values())
    assert [row["n"] for row in result["floating_chains"]] == [6, 12]
    assert "Summary of this run" in out
    summary = result["summary"]
    assert [row["model"] for row in summary] == ["IDM (Newton-Euler)", "fast DGM",
                                                 "DDM (recursive)"]
    assert summary[0]["ops"] == ops and all(row["numpy"] > 0 for row in summary)
