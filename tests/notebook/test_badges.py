"""The first cells of the tutorials (Colab and Binder badges, the install cell) and the Binder
configuration (issue 19, item 4)."""

from __future__ import annotations

import os
import shutil
import tomllib
from pathlib import Path

import pytest

nbformat = pytest.importorskip("nbformat")

from symoro.notebook.badges import (  # noqa: E402
    BADGES_TAG,
    SETUP_TAG,
    repository_url,
    update_notebook,
    update_notebooks,
)

ROOT = Path(__file__).resolve().parents[2]


def _pyproject(tmp_path: Path, urls: str = "") -> Path:
    path = tmp_path / "pyproject.toml"
    path.write_text('[project]\nname = "symoro"\n' + (f"[project.urls]\n{urls}\n" if urls
                                                         else ""), encoding="utf-8")
    return path


def _tags(notebook) -> list[list[str]]:
    return [c.metadata.get("tags", []) for c in notebook.cells]


def test_a_github_url_gives_both_badges_and_the_install_from_it(tmp_path):
    pyproject = _pyproject(tmp_path, 'Repository = "https://github.com/someone/symoro"')
    assert repository_url(pyproject) == "https://github.com/someone/symoro"
    notebook = nbformat.read(ROOT / "notebooks" / "00_quickstart.ipynb", as_version=4)
    count = len(notebook.cells)
    assert update_notebook(notebook, repository_url(pyproject), "notebooks/00_quickstart.ipynb")
    title, badge, setup = notebook.cells[:3]
    assert title.source.startswith("# 00")
    assert _tags(notebook)[1:3] == [[BADGES_TAG], [SETUP_TAG]]
    assert ("https://colab.research.google.com/github/someone/symoro/blob/main/"
            "notebooks/00_quickstart.ipynb") in badge.source
    assert ("https://mybinder.org/v2/gh/someone/symoro/main?labpath="
            "notebooks/00_quickstart.ipynb") in badge.source
    assert '"symoro[notebook] @ git+https://github.com/someone/symoro"' in setup.source
    assert len(notebook.cells) == count + 1            # the shipped setup cell was replaced
    assert not update_notebook(notebook, repository_url(pyproject),
                               "notebooks/00_quickstart.ipynb")
    # the URL removed again: no badge, the install from the index
    assert update_notebook(notebook, None, "notebooks/00_quickstart.ipynb")
    assert [BADGES_TAG] not in _tags(notebook) and len(notebook.cells) == count
    assert '"symoro[notebook]"' in notebook.cells[1].source


def test_no_url_no_badge_and_another_host_only_the_install(tmp_path):
    assert repository_url(_pyproject(tmp_path)) is None
    notebook = nbformat.v4.new_notebook(cells=[nbformat.v4.new_markdown_cell("# 09 title"),
                                               nbformat.v4.new_code_cell("x = 1")])
    update_notebook(notebook, "https://gitlab.com/someone/symoro", "notebooks/09.ipynb")
    assert _tags(notebook) == [[], [SETUP_TAG], []]
    assert "git+https://gitlab.com/someone/symoro" in notebook.cells[1].source


def test_the_shipped_notebooks_have_the_cells_of_this_pyproject(tmp_path):
    """``make notebooks`` wrote them: updating copies changes nothing."""
    copies = tmp_path / "notebooks"
    shutil.copytree(ROOT / "notebooks", copies)
    shutil.copyfile(ROOT / "pyproject.toml", tmp_path / "pyproject.toml")
    assert update_notebooks(copies, tmp_path / "pyproject.toml") == []


def test_binder_installs_the_student_install_on_a_supported_python():
    post_build = ROOT / "binder" / "postBuild"
    assert os.access(post_build, os.X_OK)
    assert 'pip install --no-cache-dir -e ".[notebook]"' in post_build.read_text()
    runtime = (ROOT / "binder" / "runtime.txt").read_text().strip()
    with (ROOT / "pyproject.toml").open("rb") as stream:
        project = tomllib.load(stream)["project"]
    assert runtime.startswith("python-3.")
    assert int(runtime.split(".")[1]) >= int(project["requires-python"].split(".")[1])
    assert "notebook" in project["optional-dependencies"]
