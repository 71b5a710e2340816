"""A Pinocchio model of an MDH robot, to compare symoro's models with an independent engine.

Frame j becomes the frame of a Pinocchio joint (``JointModelRZ`` if revolute, ``JointModelPZ``
if prismatic) placed in its parent's joint frame by ``Rot(z,γ) Trans(z,b) Rot(x,α) Trans(x,d)``
times the constant part of ``Rot(z,θ) Trans(z,r)`` (guide eq. 1.3: Rot(z) commutes with
Trans(z), so θ = q + θ0 splits).  Fixed frames (σ = 2) are folded into the placement of their
children and their links are appended to the moving parent.  SYMORO's inertia about Oj becomes
Pinocchio's inertia about the centre of mass, ``I_c = I_O − M (|c|² I − c cᵀ)`` with
``c = MS / M``; the rotor inertias IA are Pinocchio's ``armature``.  Friction and the wrench the
links exert on the environment have no place in Pinocchio's model: add ``FS sign(q̇) + FV q̇``
to its torques, and pass the wrench as ``fext`` with the opposite sign (force on the link).

Pinocchio is an optional dependency (``pip install pin``), imported when a model is built.

For URDF robots, :func:`urdf_reference` is Pinocchio's own model of the URDF a robot was
read from (the independent reference of :func:`symoro.load_urdf`), and :func:`urdf_twin` the
model Pinocchio's URDF loader makes of :func:`symoro.save_urdf`'s file.

Examples
--------
>>> import symoro as sm
>>> from symoro.interop.pinocchio import to_pinocchio
>>> twin = to_pinocchio(sm.robots.load("rx90"), sm.robots.values("rx90"))  # doctest: +SKIP
>>> twin.model.nq                                                           # doctest: +SKIP
6
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Mapping, Sequence

import numpy as np
import sympy

from symoro.core.frames import mdh_matrix, quaternion_rotation
from symoro.core.parallel_axis import inertia_about_com
from symoro.io.urdf_mdh import save_urdf
from symoro.robot import MOMENT_FIELDS, TRANSFORM_FIELDS, Robot

if TYPE_CHECKING:
    from symoro.io.urdf_mdh import UrdfMapping

__all__ = ["PinocchioTwin", "to_pinocchio", "UrdfTwin", "urdf_reference", "urdf_twin",
           "free_flyer_values", "free_flyer_acceleration", "quaternion_matrix"]


@dataclass(frozen=True)
class PinocchioTwin:
    """The Pinocchio model and where each MDH frame sits in it.

    ``joint_of[j]`` is the Pinocchio joint carrying frame j (0 for the base) and
    ``offset[j]`` the 4×4 placement of frame j in that joint's frame (identity for moving
    frames); ``joints`` lists the MDH joints in Pinocchio's q order.
    """

    model: Any
    joint_of: dict[int, int]
    offset: dict[int, np.ndarray]
    joints: tuple[int, ...]

    def configuration(self, values: Mapping[str, float], robot: Robot,
                      key: str = "q") -> np.ndarray:
        """q (``key="q"``), q̇ (``"QP"``), q̈ (``"QDP"``) or Γ (``"GAM"``) in Pinocchio's order."""
        return np.array([float(values[_state_name(robot, j, key)]) for j in self.joints])

    def frame_placement(self, data: Any, j: int) -> np.ndarray:
        """``0Tj`` from Pinocchio's data after ``forwardKinematics``."""
        return data.oMi[self.joint_of[j]].homogeneous @ self.offset[j]


def _state_name(robot: Robot, j: int, key: str) -> str:
    """The name of joint j's variable (``key="q"``), ``QP``, ``QDP`` or ``GAM`` symbol."""
    symbol = robot.frame(j).q if key == "q" else getattr(robot.joint(j), key)
    if not isinstance(symbol, sympy.Symbol):
        raise ValueError(f"{robot.name}: joint {j} has no {key} symbol")
    return symbol.name


def _number(value: sympy.Expr, where: str) -> float:
    if value.free_symbols:
        names = ", ".join(sorted(s.name for s in value.free_symbols))
        raise ValueError(f"{where}: needs a numeric value for {names} (pass values=...)")
    return float(value)


def _inertia(pin: Any, link: Any, j: int) -> Any:
    """Pinocchio's inertia of link j (about its centre of mass), None for a massless link."""
    mass = _number(link.M, f"M, link {j}")
    if mass <= 0:
        return None
    com = np.array([_number(getattr(link, k), f"{k}, link {j}") for k in MOMENT_FIELDS]) / mass
    inertia_o = np.array([[_number(x, f"inertia, link {j}") for x in row]
                          for row in link.inertia.tolist()])
    return pin.Inertia(mass, com, inertia_about_com(mass, com, inertia_o))


def to_pinocchio(robot: Robot, values: Mapping[str, float] | None = None) -> PinocchioTwin:
    """The Pinocchio twin of the (equivalent) tree of ``robot`` with numeric parameters.

    Parameters
    ----------
    robot : Robot
        A fixed-base robot; for closed loops only the equivalent tree (frames 1..NL) is built.
    values : mapping, optional
        Numeric values of the parameters (e.g. ``symoro.robots.values(name)``).

    Raises
    ------
    ImportError
        When Pinocchio is not installed.
    ValueError
        When a parameter has no numeric value, or the base is floating or mobile.
    """
    try:
        import pinocchio as pin  # why: optional dependency
    except ImportError as error:
        raise ImportError("to_pinocchio needs Pinocchio: pip install pin") from error
    if robot.has_moving_base:
        raise ValueError(f"{robot.name}: only fixed-base robots have a Pinocchio twin here")
    if values:
        robot = robot.subs({k: v for k, v in values.items()
                            if k not in {s.name for s in robot.state_symbols()}})
    model = pin.Model()
    model.gravity = pin.Motion(np.array([_number(g, "G") for g in robot.G]), np.zeros(3))
    joint_of: dict[int, int] = {0: 0}
    offset: dict[int, np.ndarray] = {0: np.eye(4)}
    joints = []
    armature = []
    for j in range(1, robot.nl + 1):
        frame, link = robot.frame(j), robot.link(j)
        at_zero = {frame.q: sympy.Integer(0)} if frame.q is not None else {}
        parameters = [_number(getattr(frame, key).xreplace(at_zero), f"{key}, frame {j}")
                      for key in TRANSFORM_FIELDS]
        placement = offset[frame.ant] @ mdh_matrix(*parameters)
        if frame.sigma == 2:
            joint_of[j], offset[j] = joint_of[frame.ant], placement
        else:
            joint = pin.JointModelRZ() if frame.sigma == 0 else pin.JointModelPZ()
            se3 = pin.SE3(placement[:3, :3].copy(), placement[:3, 3].copy())
            joint_of[j] = model.addJoint(joint_of[frame.ant], joint, se3, f"joint{j}")
            offset[j] = np.eye(4)
            joints.append(j)
            armature.append(_number(link.IA, f"IA, link {j}"))
        inertia = _inertia(pin, link, j)
        if inertia is not None:
            body = pin.SE3(offset[j][:3, :3].copy(), offset[j][:3, 3].copy())
            model.appendBodyToJoint(joint_of[j], inertia, body)
    model.armature = np.array(armature)
    return PinocchioTwin(model=model, joint_of=joint_of, offset=offset, joints=tuple(joints))


# -- URDF: Pinocchio's own URDF loader ---------------------------------------------------------

@dataclass(frozen=True)
class UrdfTwin:
    """A Pinocchio model built by Pinocchio's URDF loader, and the MDH joints in it.

    ``joints[j]`` is the name of the Pinocchio joint that is MDH joint j (a continuous URDF
    joint is Pinocchio's ``RUBZ``-like joint with two configuration entries, cos q and
    sin q).  Link placements are the URDF link frames in the URDF's world.
    """

    model: Any
    joints: dict[int, str]

    def _joint(self, j: int) -> Any:
        return self.model.joints[self.model.getJointId(self.joints[j])]

    def configuration(self, values: Mapping[str, Any], robot: Robot,
                      key: str = "q") -> np.ndarray:
        """q (``key="q"``: ``nq`` entries), q̇ (``"QP"``), q̈ (``"QDP"``): ``nv`` entries."""
        import pinocchio as pin  # why: optional dependency

        if key == "q":
            out = pin.neutral(self.model)
            for j in self.joints:
                joint, x = self._joint(j), float(values[_state_name(robot, j, "q")])
                if joint.nq == 2:
                    out[joint.idx_q:joint.idx_q + 2] = np.cos(x), np.sin(x)
                else:
                    out[joint.idx_q] = x
            return out
        out = np.zeros(self.model.nv)
        for j in self.joints:
            out[self._joint(j).idx_v] = float(values[_state_name(robot, j, key)])
        return out

    def joint_values(self, vector: np.ndarray) -> dict[int, float]:
        """A velocity-sized vector (e.g. ``rnea``'s torques) by MDH joint."""
        return {j: float(vector[self._joint(j).idx_v]) for j in self.joints}

    def link_placement(self, data: Any, link: str) -> np.ndarray:
        """The URDF link frame in the world, after ``pin.framesForwardKinematics``."""
        import pinocchio as pin  # why: optional dependency

        return data.oMf[self.model.getFrameId(link, pin.BODY)].homogeneous


def urdf_reference(mapping: "UrdfMapping") -> UrdfTwin:
    """Pinocchio's model of the URDF a robot was read from (``pin.buildModelFromXML`` on
    the same text), the locked joints held at their positions (``pin.buildReducedModel``).

    It shares nothing with symoro's conversion: the reference in tests and notebooks.
    """
    import pinocchio as pin  # why: optional dependency

    document = mapping.document
    if document is None:
        raise ValueError("the mapping holds no URDF document")
    model = pin.buildModelFromXML(document.text)
    if mapping.locked:
        q = pin.neutral(model)
        ids = []
        for name, value in mapping.locked.items():
            joint_id = model.getJointId(name)
            joint = model.joints[joint_id]
            if joint.nq == 2:
                q[joint.idx_q:joint.idx_q + 2] = np.cos(value), np.sin(value)
            else:
                q[joint.idx_q] = value
            ids.append(joint_id)
        model = pin.buildReducedModel(model, ids, q)
    return UrdfTwin(model=model, joints={j: name for name, j in mapping.joints.items()})


def urdf_twin(robot: Robot, values: Mapping[str, float] | None = None) -> UrdfTwin:
    """The Pinocchio twin of a robot through its URDF (:func:`symoro.save_urdf`, then
    Pinocchio's URDF loader), gravity ``|G|`` along the written world's −z.

    Its joints are ``joint{j}``; friction and the rotor inertia IA are not in Pinocchio's
    URDF model (see :func:`to_pinocchio` for a twin with IA as armature).
    """
    import pinocchio as pin  # why: optional dependency

    text = save_urdf(robot, values)
    model = pin.buildModelFromXML(text)
    numeric = robot.subs({k: v for k, v in (values or {}).items()
                          if k not in {s.name for s in robot.state_symbols()}})
    g = float(np.linalg.norm([_number(v, "G") for v in numeric.G]))
    model.gravity = pin.Motion(np.array([0.0, 0.0, -g]), np.zeros(3))
    return UrdfTwin(model=model, joints={j: f"joint{j}" for j in robot.moving_joints})


# -- the floating base: Pinocchio's free-flyer state and SYMORO's base quantities ---------------

def quaternion_matrix(quaternion: Sequence[float] | np.ndarray) -> np.ndarray:
    """The rotation of a unit quaternion given as Pinocchio stores it, ``(x, y, z, w)``.

    Examples
    --------
    >>> quaternion_matrix([0.0, 0.0, np.sin(np.pi / 4), np.cos(np.pi / 4)]).round(12)
    array([[ 0., -1.,  0.],
           [ 1.,  0.,  0.],
           [ 0.,  0.,  1.]])
    """
    x, y, z, w = (float(c) for c in quaternion)
    return quaternion_rotation(w, x, y, z)


def free_flyer_values(robot: Robot, q: Sequence[float], v: Sequence[float],
                      a: Sequence[float] | None = None,
                      gravity: Sequence[float] = (0.0, 0.0, -9.81)) -> dict[str, float]:
    """SYMORO's base quantities of a floating robot from a Pinocchio free-flyer state.

    Pinocchio's free flyer (the root joint of ``buildModelFromUrdf(path,
    JointModelFreeFlyer())``) holds the base position and unit quaternion ``(x, y, z, w)``
    in the world as the first 7 entries of q, and the base twist in the base frame,
    linear then angular, as the first 6 of v; its acceleration (the first 6 of a) is the
    derivative of that twist's components.  SYMORO's floating base (the paper's §IV-D,
    :func:`symoro.read_urdf` with ``floating=True``) takes, in frame 0: ``V0`` and ``W0``,
    the same twist; ``VP0`` the acceleration of O0, ``v̇ + ω × v``; ``WP0 = ω̇``; and
    gravity ``G = 0R_world g``.  The base position does not enter the dynamic models.

    Parameters
    ----------
    robot : Robot
        A floating robot; its ``V0``, ``W0``, ``VP0``, ``WP0`` and ``G`` symbols name the
        values returned.
    q, v : array_like
        Pinocchio's configuration and velocity (their first 7 and 6 entries are read).
    a : array_like, optional
        Pinocchio's acceleration; VP0 and WP0 are left out without it (the IDM of a
        floating robot computes them).
    gravity : array_like
        Gravity in the world (Pinocchio's ``model.gravity.linear``).

    Returns
    -------
    dict
        Symbol name -> value, ready for a model's ``numeric`` or ``compile``.

    Examples
    --------
    >>> import symoro as sm
    >>> robot = sm.robots.load("biped")
    >>> turned = [0.0, 0.0, 0.0, 0.0, 0.0, np.sin(np.pi / 4), np.cos(np.pi / 4)]
    >>> values = free_flyer_values(robot, turned, [1.0, 0.0, 0.0, 0.0, 0.0, 2.0])
    >>> [round(values[k], 9) for k in ("VX", "WZ", "G1", "G3")]
    [1.0, 2.0, 0.0, -9.81]
    """
    if not robot.is_floating:
        raise ValueError(f"{robot.name}: not a floating robot (read_urdf(..., floating=True))")
    position, velocity = np.asarray(q, dtype=float), np.asarray(v, dtype=float)
    if position.size < 7 or velocity.size < 6:
        raise ValueError(f"a free-flyer state has at least 7 positions and 6 velocities, got "
                         f"{position.size} and {velocity.size}")
    R = quaternion_matrix(position[3:7])
    linear, angular = velocity[:3], velocity[3:6]
    named = {"V0": linear, "W0": angular, "G": R.T @ np.asarray(gravity, dtype=float)}
    if a is not None:
        acceleration = np.asarray(a, dtype=float)
        named["VP0"] = acceleration[:3] + np.cross(angular, linear)
        named["WP0"] = acceleration[3:6]
    out: dict[str, float] = {}
    for key, vector in named.items():
        for symbol, value in zip(getattr(robot, key), vector, strict=True):
            if isinstance(symbol, sympy.Symbol):
                out[symbol.name] = float(value)
    return out


def free_flyer_acceleration(v: Sequence[float], vp0: Sequence[float],
                            wp0: Sequence[float]) -> np.ndarray:
    """Pinocchio's free-flyer acceleration (6 entries) from SYMORO's base accelerations.

    The inverse of :func:`free_flyer_values` for the outputs of a floating IDM or DDM
    (``VPB1..3``, ``WPB1..3``): Pinocchio's ``a[:3] = VP0 − ω × v``, ``a[3:] = WP0``.

    Examples
    --------
    >>> free_flyer_acceleration([1, 0, 0, 0, 0, 2], [0, 2, 0], [0, 0, 0]).tolist()
    [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    """
    twist = np.asarray(v, dtype=float)
    linear = np.asarray(vp0, dtype=float) - np.cross(twist[3:6], twist[:3])
    return np.concatenate([linear, np.asarray(wp0, dtype=float)])
