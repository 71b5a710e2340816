"""The release works as shipped: the wheel, installed alone in a fresh environment, runs the tour.

The wheel is built from this tree (``python -m build --wheel``), installed with its base
dependencies only (no extras) into a new virtual environment that does not see this
environment's packages, and the README's blocks marked ``<!-- tour: base install -->`` run
with that environment's Python from a directory outside the repository.  This catches
package data left out of the wheel, a dependency missing from ``pyproject.toml`` and a
README that needs more than the base install.  It needs the package index (or pip's cache).
"""

import re
import sys
import tomllib
from pathlib import Path

from tests.venvs import fresh_venv, isolated_env, run

ROOT = Path(__file__).resolve().parents[1]
MARK = "<!-- tour: base install -->"


def tour_blocks() -> list[str]:
    """The Python blocks of the README that follow the base-install mark."""
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    return re.findall(re.escape(MARK) + r"\s*```python\n(.*?)```", text, flags=re.S)


def test_the_readme_marks_a_tour() -> None:
    blocks = tour_blocks()
    assert len(blocks) >= 2, f"the README has {len(blocks)} blocks marked {MARK}"
    assert "import symoro as sm" in blocks[0]


def test_wheel_in_a_fresh_venv_runs_the_tour(tmp_path: Path) -> None:
    env = isolated_env()

    wheels = tmp_path / "wheels"
    run([sys.executable, "-m", "build", "--wheel", "--outdir", str(wheels), str(ROOT)],
         cwd=ROOT, env=env)
    (wheel,) = wheels.glob("symoro-*.whl")

    venv = tmp_path / "venv"
    python = fresh_venv(venv, env)
    run([str(python), "-m", "pip", "install", "--quiet", str(wheel)], cwd=tmp_path, env=env)

    work = tmp_path / "work"  # outside the repository: the installed package is imported
    work.mkdir()
    script = work / "tour.py"
    script.write_text("\n".join(tour_blocks()) + "\n"
                      "import symoro\n"
                      "print('SYMORO_FILE', symoro.__file__)\n"
                      "print('SYMORO_VERSION', symoro.__version__)\n", encoding="utf-8")
    out = run([str(python), str(script)], cwd=work, env=env)

    found = dict(line.split(" ", 1) for line in out.splitlines()
                 if line.startswith(("SYMORO_FILE ", "SYMORO_VERSION ")))
    assert Path(found["SYMORO_FILE"]).resolve().is_relative_to(venv.resolve()), found
    with (ROOT / "pyproject.toml").open("rb") as stream:
        version = tomllib.load(stream)["project"]["version"]
    assert found["SYMORO_VERSION"] == version
    assert (work / "copy.par").exists()
