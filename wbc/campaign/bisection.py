"""Bisection of the largest survived impulse in one direction, as a small state machine.

A chain starts with the bracket :math:`[lo, hi] = [0, J_0]` (``J_0`` = ``upper`` · the LIP
limit), assuming ``lo`` survived and ``hi`` did not, and probes the middle until
:math:`hi - lo \\le tol\\cdot hi` (or :math:`hi \\le tol \\cdot J_0`: nothing measurable
survives). If every probe survived up to the end, ``hi`` itself is
run; if it survives too, the bracket doubles (``[hi, 2 hi]``). The answer is ``lo``: the largest
impulse seen to survive (0 if none did). Each chain is independent of the others, so the chains
of every (strategy, condition, direction) run concurrently, one probe at a time each.
"""

from __future__ import annotations

from dataclasses import dataclass, field

__all__ = ["Chain"]


@dataclass
class Chain:
    """The search in one direction.

    Attributes:
        upper: first upper end J_0 [N s] (> 0).
        tolerance: relative bracket width at the end.
        max_runs: most probes.
        digits: impulses are rounded to this many decimals [N s], so that a probe recorded at
            its rounded value is the one proposed (the upper end is then seen as checked).
        lo, hi: the bracket [N s]; ``hi_checked``: ``hi`` is known to fall.
        probes: (impulse, stood) of every probe, in order.
    """

    upper: float
    tolerance: float
    max_runs: int
    digits: int = 6
    lo: float = 0.0
    hi: float = 0.0
    hi_checked: bool = False
    probes: list[tuple[float, bool]] = field(default_factory=list)

    def __post_init__(self) -> None:
        if self.upper <= 0.0:
            raise ValueError(f"upper end must be > 0, got {self.upper}")
        self.hi = round(self.upper, self.digits)

    @property
    def narrow(self) -> bool:
        """The bracket is within the tolerance, or below ``tolerance · upper`` altogether
        (nothing measurable survives)."""
        if self.hi <= self.tolerance * self.upper:
            return True
        return self.hi - self.lo <= self.tolerance * self.hi

    @property
    def done(self) -> bool:
        """No probe left: narrow with ``hi`` known to fall, or out of runs."""
        if len(self.probes) >= self.max_runs:
            return True
        return self.narrow and self.hi_checked

    def next_impulse(self) -> float | None:
        """The next impulse to run [N s] (rounded to ``digits``, as the run's key is), or None
        when done."""
        if self.done:
            return None
        if self.narrow:  # every probe survived: check the upper end itself
            return round(self.hi, self.digits)
        return round(0.5 * (self.lo + self.hi), self.digits)

    def record(self, impulse: float, stood: bool) -> None:
        """The outcome of the probe at ``impulse``."""
        self.probes.append((impulse, stood))
        if stood:
            self.lo = max(self.lo, impulse)
            if impulse >= self.hi:  # survived the upper end: double the bracket
                self.hi = 2.0 * impulse
                self.hi_checked = False
        elif impulse <= self.hi:
            self.hi = impulse
            self.hi_checked = True

    @property
    def result(self) -> float:
        """The largest impulse seen to survive below the first fall [N s]."""
        return self.lo

    def remaining_estimate(self) -> int:
        """Probes still expected (for the progress bar's total)."""
        if self.done:
            return 0
        count, lo, hi = 0, self.lo, self.hi
        while hi - lo > self.tolerance * hi and count + len(self.probes) < self.max_runs:
            hi = 0.5 * (lo + hi)  # the worst case keeps hi large: pessimistic halving
            count += 1
        return max(1, count)
