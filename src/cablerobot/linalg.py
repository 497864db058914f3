"""Small dense linear algebra used in the per-pose hot paths."""

from __future__ import annotations

import numpy as np
from scipy.linalg.lapack import dposv

from cablerobot.spatial import FloatArray


def solve_spd(matrix: FloatArray, rhs: FloatArray) -> FloatArray | None:
    """Solve ``matrix @ x = rhs`` for a small symmetric positive definite ``matrix``.

    Calls LAPACK's Cholesky solver ``dposv`` directly (no argument checks: several times faster
    than ``numpy.linalg.solve`` for 6 × 6 systems). Returns None if the matrix is not positive
    definite (numerically singular).

    Parameters
    ----------
    matrix : ndarray, shape (n, n)
    rhs : ndarray, shape (n,) or (n, k)
    """
    _, solution, info = dposv(matrix, rhs)
    if info != 0:
        return None
    out: FloatArray = np.asarray(solution)
    return out
