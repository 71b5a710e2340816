"""The tree the dynamic recursions run over (guide §4.2), and the check of a fixed base.

The links and their children are those of the kinematic recursions,
:mod:`symoro.kinematics.tree` (imported here under their former path): for a closed-loop
robot the recursions run on the equivalent tree, links 1..NL (guide §1.5), the frames
NL+1..NF closing the loops and carrying no link.

>>> from symoro.robot import Robot
>>> tree = Robot.from_table("y", sigma=[0, 0, 0], ant=[0, 1, 1])
>>> tree_links(tree), tree_children(tree, 1)
((1, 2, 3), (2, 3))
"""

from __future__ import annotations

from symoro.kinematics.tree import tree_children, tree_links
from symoro.robot import Robot

__all__ = ["tree_links", "tree_children", "check_fixed_base"]


def check_fixed_base(robot: Robot, what: str) -> None:
    """Refuse a floating or mobile base in a fixed-base model, naming the model."""
    if robot.has_moving_base:
        raise ValueError(f"{robot.name}: {what} is the fixed-base model; this robot has a "
                         f"{'floating' if robot.is_floating else 'mobile'} base")
