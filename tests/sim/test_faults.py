"""Fault injection (wbc.sim.faults) and the 50-episode fault campaign (wbc.sim.campaign)."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from conftest import get_robot

from wbc.config.scenario import load_scenario
from wbc.exceptions import SolverError, WbcError
from wbc.model.stance import compute_stance
from wbc.plant.mujoco_plant import MujocoPlant
from wbc.sim.campaign import (
    EXO12_PRESETS,
    PROBLEM_CLASSES,
    EpisodeRunner,
    _check,
    _Monitor,
    run_campaign,
)
from wbc.sim.faults import FAULT_KINDS, Fault, FaultyPlant, SolverFailureInjector
from wbc.sim.runner import prepare_run, run_prepared


@pytest.fixture(scope="module")
def plant() -> MujocoPlant:
    robot = get_robot("exo12")
    plant = MujocoPlant(robot)
    plant.reset(compute_stance(robot, 0.2).q, settle_time=0.05)
    return plant


def test_nan_reading_is_refused_like_a_real_one(plant: MujocoPlant) -> None:
    faulty = FaultyPlant(plant, [Fault("nan_reading", plant._tick, 2, index=3)])
    with pytest.raises(WbcError, match=r"Measurement.q: not finite"):
        faulty.measure()
    faulty = FaultyPlant(plant, [Fault("nan_reading", plant._tick, 2, index=3, velocity=True)])
    with pytest.raises(WbcError, match=r"Measurement.v: not finite"):
        faulty.measure()
    assert faulty.injected["nan_reading"] == 1
    later = FaultyPlant(plant, [Fault("nan_reading", plant._tick + 1, 2)])
    later.measure()  # not yet on


def test_frozen_readings_and_dropped_loads(plant: MujocoPlant) -> None:
    jmap = plant.joint_map
    tick = round(plant.time / plant.period)
    faulty = FaultyPlant(
        plant, [Fault("frozen_reading", tick, 50), Fault("contact_dropped", tick, 50, index=1)]
    )
    first = faulty.measure()
    tau = np.full(len(plant.tau_max), 30.0)  # moves the joints
    for _ in range(20):
        faulty.step(tau)
    true, seen = plant.measure(), faulty.measure()
    np.testing.assert_array_equal(seen.q[jmap.pin_q], first.q[jmap.pin_q])
    np.testing.assert_array_equal(seen.v[jmap.pin_v], first.v[jmap.pin_v])
    assert np.abs(true.q[jmap.pin_q] - first.q[jmap.pin_q]).max() > 1e-3  # the joints moved
    np.testing.assert_array_equal(seen.q[:7], true.q[:7])  # the base estimate is not frozen
    assert seen.foot_normal_forces[1] == 0.0 and true.foot_normal_forces[1] > 10.0
    assert seen.foot_normal_forces[0] == true.foot_normal_forces[0]


def test_dropped_torque_reaches_the_motors_as_zero(plant: MujocoPlant) -> None:
    tick = round(plant.time / plant.period)
    seen: list[int] = []
    faulty = FaultyPlant(
        plant, [Fault("torque_dropped", tick, 1)], on_step=lambda p: seen.append(1)
    )
    state = faulty.step(np.full(len(plant.tau_max), 5.0))
    np.testing.assert_array_equal(state.tau_command, 0.0)
    np.testing.assert_allclose(state.tau_applied, 0.0, atol=1e-12)
    state = faulty.step(np.full(len(plant.tau_max), 5.0))
    np.testing.assert_array_equal(state.tau_command, 5.0)
    assert seen == [1, 1] and faulty.injected["torque_dropped"] == 1


def test_solver_failure_injector_fails_in_its_window_only() -> None:
    class Strategy:
        calls = 0

        def compute(self, *args: object) -> str:
            Strategy.calls += 1
            return "tau"

        def reset_warm_start(self) -> str:
            return "reset"

    now = [0]
    injector = SolverFailureInjector(Strategy(), [Fault("solver_failure", 2, 2)], lambda: now[0])
    results = []
    for tick in range(5):
        now[0] = tick
        try:
            results.append(injector.compute())
        except SolverError as error:
            results.append(str(error))
    assert results == [
        "tau",
        "tau",
        "injected solver failure at tick 2",
        "injected solver failure at tick 3",
        "tau",
    ]
    assert injector.reset_warm_start() == "reset" and injector.injected == 2


def test_failure_policy_answers_injected_faults_in_a_run(tmp_path: Path) -> None:
    """NaN readings for 5 ticks, then solver failures for 5: held, logged, standing."""
    scenario = load_scenario(EXO12_PRESETS[2]).model_copy(update={"duration": 0.05, "pushes": ()})
    prepared = prepare_run(scenario)
    faults = [Fault("nan_reading", 10, 5, index=2), Fault("solver_failure", 20, 5)]
    faulty = FaultyPlant(prepared.plant, faults)
    balance = prepared.controller.controller  # type: ignore[attr-defined]
    balance.strategy = SolverFailureInjector(balance.strategy, faults, lambda: faulty.tick)
    summary = run_prepared(scenario, replace(prepared, plant=faulty), tmp_path / "out")
    assert not summary.fell and summary.stopped is None and summary.ticks == 50
    import pandas as pd

    fallback = pd.read_csv(summary.log_path)["fallback"].tolist()
    assert fallback[10:15] == ["hold"] * 5
    assert fallback[20:25] == ["hold"] * 5  # retry cold fails too: injected on both
    assert fallback[:10] == ["accept"] * 10 and fallback[25:] == ["accept"] * 25


def test_the_checks_can_fail(tmp_path: Path) -> None:
    """A summary that lies is caught: "standing" after a fall, a wrong impulse, a late fall."""
    runner = EpisodeRunner(EXO12_PRESETS[:1], seed=0, duration=0.05)
    prepared, scenario = runner._prepared(EXO12_PRESETS[0])
    monitor = _Monitor(prepared.plant, scenario.fall)
    monitor.reset(prepared.plant)
    summary = run_prepared(scenario.model_copy(update={"duration": 0.01}), prepared, tmp_path / "o")
    monitor.ticks = summary.ticks
    monitor.last = {"criteria": {}, "loaded": True}
    spec = runner.spec(0)
    spec = replace(spec, pushes=())
    assert _check(spec, summary, monitor, np.zeros(3), 10, summary.log_path) == []
    lies = {
        "impulse": (replace(summary, impulse_total=(1.0, 0.0, 0.0)), "impulse reported"),
        "late": (replace(summary, ticks=9), "standing after 9 of 10"),
    }
    for summary_, text in lies.values():
        problems = _check(spec, summary_, monitor, np.zeros(3), 10, summary.log_path)
        assert any(text in p for _, p in problems), problems
    monitor.first_violation = (4, "tilt")
    problems = _check(spec, summary, monitor, np.zeros(3), 10, summary.log_path)
    assert ("wrong_outcome", "standing, but tilt at tick 4") in problems
    fell = replace(summary, fell=True, fall_reason="flight: base rose 0.3 m")
    problems = _check(spec, fell, monitor, np.zeros(3), 10, summary.log_path)
    assert any("fell at tick 10" in p for _, p in problems), problems


def test_fault_campaign_50_episodes() -> None:
    """The issue's 50-episode campaign: no crash, hang, silent reset or wrong outcome."""
    report = run_campaign(50, seed=2026, presets=EXO12_PRESETS, duration=0.4, workers=2)
    assert len(report.results) == 50
    for result in report.results:
        assert not result.problems, (result.index, result.preset, result.problems)
    assert all(report.count(p) == 0 for p in PROBLEM_CLASSES)
    assert report.clean
    outcomes = report.outcomes()
    assert outcomes.get("standing", 0) > 0 and outcomes.get("fell", 0) > 0, outcomes
    assert {kind for r in report.results for kind in r.faults} == set(FAULT_KINDS)
    assert any(r.impulse_applied < r.impulse_requested - 1e-9 for r in report.results)
