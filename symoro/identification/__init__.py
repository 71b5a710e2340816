"""Identification of the dynamic parameters (guide §3.5.2, §3.6.3, §4.5, Appendices 4.3, 4.5).

- :func:`base_parameters` — the base inertial parameters by the symbolic method (it lives
  in :mod:`symoro.parameters`, below the models that use it; here for the readers of the
  guide's chapter);
- :func:`numeric_base_parameters` — the base parameters by QR of the regressor;
- :func:`dim` — the dynamic identification model Γ = W(q, q̇, q̈) χ;
- :func:`energy_model` — the energy identification model H = h(q, q̇) χ;
- :func:`filtered_model` — the filtered model Γ = (d/dt D1 + D2) χ;
- :func:`identify` — weighted least squares from data; :mod:`.excitation` — Fourier
  trajectories; :mod:`.signals` — filtering and decimation of measurements.
"""

from symoro.identification import excitation, signals
from symoro.identification.energy import energy_model
from symoro.identification.filtered import filtered_model
from symoro.identification.identify import (
                                              Identification,
                                              IdentificationWarning,
                                              identification_torques,
                                              identify,
)
from symoro.identification.numeric_base import (
                                              NumericBaseParameters,
                                              numeric_base_parameters,
)
from symoro.identification.regressor import RegressorModel, dim
from symoro.parameters import BaseParameters, Step, base_parameters, base_robot

__all__ = ["base_parameters", "base_robot", "BaseParameters", "Step", "numeric_base_parameters",
           "NumericBaseParameters", "dim", "RegressorModel", "energy_model",
           "filtered_model", "identify", "Identification", "IdentificationWarning",
           "identification_torques", "excitation", "signals"]
