"""The robot description: an immutable, validated table in the modified DH notation.

A robot is a set of frames 1..NF (guide §1.3–1.5).  Frame j is defined relative to its
antecedent a(j) by ``Rot(z, γj) Trans(z, bj) Rot(x, αj) Trans(x, dj) Rot(z, θj) Trans(z, rj)``
(guide eq. 1.3).  For simple and tree structures every frame is a link, so NL = NJ = NF.  For
closed loops (guide §1.5) frames 1..NL are the links of the equivalent tree, frames NL+1..NJ
are the cut joints and frames NJ+1..NF (σ = 2) are the frames aligned with them on the other
side of each cut.

Everything here is data: the models are free functions that read a :class:`Robot`.  The rules
a valid table obeys are checked by :mod:`symoro.robot_checks`, which reports what is wrong as
data; this module raises it as a :class:`RobotError`.

Examples
--------
>>> from symoro.robot import Robot
>>> robot = Robot.serial(3)
>>> robot.nl, robot.nj, robot.nf
(3, 3, 3)
>>> robot.frame(2).theta
th2
>>> robot.chain(3)
(1, 2, 3)
"""

from __future__ import annotations

import dataclasses
import operator
import warnings
from dataclasses import dataclass, field
from enum import IntEnum
from typing import Any, Mapping, Sequence, SupportsIndex, TypeAlias, TypeVar

import sympy

from symoro import services
from symoro.robot_checks import (
    Problem,
    antecedent_problem,
    frame_problem,
    length_problem,
    not_real,
    numbering_problem,
    overrides_problem,
    size_problem,
    state_clash_problem,
    structure_problem,
    symbol_name_problem,
    symbol_names_problem,
    text_problem,
    transform_problem,
)

__all__ = [
    "Structure",
    "Frame",
    "Link",
    "Joint",
    "Robot",
    "RobotError",
    "RobotWarning",
    "GEOMETRIC_FIELDS",
    "STRUCTURE_FIELDS",
    "TRANSFORM_FIELDS",
    "DYNAMIC_FIELDS",
    "INERTIA_FIELDS",
    "MOMENT_FIELDS",
    "INERTIAL_FIELDS",
    "DRIVE_FIELDS",
    "WRENCH_FIELDS",
    "JOINT_FIELDS",
    "JOINT_STATE_FIELDS",
    "BASE_FIELDS",
    "BASE_MOTION_FIELDS",
    "indexed_name",
    "symbol_name_problem",
    "parameter_places",
    "check_sizes",
    "check_structure",
]

Expr: TypeAlias = sympy.Expr

#: The six parameters of a frame's transform ``iTj`` (guide eq. 1.3), in the order of
#: :func:`symoro.core.frames.mdh_matrix`'s arguments.
TRANSFORM_FIELDS = ("gamma", "b", "alpha", "d", "theta", "r")
#: The integer fields of a frame: its antecedent a(j), its joint type σj, its actuation μj.
STRUCTURE_FIELDS = ("ant", "sigma", "mu")
#: Per-frame fields, in the order of the guide's tables.
GEOMETRIC_FIELDS = (*STRUCTURE_FIELDS, *TRANSFORM_FIELDS)
#: The inertia tensor of link j about the origin of frame j, in frame j (its six elements).
INERTIA_FIELDS = ("XX", "XY", "XZ", "YY", "YZ", "ZZ")
#: The first moments of link j about the origin of frame j, in frame j.
MOMENT_FIELDS = ("MX", "MY", "MZ")
#: The ten standard inertial parameters of link j: inertia, first moments, mass.
INERTIAL_FIELDS = (*INERTIA_FIELDS, *MOMENT_FIELDS, "M")
#: The drive of joint j, kept with link j: rotor inertia, Coulomb and viscous friction.
DRIVE_FIELDS = ("IA", "FS", "FV")
#: The wrench exerted by link j on the environment: force, then moment about O_j.
WRENCH_FIELDS = ("FX", "FY", "FZ", "CX", "CY", "CZ")
#: Per-link dynamic parameters, in frame j (guide §3.2; paper §III-B).
DYNAMIC_FIELDS = (*INERTIAL_FIELDS, *DRIVE_FIELDS, *WRENCH_FIELDS)
#: The joint state fields a model reads or computes: velocity, acceleration, torque.
JOINT_STATE_FIELDS = ("QP", "QDP", "GAM")
#: Per-joint fields.
JOINT_FIELDS = ("eta", "k", *JOINT_STATE_FIELDS)
#: The base's motion: angular velocity and acceleration, linear velocity and acceleration.
BASE_MOTION_FIELDS = ("W0", "WP0", "V0", "VP0")
#: Per-robot vectors, in the order of a ``.par`` file's base section (Z is 4x4, row-major).
BASE_FIELDS = (*BASE_MOTION_FIELDS, "Z", "G")


class RobotError(ValueError):
    """An invalid robot description.

    The message names the field and the frame, link or joint at fault; the same facts are
    kept as attributes, so that a reader (:mod:`symoro.io.par`, the editor) can point at the
    place they came from without parsing the message.

    Attributes
    ----------
    field : str or None
        The field at fault, spelled as in the guide's tables and the ``.par`` keys (``NL``,
        ``NJ``, ``NF``, ``Type``, ``ant``, ``theta``, ``XX``, ``eta``, ``G``, ``is_mobile``…);
        None when no single field is.
    index : int or None
        For per-frame, per-link and per-joint fields, the number of the frame, link or joint;
        for base vectors the component, from 1; None when the whole field is at fault.

    Examples
    --------
    >>> try:
    ...     Robot.from_table("bad", sigma=[0, 3])
    ... except RobotError as error:
    ...     print(error.field, error.index, "|", error)
    sigma 2 | sigma of frame 2 is 3: expected 0 (revolute), 1 (prismatic) or 2 (fixed frame)
    """

    def __init__(self, message: str, *, field: str | None = None,
                 index: int | None = None) -> None:
        super().__init__(message)
        self.field = field
        self.index = index

    def __reduce__(self) -> tuple[Any, ...]:  # keep the keyword-only attributes in pickles
        return (_rebuild_robot_error, (str(self), self.field, self.index))


def _raise(problem: Problem | None) -> None:
    """Raise the problem a check found (:mod:`symoro.robot_checks`) as a :class:`RobotError`."""
    if problem is not None:
        raise RobotError(problem.message, field=problem.field, index=problem.index)


def _rebuild_robot_error(message: str, field: str | None, index: int | None) -> RobotError:
    return RobotError(message, field=field, index=index)


class RobotWarning(UserWarning):
    """A value that is possible but unusual, e.g. a negative inertia: it may be meant (a
    regrouped base parameter such as ``XXR2 = XX2 - YY2`` is often negative), so the robot is
    built and the value is only reported.

    Examples
    --------
    >>> import warnings
    >>> import symoro as sm
    >>> with warnings.catch_warnings():
    ...     warnings.simplefilter("error", sm.RobotWarning)
    ...     sm.Robot.serial(1).subs({"ZZ1": -1})
    Traceback (most recent call last):
    ...
    symoro.robot.RobotWarning: ZZ of link 1 is -1 < 0: not a physical inertia (fine if it is a
    regrouped base parameter)
    """


class Structure(IntEnum):
    """The ``Type`` of a ``.par`` file.

    Examples
    --------
    >>> import symoro as sm
    >>> sm.robots.load("sr400").structure.name
    'CLOSED_LOOP'
    """

    SIMPLE = 0
    TREE = 1
    CLOSED_LOOP = 2


def _sym(name: str) -> sympy.Symbol:
    return sympy.Symbol(name, real=True)


def _as_expr(value: object, where: str, field: str | None = None,
             index: int | None = None) -> Expr:
    """Numbers and SymPy objects only: text goes through :mod:`symoro.io.expr` first."""
    if isinstance(value, sympy.Expr):
        return value
    if isinstance(value, bool):
        return sympy.Integer(int(value))
    if isinstance(value, int):
        return sympy.Integer(value)
    if isinstance(value, float):
        return sympy.Float(value)
    raise RobotError(f"{where}: expected a number or a SymPy expression, got {value!r}",
                     field=field, index=index)


def _as_int(value: object, field: str, index: int, kind: str = "frame") -> int:
    """Integers only (Python, NumPy or SymPy): ``int(0.5)`` would silently give 0."""
    if isinstance(value, SupportsIndex):
        return operator.index(value)
    raise RobotError(f"{field} of {kind} {index}: expected an integer, got {value!r}",
                     field=field, index=index)


def check_sizes(nl: int, nj: int, nf: int) -> None:
    """Check NL >= 1, NJ >= NL and NF = NJ + B for B = NJ - NL loops (guide eq. 1.5).

    A reader calls it before it reads the lists, whose lengths follow from the sizes.

    Raises
    ------
    RobotError
        With ``field`` ``"NL"``, ``"NJ"`` or ``"NF"``.

    Examples
    --------
    >>> check_sizes(2, 3, 3)
    Traceback (most recent call last):
    ...
    symoro.robot.RobotError: expected NF = 2*NJ - NL = 4 for 1 loop(s), got 3
    """
    _raise(size_problem(nl, nj, nf))


def check_structure(structure: Structure | int, nl: int, nj: int, ant: Sequence[int]) -> None:
    """Check that ``Type`` agrees with the table (guide §5.4.1: 0 simple, 1 tree, 2 closed).

    Raises
    ------
    RobotError
        With ``field`` ``"Type"``.

    Examples
    --------
    >>> check_structure(0, 2, 2, [0, 0])
    Traceback (most recent call last):
    ...
    symoro.robot.RobotError: Type = 0 (simple chain) needs a(j) = j - 1, but a(2) = 0: \
expected Type = 1 (tree)
    """
    _raise(structure_problem(int(_as_structure(structure)), nl, nj, ant))


def _check_antecedents(ant: Sequence[int]) -> None:
    """a(j) names a frame, the antecedents lead back to the base and a(j) < j (guide §1.4):
    :func:`symoro.robot_checks.antecedent_problem`, raised."""
    _raise(antecedent_problem(ant))


#: The fields a model may compute (the IDM's GAMj, the DDM's QDPj, the loops' passive QPj):
#: their symbols are never parameters too.
_COMPUTED_FIELDS = JOINT_STATE_FIELDS


def _places(robot: "Robot") -> list[tuple[str, int, sympy.Basic]]:
    """``(field, index, value)`` of every expression of the description."""
    places: list[tuple[str, int, sympy.Basic]] = []
    rows: tuple[Frame | Link | Joint, ...] = (*robot.frames, *robot.links, *robot.joints)
    for row in rows:
        places += [(f.name, row.j, getattr(row, f.name)) for f in dataclasses.fields(row)
                   if isinstance(getattr(row, f.name), sympy.Basic)]
    for key in BASE_FIELDS:
        places += [(key, k, value) for k, value in enumerate(getattr(robot, key), start=1)]
    return places


def parameter_places(robot: "Robot") -> list[tuple[str, int, set[sympy.Symbol]]]:
    """``(field, index, symbols)`` of the parameters: every field but the state (a frame's
    own joint variable, ``QP``, ``QDP``, ``GAM``, the base motion).  Every model takes these
    symbols as inputs, whatever their names (:func:`symoro.core.equations.new_system`).

    >>> import sympy
    >>> robot = Robot.serial(1, d=[sympy.Symbol("L", real=True)])
    >>> [(key, j, symbols) for key, j, symbols in parameter_places(robot)][3]
    ('d', 1, {L})
    """
    out = []
    joint_field = {f.j: {0: "theta", 1: "r"}.get(f.sigma) for f in robot.frames}
    for key, index, value in _places(robot):
        if key in _COMPUTED_FIELDS or key in BASE_MOTION_FIELDS:
            continue
        symbols = set(value.free_symbols)
        if key in GEOMETRIC_FIELDS and joint_field.get(index) == key:
            symbols -= {robot.frame(index).q}
        out.append((key, index, symbols))
    return out


def _check_names(robot: "Robot") -> None:
    """Every symbol of every field has a valid name (:func:`symbol_name_problem`), and no
    symbol is both a joint's ``QP``, ``QDP`` or ``GAM`` and a parameter: a model would
    compute the one and read the other (a joint variable used as a parameter is checked with
    the joint variables)."""
    _raise(text_problem(robot.name, "name"))
    _raise(symbol_names_problem(_places(robot)))
    _raise(state_clash_problem(_places(robot), parameter_places(robot), _COMPUTED_FIELDS))


def indexed_name(base: str, *indices: int, wide: bool = False) -> str:
    """Name a quantity the SYMORO way: ``W32`` is component 3 of ω of link 2.

    With ``wide`` (robots of ten frames or more) indices are separated so that names stay
    unambiguous: ``W3_12``.

    >>> indexed_name("W", 3, 2), indexed_name("W", 3, 12, wide=True)
    ('W32', 'W3_12')

    Examples
    --------
    >>> from symoro.robot import indexed_name
    >>> indexed_name("W", 3, 2), indexed_name("W", 12, 2, wide=True)
    ('W32', 'W12_2')
    """
    if not indices:
        return base
    if wide:
        return base + "_".join(str(i) for i in indices)
    return base + "".join(str(i) for i in indices)


@dataclass(frozen=True)
class Frame:
    """Frame j of the MDH table (guide §1.3–1.5).

    Examples
    --------
    >>> import symoro as sm
    >>> frame = sm.robots.load("planar2r").frames[1]
    >>> frame.j, frame.ant, frame.d, frame.theta
    (2, 1, L1, th2)
    """

    j: int
    ant: int
    sigma: int
    mu: int
    gamma: Expr
    b: Expr
    alpha: Expr
    d: Expr
    theta: Expr
    r: Expr

    @property
    def is_revolute(self) -> bool:
        return self.sigma == 0

    @property
    def is_prismatic(self) -> bool:
        return self.sigma == 1

    @property
    def is_fixed(self) -> bool:
        return self.sigma == 2

    @property
    def q(self) -> sympy.Symbol | None:
        """The joint variable: the symbol of θj (revolute) or rj (prismatic), else None."""
        if self.sigma == 2:
            return None
        return _joint_symbol(self.theta if self.sigma == 0 else self.r, self.sigma)


def _joint_symbol(value: Expr, sigma: int) -> sympy.Symbol | None:
    symbols = sorted(value.free_symbols, key=lambda s: s.name)
    if len(symbols) == 1:
        return symbols[0]
    prefixes = ("th", "t", "q") if sigma == 0 else ("r", "q")
    preferred = [s for s in symbols if s.name.lower().startswith(prefixes)]
    return preferred[0] if len(preferred) == 1 else None


@dataclass(frozen=True)
class Link:
    """Dynamic parameters of link j, all expressed in frame j (guide §3.2; paper §III-B).

    Examples
    --------
    >>> import symoro as sm
    >>> link = sm.robots.load("planar2r").links[0]
    >>> link.j, link.M, link.ZZ
    (1, M1, ZZ1)
    """

    j: int
    XX: Expr
    XY: Expr
    XZ: Expr
    YY: Expr
    YZ: Expr
    ZZ: Expr
    MX: Expr
    MY: Expr
    MZ: Expr
    M: Expr
    IA: Expr
    FS: Expr
    FV: Expr
    FX: Expr
    FY: Expr
    FZ: Expr
    CX: Expr
    CY: Expr
    CZ: Expr

    @property
    def inertia(self) -> sympy.Matrix:
        """The inertia tensor about the origin of frame j, ``jJj``."""
        return sympy.Matrix([
            [self.XX, self.XY, self.XZ],
            [self.XY, self.YY, self.YZ],
            [self.XZ, self.YZ, self.ZZ],
        ])

    @property
    def first_moment(self) -> sympy.Matrix:
        """``jMSj = (MX, MY, MZ)``: mass times the centre of mass position."""
        return sympy.Matrix([self.MX, self.MY, self.MZ])

    @property
    def external_force(self) -> sympy.Matrix:
        """Force exerted by link j on the environment, ``(FX, FY, FZ)``."""
        return sympy.Matrix([self.FX, self.FY, self.FZ])

    @property
    def external_moment(self) -> sympy.Matrix:
        """Moment about Oj exerted by link j on the environment, ``(CX, CY, CZ)``."""
        return sympy.Matrix([self.CX, self.CY, self.CZ])


@dataclass(frozen=True)
class Joint:
    """Joint j: flexibility and the joint velocity, acceleration and torque symbols.

    Examples
    --------
    >>> import symoro as sm
    >>> joint = sm.robots.load("planar2r").joints[0]
    >>> joint.QP, joint.QDP, joint.GAM
    (QP1, QDP1, GAM1)
    """

    j: int
    eta: int
    k: Expr
    QP: Expr
    QDP: Expr
    GAM: Expr


def _vector(values: Sequence[object], size: int, name: str) -> tuple[Expr, ...]:
    values = tuple(values)
    if len(values) != size:
        raise RobotError(f"{name}: expected {size} values, got {len(values)}", field=name)
    return tuple(_as_expr(v, f"{name}[{i}]", name, i + 1) for i, v in enumerate(values))


def _default_structure(nl: int, nj: int, ant: Sequence[int]) -> Structure:
    if nj > nl:
        return Structure.CLOSED_LOOP
    if all(a == j for j, a in enumerate(ant)):
        return Structure.SIMPLE
    return Structure.TREE


def _as_structure(value: Structure | int) -> Structure:
    if value not in (0, 1, 2):
        raise RobotError(f"expected 0 (simple), 1 (tree) or 2 (closed loop) for Type, "
                         f"got {value}", field="Type")
    return Structure(value)


#: The expression fields of a frame and of a joint (the others are integers).
_PER_FRAME = TRANSFORM_FIELDS
_PER_JOINT = tuple(key for key in JOINT_FIELDS if key != "eta")


def _place(key: str, index: int) -> str:
    """``d of frame 3``, ``M of link 2``, ``k of joint 1``, ``Z[4]`` (from 1)."""
    if key in BASE_FIELDS:
        return f"{key}[{index}]"
    kind = "frame" if key in _PER_FRAME else "joint" if key in _PER_JOINT else "link"
    return f"{key} of {kind} {index}"


#: Dynamic parameters that are positive for a physical body but may be meant otherwise.
_WARN_IF_NEGATIVE = ("XX", "YY", "ZZ", "IA")


def _negative(value: Expr) -> bool:
    """A number below zero (symbolic values are not judged: their sign is unknown)."""
    return bool(value.is_number) and value.is_extended_negative is True


def _check_physical(links: Sequence[Link], z: Sequence[Expr]) -> None:
    """A mass is never negative (an error); a negative inertia is reported as a
    :class:`RobotWarning`; a numeric Z must be a rigid transform."""
    for link in links:
        if _negative(link.M):
            raise RobotError(f"M of link {link.j} is {link.M}: a mass cannot be negative",
                             field="M", index=link.j)
        for key in _WARN_IF_NEGATIVE:
            value = getattr(link, key)
            if _negative(value):
                warnings.warn(f"{key} of link {link.j} is {value} < 0: not a physical "
                              f"inertia (fine if it is a regrouped base parameter)",
                              RobotWarning, stacklevel=6)
    _raise(transform_problem(z))


_Row = TypeVar("_Row", Frame, Link, Joint)

_IDENTITY_Z = tuple(sympy.Integer(v) for v in (1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1))


@dataclass(frozen=True)
class Robot:
    """An immutable robot description, validated on creation.

    Build one with :meth:`Robot.serial`, :meth:`Robot.from_table`, :func:`symoro.load_par` or
    :func:`symoro.robots.load`; derive variants with :meth:`replace_frame`,
    :meth:`replace_link`, :meth:`replace_joint` and :meth:`subs`.

    Examples
    --------
    >>> import symoro as sm
    >>> robot = sm.robots.load("planar2r")
    >>> robot.nl, robot.nj, robot.nf, robot.structure.name
    (2, 2, 2, 'SIMPLE')
    """

    name: str
    nl: int
    nj: int
    nf: int
    structure: Structure
    frames: tuple[Frame, ...]
    links: tuple[Link, ...]
    joints: tuple[Joint, ...]
    is_floating: bool = False
    is_mobile: bool = False
    G: tuple[Expr, Expr, Expr] = (sympy.Integer(0), sympy.Integer(0), _sym("G3"))
    Z: tuple[Expr, ...] = _IDENTITY_Z
    W0: tuple[Expr, Expr, Expr] = (sympy.Integer(0),) * 3
    WP0: tuple[Expr, Expr, Expr] = (sympy.Integer(0),) * 3
    V0: tuple[Expr, Expr, Expr] = (sympy.Integer(0),) * 3
    VP0: tuple[Expr, Expr, Expr] = (sympy.Integer(0),) * 3
    _children: tuple[tuple[int, ...], ...] = field(init=False, repr=False, compare=False)

    # -- validation ---------------------------------------------------------------------
    def __post_init__(self) -> None:
        self._check_header()
        self._check_rows()
        ant = [frame.ant for frame in self.frames]
        _check_antecedents(ant)
        check_structure(self.structure, self.nl, self.nj, ant)
        for frame in self.frames:
            _raise(frame_problem(frame, self.nl, self.nj))
        for joint in self.joints:
            if joint.eta not in (0, 1):
                raise RobotError(f"eta of joint {joint.j} is {joint.eta}: expected 0 (rigid) "
                                 f"or 1 (flexible)", field="eta", index=joint.j)
        for name in BASE_FIELDS:
            # plain numbers become SymPy numbers, so every field holds expressions
            object.__setattr__(self, name,
                               _vector(getattr(self, name), 16 if name == "Z" else 3, name))
        _check_names(self)  # no code is ever made from a name (printers, compile)
        self._check_values()
        children: list[list[int]] = [[] for _ in range(self.nf + 1)]
        for frame in self.frames:
            children[frame.ant].append(frame.j)
        object.__setattr__(self, "_children", tuple(tuple(c) for c in children))

    def _check_header(self) -> None:
        if not self.name or not isinstance(self.name, str):
            raise RobotError("the robot needs a name", field="name")
        check_sizes(self.nl, self.nj, self.nf)
        if self.is_floating and self.is_mobile:
            raise RobotError("a robot is either floating (is_floating = 1) or wheeled mobile "
                             "(is_mobile = 1), not both", field="is_mobile")

    def _check_rows(self) -> None:
        """As many rows as NF, NL (+ link 0 for a moving base) and NJ say, numbered in order."""
        first = 0 if self.has_moving_base else 1
        tables: tuple[tuple[str, Sequence[Frame | Link | Joint], int, int], ...] = (
            ("frame", self.frames, 1, self.nf), ("link", self.links, first, self.nl),
            ("joint", self.joints, 1, self.nj))
        for kind, rows, start, last in tables:
            _raise(numbering_problem(kind, rows, start, last))

    def _check_values(self) -> None:
        """Each joint its own variable, used nowhere else; real values; physical data.

        A joint variable in another field (``d = {0, L2, th1}``) would make the geometry
        depend on another joint's motion, which no model of the guide allows; two joints
        sharing one variable (``theta = {th1, th1, th3}``) would silently couple them.
        """
        owners: dict[sympy.Basic, tuple[str, int]] = {}
        for frame in self.frames[: self.nj]:
            if frame.sigma == 2:
                continue
            where = ("theta" if frame.sigma == 0 else "r", frame.j)
            q = self.variable(frame.j)
            if q in owners:
                raise RobotError(f"{where[0]} of frame {frame.j}: {q} is already the variable "
                                 f"of joint {owners[q][1]}: each joint needs its own variable",
                                 field=where[0], index=frame.j)
            owners[q] = where
        for key, index, value in _places(self):
            if not_real(value):
                raise RobotError(f"{_place(key, index)} is {value}, which is not a real "
                                 f"number: complex values are refused", field=key, index=index)
            for q in value.free_symbols & owners.keys():
                if owners[q] != (key, index):
                    what = "the geometry" if key in _PER_FRAME else "a parameter"
                    raise RobotError(
                        f"{_place(key, index)} uses {q}, the variable of joint "
                        f"{owners[q][1]}: {what} cannot depend on a joint's variable "
                        f"(expected a constant or a parameter)", field=key, index=index)
        _check_physical(self.links, self.Z)

    # -- construction -------------------------------------------------------------------
    @classmethod
    def from_table(
        cls,
        name: str,
        *,
        ant: Sequence[int] | None = None,
        sigma: Sequence[int],
        mu: Sequence[int] | None = None,
        gamma: Sequence[object] | None = None,
        b: Sequence[object] | None = None,
        alpha: Sequence[object] | None = None,
        d: Sequence[object] | None = None,
        theta: Sequence[object] | None = None,
        r: Sequence[object] | None = None,
        nl: int | None = None,
        nj: int | None = None,
        structure: Structure | int | None = None,
        dynamics: Mapping[str, Sequence[object]] | None = None,
        joints: Mapping[str, Sequence[object]] | None = None,
        is_floating: bool = False,
        is_mobile: bool = False,
        **base: Sequence[object],
    ) -> "Robot":
        """Build a robot from the columns of its geometric table.

        Missing columns take the defaults of a new robot in SYMORO: ``a(j) = j-1``, μ = 1,
        γ = b = α = d = 0, θj = thj for revolute joints (else 0), rj = rj for prismatic
        joints (else 0), every dynamic parameter its default symbol (``XX1``, ``MX2``…).
        ``base`` takes ``G``, ``Z``, ``W0``, ``WP0``, ``V0``, ``VP0``.

        >>> Robot.from_table("rp", sigma=[0, 1]).frame(2).r
        r2
        """
        nf = len(sigma)
        ant = list(ant) if ant is not None else list(range(nf))
        mu = list(mu) if mu is not None else [1] * nf
        wide = nf >= 10
        columns = _transform_columns(sigma, wide, gamma=gamma, b=b, alpha=alpha, d=d,
                                     theta=theta, r=r)
        for key, values in {"ant": ant, "mu": mu, **columns}.items():
            _raise(length_problem(key, values, nf, "frame"))
        nl, nj = _link_and_joint_counts(nf, nl, nj)
        if structure is None:
            structure = _default_structure(nl, nj, ant)
        frames = _frames(ant, sigma, mu, columns)
        first = 0 if is_floating or is_mobile else 1
        links, joint_rows = _dynamic_rows(nl, nj, first, wide, dynamics, joints)
        extra = _base_vectors(base)
        return cls(name=name, nl=nl, nj=nj, nf=nf, structure=_as_structure(structure),
                   frames=frames, links=links, joints=joint_rows,
                   is_floating=is_floating, is_mobile=is_mobile, **extra)

    @classmethod
    def serial(cls, n: int, name: str | None = None, sigma: Sequence[int] | None = None,
               **columns: Any) -> "Robot":
        """A serial chain of ``n`` joints with default symbols (revolute unless ``sigma``).

        ``columns`` are the other arguments of :meth:`from_table` (Any: they differ in type).
        """
        sigma = list(sigma) if sigma is not None else [0] * n
        return cls.from_table(name or f"serial{n}", sigma=sigma, **columns)

    # -- derived robots -----------------------------------------------------------------
    def replace(self, **changes: Any) -> "Robot":
        """A copy with some top-level fields changed (validated again).

        >>> Robot.serial(1).replace(G=(0, 0, -9.81)).G
        (0, 0, -9.81000000000000)
        """
        # Any: the fields are of several types, checked by the validation of the copy
        return dataclasses.replace(self, **changes)

    def replace_frame(self, j: int, **changes: object) -> "Robot":
        frames = list(self.frames)
        frames[j - 1] = dataclasses.replace(frames[j - 1], **_exprs(changes, "frame", j))
        return self.replace(frames=tuple(frames))

    def replace_link(self, j: int, **changes: object) -> "Robot":
        links = list(self.links)
        i = j - self.links[0].j
        links[i] = dataclasses.replace(links[i], **_exprs(changes, "link", j))
        return self.replace(links=tuple(links))

    def replace_joint(self, j: int, **changes: object) -> "Robot":
        joints = list(self.joints)
        joints[j - 1] = dataclasses.replace(joints[j - 1], **_exprs(changes, "joint", j))
        return self.replace(joints=tuple(joints))

    def subs(self, values: Mapping[sympy.Symbol | str, object]) -> "Robot":
        """Substitute parameter values (e.g. a numeric set) everywhere but the joint variables.

        >>> Robot.serial(2).subs({"XX1": 0}).link(1).XX
        0
        """
        mapping: dict[sympy.Basic, sympy.Basic] = {
            (_sym(k) if isinstance(k, str) else k): _as_expr(v, str(k))
            for k, v in values.items()}
        protected = {q for q in self.joint_variables if q is not None}
        clash = protected & set(mapping)
        if clash:
            raise RobotError(f"cannot substitute joint variable(s) "
                             f"{', '.join(sorted(s.name for s in clash))}")

        def sub(value: Any) -> Any:  # Any: a row's fields are ints or expressions
            if isinstance(value, sympy.Basic):
                return value.xreplace(mapping)
            return value

        def sub_row(row: _Row) -> _Row:
            return dataclasses.replace(row, **{f.name: sub(getattr(row, f.name))
                                              for f in dataclasses.fields(row)})

        return self.replace(
            frames=tuple(sub_row(f) for f in self.frames),
            links=tuple(sub_row(link) for link in self.links),
            joints=tuple(sub_row(jt) for jt in self.joints),
            **{key: tuple(sub(v) for v in getattr(self, key))
               for key in BASE_FIELDS})

    # -- lookups ------------------------------------------------------------------------
    def frame(self, j: int) -> Frame:
        """Frame j, 1 <= j <= NF."""
        if not 1 <= j <= self.nf:
            raise IndexError(f"frame {j} does not exist (1..{self.nf})")
        return self.frames[j - 1]

    def link(self, j: int) -> Link:
        """The dynamic parameters of link j (link 0 only for a floating or mobile base)."""
        first = self.links[0].j
        if not first <= j <= self.nl:
            raise IndexError(f"link {j} does not exist ({first}..{self.nl})")
        return self.links[j - first]

    def joint(self, j: int) -> Joint:
        if not 1 <= j <= self.nj:
            raise IndexError(f"joint {j} does not exist (1..{self.nj})")
        return self.joints[j - 1]

    @property
    def wide(self) -> bool:
        """True when indices need a separator in names (ten frames or more)."""
        return self.nf >= 10

    @property
    def has_moving_base(self) -> bool:
        return self.is_floating or self.is_mobile

    @property
    def n_loops(self) -> int:
        """B = NJ - NL (guide eq. 1.5)."""
        return self.nj - self.nl

    @property
    def gravity(self) -> sympy.Matrix:
        return sympy.Matrix(self.G)

    @property
    def base_transform(self) -> sympy.Matrix:
        """Z, the placement of frame 0 in the world frame (4×4)."""
        return sympy.Matrix(4, 4, list(self.Z))

    # -- structure queries --------------------------------------------------------------
    def children(self, j: int) -> tuple[int, ...]:
        """Frames whose antecedent is j."""
        return self._children[j]

    def chain(self, j: int, root: int = 0) -> tuple[int, ...]:
        """The frames from ``root`` (excluded) down to ``j`` (included), base side first."""
        path: list[int] = []
        while j != root:
            if j == 0:
                raise ValueError(f"frame {root} is not an ancestor of the frame asked for")
            path.append(j)
            j = self.frames[j - 1].ant
        return tuple(reversed(path))

    def common_ancestor(self, i: int, j: int) -> int:
        ancestors_i = set(self.chain(i)) | {0}
        while j not in ancestors_i:
            j = self.frames[j - 1].ant
        return j

    def path(self, i: int, j: int) -> tuple[tuple[int, ...], tuple[int, ...]]:
        """The tree path from frame i to frame j: ``(up, down)``.

        ``up`` lists the frames left while climbing from i to the common ancestor, ``down``
        the frames entered while descending to j (guide §1.6, eq. 1.9), so that
        ``iTj = Π_{k in up} (a(k)Tk)^-1 · Π_{k in down} a(k)Tk``.
        """
        root = self.common_ancestor(i, j)
        return tuple(reversed(self.chain(i, root))), self.chain(j, root)

    @property
    def terminal_frames(self) -> tuple[int, ...]:
        """Frames of the equivalent tree with no child: the end effectors."""
        return tuple(f.j for f in self.frames[: self.nl] if not any(
            c <= self.nl for c in self.children(f.j)))

    @property
    def loops(self) -> tuple[tuple[int, int], ...]:
        """Each loop as ``(k, k + B)``: cut joint frame k and its closing frame (guide §1.5)."""
        b = self.n_loops
        return tuple((k, k + b) for k in range(self.nl + 1, self.nj + 1))

    @property
    def joint_variables(self) -> tuple[sympy.Symbol | None, ...]:
        """q1..qNJ (None for σ = 2 frames)."""
        return tuple(f.q for f in self.frames[: self.nj])

    def variable(self, j: int) -> sympy.Symbol:
        """The variable of joint j, which must move (σ ≠ 2).

        >>> Robot.serial(2).variable(2)
        th2
        """
        q = self.frame(j).q
        if q is None:
            raise RobotError(f"frame {j} is fixed (sigma = 2): it has no joint variable",
                             field="sigma", index=j)
        return q

    @property
    def active_joints(self) -> tuple[int, ...]:
        return tuple(f.j for f in self.frames[: self.nj] if f.mu == 1 and f.sigma != 2)

    @property
    def passive_joints(self) -> tuple[int, ...]:
        """Passive joints (μ = 0) of the tree and cut joints: the unknowns of the loops
        (guide §1.5, eq. 2.38), the rows of the loops' W."""
        return tuple(f.j for f in self.frames[: self.nj] if f.mu == 0 and f.sigma != 2)

    @property
    def moving_joints(self) -> tuple[int, ...]:
        """Joints of the equivalent tree that are not fixed (σ ≠ 2), 1..NL."""
        return tuple(f.j for f in self.frames[: self.nl] if f.sigma != 2)

    def symbol_names(self) -> set[str]:
        """Names of every symbol the description uses (intermediate variables avoid them).

        >>> sorted(Robot.serial(1).symbol_names())[:4]
        ['CX1', 'CY1', 'CZ1', 'FS1']
        """
        return {s.name for _, _, value in _places(self) for s in value.free_symbols}

    def state_symbols(self) -> set[sympy.Symbol]:
        """Symbols of the state: joint variables, QP, QDP, GAM and the base motion.

        Everything else in the description is a parameter (see :meth:`Model.split`).

        >>> sorted(s.name for s in Robot.serial(1).state_symbols())
        ['GAM1', 'QDP1', 'QP1', 'th1']
        """
        state = {q for q in self.joint_variables if q is not None}
        for joint in self.joints:
            for value in (joint.QP, joint.QDP, joint.GAM):
                state |= value.free_symbols
        for key in BASE_MOTION_FIELDS:
            for value in getattr(self, key):
                state |= value.free_symbols
        return state

    def _repr_html_(self) -> str:
        # the printers sit above the description: they provide its HTML (symoro.services)
        html: str = services.lookup("display.robot_html")(self)
        return html

    def __repr__(self) -> str:
        kind = {Structure.SIMPLE: "simple", Structure.TREE: "tree",
                Structure.CLOSED_LOOP: "closed loop"}[self.structure]
        extras = "".join([", floating" if self.is_floating else "",
                          ", mobile" if self.is_mobile else ""])
        return (f"<Robot {self.name!r}: {kind}{extras}, NL={self.nl}, NJ={self.nj}, "
                f"NF={self.nf}>")


def _exprs(changes: Mapping[str, object], kind: str, j: int) -> dict[str, Any]:
    """The changes of one row: integers for the integer fields, expressions elsewhere."""
    ints = {"ant", "sigma", "mu", "eta", "j"}
    return {k: (_as_int(v, k, j, kind) if k in ints else _as_expr(v, f"{k} of {kind} {j}", k, j))
            for k, v in changes.items()}


def _transform_columns(sigma: Sequence[int], wide: bool,
                       **given: Sequence[object] | None) -> dict[str, Sequence[object]]:
    """The six transform columns of :meth:`Robot.from_table`, the missing ones by default:
    zeros, but θj = thj for a revolute joint and rj = rj for a prismatic one."""
    zeros = [0] * len(sigma)
    theta, r = given["theta"], given["r"]
    if theta is None:
        theta = [_sym(indexed_name("th", j, wide=wide)) if s == 0 else 0
                 for j, s in enumerate(sigma, start=1)]
    if r is None:
        r = [_sym(indexed_name("r", j, wide=wide)) if s == 1 else 0
             for j, s in enumerate(sigma, start=1)]
    # ``or``, not ``is None``: an empty column also takes the default, as it always has
    return {"gamma": given["gamma"] or zeros, "b": given["b"] or zeros,
            "alpha": given["alpha"] or zeros, "d": given["d"] or zeros, "theta": theta, "r": r}


def _link_and_joint_counts(nf: int, nl: int | None, nj: int | None) -> tuple[int, int]:
    """NL and NJ from NF = 2 NJ - NL (guide eq. 1.5) when one or both are not given."""
    if nj is None:
        nj = nf if nl is None else nf - (nf - nl) // 2
    if nl is None:
        nl = 2 * nj - nf
    return nl, nj


def _frames(ant: Sequence[int], sigma: Sequence[int], mu: Sequence[int],
            columns: Mapping[str, Sequence[object]]) -> tuple[Frame, ...]:
    """The rows of the geometric table, from its columns (one value per frame each)."""
    return tuple(
        Frame(j=j, ant=_as_int(ant[j - 1], "ant", j), sigma=_as_int(sigma[j - 1], "sigma", j),
              mu=_as_int(mu[j - 1], "mu", j),
              **{key: _as_expr(columns[key][j - 1], f"{key} of frame {j}", key, j)
                 for key in columns})
        for j in range(1, len(sigma) + 1))


def _dynamic_rows(nl: int, nj: int, first: int, wide: bool,
                  dynamics: Mapping[str, Sequence[object]] | None,
                  joints: Mapping[str, Sequence[object]] | None,
                  ) -> tuple[tuple[Link, ...], tuple[Joint, ...]]:
    """Links ``first..NL`` and joints 1..NJ: default symbols, but for the columns given."""
    _raise(overrides_problem(dynamics, DYNAMIC_FIELDS, nl + 1 - first, "link"))
    _raise(overrides_problem(joints, JOINT_FIELDS, nj, "joint"))
    links = tuple(default_link(j, wide=wide, overrides=dynamics, index=j - first)
                  for j in range(first, nl + 1))
    joint_rows = tuple(default_joint(j, wide=wide, overrides=joints)
                       for j in range(1, nj + 1))
    return links, joint_rows


def _base_vectors(base: Mapping[str, Sequence[object]]) -> dict[str, tuple[Expr, ...]]:
    """The base vectors given to :meth:`Robot.from_table` (``G``, ``Z``, ``W0``…), checked."""
    unknown = set(base) - set(BASE_FIELDS)
    if unknown:
        raise RobotError(f"unknown base field(s): {', '.join(sorted(unknown))}")
    return {key: _vector(value, 16 if key == "Z" else 3, key) for key, value in base.items()}


def default_link(j: int, *, wide: bool = False,
                 overrides: Mapping[str, Sequence[object]] | None = None,
                 index: int | None = None) -> Link:
    """Link j with every dynamic parameter its default symbol (``XX1``…), or ``overrides``."""
    values: dict[str, Expr] = {}
    for key in DYNAMIC_FIELDS:
        if overrides is not None and key in overrides:
            column = overrides[key]
            values[key] = _as_expr(column[index if index is not None else j - 1],
                                   f"{key} of link {j}", key, j)
        else:
            values[key] = _sym(indexed_name(key, j, wide=wide))
    return Link(j=j, **values)


def default_joint(j: int, *, wide: bool = False,
                  overrides: Mapping[str, Sequence[object]] | None = None) -> Joint:
    """Joint j with default symbols ``QPj``, ``QDPj``, ``GAMj``, rigid (η = 0, k = 0)."""
    defaults: dict[str, Any] = {  # Any: eta is an int, the others expressions
        "eta": 0, "k": sympy.Integer(0),
        "QP": _sym(indexed_name("QP", j, wide=wide)),
        "QDP": _sym(indexed_name("QDP", j, wide=wide)),
        "GAM": _sym(indexed_name("GAM", j, wide=wide)),
    }
    for key in JOINT_FIELDS:
        if overrides is not None and key in overrides:
            value = overrides[key][j - 1]
            defaults[key] = (_as_int(value, key, j, "joint") if key == "eta"
                             else _as_expr(value, f"{key} of joint {j}", key, j))
    return Joint(j=j, **defaults)
