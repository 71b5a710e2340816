"""Random states for the numeric side of identification (the samples of the numeric method).

The identification models become numbers through the numeric layer's one adapter,
:class:`symoro.runtime.result.ResultFunction`: given sample arrays of length N, it returns
their result ``(N, rows, cols)`` (the model compiled once, NumPy broadcasting).  This module
draws the states those samples are taken at.

Examples
--------
>>> import numpy as np
>>> import symoro as sm
>>> robot = sm.Robot.serial(2)
>>> states = random_states(robot, 4, np.random.default_rng(0))
>>> sorted(states), states["th1"].shape
(['QDP1', 'QDP2', 'QP1', 'QP2', 'th1', 'th2'], (4,))
"""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["random_states"]


def random_states(robot: Any, count: int, rng: np.random.Generator, *,
                  scale: float = 1.0) -> dict[str, np.ndarray]:
    """Random joint positions, velocities and accelerations of every moving joint.

    Revolute angles uniform in (−π, π), prismatic positions in (−1, 1), ``QPj`` and ``QDPj``
    uniform in ``(−scale, scale)``, by the robot's names.
    """
    out: dict[str, np.ndarray] = {}
    for frame, joint in zip(robot.frames[: robot.nj], robot.joints, strict=False):
        if frame.sigma == 2:
            continue
        span = np.pi if frame.sigma == 0 else 1.0
        out[frame.q.name] = rng.uniform(-span, span, count)
        for symbol in (joint.QP, joint.QDP):
            if getattr(symbol, "is_Symbol", False):
                out[symbol.name] = rng.uniform(-scale, scale, count)
    return out
