"""The paper's three accumulated pushes (§5), run from ``tasks/paper_scenarios.yaml`` in MuJoCo.

The scenario file is the README's main command; here it is run tick by tick so that every check
uses MuJoCo's own measurements (sole sites, contact forces) beside the layer's decisions:

* at rest α ≈ (0.49, 0.51) as in the paper (0.50 ± 0.015 here: symmetric legs);
* push 1 keeps the ICP inside the SZ with no correction (desired ICP = ICP);
* push 2 takes the ICP out of the SZ but not out of the SP, and the control brings it back to
  the SZ before push 3;
* push 3 takes the ICP out of the SP: one step with the left leg as support; the right sole
  (MuJoCo site) leaves the ground unloaded and lands on the planned location;
* the robot never falls and ends standing in double support with its ICP inside the support
  polygon of the soles MuJoCo reports;
* in double support the measured COP (contact forces) stays inside the measured support polygon.

The pushes are the paper's scaled by 0.8 (see the scenario file's header for why).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pytest

from wbc.balance.cases import BalanceCase
from wbc.balance.contact_plan import Phase
from wbc.balance.geometry import SupportGeometry, compute_support_geometry
from wbc.balance.layer import BalanceOutput
from wbc.balance.lip import cop_for_icp_rate
from wbc.balance.polygon import ConvexPolygon
from wbc.balance.support import sole_corners
from wbc.config.balance import BalanceParams
from wbc.config.scenario import load_scenario
from wbc.control.balance_controller import BalanceController
from wbc.distribution.cop_allocation import realizable_alpha_range
from wbc.sim.controllers import BalanceRun
from wbc.sim.runner import prepare_run

SCENARIO = Path(__file__).resolve().parents[2] / "tasks" / "paper_scenarios.yaml"


@dataclass
class Trace:
    t: list[float] = field(default_factory=list)
    case: list[BalanceCase] = field(default_factory=list)
    phase: list[Phase] = field(default_factory=list)
    icp: list[np.ndarray] = field(default_factory=list)
    icp_d: list[np.ndarray] = field(default_factory=list)
    sz: list[ConvexPolygon] = field(default_factory=list)
    alpha: list[np.ndarray] = field(default_factory=list)
    alpha_law: list[np.ndarray] = field(default_factory=list)
    hold_interval: list[tuple[float, float] | None] = field(default_factory=list)
    planned: list[bool] = field(default_factory=list)
    cop_measured: list[np.ndarray] = field(default_factory=list)
    sp_measured: list[ConvexPolygon] = field(default_factory=list)
    normal_force: list[np.ndarray] = field(default_factory=list)
    right_sole: list[np.ndarray] = field(default_factory=list)
    plans: list = field(default_factory=list)
    touchdowns: list[np.ndarray] = field(default_factory=list)
    geometry_error: list[float] = field(default_factory=list)  # cached vs fresh, per tick [m]
    geometry_builds: int = 0
    fallen: bool = False
    steps: int = 0


@pytest.fixture(scope="module")
def trace() -> Trace:
    scenario = load_scenario(SCENARIO)
    prepared = prepare_run(scenario)
    robot, plant, run, state = prepared.robot, prepared.plant, prepared.controller, prepared.state
    assert isinstance(run, BalanceRun)
    controller = run.controller
    sites = [plant.model.site(name).id for name in ("left_sole", "right_sole")]
    half = robot.sole_half_size()
    out = Trace()
    for _ in range(round(scenario.duration / scenario.control.period)):
        # The soles as MuJoCo has them at the start of the tick.
        soles = [
            sole_corners(plant.data.site_xpos[s], plant.data.site_xmat[s].reshape(3, 3), half)
            for s in sites
        ]
        tau = run.compute(plant.measure())
        b, c = controller.last_balance, controller.last_contacts
        assert b is not None and c is not None
        if b.plan is not None and (not out.plans or out.plans[-1] is not b.plan):
            out.plans.append(b.plan)
        t = state.t
        state = plant.step(tau)
        out.t.append(t)
        out.case.append(b.case)
        out.phase.append(c.phase)
        out.icp.append(b.icp.copy())
        out.icp_d.append(b.icp_d.copy())
        out.sz.append(b.sz)
        out.alpha.append(b.alpha.copy())
        out.alpha_law.append(b.alpha_law.copy())
        out.planned.append(b.plan is not None)
        out.hold_interval.append(_hold_interval(b, controller.layer.params))
        out.cop_measured.append(state.contacts.cop_world[:2].copy())
        out.sp_measured.append(ConvexPolygon.hull(np.vstack(soles)))
        out.normal_force.append(state.contacts.normal_force.copy())
        out.right_sole.append(plant.data.site_xpos[sites[1]].copy())
        if c.touchdown:
            out.touchdowns.append(plant.data.site_xpos[sites[1]][:2].copy())
        out.geometry_error.append(_geometry_error(b.geometry, b.feet_corners, controller))
        if state.fallen:
            out.fallen = True
            break
    out.steps = controller.stepping.steps_taken
    out.geometry_builds = controller.layer.geometry.rebuilds
    return out


def _hold_interval(b: BalanceOutput, params: BalanceParams) -> tuple[float, float] | None:
    """The α₀ interval where eq. (1) realises the hold COP (eq. 10 with ``alpha_hold_gain``,
    in the inner SP), recomputed with :func:`realizable_alpha_range` (brute-force tested)."""
    if b.sp_inner is None or len(b.soles_inner) != 2:
        return None
    hold = b.sp_inner.project(cop_for_icp_rate(b.icp, b.icp_d, b.omega0, params.alpha_hold_gain))
    return realizable_alpha_range(hold, b.soles_inner[0], b.soles_inner[1])


def _hausdorff(a: ConvexPolygon, b: ConvexPolygon) -> float:
    """Hausdorff distance of two convex polygons (attained at a vertex of one of them) [m]."""
    a_to_b = max(max(0.0, -b.signed_distance(v)) for v in a.vertices)
    return max(a_to_b, max(max(0.0, -a.signed_distance(v)) for v in b.vertices))


def _geometry_error(
    cached: SupportGeometry | None, corners: tuple[np.ndarray, ...], controller: BalanceController
) -> float:
    """Largest distance between the layer's per-phase geometry and a fresh computation [m]."""
    assert cached is not None
    params = controller.layer.params
    fresh = compute_support_geometry(corners, cached.stance, params.sz_ratio, params.cop_margin)
    pairs = [(cached.sp, fresh.sp), (cached.sz, fresh.sz), (cached.sp_inner, fresh.sp_inner)]
    pairs += list(zip(cached.soles_inner, fresh.soles_inner, strict=True))
    error = max(_hausdorff(a, b) for a, b in pairs)
    if fresh.alpha_facets is not None:  # the same (COP, α0) set: each holds the other's points
        assert cached.alpha_facets is not None
        for facets, soles in ((cached.alpha_facets, fresh), (fresh.alpha_facets, cached)):
            for alpha0, sole in zip((1.0, 0.0), soles.soles_inner, strict=True):
                lifted = np.column_stack([sole.vertices, np.full(len(sole.vertices), alpha0)])
                error = max(error, float((lifted @ facets[:, :3].T + facets[:, 3]).max()))
    return error


def _window(trace: Trace, t0: float, t1: float) -> np.ndarray:
    t = np.asarray(trace.t)
    return np.where((t >= t0) & (t < t1))[0]


def test_per_phase_geometry_equals_a_fresh_computation_at_every_tick(trace: Trace) -> None:
    """The layer's support geometry, built per contact phase and refreshed on its kept
    structure, equals a from-scratch computation (hulls) at every tick of the pushed run."""
    ticks = len(trace.geometry_error)
    error = max(trace.geometry_error)
    print(f"geometry: {trace.geometry_builds} builds in {ticks} ticks, max error {error:.1e} m")
    # Kept while no corner moved more than the tolerance per axis: every vertex (SP, SZ, inner
    # soles: affine in the corners with unit gain) is then within √2 · tolerance of its place.
    tolerance = BalanceParams().geometry_tolerance
    assert max(trace.geometry_error) <= math.sqrt(2.0) * tolerance + 1e-8
    assert trace.geometry_builds < 0.01 * ticks  # hulls only at contact changes (and rarely)


def test_alpha_at_rest_near_the_papers(trace: Trace) -> None:
    alpha = np.array([trace.alpha[k] for k in _window(trace, 0.5, 1.0)])
    print(f"alpha at rest {alpha.mean(axis=0).round(3)} (paper 0.49, 0.51)")
    assert np.all(np.abs(alpha - 0.5) < 0.015)


def test_push_1_stays_inside_sz_without_correction(trace: Trace) -> None:
    ticks = _window(trace, 1.0, 3.0)
    assert all(trace.case[k] is BalanceCase.INSIDE_SZ for k in ticks)
    for k in ticks:
        np.testing.assert_allclose(trace.icp_d[k], trace.icp[k], atol=1e-12)
    shift = max(np.linalg.norm(trace.icp[k] - trace.icp[ticks[0]]) for k in ticks)
    print(f"push 1: ICP moved {shift * 100:.1f} cm, inside the SZ throughout")
    assert shift > 0.03  # the push really moved the ICP


def test_push_2_leaves_sz_stays_in_sp_and_is_brought_back(trace: Trace) -> None:
    ticks = _window(trace, 3.0, 5.0)
    cases = [trace.case[k] for k in ticks]
    assert BalanceCase.OUTSIDE_SZ in cases
    assert BalanceCase.OUTSIDE_SP not in cases
    first_out = next(k for k in ticks if trace.case[k] is BalanceCase.OUTSIDE_SZ)
    # signed_distance is positive inside: its negative is how far the ICP is out.
    outside = max(-trace.sz[k].signed_distance(trace.icp[k]) for k in ticks)
    back = [-trace.sz[k].signed_distance(trace.icp[k]) for k in _window(trace, 4.5, 5.0)]
    print(
        f"push 2: left the SZ at t = {trace.t[first_out]:.3f} s by up to {outside * 100:.1f} cm;"
        f" before push 3 within {max(back) * 1000:.1f} mm of the SZ"
    )
    assert outside > 0.005
    assert max(back) < 0.002  # on the SZ boundary or inside it


def test_push_3_leaves_sp_and_a_step_is_taken_on_the_left_leg(trace: Trace) -> None:
    ticks = _window(trace, 5.0, 8.0)
    assert BalanceCase.OUTSIDE_SP in [trace.case[k] for k in ticks]
    assert len(trace.plans) == 1, "exactly one step"
    plan = trace.plans[0]
    assert plan.t0 >= 5.0
    assert plan.support == 0 and plan.swing == 1  # left leg support, as in the paper
    swing = [k for k in ticks if trace.phase[k] is Phase.SWING]
    lift = max(trace.right_sole[k][2] for k in swing) - trace.right_sole[ticks[0]][2]
    unloaded = any(trace.normal_force[k][1] == 0.0 for k in swing)
    assert lift > 0.02 and unloaded
    assert trace.steps == 1 and len(trace.touchdowns) == 1
    error = float(np.linalg.norm(trace.touchdowns[0] - plan.step_location))
    print(f"push 3: step planned at t0 = {plan.t0:.3f} s, sole lifted {lift * 100:.1f} cm,")
    print(f"        landed {error * 1000:.1f} mm from the planned location")
    assert error < 0.03


def test_never_falls_and_ends_standing(trace: Trace) -> None:
    assert not trace.fallen
    assert trace.t[-1] > 7.99
    assert trace.phase[-1] is Phase.DOUBLE_SUPPORT
    assert all(f > 0.0 for f in trace.normal_force[-1])
    margin = trace.sp_measured[-1].signed_distance(trace.icp[-1])
    print(f"final ICP {margin * 100:.1f} cm inside the measured support polygon")
    assert margin > 0.0


def test_measured_cop_inside_support_polygon_in_double_support(trace: Trace) -> None:
    ticks = [
        k
        for k in range(len(trace.t))
        if trace.phase[k] is Phase.DOUBLE_SUPPORT and np.all(trace.normal_force[k] > 0.0)
    ]
    assert len(ticks) > 6000
    depth = min(trace.sp_measured[k].signed_distance(trace.cop_measured[k]) for k in ticks)
    print(f"measured COP: at least {depth * 1000:.4f} mm inside the measured SP in double support")
    # On the edge counts as inside: for three ticks after push 3's touchdown the new foot carries
    # 97 % of the load and rolls on its outer edge; the COP is then 0.7 µm outside the rectangle
    # of the sole site (a sole tilted by a fraction of a degree): 10 µm is 1/1000 of cop_margin.
    assert depth > -1e-5


def test_applied_alpha_follows_the_law_within_the_rate_limit_in_push_2(trace: Trace) -> None:
    """Case 2 of push 2: every tick's applied α₀ is the last one moved toward the §4.2 law (kept
    in [alpha_min, 1 - alpha_min]) by at most ``alpha_rate`` Δt, then kept in the interval where
    eq. (1) still realises the COP that brings the ICP back at ``alpha_hold_gain`` (recomputed
    here); and the load split MuJoCo measures,
    R_n0 / (R_n0 + R_n1) (eq. 1's α), is that α."""
    params = BalanceParams()
    ticks = [
        k
        for k in _window(trace, 3.0, 5.0)
        if trace.case[k] is BalanceCase.OUTSIDE_SZ and not trace.planned[k]
    ]
    assert len(ticks) > 100
    dt = trace.t[1] - trace.t[0]
    limit = params.alpha_rate * dt
    held = 0
    for k in ticks:
        previous, law = float(trace.alpha[k - 1][0]), float(trace.alpha_law[k][0])
        target = min(1.0 - params.alpha_min, max(params.alpha_min, law))
        expected = previous + min(limit, max(-limit, target - previous))
        interval = trace.hold_interval[k]
        if interval is not None:
            bounded = min(interval[1], max(interval[0], expected))
            held += abs(bounded - expected) > 1e-9
            expected = bounded
        assert trace.alpha[k][0] == pytest.approx(expected, abs=1e-6), trace.t[k]
    forces = np.array([trace.normal_force[k] for k in ticks])
    measured = forces[:, 0] / forces.sum(axis=1)
    applied = np.array([trace.alpha[k][0] for k in ticks])
    laws = np.array([trace.alpha_law[k][0] for k in ticks])
    gap = np.abs(measured - applied)
    print(
        f"push 2, case 2: {len(ticks)} ticks; law α0 {laws.min():.3f}-{laws.max():.3f}, applied"
        f" {applied.min():.3f}-{applied.max():.3f} (hold guard binding on {held} ticks);"
        f" measured load split within {gap.max():.3f} of the applied α (mean {gap.mean():.4f})"
    )
    assert gap.max() < 0.03
