"""The QP strategies on persistent solver backends: what the failure policy relies on.

* one backend per QP shape, kept across ticks and contact phases, warm-started from the second
  tick; ``reset_warm_start()`` makes the next solve cold (weighted, every strict level,
  wrench_qp);
* ``max_iter`` / ``time_limit`` reach the backends (None: the solver's own limits);
* a QP with no accepted solution raises InfeasibleProblem with the solver's status, and the
  rejected record is the strategy's ``last_solution``;
* the results carry per-stage timings (tasks, assemble, solve; wrench_qp also torques);
* a warm-started, persistent solve gives the torques of a cold, fresh one.
"""

from __future__ import annotations

import numpy as np
import pytest
import qpsolvers
from qp_states import make_inputs

from wbc.config.strategies import WbcQpConfig
from wbc.distribution.wbc_qp import WbcQp, build_wbc_qp
from wbc.distribution.wrench_qp import WrenchQp
from wbc.exceptions import InfeasibleProblem
from wbc.qp.backends import PERSISTENT_SOLVERS
from wbc.qp.solve import Solution

PERSISTENT = [s for s in PERSISTENT_SOLVERS if s in qpsolvers.available_solvers]
EXACT = "daqp" if "daqp" in qpsolvers.available_solvers else "quadprog"


def _wbc_qp(solver: str, priority: str = "weighted", **limits: object) -> tuple[WbcQp, tuple]:
    inputs = make_inputs("exo12", single_support=False)
    config = WbcQpConfig(solver=solver, priority=priority)  # type: ignore[arg-type]
    strategy = build_wbc_qp(config, inputs.model, inputs.q_ref, **limits)  # type: ignore[arg-type]
    return strategy, (inputs.model, inputs.balance, inputs.contacts)


@pytest.mark.parametrize("solver", PERSISTENT)
def test_weighted_backend_is_kept_warm_and_reset(solver: str) -> None:
    strategy, args = _wbc_qp(solver)
    first = strategy.compute(*args)
    backend = strategy.formulation.backend
    assert isinstance(strategy.last_solution, Solution) and not strategy.last_solution.warm_started
    second = strategy.compute(*args)
    assert strategy.formulation.backend is backend  # one backend, created once
    assert strategy.last_solution.warm_started  # type: ignore[union-attr]
    np.testing.assert_allclose(second.tau, first.tau, atol=1e-6)
    strategy.reset_warm_start()
    third = strategy.compute(*args)
    assert not strategy.last_solution.warm_started  # type: ignore[union-attr]
    np.testing.assert_allclose(third.tau, first.tau, atol=1e-6)


def test_one_backend_across_contact_phases() -> None:
    double, single = make_inputs("exo12", False), make_inputs("exo12", True)
    strategy = build_wbc_qp(WbcQpConfig(solver=EXACT), double.model, double.q_ref)
    strategy.compute(double.model, double.balance, double.contacts)
    backend = strategy.formulation.backend
    for inputs in (single, double, single):
        fresh = build_wbc_qp(WbcQpConfig(solver=EXACT), inputs.model, inputs.q_ref)
        expected = fresh.compute(inputs.model, inputs.balance, inputs.contacts).tau
        tau = strategy.compute(inputs.model, inputs.balance, inputs.contacts).tau
        assert strategy.formulation.backend is backend
        np.testing.assert_allclose(tau, expected, atol=1e-8)


@pytest.mark.parametrize("solver", PERSISTENT)
def test_strict_levels_are_warm_started_and_reset(solver: str) -> None:
    strategy, args = _wbc_qp(solver, "strict")
    strategy.compute(*args)
    strategy.compute(*args)
    levels = [s for s in strategy.last_solution.levels if s is not None]  # type: ignore[union-attr]
    hierarchy = strategy.formulation.level_backends
    assert hierarchy is not None and len(hierarchy.backends) == len(levels)
    # ProxQP's primal warm start would be a point in the last tick's null-space basis: cold
    assert hierarchy.warm_start is (solver != "proxqp")
    assert levels and all(s.warm_started is hierarchy.warm_start for s in levels)
    strategy.reset_warm_start()
    strategy.compute(*args)
    levels = [s for s in strategy.last_solution.levels if s is not None]  # type: ignore[union-attr]
    assert not any(s.warm_started for s in levels)


def test_limits_reach_the_backends() -> None:
    strategy, args = _wbc_qp(EXACT, max_iter=50, time_limit=0.01)
    strategy.compute(*args)
    assert strategy.max_iter == 50 and strategy.time_limit == 0.01
    backend = strategy.formulation.backend
    assert backend is not None and (backend.max_iter, backend.time_limit) == (50, 0.01)
    default, args = _wbc_qp(EXACT)
    default.compute(*args)
    backend = default.formulation.backend
    assert backend is not None and (backend.max_iter, backend.time_limit) == (None, None)
    strict, args = _wbc_qp(EXACT, "strict", max_iter=40)
    strict.compute(*args)
    hierarchy = strict.formulation.level_backends
    assert hierarchy is not None and all(b.max_iter == 40 for b in hierarchy.backends)
    # set on an existing strategy: WbcQp's own keyword arguments
    glue = WbcQp(
        strict.formulation,
        com=strict.com,
        cop=strict.cop,
        wrench_regularization=strict.wrench_regularization,
        cone=strict.cone,
        time_limit=0.02,
    )
    assert (glue.max_iter, glue.time_limit) == (40, 0.02)
    inputs = make_inputs("exo12", single_support=False)
    wrench = WrenchQp(inputs.model, solver=EXACT, max_iter=30, time_limit=0.005)
    assert (wrench.backend.max_iter, wrench.backend.time_limit) == (30, 0.005)


@pytest.mark.skipif("proxqp" not in qpsolvers.available_solvers, reason="needs ProxQP")
@pytest.mark.parametrize("priority", ["weighted", "strict"])
def test_a_failed_solve_raises_with_the_solver_status(priority: str) -> None:
    strategy, args = _wbc_qp("proxqp", priority, max_iter=1)
    with pytest.raises(InfeasibleProblem, match="not solved by proxqp: PROXQP_MAX_ITER_REACHED"):
        strategy.compute(*args)
    if priority == "weighted":
        assert strategy.last_solution is not None and not strategy.last_solution.found
    inputs = make_inputs("exo12", single_support=True)
    wrench = WrenchQp(inputs.model, solver="proxqp", max_iter=1)
    with pytest.raises(InfeasibleProblem, match="PROXQP_MAX_ITER_REACHED"):
        wrench.compute(inputs.model, inputs.balance, inputs.contacts)
    assert wrench.last_solution is not None and not wrench.last_solution.found


@pytest.mark.parametrize("solver", PERSISTENT)
def test_wrench_qp_backend_is_kept_warm_and_reset(solver: str) -> None:
    inputs = make_inputs("talos_legs", single_support=False)
    args = (inputs.model, inputs.balance, inputs.contacts)
    strategy = WrenchQp(inputs.model, solver=solver)
    first = strategy.compute(*args)
    backend = strategy.backend
    strategy.compute(*args)
    assert strategy.backend is backend and strategy.last_solution is not None
    assert strategy.last_solution.warm_started
    strategy.reset_warm_start()
    third = strategy.compute(*args)
    assert not strategy.last_solution.warm_started
    np.testing.assert_allclose(third.wrench_feet_world, first.wrench_feet_world, atol=1e-4)


@pytest.mark.parametrize("priority", ["weighted", "strict"])
def test_results_carry_stage_timings(priority: str) -> None:
    strategy, args = _wbc_qp(EXACT, priority)
    timings = strategy.compute(*args).timings
    assert set(timings) == {"tasks", "assemble", "solve", "solver_call"}
    assert all(0.0 <= t < 1.0 for t in timings.values())
    assert timings["solver_call"] <= timings["solve"]  # the solver's own call is part of the stage
    inputs = make_inputs("exo12", single_support=True)
    wrench = WrenchQp(inputs.model, solver=EXACT)
    timings = wrench.compute(inputs.model, inputs.balance, inputs.contacts).timings
    assert set(timings) == {"tasks", "assemble", "solve", "solver_call", "torques"}
    assert all(0.0 <= t < 1.0 for t in timings.values())
    assert timings["solver_call"] <= timings["solve"]
