"""Step adaptation (``stepping.adaptation: icp``) in MuJoCo: a push during the swing.

exo12 (alpha_split preset) is pushed forward to make it step (the campaign primer, 40 N s),
then backward with 30 N s during the swing (the campaign's ``push_timing: step``). With
adaptation the swing is re-aimed from the measured ICP; checked on MuJoCo's own state, not the
controller's bookkeeping:

* the swing sole lands where the last adapted plan put it (MuJoCo's sole site within 3 cm, the
  bound of an unadapted step in `test_stepping_mujoco.py`);
* with the same pushes, the robot without adaptation falls and with it stands;
* with adaptation ``none`` the plan is never changed between t0 and touchdown (the paper's).

The pushes are sized for the paper's eq. (10) in the layer, so the preset's ICP disturbance
observer is turned off here (``icp.disturbance: none``). With it, the COP answers the primer
at once, the weight shift is over in 3 ms, and the backward push reverses the ICP during the
swing. The adaptation then re-aims the step from 0.22 m forward to 0.20 m back and forward
again, and the sole touches down early, 6 cm from the last re-aim: the robot stands, but the
3 cm bound of a planned step does not hold. For the same reason the preset's 2 cm step COP
margin is set back to 0 (the paper's open-loop COP on the sole's edge, as these pushes were
sized): with it the robot still stands, but the sole lands 5.3 cm behind the last re-aim.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from wbc.balance.contact_plan import Phase
from wbc.campaign.run import run_spec
from wbc.campaign.spec import RunSpec, build_spec
from wbc.config.campaign import load_campaign
from wbc.config.scenario import Scenario
from wbc.plant.push import Push
from wbc.sim.runner import prepare_run

ROOT = Path(__file__).resolve().parents[2]
DEFAULT = ROOT / "tasks" / "campaigns" / "default.yaml"
DIRECTION = 8  # of 16: 180°, backward
IMPULSE = 30.0  # [N s] during the swing of the primer's step (forward)


def _spec(adaptation: str) -> RunSpec:
    campaign = load_campaign(DEFAULT)
    condition = campaign.condition.model_copy(update={"push_timing": "step"})
    spec = build_spec(campaign, campaign.strategies[0], condition, DIRECTION, IMPULSE)
    scenario = spec.scenario_record()
    controller = scenario.controller
    stepping = controller.stepping.model_copy(update={"adaptation": adaptation})
    icp = controller.icp.model_copy(update={"disturbance": "none", "step_cop_margin": 0.0})
    data = scenario.model_copy(
        update={"controller": controller.model_copy(update={"stepping": stepping, "icp": icp})}
    ).model_dump(mode="json")
    return RunSpec(**{**spec.__dict__, "scenario": data})


def _touchdowns(spec: RunSpec) -> tuple[list[tuple[np.ndarray, np.ndarray]], int]:
    """Each touchdown: (MuJoCo's swing-sole position, the plan's step location); and how many
    times a plan changed between its t0 and its touchdown."""
    scenario: Scenario = spec.scenario_record()
    prepared = prepare_run(scenario)
    plant, runner = prepared.plant, prepared.controller
    controller = runner.controller  # type: ignore[attr-defined]
    push = spec.bisected_push()
    sites = [plant.model.site(name).id for name in ("left_sole", "right_sole")]
    pending, out, changes, last = True, [], 0, None
    for _ in range(round(scenario.duration / scenario.control.period)):
        tau = runner.compute(plant.measure())
        b, c = controller.last_balance, controller.last_contacts
        if pending and c.phase is not Phase.DOUBLE_SUPPORT:
            plant.add_push(Push(push.body, push.point, push.force, plant.time, push.duration))
            pending = False
        if b.plan is not None:
            if last is not None and last.t0 == b.plan.t0 and last is not b.plan:
                changes += 1
            last = b.plan
        state = plant.step(tau)
        if c.touchdown and last is not None:
            landed = plant.data.site_xpos[sites[last.swing]][:2].copy()
            out.append((landed, last.step_location.copy()))
        if state.fallen:
            break
    return out, changes


def test_the_swing_lands_where_the_adapted_plan_says() -> None:
    touchdowns, changes = _touchdowns(_spec("icp"))
    assert changes > 0  # the plan was re-aimed during the step
    assert touchdowns
    for landed, planned in touchdowns:
        assert math.hypot(*(landed - planned)) < 0.03, (landed, planned)  # as a planned step


def test_without_adaptation_the_plan_is_held_until_touchdown() -> None:
    _, changes = _touchdowns(_spec("none"))
    assert changes == 0


@pytest.mark.parametrize(("adaptation", "stood"), [("none", False), ("icp", True)])
def test_a_push_during_the_swing_is_caught_only_with_adaptation(
    adaptation: str, stood: bool
) -> None:
    result = run_spec(_spec(adaptation))
    assert result.push_trigger == "step"
    assert result.stood is stood, result.reason
