"""Trajectories: smooth point-to-point motions, and models evaluated along them.

* :func:`quintic` — the fifth-degree polynomial motion, at rest at both ends;
* :func:`evaluate_along` — a model's outputs along a trajectory, compiled once, arrays
  broadcast (e.g. the joint torques of the inverse dynamic model).

Examples
--------
>>> import numpy as np
>>> t = np.linspace(0.0, 1.0, 5)
>>> q, qd, qdd = quintic([0.0, 1.0], [1.0, -1.0], t)
>>> q.shape, q[:, -1].tolist()
((2, 5), [1.0, -1.0])
"""

from __future__ import annotations

from typing import Any, Mapping, Sequence

import numpy as np

from symoro.core.model import Model
from symoro.runtime.compiled import as_input

__all__ = ["quintic", "evaluate_along"]

Array = np.ndarray


def quintic(q0: Sequence[float], q1: Sequence[float], t: Array,
            ) -> tuple[Array, Array, Array]:
    """A fifth-degree point-to-point motion, at rest at both ends.

    ``q(t) = q0 + (q1 - q0) r(s)`` with ``s = (t - t0) / (tf - t0)`` and
    ``r = 10 s³ - 15 s⁴ + 6 s⁵``, so that velocity and acceleration vanish at both ends.
    Returns ``(q, qd, qdd)``, each of shape ``(len(q0), len(t))``.

    >>> q, qd, qdd = quintic([0.0], [2.0], np.array([0.0, 0.5, 1.0]))
    >>> q.round(6).tolist(), qd[0, [0, -1]].tolist()
    ([[0.0, 1.0, 2.0]], [0.0, 0.0])

    Examples
    --------
    >>> import numpy as np
    >>> from symoro.numeric import quintic
    >>> q, qd, qdd = quintic([0.0], [1.0], np.array([0.0, 0.5, 1.0]))
    >>> q
    array([[0. , 0.5, 1. ]])
    """
    t = np.asarray(t, dtype=float)
    duration = t[-1] - t[0]
    s = (t - t[0]) / duration
    r = 10 * s**3 - 15 * s**4 + 6 * s**5
    rd = (30 * s**2 - 60 * s**3 + 30 * s**4) / duration
    rdd = (60 * s - 180 * s**2 + 120 * s**3) / duration**2
    delta = (np.asarray(q1, dtype=float) - np.asarray(q0, dtype=float))[:, None]
    return (np.asarray(q0, dtype=float)[:, None] + delta * r, delta * rd, delta * rdd)


def evaluate_along(model: Model, values: Mapping[str, Any]) -> dict[str, Array]:
    """The outputs of a model along a trajectory: arrays in ``values`` broadcast.

    ``values`` holds every input of the model (parameters as numbers, joint variables and
    their derivatives as arrays); the model is compiled once (:meth:`Model.compile`).  Each
    output has the broadcast shape of the inputs, even one that depends on none of them.

    >>> import symoro as sm
    >>> model = sm.transform(sm.Robot.serial(1, d=[1.0]), 0, 1)
    >>> evaluate_along(model, {"th1": np.array([0.0, np.pi / 2])})["T0_1_11"].round(6)
    array([1., 0.])
    """
    function = model.compile()
    function.check(values)  # names every missing input
    arguments = {function.arguments[n]: as_input(values[n]) for n in function.inputs}
    shape = np.broadcast_shapes(*(np.shape(v) for v in arguments.values()))
    outputs = function.call(arguments)
    return {k: np.broadcast_to(np.asarray(v, dtype=float), shape) for k, v in outputs.items()}
