"""Test helpers for URDF: random URDF robots, the real robots of example-robot-data, and the
comparison of symoro's models with Pinocchio's own URDF loader.

Nothing here uses symoro's conversion: the reference is ``pin.buildModelFromXML`` on the
same text, configurations go to Pinocchio by joint name (a continuous joint takes cos q,
sin q), and every link is compared by name (``data.oMf`` of its BODY frame).
"""

from __future__ import annotations

import math
import os
import warnings
from functools import lru_cache
from importlib import metadata
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
import sympy

import symoro as sm
from symoro.core.equations import new_system
from symoro.core.frames import WORLD
from symoro.geometry.transforms import compose, transform_outputs
from symoro.io.urdf_mdh import UrdfWarning

__all__ = ["random_urdf", "robots_directory", "real_robot", "REAL_ROBOTS", "reference_model",
           "assert_same_robot", "random_configurations", "pin_vectors", "fast_world_dgm",
           "world_poses", "compare_kinematics", "compare_dynamics", "compare_floating",
           "FLOATING_ROBOTS", "compare_inertia", "compare_ddm"]


def _fmt(values) -> str:
    return " ".join(repr(float(v)) for v in values)


def _box_inertia(rng: np.random.Generator, mass: float) -> np.ndarray:
    sides = rng.uniform(0.02, 0.4, 3)
    return mass / 12.0 * np.diag([sides[1] ** 2 + sides[2] ** 2, sides[0] ** 2 + sides[2] ** 2,
                                  sides[0] ** 2 + sides[1] ** 2])


def random_urdf(rng: np.random.Generator, n: int, *, tree: bool = True,
                fixed: float = 0.2, prismatic: float = 0.2, continuous: float = 0.15,
                special: float = 0.5, name: str = "random", base_inertia: bool = False,
                massless: float = 0.15) -> str:
    """A random URDF of ``n`` joints (some fixed) with valid inertias.

    With probability ``special`` a joint's origin angles are multiples of π/2 and its axis a
    signed coordinate axis, and its offset may vanish, so that consecutive axes are often
    parallel, intersecting or collinear: the special cases of the common normal.
    """
    links = ['<link name="base"/>']
    if base_inertia:  # a floating base's trunk: its inertial off the link frame
        J = _box_inertia(rng, 8.0)
        links = [f'<link name="base"><inertial><origin xyz="{_fmt(rng.uniform(-0.1, 0.1, 3))}" '
                 f'rpy="{_fmt(rng.uniform(-3, 3, 3))}"/><mass value="8.0"/><inertia '
                 f'ixx="{float(J[0, 0])!r}" ixy="0" ixz="0" iyy="{float(J[1, 1])!r}" iyz="0" '
                 f'izz="{float(J[2, 2])!r}"/></inertial></link>']
    joints = []
    for k in range(1, n + 1):
        parent = f"link{int(rng.integers(0, k)) if tree else k - 1}".replace("link0", "base")
        draw = rng.uniform()
        kind = ("fixed" if draw < fixed else "prismatic" if draw < fixed + prismatic
                else "continuous" if draw < fixed + prismatic + continuous else "revolute")
        if rng.uniform() < special:
            rpy = rng.integers(-2, 3, 3) * math.pi / 2
            xyz = rng.choice([0.0, 0.0, 0.3, -0.2], 3) * (rng.uniform() < 0.8)
            axis = np.zeros(3)
            axis[rng.integers(0, 3)] = rng.choice([-1.0, 1.0])
        else:
            rpy = rng.uniform(-math.pi, math.pi, 3)
            xyz = rng.uniform(-0.4, 0.4, 3)
            axis = rng.normal(size=3)
            axis /= np.linalg.norm(axis)
        inertial = ""
        if rng.uniform() >= massless:
            mass = float(rng.uniform(0.2, 5.0))
            J = _box_inertia(rng, mass)
            inertial = (f'<inertial><origin xyz="{_fmt(rng.uniform(-0.2, 0.2, 3))}" '
                        f'rpy="{_fmt(rng.uniform(-3, 3, 3))}"/><mass value="{mass!r}"/>'
                        f'<inertia ixx="{float(J[0, 0])!r}" ixy="0" ixz="0" '
                        f'iyy="{float(J[1, 1])!r}" iyz="0" izz="{float(J[2, 2])!r}"/>'
                        '</inertial>')
        links.append(f'<link name="link{k}">{inertial}</link>')
        limit = ('<limit lower="-3" upper="3" effort="10" velocity="2"/>'
                 if kind in ("revolute", "prismatic") else "")
        dynamics = (f'<dynamics damping="{float(rng.uniform(0, 0.5))!r}" '
                    f'friction="{float(rng.uniform(0, 0.3))!r}"/>' if kind != "fixed" else "")
        joints.append(
            f'<joint name="j{k}" type="{kind}"><parent link="{parent}"/>'
            f'<child link="link{k}"/><origin xyz="{_fmt(xyz)}" rpy="{_fmt(rpy)}"/>'
            f'<axis xyz="{_fmt(axis)}"/>{limit}{dynamics}</joint>')
    return f'<robot name="{name}">' + "".join(links + joints) + "</robot>"


# -- example-robot-data -----------------------------------------------------------------------

def robots_directory() -> Path:
    """Where ``example-robot-data`` put its robots (skips the test when it is missing,
    fails under CI, which must install it)."""
    try:
        share = metadata.distribution("example-robot-data").locate_file(
            "cmeel.prefix/share/example-robot-data/robots")
    except metadata.PackageNotFoundError:
        if os.environ.get("CI"):
            raise
        pytest.skip("example-robot-data is not installed (pip install -e '.[robots]')")
    return Path(str(share))


def _locked(*names: str) -> dict[str, dict[str, float]]:
    return {"lock": {name: 0.0 for name in names}}


#: The real robots of the tests: file, and options of read_urdf (joints held fixed:
#: grippers; mimic joints).
REAL_ROBOTS: dict[str, tuple[str, dict]] = {
    "ur3": ("ur_description/urdf/ur3_robot.urdf", {}),
    "ur5": ("ur_description/urdf/ur5_robot.urdf", {}),
    "ur10": ("ur_description/urdf/ur10_robot.urdf", {}),
    "panda": ("panda_description/urdf/panda.urdf",
              _locked("panda_finger_joint1", "panda_finger_joint2")),
    "panda_fingers": ("panda_description/urdf/panda.urdf", {"mimic": "independent"}),
    "kinova": ("kinova_description/robots/kinova.urdf", {}),
    "xarm7": ("xarm_description/urdf/xarm7.urdf", {}),
    "z1": ("z1_description/urdf/z1.urdf", {}),
    "so100": ("so_arm_description/urdf/so100.urdf", {}),
    "double_pendulum": ("double_pendulum_description/urdf/double_pendulum_continuous.urdf",
                        {}),
    "finger_edu": ("finger_edu_description/robots/finger_edu.urdf", {}),
    "talos_left_arm": ("talos_data/robots/talos_left_arm.urdf", {}),
    "baxter": ("baxter_description/urdf/baxter.urdf",
               _locked("l_gripper_l_finger_joint", "l_gripper_r_finger_joint",
                       "r_gripper_l_finger_joint", "r_gripper_r_finger_joint")),
    "solo12": ("solo_description/robots/solo12.urdf", {}),
    "go1": ("go1_description/urdf/go1.urdf", {}),
    "tiago_no_hand": ("tiago_description/robots/tiago_no_hand.urdf", {}),
}


def _read_quietly(path: str, **options) -> sm.UrdfMapping:
    with warnings.catch_warnings():  # xarm7 and so100 write pi/2 as 1.5708: kept exact
        warnings.simplefilter("ignore", UrdfWarning)
        return sm.read_urdf(robots_directory() / path, **options)


@lru_cache(maxsize=None)
def real_robot(name: str) -> sm.UrdfMapping:
    path, options = REAL_ROBOTS[name]
    return _read_quietly(path, **options)


def assert_same_robot(a: sm.Robot, b: sm.Robot, rtol: float = 1e-11) -> None:
    """The same robot: structure, symbols, exact zeros and right angles identical, numbers
    equal to ``rtol`` (a file round trip recomputes them in floating point, and they keep
    12 digits: one may round the other way)."""
    assert (a.name, a.nl, a.nj, a.nf, a.structure) == (b.name, b.nl, b.nj, b.nf, b.structure)

    def same(x: sympy.Expr, y: sympy.Expr, where: str) -> None:
        difference = sympy.expand(x - y)
        assert not difference.free_symbols, f"{where}: {x} != {y}"
        size = max([1.0] + [abs(float(v)) for v in (x, y) if v.is_Number])
        assert abs(float(difference)) <= rtol * size, f"{where}: {x} != {y}"
        assert (x == 0) == (y == 0), f"{where}: {x} != {y}"

    for rows_a, rows_b in ((a.frames, b.frames), (a.links, b.links), (a.joints, b.joints)):
        for row_a, row_b in zip(rows_a, rows_b, strict=True):
            for key, x in vars(row_a).items():
                y = getattr(row_b, key)
                if isinstance(x, int):
                    assert x == y, f"{key} of {row_a}"
                else:
                    same(x, y, f"{key}, {type(row_a).__name__} {row_a.j}")
    for key in ("G", "Z", "W0", "WP0", "V0", "VP0"):
        for k, (x, y) in enumerate(zip(getattr(a, key), getattr(b, key), strict=True)):
            same(x, y, f"{key}[{k}]")


# -- the reference ------------------------------------------------------------------------------

def reference_model(mapping: sm.UrdfMapping):
    """Pinocchio's model of the mapping's URDF text, locked joints reduced away; a
    free-flyer root joint for a floating robot."""
    if mapping.robot.is_floating:
        model = pin.buildModelFromXML(mapping.document.text, pin.JointModelFreeFlyer())
    else:
        model = pin.buildModelFromXML(mapping.document.text)
    if mapping.locked:
        q = pin.neutral(model)
        ids = [model.getJointId(name) for name in mapping.locked]
        for joint_id, value in zip(ids, mapping.locked.values(), strict=True):
            q[model.joints[joint_id].idx_q] = value
        model = pin.buildReducedModel(model, ids, q)
    return model


def random_configurations(rng: np.random.Generator, robot: sm.Robot, count: int
                          ) -> dict[str, np.ndarray]:
    """``count`` random values of every joint variable, velocity and acceleration."""
    values: dict[str, np.ndarray] = {}
    for j in robot.moving_joints:
        values[robot.frame(j).q.name] = rng.uniform(-math.pi, math.pi, count)
        values[robot.joint(j).QP.name] = rng.uniform(-2, 2, count)
        values[robot.joint(j).QDP.name] = rng.uniform(-3, 3, count)
    return values


def pin_vectors(model, mapping: sm.UrdfMapping, values: dict[str, np.ndarray], k: int):
    """Configuration k as Pinocchio's (q, v, a), by joint name."""
    robot = mapping.robot
    q, v, a = pin.neutral(model), np.zeros(model.nv), np.zeros(model.nv)
    for name, j in mapping.joints.items():
        joint = model.joints[model.getJointId(name)]
        x = values[robot.frame(j).q.name][k]
        if joint.nq == 2:
            q[joint.idx_q:joint.idx_q + 2] = math.cos(x), math.sin(x)
        else:
            q[joint.idx_q] = x
        v[joint.idx_v] = values[robot.joint(j).QP.name][k]
        a[joint.idx_v] = values[robot.joint(j).QDP.name][k]
    return q, v, a


def fast_world_dgm(robot: sm.Robot) -> sm.Model:
    """symoro's fast DGM ``-1Tj`` (world, Z included) of every frame, in one equation
    system: the partial products of shared branches are named once (guide §2.2.3)."""
    es = new_system(robot)
    blocks = [transform_outputs(es, f"Tw_{j}_", compose(robot, es, WORLD, j, customise=True))
              for j in range(1, robot.nf + 1)]
    return es.model("fgm", sympy.Matrix.vstack(*blocks), robot=robot,
                    title=f"Fast DGM of every frame of {robot.name}")


def world_poses(robot: sm.Robot, values: dict[str, np.ndarray]) -> dict[int, np.ndarray]:
    """symoro's DGM ``-1Tj`` of every frame j (0: Z), batch × 4 × 4."""
    model = fast_world_dgm(robot)
    stacked = model.numeric({s.name: values[s.name] for s in model.inputs}, axes="last")
    count = len(next(iter(values.values())))
    stacked = np.broadcast_to(stacked, stacked.shape[:2] + (count,))
    poses = {0: np.broadcast_to(np.array([float(v) for v in robot.Z]).reshape(4, 4),
                                (count, 4, 4))}
    for j in range(1, robot.nf + 1):
        poses[j] = np.moveaxis(stacked[4 * j - 4:4 * j], -1, 0)
    return poses


def compare_kinematics(mapping: sm.UrdfMapping, rng: np.random.Generator, count: int = 20
                       ) -> float:
    """Largest difference between every URDF link's world pose by symoro's DGM and by
    Pinocchio, over ``count`` random configurations."""
    model = reference_model(mapping)
    data = model.createData()
    values = random_configurations(rng, mapping.robot, count)
    poses = world_poses(mapping.numeric_robot, values)
    error = 0.0
    for k in range(count):
        q, _, _ = pin_vectors(model, mapping, values, k)
        pin.framesForwardKinematics(model, data, q)
        for name, placement in mapping.links.items():
            ours = poses[placement.frame][k] @ placement.offset
            theirs = data.oMf[model.getFrameId(name, pin.BODY)].homogeneous
            error = max(error, float(np.abs(ours - theirs).max()))
    return error


def compare_dynamics(mapping: sm.UrdfMapping, rng: np.random.Generator, count: int = 20
                     ) -> float:
    """Largest relative difference between symoro's IDM and Pinocchio's ``rnea`` plus the
    damping and friction Pinocchio read from the URDF, over ``count`` random states."""
    model = reference_model(mapping)
    data = model.createData()
    robot = mapping.numeric_robot
    values = random_configurations(rng, robot, count)
    idm = sm.idm(robot)
    torques = idm.compile()(**{s.name: values[s.name] for s in idm.inputs})
    error = 0.0
    for k in range(count):
        q, v, a = pin_vectors(model, mapping, values, k)
        tau = pin.rnea(model, data, q, v, a)
        for name, j in mapping.joints.items():
            i = model.joints[model.getJointId(name)].idx_v
            reference = tau[i] + model.damping[i] * v[i] + model.friction[i] * np.sign(v[i])
            ours = float(np.broadcast_to(torques[f"GAM{j}"], count)[k])
            error = max(error, abs(ours - reference) / max(1.0, abs(reference)))
    return error


# -- floating bases: Pinocchio's free flyer ------------------------------------------------------

#: Legged robots and humanoids of example-robot-data on a floating base (file, options).
FLOATING_ROBOTS: dict[str, tuple[str, dict]] = {
    "solo12": ("solo_description/robots/solo12.urdf", {}),
    "bolt": ("bolt_description/robots/bolt.urdf", {}),
    "go1": ("go1_description/urdf/go1.urdf", {}),
    "anymal_c": ("anymal_c_simple_description/urdf/anymal.urdf", {}),
    "hyq": ("hyq_description/robots/hyq_no_sensors.urdf", {}),
    "icub": ("icub_description/robots/icub_reduced.urdf", {}),
    "talos": ("talos_data/robots/talos_reduced.urdf", {}),
}


@lru_cache(maxsize=None)
def floating_robot(name: str) -> sm.UrdfMapping:
    path, options = FLOATING_ROBOTS[name]
    return _read_quietly(path, floating=True, **options)


def _random_quaternion(rng: np.random.Generator) -> np.ndarray:
    quaternion = rng.normal(size=4)
    return quaternion / np.linalg.norm(quaternion)


def _relative(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.abs(a - b).max() / max(1.0, float(np.abs(b).max())))


def compare_floating(mapping: sm.UrdfMapping, rng: np.random.Generator, count: int = 3
                     ) -> dict[str, float]:
    """Largest relative differences of the floating IDM, DDM and base wrench with
    Pinocchio's free-flyer ``rnea`` and ``crba``/``nle`` over ``count`` random states.

    - IDM: from (q, q̇, q̈, base twist) symoro gives the base acceleration and Γ; ``rnea``
      at that base acceleration gives a zero base wrench and Γ less the friction;
    - DDM: from Γ symoro's base and joint accelerations ``a`` satisfy
      ``‖A a + h − τ‖ ≤ ε ‖τ‖`` with Pinocchio's A and h (``crba``, ``nle``);
    - base wrench: for a given base acceleration, the wrench and Γ equal ``rnea``'s.
    """
    from symoro.interop.pinocchio import free_flyer_acceleration, free_flyer_values

    model = reference_model(mapping)
    data = model.createData()
    robot = mapping.numeric_robot
    values = random_configurations(rng, robot, count)
    idm = sm.idm(robot, world=False).compile()
    ddm = sm.ddm(robot, world=False).compile()
    wrench = sm.idm(robot, tree=True).compile()
    errors = {"idm": 0.0, "ddm": 0.0, "wrench": 0.0}
    for k in range(count):
        q, v, a = pin_vectors(model, mapping, values, k)
        q[3:7] = _random_quaternion(rng)
        q[:3] = rng.normal(size=3)
        v[:6] = rng.uniform(-1.5, 1.5, 6)
        a[:6] = rng.uniform(-2, 2, 6)
        state = {name: float(column[k]) for name, column in values.items()}
        state.update(free_flyer_values(robot, q, v, a, model.gravity.linear))
        friction = model.damping * v + model.friction * np.sign(v)
        # IDM: the base acceleration it finds makes Pinocchio's base wrench vanish
        out = idm(**{s: state[s] for s in idm.inputs})
        base = free_flyer_acceleration(v, [out[f"VPB{i}"] for i in (1, 2, 3)],
                                       [out[f"WPB{i}"] for i in (1, 2, 3)])
        tau = pin.rnea(model, data, q, v, np.concatenate([base, a[6:]]))
        ours = np.zeros(model.nv)
        for name, j in mapping.joints.items():
            ours[model.joints[model.getJointId(name)].idx_v] = out[f"GAM{j}"]
        expected = tau + friction
        expected[:6] = 0.0
        errors["idm"] = max(errors["idm"], _relative(ours, expected))
        # DDM: A a + h = τ with Pinocchio's A and h
        gam = {f"GAM{j}": float(ours[model.joints[model.getJointId(name)].idx_v])
               for name, j in mapping.joints.items()}
        state.update(gam)
        out = ddm(**{s: state[s] for s in ddm.inputs})
        acc = np.zeros(model.nv)
        acc[:6] = free_flyer_acceleration(v, [out[f"VPB{i}"] for i in (1, 2, 3)],
                                          [out[f"WPB{i}"] for i in (1, 2, 3)])
        for name, j in mapping.joints.items():
            acc[model.joints[model.getJointId(name)].idx_v] = out[f"QDP{j}"]
        A = pin.crba(model, data, q)
        A = np.triu(A) + np.triu(A, 1).T
        h = pin.nle(model, data, q, v)
        torque = ours - friction
        torque[:6] = 0.0
        residual = A @ acc + h - torque
        errors["ddm"] = max(errors["ddm"], float(np.linalg.norm(residual)
                                                 / max(1.0, float(np.linalg.norm(h)))))
        # base wrench for the given base acceleration a[:6]
        out = wrench(**{s: state[s] for s in wrench.inputs})
        tau = pin.rnea(model, data, q, v, a) + friction
        ours = np.zeros(model.nv)
        ours[:6] = [out[name] for name in sm.dynamics.floating.BASE_WRENCH]
        for name, j in mapping.joints.items():
            ours[model.joints[model.getJointId(name)].idx_v] = out[f"GAM{j}"]
        errors["wrench"] = max(errors["wrench"], _relative(ours, tau))
    return errors


def _joint_index(model, mapping: sm.UrdfMapping) -> dict[int, int]:
    """MDH frame of each joint -> its velocity index in Pinocchio's model."""
    return {j: model.joints[model.getJointId(name)].idx_v for name, j in mapping.joints.items()}


def compare_inertia(mapping: sm.UrdfMapping, rng: np.random.Generator, count: int = 3
                    ) -> float:
    """Largest relative difference of symoro's inertia matrix A and Pinocchio's ``crba``
    (plus the rotor inertias, none in a URDF) over ``count`` configurations."""
    model = reference_model(mapping)
    data = model.createData()
    robot = mapping.numeric_robot
    values = random_configurations(rng, robot, count)
    inm = sm.inertia_matrix(robot)
    index = _joint_index(model, mapping)
    joints = list(robot.moving_joints)
    error = 0.0
    for k in range(count):
        q, _, _ = pin_vectors(model, mapping, values, k)
        theirs = pin.crba(model, data, q)
        theirs = np.triu(theirs) + np.triu(theirs, 1).T
        rows = [index[j] for j in joints]
        ours = inm.numeric({s.name: values[s.name][k] for s in inm.inputs})
        error = max(error, _relative(ours, theirs[np.ix_(rows, rows)]))
    return error


def compare_ddm(mapping: sm.UrdfMapping, rng: np.random.Generator, count: int = 2) -> float:
    """Largest backward error ‖A q̈ + h − τ‖ / (‖A‖ ‖q̈‖ + ‖h‖ + ‖τ‖) of symoro's DDM q̈
    with Pinocchio's A and h (``crba``, ``nle``): the DDM's own equation, which holds
    whatever cond(A) (q̈ itself can only match ``aba`` to about cond(A)·1e-16)."""
    model = reference_model(mapping)
    data = model.createData()
    robot = mapping.numeric_robot
    values = random_configurations(rng, robot, count)
    ddm = sm.ddm(robot).compile()
    index = _joint_index(model, mapping)
    error = 0.0
    for k in range(count):
        q, v, _ = pin_vectors(model, mapping, values, k)
        torque = rng.uniform(-5, 5, model.nv)
        state = {name: float(column[k]) for name, column in values.items()}
        friction = model.damping * v + model.friction * np.sign(v)
        for j, i in index.items():
            state[robot.joint(j).GAM.name] = float(torque[i] + friction[i])
        out = ddm(**{name: state[name] for name in ddm.inputs})
        acc = np.zeros(model.nv)
        for j, i in index.items():
            acc[i] = out[f"QDP{j}"]
        A = pin.crba(model, data, q)
        A = np.triu(A) + np.triu(A, 1).T
        h = pin.nle(model, data, q, v)
        residual = A @ acc + h - torque
        # the backward error: a light finger makes q̈ large and A ill-conditioned, and then
        # the residual of any float64 solution scales with ‖A‖ ‖q̈‖, not with ‖τ‖
        scale = np.linalg.norm(A, 2) * np.linalg.norm(acc) + np.linalg.norm(h) \
            + np.linalg.norm(torque)
        error = max(error, float(np.linalg.norm(residual) / scale))
    return error
