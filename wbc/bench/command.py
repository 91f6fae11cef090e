"""``wbc bench``: record (or read) the controller's QPs, solve them with every solver, report.

::

    wbc bench [RECORDING.npz ...] [--quick] [--out DIR] [--solvers a,b] [--jobs N] [--every N]

Without files the default test set is recorded (:mod:`wbc.bench.default_set`). Every problem
is solved by every solver at qpbenchmark's default, low and high accuracy, cold and warm
(:mod:`wbc.bench.engine`); the folder it prints gets ``report.md``, ``results.csv``, the figures,
the recordings and the test set for qpbenchmark (``qpbenchmark_set/``). Bad arguments, a
non-empty ``--out`` folder or an unreadable file: one line ``wbc: error: ...``, exit 2.
"""

from __future__ import annotations

import argparse
import time
from datetime import datetime
from pathlib import Path

from wbc.exceptions import ConfigError, WbcError

__all__ = ["add_arguments", "default_out_dir", "run_command"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The ``bench`` subcommand's arguments."""
    parser.add_argument(
        "recordings",
        nargs="*",
        metavar="RECORDING.npz",
        help="QP recordings (wbc run --record-qps); default: record the presets",
    )
    parser.add_argument("--quick", action="store_true", help="a small set (under 2 minutes)")
    parser.add_argument("--out", metavar="DIR", help="output folder (new or empty)")
    parser.add_argument("--solvers", metavar="A,B", help="solvers (default: every installed)")
    parser.add_argument("--jobs", type=int, default=2, metavar="N", help="processes (default 2)")
    parser.add_argument(
        "--every", type=int, default=1, metavar="N", help="keep every N-th recorded problem"
    )


def default_out_dir(quick: bool, root: Path = Path("bench")) -> Path:
    """A fresh ``bench/<YYYYmmdd-HHMMSS>[-quick]`` (suffixed if it exists)."""
    stamp = datetime.now().strftime("%Y%m%d-%H%M%S") + ("-quick" if quick else "")
    out, k = root / stamp, 1
    while out.exists():
        out, k = root / f"{stamp}-{k}", k + 1
    return out


def _solvers(spec: str | None) -> list[str]:
    import qpsolvers
    from qpbenchmark.solver_settings import SolverSettings

    usable = [s for s in qpsolvers.available_solvers if SolverSettings.is_implemented(s)]
    if spec is None:
        return sorted(usable)
    names = [s.strip() for s in spec.split(",") if s.strip()]
    unknown = [s for s in names if s not in usable]
    if unknown or not names:
        raise ConfigError(
            f"--solvers: {', '.join(unknown) or spec!r} not installed or unknown to qpbenchmark;"
            f" installed solvers are: {', '.join(sorted(usable))}"
        )
    return names


def run_command(args: argparse.Namespace) -> int:
    """Run ``wbc bench``; returns the exit status.

    Raises:
        ConfigError: bad arguments, a non-empty ``--out``, an unreadable recording, or
            qpbenchmark missing.
    """
    if args.jobs < 1 or args.every < 1:
        raise ConfigError(f"--jobs and --every must be >= 1, got {args.jobs}, {args.every}")
    for path in args.recordings:
        if not Path(path).is_file():
            raise ConfigError(f"{path}: no such recording")
    if args.out:
        out = Path(args.out)
        if out.exists() and (not out.is_dir() or any(out.iterdir())):
            raise ConfigError(f"--out {out}: exists and is not an empty folder; give a new one")
    else:
        out = default_out_dir(args.quick)
    try:
        import qpbenchmark  # noqa: F401
    except ImportError:
        raise ConfigError(
            "wbc bench needs the optional qpbenchmark package: "
            "python3 -m pip install -e '.[solvers]'"
        ) from None
    from wbc.bench.default_set import record_default_set
    from wbc.bench.engine import STARTS, run_benchmark
    from wbc.bench.export import export_test_set
    from wbc.bench.problems import load_problems
    from wbc.bench.progress import Progress
    from wbc.bench.report import write_report
    from wbc.bench.settings import qpbenchmark_settings

    solvers = _solvers(args.solvers)
    out.mkdir(parents=True, exist_ok=True)
    print(f"wbc bench: output folder {out}", flush=True)
    t0 = time.perf_counter()
    if args.recordings:
        paths = [Path(p) for p in args.recordings]
        description = "QPs read from " + ", ".join(p.name for p in paths) + "."
    else:
        print("recording the presets (wrench_qp, wbc_qp on exo12, talos_legs) ...", flush=True)
        runs = record_default_set(out, quick=args.quick, jobs=args.jobs)
        for run in runs:
            print(f"  {run.scenario:<22} {run.problems:5d} QPs   {run.outcome.split(None, 1)[1]}")
        paths = [run.path for run in runs]
        description = (
            "QPs recorded from wbc's presets tasks/{exo12,talos_legs}_{wrench_qp,wbc_qp}.yaml "
            "(closed loop in MuJoCo: quiet stance, three pushes, a step on exo12)"
            + (", first 1.5 s only (--quick)." if args.quick else ".")
        )
    try:
        problems = load_problems(paths, every=args.every)
    except WbcError as e:
        raise ConfigError(str(e)) from e
    if not problems:
        raise ConfigError("the recordings hold no QP")
    record_time = time.perf_counter() - t0
    export_test_set(problems, out / "qpbenchmark_set")
    settings = qpbenchmark_settings()
    total = len(problems) * len(solvers) * len(settings) * len(STARTS)
    print(
        f"{len(problems)} problems x {len(solvers)} solvers ({', '.join(solvers)}) x "
        f"{len(settings)} settings x cold/warm = {total} solver calls",
        flush=True,
    )
    t1 = time.perf_counter()
    with Progress(total, "solving") as bar:
        results = run_benchmark(problems, solvers, settings, jobs=args.jobs, on_progress=bar.update)
    solve_time = time.perf_counter() - t1
    report = write_report(
        results,
        problems,
        out,
        solvers=solvers,
        time_limits={s.name: s.runtime for s in settings},
        description=description,
        wall_time=solve_time,
    )
    total_time = time.perf_counter() - t0
    from wbc.bench.summary import success_rates

    rates = success_rates(results)
    print("success rate % (cold)   default  low_accuracy  high_accuracy")
    for solver in solvers:
        cells = [rates[(solver, s.name, "cold")] for s in settings]
        print(f"  {solver:<20} " + "  ".join(f"{c:12.1f}" for c in cells))
    print(f"report        {report}")
    print(f"results       {out / 'results.csv'}")
    print(f"qpbenchmark   {out / 'qpbenchmark_set'} (run with qpbenchmark alone)")
    print(
        f"time          {total_time:.0f} s ({record_time:.0f} s recording and loading, "
        f"{solve_time:.0f} s solving)"
    )
    return 0
