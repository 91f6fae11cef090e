"""A one-line progress bar of a run on a terminal: simulated time, real-time factor, ETA.

:class:`Progress` is a plant observer (``plant.observers``): after every step it may redraw
``\\r  t 2.35 / 8.00 s   1.4x real time   ETA 4 s`` on its stream, at most every
``interval`` seconds of wall time, and :meth:`Progress.close` ends the line. ``wbc run`` attaches
it only when stderr is a terminal (nothing extra in a log file or a pipe).
"""

from __future__ import annotations

import time
from typing import Any, TextIO

__all__ = ["Progress"]


class Progress:
    """Progress of a run of ``duration`` simulated seconds starting at ``t0`` [s].

    Args:
        duration: simulated time the run lasts [s].
        t0: simulated time at the start [s].
        stream: where to draw (a terminal).
        interval: least wall time between redraws [s].
    """

    def __init__(self, duration: float, t0: float, stream: TextIO, interval: float = 0.2) -> None:
        self.duration, self.t0, self.stream, self.interval = duration, t0, stream, interval
        self._wall0 = time.perf_counter()
        self._last = -float("inf")
        self.drawn = 0

    def __call__(self, state: Any) -> None:
        """Observe one plant step (its state's ``t``)."""
        now = time.perf_counter()
        if now - self._last < self.interval:
            return
        self._last = now
        self.stream.write("\r" + self.line(float(state.t) - self.t0, now - self._wall0))
        self.stream.flush()
        self.drawn += 1

    def line(self, simulated: float, wall: float) -> str:
        """The bar's text after ``simulated`` [s] of the run in ``wall`` [s]."""
        ratio = simulated / wall if wall > 0 else 0.0
        left = max(self.duration - simulated, 0.0)
        eta = f"{left / ratio:.0f} s" if ratio > 0 else "-"
        return (
            f"  t {simulated:6.2f} / {self.duration:.2f} s   {ratio:4.1f}x real time   ETA {eta}  "
        )

    def close(self) -> None:
        """End the bar's line (if it drew one)."""
        if self.drawn:
            self.stream.write("\n")
            self.stream.flush()
