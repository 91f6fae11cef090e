"""Per-foot COP allocation (``wbc.distribution.cop_allocation``) against independent geometry.

* :func:`cop_of_wrench`: the moment about the returned ground point, computed here with a cross
  product, has zero horizontal components;
* :func:`allocate_cops`: the reachable set :math:`\\alpha_0 S_0 + \\alpha_1 S_1` is a Minkowski sum,
  i.e. the hull of all pairwise vertex combinations (built with scipy here); the residual is the
  distance to it, also checked against brute-force sampling of the soles;
* :func:`realizable_alpha_range`: a brute-force scan over α₀ ∈ [0, 1] of that reachability test.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import ConvexHull
from scipy.spatial.transform import Rotation

from wbc.balance.polygon import ConvexPolygon
from wbc.balance.support import sole_corners
from wbc.distribution.cop_allocation import allocate_cops, cop_of_wrench, realizable_alpha_range


def seg_dist(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    ab = b - a
    s = np.clip((p - a) @ ab / (ab @ ab), 0.0, 1.0)
    return float(np.linalg.norm(p - a - s * ab))


def dist_to_hull(p: np.ndarray, pts: np.ndarray) -> float:
    """Euclidean distance from p to the convex hull of pts (0 inside), independent code."""
    hull = ConvexHull(pts)
    if np.all(hull.equations[:, :2] @ p + hull.equations[:, 2] <= 1e-12):
        return 0.0
    v = pts[hull.vertices]
    return min(seg_dist(p, v[i], v[(i + 1) % len(v)]) for i in range(len(v)))


def minkowski_points(alpha: np.ndarray, soles: list[np.ndarray]) -> np.ndarray:
    return np.array([alpha[0] * a + alpha[1] * b for a in soles[0] for b in soles[1]])


#: Precision of allocate_cops' QP solve [m] (0.1 µm: far below anything physical; at the ends of
#: the realizable α range the problem is ill-conditioned, α₁ ~ 1e-3).
QP_TOL = 1e-7


def in_rectangle(p: np.ndarray, corners: np.ndarray, tol: float = 1e-9) -> bool:
    hull = ConvexHull(corners)
    return bool(np.all(hull.equations[:, :2] @ p + hull.equations[:, 2] <= tol))


def make_soles(yaw0: float = 0.0, yaw1: float = 0.3, dx: float = 0.06) -> list[np.ndarray]:
    return [
        sole_corners(
            np.array([dx, 0.11, 0.0]), Rotation.from_euler("z", yaw0).as_matrix(), (0.1, 0.05)
        ),
        sole_corners(
            np.array([-dx, -0.1, 0.0]), Rotation.from_euler("z", yaw1).as_matrix(), (0.1, 0.05)
        ),
    ]


# --- cop_of_wrench ------------------------------------------------------------------------------
def test_cop_of_wrench_zero_horizontal_moment() -> None:
    rng = np.random.default_rng(0)
    for _ in range(30):
        f = np.array([*rng.normal(scale=50, size=2), rng.uniform(200, 900)])
        m = rng.normal(scale=20, size=3)
        com = np.array([*rng.normal(scale=0.1, size=2), rng.uniform(0.5, 1.1)])
        p = cop_of_wrench(np.concatenate([f, m]), com)
        point = np.array([p[0], p[1], 0.0])
        moment_at_p = m + np.cross(com - point, f)
        np.testing.assert_allclose(moment_at_p[:2], 0.0, atol=1e-9)
    # a pure vertical force through the COM has its COP under the COM
    np.testing.assert_allclose(
        cop_of_wrench(np.array([0, 0, 700.0, 0, 0, 0]), np.array([0.2, -0.1, 0.9])), [0.2, -0.1]
    )


# --- allocate_cops -------------------------------------------------------------------------------
@pytest.mark.parametrize("seed", range(6))
def test_allocate_reachable_target_exact(seed: int) -> None:
    rng = np.random.default_rng(seed)
    soles = make_soles(0.0, float(rng.uniform(-0.5, 0.5)))
    polys = [ConvexPolygon.hull(s) for s in soles]
    for _ in range(10):
        a0 = float(rng.uniform(0.05, 0.95))
        alpha = np.array([a0, 1 - a0])
        q = [rng.dirichlet(np.ones(4)) @ s for s in soles]
        target = alpha[0] * q[0] + alpha[1] * q[1]
        cops = allocate_cops(alpha, target, polys)
        for c, s in zip(cops, soles, strict=True):
            assert in_rectangle(c, s)
        np.testing.assert_allclose(alpha @ cops, target, atol=1e-9)


@pytest.mark.parametrize("yaws", [(0.0, 0.0), (0.4, 0.4), (-0.25, -0.25)])
@pytest.mark.parametrize("seed", range(3))
def test_allocate_unreachable_target_is_nearest(seed: int, yaws: tuple[float, float]) -> None:
    rng = np.random.default_rng(10 + seed)
    soles = make_soles(*yaws)
    polys = [ConvexPolygon.hull(s) for s in soles]
    grid_w = np.stack(np.meshgrid(np.linspace(0, 1, 21), np.linspace(0, 1, 21)), -1).reshape(-1, 2)

    def sole_samples(c: np.ndarray) -> np.ndarray:
        u, v = c[1] - c[2], c[3] - c[2]  # two sides from corner 2
        return c[2] + grid_w[:, :1] * u + grid_w[:, 1:] * v

    samples = [sole_samples(s) for s in soles]
    for _ in range(5):
        a0 = float(rng.uniform(0.05, 0.95))
        alpha = np.array([a0, 1 - a0])
        target = rng.normal(scale=0.3, size=2)
        cops = allocate_cops(alpha, target, polys)
        for c, s in zip(cops, soles, strict=True):
            assert in_rectangle(c, s)
        residual = float(np.linalg.norm(alpha @ cops - target))
        exact = dist_to_hull(target, minkowski_points(alpha, soles))
        sums = alpha[0] * samples[0][:, None, :] + alpha[1] * samples[1][None, :, :]
        brute = float(np.min(np.linalg.norm(sums - target, axis=2)))
        assert residual == pytest.approx(exact, abs=1e-9)
        assert exact <= brute + 1e-12 and brute - exact < 6e-3
        assert residual <= brute + 1e-9


@pytest.mark.parametrize("yaws", [(0.0, 0.0), (0.3, 0.3), (0.0, 0.1)])
def test_allocate_at_realizable_range_ends(yaws: tuple[float, float]) -> None:
    """At both ends of the realizable α range (where alpha_split clamps α) the target is hit."""
    rng = np.random.default_rng(30)
    soles = make_soles(*yaws)
    polys = [ConvexPolygon.hull(s) for s in soles]
    pts = np.vstack(soles)
    checked = 0
    for target in rng.uniform(pts.min(axis=0), pts.max(axis=0), size=(30, 2)):
        interval = realizable_alpha_range(target, polys[0], polys[1])
        if interval is None:
            continue
        for a in interval:
            alpha = np.array([a, 1 - a])
            assert reachable(a, target, soles)  # independent: target in the Minkowski sum
            cops = allocate_cops(alpha, target, polys)
            assert float(np.linalg.norm(alpha @ cops - target)) < QP_TOL
            checked += 1
    assert checked > 20


def test_allocate_single_loaded_foot_projects() -> None:
    soles = make_soles()
    polys = [ConvexPolygon.hull(s) for s in soles]
    target = np.array([0.4, 0.3])
    cops = allocate_cops(np.array([1.0, 0.0]), target, polys)
    assert float(np.linalg.norm(cops[0] - target)) == pytest.approx(
        dist_to_hull(target, soles[0]), abs=1e-12
    )
    assert in_rectangle(cops[0], soles[0])


# --- realizable_alpha_range -----------------------------------------------------------------------
def reachable(a0: float, target: np.ndarray, soles: list[np.ndarray]) -> bool:
    return dist_to_hull(target, minkowski_points(np.array([a0, 1 - a0]), soles)) < 1e-9


@pytest.mark.parametrize("seed", range(4))
def test_realizable_alpha_range_vs_scan(seed: int) -> None:
    rng = np.random.default_rng(20 + seed)
    soles = make_soles(float(rng.uniform(-0.3, 0.3)), float(rng.uniform(-0.3, 0.3)))
    polys = [ConvexPolygon.hull(s) for s in soles]
    grid = np.linspace(0.0, 1.0, 101)
    sp_pts = np.vstack(soles)
    seen_none = seen_interval = 0
    for _ in range(12):
        target = rng.uniform(sp_pts.min(axis=0) - 0.03, sp_pts.max(axis=0) + 0.03)
        rng_ab = realizable_alpha_range(target, polys[0], polys[1])
        ok = np.array([reachable(float(a), target, soles) for a in grid])
        if rng_ab is None:
            seen_none += 1
            assert not ok.any()
            assert dist_to_hull(target, sp_pts) > 0.0
            continue
        seen_interval += 1
        lo, hi = rng_ab
        assert 0.0 <= lo <= hi <= 1.0
        for a in (lo, hi, 0.5 * (lo + hi)):
            assert reachable(a, target, soles)
        mid = 0.5 * (lo + hi)
        cops = allocate_cops(np.array([mid, 1 - mid]), target, polys)
        assert float(np.linalg.norm(np.array([mid, 1 - mid]) @ cops - target)) < 1e-9
        inside = (grid >= lo - 1e-9) & (grid <= hi + 1e-9)
        np.testing.assert_array_equal(ok[inside], True)
        far = (grid < lo - 1e-6) | (grid > hi + 1e-6)
        np.testing.assert_array_equal(ok[far], False)
    assert seen_interval > 0


def test_realizable_alpha_range_on_one_sole_only() -> None:
    # Two aligned soles far apart: a target at the left sole centre is reachable only with α0 = 1.
    soles = [
        np.array([[0.1, 0.55], [-0.1, 0.55], [-0.1, 0.45], [0.1, 0.45]]),
        np.array([[0.1, -0.45], [-0.1, -0.45], [-0.1, -0.55], [0.1, -0.55]]),
    ]
    polys = [ConvexPolygon.hull(s) for s in soles]
    lo, hi = realizable_alpha_range(np.array([0.0, 0.5]), polys[0], polys[1])
    # reachable iff the y range a*[0.45,0.55] + (1-a)*[-0.55,-0.45] contains 0.5: a >= 0.95
    assert lo == pytest.approx(0.95, abs=1e-9) and hi == pytest.approx(1.0, abs=1e-12)
    lo, hi = realizable_alpha_range(np.array([0.05, 0.0]), polys[0], polys[1])
    # 0 in a*[0.45,0.55] + (1-a)*[-0.55,-0.45]: a ∈ [0.45, 0.55]
    assert lo == pytest.approx(0.45, abs=1e-9) and hi == pytest.approx(0.55, abs=1e-9)
    assert realizable_alpha_range(np.array([0.3, 0.0]), polys[0], polys[1]) is None
