"""Pushes: a constant force at a point of a body over a time window, applied exactly.

The force is applied through ``xfrc_applied`` (a wrench at the body's centre of mass), so the point
of application adds the moment :math:`(p_{world} - c_{body}) \\times F`. The plant sets it once per
control tick :math:`k` (time :math:`[k\\Delta t, (k+1)\\Delta t)`), scaled by the fraction
:math:`w_k \\in [0, 1]` of that tick the window :math:`[t_0, t_1)` covers
(:meth:`Push.tick_weights`), so the delivered impulse is exactly

.. math:: \\sum_k w_k F \\Delta t = F\\,(t_1 - t_0)

for any window, a push shorter than a tick or one not aligned with the ticks included (the
force of a push shorter than a tick is spread over that tick; the physics steps of one tick all
see the same force).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["Push"]

#: Window ends within this many ticks of a tick boundary are taken as on it [-].
_SNAP_TICKS = 1e-9


def _snap(x: float) -> float:
    nearest = round(x)
    return float(nearest) if abs(x - nearest) <= _SNAP_TICKS else x


@dataclass(frozen=True)
class Push:
    """One push.

    Attributes:
        body: MuJoCo body name.
        point_body: application point in the body frame [m], shape (3,).
        force_world: force in world axes [N], shape (3,).
        start: start time [s].
        duration: duration [s].
    """

    body: str
    point_body: tuple[float, float, float]
    force_world: tuple[float, float, float]
    start: float
    duration: float

    @property
    def end(self) -> float:
        """End time [s]."""
        return self.start + self.duration

    @property
    def impulse_world(self) -> np.ndarray:
        """Requested impulse :math:`J = F\\,\\Delta t` [N s], shape (3,)."""
        return np.asarray(self.force_world) * self.duration

    def tick_weights(self, period: float) -> tuple[int, np.ndarray]:
        """The first tick the push touches and, from it on, the fraction of each tick it covers.

        Boundaries within 1e-9 of a tick are snapped to it (``0.05 / 0.001`` is 50, not
        50.00000000000001); the fractions are then scaled so that they sum to
        ``duration / period`` exactly.

        Args:
            period: control period :math:`\\Delta t` [s].

        Returns:
            ``(first, weights)``: tick index and the fractions (n,) in [0, 1].
        """
        s = _snap(self.start / period)
        e = _snap(self.end / period)
        first = math.floor(s)
        last = max(math.ceil(e), first + 1)  # one past the last tick touched
        ticks = np.arange(first, last, dtype=float)
        weights = np.clip(np.minimum(e, ticks + 1.0) - np.maximum(s, ticks), 0.0, 1.0)
        total = weights.sum()
        target = self.duration / period
        if total > 0.0:
            weights *= target / total
        else:  # shorter than the snapping tolerance: all in its tick
            weights[0] = target
        return first, weights
