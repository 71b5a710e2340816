"""A student's install runs the course: ipywidgets 7.7 (what Colab ships), no meshcat, no
Pinocchio and no C compiler (issue 19, item 4).

A fresh virtual environment gets symoro (built from this tree) with only what running the
notebooks needs — ipywidgets 7.7.1, matplotlib, ipykernel, and nbval to run them — and none of
the developer install (no meshcat, Pinocchio, Playwright, ruff, mypy).  With a PATH that
holds nothing but that environment (so no gcc), the notebook layer imports and notebooks 00,
01, 03, 05 (whose models fall back from C to NumPy with one line) and 07, copied outside
the repository, run under nbval without an error in any cell
(``--nbval-lax``: their saved outputs show the 3-D scenes that meshcat draws, which this
install replaces by the picture of the frames and a one-line note; 03's comparison with
Pinocchio says it is skipped); 06, which needs Pinocchio and example-robot-data throughout,
stops at its first cell with one line saying what to install.  It needs the package index
(or pip's cache).
"""

import json
import shutil
import subprocess
from pathlib import Path

from tests.venvs import fresh_venv, isolated_env, run

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = ["00_quickstart.ipynb", "01_describe_a_robot.ipynb", "03_dynamics.ipynb",
             "05_flexible_floating_mobile.ipynb", "07_build_your_robot.ipynb"]
STUDENT = ["ipywidgets==7.7.1", "matplotlib", "ipykernel", "nbval"]


def test_notebooks_run_with_ipywidgets_7_without_meshcat_pinocchio_or_gcc(tmp_path: Path):
    env = isolated_env()
    venv = tmp_path / "venv"
    python = fresh_venv(venv, env)
    run([str(python), "-m", "pip", "install", "--quiet", str(ROOT), *STUDENT],
         cwd=tmp_path, env=env)

    student = {**env, "PATH": str(venv / "bin"), "HOME": str(tmp_path)}
    work = tmp_path / "work"               # outside the repository: the installed symoro
    work.mkdir()
    for name in NOTEBOOKS:
        shutil.copyfile(ROOT / "notebooks" / name, work / name)
    probe = ("import importlib.util, shutil, ipywidgets\n"
             "print(ipywidgets.__version__, shutil.which('gcc'), shutil.which('cc'),\n"
             "      [m for m in ('meshcat', 'pinocchio', 'playwright', 'mypy')\n"
             "       if importlib.util.find_spec(m)])\n"
             "from symoro.notebook import ModelMenu, RobotEditor, RobotViewer, check\n"
             "import symoro\n"
             "print(symoro.__file__)\n"
             "shown = RobotViewer(symoro.robots.load('rx90'), symoro.robots.values('rx90'))\n"
             "print(shown.render_static().data.rsplit('<em>', 1)[1])\n")
    out = run([str(python), "-c", probe], cwd=work, env=student).splitlines()
    assert out[0] == "7.7.1 None None []", out
    assert Path(out[1]).resolve().is_relative_to(venv.resolve()), out
    assert out[2].startswith("the 3-D view needs meshcat"), out
    report = run([str(python), "-m", "pytest", "--nbval-lax", "--nbval-current-env",
                   "-p", "no:cacheprovider", "-q", *NOTEBOOKS], cwd=work, env=student)
    assert " passed" in report and "failed" not in report, report[-2000:]

    # 06 needs Pinocchio and example-robot-data from its start: it stops there, saying so
    first = next(c for c in json.loads((ROOT / "notebooks" / "06_urdf_to_mdh.ipynb")
                                       .read_text(encoding="utf-8"))["cells"]
                 if "def installed(" in "".join(c["source"]))
    (work / "first_cell.py").write_text("".join(first["source"]), encoding="utf-8")
    done = subprocess.run([str(python), "first_cell.py"], cwd=work, env=student,
                          capture_output=True, text=True, timeout=120)
    assert done.returncode != 0 and done.stderr.strip() == (
        "This notebook needs pin and example-robot-data, which the student install leaves "
        'out: pip install pin "symoro[robots]"'), done.stderr[-2000:]
