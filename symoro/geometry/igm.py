"""The inverse geometric model [pau, pie]: Paul's and Pieper's methods, and a numeric one.

The problem (guide §2.3.2): find the joint variables of the chain from the base to frame n
such that ``0Tn(q) = U0``, the desired location::

    U0 = [[sx, nx, ax, Px],
          [sy, ny, ay, Py],
          [sz, nz, az, Pz],
          [ 0,  0,  0,  1]]

(for a world frame or an end-effector frame, ``U0 = Z^-1 · fTEd · E^-1``, eq. 2.7).

**Paul's method** (guide §2.3.3): premultiplying both sides by ``jT(j-1)`` one frame at a time
gives ``Uj = jT(j-1) U(j-1) = jTn`` (eq. 2.11, forward) and postmultiplying gives the backward
equations; the elements of these matrices are scanned for an equation of a known type in
one or two unknowns, solved, and the scan starts again with that joint known.  The types
recognised are those of guide table 2.1, detected from the form of the equation:

- type 1: ``X r = Y`` (a prismatic joint);
- type 2: ``X sin θ + Y cos θ = Z`` — two solutions (types 9 and 10 are its cases Y = 0
  and X = 0);
- type 3: two equations linear in ``cos θ, sin θ`` — one solution ``atan2``;
- types 4-8: two equations in two unknowns, linear in ``cos θj, sin θj`` (or in ``rj``):
  θj (rj) is eliminated, ``cos² + sin² = 1``, which leaves a type 2 equation (or a
  quadratic in r, Pieper's type 2 of table 2.2) in the other unknown; θj then follows as a
  type 3.

Every equation giving two solutions doubles the number of branches: all of them are kept,
so the model returns every solution (8 for the RX-90).  Robots with fewer than six joints
use only some columns of U0 (guide §2.3.5, ``use="aP"``, ``"P"``…); a joint that none of the
used elements depends on (the last joint of a planar 2R asked for a position) is left
free, its variable an input of the model (guide §2.3.4).

**Pieper's method** (guide §2.3.6): when the last three joints form a spherical wrist, the
position of the wrist centre depends on q1, q2, q3 only (eq. 2.12) and is solved first,
then the orientation ``3A0 [s n a] = 3A6`` (eq. 2.13); with three prismatic joints the
orientation (three revolute joints) comes first, then the position.  Both stages use the
same equation-type engine.

**Numeric method**: damped least squares on the DGM (``q += Jᵀ(JJᵀ + λ²I)⁻¹ e``, e the
position and orientation error) from a start point, for any robot.

Coverage, honestly: the closed forms are found for robots whose equations fall into the
types above — 6-dof robots with a spherical wrist (RX-90, Stanford, PUMA-like), three
prismatic joints, and the usual 2- and 3-dof arms; a general 6R robot has no such
equations (its IGM is a degree-16 polynomial, guide appendix 4.1) and :func:`igm` then raises
:class:`IGMError` pointing to ``method="numeric"``.  For closed loops the IGM is that of the
chain from the base to frame n; active joints off that chain follow from the loop
equations (:mod:`symoro.geometry.loops`).

The parts, one module each: this one holds the public API (:func:`igm`, :class:`IGMModel`,
:func:`pose_values`) and the choice of method; :mod:`symoro.geometry.igm_equations` writes
the equations Uj of Paul's method (eq. 2.11); :mod:`symoro.geometry.igm_types` recognises
and solves the equation types of table 2.1 and writes the solution branches;
:mod:`symoro.geometry.igm_methods` makes the stages of Paul's and Pieper's methods, the
reference configuration and the spherical wrist test.

Examples
--------
>>> import numpy as np
>>> import symoro as sm
>>> robot = sm.robots.load("rx90").subs(sm.robots.values("rx90"))
>>> model = sm.igm(robot)
>>> model.result.shape                          # eight solutions of six joints
(8, 6)
>>> q = np.array([0.3, -0.5, 0.8, 0.4, -0.6, 1.2])
>>> T = sm.fast_dgm(robot).numeric({f"th{k + 1}": q[k] for k in range(6)})
>>> solutions = model.solutions(T)
>>> solutions.shape, bool(np.min(np.abs(solutions - q).max(axis=1)) < 1e-9)
((8, 6), True)
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any, Callable, Mapping

import numpy as np

from symoro import services
from symoro.core.budget import Budget
from symoro.core.model import Model
from symoro.geometry.igm_equations import POSE_NAMES, _Var
from symoro.geometry.igm_methods import _chain, _solve_paul
from symoro.geometry.igm_types import IGMError, _instantiate
from symoro.geometry.transforms import fast_dgm
from symoro.robot import Robot

__all__ = ["igm", "IGMModel", "IGMError", "POSE_NAMES", "pose_values", "METHODS"]

METHODS = ("paul", "pieper", "numeric")


def pose_values(T: Any) -> dict[str, float]:
    """The pose inputs ``sx … Pz`` of a numeric 4 × 4 matrix (or a 3 × 4 one).

    Examples
    --------
    >>> import numpy as np
    >>> pose = np.eye(4)
    >>> pose[0, 3] = 0.5
    >>> values = pose_values(pose)
    >>> values["sx"], values["Px"], values["az"]
    (1.0, 0.5, 1.0)
    """
    T = np.asarray(T, dtype=float)
    if T.shape[0] < 3 or T.shape[1] != 4:
        raise ValueError(f"expected a 4 x 4 pose matrix, got shape {T.shape}")
    return {POSE_NAMES[r][c]: float(T[r, c]) for r in range(3) for c in range(4)}


# -- the model ---------------------------------------------------------------------------

@dataclass(frozen=True)
class IGMModel(Model):
    """A :class:`~symoro.core.model.Model` of the IGM, with :meth:`solutions` for numbers.

    For the closed-form methods ``result`` is m × n: row s is solution s, column k the
    variable of joint ``joints[k]``; outputs ``th1_1 … th6_8`` (variable, solution).  For
    the numeric method the equations are those of the fast DGM ``0Tn``, on whose Jacobian
    :func:`symoro.numeric.ik.igm_solver` iterates.

    Examples
    --------
    >>> import symoro as sm
    >>> model = sm.igm(sm.robots.load("stanford"))
    >>> model.joints, model.outputs[:2]
    ((1, 2, 3, 4, 5, 6), (th1_1, th2_1))
    >>> q = {"th1": 0.2, "th2": 0.5, "r3": 0.7, "th4": -0.4, "th5": 0.9, "th6": 0.3}
    >>> T = sm.fast_dgm(model.robot).numeric({**q, "RL2": 0.154})
    >>> [round(float(v), 6) for v in model.solutions(T, {"RL2": 0.154})[0]]   # q is solution 1
    [0.2, 0.5, 0.7, -0.4, 0.9, 0.3]
    """

    joints: tuple[int, ...] = ()
    method: str = "paul"
    frame: int = 0
    use: str = "snaP"
    steps: tuple[tuple[int, str, str], ...] = ()       # (joint, equation type, equation)

    def solver(self, values: Mapping[str, float] | None = None, *, start: Any = None,
               tol: float = 1e-9) -> Callable[[Any], Any]:
        """A function ``T -> solutions`` with the generated code compiled once.

        ``T`` is one 4 × 4 pose (the result is an (m, n) array) or a stack of them,
        shape (k, 4, 4) (the result is a list of k arrays).  See :meth:`solutions`; the
        numbers are computed by :func:`symoro.numeric.ik.igm_solver`.
        """
        # the numeric solvers sit above the model packages: they provide it (symoro.services)
        solver: Callable[[Any], Any] = services.lookup("igm.solver")(
            self, values, start=start, tol=tol)
        return solver

    def solutions(self, T: Any, values: Mapping[str, float] | None = None, *,
                  start: Any = None, tol: float = 1e-9) -> Any:
        """Every solution for the numeric pose T (4 × 4) as an (m, n) array.

        ``values`` gives the robot's symbolic parameters (e.g. ``robots.values("rx90")``);
        ``start`` the start point(s) of the numeric method (one row per start, default
        zeros).  Each solution is checked against the DGM on the used columns of T (error
        below ``1e3·tol``, relative to the size of the position), wrapped to (-π, π] for
        revolute joints, and duplicates are removed; an unreachable pose gives an empty
        (0, n) array.  A stack of poses (k, 4, 4) gives a list of k arrays.
        """
        return self.solver(values, start=start, tol=tol)(T)


# -- the request and the entry point ----------------------------------------------------

def _default_use(robot: Robot, variables: list[_Var], use: str | None) -> str:
    if use is None:
        count = len(variables)
        use = "snaP" if count >= 6 else ("aP" if count == 5 else "P")
    if not use or any(ch not in "snaP" for ch in use) or len(set(use)) != len(use):
        raise ValueError(f"use: a combination of the letters s, n, a, P, got {use!r}")
    return "".join(ch for ch in "snaP" if ch in use)


def _request(robot: Robot, method: str, n: int | None, use: str | None
             ) -> tuple[int, list[int], list[_Var], str]:
    """The checked terminal frame, the chain's frames and joints, and the columns of U0."""
    if method not in METHODS:
        raise ValueError(f"method: expected one of {', '.join(METHODS)}, got {method!r}")
    n = robot.terminal_frames[0] if n is None else int(n)
    if not 1 <= n <= robot.nf:
        raise ValueError(f"{robot.name}: frame n = {n} does not exist (1..{robot.nf})")
    frames, variables = _chain(robot, n)
    if not variables:
        raise IGMError(f"{robot.name}: no joint between the base and frame {n}")
    taken = robot.symbol_names() & {name for row in POSE_NAMES for name in row}
    if taken:
        raise ValueError(f"{robot.name}: parameter name(s) {', '.join(sorted(taken))} are "
                         "the pose inputs of the IGM; rename them")
    return n, frames, variables, _default_use(robot, variables, use)


def _numeric_igm(robot: Robot, n: int, joints: tuple[int, ...], use: str) -> IGMModel:
    """Damped least squares on the DGM: the model holds 0Tn and its Jacobian."""
    base = fast_dgm(robot, 0, n)
    fields = {f.name: getattr(base, f.name) for f in dataclasses.fields(Model)}
    fields.update(name="igm", title=f"Inverse geometric model of {robot.name} (numeric: "
                  f"damped least squares on 0T{n})")
    return IGMModel(**fields, joints=joints, method="numeric", frame=n, use=use)


def igm(robot: Robot, method: str = "paul", n: int | None = None, *,
        use: str | None = None, budget: Budget | None = None) -> IGMModel:
    """The inverse geometric model of the chain from the base to frame n.

    Parameters
    ----------
    robot : Robot
    method : {"paul", "pieper", "numeric"}
        Paul's method (guide §2.3.3, equation types of table 2.1), Pieper's (§2.3.6:
        spherical wrist or three prismatic joints), or damped least squares on the DGM.
    n : int, optional
        The terminal frame (default: the first terminal frame).  Fixed frames (σ = 2) on
        the chain, an end effector after the wrist included, are taken into account.
    use : str, optional
        The columns of U0 the solution must satisfy (guide §2.3.5): letters of ``"snaP"``;
        default ``"snaP"`` for six joints or more, ``"aP"`` for five, ``"P"`` below.
    budget : Budget, optional
        The work allowed to the closed forms (default ``Budget()``: see
        :mod:`symoro.core.budget`).

    Returns
    -------
    IGMModel
        Closed forms: ``result`` is m × n (every solution branch, row by row, for the
        joints ``model.joints``), inputs the pose ``sx … Pz`` and the robot's parameters;
        ``model.steps`` lists how each joint was solved.  ``model.solutions(T, values)``
        evaluates them for a numeric pose.

    Raises
    ------
    IGMError
        When the method finds no closed form (a general 6R robot): use ``"numeric"``.
    BudgetError
        When an expansion would exceed the budget (a parameter such as
        ``(1 + sqrt(2))**(10**6)``), before it is made, or the time budget is spent: give
        numeric values (``robot.subs(values)``) or use ``"numeric"``.

    Examples
    --------
    >>> import symoro as sm
    >>> model = sm.igm(sm.robots.load("stanford"))
    >>> model.result.shape                  # every solution branch: eight, of six joints
    (8, 6)
    >>> model.steps[2]                      # the prismatic joint 3, by an equation of type 1
    (3, 'type 1', 'U2[2,4]')
    """
    n, frames, variables, use = _request(robot, method, n, use)
    joints = tuple(v.j for v in variables)
    if method == "numeric":
        return _numeric_igm(robot, n, joints, use)
    budget = Budget() if budget is None else budget
    solver, registry = _solve_paul(robot, method, frames, variables, use, budget)
    es, result = _instantiate(robot, solver.steps, variables, registry)
    title = {"paul": "Paul's method", "pieper": "Pieper's method"}[method]
    model = es.model("igm", result, robot=robot,
                     title=f"Inverse geometric model of {robot.name} ({title}, 0T{n} = U0)"
                     ).pruned()
    fields = {f.name: getattr(model, f.name) for f in dataclasses.fields(Model)}
    steps = tuple((s.var.j, s.label, s.where) for s in solver.steps)
    return IGMModel(**fields, joints=joints, method=method, frame=n, use=use, steps=steps)
