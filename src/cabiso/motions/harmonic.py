"""Harmonic base motion, Eq. (8)-(9) of the paper.

x_g''(t) = a_g sin(omega t)            (Eq. 8)
x_g(t)   = -(a_g / omega^2) sin(omega t)  (Eq. 9)

so the ground starts at x_g(0) = 0 with velocity x_g'(0) = -a_g / omega. The cabinet
starts at rest *relative to the ground* (d = d' = 0, w = 0), i.e. with the ground's
absolute velocity; the transient that follows dies out through the isolators' damping.
"""

from __future__ import annotations

import math

import numpy as np
from dataclasses import dataclass


@dataclass(frozen=True)
class HarmonicMotion:
    """Harmonic ground acceleration a_g sin(2 pi f t) for a whole number of cycles.

    Parameters
    ----------
    acceleration_amplitude : float
        a_g of Eq. (8) [m/s^2].
    frequency : float
        Forcing frequency f [Hz].
    cycles : float
        Duration in forcing cycles [-].
    """

    acceleration_amplitude: float
    frequency: float
    cycles: float = 20.0

    def __post_init__(self):
        if not (math.isfinite(self.frequency) and self.frequency > 0):
            raise ValueError(f"frequency must be > 0 [Hz], got {self.frequency}")
        if not math.isfinite(self.acceleration_amplitude):
            raise ValueError("acceleration amplitude must be finite [m/s^2]")
        if not (math.isfinite(self.cycles) and self.cycles > 0):
            raise ValueError(f"cycles must be > 0, got {self.cycles}")

    @classmethod
    def from_displacement(cls, amplitude: float, frequency: float, cycles: float = 20.0):
        """Ground displacement amplitude d_g [m] at f [Hz]: a_g = d_g (2 pi f)^2 (Eq. 9)."""
        omega = 2 * math.pi * frequency
        return cls(amplitude * omega**2, frequency, cycles)

    @property
    def omega(self) -> float:
        """Circular frequency [rad/s]."""
        return 2 * math.pi * self.frequency

    @property
    def displacement_amplitude(self) -> float:
        """Ground displacement amplitude a_g / omega^2 [m]."""
        return self.acceleration_amplitude / self.omega**2

    @property
    def period(self) -> float:
        """Forcing period [s]."""
        return 1.0 / self.frequency

    @property
    def duration(self) -> float:
        """cycles / f [s]."""
        return self.cycles / self.frequency

    def acceleration(self, t):
        """x_g''(t) [m/s^2] (Eq. 8)."""
        return self.acceleration_amplitude * np.sin(self.omega * np.asarray(t))

    def velocity(self, t):
        """x_g'(t) [m/s]."""
        return -self.acceleration_amplitude / self.omega * np.cos(self.omega * np.asarray(t))

    def displacement(self, t):
        """x_g(t) [m] (Eq. 9)."""
        return -self.displacement_amplitude * np.sin(self.omega * np.asarray(t))
