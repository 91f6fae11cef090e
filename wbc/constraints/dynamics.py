"""DynamicsConstraint: the floating-base equations of motion as nv equality rows.

.. math::
   M(q)\\dot v - S^T \\tau - \\sum_i J_i^T(q)\\, w_i = -h(q, v) - D\\, v

with M (nv, nv) the inertia matrix [kg, kg m, kg m²], h the nonlinear effects [N, N m], S (nj, nv)
the actuated-joint selection (controller order), :math:`J_i` the sole Jacobians
(LOCAL_WORLD_ALIGNED, (6, nv)) and :math:`w_i` the contact wrenches (force [N], moment about the
sole origin [N m], world axes), D the viscous damping of the actuated joints [N m s/rad] that the
plant applies (:mod:`wbc.distribution.contact_dynamics` uses the same convention). The first six
rows (the unactuated base) are the Newton-Euler equations of the whole robot.

A foot out of contact can be declared with :meth:`DynamicsConstraint.set_contacts`: its wrench
columns are then zero, so its wrench block has no physical effect (keep it bounded or regularized
to zero so the QP stays strictly convex).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from wbc.exceptions import WbcError
from wbc.model.robot_model import RobotModel
from wbc.qp.layout import VariableLayout
from wbc.qp.records import Equality
from wbc.tasks.base import block_size, count_feet

__all__ = ["DynamicsConstraint"]


class DynamicsConstraint:
    """Equations of motion, nv equality rows over ``dv``, ``tau`` and every ``w{i}``.

    Args:
        layout: decision-vector layout.
        name: label.

    Attributes:
        equality: the preallocated record (A (nv, n), b (nv,)).
        in_contact: which feet's wrenches enter the dynamics (n_feet,) (all by default).
    """

    def __init__(self, layout: VariableLayout, name: str = "dynamics") -> None:
        self.layout = layout
        self._dv = layout.slice("dv")
        self._tau = layout.slice("tau")
        self.nv = block_size(layout, "dv")
        self.nj = block_size(layout, "tau")
        self.n_feet = count_feet(layout)
        self._wrench = [layout.wrench(i) for i in range(self.n_feet)]
        self.equality = Equality.zeros(name, self.nv, layout.size)
        self.in_contact = np.ones(self.n_feet, dtype=bool)
        self._all_in_contact = True
        self._selection_in: np.ndarray | None = None  # the A holding -S^T
        self._model: RobotModel | None = None  # the model whose sizes were checked
        start = self._wrench[0].start if self._wrench else 0
        contiguous = all(w.start == start + 6 * i for i, w in enumerate(self._wrench))
        self._wrench_span = (
            slice(start, self._wrench[-1].stop) if self._wrench and contiguous else None
        )
        self._wrench_columns: np.ndarray | None = None  # A's wrench columns (nv, n_feet, 6)
        self._A_dv = self.equality.A[:, self._dv]  # A's dv columns (nv, nv), a view
        self._minus_damping = np.zeros(self.nv)  # -D on v's entries [N m s/rad]
        self._J_soles: np.ndarray | None = None  # the model's J_soles whose transpose is held
        self._J_soles_T = np.zeros((self.nv, self.n_feet, 6))

    def set_contacts(self, in_contact: Sequence[bool]) -> None:
        """Which feet transmit their wrench block (one flag per foot)."""
        flags = np.asarray(in_contact, dtype=bool)
        if flags.shape != (self.n_feet,):
            raise WbcError(
                f"{self.equality.name}: expected {self.n_feet} contact flags, got {flags.shape}"
            )
        self.in_contact[:] = flags
        self._all_in_contact = bool(flags.all())

    def update(self, model: RobotModel) -> Equality:
        """Fill A and b from the updated model; returns :attr:`equality` (same arrays)."""
        if model is not self._model:  # sizes checked once per model
            self._check_model(model)
            # -D on the actuated joints' entries of v, 0 on the base's: b = (-D) v - h
            self._minus_damping = np.zeros(self.nv)
            self._minus_damping[model.actuated_v] = -model.joint_damping
            self._model = model
        A, b = self.equality.A, self.equality.b
        if self._selection_in is not A:  # once per A array (an assembler adopts the record's)
            A[:, self._tau] = 0.0
            A[model.actuated_v, np.arange(self._tau.start, self._tau.stop)] = -1.0  # -S^T
            self._selection_in = A
            self._A_dv = A[:, self._dv]
            # every wrench block at once, (nv, n_feet, 6), when they are contiguous
            span = self._wrench_span
            self._wrench_columns = None if span is None else A[:, span].reshape(self.nv, -1, 6)
        self._A_dv[...] = model.M
        J_soles = model.J_soles
        columns = self._wrench_columns
        if columns is not None and self._all_in_contact:
            if J_soles is not self._J_soles:  # (nv, n_feet, 6) view of the model's J_i^T
                self._J_soles = J_soles
                self._J_soles_T = J_soles[: self.n_feet].transpose(2, 0, 1)
            np.negative(self._J_soles_T, out=columns)
        else:
            for i, block in enumerate(self._wrench):
                if self.in_contact[i]:
                    np.negative(J_soles[i].T, out=A[:, block])
                else:
                    A[:, block] = 0.0
        np.multiply(self._minus_damping, model.v, out=b)
        b -= model.h
        return self.equality

    def _check_model(self, model: RobotModel) -> None:
        if model.nv != self.nv or len(model.actuated_v) != self.nj:
            raise WbcError(
                f"{self.equality.name}: layout has dv {self.nv}, tau {self.nj}; the model has "
                f"nv = {model.nv} and {len(model.actuated_v)} actuated joints"
            )
        if len(model.sole_frame_ids) < self.n_feet:
            raise WbcError(
                f"{self.equality.name}: layout has {self.n_feet} wrench blocks, "
                f"the model {len(model.sole_frame_ids)} soles"
            )
