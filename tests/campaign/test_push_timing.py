"""The ``push_timing`` axis in MuJoCo: the bisected push comes during a correction or a step.

Each timed run is checked against a replay of its primer alone (the simulation is
deterministic, so the two agree until the bisected push starts), measured on MuJoCo's own
state, not on the controller's:

* ``correction``: the push starts at the first tick the ICP computed from MuJoCo's centre of
  mass, :math:`\\xi = c + \\dot c / \\omega_0`, is outside the stability zone;
* ``step``: the push starts at lift-off and, half-way through it, one sole carries no contact
  force in MuJoCo (the push lands during the swing);
* the plant applied the primer's and the push's impulses, nothing more or less;
* a primer too small to cause a correction: the push comes at the deadline, and says so.
"""

from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np
import pytest

from wbc.campaign.run import run_spec
from wbc.campaign.spec import RunSpec, build_spec
from wbc.config.campaign import load_campaign
from wbc.sim.runner import prepare_run

ROOT = Path(__file__).resolve().parents[2]
DEFAULT = ROOT / "tasks" / "campaigns" / "default.yaml"
LEFT = 4  # of 16 directions: +y


def _spec(timing: str, impulse: float, strategy: int = 0, **primer: float) -> RunSpec:
    campaign = load_campaign(DEFAULT)
    if primer:
        campaign = campaign.model_copy(update={"timing": campaign.timing.model_copy(update=primer)})
    condition = campaign.condition.model_copy(update={"push_timing": timing})
    return build_spec(campaign, campaign.strategies[strategy], condition, LEFT, impulse)


def _primer_replay(spec: RunSpec, until: float) -> list[dict[str, float]]:
    """The primer-only run up to ``until`` [s]: per tick, MuJoCo's ICP, whether it is in the
    controller's SZ, and the soles' measured normal forces."""
    scenario = spec.scenario_record()
    prepared = prepare_run(scenario)
    plant, runner = prepared.plant, prepared.controller
    controller = runner.controller  # type: ignore[attr-defined]
    model = plant.model
    free = int(np.flatnonzero(model.jnt_type == mujoco.mjtJoint.mjJNT_FREE)[0])
    root = int(model.jnt_bodyid[free])
    probe = mujoco.MjData(model)
    rows = []
    while plant.time < until:
        t = plant.time
        probe.qpos[:], probe.qvel[:] = plant.data.qpos, plant.data.qvel
        mujoco.mj_forward(model, probe)
        mujoco.mj_subtreeVel(model, probe)
        tau = runner.compute(plant.measure())
        b = controller.last_balance
        icp = probe.subtree_com[root, :2] + probe.subtree_linvel[root, :2] / b.omega0
        state = plant.step(tau)
        rows.append(
            {
                "t": t,
                "in_sz": float(b.sz.contains(icp)),
                "fn_min": float(state.contacts.normal_force.min()),
            }
        )
    return rows


def test_push_during_a_correction_starts_when_mujocos_icp_leaves_the_sz() -> None:
    spec = _spec("correction", 4.0)
    result = run_spec(spec)
    assert result.push_trigger == "correction"
    replay = _primer_replay(spec, result.push_start + 1e-9)
    primer_start = spec.scenario_record().pushes[0].start
    out = [r["t"] for r in replay if r["t"] >= primer_start and not r["in_sz"]]
    assert out, "the primer alone never takes MuJoCo's ICP out of the SZ"
    assert math.isclose(result.push_start, out[0], abs_tol=1e-9)
    primer = spec.scenario_record().pushes[0]
    push = spec.bisected_push()
    expected = np.array(primer.force[:2]) * primer.duration + np.array(push.force[:2]) * (
        push.duration
    )
    np.testing.assert_allclose([result.impulse_x, result.impulse_y], expected, atol=1e-9)
    assert result.stood, result.reason  # 4 N s during a correction: the robot comes to rest


def test_push_during_a_step_lands_while_a_sole_is_off_the_ground() -> None:
    spec = _spec("step", 4.0)
    result = run_spec(spec)
    assert result.push_trigger == "step"
    push = spec.bisected_push()
    middle = result.push_start + 0.5 * push.duration
    replay = _primer_replay(spec, middle + 1e-9)
    at_middle = min(replay, key=lambda r: abs(r["t"] - middle))
    assert at_middle["fn_min"] == 0.0  # MuJoCo: one sole without contact force
    assert result.steps >= 1


def test_a_primer_without_correction_gives_the_push_at_the_deadline() -> None:
    spec = _spec("correction", 2.0, correction=1.0, deadline=0.25)
    result = run_spec(spec)
    assert result.push_trigger == "deadline"
    start = spec.scenario_record().pushes[0].start
    assert math.isclose(result.push_start, start + 0.25, abs_tol=1e-9)
    assert result.stood, result.reason


@pytest.mark.parametrize("strategy", [1, 2])
def test_qp_strategies_stand_a_small_push_during_a_correction(strategy: int) -> None:
    result = run_spec(_spec("correction", 4.0, strategy))
    assert result.push_trigger == "correction"
    assert result.stood, result.reason
