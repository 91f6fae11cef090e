"""Re-checking a solver's answer: primal residual, dual residual and duality gap.

The same quantities as qpbenchmark (through ``qpsolvers.Solution``), computed here from x and
the multipliers on the problem's arrays, for

.. math::

    \\min_x \\tfrac12 x^T P x + q^T x \\quad\\text{s.t.}\\quad G x \\le h,\\; A x = b,\\;
    lb \\le x \\le ub:

.. math::

    r_p = \\max(\\lVert A x - b \\rVert_\\infty, [G x - h]^+, [lb - x]^+, [x - ub]^+),\\quad
    r_d = \\lVert P x + q + A^T y + G^T z + z_{box} \\rVert_\\infty,

.. math::

    r_g = | x^T P x + q^T x + b^T y + h^T z + lb^T z_{box}^- + ub^T z_{box}^+ |.

A solution counts as a success only when the solver reported one *and* all three are strictly
below the settings' tolerances; a missing multiplier that the problem needs makes the residual
infinite (a failure), as in qpsolvers.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from wbc.bench.settings import BenchSetting

__all__ = ["Residuals", "is_success", "kkt_residuals"]


@dataclass(frozen=True)
class Residuals:
    """Optimality conditions of one answer (``inf`` when undefined).

    Attributes:
        primal: largest constraint violation [units of the rows].
        dual: stationarity residual [units of the cost gradient].
        gap: duality gap [units of the cost].
    """

    primal: float
    dual: float
    gap: float


_NONE = Residuals(math.inf, math.inf, math.inf)


def kkt_residuals(
    arrays: Mapping[str, np.ndarray],
    x: np.ndarray | None,
    y: np.ndarray | None = None,
    z: np.ndarray | None = None,
    z_box: np.ndarray | None = None,
) -> Residuals:
    """The residuals of (x, y, z, z_box) on the problem ``arrays`` (module docstring).

    Args:
        arrays: ``P, q, G, h, A, b, lb, ub``; a part with 0 rows is absent.
        x: primal solution (n,), or None.
        y: equality multipliers (m_eq,); z: inequality multipliers (m_in,); z_box: bound
            multipliers (n,); None when the solver gave none.
    """
    if x is None or not np.isfinite(x).all():
        return _NONE
    P, q = arrays["P"], arrays["q"]
    G, h, A, b = arrays["G"], arrays["h"], arrays["A"], arrays["b"]
    lb, ub = arrays["lb"], arrays["ub"]
    has_G, has_A, has_box = G.shape[0] > 0, A.shape[0] > 0, lb.shape[0] > 0 or ub.shape[0] > 0
    violations = [0.0]
    if has_G:
        violations.append(float(np.max(G @ x - h)))
    if has_A:
        violations.append(float(np.max(np.abs(A @ x - b))))
    if lb.shape[0]:
        violations.append(float(np.max(lb - x)))
    if ub.shape[0]:
        violations.append(float(np.max(x - ub)))
    primal = max(violations)
    missing = (has_G and z is None) or (has_A and y is None) or (has_box and z_box is None)
    if missing:
        return Residuals(primal, math.inf, math.inf)
    Px = P @ x
    stationarity = Px + q
    gap = float(x @ Px + q @ x)
    if has_G and z is not None:
        stationarity = stationarity + G.T @ z
        gap += float(h @ z)
    if has_A and y is not None:
        stationarity = stationarity + A.T @ y
        gap += float(b @ y)
    if has_box and z_box is not None:
        stationarity = stationarity + z_box
        if lb.shape[0]:
            gap += float(lb @ np.minimum(z_box, 0.0))
        if ub.shape[0]:
            gap += float(ub @ np.maximum(z_box, 0.0))
    dual = float(np.max(np.abs(stationarity)))
    return Residuals(primal, dual, abs(gap))


def is_success(found: bool, residuals: Residuals, setting: BenchSetting) -> bool:
    """The solver reported a solution and each residual is strictly below its tolerance (NaN
    fails)."""
    return bool(
        found
        and residuals.primal < setting.primal
        and residuals.dual < setting.dual
        and residuals.gap < setting.gap
    )
