"""``stepping.max_steps`` in MuJoCo: a push that needs two steps (alpha_split, 32.7 N s at 135°
on the phantom, from the default campaign) is recovered with two when the steps are not limited,
and gets exactly one with ``max_steps: 1``. Steps are counted on MuJoCo's contacts, not by the
controller: a touchdown is a sole that carried no measured normal force for at least 50 ms (a
swing; a loaded sole's contact can flicker for a tick or two) and then carries more than 10 %
of the weight."""

from __future__ import annotations

from pathlib import Path

import pytest

from wbc.campaign.spec import build_spec
from wbc.config.campaign import load_campaign
from wbc.sim.runner import prepare_run

ROOT = Path(__file__).resolve().parents[2]
DEFAULT = ROOT / "tasks" / "campaigns" / "default.yaml"


def _measured_touchdowns(max_steps: int | None) -> tuple[int, int, bool]:
    campaign = load_campaign(DEFAULT)
    spec = build_spec(campaign, campaign.strategies[0], campaign.condition, 6, 32.671498)
    scenario = spec.scenario_record()
    controller = scenario.controller
    stepping = controller.stepping.model_copy(update={"max_steps": max_steps})
    scenario = scenario.model_copy(
        update={"controller": controller.model_copy(update={"stepping": stepping})}
    )
    prepared = prepare_run(scenario)
    plant, runner = prepared.plant, prepared.controller
    weight = prepared.robot.mass * 9.81
    zero_ticks = [0, 0]
    swing_ticks = round(0.05 / scenario.control.period)
    touchdowns, fallen = 0, False
    for _ in range(round(scenario.duration / scenario.control.period)):
        state = plant.step(runner.compute(plant.measure()))
        for foot, force in enumerate(state.contacts.normal_force):
            if force == 0.0:
                zero_ticks[foot] += 1
            elif force > 0.1 * weight:
                touchdowns += zero_ticks[foot] >= swing_ticks
                zero_ticks[foot] = 0
        if state.fallen:
            fallen = True
            break
    return touchdowns, runner.controller.stepping.steps_taken, fallen  # type: ignore[attr-defined]


@pytest.mark.parametrize(("max_steps", "expected"), [(None, 2), (1, 1)])
def test_steps_in_a_row_are_limited(max_steps: int | None, expected: int) -> None:
    touchdowns, counted, _ = _measured_touchdowns(max_steps)
    assert touchdowns == expected
    assert counted == expected
