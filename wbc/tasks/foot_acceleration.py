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
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from wbc.config.tasks import SwingFootTaskParams
from wbc.model.robot_model import RobotModel

__all__ = ["FootGains", "as_floats", "foot_acceleration", "foot_acceleration_values"]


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
    return np.array(
        foot_acceleration_values(
            model,
            foot,
            as_floats(position),
            as_floats(velocity),
            as_floats(acceleration),
            yaw,
            gains,
        )
    )


def foot_acceleration_values(
    model: RobotModel,
    foot: int,
    position: Sequence[float],
    velocity: Sequence[float],
    acceleration: Sequence[float],
    yaw: float,
    gains: FootGains,
) -> list[float]:
    """:func:`foot_acceleration` on Python floats: the target's position [m], velocity [m/s]
    and acceleration [m/s²] as three floats each, the six values as a list."""
    px, py, pz = model.sole_positions[foot].tolist()
    vx, vy, vz, wx, wy, wz = model.sole_twists[foot].tolist()
    tx, ty, tz = position
    dx, dy, dz = velocity
    ax, ay, az = acceleration
    c, s = math.cos(yaw), math.sin(yaw)
    R_des = np.array((c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)).reshape(3, 3)
    ex, ey, ez = pin.log3(R_des @ model.sole_rotations[foot].T).tolist()
    kp, kd, kp_rot, kd_rot = gains.kp, gains.kd, gains.kp_rot, gains.kd_rot
    return [
        ax + kp * (tx - px) + kd * (dx - vx),
        ay + kp * (ty - py) + kd * (dy - vy),
        az + kp * (tz - pz) + kd * (dz - vz),
        kp_rot * ex - kd_rot * wx,
        kp_rot * ey - kd_rot * wy,
        kp_rot * ez - kd_rot * wz,
    ]


def as_floats(vector: np.ndarray) -> list[float]:
    """A 3-vector as Python floats."""
    if type(vector) is np.ndarray and vector.dtype == np.float64:
        return vector.tolist()  # type: ignore[no-any-return]
    return [float(x) for x in vector]
