"""Leg-contribution coefficients α, eqs. (16)–(18) and §4.2 of the paper.

Index 0 is the left foot, 1 the right. :math:`X_0, X_1` are the foot-polygon centres.

* geometric ratio (16):
  :math:`\\alpha_i = \\lVert X_{GCOM} - X_{1-i}\\rVert / \\lVert X_0 - X_1\\rVert`
* proximity (17):
  :math:`\\beta_i = \\lVert X^{(p)}_{ICP} - X_{1-i}\\rVert / \\lVert X_0 - X_1\\rVert`,
  with :math:`X^{(p)}_{ICP}` the ICP projected onto the feet axis;
* boundary ratio (18):
  :math:`\\gamma = \\lVert X^{(p)} - X_{ICP}\\rVert / \\lVert X^{(p)} - X_{bound}\\rVert`.
  We take :math:`X_{bound}` where the ray from :math:`X^{(p)}` through the ICP leaves the SP, so
  that γ = 0 on the axis, grows monotonically along the ray and is exactly 1 on the SP boundary;
* stabilisation (§4.2), for the ICP nearer the left foot

  .. math:: \\alpha_0 = 1 - e^{\\lambda(\\gamma + \\gamma_{\\beta_0})}, \\qquad
            \\gamma_{\\beta_0} = \\ln(1 - \\beta_0) / \\lambda

  and nearer the right foot :math:`\\alpha_0 = e^{\\lambda(\\gamma + \\gamma_{\\beta_0})}` with
  :math:`\\gamma_{\\beta_0} = \\ln(\\beta_0)/\\lambda`, so :math:`\\alpha_0(\\gamma=0) = \\beta_0`;
  :math:`\\alpha_1 = 1 - \\alpha_0`. λ < 0 is the convergence rate: on the SP boundary (γ = 1)
  the nearer leg carries :math:`1 - (1 - \\beta)e^{\\lambda}` (0.9966 for λ = −5, β = 0.5).

  The paper's law switches branch where the ICP is equidistant from both feet (β₀ = 0.5); there,
  for γ > 0, α jumps by :math:`1 - e^{\\lambda\\gamma}`. In MuJoCo an ICP resting near that line
  made α chatter between the legs (both feet unloaded in turn). :func:`alpha_from_beta_gamma`
  therefore blends the two branches with a smoothstep weight over :math:`|\\beta_0 - 0.5| <
  \\delta/2` (``blend`` = δ, default 0.1; 0 gives the paper's law exactly): outside that band the
  law is the paper's, inside it is continuous and gives α₀ = 0.5 on the line.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from wbc.balance.polygon import ConvexPolygon, as_xy, segment_point_xy

__all__ = [
    "alpha_from_beta_gamma",
    "beta",
    "beta_gamma_xy",
    "gamma",
    "geometric_alpha",
    "ray_exit_point",
    "ray_exit_xy",
]

_BETA_CLIP = 1e-9


def geometric_alpha(
    com_xy: np.ndarray | Sequence[float],
    foot0: np.ndarray | Sequence[float],
    foot1: np.ndarray | Sequence[float],
) -> np.ndarray:
    """Eq. (16): α from the distances of the COM projection to the feet, shape (2,).

    Eq. (16) sums to 1 only when the COM lies on the feet axis; the pair is normalised so that
    :math:`\\alpha_0 + \\alpha_1 = 1` always holds (it is unchanged on the axis).
    """
    (cx, cy), (x0, y0), (x1, y1) = as_xy(com_xy), as_xy(foot0), as_xy(foot1)
    span = math.hypot(x0 - x1, y0 - y1)
    a0 = math.hypot(cx - x1, cy - y1) / span
    a1 = math.hypot(cx - x0, cy - y0) / span
    return np.array([a0, a1]) / (a0 + a1)


def beta(icp_xy: np.ndarray, foot0: np.ndarray, foot1: np.ndarray) -> np.ndarray:
    """Eq. (17): proximity of the ICP's feet-axis projection to each foot, shape (2,), sums to 1."""
    (x, y), (x0, y0), (x1, y1) = as_xy(icp_xy), as_xy(foot0), as_xy(foot1)
    b0 = beta_gamma_xy(x, y, x0, y0, x1, y1, None)[0]
    return np.array([b0, 1.0 - b0])


def beta_gamma_xy(
    x: float, y: float, x0: float, y0: float, x1: float, y1: float, sp: ConvexPolygon | None
) -> tuple[float, float]:
    """β₀ of eq. (17) and γ of eq. (18) (0 without ``sp``) for the ICP (x, y) and the foot
    centres :math:`X_0 = (x_0, y_0)`, :math:`X_1 = (x_1, y_1)`, on Python floats; the feet-axis
    projection :math:`X^{(p)}` (:func:`~wbc.balance.support.project_on_feet_axis`) is shared.

    .. math:: \\beta_0 = \\frac{\\lVert X^{(p)} - X_1\\rVert}{\\lVert X_0 - X_1\\rVert}, \\qquad
              \\gamma = \\frac{\\lVert X^{(p)} - \\xi\\rVert}{\\lVert X^{(p)} - X_{bound}\\rVert}
    """
    px, py = segment_point_xy(x, y, x0, y0, x1, y1)
    b0 = math.hypot(px - x1, py - y1) / math.hypot(x0 - x1, y0 - y1)
    if sp is None:
        return b0, 0.0
    bound = ray_exit_xy(sp, px, py, x, y)
    if bound is None:
        return b0, 0.0
    bx, by = bound
    return b0, math.hypot(px - x, py - y) / math.hypot(px - bx, py - by)


def ray_exit_point(
    polygon: ConvexPolygon, origin: np.ndarray, through: np.ndarray
) -> np.ndarray | None:
    """Where the ray from ``origin`` (inside) through ``through`` leaves the polygon, or None
    (:func:`ray_exit_xy` on arrays)."""
    exit_xy = ray_exit_xy(polygon, *as_xy(origin), *as_xy(through))
    return None if exit_xy is None else np.array(exit_xy)


def ray_exit_xy(
    polygon: ConvexPolygon, ox: float, oy: float, tx: float, ty: float
) -> tuple[float, float] | None:
    """:func:`ray_exit_point` on Python floats, from o = (ox, oy) through (tx, ty).

    Solves :math:`o + t d = a + s (b - a)` on each edge for the largest :math:`t > 0` with
    :math:`s \\in [0, 1]`.
    """
    dx, dy = tx - ox, ty - oy
    if dx * dx + dy * dy < 1e-24 or polygon.is_degenerate:
        return None
    best_t = None
    for ax, ay, ex, ey, _ in polygon.edge_rows:
        denom = dx * (-ey) - dy * (-ex)
        if abs(denom) < 1e-15:
            continue
        rx, ry = ax - ox, ay - oy
        t = (rx * (-ey) - ry * (-ex)) / denom
        s = (dx * ry - dy * rx) / denom
        if t > 0.0 and -1e-12 <= s <= 1.0 + 1e-12 and (best_t is None or t > best_t):
            best_t = t
    return None if best_t is None else (ox + best_t * dx, oy + best_t * dy)


def gamma(icp_xy: np.ndarray, foot0: np.ndarray, foot1: np.ndarray, sp: ConvexPolygon) -> float:
    """Eq. (18): how far the ICP is from the feet axis toward the SP boundary.

    0 on the axis, 1 on the boundary.
    """
    (x, y), (x0, y0), (x1, y1) = as_xy(icp_xy), as_xy(foot0), as_xy(foot1)
    return beta_gamma_xy(x, y, x0, y0, x1, y1, sp)[1]


def _branch(b0: float, gamma_value: float, nearer_left: bool, lam: float) -> float:
    if nearer_left:
        offset = math.log(1.0 - b0) / lam
        return 1.0 - math.exp(lam * (gamma_value + offset))
    offset = math.log(b0) / lam
    return math.exp(lam * (gamma_value + offset))


def alpha_from_beta_gamma(
    beta0: float, gamma_value: float, lam: float, blend: float = 0.0
) -> np.ndarray:
    """§4.2: α = (α0, α1) from β0, γ and λ < 0.

    The ICP is nearer the left foot (or as near) exactly when β0 ≥ 0.5 (β0 is the projection's
    proximity to
    the left foot, and distances to the feet compare as their projections on the axis do).

    Args:
        beta0: eq. (17) for the left foot.
        gamma_value: eq. (18).
        lam: λ < 0.
        blend: width δ of the β band where the two branches are blended (0: the paper's law).
    """
    if lam >= 0.0:
        raise ValueError(f"lambda must be < 0 (convergence of α to 1), got {lam}")
    b0 = min(1.0 - _BETA_CLIP, max(_BETA_CLIP, beta0))
    if blend <= 0.0 or abs(b0 - 0.5) >= blend / 2:
        a0 = _branch(b0, gamma_value, b0 >= 0.5, lam)
    else:
        u = (b0 - 0.5) / blend + 0.5  # 0 .. 1 across the band
        w = u * u * (3.0 - 2.0 * u)
        a0 = w * _branch(b0, gamma_value, True, lam) + (1.0 - w) * _branch(
            b0, gamma_value, False, lam
        )
    return np.array([a0, 1.0 - a0])
