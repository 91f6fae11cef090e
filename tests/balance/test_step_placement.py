"""Capture-aware step placement (``stepping.placement: capture``,
``wbc.balance.step_planner.place_step`` and ``capture_depth``).

The depth is checked against an independent construction: scipy's convex hull of the eight
corners of the two soles (inside ⇔ depth ≥ 0), and its value against the sole-gauge
distance found by a fine brute-force search. The placement is checked against the plain clip
of the paper's ideal step (equal whenever that step is reachable or already captures the
prediction deeply) and, on a diagonal push whose ideal step the box clips sideways, against
the hull of the soles it makes: the clipped ideal leaves the predicted ICP outside the new
polygon, the placed step contains it.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial import ConvexHull, Delaunay

from wbc.balance.step_planner import capture_depth, clip_step, place_step
from wbc.config.balance import StepLimits

HALF = (0.12, 0.055)  # exo12's sole [m]
LIMITS = StepLimits()  # forward [-0.25, 0.45], lateral [0.16, 0.40] [m]


def rot(yaw: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s], [s, c]])


def corners(centre: np.ndarray, yaw: float) -> np.ndarray:
    hx, hy = HALF
    local = np.array([[hx, hy], [-hx, hy], [-hx, -hy], [hx, -hy]])
    return np.asarray(centre, float) + local @ rot(yaw).T


def brute_depth(point: np.ndarray, support: np.ndarray, yaw: float, step: np.ndarray) -> float:
    """The depth of ``point`` in the polygon a step to ``step`` makes (world), by brute force:
    1 minus the smallest sole gauge of (q - s d) over 20001 values of s, in the support sole's
    frame (independent of ``capture_depth``'s exact roots)."""
    to_local = rot(yaw).T
    q, d = to_local @ (point - support), to_local @ (step - support)
    s = np.linspace(0.0, 1.0, 20001)[:, None]
    return float(1.0 - np.max(np.abs(q - s * d) / np.array(HALF), axis=1).min())


def inside_hull(point: np.ndarray, pts: np.ndarray) -> bool:
    return bool(Delaunay(pts[ConvexHull(pts).vertices]).find_simplex(point) >= 0)


def test_depth_sign_is_containment_in_the_hull_of_the_two_soles() -> None:
    rng = np.random.default_rng(3)
    sole = corners(np.zeros(2), 0.0)
    for _ in range(400):
        d = rng.uniform([-0.3, -0.45], [0.5, -0.1])
        q = rng.uniform([-0.3, -0.6], [0.6, 0.15])
        depth = capture_depth(q, d[None, :], HALF)[0]
        if abs(depth) < 1e-9:  # on the boundary
            continue
        assert (depth > 0) == inside_hull(q, np.vstack([sole, sole + d])), (q, d, depth)


def test_depth_is_one_minus_the_sole_gauge_distance_to_the_segment() -> None:
    rng = np.random.default_rng(4)
    s_fine = np.linspace(0.0, 1.0, 20001)
    for _ in range(50):
        d = rng.uniform([-0.3, -0.45], [0.5, -0.1])
        q = rng.uniform([-0.3, -0.6], [0.6, 0.15])
        rest = q[None, :] - s_fine[:, None] * d[None, :]
        gauge = np.max(np.abs(rest) / np.array(HALF), axis=1).min()
        # the brute force's grid misses the minimum by at most the gauge's slope in s, |d|/h,
        # times half its spacing
        bound = max(abs(d[0]) / HALF[0], abs(d[1]) / HALF[1]) * 0.5 / 20000 + 1e-12
        assert capture_depth(q, d[None, :], HALF)[0] == pytest.approx(1.0 - gauge, abs=bound)
    d = np.array([0.2, -0.3])
    assert capture_depth(0.37 * d, d[None, :], HALF)[0] == pytest.approx(1.0)
    corner = d + np.array(HALF) * [1.0, -1.0]  # the moved sole's outer front corner
    assert capture_depth(corner, d[None, :], HALF)[0] == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize("yaw", [0.0, 0.3, -1.1])
def test_a_reachable_or_deeply_captured_step_is_the_papers(yaw: float) -> None:
    support = np.array([0.05, 0.11])
    sole = corners(support, yaw)
    # reachable: the ideal itself; a forward push whose ideal step (0.60, -0.22) the box clips
    # to 0.45 m, leaving the ICP 0.68 deep in the polygon (over the goal 0.5): the clipped
    # ideal, as before
    for predicted_local in ([0.1, -0.12], [0.3, -0.11]):
        predicted = support + rot(yaw) @ predicted_local
        ideal = 2.0 * predicted - support
        clipped = clip_step(ideal, support, yaw, 1, LIMITS)
        placed = place_step(predicted, support, yaw, 1, LIMITS, sole)
        np.testing.assert_allclose(placed, clipped, atol=1e-12)
        np.testing.assert_allclose(
            place_step(predicted, support, yaw, 1, LIMITS), clipped, atol=1e-15
        )


@pytest.mark.parametrize("yaw", [0.0, 0.4])
def test_a_diagonal_step_clipped_sideways_lands_where_it_captures(yaw: float) -> None:
    """Exo12 wbc_qp pushed 40 N s at 337.5°: eq. (7) predicts the ICP 0.18 m ahead of and
    0.40 m to the right of the left (support) sole; the ideal step (0.36, -0.80) is clipped to
    the box's 0.40 m width and keeps its 0.36 m forward part, so the polygon it makes passes
    in front of the ICP."""
    support = np.array([0.05, 0.11])
    sole = corners(support, yaw)
    predicted = support + rot(yaw) @ np.array([0.18, -0.40])
    clipped = clip_step(2.0 * predicted - support, support, yaw, 1, LIMITS)
    placed = place_step(predicted, support, yaw, 1, LIMITS, sole)
    offset_clipped, offset_placed = clipped - support, placed - support
    assert not inside_hull(predicted, np.vstack([sole, sole + offset_clipped]))
    assert inside_hull(predicted, np.vstack([sole, sole + offset_placed]))
    np.testing.assert_allclose(clip_step(placed, support, yaw, 1, LIMITS), placed, atol=1e-12)
    assert brute_depth(predicted, support, yaw, placed) >= 0.5 - 0.05  # the goal, ± tolerance
    assert brute_depth(predicted, support, yaw, clipped) < 0.0


def test_beyond_reach_the_step_goes_as_far_toward_the_icp_as_the_box_allows() -> None:
    support, yaw = np.array([0.0, 0.11]), 0.0
    sole = corners(support, yaw)
    predicted = support + np.array([0.2, -0.52])  # 0.12 m beyond the box's width
    placed = place_step(predicted, support, yaw, 1, LIMITS, sole)
    assert placed[1] - support[1] == pytest.approx(-LIMITS.max_width)
    # every step in the box leaves the ICP outside; none gets it deeper than this one
    forward, lateral = np.meshgrid(
        np.linspace(-LIMITS.max_backward, LIMITS.max_forward, 71),
        -np.linspace(LIMITS.min_width, LIMITS.max_width, 25),
    )
    grid = np.column_stack([forward.ravel(), lateral.ravel()])
    best = capture_depth(predicted - support, grid, HALF).max()
    assert best < 0.0
    assert brute_depth(predicted, support, yaw, placed) >= best - 0.05


def test_adaptation_places_every_touchdown_time_as_one_step_would() -> None:
    """``adapt_step`` with the support sole's corners places the 17 touchdown times at once;
    the same search one time at a time (:func:`place_step`, the brute-force depth, the scan that
    keeps the planned time unless an earlier one is better by 1 mm) picks the same step, and
    the polygon it makes contains eq. (7)'s ICP at that time (scipy hull)."""
    from wbc.balance.lip import icp_extrapolate
    from wbc.balance.step_adaptation import adapt_step

    w0 = math.sqrt(9.81 / 0.835)
    support, yaw = np.array([0.05, 0.11]), 0.05
    sole = corners(support, yaw)
    cop = support + rot(yaw) @ np.array([0.1, -0.05])  # the sole's front right
    for icp in (np.array([0.17, -0.03]), np.array([0.2, -0.0]), np.array([0.12, 0.02])):
        t, t_td, t_first = 0.4, 0.75, 0.65
        update = adapt_step(t, icp, cop, w0, t_td, t_first, support, yaw, 1, LIMITS, sole)
        times = [t_td] + [t_first + (t_td - t_first) * k / 16 for k in range(16)]
        errors, steps = [], []
        for t_k in times:
            predicted = icp_extrapolate(icp, cop, w0, t_k - t)
            step = place_step(predicted, support, yaw, 1, LIMITS, sole)
            errors.append(max(0.0, 1.0 - brute_depth(predicted, support, yaw, step)) * HALF[1])
            steps.append(step)
        best = 0
        if errors[0] > 1e-3:
            for k in range(1, len(times)):
                if errors[k] < errors[best] - 1e-3:
                    best = k
        np.testing.assert_allclose(update.location, steps[best], atol=1e-12)
        assert update.t_touchdown == pytest.approx(times[best])
        assert update.error == pytest.approx(errors[best], abs=5e-5)  # the brute force's grid
        predicted = icp_extrapolate(icp, cop, w0, update.t_touchdown - t)
        np.testing.assert_allclose(update.icp_touchdown, predicted, atol=1e-12)
        landed = sole + (update.location - support)
        assert inside_hull(predicted, np.vstack([sole, landed])) == (update.error < HALF[1])
