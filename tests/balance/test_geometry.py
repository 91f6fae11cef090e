"""Per-phase support geometry: the cache against a fresh computation, rebuilt exactly when the
contact set changes or a stance foot moves beyond the tolerance (the realisable-α facets are
checked against a brute-force scan in ``test_cop_allocation.py``)."""

from __future__ import annotations

import numpy as np
import pytest

from wbc.balance.geometry import (
    GeometryCache,
    SupportGeometry,
    alpha_facets,
    compute_support_geometry,
    minkowski_sum,
    realisable_cop,
)
from wbc.balance.polygon import ConvexPolygon
from wbc.balance.support import sole_corners

HALF = (0.12, 0.055)


def _corners(x: float, y: float, yaw: float = 0.0) -> np.ndarray:
    c, s = np.cos(yaw), np.sin(yaw)
    rotation = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    return sole_corners(np.array([x, y, 0.0]), rotation, HALF)


def _hausdorff(a: ConvexPolygon, b: ConvexPolygon) -> float:
    """Hausdorff distance of two convex polygons (attained at a vertex of one of them) [m]."""
    a_to_b = max(max(0.0, -b.signed_distance(v)) for v in a.vertices)
    b_to_a = max(max(0.0, -a.signed_distance(v)) for v in b.vertices)
    return max(a_to_b, b_to_a)


def test_cache_rebuilds_only_when_it_has_to() -> None:
    cache = GeometryCache(0.7, 0.01, tolerance=5e-4)
    feet = [_corners(0.0, 0.1), _corners(0.0, -0.1)]
    first = cache.get(feet, (True, True))
    assert cache.rebuilds == 1
    # a stance foot wobbling by less than the tolerance: the same object, within tolerance
    wobble = [feet[0] + 3e-4, feet[1] - 2e-4]
    assert cache.get(wobble, (True, True)) is first
    fresh = compute_support_geometry(wobble, (True, True), 0.7, 0.01)
    assert _hausdorff(first.sp, fresh.sp) <= 5e-4 * np.sqrt(2)
    assert _hausdorff(first.sz, fresh.sz) <= 5e-4 * np.sqrt(2)
    assert _hausdorff(first.sp_inner, fresh.sp_inner) <= 5e-4 * np.sqrt(2)
    # beyond the tolerance: rebuilt, and equal to a fresh computation
    moved = [feet[0] + np.array([0.002, 0.0]), feet[1]]
    rebuilt = cache.get(moved, (True, True))
    assert rebuilt is not first and cache.rebuilds == 2
    fresh = compute_support_geometry(moved, (True, True), 0.7, 0.01)
    np.testing.assert_allclose(rebuilt.sp.vertices, fresh.sp.vertices, atol=1e-15)
    # single support: rebuilt; the swing foot moving does not rebuild it
    single = cache.get(moved, (True, False))
    assert cache.rebuilds == 3 and single.alpha_facets is None
    swinging = [moved[0], moved[1] + np.array([0.1, 0.05])]
    swung = cache.get(swinging, (True, False))
    assert cache.rebuilds == 3 and swung.sp is single.sp and swung.sz is single.sz
    # ... but the swing sole's inner polygon follows it (a fresh one, to round-off)
    fresh = compute_support_geometry(swinging, (True, False), 0.7, 0.01)
    np.testing.assert_allclose(
        swung.soles_inner[1].vertices, fresh.soles_inner[1].vertices, atol=1e-15
    )
    assert swung.soles_inner[0] is single.soles_inner[0]
    np.testing.assert_allclose(
        single.sp.vertices, ConvexPolygon.hull(moved[0]).vertices, atol=1e-15
    )
    # touchdown: double support again, rebuilt with the new foot
    landed = cache.get(swinging, (True, True))
    assert cache.rebuilds == 4
    assert landed.sp.contains(swinging[1].mean(axis=0))


def _assert_same(cached: SupportGeometry, fresh: SupportGeometry) -> None:
    """Same polygons (as sets of points: the vertex order may start elsewhere) and facets."""
    pairs = [(cached.sp, fresh.sp), (cached.sz, fresh.sz), (cached.sp_inner, fresh.sp_inner)]
    pairs += list(zip(cached.soles_inner, fresh.soles_inner, strict=True))
    for a, b in pairs:
        assert _hausdorff(a, b) < 1e-8
        assert a.area == pytest.approx(b.area, rel=1e-7)
    if fresh.alpha_facets is None:
        assert cached.alpha_facets is None
        return
    # same set: every facet of one holds every vertex of the other (and vice versa)
    lifted = [
        np.vstack(
            [
                np.column_stack([sole.vertices, np.full(4, 1.0 - i)])
                for i, sole in enumerate(g.soles_inner)
            ]
        )
        for g in (cached, fresh)
    ]
    for facets, points in ((cached.alpha_facets, lifted[1]), (fresh.alpha_facets, lifted[0])):
        assert float((points @ facets[:, :3].T + facets[:, 3]).max()) < 1e-8


def test_zero_tolerance_refresh_equals_a_fresh_computation() -> None:
    """Feet wobbling, sliding, turning and lifting: at every call the cached geometry equals a
    fresh one to round-off; hulls are rebuilt only when the contact set or the SP's structure
    changes."""
    rng = np.random.default_rng(7)
    cache = GeometryCache(0.7, 0.01, tolerance=0.0)
    stance = (True, True)
    drift = np.zeros(3)  # the left foot creeps (x, y, yaw) as a stance foot does in MuJoCo
    for k in range(300):
        drift += rng.normal(scale=(1e-5, 1e-5, 1e-5))
        yaw1 = 0.002 * k  # the right foot turns: the SP's vertex set changes
        feet = [_corners(drift[0], 0.1 + drift[1], drift[2]), _corners(0.0005 * k, -0.1, yaw1)]
        if k == 150:
            stance = (True, False)
        if k == 200:
            stance = (True, True)
        cached = cache.get(feet, stance)
        _assert_same(cached, compute_support_geometry(feet, stance, 0.7, 0.01))
    assert cache.rebuilds + cache.refreshes == 300
    assert 3 <= cache.rebuilds <= 20  # start, lift-off, touchdown, and the SP's new vertices


@pytest.mark.parametrize("seed", range(5))
def test_minkowski_sum_equals_the_hull_of_all_vertex_sums(seed: int) -> None:
    """The O(n + m) edge merge against scipy's hull of every pairwise vertex sum: same area,
    each one's vertices inside the other, same projections of random points."""
    rng = np.random.default_rng(seed)
    for _ in range(40):
        a = ConvexPolygon.hull(rng.normal(size=(rng.integers(3, 8), 2)))
        b = ConvexPolygon.hull(rng.normal(size=(rng.integers(3, 8), 2)) * rng.uniform(0.05, 2))
        got = minkowski_sum(a, b)
        ref = ConvexPolygon.hull((a.vertices[:, None] + b.vertices[None]).reshape(-1, 2))
        assert got.area == pytest.approx(ref.area, rel=1e-9)
        assert min(got.signed_distance(v) for v in ref.vertices) > -1e-9
        assert min(ref.signed_distance(v) for v in got.vertices) > -1e-9
        p = rng.normal(size=2) * 3
        np.testing.assert_allclose(got.project(p), ref.project(p), atol=1e-9)


@pytest.mark.parametrize("alpha0", [0.0, 0.1, 0.37, 0.5, 0.93, 1.0])
def test_realisable_cop_is_the_nearest_point_eq1_reaches(alpha0: float) -> None:
    """Brute force: α₀ p₀ + α₁ p₁ over a grid of COPs in both (yawed) soles; the point returned
    is reachable (within the grid's resolution) and no grid point is nearer the target."""
    soles = [
        ConvexPolygon.hull(sole_corners(np.array([0.05, 0.11, 0.0]), _yaw(0.2), (0.1, 0.04))),
        ConvexPolygon.hull(sole_corners(np.array([-0.05, -0.11, 0.0]), _yaw(-0.1), (0.1, 0.04))),
    ]
    alpha = np.array([alpha0, 1.0 - alpha0])
    facets = alpha_facets(*soles)
    u = np.linspace(0.0, 1.0, 21)
    grids = []
    for sole in soles:
        v = sole.vertices  # a quadrilateral: bilinear grid over it
        s, t = np.meshgrid(u, u)
        s, t = s.ravel()[:, None], t.ravel()[:, None]
        grids.append((1 - s) * ((1 - t) * v[0] + t * v[1]) + s * ((1 - t) * v[3] + t * v[2]))
    reach = (alpha0 * grids[0][:, None] + (1 - alpha0) * grids[1][None]).reshape(-1, 2)
    rng = np.random.default_rng(int(alpha0 * 100))
    for target in rng.uniform(-0.3, 0.3, size=(20, 2)):
        got = realisable_cop(soles, alpha, target, facets)
        nearest = reach[np.argmin(np.linalg.norm(reach - target, axis=1))]
        assert np.linalg.norm(got - target) <= np.linalg.norm(nearest - target) + 1e-9
        assert np.min(np.linalg.norm(reach - got, axis=1)) < 0.012  # grid step ~1 cm


def _yaw(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
