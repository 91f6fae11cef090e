"""Convex-polygon geometry of ``wbc.balance.polygon`` against independent computations.

References used here never call the code under test: scipy's ``ConvexHull``/``Delaunay`` for
hulls and containment, closed-form point-to-segment distances written below, dense sampling of
polygons and their boundaries for Euclidean projections and distances, fan triangulation for
areas and centroids, and the obtuse-angle (variational) inequality characterising a projection.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import minimize_scalar
from scipy.spatial import ConvexHull, Delaunay

from wbc.balance.polygon import ConvexPolygon, project_onto_segment

SEEDS = list(range(12))


# --- independent helpers ---------------------------------------------------------------------
def seg_dist(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distances from points p (m, 2) to segment [a, b] (closed form, vectorised)."""
    p = np.atleast_2d(p)
    ab = b - a
    denom = float(ab @ ab)
    s = np.zeros(len(p)) if denom == 0.0 else np.clip((p - a) @ ab / denom, 0.0, 1.0)
    return np.linalg.norm(p - (a + s[:, None] * ab), axis=1)


def boundary_dist(p: np.ndarray, verts: np.ndarray) -> np.ndarray:
    """Distance from points p (m, 2) to the closed polygonal boundary through ``verts``."""
    n = len(verts)
    return np.min(np.stack([seg_dist(p, verts[i], verts[(i + 1) % n]) for i in range(n)]), axis=0)


def strictly_inside(p: np.ndarray, verts: np.ndarray) -> np.ndarray:
    """Half-plane test for a CCW convex polygon (strict)."""
    p = np.atleast_2d(p)
    e = np.roll(verts, -1, axis=0) - verts
    cross = e[None, :, 0] * (p[:, None, 1] - verts[None, :, 1]) - e[None, :, 1] * (
        p[:, None, 0] - verts[None, :, 0]
    )
    return np.all(cross > 0.0, axis=1)


def sample_boundary(verts: np.ndarray, per_edge: int) -> np.ndarray:
    n = len(verts)
    s = np.linspace(0.0, 1.0, per_edge, endpoint=False)[:, None]
    return np.vstack([verts[i] + s * (verts[(i + 1) % n] - verts[i]) for i in range(n)])


def sample_inside(verts: np.ndarray, rng: np.random.Generator, count: int) -> np.ndarray:
    """Random convex combinations of the vertices (points of the polygon)."""
    w = rng.dirichlet(np.ones(len(verts)) * 0.5, size=count)
    return w @ verts


def random_points(rng: np.random.Generator) -> np.ndarray:
    n = int(rng.integers(4, 14))
    return rng.uniform(-1.0, 1.0, size=(n, 2)) * rng.uniform(0.2, 1.5, size=2) + rng.normal(size=2)


def fan_area_centroid(verts: np.ndarray) -> tuple[float, np.ndarray]:
    """Area and centroid by triangulating from vertex 0 (independent of the shoelace code)."""
    total, moment = 0.0, np.zeros(2)
    for i in range(1, len(verts) - 1):
        a, b, c = verts[0], verts[i], verts[i + 1]
        u, v = b - a, c - a
        area = 0.5 * abs(u[0] * v[1] - u[1] * v[0])
        total += area
        moment += area * (a + b + c) / 3.0
    return total, moment / total


# --- hull ------------------------------------------------------------------------------------
@pytest.mark.parametrize("seed", SEEDS)
def test_hull_matches_scipy_and_is_ccw(seed: int) -> None:
    rng = np.random.default_rng(seed)
    pts = random_points(rng)
    poly = ConvexPolygon.hull(pts)
    ref = pts[ConvexHull(pts).vertices]
    assert len(poly.vertices) == len(ref)
    for v in ref:
        assert np.min(np.linalg.norm(poly.vertices - v, axis=1)) < 1e-12
    v = poly.vertices
    e0 = np.roll(v, -1, axis=0) - v
    e1 = np.roll(v, -2, axis=0) - np.roll(v, -1, axis=0)
    assert np.all(e0[:, 0] * e1[:, 1] - e0[:, 1] * e1[:, 0] > 0.0)  # every turn is a left turn


def test_hull_collinear_gives_extreme_segment() -> None:
    rng = np.random.default_rng(7)
    a, d = np.array([0.3, -1.2]), np.array([0.6, 0.8])
    s = rng.uniform(-2.0, 3.0, size=9)
    pts = a + s[:, None] * d
    poly = ConvexPolygon.hull(pts)
    assert poly.is_degenerate and len(poly.vertices) == 2
    expected = {tuple(np.round(a + s.min() * d, 12)), tuple(np.round(a + s.max() * d, 12))}
    assert {tuple(np.round(v, 12)) for v in poly.vertices} == expected
    assert poly.area == 0.0
    np.testing.assert_allclose(poly.centroid, a + 0.5 * (s.min() + s.max()) * d, atol=1e-12)


def test_hull_one_point_and_duplicates() -> None:
    p = np.array([0.25, -0.5])
    single = ConvexPolygon.hull(p[None])
    repeated = ConvexPolygon.hull(np.repeat(p[None], 5, axis=0))
    for poly in (single, repeated):
        assert poly.vertices.shape == (1, 2)
        np.testing.assert_array_equal(poly.vertices[0], p)
        assert poly.area == 0.0
    square = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
    poly = ConvexPolygon.hull(np.vstack([square, square, square[:2]]))
    assert len(poly.vertices) == 4
    assert poly.area == pytest.approx(1.0, abs=1e-14)


def test_hull_of_nothing_raises() -> None:
    with pytest.raises(ValueError):
        ConvexPolygon.hull(np.zeros((0, 2)))


# --- area, centroid ----------------------------------------------------------------------------
def test_area_centroid_rectangle_and_triangle() -> None:
    x0, x1, y0, y1 = -0.3, 0.9, 0.2, 0.45
    rect = ConvexPolygon.hull(np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1], [0.1, 0.3]]))
    assert rect.area == pytest.approx((x1 - x0) * (y1 - y0), rel=1e-13)
    np.testing.assert_allclose(rect.centroid, [(x0 + x1) / 2, (y0 + y1) / 2], atol=1e-14)
    tri = np.array([[0.0, 0.0], [2.0, 0.5], [0.7, 1.9]])
    poly = ConvexPolygon.hull(tri)
    u, v = tri[1] - tri[0], tri[2] - tri[0]
    assert poly.area == pytest.approx(0.5 * abs(u[0] * v[1] - u[1] * v[0]), rel=1e-13)
    np.testing.assert_allclose(poly.centroid, tri.mean(axis=0), atol=1e-14)


@pytest.mark.parametrize("seed", SEEDS)
def test_area_centroid_random(seed: int) -> None:
    rng = np.random.default_rng(100 + seed)
    pts = random_points(rng)
    poly = ConvexPolygon.hull(pts)
    area, centroid = fan_area_centroid(pts[ConvexHull(pts).vertices])
    assert poly.area == pytest.approx(ConvexHull(pts).volume, rel=1e-12)
    assert poly.area == pytest.approx(area, rel=1e-12)
    np.testing.assert_allclose(poly.centroid, centroid, atol=1e-12)


# --- containment, signed distance --------------------------------------------------------------
@pytest.mark.parametrize("seed", SEEDS)
def test_contains_matches_delaunay(seed: int) -> None:
    rng = np.random.default_rng(200 + seed)
    pts = random_points(rng)
    poly = ConvexPolygon.hull(pts)
    tri = Delaunay(pts)
    lo, hi = pts.min(axis=0) - 0.3, pts.max(axis=0) + 0.3
    q = rng.uniform(lo, hi, size=(400, 2))
    ref_verts = pts[ConvexHull(pts).vertices]
    q = q[boundary_dist(q, ref_verts) > 1e-7]  # ambiguous within rounding of the boundary
    inside_ref = tri.find_simplex(q) >= 0
    np.testing.assert_array_equal(strictly_inside(q, ref_verts), inside_ref)
    got = np.array([poly.contains(x) for x in q])
    np.testing.assert_array_equal(got, inside_ref)
    assert 0 < inside_ref.sum() < len(q)


@pytest.mark.parametrize("seed", SEEDS)
def test_signed_distance_vs_brute_force(seed: int) -> None:
    rng = np.random.default_rng(300 + seed)
    pts = random_points(rng)
    ref_verts = pts[ConvexHull(pts).vertices]
    poly = ConvexPolygon.hull(pts)
    tri = Delaunay(pts)
    dense = sample_boundary(ref_verts, 4000)
    lo, hi = pts.min(axis=0) - 0.5, pts.max(axis=0) + 0.5
    for x in rng.uniform(lo, hi, size=(60, 2)):
        exact = float(boundary_dist(x, ref_verts)[0])
        sampled = float(np.min(np.linalg.norm(dense - x, axis=1)))
        sign = 1.0 if tri.find_simplex(x) >= 0 else -1.0
        sd = poly.signed_distance(x)
        assert sd == pytest.approx(sign * exact, abs=1e-12)
        assert abs(sd) <= sampled + 1e-12 and abs(sd) >= sampled - 1e-3


def test_point_on_edge_and_vertex() -> None:
    rect = ConvexPolygon.hull(np.array([[-0.5, -0.25], [0.5, -0.25], [0.5, 0.25], [-0.5, 0.25]]))
    for p in ([0.5, 0.0], [0.0, -0.25], [-0.5, 0.125], [0.5, 0.25], [-0.5, -0.25]):
        p = np.array(p)
        assert rect.contains(p)
        assert abs(rect.signed_distance(p)) < 1e-14
        np.testing.assert_allclose(rect.project(p), p, atol=1e-14)
    # A general edge: a point on the segment between two vertices, up to rounding.
    tri = ConvexPolygon.hull(np.array([[0.0, 0.0], [1.3, 0.2], [0.4, 1.1]]))
    on_edge = 0.37 * np.array([1.3, 0.2]) + 0.63 * np.array([0.4, 1.1])
    assert tri.contains(on_edge)
    assert abs(tri.signed_distance(on_edge)) < 1e-14


def test_degenerate_signed_distance_and_contains() -> None:
    a, b = np.array([0.0, 0.0]), np.array([2.0, 1.0])
    seg = ConvexPolygon.hull(np.array([a, b, 0.5 * (a + b)]))
    rng = np.random.default_rng(5)
    for x in rng.uniform(-1.0, 3.0, size=(40, 2)):
        assert seg.signed_distance(x) == pytest.approx(-seg_dist(x, a, b)[0], abs=1e-13)
    assert seg.contains(0.25 * a + 0.75 * b)
    assert not seg.contains(np.array([1.0, 0.0]))
    pt = ConvexPolygon.hull(np.array([[0.3, 0.4]]))
    assert pt.signed_distance(np.array([0.0, 0.0])) == pytest.approx(-0.5, abs=1e-15)
    assert pt.contains(np.array([0.3, 0.4]))
    assert not pt.contains(np.array([0.3, 0.41]))
    np.testing.assert_allclose(pt.project(np.array([5.0, -1.0])), [0.3, 0.4])
    x = np.array([3.0, -2.0])
    proj = seg.project(x)
    res = minimize_scalar(
        lambda s: float(np.linalg.norm(a + s * (b - a) - x)), bounds=(0, 1), method="bounded"
    )
    np.testing.assert_allclose(proj, a + res.x * (b - a), atol=1e-6)


# --- projection, boundary point -----------------------------------------------------------------
@pytest.mark.parametrize("seed", SEEDS)
def test_projection_brute_force_and_variational_inequality(seed: int) -> None:
    rng = np.random.default_rng(400 + seed)
    pts = random_points(rng)
    ref_verts = pts[ConvexHull(pts).vertices]
    poly = ConvexPolygon.hull(pts)
    tri = Delaunay(pts)
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    grid = np.stack(np.meshgrid(*(np.linspace(lo[k], hi[k], 150) for k in range(2))), -1)
    grid = grid.reshape(-1, 2)
    samples = np.vstack([grid[tri.find_simplex(grid) >= 0], sample_boundary(ref_verts, 3000)])
    spacing = float(np.max(hi - lo)) / 149
    ys = np.vstack([sample_inside(ref_verts, rng, 500), ref_verts])
    for x in rng.uniform(lo - 1.0, hi + 1.0, size=(40, 2)):
        proj = poly.project(x)
        d = float(np.linalg.norm(x - proj))
        brute = float(np.min(np.linalg.norm(samples - x, axis=1)))
        assert d <= brute + 1e-12
        assert d >= brute - spacing
        # proj belongs to the polygon and satisfies (x - proj)·(y - proj) <= 0 for all y in it
        assert strictly_inside(proj, ref_verts)[0] or boundary_dist(proj, ref_verts)[0] < 1e-12
        assert np.max((ys - proj) @ (x - proj)) <= 1e-12
        if tri.find_simplex(x) >= 0:
            np.testing.assert_array_equal(proj, x)


@pytest.mark.parametrize("seed", SEEDS[:6])
def test_boundary_point_is_nearest_boundary_point(seed: int) -> None:
    rng = np.random.default_rng(500 + seed)
    pts = random_points(rng)
    ref_verts = pts[ConvexHull(pts).vertices]
    poly = ConvexPolygon.hull(pts)
    dense = sample_boundary(ref_verts, 3000)
    for x in np.vstack([sample_inside(ref_verts, rng, 20), rng.normal(size=(20, 2)) * 2]):
        bp = poly.boundary_point(x)
        assert boundary_dist(bp, ref_verts)[0] < 1e-12
        d = float(np.linalg.norm(x - bp))
        assert d == pytest.approx(float(boundary_dist(x, ref_verts)[0]), abs=1e-12)
        assert d <= float(np.min(np.linalg.norm(dense - x, axis=1))) + 1e-12


def test_project_onto_segment_vs_minimiser() -> None:
    rng = np.random.default_rng(11)
    s = np.linspace(0.0, 1.0, 200001)
    for _ in range(30):
        a, b, p = rng.normal(size=(3, 2))
        q = project_onto_segment(p, a, b)
        pts = a + s[:, None] * (b - a)
        dist = np.linalg.norm(pts - p, axis=1)
        assert float(np.linalg.norm(q - p)) <= float(dist.min()) + 1e-12
        np.testing.assert_allclose(q, pts[np.argmin(dist)], atol=1e-5 * np.linalg.norm(b - a))
    a = np.array([0.2, 0.3])
    np.testing.assert_array_equal(project_onto_segment(np.array([4.0, 1.0]), a, a.copy()), a)


# --- scaled, shrunk -----------------------------------------------------------------------------
@pytest.mark.parametrize("ratio", [0.3, 0.7, 1.0, 1.6])
def test_scaled_about_centroid(ratio: float) -> None:
    rng = np.random.default_rng(13)
    pts = random_points(rng)
    poly = ConvexPolygon.hull(pts)
    _, c = fan_area_centroid(pts[ConvexHull(pts).vertices])
    sc = poly.scaled(ratio)
    np.testing.assert_allclose(sc.vertices, c + ratio * (poly.vertices - c), atol=1e-12)
    assert sc.area == pytest.approx(ratio**2 * ConvexHull(pts).volume, rel=1e-12)
    np.testing.assert_allclose(sc.centroid, c, atol=1e-12)


def _rect(hx: float, hy: float, cx: float = 0.0, cy: float = 0.0) -> np.ndarray:
    return np.array(
        [[cx + hx, cy + hy], [cx - hx, cy + hy], [cx - hx, cy - hy], [cx + hx, cy - hy]]
    )


@pytest.mark.parametrize("margin", [0.0, 0.005, 0.01, 0.03, 0.049])
def test_shrunk_rectangle(margin: float) -> None:
    hx, hy, cx, cy = 0.11, 0.05, 0.3, -0.2
    rect = ConvexPolygon.hull(_rect(hx, hy, cx, cy))
    sh = rect.shrunk(margin)
    expected = _rect(hx - margin, hy - margin, cx, cy)
    assert len(sh.vertices) == 4
    for v in expected:
        assert np.min(np.linalg.norm(sh.vertices - v, axis=1)) < 1e-12
    xs, ys = sh.vertices[:, 0], sh.vertices[:, 1]
    assert xs.max() - xs.min() == pytest.approx(2 * hx - 2 * margin, abs=1e-12)
    assert ys.max() - ys.min() == pytest.approx(2 * hy - 2 * margin, abs=1e-12)
    rng = np.random.default_rng(17)
    sample = np.vstack([sample_inside(sh.vertices, rng, 400), sh.vertices])
    d = boundary_dist(sample, rect.vertices)
    assert np.all(d >= margin - 1e-12)
    # maximality: points of the rectangle at distance > margin from its boundary are kept
    probe = sample_inside(rect.vertices, rng, 2000)
    far = probe[boundary_dist(probe, rect.vertices) > margin + 1e-9]
    assert all(sh.contains(p) for p in far)


def _check_inner_parallel(poly: ConvexPolygon, margin: float) -> None:
    sh = poly.shrunk(margin)
    rng = np.random.default_rng(19)
    pts = (
        sh.vertices
        if len(sh.vertices) < 3
        else np.vstack([sample_inside(sh.vertices, rng, 300), sh.vertices])
    )
    d = boundary_dist(pts, poly.vertices)
    inside = np.array([poly.contains(p) for p in pts])
    assert np.all(inside)
    if len(sh.vertices) >= 3:
        assert np.all(d >= margin - 1e-9)


def test_shrunk_chamfered_square_is_inner_parallel_set() -> None:
    # The 0.1 chamfer edge vanishes under a 0.2 offset: the inner set is the square [0.2, 0.8]².
    chamfered = ConvexPolygon.hull(np.array([[0, 0], [1, 0], [1, 0.9], [0.9, 1], [0, 1]], float))
    _check_inner_parallel(chamfered, 0.2)
    sh = chamfered.shrunk(0.2)
    assert sh.area == pytest.approx(0.36, abs=1e-12)
    for v in _rect(0.3, 0.3, 0.5, 0.5):
        assert np.min(np.linalg.norm(sh.vertices - v, axis=1)) < 1e-12


@pytest.mark.parametrize("seed", SEEDS)
def test_shrunk_random_polygon_is_inner_parallel_set(seed: int) -> None:
    rng = np.random.default_rng(600 + seed)
    pts = random_points(rng)
    poly = ConvexPolygon.hull(pts)
    ref_verts = pts[ConvexHull(pts).vertices]
    probe = sample_inside(ref_verts, rng, 3000)
    depth = boundary_dist(probe, ref_verts)
    margin = float(rng.uniform(0.1, 0.8)) * float(depth.max())
    sh = poly.shrunk(margin)
    if len(sh.vertices) >= 3:
        _check_inner_parallel(poly, margin)
    far = probe[depth > margin + 1e-9]
    assert len(far) > 0
    assert all(sh.contains(p, tolerance=1e-9) for p in far)


@pytest.mark.parametrize("margin", [0.07, 0.099])
def test_shrunk_too_large_margin_collapses(margin: float) -> None:
    # min(hx, hy) < margin: the inner parallel set is empty (not a mirrored rectangle)
    rect = ConvexPolygon.hull(_rect(0.1, 0.05))
    sh = rect.shrunk(margin)
    assert sh.vertices.shape == (1, 2)
    np.testing.assert_allclose(sh.vertices[0], [0.0, 0.0], atol=1e-12)


def test_shrunk_margin_beyond_both_half_sizes_collapses() -> None:
    rect = ConvexPolygon.hull(_rect(0.1, 0.05, 0.4, 0.2))
    sh = rect.shrunk(0.11)
    assert sh.vertices.shape == (1, 2)
    np.testing.assert_allclose(sh.vertices[0], [0.4, 0.2], atol=1e-12)
