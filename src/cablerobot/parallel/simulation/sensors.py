"""Sensors a controller reads: motor encoders and one dynamometer per cable, all seeded.

Dynamometer chain (CAROCA: Tractel dynamometers between each cable and its platform anchor,
4–20 mA proportional to 0–25 000 N, calibrated on 0–5000 N)::

    true tension t ──► calibration error: t' = (1 + g_i) t + o_i      (g_i, o_i drawn once per sensor)
                   ──► current I = I_min + (I_max − I_min) t' / F_full + noise   (mA)
                   ──► ADC: I clipped to the input range, quantised on ``adc_bits`` bits
                   ──► reading t̂ = F_full (I_q − I_min) / (I_max − I_min)        (N)

Encoders count ``counts_per_revolution`` per motor turn; the angle is the count times the resolution
(truncation, as a counter does), and the drive's speed estimate is the backward difference of the
counted angles over the control period.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from cablerobot.spatial import FloatArray

__all__ = ["DynamometerParameters", "Dynamometers", "Encoders", "SensorParameters"]


@dataclass(frozen=True)
class DynamometerParameters:
    """One dynamometer per cable, on a current loop read by an ADC.

    Attributes
    ----------
    full_scale : float
        Tension at ``current_max`` (N) (CAROCA: 25 000 N).
    current_min, current_max : float
        Loop current at 0 N and at full scale (mA) (4 and 20).
    adc_range : tuple of float
        Current range the ADC digitises (mA); readings are clipped to it.
    adc_bits : int
        ADC resolution (bits).
    noise_std : float
        Standard deviation of the white noise on the reading, expressed in newtons.
    gain_error_std : float
        Standard deviation of each sensor's relative gain error (drawn once per sensor).
    offset_error_std : float
        Standard deviation of each sensor's offset (N, drawn once per sensor).
    """

    full_scale: float
    current_min: float
    current_max: float
    adc_range: tuple[float, float]
    adc_bits: int
    noise_std: float
    gain_error_std: float
    offset_error_std: float

    @property
    def resolution(self) -> float:
        """Tension of one ADC count (N)."""
        span = self.adc_range[1] - self.adc_range[0]
        per_ma = self.full_scale / (self.current_max - self.current_min)
        return float(span / (2**self.adc_bits - 1) * per_ma)


@dataclass(frozen=True)
class SensorParameters:
    """The ``sensors`` section of a robot file.

    Attributes
    ----------
    encoder_counts_per_revolution : int
        Motor encoder counts per motor turn.
    dynamometer : DynamometerParameters
        The tension sensors.
    """

    encoder_counts_per_revolution: int
    dynamometer: DynamometerParameters

    @property
    def encoder_resolution(self) -> float:
        """Angle of one encoder count (rad, motor side)."""
        return 2.0 * math.pi / self.encoder_counts_per_revolution


class Dynamometers:
    """The m dynamometers of one simulated robot (their calibration errors are drawn here).

    Parameters
    ----------
    params : DynamometerParameters
    num_cables : int
    rng : numpy.random.Generator
        Draws the per-sensor calibration errors now and the noise at each reading.
    """

    def __init__(self, params: DynamometerParameters, num_cables: int, rng: np.random.Generator):
        self.params = params
        self.rng = rng
        self.gain = 1.0 + params.gain_error_std * rng.standard_normal(num_cables)
        self.offset = params.offset_error_std * rng.standard_normal(num_cables)
        span = params.current_max - params.current_min
        self._ma_per_n = span / params.full_scale
        self._lo, self._hi = params.adc_range
        self._lsb = (self._hi - self._lo) / (2**params.adc_bits - 1)
        self._noise_ma = params.noise_std * self._ma_per_n

    def read(self, tensions: FloatArray) -> FloatArray:
        """Measured tensions (N) for true tensions ``(m,)`` (N); draws new noise."""
        p = self.params
        current = p.current_min + self._ma_per_n * (self.gain * tensions + self.offset)
        if self._noise_ma > 0.0:
            current = current + self._noise_ma * self.rng.standard_normal(current.shape)
        current = np.minimum(np.maximum(current, self._lo), self._hi)
        current = self._lo + np.rint((current - self._lo) / self._lsb) * self._lsb
        out: FloatArray = (current - p.current_min) / self._ma_per_n
        return out


class Encoders:
    """Motor encoders: angle quantised to the counts (truncation), speed by backward difference.

    Parameters
    ----------
    counts_per_revolution : int
    control_period : float
        Time between two readings (s), for the speed estimate.
    """

    def __init__(self, counts_per_revolution: int, control_period: float):
        self.resolution = 2.0 * math.pi / counts_per_revolution
        self.control_period = control_period
        self._last: FloatArray | None = None

    def reset(self, motor_angles: FloatArray) -> None:
        """Start the speed estimate from these true angles (rad), the motors at rest."""
        self._last = self.angles(motor_angles)

    def angles(self, motor_angles: FloatArray) -> FloatArray:
        """Counted angles (rad) of true angles ``(m,)``."""
        out: FloatArray = np.floor(motor_angles / self.resolution) * self.resolution
        return out

    def read(self, motor_angles: FloatArray) -> tuple[FloatArray, FloatArray]:
        """``(angles, speeds)`` at a control instant: counted angles (rad) and their backward
        difference over the control period (rad/s)."""
        q = self.angles(motor_angles)
        last = q if self._last is None else self._last
        speed: FloatArray = (q - last) / self.control_period
        self._last = q
        return q, speed
