"""SwingFootTask: a swing sole tracking a target trajectory (6 rows of sole acceleration).

.. math::
   J_i \\dot v + \\dot J_i v = a_i, \\qquad
   a_i = \\begin{bmatrix} \\ddot p^d + K_p (p^d - p) + K_d (\\dot p^d - \\dot p) \\\\
       K_R \\log(R^d R^T) - K_\\omega \\omega \\end{bmatrix}

with :math:`R^d` flat at the target yaw: the law of
:func:`wbc.distribution.swing_control.foot_acceleration`, which computes :math:`a_i` here.
Classical acceleration of the sole origin [m/s²] and angular acceleration [rad/s²], world axes.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from wbc.distribution.swing_control import FootGains, foot_acceleration
from wbc.exceptions import WbcError
from wbc.model.robot_model import RobotModel
from wbc.qp.layout import VariableLayout
from wbc.tasks.base import AccelerationTask, vector_parameter

__all__ = ["SwingFootTask"]


class SwingFootTask(AccelerationTask):
    """Swing-foot tracking task on sole ``foot`` (6 rows).

    Args:
        layout: decision-vector layout (uses ``dv``).
        foot: sole index (0 = left, 1 = right).
        weight: weight [-], scalar or per row (6,).
        gains: PD gains (linear [1/s², 1/s], angular [1/s², 1/s]).
        priority: hierarchy level.
        name: label (default ``swing{foot}``).

    Raises:
        WbcError: :meth:`update` before :meth:`set_target`.
    """

    def __init__(
        self,
        layout: VariableLayout,
        foot: int,
        weight: ArrayLike = 1.0,
        gains: FootGains | None = None,
        priority: int = 1,
        name: str | None = None,
    ) -> None:
        if isinstance(foot, bool) or not isinstance(foot, int | np.integer) or foot < 0:
            raise WbcError(f"SwingFootTask: foot must be an index >= 0, got {foot!r}")
        super().__init__(layout, 6, weight, priority, name or f"swing{foot}")
        self.foot = int(foot)
        self.gains = FootGains()
        self.set_gains(self.gains if gains is None else gains)
        self.position = np.zeros(3)
        self.velocity = np.zeros(3)
        self.acceleration = np.zeros(3)
        self.yaw = 0.0
        self._has_target = False

    def set_gains(self, gains: FootGains) -> None:
        """Replace the PD gains."""
        for key in ("kp", "kd", "kp_rot", "kd_rot"):
            value = getattr(gains, key)
            if not np.isfinite(value) or value < 0.0:
                raise WbcError(f"{self.name}: gain {key} must be finite and >= 0, got {value}")
        self.gains = gains

    def set_target(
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
        self.position[:] = vector_parameter(position, 3, f"{self.name}: position")
        self.velocity[:] = vector_parameter(velocity, 3, f"{self.name}: velocity")
        self.acceleration[:] = vector_parameter(acceleration, 3, f"{self.name}: acceleration")
        self.yaw = float(vector_parameter(yaw, 1, f"{self.name}: yaw")[0])
        self._has_target = True

    def _compute(self, model: RobotModel) -> None:
        if not self._has_target:
            raise WbcError(f"{self.name}: call set_target(...) before update")
        if self.foot >= len(model.sole_frame_ids):
            raise WbcError(
                f"{self.name}: foot {self.foot} out of range; the model has "
                f"{len(model.sole_frame_ids)} soles"
            )
        self.jacobian[:] = model.J_soles[self.foot]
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
