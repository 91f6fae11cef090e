"""Per (solver, settings, start) figures over a test set's results.

Success rate [%]; the shifted geometric mean of solve times (qpbenchmark's
``qpbenchmark.shgeom.shgeom``, on times in µs with a shift of 10 µs, a failure counted at the
time limit, as qpbenchmark does); median, p95 and max of the solve times of every call [s];
median iterations (where reported); median primal / dual residual and duality gap; and the
relative cost error of the successful runs against the best cost any successful run found on
the same problem, :math:`|f - f^*| / \\max(1, |f^*|)`.
"""

from __future__ import annotations

import math
from collections import defaultdict
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from wbc.bench.engine import BenchResult

__all__ = ["SHIFT_US", "Summary", "best_costs", "failures_by_phase", "success_rates", "summarize"]

#: Shift of the shifted geometric mean of times, in µs (the mean is taken in µs).
SHIFT_US = 10.0

Key = tuple[str, str, str]  # (solver, settings, start)


@dataclass(frozen=True)
class Summary:
    """Figures of one (solver, settings, start) over the test set (see the module docstring)."""

    solver: str
    settings: str
    start: str
    runs: int
    success_rate: float  # [%]
    shgeom_time: float  # [s]
    median_time: float  # [s]
    p95_time: float  # [s]
    max_time: float  # [s]
    median_iterations: float  # NaN when not reported
    median_primal: float
    median_dual: float
    median_gap: float
    median_cost_error: float  # [-], NaN without a success
    max_cost_error: float  # [-]


def _group(results: Iterable[BenchResult]) -> dict[Key, list[BenchResult]]:
    groups: dict[Key, list[BenchResult]] = defaultdict(list)
    for r in results:
        groups[(r.solver, r.settings, r.start)].append(r)
    return groups


def success_rates(results: Iterable[BenchResult]) -> dict[Key, float]:
    """Success rate [%] per (solver, settings, start)."""
    return {k: 100.0 * sum(r.success for r in v) / len(v) for k, v in _group(results).items()}


def best_costs(results: Iterable[BenchResult]) -> dict[str, float]:
    """Per problem, the lowest objective among the successful runs."""
    best: dict[str, float] = {}
    for r in results:
        if r.success and math.isfinite(r.objective):
            best[r.problem] = min(best.get(r.problem, math.inf), r.objective)
    return best


def failures_by_phase(
    results: Iterable[BenchResult], phases: Mapping[str, str]
) -> dict[Key, dict[str, int]]:
    """Failed runs per phase, per (solver, settings, start); ``phases``: problem → phase."""
    out: dict[Key, dict[str, int]] = defaultdict(lambda: defaultdict(int))
    for r in results:
        if not r.success:
            out[(r.solver, r.settings, r.start)][phases[r.problem]] += 1
    return out


def summarize(results: Sequence[BenchResult], time_limits: Mapping[str, float]) -> list[Summary]:
    """One :class:`Summary` per (solver, settings, start), sorted.

    Args:
        results: the runs.
        time_limits: settings name → time limit [s] (a failure's time in the mean).

    Raises:
        ImportError: qpbenchmark is not installed (its shifted geometric mean).
    """
    from qpbenchmark.shgeom import shgeom

    best = best_costs(results)
    out = []
    for (solver, settings, start), runs in sorted(_group(results).items()):
        times = np.array([r.runtime for r in runs])
        penalised = np.array([r.runtime if r.success else time_limits[settings] for r in runs])
        iterations = [r.iterations for r in runs if r.iterations >= 0]
        errors = np.array(
            [
                abs(r.objective - best[r.problem]) / max(1.0, abs(best[r.problem]))
                for r in runs
                if r.success and r.problem in best
            ]
        )
        out.append(
            Summary(
                solver=solver,
                settings=settings,
                start=start,
                runs=len(runs),
                success_rate=100.0 * sum(r.success for r in runs) / len(runs),
                shgeom_time=float(shgeom(penalised * 1e6, SHIFT_US)) * 1e-6,
                median_time=float(np.median(times)),
                p95_time=float(np.percentile(times, 95)),
                max_time=float(times.max()),
                median_iterations=float(np.median(iterations)) if iterations else math.nan,
                median_primal=float(np.median([r.primal_residual for r in runs])),
                median_dual=float(np.median([r.dual_residual for r in runs])),
                median_gap=float(np.median([r.duality_gap for r in runs])),
                median_cost_error=float(np.median(errors)) if errors.size else math.nan,
                max_cost_error=float(errors.max()) if errors.size else math.nan,
            )
        )
    return out
