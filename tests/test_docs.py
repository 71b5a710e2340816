"""Every public name has a docstring with a runnable example (the API reference shows them).

The public names are those of ``symoro.__all__`` and of the ``__all__`` of each layer package
listed in ``pyproject.toml`` (the import-linter contract ``layers``; a package not on this
branch is skipped).  A function, a class or a module must have a numpydoc ``Examples`` section
with at least one ``>>>`` line; ``pytest --doctest-modules symoro`` runs them.  Data (a
constant, a table) is exempt: it has no docstring of its own.
"""

import importlib
import inspect
import re
import sys
import types
from pathlib import Path

import pytest

import symoro

ROOT = Path(__file__).resolve().parents[1]

# Names still without an example: this list only shrinks.  The test fails when a name here has
# got its example (remove it) or when a public name not here has none (write one).
PENDING: set[str] = {
    "symoro.cli.build_model", "symoro.cli.load_robot",
    "symoro.codegen.names", "symoro.identification.Identification",
    "symoro.identification.NumericBaseParameters", "symoro.identification.RegressorModel",
    "symoro.identification.Step", "symoro.identification.base_robot",
    "symoro.identification.identification_torques", "symoro.identification.signals",
    "symoro.kinematics.g_matrix", "symoro.kinematics.g_numeric",
    "symoro.kinematics.jacobian_matrix", "symoro.models.Language", "symoro.models.Option",
    "symoro.notebook.ModelMenu", "symoro.notebook.RobotEditor", "symoro.notebook.RobotViewer",
    "symoro.notebook.check", "symoro.notebook.display", "symoro.runtime.CBatchModel",
    "symoro.runtime.CompiledModel", "symoro.runtime.CompilerError",
    "symoro.runtime.CompilerNotFoundError", "symoro.numeric.FrameKinematics",
    "symoro.numeric.LoopResidual", "symoro.numeric.LoopSolver",
    "symoro.runtime.MissingValueError", "symoro.runtime.ResultFunction",
    "symoro.runtime.compile_model", "symoro.numeric.energies", "symoro.numeric.evaluate_along",
    "symoro.numeric.levenberg_marquardt", "symoro.numeric.simulate",
    "symoro.robot.parameter_places",
}


def layer_packages() -> list[str]:
    """The packages of the layers, as the API pages read them (docs/_ext/apipages.py)."""
    sys.path.insert(0, str(ROOT / "docs" / "_ext"))
    try:
        from apipages import read_layers
    finally:
        sys.path.pop(0)
    return [name for layer in read_layers(ROOT / "pyproject.toml") for name in layer]


def _import(name: str) -> types.ModuleType | None:
    try:
        return importlib.import_module(name)
    except ModuleNotFoundError as error:
        if error.name is not None and (name == error.name or name.startswith(error.name + ".")):
            return None
        raise


def public_objects() -> dict[str, object]:
    """Dotted public name -> object, each object once (under its first public name)."""
    found: dict[str, object] = {}
    seen: set[int] = set()
    modules = [symoro] + [m for m in map(_import, layer_packages()) if m is not None]
    for module in modules:
        for name in getattr(module, "__all__", []):
            obj = getattr(module, name)
            if not (inspect.isclass(obj) or inspect.isfunction(obj)
                    or isinstance(obj, types.ModuleType)) or id(obj) in seen:
                continue
            seen.add(id(obj))
            found[f"{module.__name__}.{name}"] = obj
    return found


def has_example(obj: object) -> bool:
    doc = inspect.getdoc(obj) or ""
    match = re.search(r"^Examples\n-{8,}\n(.*?)(?=^\S[^\n]*\n-{3,}\n|\Z)", doc, re.M | re.S)
    return match is not None and ">>>" in match.group(1)


def test_the_layers_are_read() -> None:
    packages = layer_packages()
    assert "symoro.core" in packages and "symoro.cli" in packages


@pytest.mark.parametrize("name", ["symoro.idm", "symoro.robots"])
def test_the_check_sees_an_example(name: str) -> None:
    assert has_example(public_objects()[name])


def test_every_public_name_has_an_example() -> None:
    missing = {name for name, obj in public_objects().items() if not has_example(obj)}
    new = sorted(missing - PENDING)
    done = sorted(PENDING - missing)
    assert not new, ("public names without a docstring Examples section with a >>> line "
                     f"({len(new)}): " + ", ".join(new))
    assert not done, "these have an example now, remove them from PENDING: " + ", ".join(done)
