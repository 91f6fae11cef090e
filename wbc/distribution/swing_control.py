"""Swing-foot tracking by a Cartesian PD through the swing leg's Jacobian.

.. math::
   w_{sw} = \\begin{bmatrix} K_p (p^d - p) + K_d (\\dot p^d - \\dot p) + m_{leg}\\,\\ddot p^d \\\\
            K_R \\log(R^d R^T) - K_\\omega \\omega \\end{bmatrix}, \\qquad
   \\tau_{sw} = J_{sw, legs}^T\\, w_{sw}

with :math:`J_{sw}` the swing sole's ``LOCAL_WORLD_ALIGNED`` Jacobian restricted to the swing
leg's joints; the leg's own weight and velocity terms are in :math:`h_j`, added by the strategy.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from wbc.control.stepping import SwingTarget
from wbc.model.robot_model import RobotModel

__all__ = ["SwingGains", "swing_leg_torques"]


@dataclass(frozen=True)
class SwingGains:
    """Swing PD gains: linear [N/m, N s/m], angular [N m/rad, N m s/rad], feed-forward mass [kg]."""

    kp: float = 4000.0
    kd: float = 120.0
    kp_rot: float = 300.0
    kd_rot: float = 20.0
    mass: float = 8.0


def swing_leg_torques(model: RobotModel, target: SwingTarget, gains: SwingGains) -> np.ndarray:
    """Torques (nj,) on the swing leg's joints (zero elsewhere) that track ``target``."""
    foot = target.foot
    placement = model.sole_placements_world[foot]
    J = model.J_soles[foot]  # (6, nv) LOCAL_WORLD_ALIGNED
    twist = J @ model.v
    c, s = np.cos(target.yaw), np.sin(target.yaw)
    R_des = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    w = np.empty(6)
    w[:3] = (
        gains.kp * (target.position - placement.translation)
        + gains.kd * (target.velocity - twist[:3])
        + gains.mass * target.acceleration
    )
    w[3:] = gains.kp_rot * pin.log3(R_des @ placement.rotation.T) - gains.kd_rot * twist[3:]
    joints = model.leg_v[foot]
    tau = np.zeros(len(model.actuated_v))
    tau[model.leg_joint_index[foot]] = J[:, joints].T @ w
    return tau
