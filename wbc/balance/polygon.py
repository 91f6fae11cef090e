"""Convex polygons in the ground plane: support polygon and stability zone geometry.

A :class:`ConvexPolygon` holds its vertices counter-clockwise. Degenerate hulls are kept honestly:
one point (a single contact point), two points (a segment: collinear input), or a proper polygon.
Every query (containment, Euclidean projection, signed distance to the boundary) is defined for
all three. Coordinates are world x, y [m].
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from scipy.spatial import ConvexHull, QhullError

__all__ = ["ConvexPolygon", "project_onto_segment"]

_EPS = 1e-12


def project_onto_segment(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Closest point of segment [a, b] to p.

    .. math::
       \\mathrm{proj}(p) = a + s\\,(b - a), \\qquad
       s = \\mathrm{clip}\\left(\\frac{(p-a)\\cdot(b-a)}{|b-a|^2}, 0, 1\\right)
    """
    ab = b - a
    denom = float(ab @ ab)
    if denom < _EPS:
        return a.copy()
    s = min(1.0, max(0.0, float((p - a) @ ab) / denom))
    return a + s * ab


@dataclass(frozen=True)
class ConvexPolygon:
    """Convex polygon, vertices counter-clockwise, shape (n, 2); n = 1 or 2 for degenerate hulls.

    Build with :meth:`hull` from any points.
    """

    vertices: np.ndarray

    @classmethod
    def hull(cls, points: np.ndarray, tolerance: float = 1e-9) -> ConvexPolygon:
        """Convex hull of ``points`` (m, 2); collinear input gives a segment, one point a point.

        Raises:
            ValueError: no points.
        """
        pts = np.asarray(points, dtype=float).reshape(-1, 2)
        if len(pts) == 0:
            raise ValueError("convex hull of no points")
        unique = _unique(pts, tolerance)
        if len(unique) == 1:
            return cls(unique)
        if len(unique) >= 3:
            try:
                hull = ConvexHull(unique)
                area = hull.volume
                if area > tolerance * max(1.0, _diameter(unique)):
                    return cls(unique[hull.vertices])  # scipy gives 2-D hulls counter-clockwise
            except QhullError:
                pass
        # Collinear: the two extreme points along the principal direction.
        direction = unique[np.argmax(np.linalg.norm(unique - unique[0], axis=1))] - unique[0]
        direction /= np.linalg.norm(direction)
        s = (unique - unique[0]) @ direction
        return cls(np.array([unique[np.argmin(s)], unique[np.argmax(s)]]))

    # --- basic properties ----------------------------------------------------------------------
    @property
    def is_degenerate(self) -> bool:
        """True for a point or a segment."""
        return len(self.vertices) < 3

    @property
    def area(self) -> float:
        """Area [m²] (shoelace formula); 0 for a degenerate polygon."""
        if self.is_degenerate:
            return 0.0
        x, y = self.vertices[:, 0], self.vertices[:, 1]
        xn, yn = _next(x), _next(y)
        return 0.5 * float(np.dot(x, yn) - np.dot(y, xn))

    @property
    def centroid(self) -> np.ndarray:
        """Area centroid (2,) [m]; the midpoint/point itself when degenerate."""
        if self.is_degenerate:
            return self.vertices.mean(axis=0)
        x, y = self.vertices[:, 0], self.vertices[:, 1]
        xn, yn = _next(x), _next(y)
        cross = x * yn - xn * y
        a6 = 3.0 * cross.sum()
        return np.array([((x + xn) * cross).sum() / a6, ((y + yn) * cross).sum() / a6])

    def edges(self) -> list[tuple[np.ndarray, np.ndarray]]:
        """Boundary segments (a, b), counter-clockwise (one segment for a segment polygon)."""
        v = self.vertices
        if len(v) == 1:
            return [(v[0], v[0])]
        if len(v) == 2:
            return [(v[0], v[1])]
        return [(v[i], v[(i + 1) % len(v)]) for i in range(len(v))]

    @classmethod
    def with_normals(cls, vertices: np.ndarray, normals: np.ndarray) -> ConvexPolygon:
        """A proper CCW polygon whose inward unit edge normals (n, 2) are already known (edge i
        from vertex i to i + 1), e.g. a sole shrunk by a margin, whose edges keep their
        directions: :attr:`halfplanes` is then not recomputed."""
        polygon = cls(vertices)
        offsets = np.einsum("ij,ij->i", normals, vertices)
        polygon.__dict__["halfplanes"] = (normals, offsets)  # the cached_property's slot
        return polygon

    # --- queries -------------------------------------------------------------------------------
    @cached_property
    def halfplanes(self) -> tuple[np.ndarray, np.ndarray]:
        """Inward unit edge normals N (n, 2) and offsets c (n,): the distance of p to edge i's
        line is :math:`N_i p - c_i`, positive inside (proper polygons only; built once)."""
        v = self.vertices
        e = _next(v) - v
        normals = np.column_stack([-e[:, 1], e[:, 0]]) / np.linalg.norm(e, axis=1)[:, None]
        return normals, np.einsum("ij,ij->i", normals, v)

    @cached_property
    def _segments(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Edge starts a (m, 2), edge vectors ab (m, 2) and 1/|ab|² (m,) (built once)."""
        v = self.vertices
        a = v if len(v) > 2 else v[:1]
        ab = (_next(v) if len(v) > 2 else v[1:]) - a
        return a, ab, 1.0 / np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-300)

    def _line_distances(self, p: np.ndarray) -> np.ndarray:
        normals, offsets = self.halfplanes
        return normals @ p - offsets

    def contains(self, p: np.ndarray, tolerance: float = 1e-9) -> bool:
        """True if p (2,) is inside or on the boundary (within ``tolerance`` [m])."""
        p = np.asarray(p, dtype=float)
        if not self.is_degenerate and float(self._line_distances(p).min()) >= 0.0:
            return True
        return self.signed_distance(p) >= -tolerance

    def boundary_point(self, p: np.ndarray) -> np.ndarray:
        """Closest point of the boundary to p (2,): the nearest of the edge projections."""
        p = np.asarray(p, dtype=float)
        v = self.vertices
        if len(v) == 1:
            return v[0].copy()
        a, ab, inv_len2 = self._segments
        s = np.clip(np.einsum("ij,ij->i", p - a, ab) * inv_len2, 0.0, 1.0)
        candidates = a + s[:, None] * ab
        gaps = candidates - p
        return candidates[np.argmin(np.einsum("ij,ij->i", gaps, gaps))]

    def signed_distance(self, p: np.ndarray) -> float:
        """Distance from p to the boundary [m]: positive inside, negative outside, 0 on it.

        A degenerate polygon has no interior: the value is minus the distance to it.
        """
        p = np.asarray(p, dtype=float)
        if not self.is_degenerate:
            inside = float(self._line_distances(p).min())
            if inside > 0.0:  # inside a convex polygon: the nearest edge line is the boundary
                return inside
        return -float(np.linalg.norm(p - self.boundary_point(p)))

    def _strictly_inside(self, p: np.ndarray) -> bool:
        return bool(float(self._line_distances(p).min()) > 0.0)

    def project(self, p: np.ndarray) -> np.ndarray:
        """Euclidean projection of p onto the polygon (p itself when inside) (2,)."""
        p = np.asarray(p, dtype=float)
        if not self.is_degenerate and self._strictly_inside(p):
            return p.copy()
        return self.boundary_point(p)

    def shrunk(self, margin: float) -> ConvexPolygon:
        """The inner parallel polygon: points at least ``margin`` [m] inside every edge.

        It is the intersection of the half-planes :math:`n_i \\cdot x \\ge n_i \\cdot v_i + m`
        (inward normals :math:`n_i`). Its vertices are found among the pairwise intersections of
        the offset edge lines that satisfy every half-plane (exact, and cheap for the few edges of
        a support polygon). Edges that vanish under the offset drop out; when nothing is left the
        result is the centroid.
        """
        if margin <= 0.0 or self.is_degenerate:
            return self
        v = self.vertices
        n = len(v)
        e = _next(v) - v
        normals = np.column_stack([-e[:, 1], e[:, 0]]) / np.linalg.norm(e, axis=1)[:, None]
        offsets = np.einsum("ij,ij->i", normals, v) + margin
        # All pairwise intersections at once (Cramer's rule), then keep the feasible ones.
        i, j = np.triu_indices(n, k=1)
        a1, b1, c1 = normals[i, 0], normals[i, 1], offsets[i]
        a2, b2, c2 = normals[j, 0], normals[j, 1], offsets[j]
        det = a1 * b2 - a2 * b1
        ok = np.abs(det) > 1e-12
        safe = np.where(ok, det, 1.0)
        xy = np.column_stack([(c1 * b2 - c2 * b1) / safe, (a1 * c2 - a2 * c1) / safe])[ok]
        feasible = np.all(xy @ normals.T >= offsets - 1e-12, axis=1)
        points = xy[feasible]
        if len(points) == 0:
            return ConvexPolygon(self.centroid.reshape(1, 2))
        return ConvexPolygon.hull(points)

    def scaled(self, ratio: float) -> ConvexPolygon:
        """The polygon scaled by ``ratio`` about its centroid: :math:`v' = c + r (v - c)`."""
        c = self.centroid
        return ConvexPolygon(c + ratio * (self.vertices - c))


def _next(v: np.ndarray) -> np.ndarray:
    """The vertices shifted by one, ``v[(i + 1) % n]`` (a cheaper ``_next(v)``)."""
    return np.concatenate([v[1:], v[:1]])


def _unique(points: np.ndarray, tolerance: float) -> np.ndarray:
    """Points with near-duplicates (closer than ``tolerance``) removed, first occurrence kept."""
    d = np.linalg.norm(points[:, None, :] - points[None, :, :], axis=2)
    duplicate = np.tril(d <= tolerance, k=-1).any(axis=1)
    return points[~duplicate]


def _diameter(points: np.ndarray) -> float:
    return float(np.max(np.linalg.norm(points[:, None] - points[None], axis=2)))
