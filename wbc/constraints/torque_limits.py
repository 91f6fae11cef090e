"""TorqueLimits: box bounds on the torque block of the decision vector.

.. math:: -\\tau^{max} \\le \\tau \\le \\tau^{max} \\quad [N\\,m]

(symmetric, controller joint order, :meth:`wbc.model.robot.Robot.torque_limits` by default, so
the QP never asks for more than the plant's motors saturate at). The bounds are written into the
caller's variable bound arrays ``lb``, ``ub`` (layout.size,); entries outside the ``tau`` block
are left untouched.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from wbc.exceptions import WbcError
from wbc.model.robot import Robot
from wbc.qp.layout import VariableLayout
from wbc.tasks.base import block_size, vector_parameter

__all__ = ["TorqueLimits", "check_bound_arrays"]


def check_bound_arrays(layout: VariableLayout, lb: np.ndarray, ub: np.ndarray, name: str) -> None:
    """Raise WbcError unless lb and ub are float arrays of shape (layout.size,)."""
    for label, array in (("lb", lb), ("ub", ub)):
        if not isinstance(array, np.ndarray) or array.shape != (layout.size,):
            shape = getattr(array, "shape", None)
            raise WbcError(f"{name}: {label} must be an array of shape ({layout.size},), {shape}")


class TorqueLimits:
    """Symmetric torque bounds on the ``tau`` block.

    Args:
        layout: decision-vector layout (uses ``tau``).
        limits: :math:`\\tau^{max}` (nj,) [N m], > 0, controller joint order.
        scale: fraction of the limits to use [-], in (0, 1] (a margin below saturation).
    """

    def __init__(self, layout: VariableLayout, limits: ArrayLike, scale: float = 1.0) -> None:
        self.layout = layout
        self._tau = layout.slice("tau")
        nj = block_size(layout, "tau")
        limits = vector_parameter(limits, nj, "torque limits", nonnegative=True)
        if np.any(limits <= 0.0):
            raise WbcError(f"torque limits must be > 0 [N m], got {limits}")
        if not (np.isfinite(scale) and 0.0 < scale <= 1.0):
            raise WbcError(f"torque limit scale must be in (0, 1], got {scale}")
        self.limits = scale * limits  # (nj,) [N m]

    @classmethod
    def from_robot(cls, layout: VariableLayout, robot: Robot, scale: float = 1.0) -> TorqueLimits:
        """Bounds from the robot's motor limits (:meth:`Robot.torque_limits`)."""
        return cls(layout, robot.torque_limits(), scale)

    def fill(self, lb: np.ndarray, ub: np.ndarray) -> None:
        """Write :math:`\\mp\\tau^{max}` into ``lb``, ``ub`` (layout.size,) on the tau slice."""
        check_bound_arrays(self.layout, lb, ub, "TorqueLimits")
        np.negative(self.limits, out=lb[self._tau])
        ub[self._tau] = self.limits
