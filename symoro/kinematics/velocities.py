"""Link velocities [vel], accelerations [acc] and J̇q̇ [jpqp] by recursion (guide §2.4.7, §2.5.1).

For j = 1..NL, with i = a(j), ``jAi`` the transpose of ``iAj`` and ``iPj`` the origin of
frame j in frame i (guide eq. 2.28 and 2.32; σ̄ = 1 - σ, ``jaj = (0, 0, 1)``)::

    jωi = jAi iωi
    jωj = jωi + σ̄j q̇j jaj
    jVj = jAi (iVi + iωi × iPj) + σj q̇j jaj
    jω̇j = jAi iω̇i + σ̄j (q̈j jaj + jωi × q̇j jaj)
    iUi = ^iω̇i + ^iωi ^iωi
    jV̇j = jAi (iV̇i + iUi iPj) + σj (q̈j jaj + 2 jωi × q̇j jaj)

starting from the base velocities ``W0, V0`` and accelerations ``WP0, VP0`` of the robot
(zero for a fixed base).  Every quantity is a vector of link j in frame j; V and V̇ are the
velocity and the (classical) acceleration of the origin Oj.  J̇q̇ is the acceleration with
q̈ = 0 (guide §2.5.1), so that ``[V̇n; ω̇n] = Jn q̈ + J̇n q̇`` (eq. 2.31).

Names follow SYMORO (guide §5.6.4–5.6.6): ``W32`` (ω, component 3, link 2), ``V32``,
``WP32``, ``VP32``, ``WI32`` (``jωi``), ``U123`` (element (1, 2) of ``U3``), and ``VPJ32``,
``WPJ32`` for the partial accelerations of J̇q̇.

Examples
--------
>>> import symoro as sm
>>> robot = sm.Robot.serial(2, d=[0, 1])
>>> vel = sm.velocities(robot)
>>> vel.result[:, 1].T                          # (V; ω) of link 2
Matrix([[V12, V22, 0, 0, 0, W32]])
>>> float(vel.evaluate({"th2": 0.0, "QP1": 1.0, "QP2": 0.5})["V22"])
1.0
"""

from __future__ import annotations

import sympy

from symoro.core.equations import new_system
from symoro.core.frames import WORLD, frame_tag, orientations
from symoro.core.model import Model
from symoro.kinematics.recursion import LinkRecursion, LinkState, Names
from symoro.robot import Robot

__all__ = ["velocities", "accelerations", "jdot_qdot"]


def _links(robot: Robot) -> list[int]:
    return list(range(1, robot.nl + 1))


def velocities(robot: Robot) -> Model:
    """The velocities ω and V of every link, each in its own frame [vel] (guide eq. 2.28).

    Inputs: the joint positions, velocities ``QPj`` and the base velocities ``W0, V0``.

    Returns
    -------
    Model
        ``result`` is 6 × NL: column j is ``(V1j, V2j, V3j, W1j, W2j, W3j)`` (V then ω, as
        in the Jacobian).

    Examples
    --------
    >>> import symoro as sm
    >>> sm.velocities(sm.robots.load("planar2r")).outputs[:3]
    (W31, W32, V12)
    """
    es = new_system(robot)
    state = LinkRecursion(es, robot, velocity=True, accelerations=False,
                          names=Names(outputs=frozenset({"w", "v"}))).run()
    columns = [sympy.Matrix.vstack(state[j].v, state[j].w) for j in _links(robot)]
    return es.model("vel", sympy.Matrix.hstack(*columns), robot=robot,
                    title=f"Link velocities of {robot.name}").pruned()


def accelerations(robot: Robot) -> Model:
    """The accelerations ω̇ and V̇ of every link, each in its own frame [acc] (guide eq. 2.32).

    Inputs: joint positions, ``QPj``, ``QDPj`` and the base motion ``W0, V0, WP0, VP0``.
    V̇j is the acceleration of the origin Oj (its classical acceleration).

    Returns
    -------
    Model
        ``result`` is 6 × NL: column j is ``(VP1j, VP2j, VP3j, WP1j, WP2j, WP3j)``.

    Examples
    --------
    >>> import symoro as sm
    >>> acc = sm.accelerations(sm.Robot.serial(1, d=[1]))
    >>> acc.result.T                     # a link spinning about its own origin
    Matrix([[0, 0, 0, 0, 0, WP31]])
    """
    es = new_system(robot)
    state = LinkRecursion(es, robot, names=Names(outputs=frozenset({"wp", "vp"}))).run()
    columns = [sympy.Matrix.vstack(state[j].vp, state[j].wp) for j in _links(robot)]
    return es.model("acc", sympy.Matrix.hstack(*columns), robot=robot,
                    title=f"Link accelerations of {robot.name}").pruned()


def jdot_qdot(robot: Robot, n: int | None = None, i: int | None = None) -> Model:
    """J̇q̇ of frame n, the accelerations with q̈ = 0, projected on frame i [jpqp] (§2.5.1).

    The recursion of :func:`accelerations` along the chain to n with every ``QDPj = 0`` and
    no base acceleration (``WP0 = VP0 = 0``; the base velocities W0, V0 are kept).

    Parameters
    ----------
    n : int, optional
        The frame (default: the first terminal frame).
    i : int, optional
        Projection frame, -1 .. NF (default n).

    Returns
    -------
    Model
        ``result`` is 6 × 1: ``(VPJ; WPJ)`` of frame n in frame i (V̇ then ω̇), so that
        ``[iV̇n; iω̇n] = iJn q̈ + result``.

    Examples
    --------
    >>> import symoro as sm
    >>> sm.jdot_qdot(sm.robots.load("planar2r")).result.shape
    (6, 1)
    """
    n = robot.terminal_frames[0] if n is None else int(n)
    i = n if i is None else int(i)
    if not 1 <= n <= robot.nf:
        raise ValueError(f"{robot.name}: frame n = {n} does not exist (1..{robot.nf})")
    if not (i == WORLD or 0 <= i <= robot.nf):
        raise ValueError(f"{robot.name}: projection frame i = {i} does not exist")
    es = new_system(robot)
    chain = list(robot.chain(n))
    zero = sympy.zeros(3, 1)
    w0 = sympy.Matrix(robot.W0)
    start = LinkState(w=w0, wi=w0, v=sympy.Matrix(robot.V0), wp=zero, vp=zero)
    outputs = frozenset({"wp", "vp"}) if i == n else frozenset()
    state = LinkRecursion(es, robot, links=chain, start=start,
                          qdp={k: sympy.Integer(0) for k in chain},
                          names=Names(wp="WPJ", vp="VPJ", outputs=outputs,
                                      frames=frozenset({n}))).run()
    vp, wp = state[n].vp, state[n].wp
    tag = frame_tag(i)
    if i != n:
        R = orientations(robot, es, i, [n])[n].settled_axes(f"A{tag}_{n}_")
        vp = sympy.Matrix([es.output(es.name("VPJ", c, n) + f"_{tag}", x)
                           for c, x in enumerate(R * vp, start=1)])
        wp = sympy.Matrix([es.output(es.name("WPJ", c, n) + f"_{tag}", x)
                           for c, x in enumerate(R * wp, start=1)])
    result = sympy.Matrix.vstack(vp, wp)
    return es.model("jpqp", result, robot=robot,
                    title=f"J'q' of frame {n} in frame {tag} of {robot.name}").pruned()
