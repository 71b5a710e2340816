"""Issue 12 item 1: a parameter named like a name a model generates stays an input.

Every family of generated names (``C``, ``S``, ``T``, ``W``, ``GAM``, ``A``, ``H``, ``QDP``…)
is read from the models of the registry themselves (:func:`name_clash.generated_families`),
so a new model is covered without editing this file.  For each model that applies to the
RX-90 and to a small tree, parameters are renamed to those generated names, and the model of
the renamed robot must give the same result, through the generated Python (``numeric``
compiles it), as the model of the original robot.  A parameter named like a state symbol
(``GAM1``, ``QDP1``, ``QP1``) is refused when the robot is made instead.
"""

from __future__ import annotations

import numpy as np
import pytest
import sympy
from name_clash import applicable, assign_names, build, clash_case, generated_families

import symoro as sm
from symoro.dynamics.flexible import flexible_idm
from symoro.models import MODELS
from symoro.robot import Robot, RobotError, parameter_places

# the slowest models (several seconds each on the RX-90) are left to the tree
_SLOW = {"igm", "lag", "filtered", "ddm", "dim"}


def _tree() -> Robot:
    L2, L3, L4 = (sympy.Symbol(n, real=True) for n in ("L2", "L3", "L4"))
    th = [sympy.Symbol(f"th{j}", real=True) for j in range(1, 5)]
    return Robot.from_table("tree", ant=[0, 1, 1, 3], sigma=[0, 0, 0, 0],
                            alpha=[0, sympy.pi / 2, 0, -sympy.pi / 2], d=[0, L2, L3, L4],
                            theta=th, r=[0, 0, 0, 0])


ROBOTS = {"rx90": sm.robots.load("rx90"), "tree": _tree(), "mobile": sm.robots.load("mobile"),
          "sr400": sm.robots.load("sr400"), "satellite": sm.robots.load("satellite")}
CASES = ([("rx90", m) for m in applicable(ROBOTS["rx90"]) if m not in _SLOW]
         + [("tree", m) for m in applicable(ROBOTS["tree"]) if m in _SLOW - {"igm", "lag"}]
         + [("tree", "idm"), ("tree", "jac")]
         # one model of each other kind: wheels, loops, a floating base (cheapest ones)
         + [("mobile", "mjac"), ("mobile", "posture"), ("sr400", "ckel"),
            ("sr400", "inm"), ("satellite", "inm")])


def _parameters(robot: Robot, model) -> list[str]:
    """Inputs of ``model`` that are parameters of ``robot`` (geometric lengths first)."""
    parameters = {s.name for _, _, symbols in parameter_places(robot) for s in symbols}
    names = [s.name for s in model.inputs if s.name in parameters]
    return sorted(names, key=lambda n: (n[:1] not in "DLR", n))


def _same(model, clashing, values, moved) -> None:
    expected = np.asarray(model.numeric(values), dtype=float)
    got = np.asarray(clashing.numeric(moved), dtype=float)
    np.testing.assert_allclose(got, expected, rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize(("robot_name", "model_name"), CASES)
def test_every_generated_family_as_a_parameter_name(robot_name, model_name):
    robot, spec = ROBOTS[robot_name], MODELS[model_name]
    model = build(spec, robot)
    state = {s.name for s in robot.state_symbols()}  # GAM1 as a parameter: refused (below)
    names = [n for n in generated_families(model).values() if n not in state]
    parameters = _parameters(robot, model)
    assert names and parameters
    rng = np.random.default_rng(12)
    for renames in assign_names(parameters, names)[:2]:  # bounded: two builds at most
        original, clashing, values, moved = clash_case(spec, robot, renames, rng)
        inputs = {s.name for s in clashing.inputs}
        assert set(renames.values()) & set(values) <= inputs, "a user's name was shadowed"
        for new in renames.values():  # an output may share the name only as a suffixed copy
            assert new in inputs or new not in {s.name for s in clashing.defined}
        _same(original, clashing, values, moved)


#: The names of issue 12 and a model that generates each.
_ISSUE = {"S1": "fgm", "C1": "trm", "C23": "fgm", "T0_4_14": "fgm", "W31": "vel",
          "VP13": "acc", "J31": "jac", "MT4": "idm", "A11": "inm", "H1": "ccg", "F13": "idm",
          "WI12": "vel"}


@pytest.mark.parametrize(("new", "model_name"), sorted(_ISSUE.items()))
def test_the_issue_names_for_the_arm_length(new, model_name):
    """The names of issue 12, given to D3 of the RX-90, in a model that generates them."""
    spec = MODELS[model_name]
    assert new in {s.name for s in build(spec, ROBOTS["rx90"]).defined}
    original, clashing, values, moved = clash_case(spec, ROBOTS["rx90"], {"D3": new},
                                                   np.random.default_rng(3))
    assert new in {s.name for s in clashing.inputs}
    _same(original, clashing, values, moved)


def test_an_output_named_like_a_parameter_is_suffixed_and_sorted():
    """``A11`` as a length: the inertia matrix's first output becomes ``A11_2``, in place."""
    robot = ROBOTS["rx90"].subs({"D3": sympy.Symbol("A11", real=True)})
    model = sm.inertia_matrix(robot)
    assert model.outputs[0].name == "A11_2" and model.result[0, 0].name == "A11_2"
    assert "A11" in {s.name for s in model.inputs}
    ccg = sm.ccg(ROBOTS["tree"].subs({"L3": sympy.Symbol("H2", real=True)}))
    assert [s.name for s in ccg.outputs][:3] == ["H1", "H2_2", "H3"]


@pytest.mark.parametrize("new", ["GAM1", "QDP2", "QP3"])
def test_a_state_name_as_a_parameter_is_refused(new):
    """``d3 = GAM1``: a model would compute the one and read the other — refused."""
    with pytest.raises(RobotError, match=f"{new} is also the") as error:
        ROBOTS["rx90"].subs({"D3": sympy.Symbol(new, real=True)})
    assert (error.value.field, error.value.index) == ("d", 3)


def test_a_reference_input_named_like_a_parameter_is_refused():
    robot = sm.robots.load("highspeed")
    joint = next(j for j in range(1, robot.nj + 1) if robot.joint(j).eta == 1)
    symbol = next(iter(robot.frame(joint).d.free_symbols | robot.link(joint).M.free_symbols))
    clashing = robot.subs({symbol: sympy.Symbol(f"QR{joint}", real=True)})
    with pytest.raises(ValueError, match=f"QR{joint}"):
        flexible_idm(clashing, reference=True)
