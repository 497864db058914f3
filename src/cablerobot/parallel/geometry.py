"""Inverse geometric and first-order kinematic models of a cable-driven parallel robot.

Frames and conventions (REFERENCE §2): exit points ``A_i`` are given in the base frame Fb, anchor
points ``B_i`` in the platform frame Fp; the pose is ``X = [x, y, z, roll, pitch, yaw]`` (m, rad)
with ``bRp = Rz(yaw) Ry(pitch) Rx(roll)``. The cable vector ``l_i = a_i − p − bRp b_i`` points from
the platform's anchor towards the exit point, ``u_i = l_i / ‖l_i‖``. The wrench matrix is
``W = [u_i ; (bRp b_i) × u_i]`` (shape ``(6, m)``, moments about P in Fb) and the kinematic
Jacobian ``J = −Wᵀ`` (eq. 7), which maps the twist ``v = [ṗ ; ω]`` (ω in Fb) to the cable length
rates: ``l̇ = J v = −Wᵀ v`` (``l̇ > 0`` unwinds).

Sign note: the study writes eq. 6 as ``J v = −l̇``. With ``u_i`` pointing from ``B_i`` to ``A_i``
(eq. 1–2) and ``W`` as in eq. 4, differentiating ``l_i = ‖a_i − p − bRp b_i‖`` gives
``l̇_i = −u_i·ṗ − ((bRp b_i) × u_i)·ω``, i.e. ``l̇ = J v``; the tests check this by finite
differences. We keep the study's ``W`` and ``J = −Wᵀ`` and use the sign the geometry gives.

Every function takes poses with any leading batch shape ``(..., 6)`` and returns arrays with the same
leading shape. Large batches are processed in cache-sized chunks.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from cablerobot.errors import ShapeError
from cablerobot.spatial import GRAVITY, FloatArray, as_float_array, rpy_to_matrix

#: Poses processed at once by the batched kernels (keeps the working set in cache).
CHUNK = 2048


@dataclass(frozen=True)
class CableGeometry:
    """Result of the inverse geometric model for a batch of poses.

    Attributes
    ----------
    lengths : ndarray, shape (..., m)
        Cable lengths ``‖A_i B_i‖`` (m).
    unit_vectors : ndarray, shape (..., m, 3)
        ``u_i`` in Fb, from ``B_i`` towards ``A_i``.
    anchors : ndarray, shape (..., m, 3)
        ``bRp b_i``: the vector from P to ``B_i`` expressed in Fb (m).
    wrench_matrix : ndarray, shape (..., 6, m)
        ``W``; column i is the unit wrench (force, moment about P, in Fb) of cable i.
    """

    lengths: FloatArray
    unit_vectors: FloatArray
    anchors: FloatArray
    wrench_matrix: FloatArray

    @property
    def jacobian(self) -> FloatArray:
        """Kinematic Jacobian ``J = −Wᵀ``, shape ``(..., m, 6)``."""
        return -np.swapaxes(self.wrench_matrix, -1, -2)


def _check_points(
    exit_points: ArrayLike, anchor_points: ArrayLike
) -> tuple[FloatArray, FloatArray]:
    a = as_float_array(exit_points, "exit_points", (3,))
    b = as_float_array(anchor_points, "anchor_points", (3,))
    if a.ndim != 2 or b.shape != a.shape:
        raise ShapeError(
            f"Expected `exit_points` and `anchor_points` to have the same shape (m, 3), "
            f"got {a.shape} and {b.shape}"
        )
    return a, b


def _kernel(
    a: FloatArray,
    b: FloatArray,
    pose: FloatArray,
    lengths: FloatArray,
    units: FloatArray,
    anchors: FloatArray,
    wrench: FloatArray,
) -> None:
    """Fill the outputs for a 2-D chunk of poses ``(n, 6)``; component-wise for speed."""
    cr, sr = np.cos(pose[:, 3:4]), np.sin(pose[:, 3:4])
    cp, sp = np.cos(pose[:, 4:5]), np.sin(pose[:, 4:5])
    cy, sy = np.cos(pose[:, 5:6]), np.sin(pose[:, 5:6])
    spcr, spsr = sp * cr, sp * sr
    r00, r01, r02 = cy * cp, cy * spsr - sy * cr, cy * spcr + sy * sr
    r10, r11, r12 = sy * cp, sy * spsr + cy * cr, sy * spcr - cy * sr
    r20, r21, r22 = -sp, cp * sr, cp * cr
    bx, by, bz = b[:, 0], b[:, 1], b[:, 2]
    qx = r00 * bx + r01 * by + r02 * bz
    qy = r10 * bx + r11 * by + r12 * bz
    qz = r20 * bx + r21 * by + r22 * bz
    lx = a[:, 0] - pose[:, 0:1] - qx
    ly = a[:, 1] - pose[:, 1:2] - qy
    lz = a[:, 2] - pose[:, 2:3] - qz
    length = np.sqrt(lx * lx + ly * ly + lz * lz)
    inv = 1.0 / length
    ux, uy, uz = lx * inv, ly * inv, lz * inv
    lengths[...] = length
    units[..., 0], units[..., 1], units[..., 2] = ux, uy, uz
    anchors[..., 0], anchors[..., 1], anchors[..., 2] = qx, qy, qz
    wrench[:, 0], wrench[:, 1], wrench[:, 2] = ux, uy, uz
    wrench[:, 3] = qy * uz - qz * uy
    wrench[:, 4] = qz * ux - qx * uz
    wrench[:, 5] = qx * uy - qy * ux


def inverse_geometry(
    exit_points: ArrayLike, anchor_points: ArrayLike, pose: ArrayLike
) -> CableGeometry:
    """Inverse geometric model (eq. 1–2) and wrench matrix (eq. 4) for a batch of poses.

    Parameters
    ----------
    exit_points : array_like, shape (m, 3)
        Cable exit points ``A_i`` in Fb (m).
    anchor_points : array_like, shape (m, 3)
        Cable anchor points ``B_i`` in Fp (m).
    pose : array_like, shape (..., 6)
        Platform poses ``[x, y, z, roll, pitch, yaw]`` (m, rad).

    Returns
    -------
    CableGeometry
        Lengths ``(..., m)``, unit vectors ``(..., m, 3)``, rotated anchors ``(..., m, 3)`` and the
        wrench matrix ``(..., 6, m)``.

    Raises
    ------
    ShapeError
        If the points are not ``(m, 3)`` each or the pose is not ``(..., 6)``.
    """
    a, b = _check_points(exit_points, anchor_points)
    x = as_float_array(pose, "pose", (6,))
    lead = x.shape[:-1]
    m = a.shape[0]
    flat = x.reshape(-1, 6)
    n = flat.shape[0]
    lengths = np.empty((n, m))
    units = np.empty((n, m, 3))
    anchors = np.empty((n, m, 3))
    wrench = np.empty((n, 6, m))
    for s in range(0, n, CHUNK):
        e = min(s + CHUNK, n)
        _kernel(a, b, flat[s:e], lengths[s:e], units[s:e], anchors[s:e], wrench[s:e])
    return CableGeometry(
        lengths=lengths.reshape(*lead, m),
        unit_vectors=units.reshape(*lead, m, 3),
        anchors=anchors.reshape(*lead, m, 3),
        wrench_matrix=wrench.reshape(*lead, 6, m),
    )


def wrench_matrix(exit_points: ArrayLike, anchor_points: ArrayLike, pose: ArrayLike) -> FloatArray:
    """Wrench matrix ``W`` (eq. 4), shape ``(..., 6, m)``; see :func:`inverse_geometry`."""
    return inverse_geometry(exit_points, anchor_points, pose).wrench_matrix


def jacobian(exit_points: ArrayLike, anchor_points: ArrayLike, pose: ArrayLike) -> FloatArray:
    """Kinematic Jacobian ``J = −Wᵀ`` (eq. 7), shape ``(..., m, 6)``, with ``l̇ = J v``."""
    return inverse_geometry(exit_points, anchor_points, pose).jacobian


def cable_velocities(
    exit_points: ArrayLike, anchor_points: ArrayLike, pose: ArrayLike, twist: ArrayLike
) -> FloatArray:
    """Cable length rates ``l̇ = J v = −Wᵀ v`` (eq. 6–7; see the sign note of this module).

    Parameters
    ----------
    exit_points, anchor_points : array_like, shape (m, 3)
        As in :func:`inverse_geometry`.
    pose : array_like, shape (..., 6)
        Platform poses (m, rad).
    twist : array_like, shape (..., 6)
        ``v = [ṗ ; ω]``: velocity of P and angular velocity, both in Fb (m/s, rad/s). Broadcasts
        against ``pose``.

    Returns
    -------
    ndarray, shape (..., m)
        ``l̇`` (m/s); positive when the cable unwinds (gets longer).
    """
    v = as_float_array(twist, "twist", (6,))
    w = wrench_matrix(exit_points, anchor_points, pose)
    rates: FloatArray = -np.einsum("...ji,...j->...i", w, v)
    return rates


def gravity_wrench(
    pose: ArrayLike,
    mass: float | ArrayLike,
    center_of_mass: ArrayLike,
    gravity: ArrayLike = GRAVITY,
) -> FloatArray:
    """Gravity wrench on the platform about P (eq. 9): ``w_g = [m g ; (bRp s_G) × m g]``.

    Parameters
    ----------
    pose : array_like, shape (..., 6)
        Platform poses (m, rad); only the orientation is used.
    mass : float or array_like, shape (...)
        Mass of the platform and its load (kg), broadcast against the pose batch.
    center_of_mass : array_like, shape (..., 3)
        ``s_G``: centre of mass in Fp, relative to P (m).
    gravity : array_like, shape (3,)
        Gravity acceleration in Fb (m/s²), default ``[0, 0, −9.81]``.

    Returns
    -------
    ndarray, shape (..., 6)
        Force (N) and moment about P (N·m), both in Fb.
    """
    x = as_float_array(pose, "pose", (6,))
    s = as_float_array(center_of_mass, "center_of_mass", (3,))
    g = as_float_array(gravity, "gravity", (3,))
    m = np.asarray(mass, dtype=np.float64)
    force = m[..., None] * g
    arm = np.einsum("...ij,...j->...i", rpy_to_matrix(x[..., 3:]), s)
    arm, force = np.broadcast_arrays(arm, force)
    moment: FloatArray = np.cross(arm, force)
    return np.concatenate([force, moment], axis=-1)
