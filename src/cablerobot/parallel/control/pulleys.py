"""Pulley-aware geometry: the cable leaves a swivel pulley tangentially, so its exit point moves.

Model (one pulley per cable, all vectors in Fb). The pulley swivels about an axis through the
*swivel point* ``S_i`` with unit direction ``e_i``, pointing from ``S_i`` towards the winch: the cable
arrives at ``S_i`` travelling along ``−e_i``, is tangent to the pulley there, wraps around the pulley
(radius ``ρ_i``) and leaves it tangentially at the exit point ``C_i`` towards the platform anchor
``B_i``. The pulley plane contains the axis and ``B_i`` (the swivel angle follows the cable).

The geometry itself (wrap angle β, free span L, tangent point C_i, unwound length ``ρ β + L``) is
the plant's model, :func:`cablerobot.parallel.simulation.cables.pulley_geometry`, whose swivel
axis ``k_i = −e_i`` points away from the winch; this module adds the platform pose, the true
wrench matrix and the forward geometric model.

The gradient of that length with respect to ``B_i`` is ``−u_i`` (the unit vector from ``B_i`` to
``C_i``): the wrap and the swivel adjust without changing the length to first order. Hence the
pulley-aware wrench matrix is eq. 4 with the true cable directions, ``W' = [u_i ; (bRp b_i) × u_i]``,
and the length Jacobian ``J' = −W'ᵀ`` — checked by finite differences in the tests.

Every function takes poses ``(..., 6)`` and returns arrays with the same leading shape.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from cablerobot.errors import ConvergenceError, ShapeError
from cablerobot.parallel.simulation import cables
from cablerobot.spatial import FloatArray, as_float_array, euler_rate_matrix, rpy_to_matrix


@dataclass(frozen=True)
class PulleyCableGeometry:
    """Inverse geometry of a robot whose cables run over swivel pulleys.

    Attributes
    ----------
    lengths : ndarray, shape (..., m)
        Unwound length from the swivel point ``S_i`` to the anchor ``B_i``: wrapped arc plus free
        span (m).
    free_lengths : ndarray, shape (..., m)
        Straight span ``‖C_i B_i‖`` (m).
    wrap_angles : ndarray, shape (..., m)
        Angle the cable wraps on its pulley (rad).
    exit_points : ndarray, shape (..., m, 3)
        Tangent (exit) points ``C_i`` in Fb (m).
    unit_vectors : ndarray, shape (..., m, 3)
        True cable directions, from ``B_i`` towards ``C_i``, in Fb.
    anchors : ndarray, shape (..., m, 3)
        ``bRp b_i`` in Fb (m).
    wrench_matrix : ndarray, shape (..., 6, m)
        ``W'`` with the true cable directions (force, moment about P, in Fb per newton).
    """

    lengths: FloatArray
    free_lengths: FloatArray
    wrap_angles: FloatArray
    exit_points: FloatArray
    unit_vectors: FloatArray
    anchors: FloatArray
    wrench_matrix: FloatArray

    @property
    def jacobian(self) -> FloatArray:
        """``J' = −W'ᵀ``, shape ``(..., m, 6)``: ``l̇ = J' v`` for the twist ``v = [ṗ ; ω]`` in Fb."""
        return -np.swapaxes(self.wrench_matrix, -1, -2)


@dataclass(frozen=True)
class Pulleys:
    """Swivel pulleys of a robot, one per cable (the parameters of :func:`pulley_geometry`).

    Attributes
    ----------
    swivel_points : ndarray, shape (m, 3)
        ``S_i``: where the cable, coming from the winch, meets the pulley; on the swivel axis (Fb, m).
    swivel_axes : ndarray, shape (m, 3)
        ``e_i``: unit swivel-axis directions, from ``S_i`` towards the winch (Fb).
    radii : ndarray, shape (m,)
        Pulley radii ``ρ_i`` (m), > 0.
    """

    swivel_points: FloatArray
    swivel_axes: FloatArray
    radii: FloatArray

    def geometry(self, anchor_points: ArrayLike, pose: ArrayLike) -> PulleyCableGeometry:
        """:func:`pulley_geometry` with these pulleys."""
        return pulley_geometry(
            self.swivel_points, self.swivel_axes, self.radii, anchor_points, pose
        )


def _check(
    swivel_points: ArrayLike, swivel_axes: ArrayLike, radii: ArrayLike, anchor_points: ArrayLike
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    s = as_float_array(swivel_points, "swivel_points", (3,))
    e = as_float_array(swivel_axes, "swivel_axes", (3,))
    b = as_float_array(anchor_points, "anchor_points", (3,))
    rho = np.asarray(radii, dtype=np.float64)
    m = s.shape[0] if s.ndim == 2 else -1
    if s.ndim != 2 or e.shape != s.shape or b.shape != s.shape or rho.shape != (m,):
        raise ShapeError(
            "Expected `swivel_points`, `swivel_axes`, `anchor_points` of shape (m, 3) and `radii` "
            f"of shape (m,), got {s.shape}, {e.shape}, {b.shape} and {rho.shape}"
        )
    norms = np.linalg.norm(e, axis=1)
    if not np.allclose(norms, 1.0, atol=1e-9):
        raise ShapeError(f"Expected unit `swivel_axes`, got norms {norms.tolist()}")
    if np.any(rho <= 0.0):
        raise ShapeError(f"Expected `radii` > 0, got {rho.tolist()}")
    return s, e, rho, b


def pulley_geometry(
    swivel_points: ArrayLike,
    swivel_axes: ArrayLike,
    radii: ArrayLike,
    anchor_points: ArrayLike,
    pose: ArrayLike,
) -> PulleyCableGeometry:
    """Pulley-aware inverse geometry for a batch of poses (see the module notes for the model).

    Parameters
    ----------
    swivel_points : array_like, shape (m, 3)
        ``S_i`` in Fb (m).
    swivel_axes : array_like, shape (m, 3)
        Unit ``e_i`` in Fb, from ``S_i`` towards the winch.
    radii : array_like, shape (m,)
        Pulley radii (m).
    anchor_points : array_like, shape (m, 3)
        ``B_i`` in Fp (m).
    pose : array_like, shape (..., 6)
        Platform poses (m, rad).

    Returns
    -------
    PulleyCableGeometry

    Raises
    ------
    ShapeError
        On wrong shapes, non-unit axes or non-positive radii.
    """
    s, e, rho, b = _check(swivel_points, swivel_axes, radii, anchor_points)
    x = as_float_array(pose, "pose", (6,))
    rot = rpy_to_matrix(x[..., 3:])
    anchors = np.einsum("...ij,mj->...mi", rot, b)
    points = x[..., None, :3] + anchors
    # The plant's swivel-pulley model; its axis k points up the post, away from the winch.
    plant = cables.pulley_geometry(s, -e, rho, points)
    wrap = plant.wrap_angles
    free = plant.path_lengths - rho * wrap
    exits = plant.exit_points
    units = plant.unit_vectors
    wrench = np.concatenate([units, np.cross(anchors, units)], axis=-1)
    return PulleyCableGeometry(
        lengths=rho * wrap + free,
        free_lengths=free,
        wrap_angles=wrap,
        exit_points=exits,
        unit_vectors=units,
        anchors=anchors,
        wrench_matrix=np.swapaxes(wrench, -1, -2),
    )


def pulley_forward_geometry(
    pulleys: Pulleys,
    anchor_points: ArrayLike,
    lengths: ArrayLike,
    guess: ArrayLike,
    *,
    tolerance: float = 1e-9,
    max_iterations: int = 30,
) -> FloatArray:
    """Pulley-aware forward geometric model, batched: poses whose unwound lengths match ``lengths``.

    Gauss–Newton on ``Σ (l_i(X) − l_i)²`` for every sample at once, with the analytic Jacobian
    ``∂l/∂X = J'(X) diag(I₃, E(rpy))`` (``E`` from :func:`cablerobot.spatial.euler_rate_matrix`).

    Parameters
    ----------
    pulleys : Pulleys
        The pulleys of the robot.
    anchor_points : array_like, shape (m, 3)
        ``B_i`` in Fp (m).
    lengths : array_like, shape (n, m)
        Unwound lengths from each swivel point to its anchor (m).
    guess : array_like, shape (n, 6) or (6,)
        Starting poses (m, rad), e.g. the fixed-exit-point forward model's solution.
    tolerance : float
        Convergence when every sample's largest step is below this (m and rad).
    max_iterations : int
        Iteration limit.

    Returns
    -------
    ndarray, shape (n, 6)
        Poses (m, rad).

    Raises
    ------
    ConvergenceError
        If some sample has not converged after ``max_iterations``.
    """
    target = np.asarray(lengths, dtype=np.float64)
    m = pulleys.radii.shape[0]
    if target.ndim != 2 or target.shape[1] != m:
        raise ShapeError(f"Expected `lengths` to have shape (n, {m}), got {target.shape}")
    x = np.array(np.broadcast_to(as_float_array(guess, "guess", (6,)), (target.shape[0], 6)))
    step_max = np.inf
    for _ in range(max_iterations):
        geo = pulleys.geometry(anchor_points, x)
        res = geo.lengths - target
        jac = np.einsum("nmi,nij->nmj", geo.jacobian[..., 3:], euler_rate_matrix(x[:, 3:]))
        full = np.concatenate([geo.jacobian[..., :3], jac], axis=-1)
        hess = np.einsum("nmi,nmj->nij", full, full)
        grad = np.einsum("nmi,nm->ni", full, res)
        step = -np.linalg.solve(hess, grad[..., None])[..., 0]
        x += step
        step_max = float(np.max(np.abs(step))) if step.size else 0.0
        if step_max < tolerance:
            return x
    raise ConvergenceError(
        f"pulley-aware forward geometric model: largest step {step_max:.3g} after "
        f"{max_iterations} iterations (tolerance {tolerance:.3g})",
        residual=step_max,
        iterations=max_iterations,
    )
