"""Regularization tasks: pull one block of the decision vector toward a reference.

Each is an identity residual on its block,

.. math:: A_{[:, block]} = I, \\qquad b = x^{ref}_{block}, \\qquad A x - b = x_{block} - x^{ref}

- :class:`TorqueRegularization`: :math:`\\tau \\to \\tau^{ref}` (nj rows [N m]);
- :class:`WrenchRegularization`: every foot wrench :math:`w_i \\to w_i^{ref}` (6 rows per foot:
  force [N], moment about the sole origin [N m], world axes), with per-component weights;
- :class:`AccelerationRegularization`: :math:`\\dot v \\to \\dot v^{ref}` (nv rows),
  an :class:`~wbc.tasks.base.AccelerationTask` with J = I and zero drift.

A small weight makes the QP strictly convex and picks, among equally good solutions, the one
nearest the reference.
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np
from numpy.typing import ArrayLike

from wbc.exceptions import WbcError
from wbc.model.robot_model import RobotModel
from wbc.qp.layout import VariableLayout
from wbc.tasks.base import AccelerationTask, Task, block_size, count_feet, vector_parameter

__all__ = ["AccelerationRegularization", "TorqueRegularization", "WrenchRegularization"]


class TorqueRegularization(Task):
    """:math:`\\tau \\to \\tau^{ref}`, nj rows [N m].

    Args:
        layout: decision-vector layout (uses ``tau``).
        weight: weight [1/(N m)²], scalar or per joint.
        priority: hierarchy level.
        name: label.
    """

    def __init__(
        self,
        layout: VariableLayout,
        *,
        weight: ArrayLike,
        priority: int,
        name: str = "torque_regularization",
    ) -> None:
        self._tau = layout.slice("tau")
        super().__init__(
            layout, block_size(layout, "tau"), weight=weight, priority=priority, name=name
        )
        self.reference = np.zeros(self.rows)

    def set_reference(self, torques: ArrayLike = 0.0) -> None:
        """Reference torques :math:`\\tau^{ref}` (nj,) [N m], controller joint order (no
        arguments: zero)."""
        vector_parameter(torques, self.rows, f"{self.name}: torques", out=self.reference)
        self._mark_reference_set()

    def _fill(self, model: RobotModel) -> None:
        if self._constants_needed():
            A = self.objective.A
            A[np.arange(self.rows), np.arange(self._tau.start, self._tau.stop)] = 1.0
        self.objective.b[:] = self.reference


class WrenchRegularization(Task):
    """:math:`w_i \\to w_i^{ref}` for every foot, 6 rows per foot (foot order).

    Args:
        layout: decision-vector layout (uses ``w0`` … ``w{n-1}``).
        weight: weight, a scalar, per component (6,) (force [1/N²], moment [1/(N m)²]; the same
            for every foot) or per row (6 n_feet,).
        priority: hierarchy level.
        name: label.

    It is the task that sees a released contact's wrench: the formulation
    (:class:`~wbc.distribution.formulation.InverseDynamicsFormulation`) zeroes that wrench's
    columns in every other task, so this one holds it at its reference (zero).
    """

    #: keeps its columns on a released contact's wrench (see :attr:`Task.sees_released_wrenches`)
    sees_released_wrenches: ClassVar[bool] = True

    def __init__(
        self,
        layout: VariableLayout,
        *,
        weight: ArrayLike,
        priority: int,
        name: str = "wrench_regularization",
    ) -> None:
        self.n_feet = count_feet(layout)
        if self.n_feet == 0:
            raise WbcError(f"{name}: the layout has no wrench block w0; blocks: {layout.names}")
        self._columns = np.concatenate(
            [np.arange(layout.wrench(i).start, layout.wrench(i).stop) for i in range(self.n_feet)]
        )
        super().__init__(layout, 6 * self.n_feet, weight=weight, priority=priority, name=name)
        self.reference = np.zeros((self.n_feet, 6))
        self._flat = self.reference.reshape(-1)  # (6 n_feet,) view

    def set_weight(self, weight: ArrayLike) -> None:
        """Weight: scalar, per wrench component (6,), or per row (6 n_feet,), all >= 0."""
        array = np.asarray(weight, dtype=float)
        if array.shape == (6,) and self.rows != 6:
            array = np.tile(array, self.n_feet)
        super().set_weight(array)

    def set_reference(self, wrenches: ArrayLike = 0.0) -> None:
        """Reference wrenches (n_feet, 6) (force [N], moment about the sole [N m], world); no
        arguments: zero."""
        array = wrenches if isinstance(wrenches, float | int) else np.asarray(wrenches, float)
        if type(array) is np.ndarray and array.ndim == 2:
            if array.shape != (self.n_feet, 6):
                raise WbcError(
                    f"{self.name}: wrenches must have shape ({self.n_feet}, 6), got {array.shape}"
                )
            array = array.reshape(-1)
        vector_parameter(array, 6 * self.n_feet, f"{self.name}: wrenches", out=self._flat)
        self._mark_reference_set()

    def _fill(self, model: RobotModel) -> None:
        if self._constants_needed():
            self.objective.A[np.arange(self.rows), self._columns] = 1.0
        self.objective.b[:] = self._flat


class AccelerationRegularization(AccelerationTask):
    """:math:`\\dot v \\to \\dot v^{ref}`, nv rows [m/s², rad/s²] (J = I, drift 0).

    Args:
        layout: decision-vector layout (uses ``dv``).
        weight: weight [-], scalar or per entry.
        priority: hierarchy level.
        name: label.
    """

    def __init__(
        self,
        layout: VariableLayout,
        *,
        weight: ArrayLike,
        priority: int,
        name: str = "acceleration_regularization",
    ) -> None:
        super().__init__(
            layout, block_size(layout, "dv"), weight=weight, priority=priority, name=name
        )
        self.jacobian[:] = np.eye(self.rows)
        self.reference = np.zeros(self.rows)

    constant_jacobian = True  # I

    def set_reference(self, accelerations: ArrayLike = 0.0) -> None:
        """Reference joint accelerations :math:`\\dot v^{ref}` (nv,) (no arguments: zero)."""
        vector_parameter(accelerations, self.rows, f"{self.name}: dv", out=self.reference)
        self._mark_reference_set()

    def _compute(self, model: RobotModel) -> None:
        self.desired[:] = self.reference
