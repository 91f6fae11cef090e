"""The ICP layer (``wbc.balance.layer.BalanceLayer``) on two flat rectangular soles.

Feet at (0, ±0.1), soles 0.2 x 0.1 m: SP = [-0.1, 0.1] x [-0.15, 0.15], SZ its 70 % scaling,
the inner SP (soles shrunk by the 1 cm COP margin) = [-0.09, 0.09] x [-0.14, 0.14]. All
projections onto these boxes are clippings computed here; the ICP, eq. (10), eq. (13) and the
step extrapolation of eq. (7) (numerically integrated) are recomputed independently.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from balance_states import MASS, W0, G, Z, feet_state
from scipy.integrate import solve_ivp
from scipy.spatial import Delaunay
from support_geometry import depth_in_hull

from wbc.balance.cases import BalanceCase
from wbc.balance.layer import BalanceLayer, BalanceOutput
from wbc.config.balance import BalanceParams

SP_BOX = np.array([0.1, 0.15])
SZ_BOX = 0.7 * SP_BOX
INNER_BOX = np.array([0.09, 0.14])


def clip_box(p: np.ndarray, half: np.ndarray) -> np.ndarray:
    return np.clip(p, -half, half)


def realisable_box(p: np.ndarray, alpha0: float) -> np.ndarray:
    """Nearest point to p of α₀ S₀ ⊕ (1 − α₀) S₁ (eq. 1) for the inner soles
    [-0.09, 0.09] x [0.06, 0.14] and its mirror: the box x ∈ [-0.09, 0.09],
    y ∈ [0.2 α₀ − 0.14, 0.2 α₀ − 0.06]."""
    lo = np.array([-0.09, 0.2 * alpha0 - 0.14])
    hi = np.array([0.09, 0.2 * alpha0 - 0.06])
    return np.clip(p, lo, hi)


def state_for_icp(
    xi: np.ndarray, com_xy: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray]:
    com_xy = np.zeros(2) if com_xy is None else com_xy
    com = np.array([com_xy[0], com_xy[1], Z])
    comd = np.array([*(W0 * (xi - com_xy)), 0.0])  # eq. (2) inverted
    return com, comd


def run(
    layer: BalanceLayer, t: float, xi: np.ndarray, com_xy: np.ndarray | None = None
) -> BalanceOutput:
    com_xy = np.zeros(2) if com_xy is None else np.asarray(com_xy, float)
    com, comd = state_for_icp(np.asarray(xi, float), com_xy)
    return layer.update(t, com, comd, feet_state(), np.eye(3), np.zeros(3))


def check_correction_force(out: BalanceOutput) -> None:
    f = MASS * G / Z * (out.com[:2] - out.cop_d)  # eq. (13)
    np.testing.assert_allclose(out.w_corr, [f[0], f[1], 0, 0, 0, 0], atol=1e-10)


def test_at_rest_at_centre() -> None:
    layer = BalanceLayer(MASS)
    out = run(layer, 0.0, np.zeros(2))
    assert out.case is BalanceCase.INSIDE_SZ
    assert out.omega0 == pytest.approx(W0, rel=1e-14)
    np.testing.assert_allclose(out.icp, 0.0, atol=1e-15)
    np.testing.assert_allclose(out.icp_d, out.icp, atol=1e-15)
    np.testing.assert_allclose(out.cop_d, out.icp, atol=1e-15)
    np.testing.assert_allclose(out.w_corr, 0.0, atol=1e-12)
    np.testing.assert_allclose(out.alpha, [0.5, 0.5], atol=1e-12)
    assert out.gamma == pytest.approx(0.0, abs=1e-15)
    # upright trunk at its reference height: the legs carry the weight only
    np.testing.assert_allclose(out.w_act, [0, 0, MASS * G, 0, 0, 0], atol=1e-9)
    assert out.plan is None
    # the reported polygons are the boxes computed by hand
    assert out.sp.area == pytest.approx(4 * SP_BOX.prod(), rel=1e-12)
    assert out.sz.area == pytest.approx(4 * SZ_BOX.prod(), rel=1e-12)
    assert out.sp_inner.area == pytest.approx(4 * INNER_BOX.prod(), rel=1e-12)


def test_output_sets_every_field() -> None:
    out = run(BalanceLayer(MASS), 0.0, np.array([0.03, 0.02]))
    assert set(vars(out)) == {f.name for f in dataclasses.fields(BalanceOutput)}
    assert dataclasses.replace(out, k_icp=1.0).k_icp == 1.0


def test_moving_inside_sz_no_correction() -> None:
    layer = BalanceLayer(MASS)
    com_xy, xi = np.array([0.01, -0.02]), np.array([0.05, 0.07])
    out = run(layer, 0.0, xi, com_xy)
    np.testing.assert_allclose(out.icp, xi, atol=1e-14)
    assert out.case is BalanceCase.INSIDE_SZ
    np.testing.assert_allclose(out.icp_d, xi, atol=1e-14)
    np.testing.assert_allclose(out.cop_d, xi, atol=1e-14)
    # F = m g / z (x - ξ) = -m ω0 ẋ for this COP
    v = out.comd[:2]
    np.testing.assert_allclose(out.w_corr[:2], -MASS * W0 * v, atol=1e-10)
    check_correction_force(out)


@pytest.mark.parametrize("mode", ["open_loop", "closed_loop"])
@pytest.mark.parametrize("k_icp", [1.0, 100.0])
@pytest.mark.parametrize("xi", [(0.085, 0.02), (0.09, 0.13), (-0.02, -0.14), (-0.075, 0.11)])
def test_between_sz_and_sp(xi: tuple[float, float], k_icp: float, mode: str) -> None:
    layer = BalanceLayer(MASS, BalanceParams(k_icp=k_icp, mode=mode))
    xi_v = np.array(xi)
    out = run(layer, 0.0, xi_v, np.array([0.01, 0.0]))
    assert out.case is BalanceCase.OUTSIDE_SZ
    icp_d = clip_box(xi_v, SZ_BOX)  # Euclidean projection onto the SZ box
    np.testing.assert_allclose(out.icp_d, icp_d, atol=1e-12)
    cop_raw = xi_v - (k_icp / W0) * (icp_d - xi_v)  # eq. (10)
    np.testing.assert_allclose(out.cop_d_raw, cop_raw, atol=1e-12)
    if mode == "open_loop":  # the law as computed, the COP projected onto the inner SP
        np.testing.assert_allclose(out.alpha, out.alpha_law, atol=1e-15)
        np.testing.assert_allclose(out.cop_d, clip_box(cop_raw, INNER_BOX), atol=1e-12)
        check_correction_force(out)
        assert out.plan is None
        return
    # the first tick applies the law (kept in [alpha_min, 1 - alpha_min]), and the COP is moved
    # to the nearest point eq. (1) realises with it
    # kept where eq. (1) realises the hold COP (eq. 10 with alpha_hold_gain, in the inner SP):
    # h_y in [0.2 α₀ − 0.14, 0.2 α₀ − 0.06]
    law = float(np.clip(out.alpha_law[0], 0.1, 0.9))
    k_hold = BalanceParams().alpha_hold_gain
    hold = clip_box(xi_v - (k_hold / W0) * (icp_d - xi_v), INNER_BOX)
    law = float(np.clip(law, (hold[1] + 0.06) / 0.2, (hold[1] + 0.14) / 0.2))
    np.testing.assert_allclose(out.alpha, [law, 1.0 - law], atol=1e-9)
    np.testing.assert_allclose(out.cop_d, realisable_box(cop_raw, law), atol=1e-9)
    check_correction_force(out)
    assert out.plan is None


def _eq7(xi0: np.ndarray, cop: np.ndarray, t: float) -> np.ndarray:
    sol = solve_ivp(lambda _t, x: W0 * (x - cop), (0, t), xi0, rtol=1e-12, atol=1e-14)
    return sol.y[:, -1]


def test_outside_sp_plan_created_and_held_until_finish_step() -> None:
    params = BalanceParams(mode="closed_loop")
    layer = BalanceLayer(MASS, params)
    xi0 = np.array([0.2, 0.03])
    out = run(layer, 1.0, xi0, np.array([0.05, 0.0]))
    assert out.case is BalanceCase.OUTSIDE_SP
    plan = out.plan
    assert plan is not None and plan.t0 == 1.0
    assert plan.support == 0 and plan.swing == 1  # the ICP is nearer the left foot
    np.testing.assert_allclose(plan.icp_t0, xi0, atol=1e-14)
    assert np.all(np.abs(plan.cop_t0) <= SP_BOX + 1e-12)  # a COP the feet can realise
    np.testing.assert_allclose(plan.icp_predicted, _eq7(xi0, plan.cop_t0, params.t_s), rtol=1e-9)
    # the step is clipped: the desired ICP is the centre of the clipped step's polygon
    np.testing.assert_allclose(
        plan.icp_target, 0.5 * (plan.step_location + np.array([0.0, 0.1])), atol=1e-14
    )
    np.testing.assert_allclose(out.icp_d, plan.icp_target, atol=1e-14)
    assert np.all(np.abs(out.cop_d) <= INNER_BOX + 1e-12)
    check_correction_force(out)
    location = plan.step_location.copy()
    # the ICP moves (even back inside, or nearer the other foot): the plan is held
    for t, xi in ((1.01, (0.25, -0.02)), (1.02, (0.0, -0.05)), (1.03, (-0.3, -0.2))):
        out = run(layer, t, np.array(xi))
        assert out.plan is not None and out.plan.t0 == 1.0
        np.testing.assert_array_equal(out.plan.step_location, location)
        np.testing.assert_array_equal(out.icp_d, plan.icp_target)
        check_correction_force(out)
    layer.finish_step()
    out = run(layer, 1.5, np.array([0.0, 0.01]))
    assert out.plan is None and out.case is BalanceCase.INSIDE_SZ
    xi1 = np.array([-0.03, -0.2])
    out = run(layer, 2.0, xi1)
    assert out.case is BalanceCase.OUTSIDE_SP
    assert out.plan is not None and out.plan.t0 == 2.0 and out.plan.support == 1
    np.testing.assert_allclose(
        out.plan.icp_predicted, _eq7(xi1, out.plan.cop_t0, params.t_s), rtol=1e-9
    )


@pytest.mark.parametrize("margin", [0.0, 0.02])
def test_open_loop_holds_the_plan_cop_the_step_margin_inside_the_support_sole(
    margin: float,
) -> None:
    """``mode: open_loop`` holds X_COP,0 through the step: with ``step_cop_margin`` m it is
    the nearest point to the ICP of the left inner sole [-0.09, 0.09] x [0.06, 0.14] shrunk by
    m (a clipping here), eq. (7) is extrapolated from it (integrated), and the single support
    applies exactly that COP."""
    params = BalanceParams(step_cop_margin=margin)
    layer = BalanceLayer(MASS, params)
    xi0 = np.array([0.2, 0.03])
    out = run(layer, 1.0, xi0, np.array([0.05, 0.0]))
    plan = out.plan
    assert plan is not None and plan.support == 0
    sole = (np.array([-0.09 + margin, 0.06 + margin]), np.array([0.09 - margin, 0.14 - margin]))
    np.testing.assert_allclose(plan.cop_t0, np.clip(xi0, *sole), atol=1e-12)
    np.testing.assert_allclose(plan.icp_predicted, _eq7(xi0, plan.cop_t0, params.t_s), rtol=1e-9)
    single = layer.update(
        1.2,
        *state_for_icp(np.array([0.25, 0.0])),
        feet_state((True, False)),
        np.eye(3),
        np.zeros(3),
    )
    np.testing.assert_allclose(single.cop_d, plan.cop_t0, atol=1e-12)


@pytest.mark.parametrize("margin", [0.0, 0.02])
def test_follow_puts_the_step_cop_at_the_support_sole_point_nearest_the_icp_now(
    margin: float,
) -> None:
    """``step_cop: follow``: from the plan to touchdown the COP is the point of the support's
    inner sole [-0.09, 0.09] x [0.06, 0.14], shrunk by ``step_cop_margin``, nearest the ICP of
    this tick (a clipping here), where ``hold`` keeps X_COP,0."""
    params = BalanceParams(step_cop="follow", step_cop_margin=margin)
    layer = BalanceLayer(MASS, params)
    xi0 = np.array([0.2, 0.03])
    plan = run(layer, 1.0, xi0, np.array([0.05, 0.0])).plan
    assert plan is not None and plan.support == 0
    sole = (np.array([-0.09 + margin, 0.06 + margin]), np.array([0.09 - margin, 0.14 - margin]))
    np.testing.assert_allclose(plan.cop_t0, np.clip(xi0, *sole), atol=1e-12)  # eq. (7)'s
    for t, xi, stance in (
        (1.1, (0.25, 0.12), (True, True)),  # the weight shift
        (1.2, (0.25, 0.0), (True, False)),
        (1.3, (-0.2, 0.3), (True, False)),
    ):
        out = layer.update(
            t, *state_for_icp(np.array(xi)), feet_state(stance), np.eye(3), np.zeros(3)
        )
        assert out.plan is plan
        np.testing.assert_allclose(out.cop_d, np.clip(xi, *sole), atol=1e-12)


@pytest.mark.parametrize("step_cop", ["hold", "follow"])
def test_follow_keeps_a_drift_along_the_sole_edge_from_growing(step_cop: str) -> None:
    """A LIP in single support on the left sole (the layer in the loop at 1 kHz, eq. (5)
    integrated in 0.1 ms sub-steps), its ICP beyond the sole's front edge and a disturbance
    δ = 0.1 m/s along that edge (a push that goes on). With ``follow`` the COP slides with the
    ICP along the edge: ξ − p stays normal to it, so the distance from the edge grows as
    d₀ e^{ωt} and the drift along it only as δ t. With ``hold`` (X_COP,0 fixed) the drift grows
    as δ (e^{ωt} − 1)/ω, eq. (5)'s closed form."""
    layer = BalanceLayer(MASS, BalanceParams(step_cop=step_cop))
    xi0 = np.array([0.2, 0.1])
    plan = run(layer, 0.0, xi0, np.array([0.05, 0.0])).plan
    assert plan is not None and plan.support == 0
    np.testing.assert_allclose(plan.cop_t0, [0.09, 0.1], atol=1e-12)
    delta, duration, dt = np.array([0.0, 0.1]), 0.3, 1e-4
    stance = feet_state((True, False))
    xi = xi0.copy()
    for k in range(1, round(duration / 1e-3) + 1):
        out = layer.update(k * 1e-3, *state_for_icp(xi), stance, np.eye(3), np.zeros(3))
        for _ in range(10):
            xi = xi + dt * (W0 * (xi - out.cop_d) + delta)
    growth = np.exp(W0 * duration)  # 300 ticks of 1 ms integrated from ξ₀
    np.testing.assert_allclose(xi[0] - 0.09, 0.11 * growth, rtol=2e-3)  # off the front edge
    expected = duration if step_cop == "follow" else (growth - 1.0) / W0
    np.testing.assert_allclose(xi[1] - 0.1, delta[1] * expected, rtol=5e-3)  # along it


def test_capture_placement_steps_with_the_foot_whose_step_captures_deeper() -> None:
    """ICP (0.15, -0.01): the right foot is the nearer. The box clips either foot's step at
    0.45 m forward; with the left foot as support, eq. (7)'s prediction lies deeper in the
    polygon its step makes (94 mm inside it against 67 mm, in scipy's hull of the eight
    corners). ``placement: capture`` takes the left foot, ``clip`` the nearest; each plan's
    X_COP,0 is its support's inner sole point nearest the ICP, and its prediction eq. (7)
    integrated from there."""
    xi0 = np.array([0.15, -0.01])
    plans = {}
    for placement in ("clip", "capture"):
        layer = BalanceLayer(MASS, BalanceParams(t_s=0.35), placement)  # type: ignore[arg-type]
        plan = run(layer, 1.0, xi0).plan
        assert plan is not None
        plans[placement] = plan
    assert plans["clip"].support == 1 and plans["capture"].support == 0
    boxes = {0: ([-0.09, 0.06], [0.09, 0.14]), 1: ([-0.09, -0.14], [0.09, -0.06])}
    centres = {0: np.array([0.0, 0.1]), 1: np.array([0.0, -0.1])}
    depths = {}
    for placement, plan in plans.items():
        np.testing.assert_allclose(plan.cop_t0, np.clip(xi0, *boxes[plan.support]), atol=1e-12)
        np.testing.assert_allclose(plan.icp_predicted, _eq7(xi0, plan.cop_t0, 0.35), rtol=1e-9)
        sole = np.array([[sx * 0.1, sy * 0.05] for sx in (-1, 1) for sy in (-1, 1)])
        support = centres[plan.support] + sole
        landed = plan.step_location + sole
        depths[placement] = depth_in_hull(np.vstack([support, landed]), plan.icp_predicted)
    print(
        f"prediction inside its polygon: clip {depths['clip'] * 1e3:.1f} mm, capture "
        f"{depths['capture'] * 1e3:.1f} mm"
    )
    assert depths["capture"] > depths["clip"]


def test_no_step_planned_in_single_support() -> None:
    layer = BalanceLayer(MASS)
    com, comd = state_for_icp(np.array([0.0, -0.2]))
    out = layer.update(0.0, com, comd, feet_state((True, False)), np.eye(3), np.zeros(3))
    assert out.case is BalanceCase.OUTSIDE_SP  # SP = the left sole [-0.1, 0.1] x [0.05, 0.15]
    assert out.sp.area == pytest.approx(0.02, rel=1e-12)
    assert out.plan is None
    np.testing.assert_array_equal(out.alpha, [1.0, 0.0])
    assert out.cop_d[1] >= 0.06 - 1e-12  # on the left inner sole


def test_applied_alpha_follows_the_law_through_the_rate_limit() -> None:
    """Ticks of 1 ms with the ICP jumping near the left sole's edge: the applied α₀ moves toward
    the §4.2 law by exactly ``alpha_rate`` Δt per tick until it meets it, then equals it (the
    COP-hold guard off: ``alpha_hold_gain`` = 0)."""
    params = BalanceParams(mode="closed_loop", alpha_hold_gain=0.0)
    layer = BalanceLayer(MASS, params)
    run(layer, 0.0, np.zeros(2))  # at rest: α = (0.5, 0.5)
    xi = np.array([0.085, 0.12])  # outside the SZ, inside the SP, near the left foot
    dt, previous = 1e-3, 0.5
    reached = None
    for k in range(1, 200):
        out = run(layer, k * dt, xi)
        target = min(1.0 - params.alpha_min, max(params.alpha_min, out.alpha_law[0]))
        limit = params.alpha_rate * dt
        expected = previous + float(np.clip(target - previous, -limit, limit))
        assert out.alpha[0] == pytest.approx(expected, abs=1e-12)
        assert out.alpha.sum() == pytest.approx(1.0, abs=1e-15)
        if reached is None and abs(out.alpha[0] - target) < 1e-12:
            reached = k
        previous = float(out.alpha[0])
    assert reached is not None and reached > 10  # the limit was active, then the law was met
    # and the COP is where eq. (1) can put it with the applied α
    np.testing.assert_allclose(out.cop_d, realisable_box(out.cop_d_raw, out.alpha[0]), atol=1e-12)


def test_cop_during_a_step_brings_the_icp_to_the_target_at_touchdown() -> None:
    """A LIP (eq. 5, integrated at 1 kHz) stepping with the layer in the loop: the push goes on
    after t0 (an extra ICP drift), and the COP of eq. (10) with the time-to-touchdown gain still
    brings the ICP to the planned polygon centre at touchdown; the open-loop hold of the COP at
    t0 (eq. 7 alone) would miss it by the drift's growth."""
    params = BalanceParams(t_s=0.35, mode="closed_loop")
    layer = BalanceLayer(MASS, params)
    out = run(layer, 0.0, np.array([0.09, 0.05]))
    xi = np.array([0.102, 0.05])
    out = run(layer, 0.001, xi)
    plan = out.plan
    assert plan is not None
    dt, t, drift = 1e-4, 0.001, np.array([0.0, 0.3])  # push: extra ICP velocity [m/s] for 30 ms
    xi_open = xi.copy()
    stance = feet_state((True, False))
    while t < plan.t_touchdown - 1e-9:
        com, comd = state_for_icp(xi)
        out = layer.update(t, com, comd, stance, np.eye(3), np.zeros(3))
        extra = drift if t < plan.t0 + 0.03 else 0.0
        # sub-steps of eq. (5) with the tick's COP held
        for _ in range(10):
            xi = xi + dt * (W0 * (xi - out.cop_d) + extra)
            xi_open = xi_open + dt * (W0 * (xi_open - plan.cop_t0) + extra)
        t += 10 * dt
    error = float(np.linalg.norm(xi - plan.icp_target))
    error_open = float(np.linalg.norm(xi_open - plan.icp_predicted))
    print(
        f"ICP at touchdown {error * 1000:.1f} mm from the target (open loop {error_open * 1e3:.0f})"
    )
    assert error < 0.005
    assert error_open > 10 * error


def _in_hull(points: np.ndarray, p: np.ndarray) -> bool:
    return bool(Delaunay(points).find_simplex(p) >= 0)


@pytest.mark.parametrize(
    ("xi0", "expected"),
    [((0.11, 0.0), True), ((0.0, 0.16), False)],
    ids=["forward: the step captures", "sideways over the stance foot: beyond reach"],
)
def test_a_step_beyond_reach_is_reported(xi0: tuple[float, float], expected: bool) -> None:
    """``within_reach``: eq. (7)'s prediction (integrated here) against the hull of the
    support sole and the swing sole at the clipped step (soles built here), by Delaunay. The
    presets' step time t_s = 0.35 s (the paper's 1 s puts both predictions out of reach)."""
    layer = BalanceLayer(MASS, BalanceParams(t_s=0.35))
    out = run(layer, 1.0, np.array(xi0))
    plan = out.plan
    assert out.case is BalanceCase.OUTSIDE_SP and plan is not None
    predicted = _eq7(np.array(xi0), plan.cop_t0, layer.params.t_s)
    support = np.array([[0.0, 0.1], [0.0, -0.1]])[plan.support]
    half = np.array([0.1, 0.05])
    box = np.array([[sx, sy] for sx in (-1, 1) for sy in (-1, 1)]) * half
    swing_centre = plan.step_location
    corners = np.vstack([support + box, swing_centre + box])
    assert _in_hull(corners, predicted) is expected
    assert plan.within_reach is expected
    assert layer.plans_beyond_reach == (0 if expected else 1)
    layer.reset()
    assert layer.plans_beyond_reach == 0
