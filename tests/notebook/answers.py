"""The answers of a solution notebook, as the texts a leak of them would show (shared by the
leak scan of the release and the check of the "✔ right" messages)."""

from __future__ import annotations

import ast
import re
from typing import Any


def region(cell: Any) -> str:
    """The solution region of an answer cell (between nbgrader's solution markers)."""
    return cell.source.split("### BEGIN SOLUTION\n")[1].split("### END SOLUTION")[0]


def answers(cell: Any) -> list[str]:
    """The values an answer cell's solution assigns, as texts a leak would show: the numbers
    (but 0 and ±1, which every hint has), the strings, each value's source."""
    found = []
    text = region(cell)
    for node in ast.parse(text).body:
        value = getattr(node, "value", None)
        if value is None:
            continue
        found.append(ast.get_source_segment(text, value))
        for leaf in ast.walk(value):
            if isinstance(leaf, ast.Constant) and isinstance(leaf.value, str):
                found.append(leaf.value)
            elif isinstance(leaf, ast.Constant) and isinstance(leaf.value, (int, float)) \
                    and abs(leaf.value) not in (0, 1):
                found += {repr(leaf.value), f"{leaf.value:g}"}
    return [f for f in found if len(f) > 1 or f.isdigit()]


def said(value: str, text: str) -> bool:
    """Whether ``value`` is in ``text`` as a whole token (``2`` is not in ``12`` or ``2.5``)."""
    return re.search(rf"(?<![\w.]){re.escape(value)}(?![\w.])", text) is not None
