"""Every script in examples/ runs (examples that nothing runs drift)."""

import filecmp
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
SCRIPTS = sorted(p for p in EXAMPLES.glob("*.py") if p.name != "generate_sample_robots.py")


@pytest.mark.parametrize("script", SCRIPTS, ids=lambda p: p.name)
def test_example_runs(script: Path, tmp_path: Path) -> None:
    done = subprocess.run([sys.executable, str(script)], cwd=tmp_path, capture_output=True,
                          text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-2000:]
    assert done.stdout.strip(), f"{script.name} printed nothing"


def test_sample_robots_are_reproducible(tmp_path: Path) -> None:
    script = EXAMPLES / "generate_sample_robots.py"
    done = subprocess.run([sys.executable, str(script), str(tmp_path)], capture_output=True,
                          text=True, timeout=120)
    assert done.returncode == 0, done.stderr[-2000:]
    shipped = Path(__file__).resolve().parents[1] / "symoro" / "robots"
    generated = sorted(p.name for p in tmp_path.iterdir())
    assert len(generated) >= 16
    for name in generated:
        assert filecmp.cmp(tmp_path / name, shipped / name, shallow=False), name
