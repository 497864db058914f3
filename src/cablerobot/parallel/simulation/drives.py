"""Winch drives: motor, gearbox and winch, reflected to the motor side.

Each cable is driven by a synchronous motor through a gearbox of reduction ``r`` onto a winch drum of
radius ``R`` (CAROCA: r = 40, R = 0.06 m). The drive obeys (interface convention, positive ``q̇``
unwinds, positive ``τ`` unwinds)::

    J_d q̈ = τ + (R / r) t − F_c sign(q̇) − F_v q̇        (friction of the form of eq. 14)

The commanded torque is saturated at ``peak_torque``; when a motor reaches ``speed_limit`` the drive
refuses torque that would speed it up further (the servo drive's speed limiter).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from cablerobot.spatial import FloatArray

__all__ = ["DriveParameters", "rpm_to_rad_per_s"]


def rpm_to_rad_per_s(rpm: float) -> float:
    """Convert a motor speed from rev/min to rad/s."""
    return rpm * 2.0 * math.pi / 60.0


@dataclass(frozen=True)
class DriveParameters:
    """Parameters of the m winch drives (all reflected to the motor side).

    Attributes
    ----------
    reduction : float
        Gearbox ratio r (motor turns per winch turn), > 0.
    winch_radius : float
        Drum radius R (m): ``Δl = (R / r) Δq``.
    inertia : ndarray, shape (m,)
        ``J_d``: motor + gearbox + winch inertia reflected to the motor (kg·m²).
    nominal_torque : float
        Continuous motor torque (N·m), for reports.
    peak_torque : float
        Saturation of the commanded torque (N·m).
    speed_limit : float
        Largest motor speed (rad/s).
    coulomb_friction : ndarray, shape (m,)
        ``F_c`` (N·m).
    viscous_friction : ndarray, shape (m,)
        ``F_v`` (N·m·s/rad).
    """

    reduction: float
    winch_radius: float
    inertia: FloatArray
    nominal_torque: float
    peak_torque: float
    speed_limit: float
    coulomb_friction: FloatArray
    viscous_friction: FloatArray

    @property
    def transmission(self) -> float:
        """``R / r``: cable length per motor radian (m/rad) and tension-to-torque ratio (m)."""
        return self.winch_radius / self.reduction

    def friction_torque(self, motor_speeds: FloatArray) -> FloatArray:
        """``τ_f = F_c sign(q̇) + F_v q̇`` (eq. 14), shape ``(..., m)`` (N·m)."""
        q_dot = np.asarray(motor_speeds, dtype=np.float64)
        out: FloatArray = self.coulomb_friction * np.sign(q_dot) + self.viscous_friction * q_dot
        return out
