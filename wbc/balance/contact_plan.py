"""What the strategy must do with each foot this tick: the stepping phase, the stance feet, the
swing target. Produced by the stepping logic (:mod:`wbc.control.stepping`), read by every
distribution strategy and task, so it lives below both.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

import numpy as np

__all__ = ["ContactPlan", "Phase", "SwingTarget"]


class Phase(StrEnum):
    """Stepping phase (logged by name)."""

    DOUBLE_SUPPORT = "double_support"
    WEIGHT_SHIFT = "weight_shift"
    SWING = "swing"
    LANDING = "landing"


@dataclass(frozen=True)
class SwingTarget:
    """Desired motion of the swing sole origin (world) [m, m/s, m/s²], sole kept flat."""

    foot: int
    position: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    yaw: float


@dataclass(frozen=True)
class ContactPlan:
    """What the strategy must do with each foot this tick.

    Attributes:
        phase: stepping phase.
        stance: feet that support the robot.
        alpha_min_support: lower bound on the support leg's α (weight shift), or 0.
        support: the support foot during a step, or None.
        swing: the swing target, or None.
        touchdown: True on the tick a step has just landed.
        anchors: where each stance sole should stay: its position at the last touchdown (2, 3) [m].
    """

    phase: Phase
    stance: tuple[bool, bool]
    alpha_min_support: float
    support: int | None
    swing: SwingTarget | None
    touchdown: bool = False
    anchors: np.ndarray | None = None
