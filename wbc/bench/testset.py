"""The benchmark's problems as a ``qpbenchmark.TestSet`` (needs the optional qpbenchmark).

qpbenchmark's :class:`~qpbenchmark.Report` reads a test set's title, description, solvers,
settings and tolerances; :class:`WbcTestSet` gives it ours: the problems in memory, the three
settings of :data:`wbc.bench.settings.SETTINGS` with the time limit
:data:`~wbc.bench.settings.RUNTIME_LIMIT`, and, for the warm-started runs, a copy of each
settings group named ``warm_<name>`` (the same solver parameters and tolerances).
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence

import qpbenchmark

from wbc.bench.problems import BenchProblem
from wbc.bench.settings import RUNTIME_LIMIT, SETTINGS

__all__ = ["WARM_PREFIX", "WbcTestSet", "settings_test_set"]

#: Prefix of the settings names of the warm-started runs in qpbenchmark's tables.
WARM_PREFIX = "warm_"


class WbcTestSet(qpbenchmark.TestSet):
    """wbc's recorded QPs for qpbenchmark's results and report.

    Args:
        problems: the problems (may be empty: settings only).
        solvers: the solvers benchmarked (None: every installed one qpbenchmark knows).
        runtime: time limit [s].
        description: the report's description paragraph.
        warm: add the ``warm_<name>`` settings groups.
    """

    def __init__(
        self,
        problems: Sequence[BenchProblem] = (),
        *,
        solvers: Sequence[str] | None = None,
        runtime: float = RUNTIME_LIMIT,
        description: str = "",
        warm: bool = False,
    ) -> None:
        self._problems = list(problems)
        self._runtime = runtime
        self._description = description
        super().__init__()
        # qpbenchmark's four groups less mid_accuracy (the three)
        self.tolerances = {name: self.tolerances[name] for name in SETTINGS}
        self.solver_settings = {name: self.solver_settings[name] for name in SETTINGS}
        if solvers is not None:
            self.solvers = set(solvers)
        if warm:
            for name in SETTINGS:
                self.tolerances[WARM_PREFIX + name] = self.tolerances[name]
                self.solver_settings[WARM_PREFIX + name] = self.solver_settings[name]

    @property
    def title(self) -> str:
        return "wbc balance-control QPs"

    @property
    def description(self) -> str:
        return self._description

    @property
    def sparse_only(self) -> bool:
        return False

    def define_tolerances(self, runtime: float = RUNTIME_LIMIT) -> None:
        super().define_tolerances(runtime=self._runtime)

    def __iter__(self) -> Iterator[qpbenchmark.Problem]:
        for p in self._problems:
            qp = p.qp()
            yield qpbenchmark.Problem(qp.P, qp.q, qp.G, qp.h, qp.A, qp.b, qp.lb, qp.ub, p.name)


def settings_test_set(runtime: float = RUNTIME_LIMIT) -> WbcTestSet:
    """A problem-less test set, for its settings and tolerances."""
    return WbcTestSet((), runtime=runtime)
