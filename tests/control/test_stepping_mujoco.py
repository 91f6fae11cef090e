"""A push that takes the ICP out of the support polygon: the step of §3.1 case 3, in MuJoCo.

exo12 stands with the left foot 0.10 m ahead; a forward push for 0.075 s at the phantom (400 N
and 500 N: 30 and 37.5 N s) takes the ICP out of the support polygon. The layer and stepping
use the paper scenario's settings (t_s = 0.35 s, a 0.3 s swing). Checked against the geometry
and the plant's measured contacts, not against the controller's own bookkeeping:

* the layer plans a step with the left leg (nearer the ICP) as support, as in the paper's push 3;
* the right sole really leaves the ground (MuJoCo sole height > 2 cm, no load) and lands on the
  planned location (within 3 cm);
* the robot ends standing in double support with its ICP back inside the new support polygon.

From rest, 400, 450 and 500 N end standing after one step; 550 to 700 N need a second step
and the robot falls (one-step capture only: no multi-step recovery is implemented).
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import get_robot

from wbc.balance.cases import BalanceCase
from wbc.balance.contact_plan import Phase
from wbc.config.balance import BalanceParams
from wbc.config.stepping import SteppingParams
from wbc.control.balance_controller import BalanceController
from wbc.distribution.alpha_split import AlphaSplit
from wbc.model.robot_model import RobotModel
from wbc.model.stance import compute_stance
from wbc.plant.mujoco_plant import MujocoPlant
from wbc.plant.push import Push


@pytest.fixture(scope="module", params=[400.0, 500.0], ids=["400N", "500N"])
def run(request: pytest.FixtureRequest) -> dict[str, object]:
    robot = get_robot("exo12")
    stance = compute_stance(robot, width=0.22, stagger=0.10)
    push = Push("phantom", (0.0, 0.0, 0.0), (request.param, 0.0, 0.0), 0.5, 0.075)
    plant = MujocoPlant(robot, pushes=(push,))
    model = RobotModel(robot)
    controller = BalanceController(
        model, AlphaSplit(), BalanceParams(t_s=0.35), SteppingParams(swing_duration=0.3)
    )
    state = plant.reset(stance.q, settle_time=0.5, hold=controller.compute)
    controller.reset()
    right_site = plant.model.site("right_sole").id
    plans, touchdowns, swing_heights = [], [], []
    fallen = False
    for _ in range(3500):
        tau = controller.compute(plant.measure())
        b, c = controller.last_balance, controller.last_contacts
        assert b is not None and c is not None
        if b.plan is not None and (not plans or plans[-1] is not b.plan):
            plans.append(b.plan)
        state = plant.step(tau)
        if c.phase is Phase.SWING and c.swing is not None and c.swing.foot == 1:
            swing_heights.append(
                (plant.data.site_xpos[right_site][2], state.contacts.normal_force[1])
            )
        if c.touchdown:
            touchdowns.append(plant.data.site_xpos[right_site][:2].copy())
        fallen = fallen or state.fallen
        if state.fallen:
            break
    return {
        "plans": plans,
        "touchdowns": touchdowns,
        "swing": swing_heights,
        "fallen": fallen,
        "final_balance": controller.last_balance,
        "final_phase": controller.last_contacts.phase,
    }


def test_step_planned_with_left_support(run: dict[str, object]) -> None:
    plans = run["plans"]
    assert plans, "no step was planned"
    assert plans[0].support == 0 and plans[0].swing == 1


def test_swing_foot_lifts_and_lands_on_plan(run: dict[str, object]) -> None:
    swing = np.array(run["swing"])
    assert swing[:, 0].max() > 0.02  # measured sole height [m]
    assert np.any(swing[:, 1] == 0.0)  # and no load on it
    touchdowns = run["touchdowns"]
    assert touchdowns
    error = float(np.linalg.norm(touchdowns[0] - run["plans"][0].step_location))
    print(f"landing error {error * 1000:.1f} mm")
    assert error < 0.03


def test_ends_standing_with_icp_inside_the_new_support(run: dict[str, object]) -> None:
    assert not run["fallen"]
    assert run["final_phase"] is Phase.DOUBLE_SUPPORT
    final = run["final_balance"]
    assert final.case is not BalanceCase.OUTSIDE_SP
    assert final.sp.contains(final.icp)
