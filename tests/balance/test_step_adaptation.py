"""Step adaptation against independent computations: the LIP integrated numerically, the
paper's open-loop plan (eq. 7 at t0), and the box's geometry."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from wbc.balance.step_adaptation import adapt_step
from wbc.balance.step_planner import clip_step, plan_step
from wbc.config.balance import StepLimits

W0 = math.sqrt(9.81 / 0.9)
LIMITS = StepLimits()
FEET = np.array([[0.0, 0.1], [0.0, -0.1]])  # left, right sole centres [m]


def _lip_icp(icp0: np.ndarray, cop: np.ndarray, duration: float) -> np.ndarray:
    """ICP after ``duration`` under a constant COP, by integrating ẋ = ω(ξ - x), ξ̇ = ω(ξ - p)
    from the COM at the ICP's start point minus an arbitrary offset (the ICP alone matters)."""
    com0 = icp0 - np.array([0.03, -0.02])
    state0 = np.r_[com0, W0 * (icp0 - com0)]  # COM and its velocity: ξ = x + ẋ/ω

    def rhs(_t: float, s: np.ndarray) -> np.ndarray:
        return np.r_[s[2:], W0 * W0 * (s[:2] - cop)]

    end = solve_ivp(rhs, (0.0, duration), state0, rtol=1e-11, atol=1e-12).y[:, -1]
    return end[:2] + end[2:] / W0


def test_unclipped_step_centres_the_integrated_touchdown_icp() -> None:
    icp_now, cop = np.array([0.08, 0.0]), np.array([0.02, 0.05])  # support: left
    update = adapt_step(0.5, icp_now, cop, W0, 0.7, 0.6, FEET[0], 0.0, 1, LIMITS)
    expected = _lip_icp(icp_now, cop, 0.2)
    np.testing.assert_allclose(update.icp_touchdown, expected, atol=1e-9)
    assert update.t_touchdown == 0.7 and update.error < 1e-12
    np.testing.assert_allclose(update.centre, expected, atol=1e-9)
    np.testing.assert_allclose(update.location, 2 * expected - FEET[0], atol=1e-9)


def test_undisturbed_icp_reproduces_the_open_loop_plan() -> None:
    """On the ICP eq. (7) predicts, the adaptation gives back plan_step's step, at any time
    of the step."""
    icp0, t0, t_s = np.array([0.12, 0.05]), 1.0, 0.35
    cop0 = np.array([0.05, 0.09])
    plan = plan_step(t0, icp0, cop0, W0, t_s, FEET, 0.0, LIMITS)
    for elapsed in (0.0, 0.1, 0.3):
        icp_now = _lip_icp(icp0, cop0, elapsed) if elapsed else icp0
        update = adapt_step(
            t0 + elapsed,
            icp_now,
            cop0,
            W0,
            plan.t_touchdown,
            plan.t_touchdown,
            FEET[plan.support],
            0.0,
            plan.swing,
            LIMITS,
        )
        np.testing.assert_allclose(update.location, plan.step_location, atol=1e-8)
        assert update.t_touchdown == pytest.approx(plan.t_touchdown)


def test_a_clipped_step_lands_earlier_when_that_brings_the_centre_closer() -> None:
    """A fast forward ICP: the box's 0.45 m forward limit clips the step; landing earlier
    (the ICP has diverged less) leaves less error, and the chosen time is the grid's best."""
    icp_now, cop = np.array([0.25, 0.0]), np.array([0.09, 0.08])
    late = adapt_step(0.0, icp_now, cop, W0, 0.35, 0.35, FEET[0], 0.0, 1, LIMITS)
    adapted = adapt_step(0.0, icp_now, cop, W0, 0.35, 0.1, FEET[0], 0.0, 1, LIMITS)
    assert late.error > 0.01  # clipped
    assert adapted.t_touchdown < 0.35 and adapted.error < late.error - 1e-3
    grid = [0.1 + 0.25 * k / 16 for k in range(16)]
    errors = [adapt_step(0.0, icp_now, cop, W0, t, t, FEET[0], 0.0, 1, LIMITS).error for t in grid]
    assert adapted.error == pytest.approx(min(errors))


@pytest.mark.parametrize("yaw", [0.0, 0.4, -1.2])
def test_clip_keeps_the_box_in_the_support_frame(yaw: float) -> None:
    rng = np.random.default_rng(3)
    c, s = math.cos(yaw), math.sin(yaw)
    for _ in range(200):
        ideal = FEET[1] + rng.normal(0, 0.6, 2)
        out = clip_step(ideal, FEET[1], yaw, 0, LIMITS)  # support right, swing left (+y)
        local = np.array([[c, s], [-s, c]]) @ (out - FEET[1])
        assert -LIMITS.max_backward - 1e-12 <= local[0] <= LIMITS.max_forward + 1e-12
        assert LIMITS.min_width - 1e-12 <= local[1] <= LIMITS.max_width + 1e-12
        ideal_local = np.array([[c, s], [-s, c]]) @ (ideal - FEET[1])
        inside = (
            -LIMITS.max_backward <= ideal_local[0] <= LIMITS.max_forward
            and LIMITS.min_width <= ideal_local[1] <= LIMITS.max_width
        )
        if inside:
            np.testing.assert_allclose(out, ideal, atol=1e-12)
