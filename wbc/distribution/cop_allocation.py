"""Per-foot centres of pressure that realise a global COP under a given load split (eq. 1).

With foot loads split by α, the global COP of eq. (1) is :math:`\\sum_i \\alpha_i p_i`. Given a
target global COP :math:`p^d`, the per-foot COPs are the solution of

.. math:: \\min_{p_i \\in S_i} \\Big\\lVert \\sum_i \\alpha_i p_i - p^d \\Big\\rVert^2

(:math:`S_i` the sole polygons), a small QP (:func:`allocate_cops`). When the target is
reachable the global COP equals it; when it is not, it is the nearest reachable point.

:func:`cop_of_wrench` gives the ground COP of a wrench about the COM:

.. math:: p_x = c_x - \\frac{c_z F_x + M_y}{F_z}, \\qquad p_y = c_y + \\frac{M_x - c_z F_y}{F_z}
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import quadprog

from wbc.balance.geometry import alpha_facets, alpha_interval
from wbc.balance.polygon import ConvexPolygon, as_xy

__all__ = [
    "allocate_cops",
    "allocate_cops_xy",
    "cop_of_wrench",
    "cop_of_wrench_xy",
    "realizable_alpha_range",
]


def cop_of_wrench(wrench_com: np.ndarray, com: np.ndarray) -> np.ndarray:
    """Ground (z = 0) COP (2,) [m] of a wrench (force, moment about the COM ``com``)."""
    return np.array(cop_of_wrench_xy(wrench_com, com))


def cop_of_wrench_xy(wrench_com: np.ndarray, com: np.ndarray) -> tuple[float, float]:
    """:func:`cop_of_wrench` as two Python floats (x, y) [m]."""
    fx, fy, fz, mx, my, _ = wrench_com.tolist()
    cx, cy, cz = com.tolist()
    fz = max(fz, 1e-9)
    return cx - (cz * fx + my) / fz, cy + (mx - cz * fy) / fz


def allocate_cops(
    alpha: np.ndarray,
    target: np.ndarray,
    soles: Sequence[ConvexPolygon],
    regularization: float = 1e-10,
) -> np.ndarray:
    """Per-foot COPs (n, 2) [m] realising ``target`` as closely as the soles allow.

    Solved as one small QP (quadprog, called directly) in the stacked foot COPs,

    .. math:: \\min \\Big\\lVert \\sum_i \\alpha_i p_i - p^d \\Big\\rVert^2
              + \\epsilon \\sum_i \\lVert p_i - \\Pi_{S_i}(p^d) \\rVert^2
              \\quad \\text{s.t. } N_i p_i \\ge c_i

    (:math:`N_i, c_i`: the inward unit edge normals and offsets of sole i), whose small ε term
    picks, among the equally good allocations, the one with each COP nearest the target. A sole
    that carries no load keeps its COP at :math:`\\Pi_{S_i}(p^d)`. With one loaded sole (share
    s) the Hessian is :math:`(s^2 + \\epsilon) I` and the QP is the projection

    .. math:: p = \\Pi_S\\big((s\\,p^d + \\epsilon\\,\\Pi_S(p^d)) / (s^2 + \\epsilon)\\big),

    which for s = 1 (the whole load) is :math:`\\Pi_S(p^d)` (the point projected lies on the
    segment from :math:`p^d` to :math:`\\Pi_S(p^d)`, which all project there).
    """
    return np.array(allocate_cops_xy(alpha, target, soles, regularization))


def allocate_cops_xy(
    alpha: np.ndarray,
    target: np.ndarray,
    soles: Sequence[ConvexPolygon],
    regularization: float = 1e-10,
) -> list[list[float]]:
    """:func:`allocate_cops` as one ``[x, y]`` list of Python floats per sole [m] (the
    projections on Python floats, the QP's constraints kept from the last call with the same
    soles: :func:`_sole_constraints`)."""
    tx, ty = as_xy(target)
    nearest = [list(sole.project_xy(tx, ty)) for sole in soles]
    shares_all = alpha.tolist() if isinstance(alpha, np.ndarray) else [float(a) for a in alpha]
    loaded = [i for i, a in enumerate(shares_all) if a > 1e-9 and not soles[i].is_degenerate]
    if not loaded:
        return nearest
    shares = [shares_all[i] for i in loaded]
    eps = regularization
    if len(loaded) == 1:
        i, share = loaded[0], shares[0]
        if share == 1.0:
            return nearest
        nx, ny = nearest[i]
        scale = share * share + eps
        nearest[i] = list(
            soles[i].project_xy((share * tx + eps * nx) / scale, (share * ty + eps * ny) / scale)
        )
        return nearest
    # P = (s sᵀ + ε I) ⊗ I₂ and a = s ⊗ p^d + ε Π(p^d); C = blockdiag(N_iᵀ) (_sole_constraints).
    k = len(loaded)
    outer = [[share_j * share_m for share_m in shares] for share_j in shares]  # s sᵀ
    linear = []
    for j, (i, share_j) in enumerate(zip(loaded, shares, strict=True)):
        outer[j][j] += eps
        nx, ny = nearest[i]
        linear += [share_j * tx + eps * nx, share_j * ty + eps * ny]
    hessian = np.zeros((2 * k, 2 * k))
    hessian[0::2, 0::2] = outer  # the x rows and columns
    hessian[1::2, 1::2] = outer  # the y ones
    constraints, offsets = _sole_constraints(tuple(soles[i] for i in loaded))
    try:
        x = quadprog.solve_qp(hessian, np.array(linear), constraints, offsets)[0]
    except ValueError:  # pragma: no cover - the feasible set is never empty
        return nearest
    solution = x.tolist()
    for j, i in enumerate(loaded):  # exact inside (round-off)
        nearest[i] = list(soles[i].project_xy(solution[2 * j], solution[2 * j + 1]))
    return nearest


#: The last loaded soles and their QP constraints (one entry: a phase's inner soles are the same
#: objects tick after tick; held here, so compared by identity).
_last_constraints: list[tuple[tuple[ConvexPolygon, ...], np.ndarray, np.ndarray]] = []


def _sole_constraints(soles: tuple[ConvexPolygon, ...]) -> tuple[np.ndarray, np.ndarray]:
    """The constraints :math:`C^T p \\ge b` of the stacked COPs in the soles: C (2 n, m) the
    block diagonal of the soles' :math:`N_i^T`, b (m,) their offsets :math:`c_i` (kept for the
    next call with the same soles: quadprog reads them only, and it takes no read-only arrays)."""
    if _last_constraints:
        kept, constraints, offsets = _last_constraints[0]
        if len(kept) == len(soles) and all(a is b for a, b in zip(kept, soles, strict=True)):
            return constraints, offsets
    planes = [sole.halfplanes for sole in soles]
    constraints = np.zeros((2 * len(soles), sum(len(c) for _, c in planes)))
    column = 0
    for j, (normals, _) in enumerate(planes):
        constraints[2 * j : 2 * j + 2, column : column + len(normals)] = normals.T
        column += len(normals)
    offsets = np.concatenate([c for _, c in planes])
    _last_constraints[:] = [(soles, constraints, offsets)]
    return constraints, offsets


def realizable_alpha_range(
    target: np.ndarray, sole0: ConvexPolygon, sole1: ConvexPolygon
) -> tuple[float, float] | None:
    """Interval of α₀ for which eq. (1) can put the global COP at ``target``, COPs in the soles
    (:func:`wbc.balance.geometry.alpha_interval` on the two soles' facets, built here; the ICP
    layer's per-phase geometry keeps them between ticks). None outside the support polygon."""
    return alpha_interval(alpha_facets(sole0, sole1), target)
