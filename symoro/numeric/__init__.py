"""The numeric solvers, above the model packages: what is computed with compiled models.

- :mod:`.kinematics` — :class:`FrameKinematics`, the world transforms of every frame;
- :mod:`.loops` — :class:`LoopSolver`, the loop equations solved (closed form, then
  Levenberg–Marquardt, then least squares); with it, from the layers below,
  :class:`~symoro.geometry.loops.LoopResidual` and
  :func:`~symoro.runtime.solve.levenberg_marquardt`;
- :mod:`.ik` — the numeric inverse geometric model (damped least squares) and the numeric
  evaluation of the closed-form IGM behind :meth:`IGMModel.solutions
  <symoro.geometry.igm.IGMModel.solutions>`;
- :mod:`.trajectories` — :func:`quintic`, :func:`evaluate_along`;
- :mod:`.simulation` — :func:`simulate` (the DDM integrated), :func:`energies`.

Compiling a model is the runtime's work (:mod:`symoro.runtime`): the names that lived here
before (``ResultFunction``, ``CompiledModel``…) still import from this package for one
release, with a :class:`DeprecationWarning`.

>>> import numpy as np
>>> import symoro as sm
>>> from symoro.numeric import FrameKinematics
>>> robot = sm.robots.load("planar2r")
>>> frames = FrameKinematics(robot, sm.robots.values("planar2r"))
>>> frames.world({"th1": 0.0, "th2": 0.0}).shape[-2:]
(4, 4)
"""

from symoro import runtime as _runtime
from symoro.deprecation import moved
from symoro.geometry.loops import LoopResidual
from symoro.numeric.ik import igm_solver
from symoro.numeric.kinematics import FrameKinematics
from symoro.numeric.loops import LoopSolver
from symoro.numeric.simulation import energies, simulate
from symoro.numeric.trajectories import evaluate_along, quintic
from symoro.runtime.solve import levenberg_marquardt

__all__ = ["FrameKinematics", "igm_solver", "LoopSolver", "LoopResidual", "levenberg_marquardt",
           "quintic", "evaluate_along", "simulate", "energies"]

__getattr__ = moved("symoro.numeric", {_runtime: [
    "CompiledModel", "compile_model", "CBatchModel", "CompilerError", "CompilerNotFoundError",
    "ResultFunction", "MissingValueError", "number"]})
