"""Swing-foot trajectory: a smooth lift, travel and landing between two sole positions.

With :math:`s = t/T \\in [0, 1]` and the quintic :math:`\\sigma(s) = 10s^3 - 15s^4 + 6s^5`
(zero velocity and acceleration at both ends):

.. math::
   p_{xy}(s) = p_{0,xy} + \\sigma(s)(p_{1,xy} - p_{0,xy}), \\qquad
   p_z(s) = p_{0,z} + \\sigma(s)(p_{1,z} - p_{0,z}) + h\\,64\\,s^3(1-s)^3

so the sole rises to the apex height :math:`h` above the straight line at mid-swing.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["SwingTrajectory"]


@dataclass(frozen=True)
class SwingTrajectory:
    """Sole-origin trajectory.

    Attributes:
        start: lift-off position (3,) [m].
        end: landing position (3,) [m].
        t_start: lift-off time [s].
        duration: swing time T [s].
        height: apex height h above the straight line [m].
    """

    start: np.ndarray
    end: np.ndarray
    t_start: float
    duration: float
    height: float

    def phase(self, t: float) -> float:
        """Normalised time s in [0, 1]."""
        return min(1.0, max(0.0, (t - self.t_start) / self.duration))

    def sample(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Position [m], velocity [m/s], acceleration [m/s²] at time t, each (3,)."""
        s = self.phase(t)
        T = self.duration
        sigma = 10 * s**3 - 15 * s**4 + 6 * s**5
        dsigma = (30 * s**2 - 60 * s**3 + 30 * s**4) / T
        ddsigma = (60 * s - 180 * s**2 + 120 * s**3) / T**2
        bump = 64 * s**3 * (1 - s) ** 3
        dbump = 64 * (3 * s**2 * (1 - s) ** 3 - 3 * s**3 * (1 - s) ** 2) / T
        ddbump = 64 * (6 * s * (1 - s) ** 3 - 18 * s**2 * (1 - s) ** 2 + 6 * s**3 * (1 - s)) / T**2
        delta = self.end - self.start
        pos = self.start + sigma * delta
        vel = dsigma * delta
        acc = ddsigma * delta
        pos = pos + np.array([0.0, 0.0, self.height * bump])
        vel = vel + np.array([0.0, 0.0, self.height * dbump])
        acc = acc + np.array([0.0, 0.0, self.height * ddbump])
        if s >= 1.0:
            vel, acc = np.zeros(3), np.zeros(3)
        return pos, vel, acc
