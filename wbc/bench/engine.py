"""Solving every problem with every solver, settings group and start, and judging each answer.

One call is timed as qpbenchmark times it: ``qpsolvers.solve_problem`` alone, the problem
converted beforehand (to sparse matrices for the solvers that take only those), so the time
includes qpsolvers' wrapper but no conversion. A *warm* start passes the problem's ``x0`` (the
controller's previous accepted solution of the same workspace, :mod:`wbc.qp.recording`) as
``initvals``; qpsolvers gives it to the solvers that take a primal guess and ignores it for the
others (quadprog, for one), and a problem without ``x0`` (the first tick of a workspace) is
solved cold in the warm run too. Each answer is re-checked (:mod:`wbc.bench.checks`).

Work is split by problem over ``jobs`` processes (fork: the problems are inherited, not
pickled); each process solves one problem at a time, so with ``jobs`` ≤ the number of cores
the timings of one call are not shared with another of ours.
"""

from __future__ import annotations

import contextlib
import math
import multiprocessing
import os
import sys
import time
import warnings
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import qpsolvers
import scipy.sparse as spa

from wbc.bench.checks import Residuals, is_success, kkt_residuals
from wbc.bench.problems import BenchProblem
from wbc.bench.settings import BenchSetting

__all__ = ["STARTS", "BenchResult", "iterations_of", "run_benchmark", "solve_one"]

#: The two starts: from nothing, and from the previous tick's solution.
STARTS = ("cold", "warm")

_CHUNK = 8  # problems per task handed to a worker


@dataclass(frozen=True)
class BenchResult:
    """One (problem, solver, settings, start) run.

    Attributes:
        problem: the problem's name.
        solver: qpsolvers' name.
        settings: the settings group's name.
        start: ``cold`` or ``warm``.
        warm_started: a warm start was passed (False for ``cold``, and for ``warm`` without x0).
        runtime: the solver call [s].
        found: the solver reported a solution.
        primal_residual, dual_residual, duality_gap: re-checked (``inf`` when undefined).
        iterations: the solver's count, -1 where qpsolvers does not pass it on.
        objective: :math:`\\tfrac12 x^T P x + q^T x` (NaN without x).
        success: found and every residual within the settings' tolerances.
        error: the exception the solver raised, or "".
    """

    problem: str
    solver: str
    settings: str
    start: str
    warm_started: bool
    runtime: float
    found: bool
    primal_residual: float
    dual_residual: float
    duality_gap: float
    iterations: int
    objective: float
    success: bool
    error: str = ""


def iterations_of(solution: qpsolvers.Solution) -> int:
    """The iteration count qpsolvers passes on in ``extras`` (-1 when none)."""
    extras = solution.extras or {}
    info = extras.get("info")
    if info is not None and hasattr(info, "iter"):
        return int(info.iter)
    if "iterations" in extras:  # quadprog: (iterations, ...)
        return int(np.atleast_1d(extras["iterations"])[0])
    return -1


def _sparse(qp: qpsolvers.Problem) -> qpsolvers.Problem:
    def csc(M: Any) -> Any:
        return None if M is None else spa.csc_matrix(M)

    return qpsolvers.Problem(csc(qp.P), qp.q, csc(qp.G), qp.h, csc(qp.A), qp.b, qp.lb, qp.ub)


def solve_one(
    problem: BenchProblem, solver: str, setting: BenchSetting, start: str = "cold"
) -> BenchResult:
    """Solve ``problem`` once and judge the answer.

    Args:
        problem: the problem.
        solver: an installed qpsolvers name.
        setting: solver parameters and tolerances.
        start: ``cold`` or ``warm`` (from ``problem.x0`` when it has one).
    """
    qp = problem.qp()
    if solver in qpsolvers.sparse_solvers and solver not in qpsolvers.dense_solvers:
        qp = _sparse(qp)
    initvals = problem.x0 if start == "warm" else None
    kwargs = setting.kwargs(solver)
    error = ""
    t0 = time.perf_counter()
    try:
        solution = qpsolvers.solve_problem(qp, solver, initvals=initvals, **kwargs)
    except Exception as exc:  # any solver error is a failure of that run, not of the benchmark
        runtime = time.perf_counter() - t0
        solution, error = None, f"{type(exc).__name__}: {exc}".splitlines()[0][:200]
    else:
        runtime = time.perf_counter() - t0
    if solution is None or solution.x is None:
        residuals = Residuals(math.inf, math.inf, math.inf)
        found, objective, iterations = False, math.nan, -1
    else:
        x = np.asarray(solution.x, dtype=float)
        found = bool(solution.found)
        residuals = kkt_residuals(problem.arrays, x, solution.y, solution.z, solution.z_box)
        P, q = problem.arrays["P"], problem.arrays["q"]
        objective = float(0.5 * x @ P @ x + q @ x) if np.isfinite(x).all() else math.nan
        iterations = iterations_of(solution)
    return BenchResult(
        problem=problem.name,
        solver=solver,
        settings=setting.name,
        start=start,
        warm_started=initvals is not None,
        runtime=runtime,
        found=found,
        primal_residual=residuals.primal,
        dual_residual=residuals.dual,
        duality_gap=residuals.gap,
        iterations=iterations,
        objective=objective,
        success=is_success(found, residuals, setting),
        error=error,
    )


@contextlib.contextmanager
def _quiet() -> Iterator[None]:
    """Silence C-level stdout (OSQP's "Polishing not needed", HiGHS' banner) and warnings."""
    sys.stdout.flush()
    saved = os.dup(1)
    with open(os.devnull, "w") as devnull, warnings.catch_warnings():
        warnings.simplefilter("ignore")
        os.dup2(devnull.fileno(), 1)
        try:
            yield
        finally:
            sys.stdout.flush()
            os.dup2(saved, 1)
            os.close(saved)


# What a forked worker reads (set before the pool starts, inherited by the children).
_JOB: tuple[Sequence[BenchProblem], Sequence[str], Sequence[BenchSetting], Sequence[str]] | None
_JOB = None


def _solve_chunk(bounds: tuple[int, int]) -> list[BenchResult]:
    if _JOB is None:  # pragma: no cover - set before the pool forks
        raise RuntimeError("no benchmark job")
    problems, solvers, settings, starts = _JOB
    with _quiet():
        return [
            solve_one(problems[i], solver, setting, start)
            for i in range(*bounds)
            for solver in solvers
            for setting in settings
            for start in starts
        ]


def run_benchmark(
    problems: Sequence[BenchProblem],
    solvers: Sequence[str],
    settings: Sequence[BenchSetting],
    *,
    starts: Sequence[str] = STARTS,
    jobs: int = 1,
    on_progress: Callable[[int], None] | None = None,
) -> list[BenchResult]:
    """Every (problem, solver, settings, start), problem by problem.

    Args:
        problems: the test set.
        solvers: installed qpsolvers names.
        settings: settings groups.
        starts: a subset of :data:`STARTS`.
        jobs: worker processes (1: in this process).
        on_progress: called with the number of solver calls just done.

    Returns:
        The results, in (problem, solver, settings, start) order.
    """
    global _JOB
    per_problem = len(solvers) * len(settings) * len(starts)
    chunks = [(i, min(i + _CHUNK, len(problems))) for i in range(0, len(problems), _CHUNK)]
    _JOB = (problems, solvers, settings, starts)
    results: list[BenchResult] = []
    try:
        if jobs <= 1:
            for chunk in chunks:
                results.extend(_solve_chunk(chunk))
                if on_progress is not None:
                    on_progress((chunk[1] - chunk[0]) * per_problem)
        else:
            context = multiprocessing.get_context("fork")
            with context.Pool(jobs) as pool:
                for chunk, part in zip(chunks, pool.imap(_solve_chunk, chunks), strict=True):
                    results.extend(part)
                    if on_progress is not None:
                        on_progress((chunk[1] - chunk[0]) * per_problem)
    finally:
        _JOB = None
    return results
