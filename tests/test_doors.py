"""One public door per model, and the names it replaced (issue 18, item 3).

The registry (:data:`symoro.models.MODELS`) names one function of ``symoro.__all__`` per
model; the model follows the robot's structure (:mod:`symoro.dynamics.structure`). Each name
it replaced still works for one release: it warns once and builds the door's equations.
"""

import warnings

import numpy as np
import pytest

import symoro as sm
from symoro import cli, models
from symoro.robot import Robot


def _flexible() -> Robot:
    robot = sm.robots.load("planar2r")
    return robot.replace_joint(2, eta=1, k=50.0)


#: One robot of each structure the dynamic doors cover.
ROBOTS = {"serial": lambda: sm.robots.load("planar2r"), "loops": lambda: sm.robots.load("sr400"),
          "floating": lambda: sm.robots.load("satellite"),
          "mobile": lambda: sm.robots.load("mobile"), "flexible": _flexible}
_BUILT: dict[str, Robot] = {}


def robot(kind: str) -> Robot:
    if kind not in _BUILT:
        _BUILT[kind] = ROBOTS[kind]()
    return _BUILT[kind]


def _key(model):
    return model.equations, model.outputs


def test_every_model_has_one_door_in_the_public_api():
    """Each registry entry's function is a public name, and no two entries share one."""
    functions = [spec.function for spec in models.MODELS.values()]
    assert len(functions) == len(set(functions))
    assert set(functions) <= set(sm.__all__)


def _public_models():
    """(name, function) of each public function that builds a Model from a robot alone."""
    return [(spec.function, getattr(sm, spec.function)) for spec in models.MODELS.values()
            if spec.call == "robot" and spec.returns_model]


def _shared(named):
    """The groups of names, among ``(name, model)`` pairs, whose models are equal."""
    groups: dict = {}
    for name, model in named:
        groups.setdefault(_key(model), []).append(name)
    return [names for names in groups.values() if len(names) > 1]


@pytest.mark.parametrize("kind", ["serial", "loops", "floating", "mobile", "flexible"])
def test_no_two_public_names_build_the_same_equations(kind):
    """On a robot of each structure, every public model function that applies gives its own
    equations: a second door to the same model fails here."""
    named = []
    for name, function in _public_models():
        spec = next(s for s in models.MODELS.values() if s.function == name)
        if not spec.applies(robot(kind)):
            continue
        try:
            named.append((name, function(robot(kind))))
        except (ValueError, NotImplementedError, sm.RobotError):
            continue  # the builder refuses this structure (its message is tested elsewhere)
    assert len(named) >= 3
    assert _shared(named) == []


def test_the_duplicate_check_finds_a_second_door():
    serial = robot("serial")
    named = [("idm", sm.idm(serial)), ("ccg", sm.ccg(serial)),
             ("second", sm.dynamics.structure.idm(serial))]
    assert _shared(named) == [["idm", "second"]]


#: The former doors: (name, robot, the door's call that gives the same model).
FORMER = [
    ("closed_loop_idm", "loops", lambda r: sm.idm(r)),
    ("closed_loop_ccg", "loops", lambda r: sm.ccg(r)),
    ("closed_loop_inertia_matrix", "loops", lambda r: sm.inertia_matrix(r)),
    ("closed_loop_ddm", "loops", lambda r: sm.ddm(r)),
    ("flexible_idm", "flexible", lambda r: sm.idm(r)),
    ("flexible_ddm", "flexible", lambda r: sm.ddm(r)),
    ("floating_idm", "floating", lambda r: sm.idm(r)),
    ("floating_ddm", "floating", lambda r: sm.ddm(r)),
    ("base_wrench", "floating", lambda r: sm.idm(r, tree=True)),
    ("floating_inertia_matrix", "floating", lambda r: sm.inertia_matrix(r, tree=True)),
    ("floating_ccg", "floating", lambda r: sm.ccg(r, tree=True)),
    ("mobile_idm", "mobile", lambda r: sm.idm(r)),
    ("mobile_ddm", "mobile", lambda r: sm.ddm(r)),
    ("mobile_inertia_matrix", "mobile", lambda r: sm.inertia_matrix(r)),
    ("mobile_ccg", "mobile", lambda r: sm.ccg(r)),
]


def test_the_table_lists_every_former_door():
    assert sorted(name for name, _, _ in FORMER) == sorted(sm.dynamics.DEPRECATED)


def _once(call):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = call()
    mine = [w for w in caught if issubclass(w.category, DeprecationWarning)]
    assert len(mine) == 1, [str(w.message) for w in mine]
    return result, str(mine[0].message)


@pytest.mark.parametrize("name, kind, door", FORMER, ids=[f[0] for f in FORMER])
def test_a_former_door_warns_once_and_gives_the_doors_model(name, kind, door):
    model, message = _once(lambda: getattr(sm, name)(robot(kind)))
    assert name in message and "use symoro." in message
    assert model == door(robot(kind))
    # the same from symoro.dynamics, and the name is not offered
    assert name not in sm.__all__ and name not in dir(sm.dynamics)


@pytest.mark.parametrize("old", sorted(models.ALIASES))
def test_a_former_model_name_of_the_command_warns_once_and_gives_the_same_model(old):
    new, implied = models.ALIASES[old]
    kind = ("loops" if old.startswith("cl") else "flexible" if old.startswith("fl")
            else "mobile" if old.startswith("m") else "floating")
    model, message = _once(lambda: cli.build_model(old, robot(kind)))
    assert repr(old) in message
    assert model == cli.build_model(new, robot(kind), tree=bool(implied.get("tree")))


@pytest.mark.parametrize("function", ["dim", "energy_model", "filtered_model"])
def test_base_by_position_warns_once_and_means_base(function):
    robot2 = robot("serial")
    model, message = _once(lambda: getattr(sm, function)(robot2, False))
    assert "base=False" in message
    assert model == getattr(sm, function)(robot2, base=False)
    with pytest.raises(TypeError):
        getattr(sm, function)(robot2, False, base=False)


def _deprecated_module_names():
    """(module, name) of every name a module of symoro serves deprecated (module_getattr)."""
    import importlib
    import pkgutil

    found = []
    for info in pkgutil.walk_packages(sm.__path__, "symoro."):
        if info.name.endswith("__main__"):
            continue
        module = importlib.import_module(info.name)
        getter = vars(module).get("__getattr__")
        found += [(info.name, name) for name in getattr(getter, "deprecated", ())]
    return found


DEPRECATED_NAMES = _deprecated_module_names()


def test_the_moved_names_are_found():
    modules = {module for module, _ in DEPRECATED_NAMES}
    assert {"symoro.dynamics", "symoro.numeric", "symoro.numeric.compiled",
            "symoro.identification.base_params", "symoro.codegen.text"} <= modules


@pytest.mark.parametrize("module, name", DEPRECATED_NAMES,
                         ids=[f"{m}.{n}" for m, n in DEPRECATED_NAMES])
def test_a_moved_name_still_works_and_warns_once(module, name):
    """Looked up (a function of symoro.dynamics: called), it warns once and names its new
    place; it is not offered in the module's __all__."""
    import importlib

    imported = importlib.import_module(module)
    if module == "symoro.dynamics":
        _once(lambda: getattr(imported, name)(robot("floating" if "floating" in name
                                                    or name == "base_wrench" else
                                                    "loops" if "closed" in name else
                                                    "mobile" if "mobile" in name else
                                                    "flexible")))
        return
    value, message = _once(lambda: getattr(imported, name))
    assert value is not None and f"{module}.{name} is deprecated: use " in message
    assert name not in getattr(imported, "__all__", ())


def test_a_missing_number_is_one_exception_everywhere():
    """The loops' solve, the numeric IGM and the base parameters' values all raise
    symoro.runtime.MissingValueError (a KeyError) naming what is missing."""
    from symoro.numeric import igm_solver
    from symoro.runtime import MissingValueError

    sr400 = robot("loops")
    with pytest.raises(MissingValueError, match="solve_loops needs value"):
        sm.solve_loops(sr400, {})
    rx90 = sm.robots.load("rx90")
    with pytest.raises(MissingValueError, match="igm: missing value"):
        igm_solver(sm.igm(rx90, "numeric"))(np.eye(4))
    with pytest.raises(MissingValueError, match="no numeric value"):
        sm.base_parameters(robot("serial")).values({})
