"""Two robot tables compared by what they do, not by how they are written.

The modified DH notation leaves choices open (guide §1.2): the sign of each joint axis, the
origin of each joint variable, α = +π/2 or −π/2 for the same pair of axes, a slide pointing
up or down.  Every such table of a robot moves its tool the same way once each joint
variable is read with its sign and offset.  :func:`same_motion` judges a student's table so:
the tool (the last frame) must be at the same place, with its z axis along the same line,
as a function of the joint variables, for some sign ``s_j = ±1`` and offset ``o_j`` of each
joint variable (``q_j ↦ s_j q_j + o_j``).

How: both tool transforms ``0T_NF`` are compiled (:class:`~symoro.runtime.result.ResultFunction`)
and evaluated at
random joint values, with the same random number for each parameter of the same name; for
each choice of signs, the offsets are fitted by Levenberg–Marquardt
(:func:`~symoro.runtime.solve.levenberg_marquardt`) from the usual angles (0, ±π/2, π) of
each revolute joint.  The points are the same in every run (a fixed seed).

Examples
--------
>>> import sympy
>>> from symoro.robot import Robot
>>> L1, L2 = sympy.symbols("L1 L2", real=True)
>>> scara = Robot.serial(3, sigma=[0, 0, 1], d=[0, L1, L2])
>>> down = Robot.serial(3, sigma=[0, 0, 1], alpha=[0, 0, sympy.pi], d=[0, L1, L2])
>>> same_motion(down, scara)
True
>>> same_motion(Robot.serial(3, sigma=[0, 0, 1], d=[0, L2, L1]), scara)
False
>>> robot_mismatch(Robot.serial(2), scara)
'expected a robot with 3 moving joints, got 2'
"""

from __future__ import annotations

import functools
import itertools
from typing import Any

import numpy as np

from symoro.geometry.transforms import transform
from symoro.robot import Robot
from symoro.runtime.result import ResultFunction
from symoro.runtime.solve import levenberg_marquardt

__all__ = ["same_motion", "robot_mismatch"]

_KIND = {0: "revolute", 1: "prismatic"}


def _sigmas(robot: Robot) -> list[int]:
    return [robot.frame(j).sigma for j in robot.moving_joints]


def robot_mismatch(answer: Any, expected: Robot) -> str | None:
    """Why ``answer`` cannot be ``expected``'s robot (its kind, its joints), else None.

    Says what the statement of the exercise says (how many joints, of which types), never
    a parameter of the expected table.
    """
    if answer is None or answer is Ellipsis:
        return None
    if not isinstance(answer, Robot):
        return f"expected a robot (a table of parameters), got a {type(answer).__name__}"
    mine, theirs = _sigmas(answer), _sigmas(expected)
    if len(mine) != len(theirs):
        return f"expected a robot with {len(theirs)} moving joints, got {len(mine)}"
    if mine != theirs:
        return ("expected joints of the types " + ", ".join(_KIND[s] for s in theirs)
                + " (in this order), got " + ", ".join(_KIND[s] for s in mine))
    return None


class _Tool:
    """The tool frame ``0T_NF`` of a robot, compiled once with numbers for its parameters."""

    def __init__(self, robot: Robot, values: dict[str, float]) -> None:
        self.joints = tuple(q.name for q in robot.joint_variables if q is not None)
        self.transform = ResultFunction(transform(robot, 0, robot.nf), values,
                                        variables=self.joints)

    def __call__(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Origins and z axes, shapes ``(samples, 3)``, at joint values ``q`` (one row per
        joint)."""
        T = np.asarray(self.transform(dict(zip(self.joints, q, strict=True))), dtype=float)
        return T[..., :3, 3], T[..., :3, 2]


def same_motion(answer: Any, expected: Robot, *, samples: int = 8, seed: int = 1402) -> bool:
    """Whether the tool of ``answer`` moves as the tool of ``expected``, up to each joint
    variable's sign and offset (see the module's text); never raises.

    Parameters
    ----------
    answer : object
        The student's robot (anything else is not the same motion).
    expected : Robot
        A table of the robot of the exercise.
    samples : int
        Random joint configurations compared.
    seed : int
        Of the random configurations and parameter values.
    """
    try:
        if not isinstance(answer, Robot) or robot_mismatch(answer, expected) is not None:
            return False
        return _fits(answer, expected, samples, np.random.default_rng(seed))
    except Exception:   # a table that cannot be evaluated is not the same motion
        return False


def _fits(answer: Robot, expected: Robot, samples: int, rng: np.random.Generator) -> bool:
    joints = {q.name for robot in (answer, expected) for q in robot.joint_variables
              if q is not None}
    names = sorted((answer.symbol_names() | expected.symbol_names()) - joints)
    values = dict(zip(names, rng.uniform(0.5, 1.5, len(names)), strict=True))
    mine, theirs = _Tool(answer, values), _Tool(expected, values)
    sigmas = np.array(_sigmas(answer))
    q = np.where(sigmas[:, None] == 0, rng.uniform(-np.pi, np.pi, (len(sigmas), samples)),
                 rng.uniform(0.3, 1.2, (len(sigmas), samples)))
    position, axis = mine(q)

    def residual(offsets: np.ndarray, signs: np.ndarray) -> np.ndarray:
        p, z = theirs(signs[:, None] * q + offsets[:, None])
        return np.concatenate([(p - position).ravel(), np.cross(z, axis).ravel()])

    starts = [(0.0, np.pi / 2, np.pi, -np.pi / 2) if s == 0 else (0.0,) for s in sigmas]
    tolerance = 1e-7 * np.sqrt(6 * samples)
    for signs in itertools.product((1.0, -1.0), repeat=len(sigmas)):
        s = np.array(signs)
        for start in itertools.product(*starts):
            _, norm, _ = levenberg_marquardt(functools.partial(residual, signs=s), start,
                                             tol=1e-11, max_iterations=15)
            if norm < tolerance:
                return True
    return False
