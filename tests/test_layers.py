"""Layer boundaries of the package (issue 8, items 3 and 5)."""

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "symoro"
SUBMODULES = {p.stem if p.suffix else p.name for p in PACKAGE.iterdir()
              if (p.suffix == ".py" and p.stem != "__init__") or (p / "__init__.py").exists()}


def _modules(*folders):
    for folder in folders or ("",):
        yield from sorted((PACKAGE / folder).rglob("*.py"))


def _module_of(path):
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _hidden_imports(source):
    """(line, what) for the imports of symoro that import-linter cannot see or that go
    through the facade: ``import_module("symoro…")``/``__import__``, ``import symoro``, and
    ``from symoro import name`` of a name that is not a subpackage or module."""
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Call):
            func = node.func
            name = func.attr if isinstance(func, ast.Attribute) else getattr(func, "id", "")
            if name in ("import_module", "__import__") and node.args:
                target = node.args[0]
                if not isinstance(target, ast.Constant) or str(target.value).startswith("symoro"):
                    yield node.lineno, f"{name}({ast.unparse(target)})"
        elif isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name == "symoro":
                    yield node.lineno, "import symoro (the facade)"
        elif isinstance(node, ast.ImportFrom) and node.module == "symoro" and not node.level:
            for alias in node.names:
                if alias.name not in SUBMODULES:
                    yield node.lineno, f"from symoro import {alias.name} (the facade)"


def test_nothing_inside_imports_the_facade_or_imports_dynamically():
    """The layers of pyproject.toml are checked by import-linter (make lint); what it cannot
    see is checked here: a dynamic import, or the facade symoro/__init__.py, which imports
    every layer, used from inside the package."""
    found = [f"{path.relative_to(PACKAGE)}:{line}: {what}" for path in _modules()
             if path != PACKAGE / "__init__.py"
             for line, what in _hidden_imports(path.read_text(encoding="utf-8"))]
    assert found == []


def test_the_hidden_import_check_finds_them():
    source = ("import importlib\n"
              "import symoro as sm\n"
              "from symoro import dynamics, idm\n"
              "f = importlib.import_module('symoro')\n"
              "g = __import__(name)\n")
    assert [line for line, _ in _hidden_imports(source)] == [2, 3, 4, 5]


def _graph():
    """Every import between the files of symoro/ (function-level, TYPE_CHECKING and
    ``import_module`` ones included), as ``{module: {module imported}}``."""
    modules = {_module_of(path): path for path in _modules()}

    def resolve(name):
        while name and name not in modules:
            name = name.rpartition(".")[0]
        return name

    graph = {}
    for module, path in modules.items():
        package = module if path.name == "__init__.py" else module.rpartition(".")[0]
        targets = set()
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Import):
                targets |= {alias.name for alias in node.names}
            elif isinstance(node, ast.ImportFrom):
                base = package.split(".")[: len(package.split(".")) - node.level + 1] \
                    if node.level else []
                origin = ".".join(base + ([node.module] if node.module else []))
                for alias in node.names:
                    # ``from pkg import submodule`` imports the submodule (and runs pkg's
                    # __init__, which is pkg's business); ``from pkg import name`` uses pkg.
                    full = f"{origin}.{alias.name}"
                    targets.add(full if full in modules else origin)
            elif (isinstance(node, ast.Call) and node.args
                  and isinstance(node.args[0], ast.Constant)
                  and getattr(node.func, "attr", getattr(node.func, "id", "")) == "import_module"):
                targets.add(str(node.args[0].value))
        graph[module] = {resolve(t) for t in targets if t.startswith("symoro")} - {module, ""}
    return graph


def _cycles(graph):
    """The strongly connected components of more than one module (Tarjan)."""
    index, low, stack, on, out = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                out.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def test_no_import_cycle_between_the_files_of_symoro():
    """No file reaches itself again through imports, whatever their place in the file."""
    assert _cycles(_graph()) == []


def test_the_cycle_check_finds_one():
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]


def _package(module):
    """The package of ``symoro.a.b`` is ``a``; a top-level module (``symoro.robot``) is its own."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else ""


def _module_name(path):
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _private(name):
    return name.startswith("_") and not name.startswith("__")


def _private_uses(module, source):
    """(line, what) for each private name of another symoro package that the source of
    ``module`` uses: a private module or name imported from it, or a private attribute of a
    module of it."""
    here = _package(module)
    tree = ast.parse(source)
    modules = {}  # local name -> symoro module it is bound to
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.level:
            continue  # relative: inside the same package
        if isinstance(node, ast.Import):
            pairs = [(alias.name, alias.asname or alias.name) for alias in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module:
            pairs = [(f"{node.module}.{alias.name}", alias.asname or alias.name)
                     for alias in node.names]
        else:
            continue
        for full, local in pairs:
            parts = full.split(".")
            if parts[0] != "symoro" or len(parts) < 2 or _package(full) == here:
                continue
            if any(_private(p) for p in parts[1:]):
                yield node.lineno, full
            modules[local] = full
    for node in ast.walk(tree):
        if (isinstance(node, ast.Attribute) and _private(node.attr)
                and isinstance(node.value, ast.Name) and node.value.id in modules):
            yield node.lineno, f"{modules[node.value.id]}.{node.attr}"


def test_no_module_imports_a_private_name_of_another_package():
    found = [f"{path.relative_to(PACKAGE)}:{line} uses {name}" for path in _modules()
             for line, name in _private_uses(_module_name(path), path.read_text(encoding="utf-8"))]
    assert found == []


def test_the_private_name_check_finds_them():
    source = ("from symoro.geometry.igm import _Algebra, igm\n"
              "from symoro.kinematics.recursion import _inside  # same package: allowed\n"
              "import symoro.geometry.loops as loops\n"
              "from symoro.notebook import _meshcat_server\n"
              "x = loops._hidden, loops.__name__\n")
    assert list(_private_uses("symoro.kinematics.jacobian", source)) == [
        (1, "symoro.geometry.igm._Algebra"), (4, "symoro.notebook._meshcat_server"),
        (5, "symoro.geometry.loops._hidden")]


def test_generated_code_is_the_only_code_compiled():
    """No exec or eval anywhere; compile() only on the printed model, in runtime/compiled.py."""
    found = []
    for path in _modules():
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if (isinstance(node, ast.Call) and isinstance(node.func, ast.Name)
                    and node.func.id in ("exec", "eval", "compile")):
                found.append((str(path.relative_to(PACKAGE)), node.func.id))
    assert found == [("runtime/compiled.py", "compile")]
