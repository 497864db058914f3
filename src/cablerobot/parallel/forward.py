"""Forward geometric model (eq. 13): the platform pose from measured cable lengths.

The pose minimises ``Σ (l̂_i(X) − l_i)²`` (REFERENCE §2). It is found by Levenberg–Marquardt with
the analytic Jacobian ``∂l̂/∂X = J T(X)`` (``J = −Wᵀ``, ``T = diag(I₃, E(rpy))`` with ``E`` the
Euler-rate matrix of :func:`cablerobot.spatial.euler_rate_matrix`), warm-started from the previous
solution. The solver never returns a wrong pose silently: when the iteration stalls it raises
:class:`~cablerobot.errors.ConvergenceError`, and when it converges to a residual larger than the
stated tolerance (lengths that no pose produces) :class:`~cablerobot.errors.InconsistentLengthsError`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from cablerobot.errors import ConvergenceError, InconsistentLengthsError, ShapeError
from cablerobot.parallel.geometry import _check_points
from cablerobot.spatial import FloatArray, as_float_array


@dataclass(frozen=True)
class ForwardGeometryResult:
    """Outcome of one forward-geometry solve.

    Attributes
    ----------
    pose : ndarray, shape (6,)
        ``[x, y, z, roll, pitch, yaw]`` (m, rad).
    residual : float
        ``‖l̂(pose) − l‖₂`` (m), the Euclidean norm of the length residuals.
    iterations : int
        Levenberg–Marquardt iterations (Jacobian evaluations) used.
    converged : bool
        True when the step and the residual met their tolerances.
    """

    pose: FloatArray
    residual: float
    iterations: int
    converged: bool


def _residual_jacobian(
    a: FloatArray, b: FloatArray, x: FloatArray, lengths: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """Residual ``l̂(x) − l`` (m,) and its Jacobian with respect to the pose ``x`` (m, 6)."""
    cr, sr = math.cos(x[3]), math.sin(x[3])
    cp, sp = math.cos(x[4]), math.sin(x[4])
    cy, sy = math.cos(x[5]), math.sin(x[5])
    rot = np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )
    # Euler-rate matrix E (columns Rz Ry e_x, Rz e_y, e_z): ω = E d(rpy)/dt.
    rate = np.array([[cy * cp, -sy, 0.0], [sy * cp, cy, 0.0], [-sp, 0.0, 1.0]])
    q = b @ rot.T
    vec = a - x[:3] - q
    length = np.sqrt(np.einsum("ij,ij->i", vec, vec))
    u = vec / length[:, None]
    jac = np.empty((a.shape[0], 6))
    jac[:, :3] = -u
    jac[:, 3:] = -np.cross(q, u) @ rate
    return length - lengths, jac


class ForwardGeometrySolver:
    """Levenberg–Marquardt solver of the forward geometric model, warm-started between calls.

    Parameters
    ----------
    exit_points : array_like, shape (m, 3)
        ``A_i`` in Fb (m).
    anchor_points : array_like, shape (m, 3)
        ``B_i`` in Fp (m).
    initial_guess : array_like, shape (6,)
        Pose used for the first solve when no guess is given (m, rad).
    step_tolerance : float
        Convergence when the LM step is below this (m and rad).
    residual_tolerance : float
        Largest acceptable ``‖l̂ − l‖₂`` (m) at convergence; above it the lengths are reported as
        inconsistent. Raise it for lengths measured on a robot that the model describes only
        approximately (e.g. swivel pulleys not modelled).
    max_iterations : int
        Iteration limit before :class:`ConvergenceError`.

    Notes
    -----
    Every successful solve becomes the warm start of the next one; pass ``guess`` to override.
    """

    def __init__(
        self,
        exit_points: ArrayLike,
        anchor_points: ArrayLike,
        *,
        initial_guess: ArrayLike,
        step_tolerance: float = 1e-10,
        residual_tolerance: float = 1e-6,
        max_iterations: int = 100,
    ) -> None:
        self.exit_points, self.anchor_points = _check_points(exit_points, anchor_points)
        if self.exit_points.shape[0] < 6:
            raise ShapeError(
                f"the forward geometric model needs at least 6 cables, got {self.exit_points.shape[0]}"
            )
        self.warm_start = as_float_array(initial_guess, "initial_guess", (6,)).reshape(6).copy()
        self.step_tolerance = step_tolerance
        self.residual_tolerance = residual_tolerance
        self.max_iterations = max_iterations

    def solve(
        self, lengths: ArrayLike, guess: ArrayLike | None = None, *, strict: bool = True
    ) -> ForwardGeometryResult:
        """Pose of the platform whose cable lengths best match ``lengths``.

        Parameters
        ----------
        lengths : array_like, shape (m,)
            Measured cable lengths (m).
        guess : array_like, shape (6,), optional
            Starting pose; default the previous solution (or ``initial_guess``).
        strict : bool
            If True (default) raise on failure; if False return the result with
            ``converged=False`` instead.

        Returns
        -------
        ForwardGeometryResult

        Raises
        ------
        InconsistentLengthsError
            Converged, but the residual exceeds ``residual_tolerance``.
        ConvergenceError
            No convergence within ``max_iterations``.
        """
        m = self.exit_points.shape[0]
        target = as_float_array(lengths, "lengths", (m,))
        if target.ndim != 1:
            raise ShapeError(f"Expected `lengths` to have shape ({m},), got {target.shape}")
        if not np.all(np.isfinite(target)) or np.any(target <= 0.0):
            raise InconsistentLengthsError(
                f"cable lengths must be finite and positive, got {target.tolist()}",
                residual=math.inf,
                iterations=0,
            )
        x = self.warm_start.copy() if guess is None else as_float_array(guess, "guess", (6,)).copy()
        a, b = self.exit_points, self.anchor_points
        r, jac = _residual_jacobian(a, b, x, target)
        cost = float(r @ r)
        damping = 1e-6
        iterations = 0
        converged = False
        while iterations < self.max_iterations:
            iterations += 1
            hess = jac.T @ jac
            grad = jac.T @ r
            diag = np.diag(hess).copy()
            step = np.linalg.solve(hess + damping * np.diag(np.maximum(diag, 1e-12)), -grad)
            x_new = x + step
            r_new, jac_new = _residual_jacobian(a, b, x_new, target)
            cost_new = float(r_new @ r_new)
            small = float(np.max(np.abs(step))) < self.step_tolerance
            if cost_new <= cost:
                # A relative decrease this small means a stationary point of a large residual
                # (inconsistent lengths), where Gauss-Newton converges only linearly.
                stationary = cost - cost_new <= 1e-9 * cost and cost > 1e-18
                x, r, jac, cost = x_new, r_new, jac_new, cost_new
                damping = max(damping / 10.0, 1e-12)
                if small or stationary or cost < 1e-24:
                    converged = True
                    break
            else:
                damping *= 10.0
                if small or damping > 1e12:
                    converged = True  # a stationary point: no step lowers the cost
                    break
        residual = math.sqrt(cost)
        x[3:] = np.remainder(x[3:] + math.pi, 2.0 * math.pi) - math.pi
        result = ForwardGeometryResult(x, residual, iterations, converged)
        if converged and residual > self.residual_tolerance:
            result = ForwardGeometryResult(x, residual, iterations, False)
            if strict:
                raise InconsistentLengthsError(
                    f"no pose produces these cable lengths: the best fit leaves a residual of "
                    f"{residual:.3g} m (tolerance {self.residual_tolerance:.3g} m)",
                    residual=residual,
                    iterations=iterations,
                )
            return result
        if not converged:
            if strict:
                raise ConvergenceError(
                    f"forward geometric model did not converge in {iterations} iterations "
                    f"(residual {residual:.3g} m): the lengths may be inconsistent, or the "
                    "starting pose too far from the solution",
                    residual=residual,
                    iterations=iterations,
                )
            return result
        self.warm_start = x.copy()
        return result


def forward_geometry(
    exit_points: ArrayLike,
    anchor_points: ArrayLike,
    lengths: ArrayLike,
    guess: ArrayLike,
    *,
    chain: bool = False,
    residual_tolerance: float = 1e-6,
    max_iterations: int = 100,
) -> FloatArray:
    """Forward geometric model for a batch of length vectors.

    Parameters
    ----------
    exit_points, anchor_points : array_like, shape (m, 3)
        ``A_i`` in Fb and ``B_i`` in Fp (m).
    lengths : array_like, shape (..., m)
        Cable lengths (m).
    guess : array_like, shape (..., 6) or (6,)
        Starting poses, one per length vector or one for all (m, rad).
    chain : bool
        If True, each solve after the first starts from the previous solution (for samples along a
        trajectory, in the order of the flattened batch); ``guess`` then only seeds the first.
    residual_tolerance, max_iterations
        As in :class:`ForwardGeometrySolver`.

    Returns
    -------
    ndarray, shape (..., 6)
        Poses (m, rad).

    Raises
    ------
    ConvergenceError, InconsistentLengthsError
        For the first length vector that fails, naming its index.
    """
    a, b = _check_points(exit_points, anchor_points)
    m = a.shape[0]
    target = as_float_array(lengths, "lengths", (m,))
    start = as_float_array(guess, "guess", (6,))
    flat = target.reshape(-1, m)
    starts = np.broadcast_to(start, (*target.shape[:-1], 6)).reshape(-1, 6)
    solver = ForwardGeometrySolver(
        a,
        b,
        initial_guess=starts[0] if len(starts) else np.zeros(6),
        residual_tolerance=residual_tolerance,
        max_iterations=max_iterations,
    )
    out = np.empty((flat.shape[0], 6))
    for k in range(flat.shape[0]):
        try:
            res = solver.solve(flat[k], None if (chain and k > 0) else starts[k])
        except ConvergenceError as exc:
            raise type(exc)(
                f"sample {k}: {exc}", residual=exc.residual, iterations=exc.iterations
            ) from exc
        out[k] = res.pose
    return out.reshape(*target.shape[:-1], 6)
