"""The first cells of every tutorial: "Open in Colab" / Binder badges and the install cell.

Both are built from the repository URL written once, in ``pyproject.toml``
(``[project.urls]``: ``Repository``, else ``Source``, else ``Homepage``).  No URL, no badge:
the badge cell is then left out, and the install cell installs ``symoro[notebook]`` from the
package index instead of from the repository.  A GitHub repository gets both badges; any
other URL only the install from it.

:func:`update_notebooks` (run by ``make notebooks``) writes these cells at the top of each
``NN_name.ipynb``, marked with the cell tags ``symoro-badges`` and ``symoro-setup`` so that
they are replaced, not added again, and moves nothing else.  The install cell does nothing
where symoro imports (``make lab``, a course's own environment): it installs only in a
kernel without it (Colab, a fresh Binder or JupyterHub image).

Examples
--------
>>> url = "https://github.com/example/symoro"
>>> print(badges(url, "notebooks/00_quickstart.ipynb").splitlines()[0])  # doctest: +ELLIPSIS
[![Open In Colab](https://colab.research.google.com/assets/colab-badge.svg)](https://colab.research.google.com/github/example/symoro/blob/main/notebooks/00_quickstart.ipynb)...
>>> "git+https://github.com/example/symoro" in setup_source(url)
True
>>> badges(None, "notebooks/00_quickstart.ipynb") is None
True
"""

from __future__ import annotations

import re
import tomllib
from pathlib import Path
from typing import Any

import nbformat

from symoro.notebook.course import assignments

__all__ = ["BADGES_TAG", "SETUP_TAG", "repository_url", "badges", "setup_source",
           "update_notebook", "update_notebooks"]

BADGES_TAG = "symoro-badges"
SETUP_TAG = "symoro-setup"
_GITHUB = re.compile(r"^https://github\.com/([\w.-]+)/([\w.-]+?)(?:\.git)?/?$")


def repository_url(pyproject: Path) -> str | None:
    """The repository's URL from ``[project.urls]``, or None when it names none."""
    with Path(pyproject).open("rb") as stream:
        urls = tomllib.load(stream).get("project", {}).get("urls", {})
    for key in ("Repository", "Source", "Homepage"):
        if urls.get(key):
            return str(urls[key])
    return None


def badges(url: str | None, path: str, branch: str = "main") -> str | None:
    """The badges' Markdown for the notebook at ``path`` in the repository, or None (no URL,
    or not a GitHub repository: Colab and Binder open GitHub repositories)."""
    match = _GITHUB.match(url or "")
    if match is None:
        return None
    owner, name = match.groups()
    colab = f"https://colab.research.google.com/github/{owner}/{name}/blob/{branch}/{path}"
    binder = f"https://mybinder.org/v2/gh/{owner}/{name}/{branch}?labpath={path}"
    return (f"[![Open In Colab](https://colab.research.google.com/assets/colab-badge.svg)]"
            f"({colab})\n[![Binder](https://mybinder.org/badge_logo.svg)]({binder})")


def setup_source(url: str | None) -> str:
    """The install cell: symoro with the notebook extra, where the kernel lacks it."""
    target = f"symoro[notebook] @ git+{url}" if url else "symoro[notebook]"
    return ("# Colab, Binder or a kernel without symoro: install it first (it does nothing "
            "where\n# symoro is already installed, e.g. with `make lab`).\n"
            "import importlib.util\nimport subprocess\nimport sys\n\n"
            'if importlib.util.find_spec("symoro") is None:\n'
            f'    subprocess.run([sys.executable, "-m", "pip", "install", "--quiet", '
            f'"{target}"],\n                   check=True)')


def _tagged(cell: Any, tag: str) -> bool:
    return tag in cell.get("metadata", {}).get("tags", [])


def update_notebook(notebook: Any, url: str | None, path: str) -> bool:
    """Put the badge cell (if any) and the install cell first; True if anything changed."""
    before = [(c.cell_type, c.source) for c in notebook.cells]
    cells = [c for c in notebook.cells if not (_tagged(c, BADGES_TAG) or _tagged(c, SETUP_TAG))]
    # the same cells keep their ids
    kept = {c.source: c for c in notebook.cells if c not in cells}
    top = []
    markdown = badges(url, path)
    if markdown is not None:
        top.append(kept.get(markdown) or nbformat.v4.new_markdown_cell(
            markdown, metadata={"tags": [BADGES_TAG]}))
    source = setup_source(url)
    top.append(kept.get(source) or nbformat.v4.new_code_cell(
        source, metadata={"tags": [SETUP_TAG]}))
    # after the title cell: the notebook opens with what it teaches
    notebook.cells = cells[:1] + top + cells[1:]
    return [(c.cell_type, c.source) for c in notebook.cells] != before


def update_notebooks(notebooks: Path, pyproject: Path) -> list[Path]:
    """Update every ``NN_name.ipynb`` of ``notebooks``; returns the files changed."""
    url = repository_url(pyproject)
    root = Path(pyproject).resolve().parent
    changed = []
    for file in assignments(notebooks):
        notebook = nbformat.read(file, as_version=4)
        if update_notebook(notebook, url, file.resolve().relative_to(root).as_posix()):
            nbformat.write(notebook, file)
            changed.append(file)
    return changed


if __name__ == "__main__":
    for changed_file in update_notebooks(Path("notebooks"), Path("pyproject.toml")):
        print(f"updated {changed_file}")
