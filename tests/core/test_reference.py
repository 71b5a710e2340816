"""The one reference point of the symbolic choices (symoro.core.reference; issue 18 item 2)."""

import ast
from pathlib import Path

import sympy

from symoro.core.reference import ReferencePoint

PACKAGE = Path(__file__).resolve().parents[2] / "symoro"
#: The packages whose choices are symbolic: numbers there come from a ReferencePoint.
SYMBOLIC = ("core", "geometry", "kinematics", "dynamics", "parameters")


def _draws(source: str) -> list[int]:
    """Lines that make a random generator: ``default_rng(...)``, ``random.Random(...)``,
    ``import random``."""
    found = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Call):
            name = getattr(node.func, "attr", getattr(node.func, "id", ""))
            if name in ("default_rng", "Random", "RandomState"):
                found.append(node.lineno)
        elif isinstance(node, ast.Import) and any(a.name == "random" for a in node.names):
            found.append(node.lineno)
    return found


def test_the_symbolic_packages_draw_only_through_the_reference_point():
    found = [f"{path.relative_to(PACKAGE)}:{line}"
             for folder in SYMBOLIC for path in sorted((PACKAGE / folder).rglob("*.py"))
             if path.name != "reference.py"
             for line in _draws(path.read_text(encoding="utf-8"))]
    assert found == []


def test_the_draw_check_finds_them():
    source = ("import random\nimport numpy as np\n"
              "r = np.random.default_rng(3)\ns = random.Random(1)\n")
    assert _draws(source) == [1, 3, 4]


def test_the_values_follow_the_names_not_the_order_given():
    a, b, c = sympy.symbols("a b c")
    first = ReferencePoint(3, 0.4, 1.2).values([c, a, b])
    second = ReferencePoint(3, 0.4, 1.2).values({b, c, a})
    assert first == second and list(first) == [a, b, c]
    assert all(0.4 <= v <= 1.2 for v in first.values())


def test_signed_values_keep_their_magnitude_range_and_take_both_signs():
    symbols = sympy.symbols("x0:40")
    values = ReferencePoint(0, 0.5, 1.5).values(symbols, signed=True).values()
    assert all(0.5 <= abs(v) <= 1.5 for v in values)
    assert min(values) < 0 < max(values)


def test_draws_are_those_of_one_seeded_generator():
    """The seeds of the callers keep today's choices: the same stream as numpy's generator."""
    import numpy as np

    point, rng = ReferencePoint(5, 0.3, 1.0), np.random.default_rng(5)
    x = sympy.Symbol("x")
    assert point.values([x])[x] == rng.uniform(0.3, 1.0)
    assert point.angle() == rng.uniform(-np.pi, np.pi)
    assert point.length() == rng.uniform(0.3, 1.0)
