"""Printers of models: text listing, LaTeX, Python/NumPy, C and Matlab/Octave.

Each printer module has ``print_model(model, **options) -> str`` and is reached through the
model's methods: :meth:`~symoro.core.model.Model.to_text` (:mod:`.text`),
``to_latex`` (:mod:`.latex`), ``to_python`` (:mod:`.python`), ``to_c`` (:mod:`.c`) and
``to_matlab`` (:mod:`.matlab`).  All are built on SymPy's printers and
:mod:`sympy.codegen.ast`; :mod:`.names` keeps every identifier legal in every target;
:mod:`.html` writes the HTML tables and LaTeX blocks that robots and models display in
notebooks.  :mod:`symoro.runtime` loads the Python module as a callable (``Model.compile()``).

The printers sit above the core: importing this package provides them to
:class:`~symoro.core.model.Model` and :class:`~symoro.robot.Robot` through
:mod:`symoro.services` (``print.<language>``, ``display.*``).
"""

from symoro import services
from symoro.codegen import c, html, latex, matlab, names, python, text

__all__ = ["text", "latex", "python", "c", "matlab", "names", "html"]

for _language, _module in (("text", text), ("latex", latex), ("python", python), ("c", c),
                           ("matlab", matlab)):
    services.provide(f"print.{_language}")(_module.print_model)
services.provide("display.model_latex")(html.model_latex)
services.provide("display.model_html")(html.model_html)
services.provide("display.robot_html")(html.robot_html)
