"""Sphinx configuration of symoro's documentation (``make docs``).

The API pages are generated at the start of each build by ``_ext/apipages.py`` from the
layers of ``pyproject.toml`` (the import-linter contract ``layers``, the one place the layer
order is written); the tutorials are the saved notebooks, rendered by myst-nb and never
executed here (the test suite runs them under nbval).
"""

import sys
from importlib.metadata import version as _version
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "_ext"))

project = "symoro"
author = "the symoro contributors"
copyright = "2026, the symoro contributors"
release = _version("symoro")
version = release

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.mathjax",
    "numpydoc",
    "myst_nb",
    "apipages",
]
apipages_pyproject = str(HERE.parent / "pyproject.toml")
apipages_notebooks = str(HERE.parent / "notebooks")

exclude_patterns = ["_build", "Thumbs.db", ".DS_Store", "img", "**.ipynb_checkpoints"]
source_suffix = {".rst": "restructuredtext", ".ipynb": "myst-nb", ".md": "myst-nb"}

# autodoc: the signatures as written, members in source order.
autodoc_member_order = "bysource"
autodoc_typehints = "signature"

# Nitpicky (-n): every cross-reference must resolve.  The build is offline (no intersphinx
# inventories to download), so references into other packages' documentation are not
# checked; apipages resolves a symoro object named by its public alias or relative name.
nitpick_ignore_regex = [
    (r"py:.*", r"(sympy|sp|numpy|np|os|pathlib|typing|t|collections|ctypes|argparse|io|re"
               r"|matplotlib|ipywidgets|meshcat|pinocchio|defusedxml|xml|enum|dataclasses"
               r"|concurrent|subprocess|tempfile|types|traitlets)(\..*)?"),
]

# numpydoc: members are listed by autodoc's :members:, not by numpydoc's autosummary tables.
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False

# Notebooks: rendered from their saved outputs, never executed by the documentation build.
nb_execution_mode = "off"
nb_output_stderr = "show"

html_theme = "furo"
html_title = f"symoro {release}"
html_static_path: list[str] = []
