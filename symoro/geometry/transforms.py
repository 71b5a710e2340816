"""Transformation matrices and the direct geometric model (guide §1.6 and §2.2).

The transform from a(j) to j is ``Rot(z,γj) Trans(z,bj) Rot(x,αj) Trans(x,dj) Rot(z,θj)
Trans(z,rj)`` (guide eq. 1.3); ``iTj`` along a tree path is the product of eq. 1.9, with the
inverse of each frame's transform on the way up.  Frame ``-1`` is the world frame: ``-1T0 = Z``
(guide §2.2.4).

The product is formed one elementary transform at a time.  Rotations about z are kept pending
while the next operation commutes with them or only needs their cosine and sine, so that
consecutive parallel revolute joints give ``C23 = cos(th2 + th3)`` directly (the angle-sum rule
of guide §2.2.2) instead of ``C2*C3 - S2*S3``.

Examples
--------
>>> import symoro as sm
>>> robot = sm.robots.load("planar2r")
>>> model = sm.transform(robot, 0, 2)
>>> model.result[0, 0]
T0_2_11
>>> dict(model.equations)[model.result[0, 0]]      # parallel axes: the angle-sum rule
C12
"""

from __future__ import annotations

from typing import Sequence

import sympy

from symoro.core.equations import EquationSystem, new_system
from symoro.core.frames import WORLD, RunningProduct, frame_tag, path_steps
from symoro.core.model import Model
from symoro.robot import Robot

__all__ = ["transform", "dgm", "fast_dgm", "compose", "transform_outputs", "frame_matrix"]


def _check_frame(robot: Robot, k: int) -> None:
    if not (k == WORLD or 0 <= k <= robot.nf):
        raise ValueError(f"{robot.name}: frame {k} does not exist "
                         f"(frames are -1 for the world, 0..{robot.nf})")


def compose(robot: Robot, es: EquationSystem, i: int, j: int, customise: bool,
            ) -> sympy.Matrix:
    """``iTj`` along the tree path (guide eq. 1.9) as a 4×4 matrix in ``es``'s names.

    With ``customise`` every partial product ``iTk`` is named element by element
    (``T0_3_11``…), the fast geometric model's intermediate variables (guide §2.2.3).
    """
    _check_frame(robot, i)
    _check_frame(robot, j)
    product = RunningProduct(es)
    steps = path_steps(robot, i, j)
    for n, (frame, ops) in enumerate(steps):
        product.apply_all(ops)
        if customise and n < len(steps) - 1:
            product.name_all(f"T{frame_tag(i)}_{frame_tag(frame)}_")
    return product.matrix()


def transform_outputs(es: EquationSystem, prefix: str, T: sympy.Matrix) -> sympy.Matrix:
    """The first three rows of T declared outputs ``{prefix}{r}{c}``; the last row as is."""
    return sympy.Matrix(4, 4, [es.output(f"{prefix}{r + 1}{c + 1}", T[r, c]) if r < 3
                               else T[r, c] for r in range(4) for c in range(4)])


def frame_matrix(robot: Robot, j: int) -> sympy.Matrix:
    """``a(j)Tj`` as a plain SymPy matrix in cos/sin of the parameters (guide eq. 1.3)."""
    es = EquationSystem()
    T = compose(robot, es, robot.frame(j).ant, j, customise=False)
    return T.xreplace({s: rhs for s, rhs in es.equations})


def transform(robot: Robot, i: int, j: int) -> Model:
    """The transformation matrix ``iTj`` between any two frames [trm].

    The path goes up the tree from i to the common ancestor and down to j (guide eq. 1.9);
    frame -1 is the world frame (``-1T0 = Z``).  Entries are expanded in ``Cj``/``Sj``.

    Parameters
    ----------
    robot : Robot
    i, j : int
        Frames, -1 (world) .. NF.

    Returns
    -------
    Model
        ``result`` is the 4×4 matrix ``iTj``; outputs ``T{i}_{j}_{rc}``.

    Examples
    --------
    >>> import symoro as sm
    >>> T = sm.transform(sm.robots.load("rx90"), 0, 6)
    >>> T.result.shape
    (4, 4)
    """
    es = new_system(robot)
    T = compose(robot, es, i, j, customise=False)
    result = transform_outputs(es, f"T{frame_tag(i)}_{frame_tag(j)}_", T)
    return es.model("trm", result, robot=robot,
                    title=f"Transformation matrix {i}T{j} of {robot.name}")


def _default_frames(robot: Robot, frames: Sequence[int] | int | None) -> tuple[int, ...]:
    if frames is None:
        return robot.terminal_frames
    if isinstance(frames, int):
        return (frames,)
    return tuple(frames)


def dgm(robot: Robot, frames: Sequence[int] | int | None = None, *,
        world: bool = False) -> Model:
    """The direct geometric model: ``0Tj`` (or ``Z·0Tj`` with ``world``) of terminal frames.

    ``result`` stacks the 4×4 matrices of the frames asked for (4m × 4).

    >>> import symoro as sm
    >>> sm.dgm(sm.robots.load("rx90")).result.shape
    (4, 4)

    Examples
    --------
    >>> import symoro as sm
    >>> sm.dgm(sm.robots.load("planar2r")).result.shape
    (4, 4)
    """
    es = new_system(robot)
    base = WORLD if world else 0
    blocks = []
    for j in _default_frames(robot, frames):
        T = compose(robot, es, base, j, customise=False)
        blocks.append(transform_outputs(es, f"T{frame_tag(base)}_{j}_", T))
    return es.model("dgm", sympy.Matrix.vstack(*blocks), robot=robot,
                    title=f"Direct geometric model of {robot.name}")


def fast_dgm(robot: Robot, i: int = 0, j: int | None = None) -> Model:
    """The fast direct geometric model ``iTj`` with intermediate variables [fgm] (guide §2.2.3).

    Each frame's partial product ``iTk`` is named element by element (``T0_3_11``…), so the
    cost grows linearly with the number of frames.

    >>> import symoro as sm
    >>> model = sm.fast_dgm(sm.robots.load("rx90"))
    >>> model.ops().mul < sm.transform(sm.robots.load("rx90"), 0, 6).ops().mul
    True

    Examples
    --------
    >>> import symoro as sm
    >>> model = sm.fast_dgm(sm.robots.load("planar2r"))
    >>> model.result.shape
    (4, 4)
    """
    if j is None:
        j = robot.terminal_frames[0]
    es = new_system(robot)
    T = compose(robot, es, i, j, customise=True)
    result = transform_outputs(es, f"T{frame_tag(i)}_{frame_tag(j)}_", T)
    return es.model("fgm", result, robot=robot,
                    title=f"Fast direct geometric model {i}T{j} of {robot.name}")
