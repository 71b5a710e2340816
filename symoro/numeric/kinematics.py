"""World transforms of every frame of a robot, numerically (guide eq. 1.3, §2.2.4).

:class:`FrameKinematics` compiles the symbolic transforms ``0Tj`` of
:func:`symoro.geometry.transforms.transform` once per frame, binds the numeric parameters
once (:class:`~symoro.runtime.result.ResultFunction`) and returns ``Z · 0Tj`` for joint values
that may be arrays: the viewer moves its scene with it, the workspace plot sweeps a grid and
:func:`~symoro.numeric.simulation.energies` differentiates it.

Examples
--------
>>> from symoro.robot import Robot
>>> kin = FrameKinematics(Robot.serial(2, d=[0, 1]))
>>> T = kin.world({"th1": 0.0, "th2": 0.0})
>>> T.shape, float(T[2][0, 3])
((3, 4, 4), 1.0)
"""

from __future__ import annotations

from typing import Any, Mapping

import numpy as np

from symoro.geometry.transforms import transform
from symoro.robot import Robot
from symoro.runtime.result import ResultFunction
from symoro.runtime.values import names_to_values, number

__all__ = ["FrameKinematics"]


class FrameKinematics:
    """World transforms ``Z · 0Tj`` of every frame, from the compiled symbolic transforms.

    Parameters
    ----------
    robot : Robot
    values : mapping, optional
        Numbers for every symbol of the geometric table and of ``Z`` that is not a joint
        variable (e.g. :func:`symoro.robots.values`); joint values found there are ignored.

    Raises
    ------
    MissingValueError
        Naming the frame and the symbols without a value.

    Attributes
    ----------
    joint_names : tuple of str
        The joint variables, in joint order: the names :meth:`world` reads.
    Z : ndarray
        The numeric ``-1T0`` (guide §2.2.4).
    """

    def __init__(self, robot: Robot, values: Mapping[Any, float] | None = None) -> None:
        self.robot = robot
        self.values = names_to_values(values)
        self.joint_names = tuple(q.name for q in robot.joint_variables if q is not None)
        self.Z = np.array([number(v, self.values, "Z") for v in robot.Z]).reshape(4, 4)
        self.frames = [ResultFunction(transform(robot, 0, j), self.values,
                                      variables=self.joint_names, where=f"frame {j}")
                       for j in range(1, robot.nf + 1)]

    def world(self, q: Mapping[str, Any]) -> np.ndarray:
        """World transforms of frames 0..NF, shape ``(..., NF + 1, 4, 4)`` (broadcast over q).

        Joint variables missing from ``q`` are taken as zero; other names are ignored.
        """
        q = names_to_values(q)
        joints = {n: q.get(n, 0.0) for n in self.joint_names}
        shape = np.broadcast_shapes(*(np.shape(v) for v in joints.values()))
        out = np.empty(shape + (self.robot.nf + 1, 4, 4))
        out[..., 0, :, :] = self.Z
        for j, frame in enumerate(self.frames, start=1):
            out[..., j, :, :] = self.Z @ frame(joints)
        return out
