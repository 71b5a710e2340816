"""The one registry of symoro's models, read by the command, the model menu and the printers.

Each model is one :class:`ModelSpec`: its name (SYMORO+'s file extension where SYMORO+ has
one, and the command's name: ``symoro idm rx90``), the :mod:`symoro` function that builds it,
a description, how the command passes frames to it, whether it uses the dynamic parameters
and how it takes base inertial parameters, its entry in the menus of SYMORO+ (guide
§5.5–5.8) with the options the menu offers, the robots it applies to and the languages it
prints in.  :data:`MODELS` holds them in the menus' order; :data:`LANGUAGES` the printers.

The command (:mod:`symoro.cli`), the :class:`~symoro.notebook.menu.ModelMenu` and the text
printer (:mod:`symoro.codegen.text`, which shows the dynamic tables of dynamic models) read
these two tables and nothing else: a new model is one line here.

Examples
--------
>>> list(MODELS)[:3]
['trm', 'fgm', 'dgm']
>>> spec = MODELS["fgm"]
>>> spec.function, spec.menu, spec.label
('fast_dgm', 'Geometric', 'Fast geometric model')
>>> spec.resolve().__name__
'fast_dgm'
>>> model_spec("idm").base
'base'
>>> [language.name for language in LANGUAGES.values()]
['text', 'latex', 'python', 'c', 'matlab']
"""

from __future__ import annotations

from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any, Callable, Mapping

from symoro import dynamics, geometry, identification, kinematics, services
from symoro.dynamics.flexible import flexible_joints
from symoro.dynamics.lagrange import refusal as lagrange_refusal
from symoro.robot import Robot

#: ``Model.name`` of the models that use the dynamic parameters: their listings show the
#: dynamic tables (:func:`dynamic_model_names`, which the text printer asks for).
DYNAMIC_MODELS = frozenset({"idm", "inm", "ccg", "ddm", "lag", "dim", "energy", "filtered"})

#: The model packages whose public functions the registry names (the layers below it).
_BUILDERS = (geometry, kinematics, dynamics, identification)

__all__ = ["ModelSpec", "Option", "Language", "MODELS", "LANGUAGES", "MENUS", "CALLS",
           "BASE_ROBOT", "DYNAMIC_MODELS", "ALIASES", "model_spec", "menu_entries",
           "dynamic_model_names"]

#: How the command passes ``--frames`` to a model function: ``robot`` (no frames),
#: ``two_frames`` (``f(robot, i, j)``, default 0 and the first terminal frame),
#: ``frame_list`` (``f(robot, [j, ...])``) and ``optional_frames`` (``f(robot, *frames)``).
CALLS = ("robot", "two_frames", "frame_list", "optional_frames")

#: :attr:`ModelSpec.base` of a model computed on the robot of base parameters
#: (:func:`symoro.identification.base_robot`) because its function takes no ``base`` option.
BASE_ROBOT = "robot of base parameters"

#: The menus of SYMORO+, in the original order (guide §5.4–5.8).
MENUS = ("Geometric", "Kinematic", "Dynamic", "Identification")


@dataclass(frozen=True)
class Language:
    """A printer: ``name`` for the command (``--lang c``), ``label`` for the menu, the
    :class:`~symoro.core.model.Model` method, the file extension, the printer's module, and
    whether it writes a function whose name can be chosen (``to_c(name=...)``)."""

    name: str
    label: str
    method: str
    extension: str
    module: str
    code: bool = False


#: The printers, by the command's name, in the order they are offered.
LANGUAGES: Mapping[str, Language] = MappingProxyType({lang.name: lang for lang in (
    Language("text", "text", "to_text", "txt", "symoro.codegen.text"),
    Language("latex", "LaTeX", "to_latex", "tex", "symoro.codegen.latex"),
    Language("python", "Python", "to_python", "py", "symoro.codegen.python", code=True),
    Language("c", "C", "to_c", "c", "symoro.codegen.c", code=True),
    Language("matlab", "Matlab", "to_matlab", "m", "symoro.codegen.matlab", code=True),
)})


def _none(robot: Robot) -> Any:
    return None


def _always(robot: Robot) -> bool:
    return True


@dataclass(frozen=True)
class Option:
    """An option of a model function the menu offers (a keyword argument of the function).

    ``kind`` is ``"frame"`` (0..NF), ``"frame_or_world"`` (-1..NF), ``"choice"``
    (``choices``) or ``"bool"``; ``default(robot)`` gives the initial value; the menu offers
    the option for the robots of ``applies(robot)`` (e.g. ``world`` for a floating base).
    """

    name: str
    label: str
    kind: str
    default: Callable[[Robot], Any] = _none
    choices: tuple[Any, ...] = ()
    applies: Callable[[Robot], bool] = field(default=_always)


@dataclass(frozen=True)
class ModelSpec:
    """One model of symoro: how the command, the menu and the printers find and call it.

    Attributes
    ----------
    name : str
        The command's name of the model, SYMORO+'s file extension where it has one.
    function : str
        Name of the :mod:`symoro` function that builds it (:meth:`resolve` gives it).
    description : str
        One line for ``symoro list``.
    call : str
        How the command passes ``--frames`` (one of :data:`CALLS`).
    base : str or None
        How to get the model in base inertial parameters: the function's keyword (``"base"``),
        :data:`BASE_ROBOT` (the function of the robot of base parameters), or None (no such
        form).
    menu, label : str or None
        The menu (one of :data:`MENUS`) and the entry's label; None for no menu entry.
    options : tuple of Option
        Keyword options the menu offers (the base-parameter option comes from ``base``).
    applies : callable
        ``applies(robot)``: the menu offers the model for this robot (loops, floating base…).
    languages : tuple of str
        The :data:`LANGUAGES` it prints in.
    model_name : str
        ``Model.name`` of what the function returns (several functions share one, e.g. the
        IDMs are all ``idm``); defaults to ``name``.
    returns_model : bool
        The function returns a :class:`~symoro.core.model.Model` (else a report with
        ``to_text``/``to_latex``, like :class:`~symoro.identification.BaseParameters`).

    Examples
    --------
    >>> import symoro as sm
    >>> spec = model_spec("idm")
    >>> spec.function, spec.menu, spec.base
    ('idm', 'Dynamic', 'base')
    >>> [option.name for option in spec.options if option.applies(sm.robots.load("satellite"))]
    ['tree', 'world']
    """

    name: str
    function: str
    description: str
    call: str = "robot"
    base: str | None = None
    menu: str | None = None
    label: str | None = None
    options: tuple[Option, ...] = ()
    applies: Callable[[Robot], bool] = field(default=_always)
    languages: tuple[str, ...] = tuple(LANGUAGES)
    model_name: str = ""
    returns_model: bool = True

    def __post_init__(self) -> None:
        if self.call not in CALLS:
            raise ValueError(f"model {self.name!r}: call {self.call!r} is not one of {CALLS}")
        if self.menu is not None and (self.menu not in MENUS or not self.label):
            raise ValueError(f"model {self.name!r}: menu {self.menu!r} needs a label and one "
                             f"of {MENUS}")
        if not self.model_name:
            object.__setattr__(self, "model_name", self.name)
        if self.base is not None and not self.dynamic:
            raise ValueError(f"model {self.name!r}: base parameters are for dynamic models")
        unknown = set(self.languages) - set(LANGUAGES)
        if unknown:
            raise ValueError(f"model {self.name!r}: unknown languages {sorted(unknown)}")

    @property
    def dynamic(self) -> bool:
        """It uses the dynamic parameters (its ``model_name`` is one of
        :data:`DYNAMIC_MODELS`): its listing shows the dynamic tables, and it has a form in
        base inertial parameters when ``base`` says how."""
        return self.model_name in DYNAMIC_MODELS

    def resolve(self) -> Callable[..., Any]:
        """The :mod:`symoro` function that builds the model (from its model package)."""
        for package in _BUILDERS:
            if self.function in package.__all__:
                function: Callable[..., Any] = getattr(package, self.function)
                return function
        raise LookupError(f"model {self.name!r}: symoro has no function {self.function!r}")


# -- the robots a model applies to --------------------------------------------------------

def _loops(robot: Robot) -> bool:
    return robot.n_loops > 0


def _floating(robot: Robot) -> bool:
    return bool(robot.is_floating)


def _mobile(robot: Robot) -> bool:
    return bool(robot.is_mobile)


def _constrained(robot: Robot) -> bool:  # the model is not that of the tree itself
    return bool(robot.n_loops or robot.has_moving_base)


def _fixed_base(robot: Robot) -> bool:
    return not robot.has_moving_base


def _lagrange(robot: Robot) -> bool:
    return lagrange_refusal(robot) is None


def _flexible(robot: Robot) -> bool:
    return bool(flexible_joints(robot))


# -- the options of the menu -----------------------------------------------------------

def _terminal(robot: Robot) -> int:
    return robot.terminal_frames[0] if robot.terminal_frames else robot.nf


def _middle(robot: Robot) -> int:  # guide §2.4.4: the simplest Jacobian, e.g. 3J6,4
    return max(0, _terminal(robot) // 2)


def _after_middle(robot: Robot) -> int:
    return _middle(robot) + 1 if _middle(robot) + 1 <= robot.nf else _terminal(robot)


def _zero(robot: Robot) -> int:
    return 0


def _false(robot: Robot) -> bool:
    return False


def _true(robot: Robot) -> bool:
    return True


def _paul(robot: Robot) -> str:
    return "paul"


def _first_branch(robot: Robot) -> int:
    return 1


_FRAMES = (Option("i", "from frame i", "frame_or_world", _zero),
           Option("j", "to frame j", "frame_or_world", _terminal))
_JAC = (Option("n", "frame n", "frame", _terminal),
        Option("i", "projection frame i", "frame_or_world", _middle),
        Option("j", "intermediate frame j", "frame", _after_middle))
_WORLD = Option("world", "in the world frame", "bool", _true, applies=_floating)
_REFERENCE = Option("reference", "reference joints", "bool", _false, applies=_flexible)
_TREE = Option("tree", "the tree, every motion given", "bool", _false,
               applies=_constrained)
_TREE_LOOPS = Option("tree", "the equivalent tree", "bool", _false, applies=_loops)
_FRICTION_ROTOR = (Option("friction", "friction FS, FV", "bool", _true),
                   Option("rotor", "rotor inertia IA", "bool", _true))
_TEXT = ("text", "latex")

_ALL: tuple[ModelSpec, ...] = (
    # Geometric (guide §5.5)
    ModelSpec("trm", "transform", "transformation matrix iTj (--frames I J, default 0 and "
              "the first terminal frame)", "two_frames", menu="Geometric",
              label="Transformation matrix", options=_FRAMES),
    ModelSpec("fgm", "fast_dgm", "fast direct geometric model iTj with intermediate "
              "variables (--frames I J)", "two_frames", menu="Geometric",
              label="Fast geometric model", options=_FRAMES),
    ModelSpec("dgm", "dgm", "direct geometric model 0Tj of the terminal frames "
              "(--frames J ...)", "frame_list", menu="Geometric",
              label="Direct geometric model",
              options=(Option("world", "in the world frame (Z)", "bool", _false),)),
    ModelSpec("igm", "igm", "inverse geometric model (Paul's method)", menu="Geometric",
              label="I.G.M. (Paul, Pieper, numeric)",
              options=(Option("method", "method", "choice", _paul,
                              ("paul", "pieper", "numeric")),
                       Option("n", "terminal frame n", "frame", _terminal))),
    ModelSpec("cgel", "loop_constraints", "geometric constraint equations of loops",
              menu="Geometric", label="Constraint geometric equations of loops",
              applies=_loops),
    ModelSpec("lsol", "loop_solution", "closed-form solution of the loops (passive joints)",
              menu="Geometric", label="Solution of the loops (closed form)",
              options=(Option("branch", "assembly branch", "choice", _first_branch, (1, -1)),),
              applies=_loops, model_name="cgel"),
    # Kinematic (guide §5.6)
    ModelSpec("jac", "jacobian", "Jacobian iJn,j (--frames N [I [J]]: terminal, "
              "projection, intermediate frames)", "optional_frames", menu="Kinematic",
              label="Jacobian matrix", options=_JAC),
    ModelSpec("det", "jacobian_determinant", "determinant of the Jacobian, factored "
              "(--frames N [I [J]])", "optional_frames", menu="Kinematic",
              label="Determinant of a Jacobian", options=_JAC),
    ModelSpec("ijac", "inverse_jacobian", "inverse of a square Jacobian (--frames N [I [J]])",
              "optional_frames", menu="Kinematic", label="Inverse of a Jacobian",
              options=_JAC),
    ModelSpec("vel", "velocities", "link velocities", menu="Kinematic",
              label="Velocity of links"),
    ModelSpec("acc", "accelerations", "link accelerations", menu="Kinematic",
              label="Acceleration of links"),
    ModelSpec("jpqp", "jdot_qdot", "the term J'q' of the accelerations (--frames N [I])",
              "optional_frames", menu="Kinematic", label="Calculation of JpQp",
              options=(Option("n", "frame n", "frame", _terminal),
                       Option("i", "projection frame i", "frame_or_world", _terminal))),
    ModelSpec("ckel", "kinematic_constraints", "kinematic constraint equations of loops",
              menu="Kinematic", label="Constraint kinematic equations of loops",
              applies=_loops),
    ModelSpec("wheels", "wheel_constraints", "non-holonomic constraints of the wheels of a "
              "mobile robot", menu="Kinematic", label="Wheel constraints (mobile robot)",
              applies=_mobile),
    ModelSpec("mjac", "mobile_jacobian", "wheel kinematics q' = G qa' of a mobile robot",
              menu="Kinematic", label="Wheel kinematics (mobile robot)", applies=_mobile,
              model_name="mobile"),
    ModelSpec("posture", "posture_kinematics", "posture (x, y, theta) kinematics of a "
              "mobile robot", menu="Kinematic", label="Posture kinematics (mobile robot)",
              applies=_mobile, model_name="mobile"),
    # Dynamic (guide §5.7; paper §IV): one door per model, for every structure
    # (symoro.dynamics.structure states the rule; the options it does not apply to are hidden)
    ModelSpec("idm", "idm", "inverse dynamic model (Newton-Euler; loops: the active joints, "
              "floating base: with the base acceleration, mobile: the actuated joints)",
              base="base", menu="Dynamic", label="Inverse dynamic model (Newton-Euler)",
              options=(_TREE, _WORLD, _REFERENCE)),
    ModelSpec("inm", "inertia_matrix", "inertia matrix A", base="base", menu="Dynamic",
              label="Inertia matrix", options=(_TREE,)),
    ModelSpec("ccg", "ccg", "centrifugal, Coriolis and gravity torques H", base="base",
              menu="Dynamic", label="Centrifugal, Coriolis & gravity torques",
              options=(_TREE,)),
    ModelSpec("ddm", "ddm", "direct dynamic model", base="base", menu="Dynamic",
              label="Direct dynamic model", options=(_TREE_LOOPS, _WORLD, _REFERENCE)),
    ModelSpec("lag", "lagrange", "Lagrange model: A, the Christoffel form of C, and Q",
              base=BASE_ROBOT, menu="Dynamic",
              label="Lagrange model (A, C, Q)", applies=_lagrange),
    # Identification (guide §5.8)
    ModelSpec("base", "base_parameters", "base inertial parameters and their regrouping "
              "relations (-o FILE.par: the robot)", menu="Identification",
              label="Base inertial parameters", options=_FRICTION_ROTOR,
              applies=_fixed_base, languages=_TEXT, returns_model=False),
    ModelSpec("dim", "dim", "dynamic identification model, the regressor W of "
              "Gamma = W chi", base="base", menu="Identification",
              label="Dynamic identification model",
              options=_FRICTION_ROTOR, applies=_fixed_base),
    ModelSpec("energy", "energy_model", "energy identification model H = h(q, q') chi",
              base="base",
              menu="Identification", label="Energy identification model",
              options=(Option("rotor", "rotor inertia IA", "bool", _true),),
              applies=_fixed_base),
    ModelSpec("filtered", "filtered_model", "filtered identification model", base="base",
              menu="Identification", label="Filtered identification model",
              options=_FRICTION_ROTOR, applies=_fixed_base),
)

#: The command's former names of the models of one structure (deprecated, out of the menus
#: and of ``symoro list``): the door and the options that give the same model.
ALIASES: Mapping[str, tuple[str, Mapping[str, Any]]] = MappingProxyType({
    **{old: (new, {}) for old, new in (
        ("clidm", "idm"), ("clinm", "inm"), ("clccg", "ccg"), ("clddm", "ddm"),
        ("flidm", "idm"), ("flddm", "ddm"), ("fidm", "idm"), ("fddm", "ddm"),
        ("midm", "idm"), ("mddm", "ddm"), ("minm", "inm"), ("mccg", "ccg"))},
    "bwr": ("idm", {"tree": True}), "finm": ("inm", {"tree": True}),
    "fccg": ("ccg", {"tree": True}),
})

#: Every model, by :attr:`ModelSpec.name`, in the order of the menus.
MODELS: Mapping[str, ModelSpec] = MappingProxyType({spec.name: spec for spec in _ALL})
if len(MODELS) != len(_ALL):  # pragma: no cover - a registry bug, caught on import
    raise ValueError("two models of the registry share a name")


def model_spec(name: str) -> ModelSpec:
    """The model called ``name``; :class:`KeyError` naming the models if there is none.

    Examples
    --------
    >>> from symoro.models import model_spec
    >>> model_spec("idm").name
    'idm'
    """
    spec = MODELS.get(name)
    if spec is None:
        raise KeyError(f"unknown model {name!r} (models: {', '.join(MODELS)})")
    return spec


def menu_entries(menu: str | None = None) -> tuple[ModelSpec, ...]:
    """The models with a menu entry (of ``menu``, or of every menu), in the menus' order.

    Examples
    --------
    >>> from symoro.models import menu_entries
    >>> len(menu_entries("Geometric"))
    6
    """
    return tuple(spec for spec in MODELS.values()
                 if spec.menu is not None and (menu is None or spec.menu == menu))


@services.provide("models.dynamic")
def dynamic_model_names() -> frozenset[str]:
    """``Model.name`` of the models that use the dynamic parameters (their listings show the
    dynamic tables): :data:`DYNAMIC_MODELS`.

    Examples
    --------
    >>> from symoro.models import dynamic_model_names
    >>> "idm" in dynamic_model_names()
    True
    """
    return DYNAMIC_MODELS
