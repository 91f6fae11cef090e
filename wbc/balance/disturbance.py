"""An observer of the disturbance that drives the ICP (``icp.disturbance: observed``).

The ICP of the LIP under an external horizontal force :math:`F` at the COM obeys

.. math:: \\dot\\xi = \\omega_0 (\\xi - p) + \\delta, \\qquad \\delta = \\frac{F}{m\\,\\omega_0}

[m/s]. Over one control period :math:`\\Delta t` with the COP held at :math:`p` and
:math:`\\delta` constant, exactly

.. math:: \\xi_k = p + (\\xi_{k-1} - p)\\, e^{\\omega_0 \\Delta t}
    + \\frac{\\delta}{\\omega_0}\\,(e^{\\omega_0 \\Delta t} - 1),

so the residual of the measured ICP against the undisturbed prediction gives the tick's
estimate :math:`\\hat\\delta_k = \\omega_0 (\\xi_k - p - (\\xi_{k-1} - p) e^{\\omega_0\\Delta
t}) / (e^{\\omega_0 \\Delta t} - 1)`, which a first-order low-pass of time constant
:math:`\\tau` smooths: :math:`\\delta_k = \\delta_{k-1} + \\frac{\\Delta t}{\\tau + \\Delta t}
(\\hat\\delta_k - \\delta_{k-1})`. :math:`p` is the layer's desired COP of the previous tick
(what the distribution was asked to realise), so whatever makes the ICP move otherwise — a push,
a COP the feet did not realise, the centroidal moment's shift of the CMP — is in
:math:`\\delta`.

The layer adds :math:`\\delta/\\omega_0` to the COP of eq. (10) while no step is planned,
:math:`p = \\xi + \\frac{K_{ICP}}{\\omega_0}(\\xi - \\xi^d) + \\frac{\\delta}{\\omega_0}`, so
that :math:`\\dot\\xi = -K_{ICP}(\\xi - \\xi^d)` holds under the disturbance as long as that COP
lies in the support polygon. Inside the stability zone (case 1, :math:`\\xi^d = \\xi`) the COP
then answers a push at once, instead of after the ICP has left the zone: the ideal LIP's
capture limit puts the COP on the sole's edge from the push's start, the paper's case 1 leaves
it at the ICP until then.
"""

from __future__ import annotations

import math

__all__ = ["IcpDisturbanceObserver"]


class IcpDisturbanceObserver:
    """The estimate :math:`\\delta` [m/s] of the module docstring, per ground axis (x, y).

    Args:
        time_constant: :math:`\\tau` of the low-pass [s] (> 0).
    """

    def __init__(self, time_constant: float) -> None:
        if not time_constant > 0.0:
            raise ValueError(f"time constant must be > 0, got {time_constant}")
        self.time_constant = time_constant
        self.delta: tuple[float, float] = (0.0, 0.0)
        self._last: tuple[float, float, float] | None = None  # (t, ξx, ξy) of the last tick

    def reset(self) -> None:
        """Forget the estimate and the last ICP (a new run, or a jump in the state)."""
        self.delta = (0.0, 0.0)
        self._last = None

    def update(
        self, t: float, x: float, y: float, cop_last: tuple[float, float] | None, w0: float
    ) -> tuple[float, float]:
        """The filtered :math:`\\delta` (x, y) [m/s] after the ICP (x, y) [m] measured at ``t``
        [s], the COP ``cop_last`` [m] held since the last call (None: none yet, no update) and
        :math:`\\omega_0` [1/s]."""
        last = self._last
        self._last = (t, x, y)
        if last is None or cop_last is None or not t > last[0]:
            return self.delta
        dt = t - last[0]
        growth = math.exp(w0 * dt)
        scale = w0 / (growth - 1.0)
        px, py = cop_last
        dx = (x - px - (last[1] - px) * growth) * scale
        dy = (y - py - (last[2] - py) * growth) * scale
        a = dt / (self.time_constant + dt)
        ox, oy = self.delta
        self.delta = (ox + a * (dx - ox), oy + a * (dy - oy))
        return self.delta
