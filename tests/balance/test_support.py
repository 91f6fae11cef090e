"""Support geometry of ``wbc.balance.support``: sole rectangles, SP, SZ and the feet axis.

Sole corners are checked against the rectangle built by hand from the yaw angle; the support
polygon against scipy's hull of the contacting corners; the stability zone against the scaled
vertices computed here; the axis projection against a dense sampling of the segment.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import ConvexHull
from scipy.spatial.transform import Rotation

from wbc.balance.support import (
    project_on_feet_axis,
    sole_corners,
    stability_zone,
    support_polygon,
)


def test_sole_corners_yawed_rectangle() -> None:
    rng = np.random.default_rng(0)
    for _ in range(10):
        yaw = float(rng.uniform(-np.pi, np.pi))
        pos = np.array([*rng.normal(size=2), 0.07])
        hx, hy = 0.12, 0.05
        R = Rotation.from_euler("z", yaw).as_matrix()
        corners = sole_corners(pos, R, (hx, hy))
        fwd, left = np.array([np.cos(yaw), np.sin(yaw)]), np.array([-np.sin(yaw), np.cos(yaw)])
        expected = [pos[:2] + sx * hx * fwd + sy * hy * left for sx in (1, -1) for sy in (1, -1)]
        assert corners.shape == (4, 2)
        for e in expected:
            assert np.min(np.linalg.norm(corners - e, axis=1)) < 1e-12
        np.testing.assert_allclose(corners.mean(axis=0), pos[:2], atol=1e-12)


def test_sole_corners_tilted_sole_projects_to_ground() -> None:
    R = Rotation.from_euler("y", 0.3).as_matrix()  # pitched sole: x extent shrinks by cos
    corners = sole_corners(np.zeros(3), R, (0.1, 0.05))
    np.testing.assert_allclose(np.sort(np.abs(corners[:, 0])), [0.1 * np.cos(0.3)] * 4, atol=1e-12)
    np.testing.assert_allclose(np.abs(corners[:, 1]), 0.05, atol=1e-12)


def _feet(yaw: float = 0.0, width: float = 0.2, dx: float = 0.0) -> list[np.ndarray]:
    R = Rotation.from_euler("z", yaw).as_matrix()
    return [
        sole_corners(np.array([dx, width / 2, 0.0]), R, (0.1, 0.05)),
        sole_corners(np.array([-dx, -width / 2, 0.0]), R, (0.1, 0.05)),
    ]


@pytest.mark.parametrize("yaw", [0.0, 0.4])
def test_support_polygon_double_and_single(yaw: float) -> None:
    feet = _feet(yaw, dx=0.07)
    sp = support_polygon(feet, [True, True])
    pts = np.vstack(feet)
    hull = ConvexHull(pts)
    assert sp.area == pytest.approx(hull.volume, rel=1e-12)
    assert {tuple(np.round(v, 12)) for v in sp.vertices} == {
        tuple(np.round(v, 12)) for v in pts[hull.vertices]
    }
    for i, on in enumerate(([True, False], [False, True])):
        single = support_polygon(feet, on)
        assert single.area == pytest.approx(0.2 * 0.1, rel=1e-12)
        assert {tuple(np.round(v, 12)) for v in single.vertices} == {
            tuple(np.round(v, 12)) for v in feet[i]
        }


def test_support_polygon_no_contact_raises() -> None:
    with pytest.raises(ValueError):
        support_polygon(_feet(), [False, False])


@pytest.mark.parametrize("ratio", [0.5, 0.7, 1.0])
def test_stability_zone_is_scaled_sp(ratio: float) -> None:
    feet = _feet(0.2, dx=0.05)
    sp = support_polygon(feet, [True, True])
    sz = stability_zone(sp, ratio)
    # centroid of the hull of two congruent, equally oriented rectangles: midpoint of centres
    c = np.vstack(feet).mean(axis=0)
    np.testing.assert_allclose(sz.vertices, c + ratio * (sp.vertices - c), atol=1e-12)
    assert sz.area == pytest.approx(ratio**2 * sp.area, rel=1e-12)


@pytest.mark.parametrize("ratio", [0.0, -0.2, 1.01])
def test_stability_zone_bad_ratio(ratio: float) -> None:
    with pytest.raises(ValueError):
        stability_zone(support_polygon(_feet(), [True, True]), ratio)


def test_project_on_feet_axis_clipped_segment() -> None:
    rng = np.random.default_rng(3)
    f0, f1 = np.array([0.05, 0.1]), np.array([-0.03, -0.12])
    s = np.linspace(0.0, 1.0, 100001)
    seg = f0 + s[:, None] * (f1 - f0)
    for p in rng.normal(scale=0.3, size=(30, 2)):
        q = project_on_feet_axis(p, f0, f1)
        d = np.linalg.norm(seg - p, axis=1)
        np.testing.assert_allclose(q, seg[np.argmin(d)], atol=2e-5)
        assert float(np.linalg.norm(q - p)) <= float(d.min()) + 1e-12
    beyond = f0 + 2.0 * (f0 - f1) + np.array([0.01, -0.02])
    np.testing.assert_allclose(project_on_feet_axis(beyond, f0, f1), f0, atol=1e-15)
    np.testing.assert_allclose(project_on_feet_axis(f1 - (f0 - f1), f0, f1), f1, atol=1e-15)
