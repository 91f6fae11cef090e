"""Benchmark settings: solver parameters and the tolerances a solution is validated with.

The three settings are qpbenchmark's (``qpbenchmark.TestSet.define_tolerances`` and
``define_solver_settings``): ``default`` (each solver's own defaults, validated at 1.0 on
primal residual, dual residual and duality gap), ``low_accuracy`` (``eps_abs = 1e-3``, validated
at 1e-3) and ``high_accuracy`` (``eps_abs = 1e-9``, validated at 1e-9), each with a time limit
for the solvers that take one. :func:`qpbenchmark_settings` reads them from qpbenchmark itself;
a :class:`BenchSetting` can also be made by hand (the tests do, without qpbenchmark).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

__all__ = ["RUNTIME_LIMIT", "SETTINGS", "BenchSetting", "qpbenchmark_settings"]

#: The settings a benchmark runs, qpbenchmark's names.
SETTINGS = ("default", "low_accuracy", "high_accuracy")

#: Time limit of a solver call [s]: given to the solvers that take one, and the time a failure
#: counts as in the shifted geometric mean (qpbenchmark's rule; its own default is 10 s, for
#: Maros-Meszaros problems up to 10^5 variables: ours have 12 to 42).
RUNTIME_LIMIT = 1.0


@dataclass(frozen=True)
class BenchSetting:
    """One settings group.

    Attributes:
        name: e.g. ``high_accuracy``.
        primal: largest primal residual accepted (strictly below) [units of the rows].
        dual: largest dual residual accepted [units of the cost gradient].
        gap: largest duality gap accepted [units of the cost].
        runtime: time limit [s].
        solver_kwargs: solver name → keyword settings for ``qpsolvers.solve_problem``.
    """

    name: str
    primal: float
    dual: float
    gap: float
    runtime: float = RUNTIME_LIMIT
    solver_kwargs: Mapping[str, Mapping[str, Any]] = field(default_factory=dict)

    def kwargs(self, solver: str) -> dict[str, Any]:
        """The keyword settings of ``solver`` (empty: its defaults)."""
        return dict(self.solver_kwargs.get(solver, {}))


def qpbenchmark_settings(
    names: tuple[str, ...] = SETTINGS, runtime: float = RUNTIME_LIMIT
) -> list[BenchSetting]:
    """qpbenchmark's settings ``names``, with time limit ``runtime`` [s].

    Raises:
        ImportError: qpbenchmark is not installed.
    """
    from wbc.bench.testset import settings_test_set

    test_set = settings_test_set(runtime)
    out = []
    for name in names:
        tol = test_set.tolerances[name]
        params = test_set.solver_settings[name]
        kwargs = {solver: dict(params[solver]) for solver in params.solvers}
        out.append(BenchSetting(name, tol.primal, tol.dual, tol.gap, tol.runtime, kwargs))
    return out
