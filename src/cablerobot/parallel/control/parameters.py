"""The controller's parameters, as stored in a robot file's ``control`` section.

Everything a controller knows about the robot beyond its geometry lives here: the gains, the
controller's own *model* of the transmission (winch radius, reduction) and of the drive friction
(eq. 14), and the payload estimator's filter. These are the controller's beliefs, kept apart from
the simulated plant's parameters on purpose: the plant may differ (it has swivel pulleys, the
controller's model has fixed exit points), as the real robot differs from its model.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class ControlParameters:
    """Gains and models shared by the PD, PDFF, PDFFRT and PDFF+ controllers.

    All values are SI and motor-side unless stated; the same values apply to every drive (the study
    tuned its eight decentralised controllers "in similar manner").

    Attributes
    ----------
    period : float
        Control period (s); the study's real-time loop runs at 10 ms.
    kp : float
        Proportional gain on the motor angle error ``q_d − q`` (N·m/rad).
    kd : float
        Derivative gain on the motor speed error ``q̇_d − q̇`` (N·m·s/rad).
    winch_radius : float
        ``R``: the controller's winch radius (m).
    reduction : float
        ``r``: the controller's gearbox reduction (motor turns per winch turn).
    coulomb_friction : float
        ``F_c`` of the friction compensation (eq. 14), motor side (N·m).
    viscous_friction : float
        ``F_v`` of eq. 14, motor side (N·m·s/rad).
    friction_speed_band : float
        Motor speed (rad/s) over which ``sign(q̇)`` of eq. 14 is replaced by the linear ramp
        ``clip(q̇ / band, −1, 1)``, so that encoder-quantised speeds near zero do not make the
        compensation chatter by ``±F_c``.
    estimator_time_constant : float
        Time constant (s) of the first-order low-pass filter applied to the mass and centre-of-mass
        estimates of eq. 16–17.
    """

    period: float
    kp: float
    kd: float
    winch_radius: float
    reduction: float
    coulomb_friction: float
    viscous_friction: float
    friction_speed_band: float
    estimator_time_constant: float

    @property
    def transmission(self) -> float:
        """``R / r``: cable length per motor radian (m/rad); also tension → torque (N·m/N)."""
        return self.winch_radius / self.reduction
