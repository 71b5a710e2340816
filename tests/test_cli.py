"""The ``symoro`` command, through ``main([...])`` and once as the installed script."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import symoro as sm
from symoro import cli, models


def run(argv, capsys):
    status = cli.main(argv)
    out, err = capsys.readouterr()
    return status, out, err


def test_list_names_models_and_samples(capsys):
    status, out, err = run(["list"], capsys)
    assert status == 0 and err == ""
    lines = out.splitlines()
    listed = lines[1:lines.index("Sample robots:")]
    # the models of the registry, in its order, each with its description: no second list
    assert [line.split()[0] for line in listed] == list(models.MODELS)
    for line, spec in zip(listed, models.MODELS.values(), strict=True):
        assert line.endswith(spec.description)
    assert "not available" not in out
    assert lines[-1].strip() == ", ".join(sm.robots.names())


@pytest.mark.parametrize("lang", tuple(models.LANGUAGES))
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


#: A sample robot for each model, the first of these it applies to (the inverse Jacobian
#: needs a square one).
_SAMPLES = ("planar2r", "sr400", "highspeed", "satellite", "mobile")
_SAMPLE_OF = {"ijac": "rx90"}


def _sample(spec):
    name = _SAMPLE_OF.get(spec.name) or next(
        n for n in _SAMPLES if spec.applies(sm.robots.load(n)))
    return name


@pytest.mark.parametrize("key", list(models.MODELS))
def test_the_command_works_for_every_model(key, capsys):
    """Each model of the registry runs on a sample it applies to, and its listing is that of
    the function's model, named as the registry says."""
    spec = models.MODELS[key]
    robot = _sample(spec)
    status, out, err = run([key, robot], capsys)
    assert status == 0, (key, err)
    built = cli.build_model(key, sm.robots.load(robot))
    if spec.returns_model:
        assert built.name == spec.model_name
        assert out == built.pruned().to_text()
        assert out.rstrip().splitlines()[-1].startswith("Number of operations:")
    else:
        assert out == built.to_text() + ("" if built.to_text().endswith("\n") else "\n")


@pytest.mark.parametrize("argv, message", [
    (["fgm", "nosuchrobot"], "unknown robot 'nosuchrobot'"),
    (["fgm", "missing.par"], "missing.par: no such file"),
    (["xyz", "rx90"], "unknown model 'xyz' (models: trm, fgm,"),
    (["xyz", "nosuchrobot"], "unknown model 'xyz'"),
    (["base", "rx90", "--lang", "c"], "base prints as text or latex, not c"),
    (["base", "rx90", "--cse"], "--cse and --no-prune apply to models"),
    (["base", "satellite"], "floating base"),
    (["base", "rx90", "--base-params"], "--base-params applies to dynamic models"),
    (["idm", "broken.urdf"], "broken.urdf: no such file"),
    (["fgm"], "which robot?"),
    (["trm", "rx90", "--frames", "0", "9"], "frame j = 9 does not exist"),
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


def test_registry_is_the_command_s_table():
    assert cli.MODELS is models.MODELS
    with pytest.raises(cli.CliError, match="unknown model 'zzz'"):
        cli.build_model("zzz", sm.robots.load("planar2r"))


def test_dim_in_standard_and_base_parameters(capsys):
    robot = sm.robots.load("planar2r")
    status, out, err = run(["dim", "planar2r"], capsys)
    standard = sm.dim(robot, base=False).pruned()
    assert status == 0 and out == standard.to_text()
    assert err.strip() == f"dim of Planar2R: {len(standard)} equations, {standard.ops()}"
    status, out, _ = run(["dim", "planar2r", "--base-params", "--lang", "python"], capsys)
    base = sm.dim(robot, base=True).pruned()
    assert status == 0 and out == base.to_python()
    assert base.result.shape[1] < standard.result.shape[1]  # fewer columns: grouped


def test_base_parameters_table_and_par_round_trip(tmp_path, capsys):
    robot = sm.robots.load("rx90")
    base = sm.base_parameters(robot)
    status, out, err = run(["base", "rx90"], capsys)
    assert status == 0 and out.rstrip("\n") == base.to_text().rstrip("\n")
    assert err.strip() == f"base of RX90: {len(base.parameters)} base parameters"
    assert "XXR2" in out
    status, out, _ = run(["base", "rx90", "--lang", "latex"], capsys)
    assert status == 0 and out.rstrip("\n") == base.to_latex().rstrip("\n")
    target = tmp_path / "rx90base.par"
    status, out, err = run(["base", "rx90", "-o", str(target)], capsys)
    assert status == 0 and out == "" and f"written to {target}" in err
    back = sm.load_par(target)  # the robot of base parameters, read back unchanged
    assert back == base.robot and str(back.link(2).XX) == "XXR2"
    listing = tmp_path / "rx90base.txt"  # any other file: the listing
    assert run(["base", "rx90", "-o", str(listing)], capsys)[0] == 0
    assert listing.read_text().rstrip("\n") == base.to_text().rstrip("\n")


@pytest.mark.parametrize("key", ["idm", "inm"])
def test_base_params_option(key, capsys):
    robot = sm.robots.load("planar2r")
    status, out, _ = run([key, "planar2r", "--base-params"], capsys)
    assert status == 0
    expected = (sm.idm(robot, base=True) if key == "idm"
                else sm.inertia_matrix(sm.base_parameters(robot).robot))
    assert out == expected.pruned().to_text()
    assert "ZZR1" in out and out != run([key, "planar2r"], capsys)[1]


_URDF = """<?xml version="1.0"?>
<robot name="tiny">
  <link name="base"/>
  <link name="l1"><inertial><mass value="1"/><origin xyz="0.1 0 0"/>
    <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l2"><inertial><mass value="0.5"/><origin xyz="0.1 0 0"/>
    <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.2"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.3 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
</robot>
"""


def test_urdf_robot(tmp_path, capsys):
    path = tmp_path / "tiny.urdf"
    path.write_text(_URDF)
    robot = sm.load_urdf(path)
    status, out, err = run(["fgm", str(path)], capsys)
    assert status == 0 and out == sm.fast_dgm(robot).pruned().to_text()
    assert err.startswith(f"fgm of {robot.name}: ")
    status, out, _ = run(["idm", str(path), "--lang", "c"], capsys)
    assert status == 0 and out == sm.idm(robot).pruned().to_c()
    path.write_text(_URDF.replace('type="revolute"', 'type="helical"', 1))
    status, out, err = run(["fgm", str(path)], capsys)
    assert status == 2 and out == "" and err.count("\n") == 1 and "helical" in err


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


def _sample_for(spec):
    """A sample robot the model applies to (the registry's ``applies``)."""
    for name in sm.robots.names():
        if spec.applies(sm.robots.load(name)):
            return name
    raise AssertionError(f"no sample robot for {spec.name}")


def _wrong_frames(spec):
    """--frames that the model cannot take, from the registry's ``call``: too many or too
    few values, and a frame the robot does not have."""
    if spec.call == "robot":
        return [["1"], ["1", "2"]]
    if spec.call == "two_frames":
        return [["1"], ["0", "1", "2"], ["0", "99"], ["-5", "1"]]
    if spec.call == "optional_frames":
        taken = len(cli._frame_parameters(spec.resolve()))
        return [[str(k) for k in range(1, taken + 2)],
                [str(k) for k in range(1, taken + 5)], ["99"], ["-1"], ["-5"]]
    return [["99"], ["1", "99"], ["-5"]]  # frame_list: any number of frames, each one must exist


@pytest.mark.parametrize("spec", list(models.MODELS.values()), ids=list(models.MODELS))
def test_wrong_frames_are_one_line_and_exit_2_for_every_model(spec, capsys):
    robot = _sample_for(spec)
    for frames in _wrong_frames(spec):
        status, out, err = run([spec.name, robot, "--frames", *frames], capsys)
        assert status == 2, (spec.name, frames, err)
        assert out == ""
        assert err.startswith("symoro: error: ") and err.count("\n") == 1, err
        assert "Traceback" not in err


def test_jac_and_det_name_the_frames_they_take(capsys):
    for model in ("jac", "det", "ijac"):
        status, _, err = run([model, "rx90", "--frames", "1", "2", "3", "4"], capsys)
        assert status == 2
        assert "--frames takes at most 3 frames N I J for this model, got 4" in err
    status, _, err = run(["jpqp", "rx90", "--frames", "1", "2", "3"], capsys)
    assert status == 2 and "at most 2 frames N I" in err
