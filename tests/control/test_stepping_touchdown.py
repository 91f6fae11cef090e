"""What ends a step (``stepping.touchdown``), on the phase machine alone.

A step planned at t = 0 lifts the right foot at once (its measured load is zero) and swings it
for ``swing_duration``. The sole positions and loads are given, not simulated: a sole that
hovers 2 mm above the ground, unloaded, at the swing's end is what MuJoCo showed for exo12's
``wbc_qp`` after a long step (README). With ``load`` it stays in the landing phase until a
load is measured or ``landing_time`` passes; with ``height`` it has landed once the swing's
time is up, but not before, and a sole still high lands only when it comes down.
"""

from __future__ import annotations

import numpy as np
import pytest

from wbc.balance.contact_plan import Phase
from wbc.balance.step_planner import StepPlan
from wbc.config.stepping import SteppingParams
from wbc.control.stepping import SteppingLogic

WEIGHT = 800.0
SWING = 0.3
FEET = np.array([[0.0, 0.1, 0.0], [0.0, -0.1, 0.0]])
YAWS = np.zeros(2)


def plan() -> StepPlan:
    location = np.array([0.3, -0.1])
    return StepPlan(
        t0=0.0,
        support=0,
        swing=1,
        icp_t0=np.array([0.15, 0.0]),
        cop_t0=np.array([0.1, 0.05]),
        icp_predicted=np.array([0.15, 0.0]),
        icp_target=np.array([0.15, 0.0]),
        step_ideal=location,
        step_location=location,
        t_touchdown=SWING,
    )


def lifted(touchdown: str) -> tuple[SteppingLogic, StepPlan]:
    """A logic whose right foot lifted at t = 0 (unloaded at once)."""
    logic = SteppingLogic(WEIGHT, SteppingParams(swing_duration=SWING, touchdown=touchdown))
    step = plan()
    logic.update(0.0, step, np.array([WEIGHT, 0.0]), FEET, YAWS)  # weight shift starts
    out = logic.update(0.001, step, np.array([WEIGHT, 0.0]), FEET, YAWS)  # unloaded: lift
    assert out.phase is Phase.SWING
    return logic, step


def at(height: float) -> np.ndarray:
    feet = FEET.copy()
    feet[1] = [0.3, -0.1, height]
    return feet


@pytest.mark.parametrize("touchdown", ["load", "height"])
def test_a_low_unloaded_sole_lands_at_the_swings_end_only_with_height(touchdown: str) -> None:
    logic, step = lifted(touchdown)
    unloaded = np.array([WEIGHT, 0.0])
    # before the swing's end, low and unloaded: still swinging with either rule
    out = logic.update(0.001 + 0.9 * SWING, step, unloaded, at(0.002), YAWS)
    assert out.phase is Phase.SWING and not out.touchdown
    out = logic.update(0.002 + SWING, step, unloaded, at(0.002), YAWS)
    if touchdown == "height":
        assert out.touchdown and out.phase is Phase.DOUBLE_SUPPORT
        assert logic.steps_taken == 1
        np.testing.assert_array_equal(out.anchors[1], at(0.002)[1])  # anchored where it is
        return
    assert out.phase is Phase.LANDING and not out.touchdown
    for k in range(1, 50):  # 49 ms of landing, still unloaded: still landing
        out = logic.update(0.002 + SWING + 0.001 * k, step, unloaded, at(0.002), YAWS)
        assert out.phase is Phase.LANDING and not out.touchdown
    loaded = np.array([0.8 * WEIGHT, 0.2 * WEIGHT])  # above touchdown_fraction (0.1)
    out = logic.update(0.06 + SWING, step, loaded, at(0.001), YAWS)
    assert out.touchdown and logic.steps_taken == 1


def test_with_height_a_sole_still_high_lands_when_it_comes_down() -> None:
    logic, step = lifted("height")
    unloaded = np.array([WEIGHT, 0.0])
    high = logic.params.touchdown_height + 0.005
    out = logic.update(0.002 + SWING, step, unloaded, at(high), YAWS)
    assert out.phase is Phase.LANDING and not out.touchdown
    assert out.swing is not None and out.swing.velocity[2] < 0.0  # pressed down
    out = logic.update(0.003 + SWING, step, unloaded, at(high), YAWS)
    assert out.phase is Phase.LANDING
    assert out.swing is not None and out.swing.position[2] < 0.0
    out = logic.update(0.004 + SWING, step, unloaded, at(0.5 * logic.params.touchdown_height), YAWS)
    assert out.touchdown and out.phase is Phase.DOUBLE_SUPPORT
