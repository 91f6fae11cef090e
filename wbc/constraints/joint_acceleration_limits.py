"""JointAccelerationLimits: box bounds on the actuated joints' accelerations.

.. math:: -\\ddot q^{max} \\le \\dot v_j \\le \\ddot q^{max} \\quad [rad/s^2]

on the ``dv`` entries of the actuated joints (controller order; the base's six entries stay
free). Written into the caller's variable bound arrays ``lb``, ``ub`` (layout.size,); entries
outside those joints are left untouched. Bounds this wide only keep the QP away from absurd
solutions near singular configurations; they are not joint position limits.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from wbc.constraints.torque_limits import check_bound_arrays
from wbc.exceptions import WbcError
from wbc.qp.layout import VariableLayout
from wbc.tasks.base import block_size, vector_parameter

__all__ = ["JointAccelerationLimits"]


class JointAccelerationLimits:
    """Symmetric bounds on the actuated entries of ``dv``.

    Args:
        layout: decision-vector layout (uses ``dv``).
        actuated_v: v indices of the actuated joints (nj,) (:attr:`RobotModel.actuated_v`).
        limits: :math:`\\ddot q^{max}` [rad/s²], scalar or per joint, > 0.
    """

    def __init__(
        self, layout: VariableLayout, actuated_v: ArrayLike, limits: ArrayLike = 1000.0
    ) -> None:
        self.layout = layout
        nv = block_size(layout, "dv")
        joints = np.asarray(actuated_v, dtype=int).reshape(-1)
        if joints.size == 0 or np.any(joints < 0) or np.any(joints >= nv):
            raise WbcError(f"actuated_v must be indices in [0, {nv}), got {joints}")
        self._columns = layout.slice("dv").start + joints
        limits = vector_parameter(limits, joints.size, "joint acceleration limits")
        if np.any(limits <= 0.0):
            raise WbcError(f"joint acceleration limits must be > 0 [rad/s²], got {limits}")
        self.limits = limits  # (nj,) [rad/s²]

    def fill(self, lb: np.ndarray, ub: np.ndarray) -> None:
        """Write :math:`\\mp\\ddot q^{max}` into ``lb``, ``ub`` (layout.size,)."""
        check_bound_arrays(self.layout, lb, ub, "JointAccelerationLimits")
        lb[self._columns] = -self.limits
        ub[self._columns] = self.limits
