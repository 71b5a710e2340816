"""Dynamic parameters (guide §3.5.2, §4.2.3, §4.5): the standard parameters of the table, the
rules that group them, and the base inertial parameters.

Below the dynamic models, which take ``base=True`` through :func:`base_robot`, and the
identification models, whose columns they are:

- :class:`Parameter`, :func:`standard_parameters` — the non-zero entries of the dynamic table
  (:mod:`.standard`);
- :mod:`.grouping` — moving a link's parameters to its antecedent (guide eqs. 3.83–3.84);
- :mod:`.energy` — the energy functions of the links (guide eqs. 3.72–3.74);
- :mod:`.dependencies` — relations between energy functions in exact canonical form;
- :func:`base_parameters`, :func:`base_robot` (:mod:`.base`) and their result
  :class:`BaseParameters` (:mod:`.report`).

>>> import symoro as sm
>>> from symoro.parameters import base_parameters
>>> len(base_parameters(sm.robots.load("rx90"), friction=False))
40
"""

from symoro.parameters.base import base_parameters, base_robot
from symoro.parameters.report import BaseParameters, Step
from symoro.parameters.standard import Parameter, standard_parameters

__all__ = ["base_parameters", "base_robot", "BaseParameters", "Step", "Parameter",
           "standard_parameters"]
