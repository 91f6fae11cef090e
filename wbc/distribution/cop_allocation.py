"""Per-foot centres of pressure that realise a global COP under a given load split (eq. 1).

With foot loads split by α, the global COP of eq. (1) is :math:`\\sum_i \\alpha_i p_i`. Given a
target global COP :math:`p^d`, the per-foot COPs are the solution of

.. math:: \\min_{p_i \\in S_i} \\Big\\lVert \\sum_i \\alpha_i p_i - p^d \\Big\\rVert^2

(:math:`S_i` the sole polygons), found by block-coordinate descent (each block a Euclidean
projection onto a sole, exact for this convex problem), started from each foot's COP nearest to
:math:`p^d`. When the target is reachable the global COP equals it exactly; when it is not, it
is the nearest reachable point.

:func:`cop_of_wrench` gives the ground COP of a wrench about the COM:

.. math:: p_x = c_x - \\frac{c_z F_x + M_y}{F_z}, \\qquad p_y = c_y + \\frac{M_x - c_z F_y}{F_z}
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from scipy.spatial import ConvexHull, QhullError

from wbc.balance.polygon import ConvexPolygon

__all__ = ["allocate_cops", "cop_of_wrench", "realizable_alpha_range"]


def cop_of_wrench(wrench_com: np.ndarray, com: np.ndarray) -> np.ndarray:
    """Ground (z = 0) COP (2,) [m] of a wrench (force, moment about the COM ``com``)."""
    f, m = wrench_com[:3], wrench_com[3:]
    fz = max(float(f[2]), 1e-9)
    return np.array([com[0] - (com[2] * f[0] + m[1]) / fz, com[1] + (m[0] - com[2] * f[1]) / fz])


def allocate_cops(
    alpha: np.ndarray,
    target: np.ndarray,
    soles: Sequence[ConvexPolygon],
    iterations: int = 30,
    tolerance: float = 1e-9,
) -> np.ndarray:
    """Per-foot COPs (n, 2) [m] realising ``target`` as closely as the soles allow."""
    target = np.asarray(target, float)
    cops = np.array([sole.project(target) for sole in soles])
    loaded = [i for i, a in enumerate(alpha) if a > 1e-9]
    for _ in range(iterations):
        moved = 0.0
        for i in loaded:
            rest = sum(alpha[j] * cops[j] for j in loaded if j != i)
            new = soles[i].project((target - rest) / alpha[i])
            moved = max(moved, float(np.linalg.norm(new - cops[i])))
            cops[i] = new
        if moved < tolerance:
            break
    return cops


def realizable_alpha_range(
    target: np.ndarray, sole0: ConvexPolygon, sole1: ConvexPolygon
) -> tuple[float, float] | None:
    """Interval of α₀ for which eq. (1) can put the global COP at ``target`` with foot COPs in the soles.

    The set :math:`\\{(x, \\alpha_0) : x \\in \\alpha_0 S_0 + (1-\\alpha_0) S_1\\}` is the convex hull
    of :math:`S_0 \\times \\{1\\}` and :math:`S_1 \\times \\{0\\}`; its slice at :math:`x = p^d` is an
    interval, read off the hull's facet inequalities :math:`n \\cdot (p^d, \\alpha_0) + b \\le 0`.
    Returns None when the target is in neither's reach (outside the support polygon).
    """
    points = np.vstack(
        [
            np.hstack([sole0.vertices, np.ones((len(sole0.vertices), 1))]),
            np.hstack([sole1.vertices, np.zeros((len(sole1.vertices), 1))]),
        ]
    )
    try:
        hull = ConvexHull(points)
    except QhullError:
        return None
    lo, hi = 0.0, 1.0
    d = np.asarray(target, float)
    for nx, ny, nz, off in hull.equations:
        rhs = -(off + nx * d[0] + ny * d[1])
        if abs(nz) < 1e-12:
            if rhs < -1e-9:
                return None
        elif nz > 0:
            hi = min(hi, rhs / nz)
        else:
            lo = max(lo, rhs / nz)
    if lo > hi + 1e-9:
        return None
    return lo, max(lo, hi)
