"""Support geometry of a contact phase, built once per phase instead of once per tick.

Everything the ICP layer and the α-split need that depends on the feet only — the support
polygon (SP), the stability zone (SZ), each sole shrunk by the COP margin, the hull of the stance
soles' inner polygons (where COPs are placed) and, in double support, the facets of the set of
(COP, α₀) pairs eq. (1) can realise — is a :class:`SupportGeometry`. :class:`GeometryCache`
rebuilds it only when the set of stance feet changes or a stance sole's corner moves by more than
``tolerance`` [m] from where it was when the geometry was built; between rebuilds every query is
a handful of vector operations on the cached polygons.

The realisable-α set: with loads α₀, 1 − α₀ and COPs :math:`p_i \\in S_i`, eq. (1) reaches
:math:`x = \\alpha_0 p_0 + (1 - \\alpha_0) p_1`; the pairs :math:`(x, \\alpha_0)` form the
convex hull of :math:`S_0 \\times \\{1\\}` and :math:`S_1 \\times \\{0\\}`. Its facets
:math:`n \\cdot (x, \\alpha_0) + b \\le 0` are stored, and :func:`alpha_interval` reads the
interval of α₀ at a given x off them.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from scipy.spatial import ConvexHull, QhullError

from wbc.balance.polygon import ConvexPolygon, as_xy
from wbc.balance.support import stability_zone, support_polygon

__all__ = [
    "GeometryCache",
    "RealisableCop",
    "SupportGeometry",
    "alpha_facets",
    "alpha_interval",
    "alpha_interval_xy",
    "compute_support_geometry",
    "inner_soles",
    "minkowski_sum",
    "realisable_cop",
    "realisable_set",
]


@dataclass(frozen=True)
class SupportGeometry:
    """The feet's geometry for one contact phase (world x, y [m]).

    Attributes:
        stance: which feet support the robot.
        corners_xy: sole corners (n_feet, 4, 2) it was built from.
        sp: support polygon; sz: stability zone (SP scaled by the SZ ratio about its centroid).
        soles_inner: each sole polygon shrunk by the COP margin.
        sp_inner: hull of the stance feet's ``soles_inner``.
        facet_index: triangles (vertex index triples) of the realisable (COP, α₀) set's hull,
            kept from the phase's build, or None to build the hull when :attr:`alpha_facets`
            is first read.
    """

    stance: tuple[bool, ...]
    corners_xy: np.ndarray
    sp: ConvexPolygon
    sz: ConvexPolygon
    soles_inner: tuple[ConvexPolygon, ...]
    sp_inner: ConvexPolygon
    facet_index: list[list[int]] | None = None

    @cached_property
    def alpha_facet_rows(self) -> list[list[float]] | None:
        """Facets ``[n_x, n_y, n_α, b]`` of the realisable (COP, α₀) set in double support
        (eq. 1) as rows of Python floats (for :func:`alpha_interval_xy`), else None; computed on
        first use (the closed-loop α and ``alpha_split`` read them), from the kept triangles
        when they still bound the set, else from a fresh hull."""
        if len(self.stance) != 2 or not all(self.stance):
            return None
        if self.facet_index is not None:
            rows = _facet_rows(_lifted(self.soles_inner), self.facet_index)
            if rows is not None:
                return rows
        facets = alpha_facets(*self.soles_inner)
        return None if facets is None else facets.tolist()  # type: ignore[no-any-return]

    @cached_property
    def alpha_facets(self) -> np.ndarray | None:
        """:attr:`alpha_facet_rows` as an array (m, 4), or None."""
        rows = self.alpha_facet_rows
        return None if rows is None else np.array(rows)


def alpha_facets(sole0: ConvexPolygon, sole1: ConvexPolygon) -> np.ndarray | None:
    """Facets (m, 4) ``[n_x, n_y, n_α, b]`` of the hull of :math:`S_0 \\times \\{1\\}` and
    :math:`S_1 \\times \\{0\\}` (see module docstring); None if the hull is flat."""
    try:
        return np.asarray(ConvexHull(np.array(_lifted((sole0, sole1)))).equations)
    except QhullError:
        return None


def alpha_interval(facets: np.ndarray | None, target: np.ndarray) -> tuple[float, float] | None:
    """Interval of α₀ for which eq. (1) can put the global COP at ``target`` (2,) [m]
    (:func:`alpha_interval_xy` on the facets (m, 4)); None also without facets."""
    if facets is None:
        return None
    return alpha_interval_xy(facets.tolist(), *as_xy(target))


def alpha_interval_xy(
    facet_rows: Sequence[Sequence[float]], x: float, y: float
) -> tuple[float, float] | None:
    """:func:`alpha_interval` at the COP (x, y) [m], facets as rows ``[n_x, n_y, n_α, b]`` of
    Python floats (:attr:`SupportGeometry.alpha_facet_rows`; a dozen facets: cheaper than NumPy).

    Each facet gives :math:`n_\\alpha \\alpha_0 \\le -(b + n_x x + n_y y)`: an upper bound where
    :math:`n_\\alpha > 0`, a lower one where it is < 0, and a condition on x alone otherwise.
    Returns None when no α₀ in [0, 1] reaches (x, y) (outside the support polygon).
    """
    lo, hi = 0.0, 1.0
    for n_x, n_y, n_alpha, b in facet_rows:
        rhs = -(b + (n_x * x + n_y * y))
        if n_alpha > 1e-12:
            bound = rhs / n_alpha
            if bound < hi:
                hi = bound
        elif n_alpha < -1e-12:
            bound = rhs / n_alpha
            if bound > lo:
                lo = bound
        elif rhs < -1e-9:
            return None
    if lo > hi + 1e-9:
        return None
    return lo, max(lo, hi)


def minkowski_sum(a: ConvexPolygon, b: ConvexPolygon) -> ConvexPolygon:
    """Minkowski sum :math:`A \\oplus B` of two convex polygons (vertices counter-clockwise).

    The classic edge merge: start from the sum of both lowest-leftmost vertices and walk the
    edges of both polygons in the order of their angles, O(n + m) (no hull is built; the walk
    on Python floats).
    """
    return _minkowski_sum_rows(a.vertices.tolist(), b.vertices.tolist())


def _minkowski_sum_rows(a: list[list[float]], b: list[list[float]]) -> ConvexPolygon:
    """:func:`minkowski_sum` of two CCW vertex lists (x, y)."""
    va, vb = _from_lowest(a), _from_lowest(b)
    na, nb = len(va), len(vb)
    if na < 3 or nb < 3:
        sums = np.asarray(va)[:, None, :] + np.asarray(vb)[None, :, :]
        return ConvexPolygon.hull(sums.reshape(-1, 2))
    ea, eb = _edges(va), _edges(vb)
    x, y = va[0][0] + vb[0][0], va[0][1] + vb[0][1]
    out = [(x, y)]
    i = j = 0
    while i < na or j < nb:
        if j >= nb:
            sx, sy = ea[i]
            i += 1
        elif i >= na:
            sx, sy = eb[j]
            j += 1
        else:
            (ax, ay), (bx, by) = ea[i], eb[j]
            cross = ax * by - ay * bx
            if cross > 1e-15:
                sx, sy = ax, ay
                i += 1
            elif cross < -1e-15:
                sx, sy = bx, by
                j += 1
            else:
                sx, sy = ax + bx, ay + by
                i += 1
                j += 1
        x, y = x + sx, y + sy
        out.append((x, y))
    return ConvexPolygon(np.array(out[:-1]))


def _from_lowest(vertices: list[list[float]]) -> list[list[float]]:
    """Vertices rolled to start at the lowest (then leftmost, then first) one."""
    k = min(range(len(vertices)), key=lambda i: (vertices[i][1], vertices[i][0]))
    return vertices[k:] + vertices[:k]


def _edges(vertices: Sequence[Sequence[float]]) -> list[tuple[float, float]]:
    """Edge vectors :math:`v_{i+1} - v_i` of a closed polygon."""
    return [
        (bx - ax, by - ay)
        for (ax, ay), (bx, by) in zip(vertices, [*vertices[1:], *vertices[:1]], strict=True)
    ]


def realisable_set(soles: Sequence[ConvexPolygon], alpha: np.ndarray) -> ConvexPolygon:
    """The global COPs eq. (1) reaches with loads ``alpha``: :math:`\\bigoplus_i \\alpha_i S_i`
    over the loaded feet (single support: the loaded sole itself)."""
    loaded = [(float(a), s) for a, s in zip(alpha, soles, strict=True) if a > 1e-12]
    if len(loaded) == 1:
        return loaded[0][1]
    a0, sole0 = loaded[0]
    total = ConvexPolygon(a0 * sole0.vertices)
    for a, sole in loaded[1:]:
        scaled = [[a * x, a * y] for x, y in sole.vertices.tolist()]
        total = _minkowski_sum_rows(total.vertices.tolist(), scaled)
    return total


def realisable_cop(
    soles: Sequence[ConvexPolygon],
    alpha: np.ndarray,
    target: np.ndarray,
    facets: np.ndarray | None = None,
) -> np.ndarray:
    """The point (2,) [m] nearest ``target`` that eq. (1) can realise with the loads ``alpha``
    (:meth:`RealisableCop.project`).

    Args:
        soles: the feet's (inner) sole polygons.
        alpha: loads (n,), summing to 1.
        target: the wanted global COP (2,) [m].
        facets: the double-support (COP, α₀) facets (:func:`alpha_facets`), if known: a target
            whose interval holds α₀ is returned as is, without building the sum.
    """
    rows = facets.tolist() if facets is not None else None
    return RealisableCop(soles, np.asarray(alpha, float).tolist(), rows).project(target)


class RealisableCop:
    """The global COPs eq. (1) can realise with the loads α, with the polygon queries
    (``contains``, ``project`` and their ``*_xy`` forms on Python floats).

    With foot loads :math:`\\alpha_i` and foot COPs :math:`p_i \\in S_i`, eq. (1) reaches the
    Minkowski sum :math:`R(\\alpha) = \\alpha_0 S_0 \\oplus \\alpha_1 S_1`
    (:func:`realisable_set`). With the double-support facets (:func:`alpha_facets`, as rows) a
    point is first tested against them (its interval of α₀ holds α₀: it is in the set); the
    sum is built only when a point fails that test, and then once.

    Args:
        soles: the feet's (inner) sole polygons.
        alpha: loads (n,), summing to 1, as Python floats.
        facet_rows: :attr:`SupportGeometry.alpha_facet_rows` in double support, else None.
    """

    def __init__(
        self,
        soles: Sequence[ConvexPolygon],
        alpha: Sequence[float],
        facet_rows: Sequence[Sequence[float]] | None,
    ) -> None:
        self.soles, self.alpha = soles, alpha
        self.facet_rows = facet_rows if len(alpha) == 2 else None
        self._polygon: ConvexPolygon | None = None

    def polygon(self) -> ConvexPolygon:
        """:math:`R(\\alpha)` as a polygon (built on first use)."""
        if self._polygon is None:
            self._polygon = realisable_set(self.soles, np.asarray(self.alpha))
        return self._polygon

    def contains_xy(self, x: float, y: float) -> bool:
        """Whether eq. (1) realises the COP (x, y) [m] with these loads."""
        if self.facet_rows is not None:
            interval = alpha_interval_xy(self.facet_rows, x, y)
            a0 = self.alpha[0]
            return interval is not None and interval[0] - 1e-12 <= a0 <= interval[1] + 1e-12
        return self.polygon().contains_xy(x, y)

    def project_xy(self, x: float, y: float) -> tuple[float, float]:
        """The realisable point nearest (x, y) [m]: itself when it passes the facet test."""
        if self.facet_rows is not None and self.contains_xy(x, y):
            return x, y
        return self.polygon().project_xy(x, y)

    def project(self, point: np.ndarray) -> np.ndarray:
        """:meth:`project_xy` of a point (2,), as an array (2,)."""
        return np.array(self.project_xy(*as_xy(point)))


def compute_support_geometry(
    corners_xy: Sequence[np.ndarray], stance: Sequence[bool], sz_ratio: float, cop_margin: float
) -> SupportGeometry:
    """A fresh :class:`SupportGeometry` (the reference the cache is checked against).

    Args:
        corners_xy: sole corners, one (4, 2) array per foot [m].
        stance: which feet support the robot.
        sz_ratio: linear SZ ratio (0, 1].
        cop_margin: margin of the inner soles [m].
    """
    stance = tuple(bool(s) for s in stance)
    sp = support_polygon(list(corners_xy), list(stance))
    soles_inner = tuple(ConvexPolygon.hull(c).shrunk(cop_margin) for c in corners_xy)
    stance_inner = [s.vertices for s, on in zip(soles_inner, stance, strict=True) if on]
    return SupportGeometry(
        stance=stance,
        corners_xy=np.array(corners_xy, float),
        sp=sp,
        sz=stability_zone(sp, sz_ratio),
        soles_inner=soles_inner,
        sp_inner=ConvexPolygon.hull(np.vstack(stance_inner)),
    )


def inner_soles(corners_xy: np.ndarray, margin: float) -> np.ndarray:
    """Each convex sole polygon shrunk by ``margin`` (n_feet, k, 2) (see
    :func:`inner_soles_and_normals`)."""
    return np.array(inner_soles_and_normals(np.asarray(corners_xy, float).tolist(), margin)[0])


def inner_soles_and_normals(
    corners_xy: list[list[list[float]]], margin: float
) -> tuple[list[list[tuple[float, float]]], list[list[tuple[float, float]]]]:
    """Each convex sole polygon (n_feet, k, 2), CCW, shrunk by ``margin`` [m] on every side, and
    its inward unit edge normals (n_feet, k, 2) (the inner edges keep the outer directions), as
    nested lists of Python floats (a dozen points: cheaper than NumPy).

    Vertex i of the inner polygon is where the offset lines of its two edges meet:

    .. math:: v_i' = v_i + m \\frac{n_{i-1} + n_i}{1 + n_{i-1} \\cdot n_i}

    (inward unit normals :math:`n`), exact while no edge vanishes (margin below half the sole).
    """
    inner_feet, normal_feet = [], []
    for corners in corners_xy:
        normals = []
        for (ax, ay), (bx, by) in zip(corners, corners[1:] + corners[:1], strict=True):
            ex, ey = bx - ax, by - ay
            length = math.sqrt(ey * ey + ex * ex)
            normals.append((-ey / length, ex / length))  # the inward normal of a CCW edge
        inner = []
        previous = normals[-1:] + normals[:-1]
        for (cx, cy), (px, py), (nx, ny) in zip(corners, previous, normals, strict=True):
            scale = margin / (1.0 + (px * nx + py * ny))
            inner.append((cx + scale * (px + nx), cy + scale * (py + ny)))
        inner_feet.append(inner)
        normal_feet.append(normals)
    return inner_feet, normal_feet


_HULL_SLACK = 1e-9  # [m] a kept hull may miss a point by this much (collinear sole edges)


def _is_hull(vertices: Sequence[Sequence[float]], points: Sequence[Sequence[float]]) -> bool:
    """Whether the CCW polygon ``vertices`` is still convex and holds every one of ``points``,
    both to within :data:`_HULL_SLACK` (nearly collinear corners, such as the front edges of
    two aligned soles, would otherwise flip in and out of the hull on every tick); Python
    floats, (x, y) rows."""
    edges = _edges(vertices)
    for (vx, vy), (ex, ey), (fx, fy) in zip(vertices, edges, [*edges[1:], edges[0]], strict=True):
        slack = -_HULL_SLACK * math.sqrt(ex * ex + ey * ey)
        if not ex * fy - ey * fx > slack:  # the turn to the next edge
            return False
        for px, py in points:
            if not ex * (py - vy) - ey * (px - vx) >= slack:  # the point's side of the edge
                return False
    return True


def _hull_index(points: np.ndarray) -> list[int] | None:
    """Indices of the CCW hull vertices of ``points`` (m, 2), or None for a degenerate hull."""
    try:
        return np.asarray(ConvexHull(points).vertices).tolist()  # type: ignore[no-any-return]
    except QhullError:
        return None


class GeometryCache:
    """The current :class:`SupportGeometry`: its structure built once per contact phase, its
    coordinates refreshed from the feet with a handful of vector operations.

    When the set of stance feet changes, everything is built from scratch
    (:func:`compute_support_geometry`: convex hulls) and the combinatorial structure is kept:
    which corners are the SP's and the inner SP's vertices, which triangles bound the realisable
    (COP, α₀) set. On later ticks the polygons are those same vertices at the feet's current
    corners and the inner soles come from :func:`inner_soles`; the structure is checked (still
    convex, still holding every point) and rebuilt only when it no longer holds. Nothing is
    recomputed while no stance corner has moved by more than ``tolerance`` [m] (0: refreshed
    whenever a stance foot moved at all, so the geometry equals a fresh computation to
    round-off and :data:`_HULL_SLACK`; > 0 trades that for fewer refreshes).

    Args:
        sz_ratio: linear SZ ratio (0, 1].
        cop_margin: margin of the inner soles [m].
        tolerance: largest move [m] of a stance corner that keeps the last geometry as it is.
    """

    def __init__(self, sz_ratio: float, cop_margin: float, tolerance: float) -> None:
        self.sz_ratio, self.cop_margin, self.tolerance = sz_ratio, cop_margin, tolerance
        self.current: SupportGeometry | None = None
        self.rebuilds = 0  # full builds (hulls)
        self.refreshes = 0  # coordinate refreshes on the kept structure
        self._sp_index: list[int] | None = None
        self._inner_index: list[int] | None = None
        self._facet_index: list[list[int]] | None = None

    def reset(self) -> None:
        """Forget the cached geometry."""
        self.current = None

    def get(self, corners_xy: Sequence[np.ndarray], stance: Sequence[bool]) -> SupportGeometry:
        """The geometry for these feet (see the class docstring)."""
        stance = tuple(map(bool, stance))
        corners = np.asarray(corners_xy, float)
        current = self.current
        if current is None or current.stance != stance:
            return self._build(corners, stance)
        gaps = corners - current.corners_xy
        np.abs(gaps, out=gaps)
        tolerance = self.tolerance
        if gaps.max() <= tolerance:  # no foot moved (the common case)
            return current
        moved = gaps.max(axis=(1, 2)).tolist()  # per foot [m]
        stance_kept = released_kept = True  # no stance / released foot moved beyond tolerance
        for m, on in zip(moved, stance, strict=True):
            if not m <= tolerance:
                if on:
                    stance_kept = False
                else:
                    released_kept = False
        if stance_kept:
            if released_kept:
                return current
            return self._move_released(corners, np.array(stance))
        refreshed = self._refresh(corners, stance)
        return refreshed if refreshed is not None else self._build(corners, stance)

    def _move_released(self, corners: np.ndarray, on: np.ndarray) -> SupportGeometry:
        """The current geometry with the released (swing) feet's corners and inner soles at
        their new place: the support polygon and zone depend on the stance feet only."""
        current = self.current
        assert current is not None
        inner, normals = inner_soles_and_normals(corners.tolist(), self.cop_margin)
        soles_inner = tuple(
            kept if stance else ConvexPolygon.with_normals(v, n)
            for kept, stance, v, n in zip(current.soles_inner, on, inner, normals, strict=True)
        )
        kept_corners = np.where(on[:, None, None], current.corners_xy, corners)
        self.current = SupportGeometry(
            current.stance,
            kept_corners,
            current.sp,
            current.sz,
            soles_inner,
            current.sp_inner,
            current.facet_index,
        )
        return self.current

    def _build(self, corners: np.ndarray, stance: tuple[bool, ...]) -> SupportGeometry:
        geometry = compute_support_geometry(corners, stance, self.sz_ratio, self.cop_margin)
        on = np.array(stance)
        self._sp_index = _hull_index(corners[on].reshape(-1, 2))
        self._inner_index = _hull_index(inner_soles(corners, self.cop_margin)[on].reshape(-1, 2))
        self._facet_index = None
        if len(stance) == 2 and all(stance):
            try:
                lifted = np.array(_lifted(geometry.soles_inner))
                self._facet_index = np.asarray(ConvexHull(lifted).simplices).tolist()
            except QhullError:
                self._facet_index = None
        self.current = geometry
        self.rebuilds += 1
        return geometry

    def _refresh(self, corners: np.ndarray, stance: tuple[bool, ...]) -> SupportGeometry | None:
        """The kept structure at the new corners, or None when it no longer holds (the points
        as Python floats, one array per polygon)."""
        if self._sp_index is None or self._inner_index is None:
            return None
        corner_rows = corners.tolist()
        inner, normals = inner_soles_and_normals(corner_rows, self.cop_margin)
        points = [p for foot, on in zip(corner_rows, stance, strict=True) if on for p in foot]
        inner_points = [p for foot, on in zip(inner, stance, strict=True) if on for p in foot]
        sp_vertices = [points[i] for i in self._sp_index]
        inner_vertices = [inner_points[i] for i in self._inner_index]
        if not (_is_hull(sp_vertices, points) and _is_hull(inner_vertices, inner_points)):
            return None
        soles_inner = tuple(
            ConvexPolygon.with_normals(v, n) for v, n in zip(inner, normals, strict=True)
        )
        sp = ConvexPolygon.from_rows(sp_vertices)
        self.current = SupportGeometry(
            stance=stance,
            corners_xy=corners,
            sp=sp,
            sz=stability_zone(sp, self.sz_ratio),
            soles_inner=soles_inner,
            sp_inner=ConvexPolygon.from_rows(inner_vertices),
            facet_index=self._facet_index,
        )
        self.refreshes += 1
        return self.current


def _lifted(soles: Sequence[ConvexPolygon]) -> list[list[float]]:
    """Sole 0's vertices at height 1 and sole 1's at 0 (the (x, α₀) points of eq. 1), as rows
    (x, y, α₀) of Python floats."""
    return [[x, y, 1.0] for x, y in soles[0].vertices.tolist()] + [
        [x, y, 0.0] for x, y in soles[1].vertices.tolist()
    ]


def _facet_rows(points: list[list[float]], simplices: list[list[int]]) -> list[list[float]] | None:
    """Outward facet equations ``[n_x, n_y, n_α, b]`` of the kept triangles at ``points``
    (rows (x, y, α₀) of Python floats), or None as soon as one of them no longer bounds every
    point by 1e-9 (the hull's structure changed).

    Triangle (a, b, c): :math:`n = (b - a) \\times (c - a) / \\lVert\\cdot\\rVert`,
    :math:`b = -n \\cdot a`, both negated when the points' mean lies outside (the outward
    orientation). A refresh whose triangulation flipped (most of them) is found at the first
    triangle that fails, before the others are built."""
    count = len(points)
    mx = sum(p[0] for p in points) / count
    my = sum(p[1] for p in points) / count
    mz = sum(p[2] for p in points) / count
    rows = []
    for i, j, k in simplices:
        (ax, ay, az), (bx, by, bz), (cx, cy, cz) = points[i], points[j], points[k]
        ux, uy, uz = bx - ax, by - ay, bz - az
        wx, wy, wz = cx - ax, cy - ay, cz - az
        nx, ny, nz = uy * wz - uz * wy, uz * wx - ux * wz, ux * wy - uy * wx
        norm = math.sqrt(nx * nx + ny * ny + nz * nz)
        if not norm > 0.0:  # a flat triangle: no plane to keep
            return None
        nx, ny, nz = nx / norm, ny / norm, nz / norm
        offset = -(nx * ax + ny * ay + nz * az)
        if nx * mx + ny * my + nz * mz + offset > 0.0:
            nx, ny, nz, offset = -nx, -ny, -nz, -offset
        for px, py, pz in points:
            if nx * px + ny * py + nz * pz + offset > 1e-9:
                return None
        rows.append([nx, ny, nz, offset])
    return rows
