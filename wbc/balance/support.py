"""Support geometry: sole rectangles, support polygon (SP), stability zone (SZ), feet axis.

The SP is the convex hull of the soles in contact (any number of feet, single support included).
The SZ is the SP scaled about its centroid by ``ratio``: the paper's "70 % of the support polygon".
We read 70 % as a **linear** scale factor (the issue's "SP scaled about its centroid, 70 %"); an
area of 70 % would be the linear factor :math:`\\sqrt{0.7} \\approx 0.837` — pass that ratio for
the area reading.
"""

from __future__ import annotations

import numpy as np

from wbc.balance.polygon import ConvexPolygon, project_onto_segment

__all__ = [
    "project_on_feet_axis",
    "sole_corners",
    "sole_corners_local",
    "stability_zone",
    "support_polygon",
]


def sole_corners(
    position_world: np.ndarray, rotation_world: np.ndarray, half_size: tuple[float, float]
) -> np.ndarray:
    """Ground-plane corners (4, 2) [m] of a rectangular sole centred at the sole frame origin:
    the x, y of :math:`o + R\\,c` for the local corners c of :func:`sole_corners_local`."""
    local = sole_corners_local(half_size)
    return (np.asarray(position_world) + local @ np.asarray(rotation_world).T)[:, :2]


def sole_corners_local(half_size: tuple[float, float]) -> np.ndarray:
    """Corners (4, 3) [m] of a rectangular sole in its own frame, counter-clockwise."""
    hx, hy = half_size
    return np.array([[hx, hy, 0.0], [-hx, hy, 0.0], [-hx, -hy, 0.0], [hx, -hy, 0.0]])


def support_polygon(corners_per_foot: list[np.ndarray], in_contact: list[bool]) -> ConvexPolygon:
    """SP: convex hull of the corners of the feet in contact.

    Raises:
        ValueError: no foot in contact.
    """
    points = [c for c, on in zip(corners_per_foot, in_contact, strict=True) if on]
    if not points:
        raise ValueError("no foot in contact: no support polygon")
    return ConvexPolygon.hull(np.vstack(points))


def stability_zone(sp: ConvexPolygon, ratio: float = 0.7) -> ConvexPolygon:
    """SZ: the SP scaled by ``ratio`` (0 < ratio ≤ 1) about its centroid."""
    if not 0.0 < ratio <= 1.0:
        raise ValueError(f"stability zone ratio must be in (0, 1], got {ratio}")
    return sp.scaled(ratio)


def project_on_feet_axis(point: np.ndarray, foot0: np.ndarray, foot1: np.ndarray) -> np.ndarray:
    """Projection :math:`X^{(p)}` of a point onto the feet axis [m], shape (2,).

    The axis is the segment between the foot centres: a point beyond a foot projects onto that
    foot's centre, so that β of eq. (17) stays in [0, 1].
    """
    return project_onto_segment(
        np.asarray(point, float), np.asarray(foot0, float), np.asarray(foot1, float)
    )
