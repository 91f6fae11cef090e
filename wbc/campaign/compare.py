"""A whole campaign: the LIP limits, the bisection chains on the engine, the summary table.

:func:`run_campaign` builds one chain per (strategy, condition, direction), its first bracket
from the ideal LIP's limit in that direction (:mod:`wbc.campaign.lip_limit`), runs them all on
the given executor, and returns a :class:`CampaignOutcome`: the capture regions, the LIP's, and
every run of this configuration (from the store: those of an earlier, interrupted start too).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from wbc.campaign.bisection import Chain
from wbc.campaign.engine import ChainKey, EngineStats, Progress, Search, run_chains
from wbc.campaign.lip_limit import capture_region, lip_problem
from wbc.campaign.spec import RunSpec, build_spec, direction_angle
from wbc.campaign.store import ResultStore
from wbc.campaign.sweep import Sweep, stood_after_a_fall
from wbc.config.campaign import Campaign, Condition
from wbc.config.scenario import load_scenario
from wbc.model.robot import load_robot

__all__ = [
    "TIMING_COLUMNS",
    "CampaignOutcome",
    "area_ratio",
    "polar_area",
    "run_campaign",
    "summary_rows",
]

#: Columns of the summary table whose values depend on the machine's load, not the physics.
TIMING_COLUMNS = ("tick_median_us", "tick_max_us", "wall_mean")


@dataclass
class CampaignOutcome:
    """What a campaign found.

    Attributes:
        campaign: the campaign.
        thetas: push directions [rad] (n,).
        lip: per (strategy label, condition label), the LIP limit per direction [N s] (n,).
        lip2: ... the LIP limit with up to two steps [N s] (n,).
        regions: per (strategy label, condition label), the largest survived impulse [N s] (n,).
        runs: every run of this configuration: (spec, result).
        stats: runs executed now and reused from the store.
    """

    campaign: Campaign
    thetas: np.ndarray
    lip: dict[tuple[str, str], np.ndarray]
    lip2: dict[tuple[str, str], np.ndarray]
    regions: dict[tuple[str, str], np.ndarray]
    runs: list[tuple[RunSpec, dict[str, Any]]]
    stats: EngineStats

    @property
    def conditions(self) -> list[str]:
        """Condition labels, nominal first."""
        return [c.label(self.campaign.condition) for c in self.campaign.conditions()]

    @property
    def condition_records(self) -> dict[str, Condition]:
        """Each condition by its label."""
        return {c.label(self.campaign.condition): c for c in self.campaign.conditions()}

    @property
    def labels(self) -> list[str]:
        """Strategy labels, in the campaign's order."""
        return [e.label for e in self.campaign.strategies]


def polar_area(radii: np.ndarray) -> float:
    """Area of the polygon through :math:`r_k (\\cos\\theta_k, \\sin\\theta_k)` on n equally
    spaced directions, :math:`\\tfrac12 \\sin(2\\pi/n) \\sum_k r_k r_{k+1}` [unit²]."""
    n = len(radii)
    return 0.5 * math.sin(2.0 * math.pi / n) * float(np.dot(radii, np.roll(radii, -1)))


def area_ratio(radii: np.ndarray, reference: np.ndarray) -> float:
    r"""Area of the polar polygon of ``radii`` over that of ``reference`` (same directions):
    :math:`\sum_k r_k r_{k+1} / \sum_k R_k R_{k+1}` (the :func:`polar_area` ratio, defined for
    any n)."""
    return float(np.dot(radii, np.roll(radii, -1)) / np.dot(reference, np.roll(reference, -1)))


def _search(campaign: Campaign, lip_limit: float) -> Search:
    """The search of one direction whose LIP limit is ``lip_limit`` [N s]."""
    if campaign.search == "sweep":
        sweep = campaign.sweep
        return Sweep(sweep.step * lip_limit, sweep.upper * lip_limit, sweep.falls)
    bis = campaign.bisection
    return Chain(bis.upper * lip_limit, bis.tolerance, bis.max_runs)


def run_campaign(
    campaign: Campaign,
    out: Path,
    executor: Any,
    progress: Progress | None = None,
) -> CampaignOutcome:
    """Run (or resume) ``campaign`` with results in ``out`` (created) on ``executor``."""
    out.mkdir(parents=True, exist_ok=True)
    store = ResultStore(out)
    robot = load_robot(campaign.robot)
    n = campaign.directions
    thetas = np.array([direction_angle(k, n) for k in range(n)])
    conditions = {c.label(campaign.condition): c for c in campaign.conditions()}
    entries = {e.label: e for e in campaign.strategies}
    lip: dict[tuple[str, str], np.ndarray] = {}
    lip2: dict[tuple[str, str], np.ndarray] = {}
    cache: dict[tuple[Path, float], tuple[np.ndarray, np.ndarray]] = {}
    for label, entry in entries.items():
        path = campaign.preset_path(entry)
        for cname, condition in conditions.items():
            duration = condition.push_duration or campaign.push.duration
            if (path, duration) not in cache:
                problem = lip_problem(robot, load_scenario(path), duration)
                cache[(path, duration)] = (
                    capture_region(problem, thetas, 1),
                    capture_region(problem, thetas, 2),
                )
            lip[(label, cname)], lip2[(label, cname)] = cache[(path, duration)]
    chains = {
        (label, cname, k): _search(campaign, float(lip[(label, cname)][k]))
        for label in entries
        for cname in conditions
        for k in range(n)
    }
    specs: dict[tuple[ChainKey, float], RunSpec] = {}

    def make_spec(key: ChainKey, impulse: float) -> RunSpec:
        label, cname, k = key
        spec = build_spec(campaign, entries[label], conditions[cname], k, impulse)
        specs[(key, spec.impulse)] = spec
        return spec

    stats = run_chains(chains, make_spec, executor, store, progress)
    regions = {
        (label, cname): np.array([chains[(label, cname, k)].result for k in range(n)])
        for label in entries
        for cname in conditions
    }
    runs = [(spec, store.results[spec.key]) for spec in specs.values()]
    runs.sort(key=lambda r: (r[0].label, r[0].condition, r[0].direction, r[0].impulse))
    return CampaignOutcome(campaign, thetas, lip, lip2, regions, runs, stats)


def _stat(values: list[float], how: str) -> float:
    finite = [v for v in values if v is not None and math.isfinite(v)]
    if not finite:
        return math.nan
    return {"max": max, "min": min, "mean": lambda x: sum(x) / len(x)}[how](finite)


def summary_rows(outcome: CampaignOutcome) -> list[dict[str, Any]]:
    """One row per (condition, strategy): capture region and the runs' metrics.

    ``region_fraction``: area of the capture region's polar polygon over the LIP's (one step);
    ``region_fraction_2``: ... over the LIP's with up to two steps;
    ``J_min``, ``J_mean``: over the directions [N s]; ``survival``: share of the runs that
    stood; ``non_monotonic``: directions where a push stood although a smaller one fell (a
    sweep looks for them; a bisection, which assumes there are none, rarely sees one); the
    tracking, COP, torque, friction and step columns over the runs that stood
    (a falling robot's numbers say nothing about tracking); ``falls_beyond_reach``: the share
    of the falls in which a step was planned beyond reach (eq. 7's ICP outside the polygon
    the reachable step makes: the step box, not the control, stopped the recovery; NaN
    without a fall); tick times over all runs [µs].
    """
    rows = []
    for cname in outcome.conditions:
        for label in outcome.labels:
            region, lip = outcome.regions[(label, cname)], outcome.lip[(label, cname)]
            pairs = [(s, r) for s, r in outcome.runs if s.label == label and s.condition == cname]
            runs = [r for _, r in pairs]
            stood = [r for r in runs if r["stood"]]
            fell = [r for r in runs if not r["stood"]]
            beyond = sum(1 for r in fell if r["steps_beyond_reach"] > 0)
            by_direction: dict[int, list[tuple[float, bool]]] = {}
            for spec, result in pairs:
                by_direction.setdefault(spec.direction, []).append(
                    (spec.impulse, bool(result["stood"]))
                )
            non_monotonic = sum(1 for p in by_direction.values() if stood_after_a_fall(p))

            def col(name: str, how: str, pool: list[dict[str, Any]] = stood) -> float:
                return _stat([r[name] for r in pool], how)

            rows.append(
                {
                    "condition": cname,
                    "strategy": label,
                    "region_fraction": area_ratio(region, lip),
                    "region_fraction_2": area_ratio(region, outcome.lip2[(label, cname)]),
                    "J_min": float(region.min()),
                    "J_mean": float(region.mean()),
                    "J_lip_mean": float(lip.mean()),
                    "runs": len(runs),
                    "survival": len(stood) / len(runs) if runs else math.nan,
                    "non_monotonic": non_monotonic,
                    "icp_rms": col("icp_rms", "mean"),
                    "icp_peak": col("icp_peak", "max"),
                    "cop_margin_min": col("cop_margin_min", "min"),
                    "tau_peak": col("tau_peak", "max"),
                    "tau_rms": col("tau_rms", "mean"),
                    "friction_usage": col("friction_usage", "max"),
                    "steps_max": col("steps", "max"),
                    "falls_beyond_reach": beyond / len(fell) if fell else math.nan,
                    "tick_median_us": col("tick_median_us", "mean", runs),
                    "tick_max_us": col("tick_max_us", "max", runs),
                    "wall_mean": col("wall", "mean", runs),
                }
            )
    return rows
