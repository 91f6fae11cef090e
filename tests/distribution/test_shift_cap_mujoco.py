"""``contact_wrench_cone.shift_cap``: during a step's weight shift the QP strategies cap the
normal force of the foot about to lift off at its α share, so that the foot unloads and lifts
off on the *measured* load, as ``alpha_split``'s feet do, instead of at the stepping logic's
time-out.

In MuJoCo (exo12, the default campaign's push of 36 N s at 135°, which needs a step: 34 N s did
until ``wbc_qp``'s ICP took in the body's spin, ``icp.momentum``, and it stood without one): with
the cap, each weight shift of ``wbc_qp`` and ``wrench_qp`` ends before ``stepping.shift_time``
with the lifting foot's measured normal force under ``stepping.unload_fraction`` of the
weight; without it, ``wbc_qp`` (the soft wrench regularisation only) keeps the foot loaded
through the whole time-out at the default COM task weight (the exo12 preset's 1000 unloads it
without the cap too). The cap itself is checked against its formula, phase by phase.
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from calibration import with_default_com_weight

from wbc.balance.contact_plan import ContactPlan, Phase
from wbc.campaign.spec import build_spec
from wbc.config.campaign import load_campaign
from wbc.config.cone import ConeParams
from wbc.constraints.contact_wrench_cone import stance_max_forces
from wbc.sim.runner import prepare_run

ROOT = Path(__file__).resolve().parents[2]
DEFAULT = ROOT / "tasks" / "campaigns" / "default.yaml"


def _plan(phase: Phase, stance: tuple[bool, bool], support: int | None) -> ContactPlan:
    return ContactPlan(phase, stance, alpha_min_support=0.0, support=support, swing=None)


def test_cap_only_on_the_lifting_foot_during_the_weight_shift() -> None:
    cone = ConeParams()
    alpha, fz, f_min = (0.8, 0.2), 800.0, 5.0
    shift = _plan(Phase.WEIGHT_SHIFT, (True, True), 0)
    assert stance_max_forces(cone, alpha, fz, f_min, shift) == (math.inf, 0.2 * 800.0)
    # a share below f_min / F_z: the cap is f_min (the bounds stay feasible)
    assert stance_max_forces(cone, (1.0, 0.0), fz, f_min, shift) == (math.inf, f_min)
    # a negative vertical force asks for nothing: f_min
    assert stance_max_forces(cone, alpha, -10.0, f_min, shift)[1] == f_min
    for phase, stance, support in (
        (Phase.DOUBLE_SUPPORT, (True, True), None),
        (Phase.SWING, (True, False), 0),
    ):
        assert stance_max_forces(cone, alpha, fz, f_min, _plan(phase, stance, support)) == (
            math.inf,
            math.inf,
        )
    off = ConeParams(shift_cap=False)
    assert stance_max_forces(off, alpha, fz, f_min, shift) == (math.inf, math.inf)


def _weight_shifts(
    strategy: str, shift_cap: bool, default_com_weight: bool = False
) -> tuple[list[tuple[float, float]], float, float]:
    """(duration [s], lifting foot's measured load at lift-off / weight) of each weight shift
    (the first two), with the stepping logic's ``shift_time`` and ``unload_fraction``;
    ``default_com_weight``: ``wbc_qp``'s COM task at the default weight 100, not the exo12
    preset's 1000."""
    campaign = load_campaign(DEFAULT)
    entry = next(e for e in campaign.strategies if e.strategy == strategy)
    spec = build_spec(campaign, entry, campaign.condition, 6, 36.0)
    scenario = spec.scenario_record()
    controller = scenario.controller
    constraints = controller.constraints
    cone = constraints.contact_wrench_cone.model_copy(update={"shift_cap": shift_cap})
    constraints = constraints.model_copy(update={"contact_wrench_cone": cone})
    controller = controller.model_copy(update={"constraints": constraints})
    if default_com_weight:
        controller = with_default_com_weight(controller)
    scenario = scenario.model_copy(update={"controller": controller})
    prepared = prepare_run(scenario)
    plant, runner = prepared.plant, prepared.controller
    balance = runner.controller  # type: ignore[attr-defined]
    weight = prepared.robot.mass * 9.81
    period = scenario.control.period
    shifts: list[tuple[float, float]] = []
    started: int | None = None
    lifting = -1
    for tick in range(round(scenario.duration / period)):
        measurement = plant.measure()
        tau = runner.compute(measurement)
        contacts = balance.last_contacts
        if contacts.phase is Phase.WEIGHT_SHIFT and started is None:
            started, lifting = tick, 1 - contacts.support
        elif contacts.phase is Phase.SWING and started is not None:
            load = float(measurement.foot_normal_forces[lifting]) / weight
            shifts.append(((tick - started) * period, load))
            started = None
        if plant.step(tau).fallen or len(shifts) == 2:
            break
    stepping = controller.stepping
    return shifts, stepping.shift_time, stepping.unload_fraction


@pytest.mark.parametrize("strategy", ["wbc_qp", "wrench_qp"])
def test_the_capped_foot_lifts_off_unloaded_before_the_time_out(strategy: str) -> None:
    capped, shift_time, unload = _weight_shifts(strategy, True)
    assert capped, "the push must make the robot step"
    for duration, load in capped:
        assert duration < shift_time - 0.01
        assert load < unload


def test_without_the_cap_wbc_qp_keeps_the_foot_loaded_until_the_time_out() -> None:
    """What the cap is for: ``wbc_qp``'s soft regularisation leaves the load on the foot,
    with its COM task at the default weight. (``wrench_qp``'s own α row unloads it without the
    cap; so does ``wbc_qp`` with the exo12 preset's COM weight 1000, in 27 ms.)"""
    uncapped, shift_time, unload = _weight_shifts("wbc_qp", False, default_com_weight=True)
    duration, load = uncapped[0]
    assert duration == pytest.approx(shift_time, abs=2e-3)
    assert load > unload
