"""Joint-space PD around a reference posture, with optional stance gravity compensation.

.. math:: \\tau = K_p (q^{ref}_j - q_j) - K_d \\dot q_j + \\tau_g

For a floating-base robot standing on its feet, gravity is not compensated by the joint rows of
:math:`g(q)` alone: the ground carries the weight. With contact wrenches :math:`w` (both soles,
stacked, world axes) the static balance :math:`g = S^T\\tau_g + J_c^T w` splits into the base rows,
solved for the minimum-norm :math:`w = (J_{c,b}^T)^+ g_b`, and the joint rows,
:math:`\\tau_g = g_j - J_{c,j}^T w`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wbc.model.robot_model import RobotModel

__all__ = ["JointPD", "stance_gravity_torques"]


def stance_gravity_torques(model: RobotModel, q: np.ndarray) -> np.ndarray:
    """Joint torques (nj,) [N m] that hold the robot static on both soles at configuration ``q``.

    ``model`` must have been updated at ``q`` (its sole Jacobians are used).
    """
    g = model.gravity(q)
    J_c = model.J_soles.reshape(-1, model.nv)  # (12, nv)
    w = np.linalg.lstsq(J_c[:, :6].T, g[:6], rcond=None)[0]
    joints = model.actuated_v
    return g[joints] - J_c[:, joints].T @ w


@dataclass
class JointPD:
    """Joint PD controller.

    Attributes:
        model: the controller's model (updated by :meth:`compute`).
        q_ref: reference joint angles, controller order (nj,) [rad].
        kp: stiffness [N m/rad].
        kd: damping [N m s/rad].
        gravity_compensation: add :func:`stance_gravity_torques`.
    """

    model: RobotModel
    q_ref: np.ndarray
    kp: float
    kd: float
    gravity_compensation: bool = True

    def compute(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Torques (nj,) [N m] for state (q, v) in Pinocchio conventions."""
        joints_q = q[
            self.model.actuated_v + 1
        ]  # one-dof joints after the free flyer: idx_q = idx_v + 1
        tau = self.kp * (self.q_ref - joints_q) - self.kd * v[self.model.actuated_v]
        if self.gravity_compensation:
            self.model.update(q, v)
            tau += stance_gravity_torques(self.model, q)
        return tau
