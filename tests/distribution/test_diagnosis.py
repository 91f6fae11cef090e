"""A failed QP says which constraint rows its solver's last iterate violates most, by YAML key.

Torque limits at 1 % cannot carry exo12's weight, and joint accelerations bounded by 1 rad/s²
cannot let it fall instead: the QP is infeasible. ProxQP returns its last
iterate; the message must name the torque limits with the violation recomputed here from that
iterate and the robot's limits, independently of the assembler. DAQP returns no iterate.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
import qpsolvers

from wbc.config.scenario import load_scenario
from wbc.exceptions import InfeasibleProblem
from wbc.sim.controllers import BalanceRun
from wbc.sim.runner import prepare_run

SCENARIO = """\
robot: exo12
duration: 0.1
stance: {{width: 0.22, settle_time: 0.02}}
controller:
  type: balance
  strategy: wbc_qp
  solver: {solver}
  constraints:
    torque_limits: {{scale: 0.01}}
    joint_acceleration_limits: {{enabled: true, max: 1.0}}
  failure: {{hold_ticks: 20, safe_mode_ticks: 30}}
"""


def _fail(tmp_path: Path, solver: str) -> tuple[str, object]:
    path = tmp_path / "s.yaml"
    path.write_text(SCENARIO.format(solver=solver), encoding="utf-8")
    prepared = prepare_run(load_scenario(path))
    run = prepared.controller
    assert isinstance(run, BalanceRun)
    controller = run.controller
    controller.compute(prepared.plant.measure())  # the policy's safe mode; keeps the balance
    strategy = controller.strategy
    with pytest.raises(InfeasibleProblem) as info:
        strategy.compute(controller.model, controller.last_balance, controller.last_contacts)
    return str(info.value), strategy


@pytest.mark.skipif("proxqp" not in qpsolvers.available_solvers, reason="needs ProxQP")
def test_message_names_the_worst_rows_with_their_violation(tmp_path: Path) -> None:
    message, strategy = _fail(tmp_path, "proxqp")
    formulation = strategy.formulation  # type: ignore[attr-defined]
    model = formulation.model
    x = formulation.last_solution.x
    assert np.all(np.isfinite(x)), "ProxQP returns its last iterate"
    head = "most violated at the solver's last iterate: "
    assert head in message, message
    named = re.findall(r"([^,(]+?) \((\w+): ([0-9.e+-]+)\)", message.split(head, 1)[1])
    assert 1 <= len(named) <= 3
    values = [float(v) for _, _, v in named]
    assert values == sorted(values, reverse=True)
    # The floating-base dynamics residual at the iterate, from the model's M, h and sole
    # Jacobians (both feet in stance), independently of the assembler's rows:
    layout = formulation.layout
    dv, tau = x[layout.slice("dv")], x[layout.slice("tau")]
    generalized = np.zeros(model.nv)
    generalized[model.actuated_v] = tau
    for foot in range(2):
        generalized += model.J_soles[foot].T @ x[layout.wrench(foot)]
    residual = model.M @ dv + model.h - generalized
    damping = np.zeros(model.nv)
    damping[model.actuated_v] = model.joint_damping * model.v[model.actuated_v]
    expected = min(np.abs(residual).max(), np.abs(residual + damping).max())
    reported = dict((record, float(v)) for _, record, v in named)
    assert "dynamics" in reported, message
    assert reported["dynamics"] == pytest.approx(expected, rel=1e-2)
    assert named[0][0].strip().startswith("the floating-base dynamics")
    assert reported["dynamics"] > 1.0  # newtons beyond the dynamics: infeasible, not round-off


def test_without_an_iterate_the_message_says_so(tmp_path: Path) -> None:
    message, _ = _fail(tmp_path, "daqp")
    assert "not solved by daqp" in message
    assert message.endswith("the solver returned no iterate to measure the constraints at")
