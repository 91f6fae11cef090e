"""Fault campaign: N randomised faulted episodes; crashes, hangs, silent resets, wrong outcomes.

``python benchmarks/fault_campaign.py --episodes 1000`` runs the episodes of
:mod:`wbc.sim.campaign` (solver failures injected, NaN or frozen joint readings, foot loads
dropped, feet lifted, torque commands dropped, pushes up to 2.5 times the capture limit, some
upward, some shorter than a physics step) in worker processes, and prints the outcome counts,
the four problem counts (all must be 0; exit status 1 otherwise, with the first examples) and
the median / p95 / max episode wall time.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections import Counter

import numpy as np

from wbc.sim.campaign import (
    ALL_PRESETS,
    EXO12_PRESETS,
    PROBLEM_CLASSES,
    SOLVER_MAX_ITER,
    EpisodeResult,
    run_campaign,
)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=1000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--duration", type=float, default=0.5, help="per episode [s]")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--timeout", type=float, default=60.0, help="hang bound [s]")
    parser.add_argument("--robots", choices=("exo12", "all"), default="all")
    parser.add_argument(
        "--solver-max-iter",
        default=str(SOLVER_MAX_ITER),
        help="controller.failure.max_iter for every preset ('none': the presets' own)",
    )
    args = parser.parse_args()
    presets = EXO12_PRESETS if args.robots == "exo12" else ALL_PRESETS
    max_iter = None if args.solver_max_iter == "none" else int(args.solver_max_iter)
    done = 0

    def progress(result: EpisodeResult) -> None:
        nonlocal done
        done += 1
        if result.problems:
            print(f"episode {result.index}: {result.outcome}: {result.problems}", flush=True)
        if done % 50 == 0:
            print(f"{done}/{args.episodes} episodes", flush=True)

    t0 = time.perf_counter()
    report = run_campaign(
        args.episodes,
        seed=args.seed,
        presets=presets,
        duration=args.duration,
        workers=args.workers,
        solver_max_iter=max_iter,
        timeout=args.timeout,
        progress=progress,
    )
    wall = time.perf_counter() - t0
    times = report.episode_times()
    faults = Counter(kind for r in report.results for kind in set(r.faults))
    print(
        f"\n{len(report.results)} episodes ({args.duration:g} s each, seed {args.seed}, "
        f"{len(presets)} presets, solver max_iter {max_iter}, {args.workers} workers) in "
        f"{wall:.0f} s"
    )
    print("outcomes      " + ", ".join(f"{k} {v}" for k, v in sorted(report.outcomes().items())))
    print("faults        " + ", ".join(f"{k} {v}" for k, v in sorted(faults.items())))
    pushes = sum(r.impulse_requested > 0 for r in report.results)
    print(f"pushed        {pushes} episodes")
    print("problems      " + ", ".join(f"{p} {report.count(p)}" for p in PROBLEM_CLASSES))
    if len(times):
        print(
            f"episode time  median {np.median(times):.2f} s, p95 {np.percentile(times, 95):.2f} s, "
            f"max {times.max():.2f} s (wall, per episode)"
        )
    if not report.clean:
        for result in report.results:
            for problem, text in result.problems:
                print(f"  episode {result.index} ({result.preset}): {problem}: {text}")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
