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
    regularization: float = 1e-10,
) -> np.ndarray:
    """Per-foot COPs (n, 2) [m] realising ``target`` as closely as the soles allow.

    Solved as one small QP (quadprog, called directly) in the stacked foot COPs,

    .. math:: \\min \\Big\\lVert \\sum_i \\alpha_i p_i - p^d \\Big\\rVert^2
              + \\epsilon \\sum_i \\lVert p_i - \\Pi_{S_i}(p^d) \\rVert^2
              \\quad \\text{s.t. } N_i p_i \\ge c_i

    (:math:`N_i, c_i`: the inward unit edge normals and offsets of sole i), whose small ε term
    picks, among the equally good allocations, the one with each COP nearest the target. A sole
    that carries no load keeps its COP at :math:`\\Pi_{S_i}(p^d)`.
    """
    target = np.asarray(target, float)
    nearest = np.array([sole.project(target) for sole in soles])
    loaded = [i for i, a in enumerate(alpha) if a > 1e-9 and not soles[i].is_degenerate]
    if not loaded:
        return nearest
    k = len(loaded)
    shares = np.asarray(alpha, float)[loaded]
    # P = (s sᵀ) ⊗ I₂ + ε I and a = s ⊗ p^d + ε Π(p^d), written out (np.kron is slow on 2 × 2).
    outer = np.multiply.outer(shares, shares)
    P = np.zeros((2 * k, 2 * k))
    P[0::2, 0::2] = outer
    P[1::2, 1::2] = outer
    P.flat[:: 2 * k + 1] += regularization
    a = (shares[:, None] * target).reshape(-1) + regularization * nearest[loaded].reshape(-1)
    planes = [soles[i].halfplanes for i in loaded]
    C = np.zeros((sum(len(c) for _, c in planes), 2 * k))
    row = 0
    for j, (normals, _) in enumerate(planes):
        C[row : row + len(normals), 2 * j : 2 * j + 2] = normals
        row += len(normals)
    b = np.concatenate([c for _, c in planes])
    try:
        x = quadprog.solve_qp(P, a, C.T, b)[0]
    except ValueError:  # pragma: no cover - the feasible set is never empty
        return nearest
    cops = nearest.copy()
    for j, i in enumerate(loaded):
        cops[i] = soles[i].project(x[2 * j : 2 * j + 2])  # exact inside (round-off only)
    return cops


def realizable_alpha_range(
    target: np.ndarray, sole0: ConvexPolygon, sole1: ConvexPolygon
) -> tuple[float, float] | None:
    """Interval of α₀ for which eq. (1) can put the global COP at ``target``, COPs in the soles
    (:func:`wbc.balance.geometry.alpha_interval` on the two soles' facets, built here; the ICP
    layer's per-phase geometry keeps them between ticks). None outside the support polygon."""
    return alpha_interval(alpha_facets(sole0, sole1), target)
