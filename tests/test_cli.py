"""The ``symoro`` command, through ``main([...])`` and once as the installed script."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import symoro as sm
from symoro import cli


def run(argv, capsys):
    status = cli.main(argv)
    out, err = capsys.readouterr()
    return status, out, err


def test_list_names_models_and_samples(capsys):
    status, out, err = run(["list"], capsys)
    assert status == 0 and err == ""
    for key in ("trm", "fgm", "dgm", "idm", "jac"):
        assert f"  {key} " in out
    assert "Sample robots:" in out and "rx90" in out and "planar2r" in out
    unavailable = [k for k, e in cli.MODELS.items() if not callable(getattr(sm, e.function,
                                                                           None))]
    for key in unavailable:
        assert any(line.split()[0] == key and line.endswith("(not available yet)")
                   for line in out.splitlines() if line.startswith("  ")), key


@pytest.mark.parametrize("lang", cli.LANGUAGES)
def test_every_language_and_the_operation_count_on_stderr(lang, capsys):
    status, out, err = run(["fgm", "rx90", "--lang", lang], capsys)
    model = sm.fast_dgm(sm.robots.load("rx90")).pruned()
    assert status == 0
    assert out == getattr(model, f"to_{lang}")() + ("" if lang != "latex" else "\n")
    assert err.strip() == f"fgm of RX90: {len(model)} equations, {model.ops()}"


def test_frames_output_file_and_par_path(tmp_path, capsys):
    robot = sm.robots.load("stanford")
    par = tmp_path / "robot.par"
    sm.save_par(robot, par)
    target = tmp_path / "t.c"
    status, out, err = run(["trm", str(par), "--frames", "2", "5", "--lang", "c",
                            "--name", "t25", "-o", str(target)], capsys)
    assert status == 0 and out == ""
    assert f"written to {target}" in err
    code = target.read_text()
    assert "void t25(const double in[" in code
    assert code == sm.transform(sm.load_par(par), 2, 5).pruned().to_c(name="t25")


def test_defaults_prune_and_cse(capsys):
    robot = sm.robots.load("rx90")
    _, out, _ = run(["trm", "rx90"], capsys)
    assert out == sm.transform(robot, 0, 6).pruned().to_text()
    _, out, _ = run(["dgm", "rx90", "--frames", "3", "--no-prune"], capsys)
    assert out == sm.dgm(robot, [3]).to_text()
    _, out, err = run(["trm", "rx90", "--cse"], capsys)
    reduced = sm.transform(robot, 0, 6).pruned().cse()
    assert out == reduced.to_text() and "CSE1 = " in out
    assert str(reduced.ops()) in err


def test_the_command_works_for_every_available_model(capsys):
    """Each registered model whose function exists runs on a sample (planar2r, or SR400
    for the models of closed loops)."""
    for key, entry in cli.MODELS.items():
        if not callable(getattr(sm, entry.function, None)):
            continue
        robot = "sr400" if key in ("ckel", "cgel") else "planar2r"
        status, out, err = run([key, robot], capsys)
        assert status == 0, (key, err)
        assert out.rstrip().splitlines()[-1].startswith("Number of operations:")


@pytest.mark.parametrize("argv, message", [
    (["fgm", "nosuchrobot"], "unknown robot 'nosuchrobot'"),
    (["fgm", "missing.par"], "missing.par: no such file"),
    (["xyz", "rx90"], "unknown model 'xyz'"),
    (["fgm"], "which robot?"),
    (["trm", "rx90", "--frames", "0", "9"], "frame 9 does not exist"),
    (["trm", "rx90", "--frames", "1"], "--frames takes two frames"),
    (["fgm", "rx90", "--base-params"], "--base-params applies to dynamic models"),
    (["fgm", "rx90", "--lang", "latex", "--name", "f"], "--name applies to"),
    (["list", "rx90"], "takes no robot"),
    (["fgm", "rx90", "--lang", "c", "--name", "my-f"], "--name must be an identifier"),
])
def test_user_errors_are_one_line_with_status_2(argv, message, capsys):
    status, out, err = run(argv, capsys)
    assert status == 2 and out == ""
    assert err.count("\n") == 1 and err.startswith("symoro: error: "), err
    assert message in err
    assert "Traceback" not in err


def test_missing_models_are_reported_as_not_available(capsys, monkeypatch):
    monkeypatch.setitem(cli.MODELS, "zzz", cli.ModelEntry("no_such_function", "a future"))
    status, _, err = run(["zzz", "rx90"], capsys)
    assert status == 2 and err.strip() == "symoro: error: model 'zzz' is not available yet"


def test_bad_par_file_is_one_line(tmp_path, capsys):
    bad = tmp_path / "bad.par"
    bad.write_text("NL = 2\nNJ = 2\nant = {0,1}\nsigma = {0,7}\n")
    status, _, err = run(["fgm", str(bad)], capsys)
    assert status == 2 and err.count("\n") == 1 and "bad.par" in err


def test_unwritable_output_is_one_line(tmp_path, capsys):
    status, _, err = run(["fgm", "planar2r", "-o", str(tmp_path / "no" / "dir" / "f.txt")],
                         capsys)
    assert status == 2 and err.count("\n") == 1 and "cannot write" in err


def test_argparse_usage_errors_give_status_2(capsys):
    status, _, err = run(["fgm", "rx90", "--lang", "fortran"], capsys)
    assert status == 2 and "invalid choice" in err
    assert cli.main(["--help"]) == 0
    capsys.readouterr()


def test_installed_script(tmp_path):
    script = Path(sys.executable).parent / "symoro"
    if not script.exists():
        pytest.skip("the console script is not installed (pip install -e .)")
    done = subprocess.run([str(script), "fgm", "planar2r", "--lang", "python", "-o",
                           str(tmp_path / "fgm.py")], capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 0, done.stderr
    model = sm.fast_dgm(sm.robots.load("planar2r")).pruned()
    assert done.stderr.strip() == (f"fgm of {model.robot.name}: {len(model)} equations, "
                                   f"{model.ops()}; written to {tmp_path / 'fgm.py'}")
    assert (tmp_path / "fgm.py").read_text() == model.to_python()
    failed = subprocess.run([str(script), "idm", "nosuch"], capture_output=True, text=True,
                            timeout=120)
    assert failed.returncode == 2 and failed.stderr.count("\n") == 1
    assert "Traceback" not in failed.stderr
    np.testing.assert_equal(failed.stdout, "")
