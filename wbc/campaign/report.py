"""The campaign's report: capture-region plots, the summary table, every run as CSV.

In the output folder: ``capture_regions.png`` (nominal condition) and
``capture_regions_<condition>.png`` (one per robustness axis value): each strategy's region
(largest survived impulse per direction [N s]) with the ideal LIP's limits (one step: dashed,
two steps: dotted) as the outer curves,
and a cross at each push that stood although a smaller one in its direction fell;
``table.csv`` (:func:`wbc.campaign.compare.summary_rows`), ``runs.csv`` (every run: its
configuration and metrics) and ``report.md`` (the plots and the table).
"""

from __future__ import annotations

import csv
import math
import re
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from wbc.campaign.compare import CampaignOutcome, summary_rows
from wbc.campaign.sweep import stood_after_a_fall
from wbc.config.campaign import Campaign

__all__ = ["plot_regions", "write_report", "write_runs_csv", "write_table_csv"]

_TABLE_HEADER = (
    ("strategy", "strategy", "{}"),
    ("region_fraction", "region / LIP", "{:.0%}"),
    ("region_fraction_2", "region / LIP 2 steps", "{:.0%}"),
    ("J_min", "J min [N s]", "{:.1f}"),
    ("J_mean", "J mean [N s]", "{:.1f}"),
    ("survival", "runs stood", "{:.0%}"),
    ("non_monotonic", "stand–fall–stand dirs", "{:d}"),
    ("icp_rms", "ICP err RMS [cm]", "cm"),
    ("icp_peak", "ICP err peak [cm]", "cm"),
    ("cop_margin_min", "COP margin min [mm]", "mm"),
    ("tau_peak", "τ peak [N m]", "{:.0f}"),
    ("tau_rms", "τ RMS [N m]", "{:.1f}"),
    ("friction_usage", "f_t/(μ f_n) max", "{:.2f}"),
    ("steps_max", "steps max", "{:.0f}"),
    ("falls_beyond_reach", "falls after a step beyond reach", "{:.0%}"),
    ("tick_median_us", "tick median [µs]", "{:.0f}"),
)


def _slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9.=_-]+", "_", text).strip("_")


def _cell(value: Any, fmt: str) -> str:
    if isinstance(value, float) and not math.isfinite(value):
        return "–"
    if fmt == "cm":
        return f"{value * 100:.1f}"
    if fmt == "mm":
        return f"{value * 1000:.1f}"
    return fmt.format(value)


def plot_regions(outcome: CampaignOutcome, condition: str, path: Path) -> Path:
    """One polar plot: every strategy's capture region under ``condition``, the LIP's outside."""
    theta = np.append(outcome.thetas, outcome.thetas[0])
    fig = plt.figure(figsize=(6.4, 6.4))
    ax = fig.add_subplot(projection="polar")
    first = outcome.labels[0]
    lip = outcome.lip[(first, condition)]
    ax.plot(theta, np.append(lip, lip[0]), "k--", lw=1.5, label="ideal LIP (one step)")
    lip2 = outcome.lip2[(first, condition)]
    ax.plot(theta, np.append(lip2, lip2[0]), "k:", lw=1.2, label="ideal LIP (two steps)")
    for label in outcome.labels:
        region = outcome.regions[(label, condition)]
        (line,) = ax.plot(theta, np.append(region, region[0]), "o-", ms=3, label=label)
        probes: dict[int, list[tuple[float, bool]]] = {}
        for spec, result in outcome.runs:
            if spec.label == label and spec.condition == condition:
                probes.setdefault(spec.direction, []).append((spec.impulse, bool(result["stood"])))
        odd = [
            (outcome.thetas[k], impulse)
            for k, pairs in probes.items()
            for impulse in stood_after_a_fall(pairs)
        ]
        if odd:  # pushes that stood above a fall: survival not monotonic there
            ax.plot(*zip(*odd, strict=True), "x", ms=7, color=line.get_color())
    ax.set_title(f"{outcome.campaign.name}: largest survived impulse [N s]\n{condition}")
    ax.set_theta_zero_location("N")  # forward (+x) up
    ax.legend(loc="lower left", bbox_to_anchor=(-0.1, -0.12), fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def write_table_csv(rows: list[dict[str, Any]], path: Path) -> Path:
    """The summary table as CSV."""
    with path.open("w", newline="", encoding="utf-8") as out:
        writer = csv.DictWriter(out, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    return path


def write_runs_csv(outcome: CampaignOutcome, path: Path) -> Path:
    """Every run of the campaign: its key, strategy, condition, direction, impulse, metrics."""
    rows = []
    for spec, result in outcome.runs:
        rows.append(
            {
                "key": spec.key,
                "strategy": spec.label,
                "condition": spec.condition,
                "direction": spec.direction,
                "theta_deg": round(math.degrees(spec.theta), 6),
                "impulse": spec.impulse,
                **result,
            }
        )
    with path.open("w", newline="", encoding="utf-8") as out:
        fields = list(rows[0]) if rows else ["key"]
        writer = csv.DictWriter(out, fieldnames=fields)
        writer.writeheader()
        writer.writerows(rows)
    return path


def markdown_table(rows: list[dict[str, Any]], condition: str) -> str:
    """The rows of ``condition`` as a Markdown table."""
    lines = [
        "| " + " | ".join(title for _, title, _ in _TABLE_HEADER) + " |",
        "|" + "---|" * len(_TABLE_HEADER),
    ]
    for row in rows:
        if row["condition"] == condition:
            cells = [_cell(row[key], fmt) for key, _, fmt in _TABLE_HEADER]
            lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _timing_note(outcome: CampaignOutcome, condition: str, timing: str) -> str:
    """How the pushes of a ``push_timing`` condition came (primer, trigger, how often it held)."""
    primer = outcome.campaign.timing
    impulse = primer.correction if timing == "correction" else primer.step
    event = (
        "the first tick of the correction (ICP outside the stability zone)"
        if timing == "correction"
        else "the first tick of the step's swing"
    )
    runs = [r for s, r in outcome.runs if s.condition == condition]
    held = sum(1 for r in runs if r["push_trigger"] == timing)
    return (
        f"A primer push of {impulse:g} N s ({primer.duration:g} s, {primer.direction:g}° from "
        f"forward) comes first; the bisected push starts at {event}, which came in {held} of "
        f"{len(runs)} runs (the others: {primer.deadline:g} s after the primer's start). The "
        "dashed curve is the LIP limit from quiet stance, the reference of every condition."
    )


def _search_text(campaign: Campaign) -> str:
    """How the campaign searched, in words."""
    if campaign.search == "sweep":
        sweep = campaign.sweep
        return (
            f"by a sweep in steps of {sweep.step:.0%} of the LIP limit up to {sweep.upper:.0%} "
            f"of it (or {sweep.falls} falls in a row), which also shows whether survival is "
            "monotonic in the impulse"
        )
    return f"by bisection to {campaign.bisection.tolerance:.0%}"


def write_report(outcome: CampaignOutcome, out: Path, wall: float | None = None) -> list[Path]:
    """Plots, ``table.csv``, ``runs.csv`` and ``report.md`` in ``out``; the paths written."""
    rows = summary_rows(outcome)
    written = [write_table_csv(rows, out / "table.csv"), write_runs_csv(outcome, out / "runs.csv")]
    c = outcome.campaign
    push = c.push
    text = [
        f"# Campaign {c.name}: capture regions ({c.robot})",
        "",
        f"{len(outcome.labels)} strategies × {c.directions} directions, one push of "
        f"{push.duration:g} s on `{push.body}` at t = {push.start:g} s; in each direction the "
        f"largest impulse survived (back at rest within {c.recovery:g} s), {_search_text(c)}. "
        "The dashed curve is the ideal linear inverted pendulum's "
        "limit (same robot, stance and push duration; COP inside the soles; one step within "
        "the step planner's box and minimum step time), the dotted one the same with up to "
        "two steps; *region / LIP* is the area of each strategy's region over the LIP's "
        "(one step; *2 steps*: over the two-step one). Tracking, COP, torque, friction and "
        "step columns are over the runs that stood; *falls after a step beyond reach* is the "
        "share of the falls in which a step was planned whose eq. (7) ICP lies outside the "
        "polygon the step box allows (the box, not the control, ended the recovery); the tick "
        "time over all runs.",
        "",
        f"Runs: {len(outcome.runs)} ({outcome.stats.executed} run now, "
        f"{outcome.stats.reused} reused from an earlier start)"
        + (f", {wall:.0f} s wall." if wall is not None else "."),
        "",
    ]
    for condition in outcome.conditions:
        name = (
            "capture_regions.png"
            if condition == "nominal"
            else (f"capture_regions_{_slug(condition)}.png")
        )
        written.append(plot_regions(outcome, condition, out / name))
        text += [f"## {condition}", ""]
        timing = outcome.condition_records[condition].push_timing
        if timing != "quiet":
            text += [_timing_note(outcome, condition, timing), ""]
        text += [f"![capture regions, {condition}]({name})", ""]
        text += [markdown_table(rows, condition), ""]
    report = out / "report.md"
    report.write_text("\n".join(text), encoding="utf-8")
    written.append(report)
    return written
