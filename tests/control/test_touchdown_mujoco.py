"""The paper's push 3 (350 N forward for 0.075 s at the phantom) in MuJoCo, after its pushes 1 and
2, all three with the paper's forces unscaled (``tasks/paper_scenarios.yaml``'s pushes x 1.25):
the step of push 3 ends with the ICP inside the new polygon's stability zone and both feet
loaded. (Unscaled, push 2 already takes a step; push 3 then takes one from that stance.)

Everything checked is MuJoCo's own: the ICP from the plant's COM and COM velocity
(``subtree_com`` / ``mj_subtreeVel`` of the whole system, :math:`\\xi = x + \\dot x/\\omega_0`,
:math:`\\omega_0 = \\sqrt{g/z}`), the new support polygon from the sole sites (scipy hull), its
stability zone scaled by the paper's 70 % about the hull's area centroid, and the measured
contact normal forces. The controller's own bookkeeping is not used.

Targets (issue 13): at the touchdown of the step the ICP is inside the new SZ; the final double
support carries each foot at least 25 % of the weight.
"""

from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np
import pytest
from support_geometry import depth_in_hull, sole_corners

from wbc.balance.contact_plan import Phase
from wbc.config.scenario import load_scenario
from wbc.sim.controllers import BalanceRun
from wbc.sim.runner import prepare_run

SCENARIO = Path(__file__).resolve().parents[2] / "tasks" / "paper_scenarios.yaml"
# The paper's forces (x right, y forward) in world axes (x forward, y left); see the scenario.
PAPER_FORCES = ((100.0, 0.0, 0.0), (100.0, -100.0, 0.0), (350.0, 0.0, 0.0))
PUSH_3_START = 5.0


@pytest.fixture(scope="module")
def run() -> dict[str, object]:
    scenario = load_scenario(SCENARIO)
    pushes = tuple(
        push.model_copy(update={"force": force})
        for push, force in zip(scenario.pushes, PAPER_FORCES, strict=True)
    )
    assert pushes[2].start == PUSH_3_START
    scenario = scenario.model_copy(update={"pushes": pushes})
    prepared = prepare_run(scenario)
    plant, controller, robot = prepared.plant, prepared.controller, prepared.robot
    assert isinstance(controller, BalanceRun)
    model, data = plant.model, plant.data
    sites = [model.site(name).id for name in ("left_sole", "right_sole")]
    half = robot.sole_half_size()
    weight = mujoco.mj_getTotalmass(model) * -model.opt.gravity[2]
    g = -model.opt.gravity[2]
    touchdowns: list[dict[str, object]] = []
    loads: list[np.ndarray] = []
    fallen = False
    state = prepared.state
    for _ in range(round(scenario.duration / scenario.control.period)):
        tau = controller.compute(plant.measure())
        contacts = controller.controller.last_contacts
        assert contacts is not None
        state = plant.step(tau)
        mujoco.mj_subtreeVel(model, data)
        com, vcom = data.subtree_com[0].copy(), data.subtree_linvel[0].copy()
        icp = com[:2] + vcom[:2] / math.sqrt(g / com[2])
        if contacts.touchdown:
            corners = np.vstack([sole_corners(data, s, half) for s in sites])
            touchdowns.append({"t": state.t, "icp": icp, "depth": depth_in_hull(corners, icp, 0.7)})
        loads.append(state.contacts.normal_force.copy())
        if state.fallen:
            fallen = True
            break
    return {
        "touchdowns": touchdowns,
        "loads": np.array(loads),
        "weight": weight,
        "fallen": fallen,
        "phase": controller.controller.last_contacts.phase,
        "steps": controller.controller.stepping.steps_taken,
    }


def test_icp_inside_the_new_stability_zone_at_touchdown(run: dict[str, object]) -> None:
    touchdowns = [td for td in run["touchdowns"] if td["t"] > PUSH_3_START]
    assert touchdowns, "push 3 took no step"
    first = touchdowns[0]
    print(
        f"push 3: touchdown at t = {first['t']:.3f} s, ICP {first['icp'].round(3)},"
        f" {first['depth'] * 100:.1f} cm inside the new SZ; {run['steps']} step(s) in the run"
    )
    assert first["depth"] > 0.0


def test_final_double_support_loads_both_feet(run: dict[str, object]) -> None:
    assert not run["fallen"]
    assert run["phase"] is Phase.DOUBLE_SUPPORT
    final = run["loads"][-200:].mean(axis=0)  # the last 0.2 s
    share = final / run["weight"]
    print(f"final loads {final.round(0)} N of {run['weight']:.0f} N: {share.round(3)}")
    assert np.all(share >= 0.25)
