"""`make lab`, the README's first command, serves the tutorials — also as root (issue 19).

Jupyter refuses to start as root without ``--allow-root``; Docker images, Colab and many lab
machines run as root, where `make lab` used to exit with status 2.  `make lab` uses the
student install (``.venv-student``: the ``notebook`` extra only), which it builds the first
time: the test waits for the install too.
"""

import os
import shutil
import signal
import socket
import subprocess
import tempfile
import time
import urllib.request
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
pytestmark = pytest.mark.skipif(shutil.which("make") is None, reason="needs make")


def _env() -> dict[str, str]:
    # run as a user would, not as a sub-make of `make test` (which prints "Entering directory")
    return {k: v for k, v in os.environ.items() if k not in ("MAKEFLAGS", "MAKELEVEL", "MFLAGS")}


def _dry_run() -> str:
    done = subprocess.run(["make", "--no-print-directory", "-n", "lab", "LAB_ARGS=--no-browser"],
                          cwd=ROOT, capture_output=True, text=True, check=True, env=_env())
    return next(line for line in done.stdout.splitlines() if "jupyter lab" in line)


def test_the_lab_command_allows_root_exactly_when_it_runs_as_root():
    command = _dry_run()
    assert ".venv-student/bin/jupyter lab notebooks/" in command
    assert command.endswith("--no-browser")
    assert ("--allow-root" in command) == (os.geteuid() == 0)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _serves(cwd: Path, prefix: list[str] = (), env: dict[str, str] | None = None) -> float:
    """Run ``make lab`` in ``cwd`` until JupyterLab lists the notebooks; the seconds it took
    (the student install included, when it is not there yet)."""
    port = _free_port()
    args = (f"LAB_ARGS=--no-browser --port={port} --ip=127.0.0.1 "
            "--IdentityProvider.token= --ServerApp.password=")
    start = time.monotonic()
    process = subprocess.Popen([*prefix, "make", "--no-print-directory", "lab", args], cwd=cwd,
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                               start_new_session=True, env=env or _env())
    try:
        listing = None
        deadline = time.monotonic() + 900      # the student install, then the server
        while time.monotonic() < deadline and process.poll() is None:
            try:
                url = f"http://127.0.0.1:{port}/api/contents"
                with urllib.request.urlopen(url, timeout=5) as response:
                    listing = response.read().decode("utf-8")
                break
            except OSError:
                time.sleep(0.5)
        output = b"" if process.poll() is None else process.stdout.read()
        assert listing is not None, f"make lab did not serve (status {process.poll()}): " \
                                    f"{output.decode(errors='replace')[-2000:]}"
        assert "00_" in listing and ".ipynb" in listing
        return time.monotonic() - start
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGTERM)
            try:
                process.wait(timeout=20)
            except subprocess.TimeoutExpired:
                os.killpg(process.pid, signal.SIGKILL)
        process.stdout.close()


def test_make_lab_serves_the_notebooks():
    print(f"make lab served the notebooks after {_serves(ROOT):.0f} s")


@pytest.mark.skipif(os.geteuid() != 0 or shutil.which("runuser") is None
                    or shutil.which("git") is None,
                    reason="needs root (to run as another user), runuser and git")
def test_make_lab_on_a_fresh_clone_as_a_normal_user():
    """A clone of this repository owned by ``nobody``: make lab builds its student install
    and serves the notebooks without root's rights (and without --allow-root)."""
    base = Path(tempfile.mkdtemp(prefix="symoro-lab-"))   # not under root's 0700 tmp
    try:
        clone, home = base / "clone", base / "home"
        subprocess.run(["git", "clone", "--quiet", str(ROOT), str(clone)], check=True)
        home.mkdir()
        subprocess.run(["chown", "-R", "nobody:nogroup", str(base)], check=True)
        base.chmod(0o755)
        env = {**_env(), "HOME": str(home)}
        # runuser gives the user its own HOME (/nonexistent for nobody): pass this one on
        took = _serves(clone, ["runuser", "-u", "nobody", "--", "env", f"HOME={home}"], env)
        print(f"fresh clone to a served notebook, as nobody: {took:.0f} s")
        assert (clone / ".venv-student" / ".installed").exists()
    finally:
        shutil.rmtree(base, ignore_errors=True)
