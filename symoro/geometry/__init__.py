"""Geometric models (guide chapter 2): transformation matrices, direct and inverse geometric
models, and the loop equations of closed chains.

- :func:`transform` — iTj [trm]; :func:`fast_dgm` — the fast DGM [fgm], customised;
  :func:`dgm` — the DGM of every terminal frame [dgm];
- :func:`igm` — the inverse geometric model by Paul's or Pieper's method, or numeric [igm];
- :func:`loop_constraints` [cgel], :func:`loop_solution` (closed forms of planar loops),
  :func:`solve_loops` (numeric), :class:`LoopResidual`.

>>> import symoro as sm
>>> from symoro.geometry import fast_dgm
>>> fast_dgm(sm.robots.load("rx90")).result.shape
(4, 4)
"""

from symoro.geometry.igm import IGMError, IGMModel, igm, pose_values
from symoro.geometry.loops import (
    LoopError,
    LoopResidual,
    loop_constraints,
    loop_solution,
    solve_loops,
)
from symoro.geometry.transforms import dgm, fast_dgm, transform

__all__ = ["transform", "fast_dgm", "dgm", "igm", "IGMModel", "IGMError", "pose_values",
           "loop_constraints", "loop_solution", "solve_loops", "LoopError", "LoopResidual"]
