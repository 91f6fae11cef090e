"""Pushes: a constant force at a point of a body over a time window.

The force is applied through ``xfrc_applied`` (a wrench at the body's centre of mass), so the point
of application adds the moment :math:`(p_{world} - c_{body}) \\times F`. Windows are counted in
control ticks, :math:`k \\in [\\mathrm{round}(t_0/\\Delta t), \\mathrm{round}(t_1/\\Delta t))`, so
the delivered impulse is exactly :math:`F\\,(t_1 - t_0)` whenever the window is a whole number of
ticks.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Push"]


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
        """Impulse :math:`J = F\\,\\Delta t` [N s], shape (3,)."""
        return np.asarray(self.force_world) * self.duration

    def tick_window(self, period: float) -> tuple[int, int]:
        """First tick and one-past-last tick when the push is on, for control period ``period``."""
        return round(self.start / period), round(self.end / period)
