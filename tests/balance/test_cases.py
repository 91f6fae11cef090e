"""The three balance cases of §2.1 (``wbc.balance.cases.classify``) on a rectangular SP/SZ.

The reference is an axis-aligned box test written here: SP = [-a, a] x [-b, b], SZ the same box
scaled by the ratio about the origin; boundary points count as inside.
"""

from __future__ import annotations

import numpy as np
import pytest

from wbc.balance.cases import BalanceCase, classify
from wbc.balance.polygon import ConvexPolygon
from wbc.balance.support import stability_zone

A, B, RATIO = 0.1, 0.15, 0.7
SP = ConvexPolygon.hull(np.array([[A, B], [-A, B], [-A, -B], [A, -B]]))
SZ = stability_zone(SP, RATIO)


def in_box(p: np.ndarray, a: float, b: float) -> bool:
    return abs(p[0]) <= a and abs(p[1]) <= b


@pytest.mark.parametrize(
    ("point", "case"),
    [
        ((0.0, 0.0), BalanceCase.INSIDE_SZ),
        ((RATIO * A, 0.0), BalanceCase.INSIDE_SZ),  # on the SZ boundary
        ((RATIO * A, RATIO * B), BalanceCase.INSIDE_SZ),  # SZ corner
        ((RATIO * A + 1e-6, 0.0), BalanceCase.OUTSIDE_SZ),
        ((0.0, -0.12), BalanceCase.OUTSIDE_SZ),
        ((A, 0.02), BalanceCase.OUTSIDE_SZ),  # on the SP boundary
        ((-A, -B), BalanceCase.OUTSIDE_SZ),  # SP corner
        ((A + 1e-6, 0.0), BalanceCase.OUTSIDE_SP),
        ((0.3, 0.4), BalanceCase.OUTSIDE_SP),
    ],
)
def test_classify_known_points(point: tuple[float, float], case: BalanceCase) -> None:
    assert classify(np.array(point), SP, SZ) is case


def test_classify_random_points_vs_box_test() -> None:
    rng = np.random.default_rng(0)
    counts = dict.fromkeys(BalanceCase, 0)
    for p in rng.uniform(-0.2, 0.2, size=(2000, 2)):
        if in_box(p, RATIO * A, RATIO * B):
            expected = BalanceCase.INSIDE_SZ
        elif in_box(p, A, B):
            expected = BalanceCase.OUTSIDE_SZ
        else:
            expected = BalanceCase.OUTSIDE_SP
        counts[expected] += 1
        assert classify(p, SP, SZ) is expected
    assert min(counts.values()) > 50
