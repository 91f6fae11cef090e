"""AngularMomentumTask: damp the centroidal angular momentum toward a reference.

With :math:`A_G` the centroidal momentum matrix (rows 3:6: angular momentum about the COM, world
axes) and :math:`L = A_{G,ang} v` [kg m²/s],

.. math::
   A_{G,ang}\\dot v + \\dot A_{G,ang} v = \\dot L^d, \\qquad
   \\dot L^d = \\dot L^{ff} - K_L (L - L^d)

(3 rows [N m]; :math:`K_L` [1/s] diagonal). The task quantity is a momentum, not a function of
q alone, so its "Jacobian" is :math:`A_{G,ang}(q)` with :math:`L = A_{G,ang}(q) v` and its drift
:math:`\\dot A_{G,ang} v` is the rate of L at :math:`\\dot v = 0`.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from wbc.model.robot_model import RobotModel
from wbc.qp.layout import VariableLayout
from wbc.tasks.base import AccelerationTask, vector_parameter

__all__ = ["AngularMomentumTask"]


class AngularMomentumTask(AccelerationTask):
    """Centroidal angular momentum rate task, 3 rows (world axes) [N m].

    Args:
        layout: decision-vector layout (uses ``dv``).
        weight: weight [1/(N m)²], scalar or per axis.
        priority: hierarchy level.
        kd: damping :math:`K_L` [1/s], scalar or per axis, >= 0.
        name: label.

    Attributes:
        momentum: L at the last update (3,) [kg m²/s].
    """

    def __init__(
        self,
        layout: VariableLayout,
        *,
        weight: ArrayLike,
        priority: int,
        kd: ArrayLike,
        name: str = "angular_momentum",
    ) -> None:
        super().__init__(layout, 3, weight=weight, priority=priority, name=name)
        self.kd = np.zeros(3)
        self.set_gains(kd=kd)
        self.momentum_ref = np.zeros(3)
        self.rate_ff = np.zeros(3)
        self.momentum = np.zeros(3)

    def set_gains(self, *, kd: ArrayLike) -> None:
        """Damping :math:`K_L` [1/s], scalar or per axis (3,), >= 0."""
        vector_parameter(kd, 3, f"{self.name}: kd", nonnegative=True, out=self.kd)

    def set_reference(self, momentum: ArrayLike = 0.0, rate: ArrayLike = 0.0) -> None:
        """Reference angular momentum about the COM, world axes (no arguments: damp to zero).

        Args:
            momentum: :math:`L^d` (3,) [kg m²/s].
            rate: feed-forward :math:`\\dot L^{ff}` (3,) [N m].
        """
        vector_parameter(momentum, 3, f"{self.name}: momentum", out=self.momentum_ref)
        vector_parameter(rate, 3, f"{self.name}: rate", out=self.rate_ff)
        self._mark_reference_set()

    def _compute(self, model: RobotModel) -> None:
        J = model.A_G[3:]
        self._jacobian[...] = J
        self.drift[...] = model.A_G_drift[3:]
        np.dot(J, model.v, out=self.momentum)
        # L̇^ff - K_L (L - L^d), on floats
        lx, ly, lz = self.momentum.tolist()
        rx, ry, rz = self.momentum_ref.tolist()
        fx, fy, fz = self.rate_ff.tolist()
        kx, ky, kz = self.kd.tolist()
        self.desired[:] = (fx - kx * (lx - rx), fy - ky * (ly - ry), fz - kz * (lz - rz))
