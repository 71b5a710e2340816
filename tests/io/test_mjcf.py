"""MJCF through MuJoCo (issue 20, item 8): dm_control's suite models against MuJoCo itself.

For each model of ``dm_control/suite`` that symoro reads (the others are refused with the
element named: equality constraints), at random states: every body's world pose equals
MuJoCo's ``mj_kinematics``; the IDM, less the friction and damping symoro adds, equals
``mj_inverse`` with passive forces, constraints and contacts disabled (the rotor inertias,
MuJoCo's ``armature``, in both); the inertia matrix equals ``mj_fullM``.  A floating base
(humanoid, fish, the CMU humanoid) gets MuJoCo's free-joint state converted here, not by
symoro: ``qvel[:3]`` is the world-frame velocity of the body origin and ``qvel[3:6]`` the
body-frame angular velocity, so V0 = Rᵀ v, W0 = ω, VP0 = Rᵀ a, WP0 = ω̇, G = Rᵀ g.  MJCF the
tests write check the joint kinds (several joints in one body, ``ref``, slides) and the
refusals.
"""

from __future__ import annotations

import os
import warnings

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")
dm_control = pytest.importorskip("dm_control")

import symoro as sm  # noqa: E402
from symoro.io.mjcf import read_mjcf  # noqa: E402

SUITE = os.path.join(os.path.dirname(dm_control.__file__), "suite")
READ = ["acrobot", "ball_in_cup", "cartpole", "cheetah", "finger", "fish", "hopper",
        "humanoid", "pendulum", "point_mass", "reacher", "swimmer", "walker"]
#: read, not compared: their models take minutes to generate (56 and 73 joints)
LARGE = ["humanoid_CMU", "dog"]
REFUSED = {"quadruped": "<equality>", "manipulator": "<equality>", "stacker": "<equality>"}
_FREE = 0


@pytest.fixture(autouse=True)
def _in_a_scratch_directory(tmp_path, monkeypatch):
    """MuJoCo writes its compiler's warnings on the suite's files (the reference models
    built here) to MUJOCO_LOG.TXT in the working directory: not the repository's."""
    monkeypatch.chdir(tmp_path)


def _read(source, **options) -> sm.UrdfMapping:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return read_mjcf(source, **options)


def _model(source: str):
    model = (mujoco.MjModel.from_xml_path(source) if source.endswith(".xml")
             else mujoco.MjModel.from_xml_string(source))
    bits = mujoco.mjtDisableBit
    passive = [getattr(bits, name) for name in ("mjDSBL_PASSIVE", "mjDSBL_SPRING",
                                                "mjDSBL_DAMPER") if hasattr(bits, name)]
    for bit in (*passive, bits.mjDSBL_CONSTRAINT, bits.mjDSBL_CONTACT):
        model.opt.disableflags |= int(bit)
    return model


def _quaternion_rotation(q: np.ndarray) -> np.ndarray:
    R = np.zeros(9)
    mujoco.mju_quat2Mat(R, q)
    return R.reshape(3, 3)


class _State:
    """A random MuJoCo state and its symoro values (joints by name, the free base)."""

    def __init__(self, model, mapping: sm.UrdfMapping, rng: np.random.Generator) -> None:
        robot = mapping.numeric_robot
        self.qpos, self.qvel = model.qpos0.copy(), np.zeros(model.nv)
        self.qacc = np.zeros(model.nv)
        self.values: dict[str, float] = {}
        self.index: dict[int, int] = {}  # MDH joint -> MuJoCo dof
        for j in range(model.njnt):
            name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j)
            qadr, vadr = int(model.jnt_qposadr[j]), int(model.jnt_dofadr[j])
            if int(model.jnt_type[j]) == _FREE:
                if not robot.is_floating:
                    continue
                quaternion = rng.normal(size=4)
                self.qpos[qadr:qadr + 7] = [*rng.normal(size=3), *quaternion / np.linalg.norm(
                    quaternion)]
                self.qvel[vadr:vadr + 6] = rng.uniform(-1, 1, 6)
                self.qacc[vadr:vadr + 6] = rng.uniform(-1, 1, 6)
                self.free = (qadr, vadr)
                continue
            if name not in mapping.joints:
                continue
            k = mapping.joints[name]
            self.index[k] = vadr
            self.qpos[qadr] = rng.uniform(-1, 1)
            self.qvel[vadr], self.qacc[vadr] = rng.uniform(-1, 1, 2)
            self.values[robot.frame(k).q.name] = float(self.qpos[qadr])
            self.values[robot.joint(k).QP.name] = float(self.qvel[vadr])
            self.values[robot.joint(k).QDP.name] = float(self.qacc[vadr])
        if robot.is_floating:
            qadr, vadr = self.free
            R = _quaternion_rotation(self.qpos[qadr + 3:qadr + 7])
            self.R, self.p = R, self.qpos[qadr:qadr + 3]
            v, w = self.qvel[vadr:vadr + 3], self.qvel[vadr + 3:vadr + 6]
            a, dw = self.qacc[vadr:vadr + 3], self.qacc[vadr + 3:vadr + 6]
            off = int(model.opt.disableflags) & int(mujoco.mjtDisableBit.mjDSBL_GRAVITY)
            g = np.zeros(3) if off else model.opt.gravity
            for key, vector in (("V0", R.T @ v), ("W0", w), ("VP0", R.T @ a), ("WP0", dw),
                                ("G", R.T @ g)):
                self.values.update(zip((s.name for s in getattr(robot, key)), vector,
                                       strict=True))


def _friction(robot: sm.Robot, state: _State) -> dict[int, float]:
    out = {}
    for j, _ in state.index.items():
        qd = state.values[robot.joint(j).QP.name]
        link = robot.link(j)
        out[j] = float(link.FV) * qd + float(link.FS) * float(np.sign(qd))
    return out


def compare_with_mujoco(source: str, mapping: sm.UrdfMapping, seed: int) -> dict[str, float]:
    model = _model(source)
    data = mujoco.MjData(model)
    robot = mapping.numeric_robot
    rng = np.random.default_rng(seed)
    idm = sm.idm(robot, world=False) if robot.is_floating else sm.idm(robot)
    idm_f = idm.compile()
    inm = sm.inertia_matrix(robot)
    poses = sm.dgm(robot, list(range(1, robot.nf + 1))) if robot.nf else None
    errors = {"fk": 0.0, "idm": 0.0, "inertia": 0.0}
    for _ in range(3):
        state = _State(model, mapping, rng)
        data.qpos[:], data.qvel[:], data.qacc[:] = state.qpos, state.qvel, state.qacc
        mujoco.mj_kinematics(model, data)
        # FK: each body's world pose
        transforms = poses.numeric({s.name: state.values[s.name] for s in poses.inputs})
        base = np.eye(4)
        if robot.is_floating:
            base[:3, :3], base[:3, 3] = state.R, state.p
        else:
            base = np.array([float(v) for v in robot.Z]).reshape(4, 4)
        for name, placement in mapping.links.items():
            body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name)
            if body < 0:
                continue  # a link of a body's joint chain
            frame = np.eye(4) if placement.frame == 0 else transforms[
                4 * placement.frame - 4:4 * placement.frame]
            ours = base @ frame @ placement.offset
            theirs = np.eye(4)
            theirs[:3, :3] = data.xmat[body].reshape(3, 3)
            theirs[:3, 3] = data.xpos[body]
            errors["fk"] = max(errors["fk"], float(np.abs(ours - theirs).max()))
        # IDM
        out = idm_f(**{name: state.values[name] for name in idm_f.inputs})
        if robot.is_floating:
            qadr, vadr = state.free
            data.qacc[vadr:vadr + 3] = state.R @ np.array([out[f"VPB{i}"] for i in (1, 2, 3)])
            data.qacc[vadr + 3:vadr + 6] = [out[f"WPB{i}"] for i in (1, 2, 3)]
        mujoco.mj_inverse(model, data)  # runs the position and velocity stages itself
        tau = data.qfrc_inverse.copy()
        scale = max(1.0, float(np.abs(tau).max()))
        friction = _friction(robot, state)
        ours = {j: out[f"GAM{j}"] - friction[j] for j in state.index}
        error = max(abs(ours[j] - tau[i]) for j, i in state.index.items()) / scale
        if robot.is_floating:
            error = max(error, float(np.abs(tau[vadr:vadr + 6]).max()) / scale)
        errors["idm"] = max(errors["idm"], error)
        # the inertia matrix
        M = np.zeros((model.nv, model.nv))
        mujoco.mj_forward(model, data)  # the inertia matrix (qacc, unused, is overwritten)
        try:  # MuJoCo 4 takes the data, MuJoCo 3 the sparse qM
            mujoco.mj_fullM(model, data, M)
        except TypeError:
            mujoco.mj_fullM(model, M, data.qM)
        A = inm.numeric({s.name: state.values[s.name] for s in inm.inputs})
        joints = list(robot.moving_joints)
        rows = [state.index[j] for j in joints]
        if robot.is_floating:
            rows = [vadr + k for k in range(6)] + rows
            A = A.copy()
            # symoro's base block is in frame 0 (linear, angular); MuJoCo's linear dofs are
            # in the world: turn them
            T = np.eye(len(rows))
            T[:3, :3] = state.R.T
            A = T.T @ A @ T
        theirs = M[np.ix_(rows, rows)]
        errors["inertia"] = max(errors["inertia"], float(
            np.abs(A - theirs).max() / max(1.0, np.abs(theirs).max())))
    return errors


@pytest.mark.parametrize("name", READ)
def test_the_suite_models_equal_mujoco(name):
    source = os.path.join(SUITE, f"{name}.xml")
    mapping = _read(source)
    errors = compare_with_mujoco(source, mapping, seed=sum(map(ord, name)))
    assert max(errors.values()) < 1e-9, errors


@pytest.mark.parametrize("name", LARGE)
def test_the_large_suite_models_load(name):
    mapping = _read(os.path.join(SUITE, f"{name}.xml"))
    model = mujoco.MjModel.from_xml_path(os.path.join(SUITE, f"{name}.xml"))
    hinges = {mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j) for j in range(model.njnt)
              if int(model.jnt_type[j]) != _FREE}
    assert mapping.robot.is_floating and set(mapping.joints) <= hinges
    assert len(mapping.joints) == len([j for j in hinges if j in mapping.joints]) > 50


@pytest.mark.parametrize("name", sorted(REFUSED))
def test_what_a_tree_cannot_hold_is_refused_with_the_element(name):
    with pytest.raises(sm.UrdfError) as caught:
        _read(os.path.join(SUITE, f"{name}.xml"))
    assert caught.value.element == REFUSED[name]


GENERATED = """<mujoco model="generated"><option gravity="0.3 -0.2 -9.7"/><worldbody>
  <body name="a" pos="0.1 0.2 0.3" quat="0.9 0.1 0.3 0.2">
    <joint name="h1" type="hinge" axis="0 0.6 0.8" pos="0.05 0 0" ref="0.3"/>
    <joint name="s1" type="slide" axis="1 0 0" range="-1 1"/>
    <geom type="box" size="0.1 0.05 0.2" mass="2"/>
    <body name="b" pos="0 0.3 0" euler="10 20 30">
      <joint name="h2" type="hinge" axis="1 0 0" pos="0 0 0.1" armature="0.05" damping="0.3"/>
      <geom type="capsule" fromto="0 0 0 0 0.4 0" size="0.03" mass="0.7"/>
      <body name="c" pos="0 0.4 0"><geom type="sphere" size="0.05" mass="0.2"
        pos="0.02 0 0"/></body>
    </body>
    <body name="d" pos="0 -0.2 0"><joint name="h3" type="hinge" axis="0 0 1"/>
      <geom type="cylinder" size="0.03 0.1" mass="0.4"/></body>
  </body></worldbody></mujoco>"""


def test_generated_mjcf_joint_kinds_equal_mujoco():
    """Two joints in one body (a hinge with ``ref`` off its body's origin, then a slide), a
    rotor inertia, a welded child and a branch, a turned gravity."""
    mapping = _read(GENERATED)
    assert set(mapping.joints) == {"h1", "s1", "h2", "h3"}
    assert mapping.robot.link(mapping.joints["h2"]).IA == 0.05
    errors = compare_with_mujoco(GENERATED, mapping, seed=7)
    assert max(errors.values()) < 1e-9, errors


@pytest.mark.parametrize("text, message", [
    ('<mujoco><worldbody><body name="a"><joint name="b" type="ball"/><geom size="0.1"/>'
     '</body></worldbody></mujoco>', '<joint name="b">: a ball joint'),
    # MuJoCo refuses this one itself: its message (element and line) is passed on
    ('<mujoco><worldbody><body name="a"><joint type="hinge"/><geom size="0.1"/>'
     '<body name="c"><freejoint name="f"/><geom size="0.1"/></body></body></worldbody>'
     '</mujoco>', "(?s)MuJoCo does not compile it: .*free joint.*Element name 'c'"),
])
def test_generated_refusals_name_the_element(text, message):
    with pytest.raises(sm.UrdfError, match=message):
        _read(text)


def test_mjcf_goes_through_the_safe_reader():
    text = ('<!DOCTYPE m [<!ENTITY x "y">]><mujoco><worldbody><body name="a">'
            '<joint type="hinge"/><geom size="0.1"/></body></worldbody></mujoco>')
    with pytest.raises(sm.UrdfError, match="document type"):
        _read(text)
