"""The numeric transfer of an inertia tensor between a centre of mass and a frame origin.

The parallel-axis (Huygens–Steiner) theorem, written once for the numeric readers and
writers of inertial parameters: the URDF mapping (:mod:`symoro.io.urdf_mdh`, a URDF
``<inertial>`` is about the centre of mass, a link's ``XX`` … ``ZZ`` about the frame origin)
and the Pinocchio twin (:mod:`symoro.interop.pinocchio`, which wants it back about the centre
of mass).  The SYMORO+ User's Guide, §3.3 "Lagrange formulation", eq. (3.12), writes it

.. math:: {}^jJ_j = {}^jI_{G_j} - M_j \\hat S_j \\hat S_j
          = {}^jI_{G_j} + M_j (S_j^T S_j I_3 - S_j S_j^T)

with :math:`S_j = O_jG_j` the centre of mass in frame j and :math:`\\hat S_j` its cross-product
matrix.

It lives in :mod:`symoro.core` beside :func:`symoro.core.frames.mdh_matrix`, the other
floating-point frame algebra both callers use: it is the lowest layer both of them may import
(``symoro.io`` and ``symoro.interop`` are above it), and the transfer is a fact about a rigid
body, not about a file format.  The symbolic composite-link transfers of the dynamic models
(:mod:`symoro.dynamics.inertia`, :mod:`symoro.identification.grouping`) are written for their
operation counts and stay where they are.
"""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["parallel_axis_term", "inertia_about_origin", "inertia_about_com"]


def parallel_axis_term(mass: float, com: Any) -> np.ndarray:
    """The parallel-axis term :math:`M (S^T S I_3 - S S^T)` (guide eq. 3.12).

    Parameters
    ----------
    mass : float
        The mass M.
    com : array_like, shape (3,)
        The centre of mass S, from the frame origin, in the frame's axes.

    Returns
    -------
    numpy.ndarray, shape (3, 3)
        The symmetric matrix to add to the inertia about the centre of mass to get the
        inertia about the origin.

    Examples
    --------
    >>> parallel_axis_term(2.0, [0.0, 0.0, 0.5])
    array([[0.5, 0. , 0. ],
           [0. , 0.5, 0. ],
           [0. , 0. , 0. ]])
    """
    c = np.asarray(com, dtype=float)
    term: np.ndarray = mass * ((c @ c) * np.eye(3) - np.outer(c, c))
    return term


def inertia_about_origin(mass: float, com: Any, inertia_com: Any,
                         rotation: Any | None = None) -> np.ndarray:
    """The inertia tensor about a frame origin, from the one about the centre of mass.

    :math:`J = R\\,I_G\\,R^T + M (S^T S I_3 - S S^T)` (the parallel-axis theorem, SYMORO+
    User's Guide eq. 3.12), where ``rotation`` R turns the axes of ``inertia_com`` into the
    frame's axes.

    Parameters
    ----------
    mass : float
        The mass M.
    com : array_like, shape (3,)
        The centre of mass S in the frame (from its origin, in its axes).
    inertia_com : array_like, shape (3, 3)
        The inertia tensor about the centre of mass, in axes R from the frame's.
    rotation : array_like, shape (3, 3), optional
        R; the identity (the tensor is already in the frame's axes) when omitted.

    Returns
    -------
    numpy.ndarray, shape (3, 3)
        The inertia tensor about the frame origin, in the frame's axes (a link's ``XX`` …
        ``ZZ``).

    Examples
    --------
    A 2 kg point mass 0.5 m up z: 0.5 kg m² about the origin's x and y axes.

    >>> inertia_about_origin(2.0, [0.0, 0.0, 0.5], np.zeros((3, 3)))
    array([[0.5, 0. , 0. ],
           [0. , 0.5, 0. ],
           [0. , 0. , 0. ]])

    A rod along its own x axis, turned a quarter turn about z: its inertia moves to y.

    >>> rod = np.diag([0.0, 1.0, 1.0])
    >>> Rz = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    >>> inertia_about_origin(1.0, [0.0, 0.0, 0.0], rod, Rz).diagonal()
    array([1., 0., 1.])
    """
    inertia: np.ndarray = np.asarray(inertia_com, dtype=float)
    if rotation is not None:
        R = np.asarray(rotation, dtype=float)
        inertia = R @ inertia @ R.T
    about_origin: np.ndarray = inertia + parallel_axis_term(mass, com)
    return about_origin


def inertia_about_com(mass: float, com: Any, inertia_origin: Any) -> np.ndarray:
    """The inertia tensor about the centre of mass, from the one about the frame origin.

    :math:`I_G = J - M (S^T S I_3 - S S^T)`, the inverse of :func:`inertia_about_origin`
    (SYMORO+ User's Guide eq. 3.12), in the same axes.

    Parameters
    ----------
    mass : float
        The mass M.
    com : array_like, shape (3,)
        The centre of mass S in the frame (from its origin, in its axes).
    inertia_origin : array_like, shape (3, 3)
        The inertia tensor about the frame origin (a link's ``XX`` … ``ZZ``).

    Returns
    -------
    numpy.ndarray, shape (3, 3)

    Examples
    --------
    >>> J = np.diag([0.5, 0.5, 0.0])
    >>> inertia_about_com(2.0, [0.0, 0.0, 0.5], J)
    array([[0., 0., 0.],
           [0., 0., 0.],
           [0., 0., 0.]])
    """
    inertia: np.ndarray = np.asarray(inertia_origin, dtype=float) - parallel_axis_term(mass, com)
    return inertia
