"""A push that needs two steps, in MuJoCo: exo12 ``wbc_qp`` (its preset: the ICP disturbance
observer, the step adaptation and the capture placement) pushed 38 N s backward-left (135°) at
the phantom, a run of the default campaign that stood with two steps.

As in ``test_touchdown_mujoco.py`` everything checked is MuJoCo's own: the ICP from the plant's
COM and COM velocity, the support polygon from the sole sites (scipy hull) and its stability
zone scaled by 70 % about the hull's area centroid, touchdowns as a sole that carried no normal
force for 50 ms and then carries more than 10 % of the weight, and the measured normal forces.

Issue 13's check: at the touchdown of the step that ends the recovery the ICP is inside the new
polygon's stability zone, and the first touchdown left it outside the new support polygon (that
is why a second step was taken). (The issue's other target, each foot at least 25 % of the weight
in the final double support, is checked on the paper's push 3 in ``test_touchdown_mujoco.py``;
here the robot comes to rest with 13 % on one foot: inside the stability zone the paper's case 1
leaves the ICP where it is.)
"""

from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np
import pytest
from support_geometry import depth_in_hull, sole_corners

from wbc.campaign.spec import build_spec
from wbc.config.campaign import load_campaign
from wbc.sim.runner import prepare_run

ROOT = Path(__file__).resolve().parents[2]
DEFAULT = ROOT / "tasks" / "campaigns" / "default.yaml"
DIRECTION, IMPULSE = 6, 37.980615  # 135° [-], [N s]: stood with 2 steps in the campaign


@pytest.fixture(scope="module")
def run() -> dict[str, object]:
    campaign = load_campaign(DEFAULT)
    entry = next(e for e in campaign.strategies if e.strategy == "wbc_qp")
    spec = build_spec(campaign, entry, campaign.condition, DIRECTION, IMPULSE)
    scenario = spec.scenario_record()
    prepared = prepare_run(scenario)
    plant, runner, robot = prepared.plant, prepared.controller, prepared.robot
    model, data = plant.model, plant.data
    sites = [model.site(name).id for name in ("left_sole", "right_sole")]
    half = robot.sole_half_size()
    g = -model.opt.gravity[2]
    weight = mujoco.mj_getTotalmass(model) * g
    swing_ticks = round(0.05 / scenario.control.period)
    unloaded = [0, 0]
    touchdowns: list[dict[str, float]] = []
    fallen = False
    for _ in range(round(scenario.duration / scenario.control.period)):
        state = plant.step(runner.compute(plant.measure()))
        mujoco.mj_subtreeVel(model, data)
        com, vcom = data.subtree_com[0].copy(), data.subtree_linvel[0].copy()
        icp = com[:2] + vcom[:2] / math.sqrt(g / com[2])
        for foot, force in enumerate(state.contacts.normal_force):
            if force == 0.0:
                unloaded[foot] += 1
            elif force > 0.1 * weight:
                if unloaded[foot] >= swing_ticks:
                    corners = np.vstack([sole_corners(data, s, half) for s in sites])
                    touchdowns.append(
                        {
                            "t": state.t,
                            "in_sp": depth_in_hull(corners, icp),
                            "in_sz": depth_in_hull(corners, icp, 0.7),
                        }
                    )
                unloaded[foot] = 0
        if state.fallen:
            fallen = True
            break
    return {"touchdowns": touchdowns, "fallen": fallen}


def test_two_steps_and_the_icp_inside_the_new_stability_zone_at_the_last(
    run: dict[str, object],
) -> None:
    touchdowns = run["touchdowns"]
    for td in touchdowns:
        print(
            f"touchdown at t = {td['t']:.3f} s: ICP {td['in_sp'] * 100:.1f} cm inside the new SP,"
            f" {td['in_sz'] * 100:.1f} cm inside its SZ"
        )
    assert not run["fallen"]
    assert len(touchdowns) == 2
    assert touchdowns[0]["in_sp"] < 0.0  # the first step did not capture: a second one
    assert touchdowns[-1]["in_sz"] > 0.0
