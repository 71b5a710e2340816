r"""HTML and LaTeX display of robots and models: parameter tables and equations.

A :class:`~symoro.robot.Robot` shows the parameter tables of SYMORO+'s main window (guide
§5.4.1): the general parameters, the geometric table (guide §1.3–1.5: j, a(j), σ, μ, γ, b, α,
d, θ, r), the dynamic parameters of each link (guide §5.4.1.2), the joint quantities and the
base (Z, gravity, base velocity and acceleration, guide §5.4.1.3).

A :class:`~symoro.core.model.Model` shows its equations as a LaTeX ``aligned`` block inside
``$$ … $$`` (typeset by MathJax in JupyterLab).  Long models show their first equations, the
operation count (docs, Theory: counting operations), and the whole listing inside an HTML
``<details>`` element.

These are printers like the others of :mod:`symoro.codegen`: ``Robot._repr_html_`` and
``Model._repr_html_`` / ``Model._repr_latex_`` call them, and the notebook layer
(:mod:`symoro.notebook.menu`, :mod:`symoro.notebook.editor`) uses them too; nothing here
needs a notebook.

Examples
--------
>>> from symoro.robot import Robot
>>> html = robot_html(Robot.serial(2, name="RR"))
>>> "<table" in html and "th2" in html
True
>>> from symoro.geometry.transforms import transform
>>> print(model_latex(transform(Robot.serial(1), 0, 1), max_equations=2))
$$\begin{aligned}
C_{1} &= \cos{\left(\theta_{1} \right)} \\
S_{1} &= \sin{\left(\theta_{1} \right)} \\
&\vdots \quad \text{(4 more equations)}
\end{aligned}$$
"""

from __future__ import annotations

import html
from typing import TYPE_CHECKING, Iterable, Sequence

import sympy

from symoro.io.expr import ExpressionError, format_expression
from symoro.robot import (
    BASE_MOTION_FIELDS,
    DRIVE_FIELDS,
    INERTIAL_FIELDS,
    JOINT_FIELDS,
    JOINT_STATE_FIELDS,
    WRENCH_FIELDS,
    Robot,
)

if TYPE_CHECKING:
    from symoro.core.model import Model

__all__ = ["format_value", "robot_html", "model_latex", "model_html", "ops_text",
           "DEFAULT_HEAD"]

#: How many equations a model shows before the rest is folded away.
DEFAULT_HEAD = 30

_STRUCTURE = {0: "simple (serial)", 1: "tree", 2: "closed loop"}

# Table headers with the guide's symbols (HTML entities keep the source ASCII).
_GEOMETRIC_HEADERS = ("j", "a(j)", "&sigma;<sub>j</sub>", "&mu;<sub>j</sub>",
                      "&gamma;<sub>j</sub>", "b<sub>j</sub>", "&alpha;<sub>j</sub>",
                      "d<sub>j</sub>", "&theta;<sub>j</sub>", "r<sub>j</sub>")
_INERTIAL = (*INERTIAL_FIELDS, *DRIVE_FIELDS)
_WRENCH = WRENCH_FIELDS
_JOINT = JOINT_FIELDS
_JOINT_HEADERS = ("j", "&eta;<sub>j</sub>", "k<sub>j</sub>", *JOINT_STATE_FIELDS)

_STYLE = ("<style>"
          ".symoro-robot table, .symoro-model table {border-collapse: collapse; margin: 2px 0;}"
          ".symoro-robot th, .symoro-robot td {padding: 1px 8px; text-align: right;"
          " font-family: monospace;}"
          ".symoro-robot caption {text-align: left; font-weight: bold; padding-top: 6px;"
          " white-space: nowrap;}"
          ".symoro-robot .symoro-scroll {overflow-x: auto;}"
          ".symoro-model pre {font-size: 85%; max-height: 32em; overflow: auto;}"
          "</style>")


def format_value(value: object) -> str:
    """A parameter as text the editor and ``.par`` files read back (``pi/2``, ``D3``, ``0``).

    >>> format_value(sympy.pi / 2), format_value(3), format_value(sympy.Symbol("RL4"))
    ('pi/2', '3', 'RL4')
    """
    if isinstance(value, bool):
        return str(int(value))
    if isinstance(value, int):
        return str(value)
    try:
        return format_expression(value)
    except (ExpressionError, TypeError):
        return str(value)


def _cell(value: object, tag: str = "td") -> str:
    return f"<{tag}>{html.escape(format_value(value))}</{tag}>"


def _table(caption: str, headers: Sequence[str], rows: Iterable[Sequence[object]],
           scroll: bool = False) -> str:
    head = "".join(f"<th>{h}</th>" for h in headers)  # headers are trusted markup
    body = "".join("<tr>" + "".join(_cell(v) for v in row) + "</tr>" for row in rows)
    table = (f"<table><caption>{caption}</caption><thead><tr>{head}</tr></thead>"
             f"<tbody>{body}</tbody></table>")
    return f'<div class="symoro-scroll">{table}</div>' if scroll else table


def robot_html(robot: "Robot") -> str:
    """The robot's parameter tables as one HTML fragment (guide §5.4.1).

    Parameters
    ----------
    robot : Robot

    Returns
    -------
    str
        General parameters, then the geometric, dynamic, joint and base tables.  Every value
        is written as :func:`format_value` writes it, HTML-escaped.
    """
    kind = _STRUCTURE.get(int(robot.structure), str(robot.structure))
    extras = [name for name, flag in (("floating base", robot.is_floating),
                                      ("mobile base", robot.is_mobile)) if flag]
    summary = (f"<b>{html.escape(robot.name)}</b>: {kind}"
               f"{''.join(', ' + e for e in extras)}; NL = {robot.nl} links, "
               f"NJ = {robot.nj} joints, NF = {robot.nf} frames")
    if robot.n_loops:
        summary += f", B = {robot.n_loops} loop{'s' if robot.n_loops > 1 else ''}"
    geometric = _table(
        "Geometric parameters", _GEOMETRIC_HEADERS,
        ([f.j, f.ant, f.sigma, f.mu, f.gamma, f.b, f.alpha, f.d, f.theta, f.r]
         for f in robot.frames))
    inertial = _table(
        "Dynamic parameters (in frame j, inertia about O<sub>j</sub>)", ("j",) + _INERTIAL,
        ([link.j] + [getattr(link, key) for key in _INERTIAL] for link in robot.links),
        scroll=True)
    wrench = _table(
        "Wrench of link j on the environment", ("j",) + _WRENCH,
        ([link.j] + [getattr(link, key) for key in _WRENCH] for link in robot.links))
    joints = _table("Joints", _JOINT_HEADERS,
                    ([jt.j] + [getattr(jt, key) for key in _JOINT] for jt in robot.joints))
    Z = [robot.Z[4 * r: 4 * r + 4] for r in range(4)]
    base_z = _table("Base Z = <sup>-1</sup>T<sub>0</sub>", ("", "", "", ""), Z)
    vectors = _table(
        "Gravity and base motion", ("", "x", "y", "z"),
        ([name] + list(getattr(robot, name)) for name in ("G", *BASE_MOTION_FIELDS)))
    side_by_side = ('<div style="display: flex; flex-wrap: wrap; gap: 2em;">'
                    f"<div>{joints}</div><div>{base_z}</div><div>{vectors}</div></div>")
    return (f'{_STYLE}<div class="symoro-robot"><p>{summary}</p>{geometric}{inertial}'
            f"{wrench}{side_by_side}</div>")


def ops_text(model: "Model") -> str:
    """``"24 multiplications, 12 additions, 4 functions"`` (docs, Theory: counting operations).

    >>> from symoro.robot import Robot
    >>> from symoro.geometry.transforms import fast_dgm
    >>> ops_text(fast_dgm(Robot.serial(2)))
    '0 multiplications, 2 additions, 2 functions'
    """
    ops = model.ops()
    return f"{ops.mul} multiplications, {ops.add} additions, {ops.func} functions"


def _latex_block(model: "Model", max_equations: int | None) -> str:
    """``aligned`` environment through the LaTeX printer (symoro.codegen.latex)."""
    try:
        body = model.to_latex(environment="aligned", max_equations=max_equations)
    except (ImportError, TypeError):  # printer not available: SymPy's LaTeX, verbatim names
        shown = model.equations if max_equations is None else model.equations[:max_equations]
        lines = [f"{sympy.latex(s)} &= {sympy.latex(rhs)}" for s, rhs in shown]
        left = len(model.equations) - len(shown)
        if left:
            lines.append(rf"&\vdots \quad \text{{({left} more equations)}}")
        body = "\\begin{aligned}\n" + " \\\\\n".join(lines or [r"&\text{(no equations)}"]) \
            + "\n\\end{aligned}"
    return f"$${body}$$"


def model_latex(model: "Model", max_equations: int | None = DEFAULT_HEAD) -> str:
    """The equations as ``$$\\begin{aligned} … \\end{aligned}$$`` (head only if long).

    Parameters
    ----------
    model : Model
    max_equations : int or None
        Show at most this many equations, then a line saying how many are left out; None
        shows them all.
    """
    return _latex_block(model, max_equations)


def model_html(model: "Model", max_equations: int | None = DEFAULT_HEAD, *,
               header: bool = True) -> str:
    """Title, operation count, the LaTeX head, and the full listing in ``<details>``.

    The equations are typeset by the notebook's MathJax from the ``$$ … $$`` block; the
    complete model is also given as a plain-text listing (always readable, cheap to render
    for models of hundreds of equations).  ``header=False`` leaves out the title line (the
    model menu writes its own).
    """
    n = len(model.equations)
    outputs = ", ".join(s.name for s in model.outputs)
    if len(model.outputs) > 12:
        outputs = ", ".join(s.name for s in model.outputs[:12]) + ", …"
    title = (f"<p><b>{html.escape(model.title)}</b> &mdash; {n} equation"
              f"{'' if n == 1 else 's'}; {html.escape(ops_text(model))}"
              f"<br><small>outputs: {html.escape(outputs) or 'none'}</small></p>")
    latex = html.escape(model_latex(model, max_equations), quote=False)
    parts = [f'{_STYLE}<div class="symoro-model">', title if header else "",
             f"<div>{latex}</div>"]
    if max_equations is not None and n > max_equations:
        try:
            listing = model.to_text(tables=False)
        except (ImportError, TypeError):
            listing = "\n".join(f"{s} = {rhs}" for s, rhs in model.equations)
        parts.append(f"<details><summary>All {n} equations (text listing)</summary>"
                     f"<pre>{html.escape(listing)}</pre></details>")
    parts.append("</div>")
    return "".join(parts)
