"""A sweep of impulses in one direction: survival on a grid, to see whether it is monotonic.

Bisection (:mod:`wbc.campaign.bisection`) assumes that survival is monotonic in the impulse:
every push below the threshold stands, every push above it falls. A sweep checks that
assumption: it runs :math:`J_i = i\\,\\Delta J` for :math:`i = 1, 2, \\dots` up to ``upper``,
one at a time, and stops early only after ``falls`` falls in a row. Its result is the same as
bisection's — the largest impulse survived below the first fall — and it also reports the
impulses that stood *above* a fall (a stand–fall–stand pattern: survival not monotonic).

The interface is the bisection chain's (``next_impulse``, ``record``, ``result``,
``remaining_estimate``, ``probes``), so the engine runs either.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

__all__ = ["Sweep", "stood_after_a_fall"]


def stood_after_a_fall(probes: list[tuple[float, bool]]) -> list[float]:
    """The impulses of ``probes`` (impulse [N s], stood) that stood although a smaller one
    fell: empty when survival is monotonic on them."""
    out, fell = [], False
    for impulse, stood in sorted(probes):
        if stood and fell:
            out.append(impulse)
        fell = fell or not stood
    return out


@dataclass
class Sweep:
    """The sweep in one direction.

    Attributes:
        step: impulse step ΔJ [N s] (> 0).
        upper: the sweep ends at the largest multiple of ``step`` not above this [N s].
        falls: ... or after this many falls in a row (≥ 1).
        digits: impulses rounded to this many decimals [N s] (as the run's key is).
        probes: (impulse, stood) of every probe, in order.
    """

    step: float
    upper: float
    falls: int
    digits: int = 6
    probes: list[tuple[float, bool]] = field(default_factory=list)

    def __post_init__(self) -> None:
        if self.step <= 0.0 or self.upper < self.step or self.falls < 1:
            raise ValueError(
                f"a sweep needs 0 < step <= upper and falls >= 1, got step {self.step}, "
                f"upper {self.upper}, falls {self.falls}"
            )

    @property
    def grid(self) -> list[float]:
        """The impulses of the whole sweep [N s]."""
        count = math.floor(self.upper / self.step + 1e-9)
        return [round(i * self.step, self.digits) for i in range(1, count + 1)]

    @property
    def done(self) -> bool:
        """The grid is run, or the last ``falls`` probes all fell."""
        if len(self.probes) >= len(self.grid):
            return True
        tail = self.probes[-self.falls :]
        return len(tail) == self.falls and not any(stood for _, stood in tail)

    def next_impulse(self) -> float | None:
        """The next impulse of the grid [N s], or None when done."""
        return None if self.done else self.grid[len(self.probes)]

    def record(self, impulse: float, stood: bool) -> None:
        """The outcome of the probe at ``impulse``."""
        self.probes.append((impulse, stood))

    @property
    def result(self) -> float:
        """The largest impulse survived below the first fall [N s] (0 if the first fell)."""
        best = 0.0
        for impulse, stood in self.probes:
            if not stood:
                break
            best = impulse
        return best

    def remaining_estimate(self) -> int:
        """Probes still expected (for the progress bar's total): the rest of the grid, at most
        ``falls`` after the first fall."""
        if self.done:
            return 0
        rest = len(self.grid) - len(self.probes)
        if any(not stood for _, stood in self.probes):
            return max(1, min(rest, self.falls))
        return rest
