"""Benchmark problems: recorded QPs with a name, their phase and a warm start."""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import qpsolvers

from wbc.qp.recording import PROBLEM_KEYS, RecordedQp, load_recording

__all__ = ["BenchProblem", "load_problems", "problems_from_records"]


@dataclass(frozen=True)
class BenchProblem:
    """One QP of the test set.

    Attributes:
        name: unique in the set (``<scenario>_t<tick>[_l<level>][_r<k>]``).
        arrays: ``P, q, G, h, A, b, lb, ub`` (qpsolvers' form; absent parts have 0 rows).
        x0: the warm start, the controller's previous accepted solution of the same solver
            workspace (n,), or None when it had none.
        scenario, strategy, robot: where it was recorded.
        phase: one of :data:`wbc.qp.recording.PHASES`.
        tick: control tick [-]; time: its time [s].
        level: strict-hierarchy level, -1 for a single QP.
        controller_solver: the solver the controller used.
        controller_x: the controller's solution (n,), NaN when it had none.
    """

    name: str
    arrays: Mapping[str, np.ndarray]
    x0: np.ndarray | None
    scenario: str
    strategy: str
    robot: str
    phase: str
    tick: int
    time: float
    level: int
    controller_solver: str
    controller_x: np.ndarray

    @property
    def n(self) -> int:
        """Number of variables."""
        return int(self.arrays["q"].shape[0])

    def qp(self) -> qpsolvers.Problem:
        """The problem for qpsolvers (absent parts as None), dense."""
        parts = {k: (v if v.shape[0] else None) for k, v in self.arrays.items()}
        return qpsolvers.Problem(*(parts[k] for k in PROBLEM_KEYS))


def problems_from_records(records: Iterable[RecordedQp], every: int = 1) -> list[BenchProblem]:
    """Benchmark problems from recorded QPs, keeping every ``every``-th of each recording."""
    out: list[BenchProblem] = []
    seen: dict[str, int] = {}
    for k, r in enumerate(records):
        if k % every:
            continue
        c = r.context
        name = f"{r.scenario}_t{c.tick:05d}" + (f"_l{r.level}" if r.level >= 0 else "")
        repeat = seen.get(name, 0)
        seen[name] = repeat + 1
        if repeat:
            name = f"{name}_r{repeat}"
        x0 = r.x_prev if np.isfinite(r.x_prev).all() else None
        out.append(
            BenchProblem(
                name=name,
                arrays=r.arrays,
                x0=x0,
                scenario=r.scenario,
                strategy=r.strategy,
                robot=r.robot,
                phase=c.phase,
                tick=c.tick,
                time=c.time,
                level=r.level,
                controller_solver=r.solver,
                controller_x=r.x,
            )
        )
    return out


def load_problems(paths: Sequence[str | Path], every: int = 1) -> list[BenchProblem]:
    """The problems of recorded files (``wbc run --record-qps``), names made unique across them.

    Raises:
        WbcError: a file is not a QP recording.
    """
    problems: list[BenchProblem] = []
    names: set[str] = set()
    for path in paths:
        for p in problems_from_records(load_recording(path), every):
            name, k = p.name, 1
            while name in names:
                name, k = f"{p.name}_f{k}", k + 1
            names.add(name)
            problems.append(p if name == p.name else replace(p, name=name))
    return problems
