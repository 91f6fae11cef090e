"""Per-tick QP solve time: persistent backends (warm, cold) against the old ``solve_qp`` path.

The sequence is the one ``tests/qp/test_qp_backends.py`` checks (``tests/qp/qp_sequences.py``):
by default the ``wbc_qp`` strategy's QPs recorded tick by tick over ``--seconds`` of exo12
balancing in MuJoCo under a 400 N forward push (double support, push, weight shift, swing;
42 variables, 30 equality and 34 inequality rows), or ``--sequence drifting`` (16 variables,
random data drifting smoothly, 81 active-set changes in 300 ticks). Per installed solver, one
call per tick, timed around the call (wall clock):

* ``warm``: ``backend.solve(problem)`` on one persistent backend (:mod:`wbc.qp.backends`);
* ``cold``: ``backend.solve(problem, warm_start=False)`` on one persistent backend (workspace
  kept, no warm start);
* ``solve_qp``: the stateless path, ``solve_qp(problem, solver, initvals=previous x)``, which
  ``InverseDynamicsFormulation.compute`` uses today.

Each solver runs ``--repeat`` passes over the sequence with fresh backends; at each tick the
three modes are called in a random order, so that they share the (noisy, shared) machine's
load. The first call of a pass (a backend's setup) is left out of the statistics and reported
as "1st call". Columns:
median / p95 / max of the call [µs], the median of the solver's own share
(``Solution.solve_time``), the median iterations, the ticks not found, and the largest
:math:`|x - x^*|_\\infty` against quadprog's exact optimum.

Run: ``python benchmarks/qp_backends.py [--sequence recorded|drifting] [--seconds 0.3]
[--repeat 5]``
"""

from __future__ import annotations

import argparse
import gc
import sys
import time
import warnings
from collections.abc import Callable
from pathlib import Path

import numpy as np
import qpsolvers
from _quiet import quiet_stdout

from wbc.qp.backends import make_backend
from wbc.qp.problem import QpProblem
from wbc.qp.solve import Solution, solve_qp

# The tests' sequences, so that the numbers are on the problems the tests check.
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "qp"))
from qp_sequences import drifting_sequence, record_closed_loop

SOLVERS = [s for s in ("daqp", "proxqp", "osqp", "quadprog") if s in qpsolvers.available_solvers]
MODES = ("warm", "cold", "solve_qp")


def _run(
    sequence: list[QpProblem], calls: dict[str, Callable[[int], Solution]], rng: np.random.Generator
) -> dict[str, tuple[list[float], list[Solution], float]]:
    """One pass: per tick, every mode's call in a random order (so that all modes see the same
    machine load); per mode the wall time of each call [s] but the first, the solutions, and the
    first call's time."""
    clock = time.perf_counter
    out: dict[str, tuple[list[float], list[Solution], float]] = {m: ([], [], 0.0) for m in calls}
    modes = list(calls)
    for k in range(len(sequence)):
        for i in rng.permutation(len(modes)):
            mode = modes[i]
            t0 = clock()
            sol = calls[mode](k)
            dt = clock() - t0
            times, solutions, _ = out[mode]
            if k == 0:
                out[mode] = (times, solutions, dt)
            else:
                times.append(dt)
            solutions.append(sol)
    return out


def _caller(mode: str, solver: str, sequence: list[QpProblem]) -> Callable[[int], Solution]:
    """One call per tick k: a fresh persistent backend (warm or cold), or the old path."""
    if mode == "solve_qp":
        last: list[np.ndarray | None] = [None]

        def old_path(k: int) -> Solution:
            sol = solve_qp(sequence[k], solver, initvals=last[0], raise_on_failure=False)
            last[0] = sol.x if sol.found else None
            return sol

        return old_path
    backend = make_backend(solver, sequence[0])
    warm = mode == "warm"
    return lambda k: backend.solve(sequence[k], warm_start=warm)


def _row(
    label: str,
    times: list[float],
    solutions: list[Solution],
    reference: list[np.ndarray],
    setup: list[float],
) -> str:
    """One line of the table: wall time [µs], solver time, iterations, misses, error, setup."""
    us = np.array(times) * 1e6
    inside = np.median([s.solve_time for s in solutions]) * 1e6
    iterations = [s.iterations for s in solutions if s.iterations is not None]
    its = f"{np.median(iterations):5.0f}" if iterations else "    -"
    missed = sum(not s.found for s in solutions)
    n_ref = len(reference)
    error = max(
        (
            float(np.abs(s.x - reference[k % n_ref]).max())
            for k, s in enumerate(solutions)
            if s.found
        ),
        default=np.nan,
    )
    return (
        f"{label:<22} {np.median(us):8.0f} {np.percentile(us, 95):8.0f} {us.max():8.0f} "
        f"{inside:9.0f} {its} {missed:6d} {error:9.1e} {np.median(setup) * 1e6:8.0f}"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sequence", choices=("recorded", "drifting"), default="recorded")
    parser.add_argument("--seconds", type=float, default=0.3, help="recorded time [s]")
    parser.add_argument("--repeat", type=int, default=5, help="passes per mode")
    args = parser.parse_args()
    if args.sequence == "recorded":
        sequence = record_closed_loop(args.seconds)
    else:
        sequence = drifting_sequence(round(args.seconds * 1000))
    reference = [solve_qp(p, "quadprog").x for p in sequence]
    # Move the recording's objects (MuJoCo, Pinocchio, the run's arrays) out of the collector's
    # reach: otherwise a full collection lands inside one timed call (40-60 ms, seen here).
    gc.collect()
    gc.freeze()
    p0 = sequence[0]
    print(
        f"{args.sequence} sequence: {len(sequence)} QPs, n={p0.n}, {p0.n_eq} equality and "
        f"{p0.n_ineq} inequality rows; {args.repeat} passes per mode; times in µs"
    )
    print(
        f"{'solver / mode':<22} {'median':>8} {'p95':>8} {'max':>8} {'in solver':>9} "
        f"{'iters':>5} {'missed':>6} {'max err':>9} {'1st call':>8}"
    )
    warnings.simplefilter("ignore", UserWarning)  # qpsolvers' OSQP status warnings
    rng = np.random.default_rng(0)
    for solver in SOLVERS:
        pooled: dict[str, tuple[list[float], list[Solution], list[float]]] = {
            mode: ([], [], []) for mode in MODES
        }
        with quiet_stdout():
            for _ in range(args.repeat):
                calls = {mode: _caller(mode, solver, sequence) for mode in MODES}
                for mode, (t, sols, first) in _run(sequence, calls, rng).items():
                    pooled[mode][0].extend(t)
                    pooled[mode][1].extend(sols)
                    pooled[mode][2].append(first)
        for mode, (times, solutions, setup) in pooled.items():
            print(_row(f"{solver} {mode}", times, solutions, reference, setup))


if __name__ == "__main__":
    main()
