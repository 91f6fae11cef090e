"""Leg reach: the highest COM height the stance legs allow where the COM is going.

The layer holds the COM at the height it had at the start (the LIP's constant height). After a
wide step the COM converges toward an ICP next to one foot, and at that height the other leg
cannot reach its foot any more: its knee straightens, the leg turns singular, and the torques
the distribution asks for explode (exo12 hit its knee stop 0.17 s after a 0.45 m lateral step,
then every joint saturated). A standing person lowers the pelvis instead. With the hips carried
rigidly with the COM (offset :math:`r_i = h_i - c`) and the COM moved horizontally to
:math:`x_t`, leg i keeps its hip–ankle distance below :math:`\\kappa L` if

.. math::
   z \\le a_{i,z} - r_{i,z} + \\sqrt{(\\kappa L)^2 - d_i^2}, \\qquad
   d_i = \\lVert x_t + r_{i,xy} - a_{i,xy} \\rVert

with :math:`a_i` the ankle, L the hip–ankle length of the straight leg and κ < 1 the largest
extension allowed. The height reference is the smallest of these bounds and the held height.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

__all__ = ["reachable_com_height"]


def reachable_com_height(
    com: np.ndarray | Sequence[float],
    target_xy: np.ndarray | Sequence[float],
    hips_world: np.ndarray,
    ankles_world: np.ndarray,
    stance: tuple[bool, ...],
    leg_length: float,
    extension: float,
) -> float:
    """Highest COM height [m] at which every stance leg reaches its ankle (module docstring).

    Args:
        com: current COM (3,) [m].
        target_xy: horizontal position the COM is moving to, e.g. the ICP (2,) [m].
        hips_world: hip joint centres (n, 3) [m].
        ankles_world: ankle joint centres (n, 3) [m].
        stance: legs that carry the robot.
        leg_length: hip–ankle distance with the knee straight [m].
        extension: κ, largest allowed fraction of ``leg_length`` (0, 1].

    Returns:
        The bound; ``inf`` with no stance leg. A leg whose ankle is out of horizontal reach
        bounds the height at its hip–ankle level difference of zero (the lowest the formula gives).
    """
    reach = extension * leg_length
    bound = math.inf
    cx, cy, cz = _floats(com)
    tx, ty = _floats(target_xy)
    hips, ankles = _floats(hips_world), _floats(ankles_world)
    for (hx, hy, hz), (ax, ay, az), on in zip(hips, ankles, stance, strict=True):
        if not on:
            continue
        d = math.hypot(tx + (hx - cx) - ax, ty + (hy - cy) - ay)
        vertical = math.sqrt(max(reach * reach - d * d, 0.0))
        bound = min(bound, az - (hz - cz) + vertical)
    return bound


def _floats(values: np.ndarray | Sequence[Any]) -> Sequence[Any]:
    """An array as (nested) lists of Python floats; a tuple (of Python floats) as it is."""
    if isinstance(values, tuple):
        return values
    return np.asarray(values, float).tolist()  # type: ignore[no-any-return]
