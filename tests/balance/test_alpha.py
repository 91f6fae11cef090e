"""Leg-contribution coefficients of ``wbc.balance.alpha`` (eqs. 16–18, §4.2).

References: closed forms of eqs. (16)/(17) for points on the feet axis, hand-computed γ on a
rectangular support polygon, a bisection along the ray (with an independent half-plane test)
for the ray exit point, the closed form :math:`1 - (1 - \\beta) e^{\\lambda\\gamma}` of the §4.2
law, a mirror symmetry of the whole configuration, and dense sampling for continuity.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pytest
from scipy.spatial import Delaunay

from wbc.balance.alpha import (
    alpha_from_beta_gamma,
    beta,
    gamma,
    geometric_alpha,
    ray_exit_point,
)
from wbc.balance.polygon import ConvexPolygon

F0 = np.array([0.0, 0.1])  # left foot centre
F1 = np.array([0.0, -0.1])  # right foot centre
HX, HY = 0.1, 0.05
# SP of two 0.2 x 0.1 soles at F0, F1: the rectangle [-0.1, 0.1] x [-0.15, 0.15]
SP = ConvexPolygon.hull(np.array([[0.1, 0.15], [-0.1, 0.15], [-0.1, -0.15], [0.1, -0.15]]))


def inside_rect(p: np.ndarray) -> bool:
    return abs(p[0]) <= 0.1 and abs(p[1]) <= 0.15


def exit_by_bisection(
    origin: np.ndarray, through: np.ndarray, inside: Callable[[np.ndarray], bool]
) -> np.ndarray:
    d = through - origin
    lo, hi = 0.0, 1.0
    while inside(origin + hi * d):
        hi *= 2.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if inside(origin + mid * d):
            lo = mid
        else:
            hi = mid
    return origin + lo * d


def paper_alpha0(b0: float, g: float, lam: float) -> float:
    """§4.2 closed form (β0 ≠ 0.5)."""
    if b0 > 0.5:
        return 1.0 - (1.0 - b0) * math.exp(lam * g)
    return b0 * math.exp(lam * g)


# --- eqs. (16), (17) --------------------------------------------------------------------------
def test_geometric_alpha_on_and_off_axis() -> None:
    rng = np.random.default_rng(0)
    for s in np.linspace(0.0, 1.0, 11):
        com = F0 + s * (F1 - F0)
        np.testing.assert_allclose(geometric_alpha(com, F0, F1), [1 - s, s], atol=1e-14)
    for com in rng.normal(scale=0.2, size=(20, 2)):
        a = geometric_alpha(com, F0, F1)
        assert a.sum() == pytest.approx(1.0, abs=1e-15)
        d0, d1 = np.linalg.norm(com - F0), np.linalg.norm(com - F1)
        assert a[0] / a[1] == pytest.approx(d1 / d0, rel=1e-12)


def test_beta_closed_form() -> None:
    rng = np.random.default_rng(1)
    for xi in rng.normal(scale=0.2, size=(40, 2)):
        b = beta(xi, F0, F1)
        s = min(1.0, max(0.0, (0.1 - xi[1]) / 0.2))  # axis parameter from F0 toward F1
        np.testing.assert_allclose(b, [1 - s, s], atol=1e-14)
        assert b.sum() == pytest.approx(1.0, abs=1e-15)


# --- eq. (18) ---------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("xi", "expected"),
    [
        ((0.06, 0.02), 0.6),  # projection (0, 0.02), exit (0.1, 0.02)
        ((-0.025, -0.05), 0.25),  # projection (0, -0.05), exit (-0.1, -0.05)
        ((0.02, 0.13), 0.6),  # projection clipped to F0 = (0, 0.1), exit (1/30, 0.15)
        ((0.0, 0.125), 0.5),  # beyond the left foot: projection F0, exit (0, 0.15)
        ((0.0, 0.03), 0.0),  # on the axis
        ((0.1, -0.07), 1.0),  # on the boundary
        ((0.15, 0.0), 1.5),  # outside the SP
    ],
)
def test_gamma_hand_computed(xi: tuple[float, float], expected: float) -> None:
    assert gamma(np.array(xi), F0, F1, SP) == pytest.approx(expected, abs=1e-12)


def test_gamma_and_exit_point_vs_bisection_yawed_feet() -> None:
    rng = np.random.default_rng(2)
    yaw = 0.5
    c, s = math.cos(yaw), math.sin(yaw)
    R = np.array([[c, -s], [s, c]])
    f0, f1 = R @ np.array([0.05, 0.11]), R @ np.array([-0.04, -0.1])
    local = np.array([[HX, HY], [-HX, HY], [-HX, -HY], [HX, -HY]])
    corners = np.vstack([f0 + local @ R.T, f1 + local @ R.T])
    sp = ConvexPolygon.hull(corners)
    tri = Delaunay(corners)

    def inside(p: np.ndarray) -> bool:
        return bool(tri.find_simplex(p) >= 0)

    for xi in rng.uniform(-0.25, 0.25, size=(40, 2)):
        seg = f1 - f0
        t = min(1.0, max(0.0, float((xi - f0) @ seg / (seg @ seg))))
        proj = f0 + t * seg
        if np.linalg.norm(xi - proj) < 1e-6:
            continue
        bound = exit_by_bisection(proj, xi, inside)
        np.testing.assert_allclose(ray_exit_point(sp, proj, xi), bound, atol=1e-9)
        expected = np.linalg.norm(xi - proj) / np.linalg.norm(bound - proj)
        assert gamma(xi, f0, f1, sp) == pytest.approx(expected, rel=1e-8)
    assert ray_exit_point(sp, f0, f0) is None


# --- §4.2 law ----------------------------------------------------------------------------------
@pytest.mark.parametrize("blend", [0.0, 0.1])
def test_alpha_sums_to_one_and_equals_beta_on_axis(blend: float) -> None:
    rng = np.random.default_rng(3)
    for b0 in np.concatenate([rng.uniform(0.0, 1.0, 50), [0.0, 1.0, 0.5, 0.47, 0.53]]):
        for g in (0.0, float(rng.uniform(0, 1.2))):
            a = alpha_from_beta_gamma(float(b0), g, -5.0, blend)
            assert a.sum() == pytest.approx(1.0, abs=1e-15)
        a0 = alpha_from_beta_gamma(float(b0), 0.0, -5.0, blend)
        np.testing.assert_allclose(a0, [b0, 1 - b0], atol=1e-8)  # β is clipped to [1e-9, 1-1e-9]


@pytest.mark.parametrize("lam", [-1.0, -5.0, -12.0])
def test_alpha_on_boundary_closed_form(lam: float) -> None:
    for b0 in (0.05, 0.3, 0.49, 0.51, 0.7, 0.95):
        a = alpha_from_beta_gamma(b0, 1.0, lam)
        near = 0 if b0 > 0.5 else 1
        b_near = b0 if near == 0 else 1 - b0
        assert a[near] == pytest.approx(1 - (1 - b_near) * math.exp(lam), abs=1e-14)


def test_alpha_tends_to_one_for_very_negative_lambda() -> None:
    for b0 in (0.2, 0.6, 0.9):
        a = alpha_from_beta_gamma(b0, 1.0, -30.0)
        assert max(a) > 1 - 1e-12
    # the paper's figure: λ = -5, β = 0.5 just off the bisector → 0.9966 on the nearer leg
    assert alpha_from_beta_gamma(0.5 + 1e-9, 1.0, -5.0)[0] == pytest.approx(0.99663, abs=1e-5)


@pytest.mark.parametrize("lam", [0.0, 1.0])
def test_nonnegative_lambda_raises(lam: float) -> None:
    with pytest.raises(ValueError):
        alpha_from_beta_gamma(0.6, 0.5, lam)


@pytest.mark.parametrize("blend", [0.0, 0.1])
def test_mirror_symmetry_swaps_alphas(blend: float) -> None:
    rng = np.random.default_rng(4)
    mirror = np.array([1.0, -1.0])
    f0, f1 = np.array([0.03, 0.1]), np.array([-0.02, -0.12])
    local = np.array([[HX, HY], [-HX, HY], [-HX, -HY], [HX, -HY]])
    sp = ConvexPolygon.hull(np.vstack([f0 + local, f1 + local]))
    sp_m = ConvexPolygon.hull(np.vstack([f0 + local, f1 + local]) * mirror)
    for xi in rng.uniform([-0.1, -0.17], [0.1, 0.17], size=(40, 2)):
        b = beta(xi, f0, f1)
        if abs(b[0] - 0.5) < 1e-9:
            continue
        a = alpha_from_beta_gamma(float(b[0]), gamma(xi, f0, f1, sp), -5.0, blend)
        # mirrored world: the old right foot (mirrored) is now the left foot
        g0, g1, xm = f1 * mirror, f0 * mirror, xi * mirror
        bm = beta(xm, g0, g1)
        am = alpha_from_beta_gamma(float(bm[0]), gamma(xm, g0, g1, sp_m), -5.0, blend)
        np.testing.assert_allclose(am, a[::-1], atol=1e-12)


@pytest.mark.parametrize("blend", [0.0, 0.1])
def test_alpha_continuous_along_ray_to_boundary(blend: float) -> None:
    lam = -5.0
    for origin_y, direction in ((0.04, (1.0, 0.0)), (-0.07, (-1.0, 0.0)), (0.1, (0.6, 0.8))):
        origin = np.array([0.0, origin_y])
        d = np.array(direction)
        bound = exit_by_bisection(origin, origin + 0.01 * d, inside_rect)
        ts = np.linspace(1e-6, 1.0, 801)
        a0 = []
        for t in ts:
            xi = origin + t * (bound - origin)
            b0 = float(beta(xi, F0, F1)[0])
            g = gamma(xi, F0, F1, SP)
            assert g == pytest.approx(t, rel=1e-9, abs=1e-12)
            a0.append(alpha_from_beta_gamma(b0, g, lam, blend)[0])
            if abs(b0 - 0.5) > blend / 2:
                # β is clipped to [1e-9, 1 - 1e-9] inside the law: tolerance 2e-9 at the feet
                assert a0[-1] == pytest.approx(paper_alpha0(b0, t, lam), abs=2e-9)
        jumps = np.abs(np.diff(a0))
        assert jumps.max() <= abs(lam) * (ts[1] - ts[0]) * 1.001


def test_blend_continuity_across_bisector_and_paper_jump() -> None:
    lam, g = -5.0, 0.6
    b0s = np.linspace(0.3, 0.7, 4001)
    blended = np.array([alpha_from_beta_gamma(float(b), g, lam, 0.1)[0] for b in b0s])
    assert np.abs(np.diff(blended)).max() < 2e-3
    assert alpha_from_beta_gamma(0.5, g, lam, 0.1)[0] == pytest.approx(0.5, abs=1e-12)
    outside = np.abs(b0s - 0.5) >= 0.05 + 1e-12
    expected = np.array([paper_alpha0(float(b), g, lam) for b in b0s[outside]])
    np.testing.assert_allclose(blended[outside], expected, atol=1e-12)
    eps = 1e-10
    jump = (
        alpha_from_beta_gamma(0.5 + eps, g, lam, 0.0)[0]
        - alpha_from_beta_gamma(0.5 - eps, g, lam, 0.0)[0]
    )
    assert jump == pytest.approx(1 - math.exp(lam * g), abs=1e-8)


def test_paper_tie_break_on_bisector() -> None:
    xi = np.array([0.06, 0.0])  # equidistant from both feet, gamma = 0.6
    b0 = float(beta(xi, F0, F1)[0])
    assert b0 == 0.5
    a = alpha_from_beta_gamma(b0, gamma(xi, F0, F1, SP), -5.0, blend=0.0)
    assert a[0] == pytest.approx(1 - 0.5 * math.exp(-5.0 * 0.6), abs=1e-12)
