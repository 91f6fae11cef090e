"""PostureTask: actuated joints toward a reference posture.

.. math::
   S \\dot v = \\dot v_j^d, \\qquad
   \\dot v_j^d = \\ddot q^{ff} + K_p (q^{ref} - q_j) + K_d (v^{ref} - v_j)

(one row per actuated joint, controller order [rad/s²]; S (nj, nv) selects the actuated
velocities, so the Jacobian is constant and the drift is 0). :math:`K_p` [1/s²], :math:`K_d`
[1/s] per joint. Used with a low weight it fills the null space of the other tasks.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from wbc.exceptions import WbcError
from wbc.model.robot_model import RobotModel
from wbc.qp.layout import VariableLayout
from wbc.tasks.base import AccelerationTask, block_size, index_run, vector_parameter

__all__ = ["PostureTask"]


class PostureTask(AccelerationTask):
    """Joint-space PD on the actuated joints, nj rows (nj = size of the layout's ``tau``).

    Args:
        layout: decision-vector layout (uses ``dv``; ``tau`` gives the joint count).
        weight: weight [-], scalar or per joint.
        priority: hierarchy level.
        kp: position gain [1/s²], scalar or per joint, >= 0.
        kd: velocity gain [1/s], scalar or per joint, >= 0.
        name: label.
    """

    constant_jacobian = True  # S, set at the first update

    def __init__(
        self,
        layout: VariableLayout,
        *,
        weight: ArrayLike,
        priority: int,
        kp: ArrayLike,
        kd: ArrayLike,
        name: str = "posture",
    ) -> None:
        nj = block_size(layout, "tau")
        super().__init__(layout, nj, weight=weight, priority=priority, name=name)
        self.n_joints = nj
        self.kp = np.zeros(nj)
        self.kd = np.zeros(nj)
        self.set_gains(kp=kp, kd=kd)
        self.positions_ref = np.zeros(nj)
        self.velocities_ref = np.zeros(nj)
        self.accelerations_ff = np.zeros(nj)
        self._hold_current = True
        self._damping = np.zeros(nj)  # K_d (v^ref - v_j) of the last update [rad/s²]
        self._selection_ready = False
        self._q_index: slice | np.ndarray = np.zeros(0, dtype=int)  # actuated q, v entries
        self._v_index: slice | np.ndarray = np.zeros(0, dtype=int)

    def set_gains(self, *, kp: ArrayLike, kd: ArrayLike) -> None:
        """PD gains: kp [1/s²], kd [1/s], scalars or per joint (nj,), >= 0."""
        n = self.n_joints
        vector_parameter(kp, n, f"{self.name}: kp", nonnegative=True, out=self.kp)
        vector_parameter(kd, n, f"{self.name}: kd", nonnegative=True, out=self.kd)

    def set_reference(
        self,
        positions: ArrayLike | None = None,
        velocities: ArrayLike = 0.0,
        accelerations: ArrayLike = 0.0,
    ) -> None:
        """Reference joint trajectory, controller joint order.

        Args:
            positions: :math:`q^{ref}` (nj,) [rad]; None: hold the joint configuration of the
                next :meth:`update`.
            velocities: :math:`v^{ref}` (nj,) [rad/s].
            accelerations: feed-forward :math:`\\ddot q^{ff}` (nj,) [rad/s²].
        """
        n, name = self.n_joints, self.name
        if positions is not None:
            vector_parameter(positions, n, f"{name}: positions", out=self.positions_ref)
        vector_parameter(velocities, n, f"{name}: velocities", out=self.velocities_ref)
        vector_parameter(accelerations, n, f"{name}: accelerations", out=self.accelerations_ff)
        self._hold_current = positions is None
        self._mark_reference_set()

    def _check_model(self, model: RobotModel) -> None:
        super()._check_model(model)
        if len(model.actuated_v) != self.n_joints:
            raise WbcError(
                f"{self.name}: layout block 'tau' has {self.n_joints} entries, "
                f"the robot {len(model.actuated_v)} actuated joints"
            )

    def _compute(self, model: RobotModel) -> None:
        joints_v = model.actuated_v
        if not self._selection_ready:
            self.jacobian[:] = 0.0
            self.jacobian[np.arange(self.n_joints), joints_v] = 1.0
            self._q_index = index_run(model.actuated_q)
            self._v_index = index_run(joints_v)
            self._selection_ready = True
        q_j = model.q[self._q_index]
        if self._hold_current:
            self.positions_ref[:] = q_j
            self._hold_current = False
        # q̈^ff + K_p (q^ref - q_j) + K_d (v^ref - v_j), in place
        desired, damping = self.desired, self._damping
        np.subtract(self.velocities_ref, model.v[self._v_index], out=damping)
        damping *= self.kd
        np.subtract(self.positions_ref, q_j, out=desired)
        desired *= self.kp
        np.add(self.accelerations_ff, desired, out=desired)
        desired += damping
