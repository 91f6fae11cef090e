"""SwingFootTask: a swing sole tracking a target trajectory (6 rows of sole acceleration).

.. math::
   J_i \\dot v + \\dot J_i v = a_i, \\qquad
   a_i = \\begin{bmatrix} \\ddot p^d + K_p (p^d - p) + K_d (\\dot p^d - \\dot p) \\\\
       K_R \\log(R^d R^T) - K_\\omega \\omega \\end{bmatrix}

with :math:`R^d` flat at the target yaw: the law of
:func:`wbc.tasks.foot_acceleration.foot_acceleration`, which computes :math:`a_i` here.
Classical acceleration of the sole origin [m/s²] and angular acceleration [rad/s²], world axes.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from wbc.exceptions import WbcError
from wbc.model.robot_model import RobotModel
from wbc.qp.layout import VariableLayout
from wbc.tasks.base import AccelerationTask, vector_parameter
from wbc.tasks.foot_acceleration import FootGains, foot_acceleration

__all__ = ["SwingFootTask"]


class SwingFootTask(AccelerationTask):
    """Swing-foot tracking task on sole ``foot`` (6 rows).

    Args:
        layout: decision-vector layout (uses ``dv``).
        foot: sole index (0 = left, 1 = right).
        weight: weight [-], scalar or per row (6,).
        priority: hierarchy level.
        kp: position gain [1/s²], >= 0.
        kd: linear velocity gain [1/s], >= 0.
        kp_rot: orientation gain [1/s²], >= 0.
        kd_rot: angular velocity gain [1/s], >= 0.
        name: label (default ``swing{foot}``).

    Raises:
        ReferenceNotSet: :meth:`update` of the active task before :meth:`set_reference` (a
            swing target has no neutral value).
    """

    def __init__(
        self,
        layout: VariableLayout,
        foot: int,
        *,
        weight: ArrayLike,
        priority: int,
        kp: float,
        kd: float,
        kp_rot: float,
        kd_rot: float,
        name: str | None = None,
    ) -> None:
        if isinstance(foot, bool) or not isinstance(foot, int | np.integer) or foot < 0:
            raise WbcError(f"SwingFootTask: foot must be an index >= 0, got {foot!r}")
        super().__init__(layout, 6, weight=weight, priority=priority, name=name or f"swing{foot}")
        self.foot = int(foot)
        self.set_gains(kp=kp, kd=kd, kp_rot=kp_rot, kd_rot=kd_rot)
        self.position = np.zeros(3)
        self.velocity = np.zeros(3)
        self.acceleration = np.zeros(3)
        self.yaw = 0.0

    def set_gains(self, *, kp: float, kd: float, kp_rot: float, kd_rot: float) -> None:
        """PD gains: linear kp [1/s²], kd [1/s], angular kp_rot [1/s²], kd_rot [1/s], >= 0."""
        values = {"kp": kp, "kd": kd, "kp_rot": kp_rot, "kd_rot": kd_rot}
        for key, value in values.items():
            if not np.isfinite(value) or value < 0.0:
                raise WbcError(f"{self.name}: gain {key} must be finite and >= 0, got {value}")
        #: the gains as :func:`~wbc.tasks.foot_acceleration.foot_acceleration` takes them
        self.gains = FootGains(**{k: float(v) for k, v in values.items()})

    def set_reference(
        self,
        position: ArrayLike,
        velocity: ArrayLike = 0.0,
        acceleration: ArrayLike = 0.0,
        yaw: float = 0.0,
    ) -> None:
        """Target of the sole origin, world.

        Args:
            position: :math:`p^d` (3,) [m].
            velocity: :math:`\\dot p^d` (3,) [m/s].
            acceleration: :math:`\\ddot p^d` (3,) [m/s²].
            yaw: target sole yaw ψ [rad] (sole flat: :math:`R^d = R_z(ψ)`).
        """
        vector_parameter(position, 3, f"{self.name}: position", out=self.position)
        vector_parameter(velocity, 3, f"{self.name}: velocity", out=self.velocity)
        vector_parameter(acceleration, 3, f"{self.name}: acceleration", out=self.acceleration)
        self.yaw = float(vector_parameter(yaw, 1, f"{self.name}: yaw")[0])
        self._mark_reference_set()

    def _check_model(self, model: RobotModel) -> None:
        super()._check_model(model)
        if self.foot >= len(model.sole_frame_ids):
            raise WbcError(
                f"{self.name}: foot {self.foot} out of range; the model has "
                f"{len(model.sole_frame_ids)} soles"
            )

    def _compute(self, model: RobotModel) -> None:
        self._jacobian[...] = model.J_soles[self.foot]
        self.drift[:] = model.sole_drifts[self.foot]
        self.desired[:] = foot_acceleration(
            model,
            self.foot,
            self.position,
            self.velocity,
            self.acceleration,
            self.yaw,
            self.gains,
        )
