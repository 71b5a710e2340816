"""Fresh virtual environments for the tests that install symoro as a user would (the wheel
alone, the student install): an environment that does not see this one, and commands run in
it that must succeed."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path


def isolated_env() -> dict[str, str]:
    """This process's environment without what would make a new venv see this one."""
    env = {key: value for key, value in os.environ.items()
           if key not in ("PYTHONPATH", "VIRTUAL_ENV", "PYTHONHOME")}
    env["PIP_DISABLE_PIP_VERSION_CHECK"] = "1"
    return env


def run(command: list[str], cwd: Path, env: dict[str, str], timeout: int = 900) -> str:
    """Run ``command``; its standard output, or an assertion naming the command and its
    output's end when it fails."""
    done = subprocess.run(command, cwd=cwd, env=env, capture_output=True, text=True,
                          timeout=timeout)
    assert done.returncode == 0, (f"{' '.join(command)} exited {done.returncode}:\n"
                                  f"{done.stdout[-4000:]}\n{done.stderr[-3000:]}")
    return done.stdout


def fresh_venv(path: Path, env: dict[str, str]) -> Path:
    """A new virtual environment at ``path``; its Python."""
    run([sys.executable, "-m", "venv", str(path)], cwd=path.parent, env=env)
    return path / "bin" / "python"
