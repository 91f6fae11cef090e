"""``icp.swing_reach``: during a step the held COM height is lowered so that the swing leg
reaches its landing point, with the COM where the LIP puts it at touchdown.

Checked against what it promises, not against its own formula: the LIP's COM at touchdown is
integrated with ``solve_ivp``; at the held height (read back from W_act's vertical force,
f_z = m (g + k_z (z_hold − z)) with the COM at rest vertically) the hip, carried with the COM
to that point, is exactly κ L from the swing ankle placed at the step location.
"""

from __future__ import annotations

import numpy as np
import pytest
from balance_states import MASS, W0, Z
from scipy.integrate import solve_ivp

from wbc.balance.layer import BalanceLayer, BalanceOutput, FeetState
from wbc.balance.lip import com_extrapolate_xy
from wbc.balance.step_planner import StepPlan
from wbc.balance.support import sole_corners
from wbc.config.balance import BalanceParams

L = 0.8  # straight hip–ankle length [m]
ANKLE_Z = 0.08  # ankle above the ground [m]
HIPS_OFFSET = np.array([[0.0, 0.1, -0.05], [0.0, -0.1, -0.05]])  # hips - COM [m]


def test_com_extrapolation_is_the_lip_integrated() -> None:
    c0, v0, p, t = np.array([0.05, -0.02]), np.array([0.4, 0.1]), np.array([0.09, 0.06]), 0.27
    sol = solve_ivp(
        lambda _t, s: np.concatenate([s[2:], W0**2 * (s[:2] - p)]),
        (0.0, t),
        np.concatenate([c0, v0]),
        rtol=1e-11,
        atol=1e-13,
    )
    got = com_extrapolate_xy(*c0, *v0, *p, W0, t)
    np.testing.assert_allclose(got, sol.y[:2, -1], atol=1e-9)


def feet(stance: tuple[bool, bool], com: np.ndarray) -> FeetState:
    centers = np.array([[0.0, 0.1], [0.0, -0.1]])
    corners = tuple(
        sole_corners(np.array([c[0], c[1], 0.0]), np.eye(3), (0.1, 0.05)) for c in centers
    )
    hips = com + HIPS_OFFSET
    ankles = np.column_stack([centers, np.full(2, ANKLE_Z)])
    return FeetState(centers, corners, np.zeros(2), stance, hips, ankles, L)


def update(
    layer: BalanceLayer, t: float, com: np.ndarray, comd: np.ndarray, stance: tuple[bool, bool]
) -> BalanceOutput:
    return layer.update(t, com, comd, feet(stance, com), np.eye(3), np.zeros(3))


def held_height(
    swing_reach: bool,
) -> tuple[BalanceParams, StepPlan, BalanceOutput, np.ndarray, np.ndarray, float]:
    """The layer's plan and output at a tick of single support, and its held COM height."""
    params = BalanceParams(t_s=0.35, swing_reach=swing_reach)
    layer = BalanceLayer(MASS, params)
    com0 = np.array([0.0, 0.0, Z])
    update(layer, 0.0, com0, np.zeros(3), (True, True))  # holds z_ref = Z
    # the ICP (0.12, 0) left the SP: a step of the right foot, planned on the left one
    plan = update(layer, 0.001, com0, np.array([0.12 * W0, 0.0, 0.0]), (True, True)).plan
    assert plan is not None and plan.swing == 1
    # single support 0.1 s later: the COM moved on
    com, comd = np.array([0.05, 0.0, Z]), np.array([0.35, 0.0, 0.0])
    out = update(layer, 0.1, com, comd, (True, False))
    z_hold = com[2] + (out.w_act[2] / MASS - params.g) / params.kz
    return params, plan, out, com, comd, z_hold


def test_without_it_the_stance_leg_alone_bounds_the_height() -> None:
    """The stance (left) hip carried with the COM to the ICP is κ L from its ankle."""
    params, _, out, _, _, z_hold = held_height(False)
    hip = np.append(out.icp + HIPS_OFFSET[0, :2], z_hold + HIPS_OFFSET[0, 2])
    ankle = np.array([0.0, 0.1, ANKLE_Z])
    assert np.linalg.norm(hip - ankle) == pytest.approx(params.leg_extension * L, abs=1e-9)


def test_the_swing_leg_reaches_its_landing_point_at_the_held_height() -> None:
    params, plan, out, com, comd, z_hold = held_height(True)
    assert z_hold < held_height(False)[5] - 0.01  # lowered further for the swing leg
    assert z_hold > Z - params.max_lowering
    sol = solve_ivp(
        lambda _t, s: np.concatenate([s[2:], W0**2 * (s[:2] - out.cop_d)]),
        (0.1, plan.t_touchdown),
        np.concatenate([com[:2], comd[:2]]),
        rtol=1e-11,
        atol=1e-13,
    )
    com_td = sol.y[:2, -1]
    hip = np.append(com_td + HIPS_OFFSET[1, :2], z_hold + HIPS_OFFSET[1, 2])
    ankle = np.append(plan.step_location, ANKLE_Z)
    assert np.linalg.norm(hip - ankle) == pytest.approx(params.leg_extension * L, abs=1e-6)
