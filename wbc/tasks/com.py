"""ComTask: centre-of-mass acceleration (or linear momentum rate) toward a reference.

.. math::
   J_{com}\\dot v + \\dot J_{com} v = \\ddot c^d, \\qquad
   \\ddot c^d = \\ddot c^{ff} + K_p (c^d - c) + K_d (\\dot c^d - \\dot c)

per world axis (3 rows), with c the COM [m], :math:`K_p` [1/s²], :math:`K_d` [1/s] diagonal.
The balance layer's LIP acceleration (paper eq. 11) :math:`\\omega_0^2 (c - p^d)` goes in the
feed-forward in x, y with zero gains there, while gains on z hold the height.

``mode="linear_momentum"`` multiplies the rows by the total mass m [kg], i.e. the residual is the
linear momentum rate error :math:`\\dot p - m\\ddot c^d` [N] (:math:`\\dot p = m\\ddot c`), which
puts the task on the same scale as the contact forces.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from numpy.typing import ArrayLike

from wbc.exceptions import WbcError
from wbc.model.robot_model import RobotModel
from wbc.qp.layout import VariableLayout
from wbc.tasks.base import AccelerationTask, vector_parameter

__all__ = ["ComTask"]

_MODES = ("acceleration", "linear_momentum")


class ComTask(AccelerationTask):
    """COM acceleration task, 3 rows (world x, y, z).

    Args:
        layout: decision-vector layout (uses ``dv``).
        weight: weight [-], scalar or per axis (3,).
        priority: hierarchy level (0 = most important).
        kp: position gain [1/s²], scalar or per axis (3,); 0 (no feedback) unless given.
        kd: velocity gain [1/s], scalar or per axis (3,); 0 unless given.
        name: label.
        mode: ``"acceleration"`` (rows in m/s²) or ``"linear_momentum"`` (rows times the mass, N).

    ``wbc_qp``'s COM task has no gains (its record, :class:`~wbc.config.tasks.ComTaskParams`,
    has none): the ICP layer gives the acceleration as a feed-forward.
    """

    def __init__(
        self,
        layout: VariableLayout,
        *,
        weight: ArrayLike,
        priority: int,
        kp: ArrayLike = 0.0,
        kd: ArrayLike = 0.0,
        name: str = "com",
        mode: Literal["acceleration", "linear_momentum"] = "acceleration",
    ) -> None:
        if mode not in _MODES:
            raise WbcError(f"ComTask mode {mode!r} unknown; modes are: {', '.join(_MODES)}")
        super().__init__(layout, 3, weight=weight, priority=priority, name=name)
        self.mode = mode
        self.kp = np.zeros(3)
        self.kd = np.zeros(3)
        self.set_gains(kp=kp, kd=kd)
        self.position_ref = np.zeros(3)
        self.velocity_ref = np.zeros(3)
        self.acceleration_ff = np.zeros(3)
        self._hold_current = True

    def set_gains(self, *, kp: ArrayLike, kd: ArrayLike) -> None:
        """PD gains: kp [1/s²], kd [1/s], scalars or per axis (3,), >= 0."""
        vector_parameter(kp, 3, f"{self.name}: kp", nonnegative=True, out=self.kp)
        vector_parameter(kd, 3, f"{self.name}: kd", nonnegative=True, out=self.kd)
        self._feedback = bool(self.kp.any() or self.kd.any())

    def set_reference(
        self,
        position: ArrayLike | None = None,
        velocity: ArrayLike = 0.0,
        acceleration: ArrayLike = 0.0,
    ) -> None:
        """Reference COM trajectory, world axes (every call sets all three).

        Args:
            position: :math:`c^d` (3,) [m]; None: hold the COM where it is at the next
                :meth:`update`.
            velocity: :math:`\\dot c^d` (3,) [m/s].
            acceleration: feed-forward :math:`\\ddot c^{ff}` (3,) [m/s²].
        """
        name = self.name
        if position is not None:
            vector_parameter(position, 3, f"{name}: position", out=self.position_ref)
        vector_parameter(velocity, 3, f"{name}: velocity", out=self.velocity_ref)
        vector_parameter(acceleration, 3, f"{name}: acceleration", out=self.acceleration_ff)
        self._hold_current = position is None
        self._mark_reference_set()

    def _compute(self, model: RobotModel) -> None:
        if self._hold_current:
            self.position_ref[:] = model.com
            self._hold_current = False
        self._jacobian[...] = model.J_com
        self.drift[:] = model.com_drift
        if self._feedback:
            self.desired[:] = (
                self.acceleration_ff
                + self.kp * (self.position_ref - model.com)
                + self.kd * (self.velocity_ref - model.vcom)
            )
        else:  # no gains (wbc_qp's COM task): the feed-forward alone
            self.desired[:] = self.acceleration_ff
        self.row_scale = model.mass if self.mode == "linear_momentum" else 1.0
