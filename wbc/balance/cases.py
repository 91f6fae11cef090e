"""The three cases of §2.1: where the ICP is relative to the stability zone and support polygon."""

from __future__ import annotations

from enum import StrEnum

import numpy as np

from wbc.balance.polygon import ConvexPolygon, as_xy

__all__ = ["BalanceCase", "classify", "classify_xy"]


class BalanceCase(StrEnum):
    """Balance case, written by name in logs.

    * ``inside_sz``: stable, no correction (:math:`\\xi^d = \\xi`);
    * ``outside_sz``: inside SP but outside SZ, the ICP is brought back onto SZ;
    * ``outside_sp``: unstable, a step is prepared and taken.
    """

    INSIDE_SZ = "inside_sz"
    OUTSIDE_SZ = "outside_sz"
    OUTSIDE_SP = "outside_sp"


def classify(icp_xy: np.ndarray, sp: ConvexPolygon, sz: ConvexPolygon) -> BalanceCase:
    """Case of the ICP (2,): a point on a boundary counts as inside it."""
    return classify_xy(*as_xy(icp_xy), sp, sz)


def classify_xy(x: float, y: float, sp: ConvexPolygon, sz: ConvexPolygon) -> BalanceCase:
    """:func:`classify` for the ICP (x, y) [m] given as Python floats."""
    if not sp.contains_xy(x, y):
        return BalanceCase.OUTSIDE_SP
    if not sz.contains_xy(x, y):
        return BalanceCase.OUTSIDE_SZ
    return BalanceCase.INSIDE_SZ
