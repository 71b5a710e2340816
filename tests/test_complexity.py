"""No function of symoro/ is more complex than a reader can hold, unless it says why.

radon's cyclomatic complexity of a function (its branches, loops and boolean operators) is at
most :data:`LIMIT`, or the first line of its body (after the docstring) is a comment
``# complexity: <why it stays one function>`` — a rule table written as the guide writes it,
a parser's dispatch (issue 18, item 5).  ruff's McCabe check (make lint) holds every function
to 12 with ``noqa`` nowhere; radon also counts the boolean operators.
"""

import ast
from pathlib import Path

from radon.complexity import cc_visit

PACKAGE = Path(__file__).resolve().parents[1] / "symoro"
LIMIT = 15
MARK = "# complexity:"


def _blocks(source: str):
    """(name, line, complexity) of every function, method and inner function of ``source``
    (radon lists the methods after their class, the inner functions under their function)."""
    def walk(function):
        yield function.fullname, function.lineno, function.complexity
        for inner in function.closures:
            yield from walk(inner)

    for block in cc_visit(source):
        if not hasattr(block, "methods"):  # a function or a method, not a class
            yield from walk(block)


def _justified(source: str, line: int) -> bool:
    """Whether the function defined at ``line`` opens its body with the ``MARK`` comment."""
    lines = source.splitlines()
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and node.lineno == line:
            body = node.body
            docstring = (isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant)
                         and isinstance(body[0].value.value, str))
            start = body[0].end_lineno if docstring else node.lineno
            first = body[1] if docstring and len(body) > 1 else body[0]
            between = lines[start:first.lineno - 1]  # the comment lines before the first
            return any(text.strip().startswith(MARK) for text in between)
    return False


def _too_complex(source: str) -> list[tuple[str, int, int]]:
    return [(name, line, cc) for name, line, cc in _blocks(source)
            if cc > LIMIT and not _justified(source, line)]


def test_every_function_is_simple_or_says_why():
    found = [f"{path.relative_to(PACKAGE)}:{line} {name} ({cc})"
             for path in sorted(PACKAGE.rglob("*.py"))
             for name, line, cc in _too_complex(path.read_text(encoding="utf-8"))]
    assert found == []


def test_the_complexity_check_finds_one_and_reads_the_reason():
    branches = "".join(f"    if x == {k}:\n        return {k}\n" for k in range(LIMIT + 1))
    plain = f"def f(x):\n    \"\"\"Doc.\"\"\"\n{branches}"
    kept = f"def f(x):\n    \"\"\"Doc.\"\"\"\n    {MARK} a table of cases\n{branches}"
    method = "class A:\n" + "".join(f"    {line}\n" for line in plain.splitlines())
    assert [name for name, _, _ in _too_complex(plain)] == ["f"]
    assert _too_complex(kept) == []
    assert [name for name, _, _ in _too_complex(method)] == ["A.f"]
