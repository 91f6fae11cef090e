"""Support geometry computed independently of the library, for the touchdown tests (MuJoCo's
sole sites) and the layer tests: sole corners from a site's pose, and how deep a point lies in
their hull or its stability zone (scipy's hull, the paper's 70 % about the hull's area
centroid)."""

from __future__ import annotations

import mujoco
import numpy as np
from scipy.spatial import ConvexHull


def sole_corners(data: mujoco.MjData, site: int, half: tuple[float, float]) -> np.ndarray:
    """The sole's four corners in the ground plane (4, 2) [m], from its site's pose."""
    R = data.site_xmat[site].reshape(3, 3)
    local = np.array([[1, 1, 0], [-1, 1, 0], [-1, -1, 0], [1, -1, 0]]) * [half[0], half[1], 0]
    return (data.site_xpos[site] + local @ R.T)[:, :2]


def area_centroid(points: np.ndarray) -> np.ndarray:
    """Area centroid of the convex hull of ``points`` (n, 2) [m], by the shoelace formula on
    scipy's counter-clockwise vertices."""
    x, y = points[ConvexHull(points).vertices].T
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    cross = x * yn - xn * y
    six_area = 3.0 * cross.sum()
    return np.array([((x + xn) * cross).sum(), ((y + yn) * cross).sum()]) / six_area


def depth_in_hull(points: np.ndarray, p: np.ndarray, ratio: float = 1.0) -> float:
    """Distance [m] of p inside the hull of ``points`` scaled by ``ratio`` about its area
    centroid (the smallest distance to an edge line; negative outside). ``ratio`` 0.7: the
    stability zone."""
    c = area_centroid(points)
    hull = ConvexHull(c + ratio * (points - c))
    return float(-np.max(hull.equations[:, :2] @ p + hull.equations[:, 2]))
