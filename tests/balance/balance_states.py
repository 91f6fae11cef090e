"""Shared set-up of the layer tests: an ideal LIP of 70 kg at 0.9 m on two flat soles.

Feet at (0, ±0.1), soles 0.2 x 0.1 m: SP = [-0.1, 0.1] x [-0.15, 0.15], SZ its 70 % scaling.
"""

from __future__ import annotations

import math

import numpy as np

from wbc.balance.layer import FeetState
from wbc.balance.support import sole_corners

MASS, Z, G = 70.0, 0.9, 9.81
W0 = math.sqrt(G / Z)


def feet_state(stance: tuple[bool, bool] = (True, True)) -> FeetState:
    centers = np.array([[0.0, 0.1], [0.0, -0.1]])
    corners = tuple(
        sole_corners(np.array([c[0], c[1], 0.0]), np.eye(3), (0.1, 0.05)) for c in centers
    )
    return FeetState(centers, corners, np.zeros(2), stance)
