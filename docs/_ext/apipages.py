"""Sphinx extension: the API reference pages, one per layer, written from the packages' ``__all__``.

The layers are read from ``pyproject.toml`` (``[[tool.importlinter.contracts]]``, the contract
named ``layers``), the one place their order is written.  At ``builder-inited`` this writes,
under ``<srcdir>/_generated/api/`` (not kept in git):

- one page per layer whose packages import, with one section per package: its docstring,
  then every name of its ``__all__`` (a package without ``__all__`` is documented through
  its public submodules' ``__all__``).  A package that does not import because it does not
  exist (yet) on this branch is skipped with a note in the build log — not a warning;
- ``symoro.rst``: each name of ``symoro.__all__`` with a link to where it is documented;
  a name on no page stops the build;
- ``index.rst``, the table of contents, bottom layer first.

An object is documented once, on the page of the layer that defines it (``obj.__module__``);
where else it is listed, it is a cross-reference, so that Sphinx sees no duplicate.

It also copies the saved tutorials of ``notebooks/`` under ``_generated/tutorials/`` for
myst-nb, which renders them without running them.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
import re
import shutil
import sys
import tomllib
import types
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from sphinx.util import logging

logger = logging.getLogger(__name__)


class ApiPagesError(Exception):
    """The layer list cannot be read, or a public name of ``symoro`` is on no page."""


def read_layers(pyproject: Path, contract: str = "layers") -> list[list[str]]:
    """The layers of the import-linter contract ``contract``, top first.

    Each layer is a list of full package names (``symoro.core``, also when the contract names
    them relative to its container): import-linter writes independent siblings as
    ``"a | b"`` (and non-independent ones as ``"a : b"``) and an optional layer as ``"(a)"``.
    """
    with pyproject.open("rb") as stream:
        config = tomllib.load(stream)
    contracts = config.get("tool", {}).get("importlinter", {}).get("contracts", [])
    for entry in contracts:
        if entry.get("name") == contract and entry.get("type") == "layers":
            # with ``containers = ["symoro"]`` the layers are named relative to the container
            prefix = "".join(f"{c}." for c in entry.get("containers", [])[:1])
            return [[prefix + name.strip().strip("()").strip()
                     for name in re.split(r"[|:]", line)] for line in entry["layers"]]
    raise ApiPagesError(f"{pyproject}: no [[tool.importlinter.contracts]] named {contract!r} "
                        "of type 'layers'")


@dataclass
class Entry:
    """One public name as listed by one module's ``__all__``."""

    listed_in: str  # the module whose __all__ names it
    name: str
    obj: Any
    target: str = ""  # the dotted name it is documented under
    documented_here: bool = False


@dataclass
class Section:
    module: str
    entries: list[Entry] = field(default_factory=list)


def _import(name: str) -> types.ModuleType | None:
    try:
        return importlib.import_module(name)
    except ModuleNotFoundError as error:
        if error.name is not None and (name == error.name or name.startswith(error.name + ".")):
            return None  # the package itself does not exist (yet): skip it
        raise  # it exists but one of its imports is missing: a real error


def _public(module: types.ModuleType) -> list[str]:
    return list(getattr(module, "__all__", []))


def _sections(package: types.ModuleType) -> list[Section]:
    """The modules whose ``__all__`` a package's section documents."""
    if hasattr(package, "__all__") or not hasattr(package, "__path__"):
        return [Section(package.__name__)]
    sections = [Section(package.__name__)]  # the package's own docstring, no names
    for info in sorted(pkgutil.iter_modules(package.__path__), key=lambda i: i.name):
        if info.name.startswith("_"):
            continue
        sub = importlib.import_module(f"{package.__name__}.{info.name}")
        if hasattr(sub, "__all__"):
            sections.append(Section(sub.__name__))
    return sections


def _package_of(module_name: str, packages: list[str]) -> str | None:
    """The documented package that contains ``module_name`` (the longest prefix)."""
    best = None
    for package in packages:
        if module_name == package or module_name.startswith(package + "."):
            if best is None or len(package) > len(best):
                best = package
    return best


def _defined_in(obj: Any) -> str | None:
    if isinstance(obj, types.ModuleType):
        return obj.__name__
    if inspect.isclass(obj) or inspect.isfunction(obj) or inspect.isbuiltin(obj):
        return getattr(obj, "__module__", None)
    return None  # data: documented where it is listed


def _directive(obj: Any) -> list[str]:
    if inspect.isclass(obj):
        kind = "autoexception" if issubclass(obj, BaseException) else "autoclass"
        return [kind, "   :members:", "   :undoc-members:"]
    if inspect.isfunction(obj) or inspect.isbuiltin(obj):
        return ["autofunction"]
    return ["autodata", "   :no-value:"]


def _alias(module: str, name: str, obj: Any) -> list[str]:
    """A type alias (``Op = tuple[str, sympy.Expr]``): its ``#:`` comment and its value.

    autodoc cannot format a ``types.GenericAlias`` as data, so the directive is written here.
    """
    from sphinx.pycode import ModuleAnalyzer

    doc = ModuleAnalyzer.for_module(module).find_attr_docs().get(("", name), [])
    value = repr(obj).replace("sympy.core.expr.", "sympy.")
    return [f".. py:data:: {module}.{name}", "",
            *[f"   {line}" for line in doc if line.strip()], "",
            f"   Alias of ``{value}``.", ""]


def _documents(module: str, name: str, obj: Any) -> list[str]:
    """The directive that documents one public object of ``module``."""
    if isinstance(obj, types.GenericAlias):
        return _alias(module, name, obj)
    first, *options = _directive(obj)
    target = _documented_name(obj) if _defined_in(obj) else None
    return [f".. {first}:: {target or f'{module}.{name}'}", *options, ""]


def _role(obj: Any) -> str:
    if isinstance(obj, types.ModuleType):
        return "mod"
    if inspect.isclass(obj):
        return "exc" if issubclass(obj, BaseException) else "class"
    if inspect.isfunction(obj) or inspect.isbuiltin(obj):
        return "func"
    return "data"


def _heading(text: str, char: str) -> list[str]:
    return [text, char * len(text), ""]


@dataclass
class Plan:
    layers: list[list[str]]  # the importable packages of each layer, top first
    sections: dict[str, list[Section]]  # package -> its sections
    owner: dict[int, Entry]  # id(obj) -> the entry that documents it

    @property
    def packages(self) -> list[str]:
        return [package for layer in self.layers for package in layer]

    def documents_module(self, name: str) -> bool:
        return (any(s.module == name for p in self.packages for s in self.sections[p])
                or any(isinstance(e.obj, types.ModuleType) and e.target == name
                       for e in self.owner.values()))


def plan(layers: list[list[str]]) -> Plan:
    """Which packages import, their sections, and where each public object is documented."""
    present: list[list[str]] = []
    sections: dict[str, list[Section]] = {}
    for layer in layers:
        here = []
        for package in layer:
            module = _import(package)
            if module is None:
                logger.info("apipages: %s does not exist on this branch: no API section for it",
                            package)
                continue
            here.append(package)
            sections[package] = _sections(module)
        if here:
            present.append(here)
    packages = [p for layer in present for p in layer]

    pending: list[tuple[str, Entry]] = []
    for package in packages:
        for section in sections[package]:
            module = importlib.import_module(section.module)
            for name in _public(module):
                entry = Entry(section.module, name, getattr(module, name))
                section.entries.append(entry)
                pending.append((package, entry))

    # First choice: the package that defines the object; else the first one listing it.
    owner: dict[int, Entry] = {}
    for package, entry in pending:
        if isinstance(entry.obj, types.ModuleType):
            continue
        defined = _defined_in(entry.obj)
        if defined and _package_of(defined, packages) == package:
            owner.setdefault(id(entry.obj), entry)
    for _package, entry in pending:
        if not isinstance(entry.obj, types.ModuleType):
            owner.setdefault(id(entry.obj), entry)
    for entry in owner.values():
        entry.documented_here = True
        defined = _defined_in(entry.obj)
        if defined is not None and hasattr(entry.obj, "__qualname__"):
            entry.target = f"{defined}.{entry.obj.__qualname__}"
        else:
            entry.target = f"{entry.listed_in}.{entry.name}"
    # A public submodule (a module in an __all__) that is no section of its own is documented
    # where it is first listed.
    section_modules = {s.module for p in packages for s in sections[p]}
    for _package, entry in pending:
        if isinstance(entry.obj, types.ModuleType):
            entry.target = entry.obj.__name__
            if entry.target not in section_modules and id(entry.obj) not in owner:
                owner[id(entry.obj)] = entry
                entry.documented_here = True
        elif not entry.documented_here:
            entry.target = owner[id(entry.obj)].target
    return Plan(present, sections, owner)


def _section(section: Section, package: str, the_plan: Plan) -> list[str]:
    out: list[str] = []
    if section.module != package:
        out += _heading(f"``{section.module}``", "~")
    out += [f".. automodule:: {section.module}", "   :no-members:", ""]
    for entry in section.entries:
        if isinstance(entry.obj, types.ModuleType):
            if entry.documented_here:  # a public submodule: its docstring and its __all__
                out += _submodule(entry.obj)
            else:
                out += [f"- :mod:`{entry.name} <{entry.target}>`", ""]
        elif entry.documented_here:
            out += _documents(entry.listed_in, entry.name, entry.obj)
    again = [e for e in section.entries
             if not e.documented_here and not isinstance(e.obj, types.ModuleType)]
    if again:
        out += [f"Also available from ``{section.module}``, documented where defined:", ""]
        out += [f"- :{_role(e.obj)}:`{e.name} <{e.target}>`" for e in again]
        out += [""]
    return out


def _submodule(module: types.ModuleType) -> list[str]:
    out = [*_heading(f"``{module.__name__}``", "~"),
           f".. automodule:: {module.__name__}", "   :no-members:", ""]
    for name in _public(module):
        obj = getattr(module, name)
        if isinstance(obj, types.ModuleType):
            continue
        defined = _defined_in(obj)
        if defined is not None and defined != module.__name__:
            out += [f"- :{_role(obj)}:`{name} <{defined}.{obj.__qualname__}>`", ""]
            continue
        out += _documents(module.__name__, name, obj)
    return out


def page_name(layer: list[str]) -> str:
    return "-".join(layer)


def _layer_page(number: int, layer: list[str], the_plan: Plan) -> str:
    title = " | ".join(f"``{package}``" for package in layer)
    out = [".. This page is generated by docs/_ext/apipages.py from pyproject.toml's layers:",
           "   edit the docstrings of the packages, not this file.", "",
           *_heading(f"Layer {number}: {title}", "=")]
    for package in layer:
        if len(layer) > 1:
            out += _heading(f"``{package}``", "-")
        for section in the_plan.sections[package]:
            out += _section(section, package, the_plan)
    return "\n".join(out) + "\n"


def _top_level(the_plan: Plan) -> str:
    """The ``symoro`` namespace: each name of ``symoro.__all__``, linked to its page."""
    import symoro

    lines, missing = [], []
    for name in symoro.__all__:
        obj = getattr(symoro, name)
        if isinstance(obj, types.ModuleType):
            if not the_plan.documents_module(obj.__name__):
                missing.append(name)
                continue
            lines.append(f"   * - :mod:`{name} <{obj.__name__}>`\n     - {_summary(obj)}")
        elif id(obj) in the_plan.owner:
            target = the_plan.owner[id(obj)].target
            lines.append(f"   * - :{_role(obj)}:`{name} <{target}>`\n     - {_summary(obj)}")
        else:
            missing.append(name)
    if missing:
        raise ApiPagesError(
            "names of symoro.__all__ on no API page (add their package to the layers of "
            f"pyproject.toml, or to the __all__ of a listed package): {', '.join(missing)}")
    head = [".. This page is generated by docs/_ext/apipages.py.", "",
            *_heading("The ``symoro`` namespace", "="),
            ".. automodule:: symoro", "   :no-members:", "",
            "``import symoro as sm`` gives these names (``symoro.__all__``); each links to the "
            "page of the layer that defines it.", "",
            ".. list-table::", "   :header-rows: 1", "   :widths: 30 70", "",
            "   * - Name", "     - Summary"]
    return "\n".join(head + lines) + "\n"


def _summary(obj: Any) -> str:
    """The first sentence of a docstring, on one line (roles kept, they are resolved)."""
    doc = inspect.getdoc(obj) or ""
    first = doc.split("\n\n", 1)[0].replace("\n", " ").strip()
    # cross-references written relative to their module would not resolve here: plain code
    first = re.sub(r":[a-z:]+:`~?([^`<]*?)(?: <[^>]*>)?`", r"``\1``", first)
    return first or "\\ "


def _write(path: Path, text: str) -> None:
    """Write only on change, so that Sphinx rereads only what changed."""
    path.parent.mkdir(parents=True, exist_ok=True)
    if not path.exists() or path.read_text(encoding="utf-8") != text:
        path.write_text(text, encoding="utf-8")


def generate(layers: list[list[str]], out: Path) -> list[str]:
    """Write the layer pages, ``symoro.rst`` and ``index.rst`` under ``out``.

    Returns the page names, bottom layer first.
    """
    the_plan = plan(layers)
    bottom_first = list(reversed(the_plan.layers))
    names = [page_name(layer) for layer in bottom_first]
    for stale in out.glob("*.rst") if out.exists() else []:
        if stale.stem not in names and stale.stem not in ("index", "symoro"):
            stale.unlink()
    for number, layer in enumerate(bottom_first, start=1):
        _write(out / f"{page_name(layer)}.rst", _layer_page(number, layer, the_plan))
    _write(out / "symoro.rst", _top_level(the_plan))
    toc = "\n".join(f"   {name}" for name in names)
    _write(out / "index.rst", "\n".join([
        ".. This page is generated by docs/_ext/apipages.py from pyproject.toml's layers.", "",
        *_heading("API reference", "="),
        "One page per layer of the package, from the bottom (the robot description) to the "
        "top (the command line and the notebook layer).  A layer imports only the layers "
        "below it: the order is the import-linter contract ``layers`` of ``pyproject.toml``.",
        "", ".. toctree::", "   :maxdepth: 1", "", "   symoro", toc, ""]))
    return names


def copy_notebooks(source: Path, out: Path) -> list[str]:
    """Copy the saved tutorials into the source tree (they are rendered, never executed)."""
    out.mkdir(parents=True, exist_ok=True)
    names = []
    for notebook in sorted(source.glob("*.ipynb")):
        target = out / notebook.name
        if not target.exists() or target.read_bytes() != notebook.read_bytes():
            shutil.copyfile(notebook, target)
        names.append(notebook.stem)
    for stale in out.glob("*.ipynb"):
        if stale.stem not in names:
            stale.unlink()
    toc = "\n".join(f"   {name}" for name in names)
    _write(out / "index.rst", "\n".join([
        ".. This page is generated by docs/_ext/apipages.py.", "",
        *_heading("Tutorials", "="),
        "The tutorial notebooks of ``notebooks/``, shown with the outputs saved in them (the "
        "documentation build does not run them; the test suite does, under nbval).  "
        "``make lab`` opens them in JupyterLab; ``make release`` writes the nbgrader course "
        "and its student versions, ``make grade`` autogrades a class's submissions.", "", ".. toctree::", "   :maxdepth: 1", "", toc, ""]))
    return names


def _resolve_object(name: str) -> Any:
    """The object a dotted name of the ``symoro`` package names, or ``None``."""
    if not (name == "symoro" or name.startswith("symoro.")):
        return None
    parts = name.split(".")
    for cut in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:cut]))
        except ImportError:
            continue
        try:
            for part in parts[cut:]:
                obj = getattr(obj, part)
        except AttributeError:
            return None
        return obj
    return None


def _documented_name(obj: Any) -> str | None:
    """Where an object is documented: its ``__module__``.``__qualname__`` (or a module's name)."""
    if isinstance(obj, types.ModuleType):
        return obj.__name__
    module, qualname = getattr(obj, "__module__", None), getattr(obj, "__qualname__", None)
    if isinstance(module, str) and isinstance(qualname, str):
        return f"{module}.{qualname}"
    return None


def _on_missing_reference(app: Any, env: Any, node: Any, contnode: Any) -> Any:
    """Resolve a cross-reference that names a documented object by another of its names.

    Docstrings say ``:func:`symoro.dim``` (the public alias), ``:func:`idm``` (a name of the
    package's ``__all__``) or ``:meth:`Model.compile``` (a name relative to the module); the
    object is documented once, under the module that defines it.  Tried in order:

    1. the name, qualified by the current module and class, imports to an object documented
       under another name: link there;
    2. exactly one documented object's full name ends with ``.name`` (preferring those in the
       current module): link there;
    3. a module that is not documented on its own page: link to the closest documented
       package that contains it.

    Anything else stays unresolved, and the nitpicky build reports it.
    """
    if node.get("refdomain") != "py":
        return None
    target = node["reftarget"].lstrip(".~")
    domain = env.get_domain("py")
    objects = domain.objects
    modname, clsname = node.get("py:module"), node.get("py:class")
    candidates = [target]
    if modname:
        if clsname:
            candidates.insert(0, f"{modname}.{clsname}.{target}")
        candidates.insert(len(candidates) - 1, f"{modname}.{target}")
    if "." not in target:  # last: an annotation's bare name, where some module defines it
        candidates += sorted(f"{name}.{target}" for name, module in list(sys.modules.items())
                             if name.startswith("symoro") and module is not None
                             and _defined_in(getattr(module, target, None)) == name)
    for candidate in candidates:
        full = _documented_name(obj) if (obj := _resolve_object(candidate)) is not None else None
        if full is not None and full in objects:
            return _make(app, node, contnode, full, objects[full].objtype)
    suffix = "." + target
    matches = [name for name in objects if name.endswith(suffix)]
    if len(matches) > 1 and modname:
        near = [name for name in matches if name.startswith(modname + ".")]
        matches = near or matches
    if len(matches) == 1:
        return _make(app, node, contnode, matches[0], objects[matches[0]].objtype)
    if _exists_undocumented(candidates, node.get("reftype"), modname, clsname, target):
        return contnode  # a real name (a private helper, a constant): shown, not linked
    if node.get("reftype") == "mod":
        for candidate in candidates:
            if _resolve_object(candidate) is None:
                continue
            parts = candidate.split(".")
            for cut in range(len(parts) - 1, 0, -1):
                enclosing = ".".join(parts[:cut])
                if enclosing in objects and objects[enclosing].objtype == "module":
                    return _make(app, node, contnode, enclosing, "module")
    return None


def _exists_undocumented(candidates: list[str], reftype: str | None, modname: str | None,
                         clsname: str | None, target: str) -> bool:
    """Whether a reference names a real symoro object or instance attribute, undocumented.

    Private helpers, module constants outside ``__all__`` and attributes set in
    ``__init__`` have no entry to link to; the reference is kept as text.  A name that
    exists nowhere (a typo, a renamed function) is still reported.
    """
    if reftype == "mod":
        return False
    if any(_resolve_object(candidate) is not None for candidate in candidates):
        return True
    if reftype == "attr" and modname and clsname and "." not in target:
        cls = _resolve_object(f"{modname}.{clsname}")
        if inspect.isclass(cls):
            try:
                source = inspect.getsource(cls)
            except (OSError, TypeError):
                return False
            return re.search(rf"\bself\.{re.escape(target)}\b", source) is not None
    return False


def _make(app: Any, node: Any, contnode: Any, full: str, objtype: str) -> Any:
    from sphinx.util.nodes import make_refnode

    entry = app.env.get_domain("py").objects[full]
    return make_refnode(app.builder, node["refdoc"], entry.docname, entry.node_id, contnode,
                        f"{full} ({objtype})")


def _on_builder_inited(app: Any) -> None:
    srcdir = Path(app.srcdir)
    pyproject = Path(app.config.apipages_pyproject)
    if not pyproject.is_absolute():
        pyproject = (srcdir / pyproject).resolve()
    layers = read_layers(pyproject, app.config.apipages_contract)
    pages = generate(layers, srcdir / "_generated" / "api")
    logger.info("apipages: %d layer pages: %s", len(pages), ", ".join(pages))
    notebooks = Path(app.config.apipages_notebooks)
    if not notebooks.is_absolute():
        notebooks = (srcdir / notebooks).resolve()
    copy_notebooks(notebooks, srcdir / "_generated" / "tutorials")


def setup(app: Any) -> dict[str, Any]:
    app.add_config_value("apipages_pyproject", "../pyproject.toml", "env")
    app.add_config_value("apipages_contract", "layers", "env")
    app.add_config_value("apipages_notebooks", "../notebooks", "env")
    app.connect("builder-inited", _on_builder_inited)
    app.connect("missing-reference", _on_missing_reference)
    return {"version": "1", "parallel_read_safe": True, "parallel_write_safe": True}
