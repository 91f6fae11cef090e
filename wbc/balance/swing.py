"""Swing-foot trajectory: a smooth lift, travel and landing between two sole positions.

With :math:`s = t/T \\in [0, 1]` and the quintic :math:`\\sigma(s) = 10s^3 - 15s^4 + 6s^5`
(zero velocity and acceleration at both ends):

.. math::
   p_{xy}(s) = p_{0,xy} + \\sigma(s)(p_{1,xy} - p_{0,xy}), \\qquad
   p_z(s) = p_{0,z} + \\sigma(s)(p_{1,z} - p_{0,z}) + h\\,64\\,s^3(1-s)^3

so the sole rises to the apex height :math:`h` above the straight line at mid-swing. A swing can
be sent to a new landing point and time on the way (:class:`RetargetedSwing`, for step
adaptation).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["RetargetedSwing", "SwingTrajectory", "quintic_to_rest"]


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
        sigma, dsigma, ddsigma, bump, dbump, ddbump = _profile(s)
        (x0, y0, z0), (x1, y1, z1) = self.start.tolist(), self.end.tolist()
        dx, dy, dz = x1 - x0, y1 - y0, z1 - z0  # start to end
        h = self.height
        pos = np.array((x0 + sigma * dx, y0 + sigma * dy, z0 + sigma * dz + h * bump))
        if s >= 1.0:
            return pos, np.zeros(3), np.zeros(3)
        rate, rate2 = dsigma / T, ddsigma / T**2
        vel = np.array((rate * dx, rate * dy, rate * dz + h * dbump / T))
        acc = np.array((rate2 * dx, rate2 * dy, rate2 * dz + h * ddbump / T**2))
        return pos, vel, acc


def _profile(s: float) -> tuple[float, float, float, float, float, float]:
    """σ(s), σ', σ'' and the bump 64 s³(1-s)³ with its two derivatives (in s)."""
    sigma = 10 * s**3 - 15 * s**4 + 6 * s**5
    dsigma = 30 * s**2 - 60 * s**3 + 30 * s**4
    ddsigma = 60 * s - 180 * s**2 + 120 * s**3
    bump = 64 * s**3 * (1 - s) ** 3
    dbump = 64 * (3 * s**2 * (1 - s) ** 3 - 3 * s**3 * (1 - s) ** 2)
    ddbump = 64 * (6 * s * (1 - s) ** 3 - 18 * s**2 * (1 - s) ** 2 + 6 * s**3 * (1 - s))
    return sigma, dsigma, ddsigma, bump, dbump, ddbump


def quintic_to_rest(
    p0: np.ndarray, v0: np.ndarray, a0: np.ndarray, p1: np.ndarray, duration: float
) -> np.ndarray:
    """Coefficients (6, d) of :math:`p(\\tau) = \\sum_k c_k \\tau^k`, :math:`\\tau \\in [0,
    T]`, from position, velocity and acceleration ``p0, v0, a0`` to rest at ``p1`` (zero
    velocity and acceleration) at :math:`\\tau = T` [m, m/s, m/s²]."""
    T = duration
    p0, v0, a0, p1 = (np.asarray(x, float) for x in (p0, v0, a0, p1))
    d = p1 - p0 - v0 * T - 0.5 * a0 * T * T  # position still to cover
    e = -v0 - a0 * T  # velocity change still needed
    f = -a0  # acceleration change still needed
    c3 = (10.0 * d - 4.0 * e * T + 0.5 * f * T * T) / T**3
    c4 = (-15.0 * d + 7.0 * e * T - f * T * T) / T**4
    c5 = (6.0 * d - 3.0 * e * T + 0.5 * f * T * T) / T**5
    return np.array([p0, v0, 0.5 * a0, c3, c4, c5])


@dataclass(frozen=True)
class RetargetedSwing:
    """A swing sent, at ``t_switch``, to a new landing point ``end`` for ``t_end``.

    The horizontal motion is :func:`quintic_to_rest` from the sole's reference state at the
    switch (position, velocity and acceleration continuous); the height keeps the original
    profile, its remaining part stretched or shortened to the new end,
    :math:`s(t) = s_0 + (1 - s_0)(t - t_{switch})/(t_{end} - t_{switch})` (position continuous;
    the vertical speed scales with the change of the time left). Build with :meth:`of`.

    Attributes:
        original: the swing as first planned (its height profile).
        t_switch: time of the (last) switch [s].
        s_switch: the height profile's phase at the switch.
        end: landing position (3,) [m], at the original landing height.
        t_end: touchdown time [s].
        coefficients: horizontal quintic in :math:`t - t_{switch}` (6, 2).
    """

    original: SwingTrajectory
    t_switch: float
    s_switch: float
    end: np.ndarray
    t_end: float
    coefficients: np.ndarray

    @classmethod
    def of(
        cls, swing: SwingTrajectory | RetargetedSwing, t: float, end_xy: np.ndarray, t_end: float
    ) -> RetargetedSwing:
        """``swing`` (planned or already retargeted) sent at ``t`` to ``end_xy`` [m] for
        ``t_end`` [s] (at least 1 ms ahead)."""
        pos, vel, acc = swing.sample(t)
        t_end = max(t_end, t + 1e-3)
        if isinstance(swing, RetargetedSwing):
            original, s0 = swing.original, swing.height_phase(t)
        else:
            original, s0 = swing, swing.phase(t)
        end = np.array([end_xy[0], end_xy[1], original.end[2]])
        coefficients = quintic_to_rest(pos[:2], vel[:2], acc[:2], end[:2], t_end - t)
        return cls(original, t, s0, end, t_end, coefficients)

    @property
    def t_start(self) -> float:
        """Lift-off time [s]."""
        return self.original.t_start

    @property
    def duration(self) -> float:
        """The whole swing, lift-off to touchdown [s]."""
        return self.t_end - self.original.t_start

    def phase(self, t: float) -> float:
        """Normalised time of the whole swing in [0, 1]."""
        return min(1.0, max(0.0, (t - self.t_start) / self.duration))

    def height_phase(self, t: float) -> float:
        """The height profile's phase at ``t``."""
        u = min(1.0, max(0.0, (t - self.t_switch) / (self.t_end - self.t_switch)))
        return self.s_switch + (1.0 - self.s_switch) * u

    def sample(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Position [m], velocity [m/s], acceleration [m/s²] at time t, each (3,)."""
        tau = min(max(t - self.t_switch, 0.0), self.t_end - self.t_switch)
        c = self.coefficients
        xy = c[0] + tau * (c[1] + tau * (c[2] + tau * (c[3] + tau * (c[4] + tau * c[5]))))
        vxy = c[1] + tau * (2 * c[2] + tau * (3 * c[3] + tau * (4 * c[4] + tau * 5 * c[5])))
        axy = 2 * c[2] + tau * (6 * c[3] + tau * (12 * c[4] + tau * 20 * c[5]))
        o = self.original
        rate = (1.0 - self.s_switch) / (self.t_end - self.t_switch)  # ds/dt
        sigma, dsigma, ddsigma, bump, dbump, ddbump = _profile(self.height_phase(t))
        dz = o.end[2] - o.start[2]
        pos = np.array([xy[0], xy[1], o.start[2] + sigma * dz + o.height * bump])
        vel = np.array([vxy[0], vxy[1], (dsigma * dz + o.height * dbump) * rate])
        acc = np.array([axy[0], axy[1], (ddsigma * dz + o.height * ddbump) * rate**2])
        if t >= self.t_end:
            vel, acc = np.zeros(3), np.zeros(3)
        return pos, vel, acc
