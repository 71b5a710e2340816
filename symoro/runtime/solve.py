"""The one generic numeric solve of the runtime: Levenberg–Marquardt on a residual function.

The loop equations of closed chains are solved with it (:func:`symoro.geometry.loops.
solve_loops`, :class:`symoro.numeric.loops.LoopSolver`); it knows nothing of robots.
"""

from __future__ import annotations

from typing import Callable, Sequence

import numpy as np

__all__ = ["levenberg_marquardt"]


def levenberg_marquardt(residual: Callable[[np.ndarray], np.ndarray], x0: Sequence[float], *,
                        tol: float = 1e-12, max_iterations: int = 100,
                        ) -> tuple[np.ndarray, float, str]:
    """Minimise ``|residual(x)|`` by damped Gauss–Newton steps (Levenberg–Marquardt).

    The Jacobian is a central difference (step 1e-7); the damping λ of ``(JᵀJ + λI) δ = -Jᵀr``
    falls tenfold after a step that lowers the residual and rises tenfold until one does.

    Returns
    -------
    x, norm, outcome
        The last point, ``|residual(x)|`` and why it stopped: ``"closed"`` (the norm is below
        ``max(tol, 1e-10)``), ``"stuck"`` (no step lowers a residual that is not small: a
        least-squares minimum, e.g. loops that cannot close) or ``"iterations"``.

    >>> x, norm, outcome = levenberg_marquardt(lambda x: np.array([x[0] ** 2 - 2.0]), [1.0])
    >>> round(float(x[0]), 12), outcome
    (1.414213562373, 'closed')
    >>> levenberg_marquardt(lambda x: np.array([x[0] ** 2 + 1.0]), [1.0])[2]
    'stuck'
    """
    x = np.array(x0, dtype=float)
    r = residual(x)
    damping, stalled, h = 1e-3, False, 1e-7
    identity = np.eye(len(x))
    for _ in range(max_iterations):
        norm = float(np.linalg.norm(r))
        if norm < tol or stalled:
            break
        J = np.column_stack([(residual(x + h * e) - residual(x - h * e)) / (2 * h)
                             for e in identity])
        while True:
            step = -np.linalg.solve(J.T @ J + damping * identity, J.T @ r)
            r_new = residual(x + step)
            if np.linalg.norm(r_new) < norm:
                x, r = x + step, r_new
                damping = max(damping / 10, 1e-15)
                break
            damping *= 10
            if damping > 1e12 and norm < 1e-10:  # rounding: no step can do better
                stalled = True
                break
            if damping > 1e12:
                return x, norm, "stuck"
    norm = float(np.linalg.norm(r))
    return x, norm, "closed" if norm < max(tol, 1e-10) else "iterations"
