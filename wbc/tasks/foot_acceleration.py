"""Desired sole accelerations: swing-foot tracking and stance-foot drift correction.

.. math::
   a = \\begin{bmatrix} \\ddot p^d + K_p (p^d - p) + K_d (\\dot p^d - \\dot p) \\\\
       K_R \\log(R^d R^T) - K_\\omega \\omega \\end{bmatrix}

(classical acceleration of the sole origin and angular acceleration, world axes) with
:math:`R^d` flat at the target yaw. For a stance foot the target is its anchor at rest, so the
term only corrects drift.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from wbc.config.tasks import SwingFootTaskParams
from wbc.model.robot_model import RobotModel

__all__ = ["FootGains", "foot_acceleration"]


@dataclass(frozen=True)
class FootGains:
    """Acceleration-level PD gains: linear [1/s², 1/s], angular [1/s², 1/s] (no defaults here:
    the swing foot's are :class:`wbc.config.tasks.SwingFootTaskParams`', the stance hold's
    :data:`wbc.distribution.foot_motion.STANCE_HOLD_GAINS`)."""

    kp: float
    kd: float
    kp_rot: float
    kd_rot: float

    @classmethod
    def of(cls, params: SwingFootTaskParams) -> FootGains:
        """The gains of a swing-foot task record."""
        return cls(kp=params.kp, kd=params.kd, kp_rot=params.kp_rot, kd_rot=params.kd_rot)


def foot_acceleration(
    model: RobotModel,
    foot: int,
    position: np.ndarray,
    velocity: np.ndarray,
    acceleration: np.ndarray,
    yaw: float,
    gains: FootGains,
) -> np.ndarray:
    """Desired classical sole acceleration (6,) toward the target (see module docstring)."""
    placement = model.sole_placements_world[foot]
    twist = model.sole_twists[foot]
    c, s = math.cos(yaw), math.sin(yaw)
    R_des = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    a = np.empty(6)
    a[:3] = (
        acceleration
        + gains.kp * (position - placement.translation)
        + gains.kd * (velocity - twist[:3])
    )
    a[3:] = gains.kp_rot * pin.log3(R_des @ placement.rotation.T) - gains.kd_rot * twist[3:]
    return a
