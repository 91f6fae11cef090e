"""The benchmark's output folder: CSV of every run, qpbenchmark's Markdown report, plots.

- ``results.csv``: one row per (problem, solver, settings, start) with the problem's scenario,
  robot, strategy, phase, tick, time and level, and every metric.
- ``qpbenchmark_results.csv``: the same runs in qpbenchmark's results format (its columns; the
  warm-started runs as settings ``warm_<name>``), read back by ``qpbenchmark.Results``, from
  which ``qpbenchmark.Report`` writes ``report.md`` (solvers and versions, CPU, settings,
  results by settings and by metric); wbc's sections follow: absolute times (median / p95 /
  max), shifted geometric mean in µs, iterations, cost error, failures by phase, the figures.
- ``time_distribution.png``: solve times per solver (box plots), per settings and start.
- ``time_per_tick.png``: solve time along one scenario, each solver, phases shaded.
"""

from __future__ import annotations

import csv
import getpass
import math
from collections.abc import Mapping, Sequence
from dataclasses import asdict
from pathlib import Path

from wbc.bench.engine import BenchResult
from wbc.bench.problems import BenchProblem
from wbc.bench.summary import SHIFT_US, Summary, failures_by_phase, summarize
from wbc.qp.recording import PHASES

__all__ = ["write_csv", "write_report"]

_PHASE_COLOURS = {
    "quiet_stance": "#ffffff",
    "push": "#f4a582",
    "correction": "#fddbc7",
    "weight_shift": "#d1e5f0",
    "swing": "#92c5de",
    "landing": "#4393c3",
}


def write_csv(results: Sequence[BenchResult], problems: Sequence[BenchProblem], path: Path) -> Path:
    """Every run with its problem's metadata, one row each."""
    meta = {p.name: p for p in problems}
    fields = list(asdict(results[0]).keys()) if results else []
    extra = ["scenario", "robot", "strategy", "phase", "tick", "time", "level", "n"]
    with path.open("w", newline="", encoding="utf-8") as fh:
        writer = csv.writer(fh)
        writer.writerow([*fields[:1], *extra, *fields[1:]])
        for r in results:
            p = meta[r.problem]
            row = asdict(r)
            values = [p.scenario, p.robot, p.strategy, p.phase, p.tick, p.time, p.level, p.n]
            writer.writerow([row["problem"], *values, *(row[f] for f in fields[1:])])
    return path


def _qpbenchmark_csv(results: Sequence[BenchResult], path: Path) -> None:
    from wbc.bench.testset import WARM_PREFIX

    with path.open("w", newline="", encoding="utf-8") as fh:
        writer = csv.writer(fh)
        writer.writerow(
            [
                *("problem", "solver", "settings", "runtime", "found"),
                *("primal_residual", "dual_residual", "duality_gap"),
            ]
        )
        for r in results:
            settings = r.settings if r.start == "cold" else WARM_PREFIX + r.settings
            writer.writerow(
                [
                    *(r.problem, r.solver, settings, r.runtime, r.found),
                    *(r.primal_residual, r.dual_residual, r.duality_gap),
                ]
            )


def _fmt(value: float, scale: float = 1.0, digits: int = 1) -> str:
    return "-" if not math.isfinite(value) else f"{value * scale:.{digits}f}"


def _summary_table(summaries: Sequence[Summary]) -> str:
    lines = [
        "| solver | settings | start | success % | shgeom µs | median µs | p95 µs | max µs "
        "| iterations | median cost error |",
        "|---|---|---|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for s in summaries:
        err = "-" if not math.isfinite(s.median_cost_error) else f"{s.median_cost_error:.1e}"
        lines.append(
            f"| {s.solver} | {s.settings} | {s.start} | {s.success_rate:.1f} "
            f"| {_fmt(s.shgeom_time, 1e6)} | {_fmt(s.median_time, 1e6)} "
            f"| {_fmt(s.p95_time, 1e6)} | {_fmt(s.max_time, 1e6)} "
            f"| {_fmt(s.median_iterations, 1.0, 0)} | {err} |"
        )
    return "\n".join(lines)


def _phase_table(results: Sequence[BenchResult], problems: Sequence[BenchProblem]) -> str:
    phases = {p.name: p.phase for p in problems}
    counts = {ph: sum(1 for p in problems if p.phase == ph) for ph in PHASES}
    failures = failures_by_phase(results, phases)
    present = [ph for ph in PHASES if counts[ph]]
    head = "| solver | settings | start | " + " | ".join(f"{ph} ({counts[ph]})" for ph in present)
    lines = [head + " |", "|---|---|---|" + "---:|" * len(present)]
    for key in sorted(failures):
        row = failures[key]
        if not sum(row.values()):
            continue
        lines.append(
            "| "
            + " | ".join(key)
            + " | "
            + " | ".join(str(row.get(ph, 0)) for ph in present)
            + " |"
        )
    if len(lines) == 2:
        return "No run failed."
    return "\n".join(lines)


def _plots(
    results: Sequence[BenchResult], problems: Sequence[BenchProblem], out: Path
) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from wbc.bench.settings import SETTINGS

    solvers = sorted({r.solver for r in results})
    paths = []
    fig, axes = plt.subplots(2, 3, figsize=(15, 8), sharey=True, squeeze=False)
    for row, start in enumerate(("cold", "warm")):
        for col, settings in enumerate(SETTINGS):
            ax = axes[row][col]
            data = [
                [
                    r.runtime * 1e6
                    for r in results
                    if r.solver == s and r.settings == settings and r.start == start
                ]
                or [math.nan]
                for s in solvers
            ]
            ax.boxplot(data, whis=(5, 95), showfliers=True, flierprops={"markersize": 2})
            ax.set_xticks(range(1, len(solvers) + 1), solvers, rotation=45)
            ax.set_yscale("log")
            ax.set_title(f"{settings}, {start}")
            if col == 0:
                ax.set_ylabel("solve time [µs]")
    fig.suptitle("Solve time per solver (box: quartiles, whiskers: 5-95 %)")
    fig.tight_layout()
    paths.append(out / "time_distribution.png")
    fig.savefig(paths[-1], dpi=90)
    plt.close(fig)

    # Time along one scenario: the one with the most phases (a step), default settings, cold.
    by_scenario: dict[str, list[BenchProblem]] = {}
    for p in problems:
        by_scenario.setdefault(p.scenario, []).append(p)
    if by_scenario:
        name = max(by_scenario, key=lambda s: (len({p.phase for p in by_scenario[s]}), s))
        chosen = sorted(by_scenario[name], key=lambda p: (p.time, p.level))
        times = {p.name: p.time for p in chosen}
        fig, ax = plt.subplots(figsize=(13, 5))
        _shade_phases(ax, chosen)
        for s in solvers:
            pts = sorted(
                (times[r.problem], r.runtime * 1e6)
                for r in results
                if r.problem in times
                and r.solver == s
                and r.settings == "default"
                and r.start == "cold"
            )
            if pts:
                ax.plot([t for t, _ in pts], [v for _, v in pts], ".", ms=3, label=s)
        ax.set_yscale("log")
        ax.set_xlabel("time [s]")
        ax.set_ylabel("solve time [µs]")
        ax.set_title(f"{name}: solve time per recorded tick (default settings, cold)")
        ax.legend(ncol=4, fontsize=8, loc="upper right")
        fig.tight_layout()
        paths.append(out / "time_per_tick.png")
        fig.savefig(paths[-1], dpi=90)
        plt.close(fig)
    return paths


def _shade_phases(ax: object, chosen: Sequence[BenchProblem]) -> None:
    """Shade each run of equal phase labels (white: quiet stance)."""
    from matplotlib.patches import Patch

    spans: list[tuple[str, float, float]] = []
    for p in chosen:
        if spans and spans[-1][0] == p.phase:
            spans[-1] = (p.phase, spans[-1][1], p.time)
        else:
            spans.append((p.phase, p.time, p.time))
    seen = set()
    for phase, t0, t1 in spans:
        if phase != "quiet_stance":
            ax.axvspan(t0, max(t1, t0 + 1e-3), color=_PHASE_COLOURS[phase], alpha=0.6, lw=0)  # type: ignore[attr-defined]
            seen.add(phase)
    handles = [Patch(color=_PHASE_COLOURS[ph], label=ph) for ph in PHASES if ph in seen]
    if handles:
        ax.figure.legend(handles=handles, loc="upper left", fontsize=8)  # type: ignore[attr-defined]


def write_report(
    results: Sequence[BenchResult],
    problems: Sequence[BenchProblem],
    out: Path,
    *,
    solvers: Sequence[str],
    time_limits: Mapping[str, float],
    description: str,
    wall_time: float,
) -> Path:
    """Write ``results.csv``, qpbenchmark's results and report, wbc's sections and the figures.

    Returns:
        The report (``report.md``).

    Raises:
        ImportError: qpbenchmark is not installed.
    """
    import qpbenchmark

    from wbc.bench.testset import WbcTestSet

    write_csv(results, problems, out / "results.csv")
    qpb_csv = out / "qpbenchmark_results.csv"
    _qpbenchmark_csv(results, qpb_csv)
    warm = any(r.start == "warm" for r in results)
    test_set = WbcTestSet(problems, solvers=solvers, description=description, warm=warm)
    qpbenchmark.logging.disable(qpbenchmark.logging.WARNING)
    qpb_results = qpbenchmark.Results(qpb_csv, test_set)
    md = out / "report.md"
    try:
        author = getpass.getuser()
    except (KeyError, OSError):
        author = "wbc"
    qpbenchmark.Report(author, qpb_results).write(str(md))
    summaries = summarize(results, time_limits)
    figures = _plots(results, problems, out)
    with md.open("a", encoding="utf-8") as fh:
        fh.write("## wbc: absolute figures\n\n")
        fh.write(
            "qpbenchmark's runtime column above uses a shift of 10 s, so on these "
            "sub-millisecond problems it reads ≈ 1.0 for every solver; the table below gives "
            f"the shifted geometric mean in µs (shift {SHIFT_US:g} µs, a failure counted at "
            "the time limit), the median / p95 / max of every call's time, the median "
            "iteration count (where qpsolvers reports it) and the median relative cost error "
            "|f - f*| / max(1, |f*|) of the successful runs against the best cost any "
            "successful run found on the problem. A warm start is the controller's previous "
            "solution of the same solver workspace, passed as qpsolvers' `initvals` "
            "(ignored by solvers without a primal warm start).\n\n"
        )
        fh.write(_summary_table(summaries) + "\n\n")
        fh.write("## wbc: failures by phase\n\n")
        fh.write(
            "Failed runs (not solved, or a residual above the settings' tolerance) per phase; "
            "the header gives each phase's number of problems.\n\n"
        )
        fh.write(_phase_table(results, problems) + "\n\n")
        fh.write("## wbc: figures\n\n")
        for path in figures:
            fh.write(f"![{path.stem}]({path.name})\n\n")
        fh.write(
            f"Benchmark wall time (solving only): {wall_time:.0f} s, {len(results)} solver calls.\n"
        )
    return md
