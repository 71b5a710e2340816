"""Model.split: constants of the robot (computed off-line) apart from the per-state part."""

import numpy as np

import symoro as sm


def _values(robot: sm.Robot, rng: np.random.Generator) -> dict:
    values = dict(sm.robots.values("rx90"))
    for j in range(1, robot.nj + 1):
        for key in ("th", "QP", "QDP"):
            values[f"{key}{j}"] = float(rng.uniform(-2, 2))
    values.update({k: float(rng.uniform(-1, 1)) for k in
                   ("FX6", "FY6", "FZ6", "CX6", "CY6", "CZ6")})
    return values


def test_split_idm_gives_the_same_torques_and_keeps_state_out_of_constants(rng):
    robot = sm.robots.load("rx90")
    for j in range(1, 6):
        robot = robot.replace_link(j, FX=0, FY=0, FZ=0, CX=0, CY=0, CZ=0)
    model = sm.idm(robot)
    offline, online = model.split(robot.state_symbols())
    state = {s.name for s in robot.state_symbols()}
    assert offline.equations, "the IDM has parameter-only equations (PISj, MTj)"
    assert not {s.name for s in offline.inputs} & state
    assert {s.name for s in offline.outputs} <= {s.name for s in online.inputs}
    assert online.ops().add + offline.ops().add == model.ops().add
    assert online.ops().mul + offline.ops().mul == model.ops().mul
    for _ in range(5):
        values = _values(robot, rng)
        full = model.evaluate({s.name: values[s.name] for s in model.inputs})
        constants = offline.evaluate({s.name: values[s.name] for s in offline.inputs})
        merged = values | constants
        both = online.evaluate({s.name: merged[s.name] for s in online.inputs})
        for name, value in full.items():
            np.testing.assert_allclose(both[name], value, rtol=1e-12, atol=1e-12)


def test_split_of_a_geometric_model_has_no_constants():
    robot = sm.robots.load("rx90")
    offline, online = sm.fast_dgm(robot).split(robot.state_symbols())
    assert offline.equations == ()
    assert len(online.equations) == len(sm.fast_dgm(robot).equations)
