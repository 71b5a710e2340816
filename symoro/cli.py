"""The ``symoro`` command: build a model of a robot and print it.

::

    symoro MODEL ROBOT [--lang text|latex|python|c|matlab] [--frames I J] [--base-params]
                       [--no-prune] [--cse] [--name NAME] [-o FILE]
    symoro list

ROBOT is a ``.par`` file, a ``.urdf`` file or the name of a sample robot (``symoro list``
names them).  The model is pruned of equations no output needs (unless ``--no-prune``),
printed to FILE or to the standard output, and its operation count (docs, Theory: counting
operations) goes to the
standard error.  ``symoro base ROBOT`` prints the base inertial parameters and their
regrouping relations; with ``-o FILE.par`` it writes the robot of base parameters instead.
Errors a user can make (a bad file, an unknown model or robot, a bad frame) end with one line
on the standard error and exit status 2.

The models are those of the registry :mod:`symoro.models` (:data:`MODELS`, by SYMORO+'s file
extension), the languages those of :data:`symoro.models.LANGUAGES`.

Examples
--------
>>> sorted(MODELS)[:3]
['acc', 'base', 'ccg']
>>> MODELS["fgm"].function
'fast_dgm'
"""

from __future__ import annotations

import argparse
import inspect
import sys
import warnings
from pathlib import Path
from typing import Any, Callable, Sequence

from symoro import deprecation, robots
from symoro import models as registry
from symoro.core.budget import BudgetError
from symoro.identification import base_robot
from symoro.io.expr import ExpressionError
from symoro.io.par import ParError, load_par, save_par
from symoro.io.urdf import UrdfError
from symoro.io.urdf_mdh import load_urdf
from symoro.models import MODELS, ModelSpec
from symoro.robot import RobotError

__all__ = ["main", "MODELS", "load_robot", "build_model"]

# one name for the registry's entry type, one table of languages: those of symoro.models
__getattr__ = deprecation.module_getattr("symoro.cli", {
    "ModelEntry": (lambda: ModelSpec, "symoro.models.ModelSpec"),
    "LANGUAGES": (lambda: tuple(registry.LANGUAGES), "tuple(symoro.models.LANGUAGES)"),
})


class CliError(Exception):
    """A mistake of the user: reported in one line, exit status 2."""


def _robot_only(function: Callable[..., Any], robot: Any, frames: Sequence[int] | None,
                **options: Any) -> Any:
    if frames:
        raise CliError("--frames does not apply to this model")
    return function(robot, **options)


def _two_frames(function: Callable[..., Any], robot: Any, frames: Sequence[int] | None,
                **options: Any) -> Any:
    if frames is None:
        return function(robot, 0, robot.terminal_frames[0], **options)
    if len(frames) != 2:
        raise CliError(f"--frames takes two frames I J for this model, got {len(frames)}")
    return function(robot, frames[0], frames[1], **options)


def _frame_list(function: Callable[..., Any], robot: Any, frames: Sequence[int] | None,
                **options: Any) -> Any:
    if frames is None:
        return function(robot, **options)
    return function(robot, list(frames), **options)


def _optional_frames(function: Callable[..., Any], robot: Any,
                     frames: Sequence[int] | None, **options: Any) -> Any:
    """``function(robot, *frames)``: the frames are the model's optional positional ones."""
    names = _frame_parameters(function)
    if frames and len(frames) > len(names):
        raise CliError(f"--frames takes at most {len(names)} frames "
                       f"{' '.join(name.upper() for name in names)} for this model, "
                       f"got {len(frames)}")
    return function(robot, *(frames or ()), **options)


def _frame_parameters(function: Callable[..., Any]) -> list[str]:
    """The positional parameters of ``function`` after the robot: the frames it takes."""
    kinds = (inspect.Parameter.POSITIONAL_ONLY, inspect.Parameter.POSITIONAL_OR_KEYWORD)
    parameters = list(inspect.signature(function).parameters.values())[1:]
    return [p.name for p in parameters if p.kind in kinds]


#: How ``--frames`` reaches the function, by :attr:`ModelSpec.call`.
_CALLERS: dict[str, Callable[..., Any]] = {
    "robot": _robot_only, "two_frames": _two_frames, "frame_list": _frame_list,
    "optional_frames": _optional_frames}


def load_robot(spec: str) -> Any:
    """The robot of a ``.par`` or ``.urdf`` path, or of a sample's name.

    Raises
    ------
    CliError
        No such file, or no such sample (the message names the samples).
    """
    path = Path(spec)
    suffix = path.suffix.lower()
    if suffix in (".par", ".urdf") or path.is_file():
        if not path.is_file():
            raise CliError(f"{spec}: no such file")
        return load_urdf(path) if suffix == ".urdf" else load_par(path)
    names = list(robots.names())
    if spec not in names:
        raise CliError(f"unknown robot {spec!r}: not a .par or .urdf file nor a sample "
                       f"({', '.join(names)})")
    return robots.load(spec)


def _entry(model: str) -> ModelSpec:
    model = registry.ALIASES.get(model, (model, {}))[0]
    entry = MODELS.get(model)
    if entry is None:
        raise CliError(f"unknown model {model!r} (models: {', '.join(MODELS)}; "
                       "'symoro list' describes them)")
    return entry


def build_model(model: str, robot: Any, *, frames: Sequence[int] | None = None,
                base_params: bool = False, tree: bool = False) -> Any:
    """The model named ``model`` (a key of :data:`MODELS`) of ``robot``.

    Parameters
    ----------
    model : str
        The registry's name of the model (``symoro list``).
    robot : Robot
    frames : sequence of int, optional
        ``--frames``, passed as the registry's :attr:`~symoro.models.ModelSpec.call` says.
    base_params : bool
        In base inertial parameters: the function's ``base`` option, or the model of the
        robot of base parameters.  Without it, the models that have a ``base`` option are
        given in the standard parameters.
    tree : bool
        ``--tree``: the model of the tree with every motion given (the equivalent tree of a
        closed loop, the base wrench of a moving base: :mod:`symoro.dynamics.structure`).

    Returns
    -------
    Model or BaseParameters
        A :class:`~symoro.core.model.Model`, or for ``base`` the
        :class:`~symoro.identification.BaseParameters`.

    Raises
    ------
    CliError
        An unknown model, frames or ``base_params`` the model does not take.
    """
    entry = _entry(model)
    options = _options(model, entry, tree, base_params)
    if entry.base == registry.BASE_ROBOT:
        robot = base_robot(robot) if base_params else robot
    elif entry.base is not None:
        options[entry.base] = base_params
    function = entry.resolve()
    if frames and entry.call in ("two_frames", "optional_frames"):
        _check_frames(entry, function, robot, frames)
    return _CALLERS[entry.call](function, robot, frames, **options)


def _options(model: str, entry: ModelSpec, tree: bool, base_params: bool) -> dict[str, Any]:
    """The keyword options of ``model``: those a former name implies, ``--tree``; refuses
    ``--tree`` and ``--base-params`` where they do not apply."""
    options: dict[str, Any] = {}
    if model in registry.ALIASES:
        implied = registry.ALIASES[model][1]
        deprecation.warn(f"the model name {model!r}", f"{_replacement(model)!r} (the model "
                         f"follows the robot's structure)")
        options.update(implied)
    if tree:
        if "tree" not in {option.name for option in entry.options}:
            with_tree = [k for k, e in MODELS.items() if any(o.name == "tree" for o in e.options)]
            raise CliError(f"--tree applies to {', '.join(with_tree)}, not to {model!r}")
        options["tree"] = True
    if base_params and entry.base is None:
        raise CliError("--base-params applies to dynamic models "
                       f"({', '.join(k for k, e in MODELS.items() if e.base)}), "
                       f"not to {model!r}")
    return options


def _replacement(model: str) -> str:
    """The command that replaces the former model name ``model`` (``bwr``: ``idm --tree``)."""
    new, implied = registry.ALIASES[model]
    return " ".join([new, *(f"--{k}" for k in implied)])


def _check_frames(entry: ModelSpec, function: Callable[..., Any], robot: Any,
                  frames: Sequence[int]) -> None:
    """Each frame in the range of its menu option (``frame``: 0..NF, ``frame_or_world``:
    -1..NF), read from the registry; the model checks the rest (e.g. n >= 1).  Called after
    the count is known not to exceed the parameters (strict=False: fewer frames is fine)."""
    kinds = {option.name: option.kind for option in entry.options}
    lowest = {"frame": 0, "frame_or_world": -1}
    for name, value in zip(_frame_parameters(function), frames, strict=False):
        low = lowest.get(kinds.get(name, ""), -1)
        if not low <= value <= robot.nf:
            shown = f"-1 for the world, 0..{robot.nf}" if low < 0 else f"0..{robot.nf}"
            raise CliError(f"{robot.name}: frame {name} = {value} does not exist ({shown})")


def _print_list(out: Any) -> None:
    width = max(len(k) for k in MODELS)
    print("Models:", file=out)
    for key, entry in MODELS.items():
        print(f"  {key.ljust(width)}  {entry.description}", file=out)
    print("Sample robots:", file=out)
    print(f"  {', '.join(robots.names())}", file=out)


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="symoro",
        description="Symbolic models of robots (modified DH notation), printed as text, "
                    "LaTeX, Python, C or Matlab. 'symoro list' names the models and the "
                    "sample robots.")
    parser.add_argument("model", help="model to build (e.g. fgm, idm), or 'list'")
    parser.add_argument("robot", nargs="?",
                        help="a .par or .urdf file, or a sample robot's name")
    parser.add_argument("--lang", choices=tuple(registry.LANGUAGES), default="text",
                        help="output language (default: text)")
    parser.add_argument("--frames", type=int, nargs="+", metavar="K",
                        help="frames of trm/fgm (I J), dgm (J ...), jac/det/ijac (N [I [J]])")
    parser.add_argument("--base-params", action="store_true",
                        help="dynamic and identification models in base inertial "
                             "parameters (else in the standard ones)")
    parser.add_argument("--tree", action="store_true",
                        help="dynamic models of the tree itself, every motion given: the "
                             "equivalent tree of closed loops, the base wrench of a moving "
                             "base")
    parser.add_argument("--no-prune", action="store_true",
                        help="keep the equations no output needs")
    parser.add_argument("--cse", action="store_true",
                        help="factor common subexpressions out (SymPy's cse)")
    parser.add_argument("--name", help="function name in python, c and matlab code")
    parser.add_argument("-o", "--output", metavar="FILE", help="write to FILE, not stdout")
    return parser


def _render(model: Any, entry: ModelSpec, lang: str, name: str | None) -> str:
    if lang not in entry.languages:
        raise CliError(f"{entry.name} prints as {' or '.join(entry.languages)}, not {lang}")
    language = registry.LANGUAGES[lang]
    if name and not language.code:
        code = [other.name for other in registry.LANGUAGES.values() if other.code]
        raise CliError(f"--name applies to {', '.join(code[:-1])} and {code[-1]} code, "
                       f"not to {lang}")
    options = {"name": name} if name else {}
    if name and not (name.isascii() and name.isidentifier()):
        raise CliError(f"--name must be an identifier (letters, digits, _), got {name!r}")
    text: str = getattr(model, language.method)(**options)
    return text if text.endswith("\n") else text + "\n"


def _write(path: str, write: Callable[[Path], object]) -> None:
    try:
        write(Path(path))
    except OSError as error:
        raise CliError(f"{path}: cannot write ({error.strerror})") from None


def _run(args: argparse.Namespace) -> int:
    if args.model == "list":
        if args.robot is not None:
            raise CliError("'symoro list' takes no robot")
        _print_list(sys.stdout)
        return 0
    if args.robot is None:
        raise CliError(f"which robot? usage: symoro {args.model} ROBOT "
                       "(a .par or .urdf file, or a sample name)")
    entry = _entry(args.model)  # an unknown model is reported before the robot is read
    if not entry.returns_model and (args.cse or args.no_prune):
        raise CliError(f"--cse and --no-prune apply to models, not to {entry.name!r}")
    robot = load_robot(args.robot)
    model, summary = _built(args, entry, robot)
    if args.output and not entry.returns_model and args.output.lower().endswith(".par"):
        _write(args.output, lambda path: save_par(model.robot, path))
        summary += f", robot {model.robot.name}"
    else:
        text = _render(model, entry, args.lang, args.name)
        if args.output:
            _write(args.output, lambda path: path.write_text(text))
        else:
            sys.stdout.write(text)
    robot_name = getattr(robot, "name", args.robot)
    print(f"{args.model} of {robot_name}: {summary}"
          + (f"; written to {args.output}" if args.output else ""), file=sys.stderr)
    return 0


def _built(args: argparse.Namespace, entry: ModelSpec, robot: Any) -> tuple[Any, str]:
    """The model the command asks for, pruned and CSE'd as asked, and its one-line summary."""
    if args.model in registry.ALIASES:
        print(f"symoro: the model name {args.model!r} is deprecated: use "
              f"{_replacement(args.model)!r} (the model follows the robot's structure)",
              file=sys.stderr)
    with warnings.catch_warnings():  # said above, once, in the command's words
        warnings.simplefilter("ignore", DeprecationWarning)
        model = build_model(args.model, robot, frames=args.frames,
                            base_params=args.base_params, tree=args.tree)
    if not entry.returns_model:  # the base parameters: a table, or their robot as a .par
        return model, f"{len(model.parameters)} base parameters"
    model = model if args.no_prune else model.pruned()
    model = model.cse() if args.cse else model
    return model, f"{len(model.equations)} equations, {model.ops()}"


def _user_errors() -> tuple[type[BaseException], ...]:
    """Exceptions that are the user's mistakes: a bad file, a bad table, a bad frame."""
    # ValueError: what symoro raises for a bad argument (RobotError, a frame that does not
    # exist); other exceptions are bugs and keep their traceback
    return (CliError, OSError, ValueError, ParError, ExpressionError, RobotError, UrdfError,
            BudgetError)


def _one_line(error: BaseException) -> str:
    text = " ".join(str(error).split())
    if isinstance(error, OSError) and error.strerror:
        text = f"{error.filename}: {error.strerror}" if error.filename else error.strerror
    return text or type(error).__name__


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command; returns the exit status (0 done, 2 a user error).

    Examples
    --------
    >>> from symoro.cli import main
    >>> main(["fgm", "planar2r", "-o", "/dev/null"])
    0
    """
    parser = _parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as stop:  # --help, or argparse's own usage error (already printed)
        return int(stop.code or 0)
    try:
        return _run(args)
    except _user_errors() as error:
        print(f"symoro: error: {_one_line(error)}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
