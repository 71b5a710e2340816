"""The tree the dynamic recursions run over (guide §4.2): its links and their children.

For a closed-loop robot the recursions run on the equivalent tree, links 1..NL (guide §1.5):
the frames NL+1..NF close the loops and carry no link.

>>> from symoro.robot import Robot
>>> tree = Robot.from_table("y", sigma=[0, 0, 0], ant=[0, 1, 1])
>>> tree_links(tree), tree_children(tree, 1)
((1, 2, 3), (2, 3))
"""

from __future__ import annotations

from symoro.robot import Robot

__all__ = ["tree_links", "tree_children", "check_fixed_base"]


def tree_links(robot: Robot) -> tuple[int, ...]:
    """The links of the (equivalent) tree: frames 1..NL."""
    return tuple(range(1, robot.nl + 1))


def tree_children(robot: Robot, j: int) -> tuple[int, ...]:
    """Links of the tree articulated on link j (loop-closing frames excluded)."""
    return tuple(k for k in robot.children(j) if k <= robot.nl)


def check_fixed_base(robot: Robot, what: str) -> None:
    """Refuse a floating or mobile base in a fixed-base model, naming the model."""
    if robot.has_moving_base:
        raise ValueError(f"{robot.name}: {what} is the fixed-base model; this robot has a "
                         f"{'floating' if robot.is_floating else 'mobile'} base")
