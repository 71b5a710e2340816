"""Layer boundaries of the package (issue 8, items 3 and 5)."""

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "symoro"
# symoro/__init__.py offers ``sm.notebook`` (lazy) on purpose.
NOT_YET = {"__init__.py"}
WHY_NOT_YET: set[str] = set()


def _modules(*folders):
    for folder in folders or ("",):
        yield from sorted((PACKAGE / folder).rglob("*.py"))


def _imports(path):
    """(module imported, line, inside a function?) for every import of ``path``."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    functions = {id(n) for f in ast.walk(tree)
                 if isinstance(f, (ast.FunctionDef, ast.AsyncFunctionDef)) for n in ast.walk(f)}
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield alias.name, node.lineno, id(node) in functions
        elif isinstance(node, ast.ImportFrom) and node.module:
            yield node.module, node.lineno, id(node) in functions


def test_lower_layers_never_import_the_notebook_layer():
    offenders = []
    for path in _modules():
        relative = path.relative_to(PACKAGE)
        if relative.parts[0] == "notebook" or str(relative) in NOT_YET:
            continue
        offenders += [f"{relative}:{line} imports {name}"
                      for name, line, _ in _imports(path) if name.startswith("symoro.notebook")]
    assert offenders == []


def test_function_level_imports_say_why():
    """An import inside a function breaks a cycle or loads an optional dependency: it says
    which, in a ``# why: ...`` comment on its line or above its block of imports."""
    unexplained = []
    for path in _modules():
        relative = path.relative_to(PACKAGE).as_posix()
        if relative in WHY_NOT_YET:
            continue
        lines = path.read_text(encoding="utf-8").splitlines()
        for name, line, inside in _imports(path):
            first = line - 1  # the first line of the run of imports this one belongs to
            while first >= 1 and lines[first - 1].strip().startswith(("import ", "from ")):
                first -= 1
            above = lines[first - 1].strip() if first >= 1 else ""
            if inside and "# why: " not in lines[line - 1] and not above.startswith("# why: "):
                unexplained.append(f"{relative}:{line} imports {name}")
    assert unexplained == []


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
