"""Convex polygons in the ground plane: support polygon and stability zone geometry.

A :class:`ConvexPolygon` holds its vertices counter-clockwise. Degenerate hulls are kept honestly:
one point (a single contact point), two points (a segment: collinear input), or a proper polygon.
Every query (containment, Euclidean projection, signed distance to the boundary) is defined for
all three. Coordinates are world x, y [m].
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from scipy.spatial import ConvexHull, QhullError

__all__ = ["ConvexPolygon", "as_xy", "project_onto_segment", "segment_point_xy"]

_EPS = 1e-12


def project_onto_segment(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Closest point of segment [a, b] to p (:func:`segment_point_xy` on arrays) (2,)."""
    return np.array(segment_point_xy(*as_xy(p), *as_xy(a), *as_xy(b)))


def segment_point_xy(
    px: float, py: float, ax: float, ay: float, bx: float, by: float
) -> tuple[float, float]:
    """Closest point of segment [a, b] to p, on Python floats.

    .. math::
       \\mathrm{proj}(p) = a + s\\,(b - a), \\qquad
       s = \\mathrm{clip}\\left(\\frac{(p-a)\\cdot(b-a)}{|b-a|^2}, 0, 1\\right)
    """
    abx, aby = bx - ax, by - ay
    denom = abx * abx + aby * aby
    if denom < _EPS:
        return ax, ay
    s = min(1.0, max(0.0, ((px - ax) * abx + (py - ay) * aby) / denom))
    return ax + s * abx, ay + s * aby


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
        return np.array(self._centroid_xy())

    def _centroid_xy(self) -> tuple[float, float]:
        """Area centroid of a proper polygon as Python floats:

        .. math:: c = \\frac{1}{6A} \\sum_i (v_i + v_{i+1})\\, (v_i \\times v_{i+1}), \\qquad
                  6A = 3 \\sum_i v_i \\times v_{i+1}

        (the terms on Python floats, the three sums by one NumPy reduction)."""
        v = self.vertices.tolist()
        crosses, x_terms, y_terms = [], [], []
        for (x, y), (xn, yn) in zip(v, v[1:] + v[:1], strict=True):
            cross = x * yn - xn * y
            crosses.append(cross)
            x_terms.append((x + xn) * cross)
            y_terms.append((y + yn) * cross)
        total, x_sum, y_sum = np.add.reduce(np.array([crosses, x_terms, y_terms]), axis=1).tolist()
        a6 = 3.0 * total
        return x_sum / a6, y_sum / a6

    def edges(self) -> list[tuple[np.ndarray, np.ndarray]]:
        """Boundary segments (a, b), counter-clockwise (one segment for a segment polygon)."""
        v = self.vertices
        if len(v) == 1:
            return [(v[0], v[0])]
        if len(v) == 2:
            return [(v[0], v[1])]
        return [(v[i], v[(i + 1) % len(v)]) for i in range(len(v))]

    @classmethod
    def with_normals(
        cls,
        vertices: np.ndarray | Sequence[Sequence[float]],
        normals: np.ndarray | Sequence[Sequence[float]],
    ) -> ConvexPolygon:
        """A proper CCW polygon whose inward unit edge normals (n, 2) are already known (edge i
        from vertex i to i + 1), e.g. a sole shrunk by a margin, whose edges keep their
        directions: :attr:`halfplanes` is then not recomputed. The vertices (n, 2) as an array
        or as (x, y) rows of Python floats."""
        if isinstance(vertices, np.ndarray):
            polygon, vertex_rows = cls(vertices), vertices.tolist()
        else:
            polygon, vertex_rows = cls(np.array(vertices)), vertices
        rows = normals.tolist() if isinstance(normals, np.ndarray) else normals
        polygon.__dict__["_halfplane_rows"] = tuple(  # the cached_property's slot
            (nx, ny, nx * vx + ny * vy)
            for (nx, ny), (vx, vy) in zip(rows, vertex_rows, strict=True)
        )
        return polygon

    @classmethod
    def from_rows(cls, vertex_rows: Sequence[Sequence[float]]) -> ConvexPolygon:
        """A proper CCW polygon (n ≥ 3) from its vertices as (x, y) rows of Python floats, its
        :attr:`edge_rows` and half-plane rows computed now from those rows in one pass (the
        values the properties give, without reading the vertices back from the array)."""
        polygon = cls(np.array(vertex_rows))
        edges, halfplanes = [], []
        for (ax, ay), (bx, by) in zip(vertex_rows, [*vertex_rows[1:], vertex_rows[0]], strict=True):
            abx, aby = bx - ax, by - ay
            squared = abx * abx + aby * aby
            edges.append((ax, ay, abx, aby, 1.0 / max(squared, 1e-300)))
            length = math.sqrt(squared)
            nx, ny = -aby / length, abx / length
            halfplanes.append((nx, ny, nx * ax + ny * ay))
        polygon.__dict__["edge_rows"] = tuple(edges)  # the cached_properties' slots
        polygon.__dict__["_halfplane_rows"] = tuple(halfplanes)
        return polygon

    # --- queries -------------------------------------------------------------------------------
    # The queries run on every control tick on polygons of a handful of vertices: they loop over
    # the edges in Python floats (the rows below, built once per polygon), which for n ≤ 8 is
    # several times cheaper than the equivalent NumPy calls on (n, 2) arrays. The ``*_xy``
    # methods take and give Python floats (no array built per call).
    @cached_property
    def halfplanes(self) -> tuple[np.ndarray, np.ndarray]:
        """Inward unit edge normals N (n, 2) and offsets c (n,): the distance of p to edge i's
        line is :math:`N_i p - c_i`, positive inside (proper polygons only; built once).

        Raises:
            ValueError: a degenerate polygon (no interior).
        """
        rows = self._halfplane_rows
        if rows is None:
            raise ValueError("a degenerate polygon has no half-planes")
        table = np.array(rows)
        return np.ascontiguousarray(table[:, :2]), np.ascontiguousarray(table[:, 2])

    @cached_property
    def _halfplane_rows(self) -> tuple[tuple[float, float, float], ...] | None:
        """:attr:`halfplanes` as rows ``(N_x, N_y, c)`` of Python floats, None when degenerate:
        :math:`N_i = (-ab_y, ab_x)/|ab|` for the CCW edge :math:`ab` from vertex i,
        :math:`c_i = N_i \\cdot a`."""
        if self.is_degenerate:
            return None
        rows = []
        for ax, ay, abx, aby, _ in self.edge_rows:
            length = math.sqrt(abx * abx + aby * aby)
            nx, ny = -aby / length, abx / length
            rows.append((nx, ny, nx * ax + ny * ay))
        return tuple(rows)

    @cached_property
    def edge_rows(self) -> tuple[tuple[float, float, float, float, float], ...]:
        """Boundary segments as rows ``(a_x, a_y, ab_x, ab_y, 1/|ab|²)`` of Python floats,
        counter-clockwise (one for a segment or a point)."""
        v = self.vertices.tolist()
        pairs = list(zip(v, v[1:] + v[:1], strict=True)) if len(v) > 2 else [(v[0], v[-1])]
        rows = []
        for (ax, ay), (bx, by) in pairs:
            abx, aby = bx - ax, by - ay
            rows.append((ax, ay, abx, aby, 1.0 / max(abx * abx + aby * aby, 1e-300)))
        return tuple(rows)

    @cached_property
    def _single_point(self) -> tuple[float, float] | None:
        """The vertex of a one-point polygon, else None."""
        v = self.vertices
        return (float(v[0, 0]), float(v[0, 1])) if len(v) == 1 else None

    def _nearest_boundary(self, x: float, y: float) -> tuple[float, float, float]:
        """Closest boundary point (x, y) and its squared distance: the nearest edge projection
        :math:`a + \\mathrm{clip}((p - a) \\cdot ab / |ab|^2, 0, 1)\\, ab` (first on ties)."""
        best_x = best_y = 0.0
        best_d2 = math.inf
        for ax, ay, abx, aby, inv in self.edge_rows:
            s = ((x - ax) * abx + (y - ay) * aby) * inv
            s = 0.0 if s < 0.0 else (1.0 if s > 1.0 else s)
            cx, cy = ax + s * abx, ay + s * aby
            d2 = (cx - x) * (cx - x) + (cy - y) * (cy - y)
            if d2 < best_d2:
                best_x, best_y, best_d2 = cx, cy, d2
        return best_x, best_y, best_d2

    def contains(self, p: np.ndarray, tolerance: float = 1e-9) -> bool:
        """True if p (2,) is inside or on the boundary (within ``tolerance`` [m])."""
        return self.contains_xy(*as_xy(p), tolerance)

    def contains_xy(self, x: float, y: float, tolerance: float = 1e-9) -> bool:
        """:meth:`contains` on Python floats: every :math:`N_i p - c_i \\ge 0`; else False as
        soon as one is below −``tolerance`` (the point is farther than that from the edge's line,
        so from the polygon), else the distance to the boundary within ``tolerance`` [m]."""
        rows = self._halfplane_rows
        if rows is not None:
            inside = True
            for nx, ny, c in rows:
                distance = nx * x + ny * y - c
                if distance < 0.0:
                    if distance < -tolerance:
                        return False
                    inside = False
            if inside:
                return True
        return self._signed_distance(x, y) >= -tolerance

    def boundary_point(self, p: np.ndarray) -> np.ndarray:
        """Closest point of the boundary to p (2,): the nearest of the edge projections."""
        v = self.vertices
        if len(v) == 1:
            return v[0].copy()
        x, y, _ = self._nearest_boundary(*as_xy(p))
        return np.array([x, y])

    def signed_distance(self, p: np.ndarray) -> float:
        """Distance from p to the boundary [m]: positive inside, negative outside, 0 on it.

        A degenerate polygon has no interior: the value is minus the distance to it.
        """
        return self._signed_distance(*as_xy(p))

    def _signed_distance(self, x: float, y: float) -> float:
        rows = self._halfplane_rows
        if rows is not None:
            inside = min([nx * x + ny * y - c for nx, ny, c in rows])
            if inside > 0.0:  # inside a convex polygon: the nearest edge line is the boundary
                return inside
        point = self._single_point
        if point is not None:
            return -math.hypot(x - point[0], y - point[1])
        return -math.sqrt(self._nearest_boundary(x, y)[2])

    def project(self, p: np.ndarray) -> np.ndarray:
        """Euclidean projection of p onto the polygon (p itself when inside) (2,)."""
        return np.array(self.project_xy(*as_xy(p)))

    def project_xy(self, x: float, y: float) -> tuple[float, float]:
        """:meth:`project` on Python floats: (x, y) itself when every :math:`N_i p - c_i > 0`,
        else the nearest boundary point."""
        rows = self._halfplane_rows
        if rows is not None:
            for nx, ny, c in rows:
                if nx * x + ny * y - c <= 0.0:
                    break
            else:
                return x, y
        point = self._single_point
        if point is not None:
            return point
        bx, by, _ = self._nearest_boundary(x, y)
        return bx, by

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
        if self.is_degenerate:
            c = self.centroid
            return ConvexPolygon(c + ratio * (self.vertices - c))
        cx, cy = self._centroid_xy()
        scaled = [(cx + ratio * (x - cx), cy + ratio * (y - cy)) for x, y in self.vertices.tolist()]
        return ConvexPolygon.from_rows(scaled)


def as_xy(p: np.ndarray | Sequence[float]) -> tuple[float, float]:
    """A point (2,) as two Python floats."""
    if type(p) is np.ndarray and p.dtype == np.float64:
        return p.tolist()  # type: ignore[no-any-return]  # two Python floats
    return float(p[0]), float(p[1])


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
