"""wbc_qp with strict priorities (one QP per level) in closed loop, in MuJoCo.

exo12's wbc_qp preset with ``priority: strict``, through the paper's first push (scaled as in
the preset): the robot stays up, the ICP stays inside the SZ as with the weighted QP (the paper's
push-1 outcome), the measured per-foot COPs stay inside the soles and the torques within their
limits. (That each level keeps the optimum of the levels above is checked on the controller's
QPs in tests/distribution/test_wbc_qp.py.)
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from wbc.balance.cases import BalanceCase
from wbc.config.scenario import load_scenario
from wbc.sim.controllers import BalanceRun
from wbc.sim.runner import prepare_run

PRESET = Path(__file__).resolve().parents[2] / "tasks" / "exo12_wbc_qp.yaml"


def test_strict_priority_keeps_exo12_up_through_push_1() -> None:
    scenario = load_scenario(PRESET)
    controller_config = scenario.controller.model_copy(update={"priority": "strict"})
    prepared = prepare_run(scenario, controller_config)
    robot, plant, run, state = prepared.robot, prepared.plant, prepared.controller, prepared.state
    assert isinstance(run, BalanceRun)
    strategy = run.controller.strategy
    assert getattr(strategy, "priority", None) == "strict"
    half = np.array(robot.sole_half_size())
    sites = [plant.model.site(s).id for s in ("left_sole", "right_sole")]
    worst_cop = -np.inf
    worst_tau = 0.0
    limits = robot.torque_limits()
    cases = []
    for _ in range(2500):  # 2.5 s: push 1 at t = 1.0 s for 0.15 s
        tau = run.compute(plant.measure())
        worst_tau = max(worst_tau, float(np.max(np.abs(tau) / limits)))
        cases.append(run.controller.last_balance.case)
        poses = [
            (plant.data.site_xpos[s].copy(), plant.data.site_xmat[s].reshape(3, 3).copy())
            for s in sites
        ]
        state = plant.step(tau)
        assert not state.fallen
        for i, (p, R) in enumerate(poses):
            if state.contacts.normal_force[i] > 0.0:
                local = (R.T @ (state.contacts.cop_feet_world[i] - p))[:2]
                worst_cop = max(worst_cop, float(np.max(np.abs(local) - half)))
    print(f"strict wbc_qp: worst measured COP {worst_cop * 1000:.2f} mm beyond a sole edge")
    assert worst_cop < 0.002
    assert all(c is BalanceCase.INSIDE_SZ for c in cases)
    print(f"strict wbc_qp: largest commanded |τ|/limit {worst_tau:.4f}")
    assert worst_tau <= 1.0 + 1e-6
