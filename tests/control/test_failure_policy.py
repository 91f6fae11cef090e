"""The failure policy on exo12 in MuJoCo: accept, retry cold, hold, safe mode, stop.

Real runs of the real controller and strategies; failures are provoked the way they happen:

* an infeasible ``wbc_qp`` (torque limits at 1 % of the motors' and bounded joint
  accelerations: with free accelerations tiny torque limits are *feasible*, the QP lets the
  robot sink), from the YAML, and switched on in the middle of a run;
* a solver that raises :class:`~wbc.exceptions.SolverError` on some ticks;
* non-finite torques and an exception from ``alpha_split``, an error of the ICP layer;
* a measured state with a NaN (``Measurement`` refuses it, the runner hands it to the policy).

The log's ``fallback`` column and the summary's counts are compared with each other, and the
safe mode's torques with gravity compensation computed independently (a fresh Pinocchio data,
and MuJoCo's bias forces at zero velocity). ``daqp`` is the solver: it reports infeasibility at
once, where ProxQP without an iteration limit spends seconds per failing tick.
"""

from __future__ import annotations

import pickle
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
import pandas as pd
import pinocchio as pin
import pytest
import yaml

from wbc.config.failure import FailurePolicyParams
from wbc.config.scenario import Scenario
from wbc.control.balance_controller import BalanceController
from wbc.control.failure_policy import OUTCOMES, FailurePolicy, Outcome, compute_safe_torque
from wbc.distribution.strategy import StrategyResult
from wbc.exceptions import ControllerStopped, SolverError, WbcError
from wbc.model.measurement import Measurement
from wbc.sim.controllers import BalanceRun
from wbc.sim.runner import PreparedRun, RunSummary, prepare_run, run_prepared, run_scenario

WBC_QP = """\
robot: exo12
duration: {duration}
stance: {{width: 0.22, settle_time: 0.02}}
controller:
  type: balance
  strategy: {strategy}
  {solver}
  {constraints}
  failure: {failure}
"""

INFEASIBLE = (
    "constraints: {torque_limits: {scale: 0.01}, "
    "joint_acceleration_limits: {enabled: true, max: 1.0}}"
)


def scenario(
    *,
    duration: float = 0.1,
    strategy: str = "wbc_qp",
    constraints: str = "",
    failure: str = "{hold_ticks: 20, safe_mode_ticks: 30}",
) -> Scenario:
    solver = "solver: daqp" if strategy != "alpha_split" else ""
    text = WBC_QP.format(
        duration=duration,
        strategy=strategy,
        solver=solver,
        constraints=constraints,
        failure=failure,
    )
    return Scenario.model_validate({**yaml.safe_load(text), "name": "failure_policy"})


def controller_of(prepared: PreparedRun) -> BalanceController:
    assert isinstance(prepared.controller, BalanceRun)
    return prepared.controller.controller


def read_log(summary: RunSummary) -> pd.DataFrame:
    return pd.read_csv(summary.log_path)


def check_counts_match_the_log(summary: RunSummary, log: pd.DataFrame) -> None:
    """Every tick logged: the summary's counts are the ``fallback`` column's."""
    assert len(log) == summary.ticks
    logged = log["fallback"].value_counts().to_dict()
    assert set(logged) <= set(OUTCOMES)
    assert {name: logged.get(name, 0) for name in OUTCOMES} == dict(summary.fallback_counts)
    assert f"fallback      {', '.join(f'{n} {logged.get(n, 0)}' for n in OUTCOMES)} (ticks)" in (
        summary.lines()
    )


def runs_of(column: pd.Series) -> list[tuple[str, int]]:
    """Consecutive runs of equal values: [("accept", 50), ("hold", 20), ...]."""
    runs: list[tuple[str, int]] = []
    for value in column:
        if runs and runs[-1][0] == value:
            runs[-1] = (value, runs[-1][1] + 1)
        else:
            runs.append((value, 1))
    return runs


@dataclass
class Flaky:
    """Wraps a strategy's ``compute``: ``fail(t, attempt)`` says whether a call raises (or
    returns what it gives instead of the strategy's result)."""

    original: Callable[..., StrategyResult]
    fail: Callable[[float, int], Any]
    attempts: dict[float, int] = field(default_factory=dict)
    results: dict[float, StrategyResult] = field(default_factory=dict)

    def __call__(self, model: Any, balance: Any, contacts: Any) -> StrategyResult:
        t = round(float(balance.t), 9)
        attempt = self.attempts.get(t, 0)
        self.attempts[t] = attempt + 1
        failure = self.fail(t, attempt)
        if isinstance(failure, Exception):
            raise failure
        if failure is not None:
            return failure
        result = self.original(model, balance, contacts)
        self.results[t] = result
        return result


# --- (a) an infeasible QP -------------------------------------------------------------------------


def test_infeasible_qp_from_the_yaml_runs_safe_mode_then_stops(tmp_path: Path) -> None:
    """No valid command ever: no hold, 30 safe-mode ticks, a stop naming the torque limits."""
    summary = run_scenario(scenario(constraints=INFEASIBLE), tmp_path)
    log = read_log(summary)
    assert runs_of(log["fallback"]) == [("safe", 30), ("stop", 1)]
    check_counts_match_the_log(summary, log)
    assert summary.stopped is not None and summary.stop_time == pytest.approx(0.030)
    assert summary.stopped.startswith("stopped by the failure policy at t = 0.030 s: wbc_qp gave ")
    assert "(tick 31, phase double_support; 0 held, 30 in safe mode, no valid command" in (
        summary.stopped
    )
    assert "InfeasibleProblem" in summary.stopped and "daqp" in summary.stopped
    assert "likely at fault: controller.constraints.torque_limits.scale (left_knee needs" in (
        summary.stopped
    )
    assert f"outcome       {summary.stopped}" in summary.lines()
    assert not summary.fell
    # The stopping tick applied nothing: its torques and contacts are NaN, its state is not.
    last = log.iloc[-1]
    assert np.isnan(last["tau_left_knee"]) and np.isnan(last["fz_left"])
    assert np.isfinite(last["com_z"]) and last["t"] == pytest.approx(0.030)
    assert log["alpha_0"].isna().all()  # no strategy result was applied


def test_infeasible_qp_mid_run_retries_holds_then_safe_mode_then_stops(tmp_path: Path) -> None:
    """Feasible until t = 0.05 s, then 1 % torque limits and 1 rad/s² accelerations: every
    tick after fails, the cold retry too; 20 holds of the last valid torques, 30 safe ticks."""
    prepared = prepare_run(scenario(duration=0.2))
    strategy = controller_of(prepared).strategy
    switched: list[float] = []
    original = strategy.compute

    def compute(model: Any, balance: Any, contacts: Any) -> StrategyResult:
        if balance.t >= 0.05 - 1e-9 and not switched:
            strategy.formulation.set_torque_limits(scale=0.01)  # type: ignore[attr-defined]
            strategy.formulation.set_joint_acceleration_limits(limit=1.0)  # type: ignore[attr-defined]
            switched.append(balance.t)
        return original(model, balance, contacts)

    resets: list[int] = []
    strategy.compute = compute  # type: ignore[method-assign]
    strategy.reset_warm_start = lambda: resets.append(1)  # type: ignore[attr-defined]
    summary = run_prepared(scenario(duration=0.2), prepared, tmp_path)
    log = read_log(summary)
    assert runs_of(log["fallback"]) == [("accept", 50), ("hold", 20), ("safe", 30), ("stop", 1)]
    check_counts_match_the_log(summary, log)
    assert len(resets) == 51  # a cold retry on every failing tick
    assert summary.stopped is not None
    assert "wbc_qp gave no valid torques for 51 ticks since t = 0.050 s" in summary.stopped
    assert "(tick 101, phase double_support; 20 held, 30 in safe mode)" in summary.stopped
    taus = log[[c for c in log.columns if c.startswith("tau_") and "applied" not in c]]
    held = taus.iloc[50:70].to_numpy()
    assert np.array_equal(held, np.repeat(taus.iloc[[49]].to_numpy(), 20, axis=0))  # exact
    assert not np.allclose(taus.iloc[70].to_numpy(), taus.iloc[49].to_numpy())  # safe mode


def test_stop_while_settling_says_so(tmp_path: Path) -> None:
    with pytest.raises(ControllerStopped) as info:  # in tmp_path, not the checkout's runs/
        run_scenario(scenario(constraints=INFEASIBLE, failure="{safe_mode_ticks: 5}"), tmp_path)
    message = str(info.value)
    assert message.startswith("stopped by the failure policy at t = 0.005 s: while settling")
    assert info.value.key == "controller.constraints.torque_limits.scale"
    assert info.value.counts["safe"] == 5 and info.value.counts["stop"] == 1


def test_stop_while_settling_keeps_the_settling_log(tmp_path: Path) -> None:
    """Settling is logged too: the five safe-mode ticks before the stop are in settle.csv, and
    the message says so (the stopping tick applied nothing, so it has no row)."""
    out = tmp_path / "out"
    with pytest.raises(ControllerStopped) as info:
        run_scenario(scenario(constraints=INFEASIBLE, failure="{safe_mode_ticks: 5}"), out)
    settle = out / "settle.csv"
    rows = pd.read_csv(settle)
    assert list(rows["fallback"]) == ["safe"] * 5
    assert rows["t"].to_numpy() == pytest.approx(0.001 * np.arange(1, 6))
    # the stance is placed just above the ground: the soles carry load from the second tick on
    assert np.all(rows["fz_left"].iloc[1:] > 0.0) and np.all(rows["fz_right"].iloc[1:] > 0.0)
    assert f"{settle} keeps the 5 settling rows recorded" in str(info.value)
    assert not (out / "log.csv").exists()  # the run itself never started


def test_no_hold_and_no_safe_mode_stops_at_the_first_failure() -> None:
    prepared = prepare_run(scenario(duration=0.05))
    controller = controller_of(prepared)
    controller.policy = FailurePolicy(FailurePolicyParams(hold_ticks=0, safe_mode_ticks=0))
    controller.strategy.compute = Flaky(  # type: ignore[method-assign]
        controller.strategy.compute, lambda t, k: SolverError("daqp failed") if t >= 0.01 else None
    )
    plant = prepared.plant
    with pytest.raises(ControllerStopped) as info:
        for _ in range(50):
            plant.step(controller.compute(plant.measure()))
    error = info.value
    assert error.t == pytest.approx(0.01) and error.tick == 11
    assert error.phase == "double_support" and error.level is None
    assert error.status == "SolverError: daqp failed"
    assert error.key is None  # a policy built without the strategy's record names no key
    assert error.counts == {"accept": 10, "retry": 0, "hold": 0, "safe": 0, "stop": 1}
    assert isinstance(error.__cause__, SolverError)


# --- (b) a solver exception -----------------------------------------------------------------------


def _drive(prepared: PreparedRun, ticks: int) -> tuple[list[str], list[np.ndarray]]:
    controller, plant = controller_of(prepared), prepared.plant
    outcomes, taus = [], []
    for _ in range(ticks):
        tau = controller.compute(plant.measure())
        outcomes.append(str(controller.last_outcome))
        taus.append(tau.copy())
        plant.step(tau)
    return outcomes, taus


def test_solver_error_is_held_then_accepted_again() -> None:
    """SolverError on ticks 20-24 (every attempt): 5 holds of tick 19's torques, then accept;
    every accepted tick's torques are exactly the strategy's."""
    prepared = prepare_run(scenario(duration=0.05))
    strategy = controller_of(prepared).strategy

    def fail(t: float, attempt: int) -> Exception | None:
        return SolverError("daqp failed: injected") if 0.020 <= t < 0.025 else None

    flaky = Flaky(strategy.compute, fail)
    strategy.compute = flaky  # type: ignore[method-assign]
    outcomes, taus = _drive(prepared, 40)
    assert runs_of(outcomes) == [("accept", 20), ("hold", 5), ("accept", 15)]
    for k in range(20, 25):
        assert np.array_equal(taus[k], taus[19])
    assert len(flaky.results) == 35  # the strategy succeeded on every other tick ...
    for k, outcome in enumerate(outcomes):
        if outcome == "accept":  # ... and its torques went out untouched
            assert np.array_equal(taus[k], flaky.results[round(k * 1e-3, 9)].tau)
    policy = controller_of(prepared).policy
    assert policy.counts == {"accept": 35, "retry": 0, "hold": 5, "safe": 0, "stop": 0}
    assert policy.last_failure is not None
    assert policy.last_failure.status == "SolverError: daqp failed: injected"
    # A cold retry on each failing tick when the strategy can drop its warm start.
    assert flaky.attempts[0.02] == (2 if hasattr(strategy, "reset_warm_start") else 1)


def test_cold_retry_recovers_when_the_warm_start_was_at_fault() -> None:
    """With a ``reset_warm_start()``: the first attempt fails, the retry after the reset
    succeeds (outcome retry, its torques applied); ``retry_cold: false`` holds instead."""
    for retry_cold, expected in ((True, "retry"), (False, "hold")):
        prepared = prepare_run(scenario(duration=0.05))
        controller = controller_of(prepared)
        controller.policy = FailurePolicy(FailurePolicyParams(retry_cold=retry_cold))
        strategy = controller.strategy
        warm = {"dropped": False}

        def fail(t: float, attempt: int, warm: dict[str, bool] = warm) -> Exception | None:
            if 0.010 <= t < 0.013 and not warm["dropped"]:
                return SolverError("PRIMAL_INFEASIBLE from a stale warm start")
            warm["dropped"] = False
            return None

        def reset(warm: dict[str, bool] = warm) -> None:
            warm["dropped"] = True

        flaky = Flaky(strategy.compute, fail)
        strategy.compute = flaky  # type: ignore[method-assign]
        strategy.reset_warm_start = reset  # type: ignore[attr-defined]
        outcomes, taus = _drive(prepared, 20)
        assert runs_of(outcomes) == [("accept", 10), (expected, 3), ("accept", 7)]
        attempts = [flaky.attempts[round(k * 1e-3, 9)] for k in range(9, 14)]
        if retry_cold:
            assert attempts == [1, 2, 2, 2, 1]  # a second attempt after each reset
            assert np.array_equal(taus[11], flaky.results[0.011].tau)
        else:
            assert attempts == [1, 1, 1, 1, 1]


def test_alpha_split_non_finite_torques_exception_and_layer_error_are_held() -> None:
    """The ICP layer's own strategy goes through the same policy: NaN torques, a raised
    ValueError, an error of the layer itself; each is held, then accepted again."""
    prepared = prepare_run(scenario(duration=0.05, strategy="alpha_split"))
    controller = controller_of(prepared)
    strategy = controller.strategy

    def fail(t: float, attempt: int) -> Any:
        if 0.010 <= t < 0.012:
            return StrategyResult(np.full(12, np.nan), np.zeros((2, 6)), np.full(2, 0.5))
        if 0.015 <= t < 0.016:
            return ValueError("singular matrix")
        return None

    strategy.compute = Flaky(strategy.compute, fail)  # type: ignore[method-assign]
    layer_update = controller.layer.update

    def update(t: float, *args: Any) -> Any:
        if 0.020 <= t < 0.021:
            raise WbcError("support polygon: no stance foot")
        return layer_update(t, *args)

    controller.layer.update = update  # type: ignore[method-assign]
    outcomes, _ = _drive(prepared, 30)
    assert runs_of(outcomes) == [
        ("accept", 10),
        ("hold", 2),
        ("accept", 3),
        ("hold", 1),
        ("accept", 4),
        ("hold", 1),
        ("accept", 9),
    ]
    assert controller.policy.last_failure is not None
    assert controller.policy.last_failure.kind == "balance"


# --- (c) a NaN in the measured state --------------------------------------------------------------


def corrupt_measure(prepared: PreparedRun, start: float, end: float) -> None:
    """The plant's ``measure()`` puts a NaN in q for ticks in [start, end) [s]: the real
    ``Measurement`` then refuses it, as it would a diverged estimator's state."""
    plant = prepared.plant
    original = plant.measure

    def measure() -> Measurement:
        m = original()
        if start - 1e-9 <= m.t < end - 1e-9:
            q = m.q.copy()
            q[10] = np.nan
            return Measurement(m.t, q, m.v, m.foot_normal_forces)
        return m

    plant.measure = measure  # type: ignore[method-assign]


def test_nan_measurement_is_held_then_accepted(tmp_path: Path) -> None:
    sc = scenario(duration=0.06)
    prepared = prepare_run(sc)
    corrupt_measure(prepared, 0.030, 0.033)
    summary = run_prepared(sc, prepared, tmp_path)
    log = read_log(summary)
    assert runs_of(log["fallback"]) == [("accept", 30), ("hold", 3), ("accept", 27)]
    check_counts_match_the_log(summary, log)
    assert summary.stopped is None and not summary.fell
    failure = controller_of(prepared).policy.last_failure
    assert failure is not None and failure.kind == "measurement"
    assert failure.status.startswith("WbcError: Measurement.q: not finite")


def test_nan_measurement_that_lasts_goes_to_safe_mode_then_stops(tmp_path: Path) -> None:
    """Safe mode without a measurement: gravity compensation at the last valid q, no damping."""
    sc = scenario(duration=0.06, failure="{hold_ticks: 5, safe_mode_ticks: 5}")
    prepared = prepare_run(sc)
    controller = controller_of(prepared)
    corrupt_measure(prepared, 0.030, 1.0)
    seen: list[tuple[np.ndarray, np.ndarray]] = []
    original = controller.handle_measurement_fault

    def handle(t: float, error: BaseException) -> np.ndarray:
        q_last = controller.model.q.copy()
        tau = original(t, error)
        seen.append((q_last, tau))
        return tau

    controller.handle_measurement_fault = handle  # type: ignore[method-assign]
    summary = run_prepared(sc, prepared, tmp_path)
    log = read_log(summary)
    assert runs_of(log["fallback"]) == [("accept", 30), ("hold", 5), ("safe", 5), ("stop", 1)]
    check_counts_match_the_log(summary, log)
    assert summary.stopped is not None
    assert summary.stopped.startswith(
        "stopped by the failure policy at t = 0.040 s: no valid measurement for 11 ticks since "
        "t = 0.030 s"
    )
    assert "likely at fault" not in summary.stopped  # not a configuration key
    model = controller.model
    for q_last, tau in seen[5:10]:
        g = pin.computeGeneralizedGravity(model.model, model.model.createData(), q_last)
        np.testing.assert_allclose(tau, g[model.actuated_v], rtol=0, atol=1e-9)


# --- (d) the safe mode's torques ------------------------------------------------------------------


def test_safe_torque_is_gravity_compensation_minus_damping() -> None:
    """Against a fresh Pinocchio data (computeGeneralizedGravity and RNEA at v = a = 0)."""
    prepared = prepare_run(scenario(duration=0.05))
    model = controller_of(prepared).model
    rng = np.random.default_rng(7)
    pin_model = prepared.robot.pin_model
    for _ in range(5):
        q = pin.neutral(pin_model)
        q[:3] = rng.normal(size=3)
        quat = rng.normal(size=4)
        q[3:7] = quat / np.linalg.norm(quat)
        q[model.actuated_q] = rng.uniform(-1.0, 1.0, size=len(model.actuated_q))
        v = rng.normal(size=pin_model.nv)
        data = pin_model.createData()
        g = pin.computeGeneralizedGravity(pin_model, data, q)
        g_rnea = pin.rnea(pin_model, pin_model.createData(), q, np.zeros(18), np.zeros(18))
        np.testing.assert_allclose(g, g_rnea, atol=1e-10)
        expected = g[model.actuated_v] - 12.5 * v[model.actuated_v]
        np.testing.assert_allclose(
            compute_safe_torque(model, q, v, 12.5), expected, rtol=0, atol=1e-10
        )
        np.testing.assert_allclose(
            compute_safe_torque(model, q, None, 12.5), g[model.actuated_v], rtol=0, atol=1e-10
        )


def test_safe_mode_tick_applies_gravity_compensation_minus_damping() -> None:
    """A safe tick of the infeasible QP: τ = g_j(q) − D q̇_j at the measured (q, v), against
    Pinocchio and against MuJoCo's own bias forces at zero velocity."""
    sc = scenario(constraints=INFEASIBLE, failure="{safe_mode_ticks: null, safe_damping: 30.0}")
    prepared = prepare_run(sc)
    controller, plant = controller_of(prepared), prepared.plant
    model = controller.model
    jmap = plant.joint_map
    for _ in range(5):
        plant.step(np.zeros(12))  # moving: a nonzero joint velocity
    for _ in range(3):
        measurement = plant.measure()
        tau = controller.compute(measurement)
        assert controller.last_outcome is Outcome.SAFE
        q, v = measurement.q, measurement.v
        g = pin.computeGeneralizedGravity(model.model, model.model.createData(), q)
        expected = g[model.actuated_v] - 30.0 * v[model.actuated_v]
        assert np.abs(v[model.actuated_v]).max() > 1e-3
        np.testing.assert_allclose(tau, expected, rtol=0, atol=1e-9)
        data = mujoco.MjData(plant.model)
        data.qpos[:] = plant.data.qpos
        mujoco.mj_forward(plant.model, data)  # qvel = 0: qfrc_bias is gravity alone
        g_mujoco = data.qfrc_bias[jmap.mj_dof]
        np.testing.assert_allclose(g[model.actuated_v], g_mujoco, rtol=1e-6, atol=1e-6)
        plant.step(tau)


# --- timings and the solver-limit hook ------------------------------------------------------------


@dataclass(frozen=True)
class TimedResult(StrategyResult):
    timings: dict[str, float] = field(default_factory=dict)


def test_last_timings_of_a_tick() -> None:
    prepared = prepare_run(scenario(duration=0.05))
    controller, plant = controller_of(prepared), prepared.plant
    controller.compute(plant.measure())
    timings = controller.last_timings
    own = dict(getattr(controller.last_result, "timings", None) or {})  # tasks, assemble, ...
    assert set(timings) == {"model", "balance", "strategy", "total"} | set(own)
    stages = [timings[k] for k in ("model", "balance", "strategy", "total")]
    assert all(value > 0 for value in stages)
    assert timings["total"] >= timings["model"] + timings["balance"] + timings["strategy"]
    strategy = controller.strategy
    original = strategy.compute

    def timed(model: Any, balance: Any, contacts: Any) -> StrategyResult:
        r = original(model, balance, contacts)
        return TimedResult(r.tau, r.wrench_feet_world, r.alpha, {"solve": 1e-5, "total": -1.0})

    strategy.compute = timed  # type: ignore[method-assign]
    controller.compute(plant.measure())
    timings = controller.last_timings
    assert set(timings) == {"model", "balance", "strategy", "total", "solve"}
    assert timings["solve"] == 1e-5 and timings["total"] > 0  # the controller's own total wins


def test_solver_limits_reach_a_strategy_that_takes_them() -> None:
    prepared = prepare_run(scenario(duration=0.05))
    controller = controller_of(prepared)
    strategy = controller.strategy
    params = FailurePolicyParams(max_iter=50, time_limit=2e-4)
    plain = FailurePolicy(params)
    plain.attach(strategy)
    assert plain.limits_applied is hasattr(strategy, "set_solver_limits")
    calls: list[dict[str, Any]] = []
    strategy.set_solver_limits = lambda **kw: calls.append(kw)  # type: ignore[attr-defined]
    BalanceController(controller.model, strategy, failure=params)
    assert calls == [{"max_iter": 50, "time_limit": 2e-4}]
    unset = FailurePolicy()
    unset.attach(strategy)
    assert unset.limits_applied is None and len(calls) == 1


def test_controller_stopped_pickles_with_its_status() -> None:
    """A run in another process (``wbc compare`` with Dask workers) hands the stop back whole."""
    error = ControllerStopped(
        "wbc_qp gave no valid torques",
        tick=7,
        t=0.25,
        phase="swing",
        level=1,
        status="not solved",
        key="controller.priority",
        counts={"hold": 2, "stop": 1},
    )
    copy = pickle.loads(pickle.dumps(error))
    assert type(copy) is ControllerStopped and str(copy) == str(error)
    assert (copy.tick, copy.t, copy.phase, copy.level, copy.key) == (
        7,
        0.25,
        "swing",
        1,
        "controller.priority",
    )
    assert copy.counts == {"hold": 2, "stop": 1} and copy.status == "not solved"
