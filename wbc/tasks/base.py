"""Task: one weighted least-squares term of the whole-body QP, filled in place each tick.

A task owns a preallocated :class:`~wbc.qp.records.Objective` with a fixed row count m over the
full decision vector x (n,) of a :class:`~wbc.qp.layout.VariableLayout`, and adds to the QP

.. math:: \\tfrac12 \\lVert \\mathrm{diag}(\\sqrt{w})\\,(A x - b) \\rVert^2 .

A task on the joint accelerations (an :class:`AccelerationTask`) has the residual form

.. math::
   A_{[:, \\dot v]} = J, \\qquad b = a^d - \\dot J v, \\qquad
   A x - b = J \\dot v + \\dot J v - a^d = \\ddot e - a^d

with :math:`J` (m, nv) the Jacobian of its task quantity e(q), :math:`\\dot J v` (m,) its drift
(task acceleration at :math:`\\dot v = 0`) and :math:`a^d` (m,) the desired task acceleration
(a feed-forward term plus a PD law on the task error, each task documents its own).

An inactive task keeps its shape: its rows are zeroed (0 = 0) and :meth:`Task.update` leaves
them so until :meth:`Task.set_active` turns it back on.

Conventions every task follows (and a user's own task should too):

* gains and weights are keyword arguments; weight and priority have no default here: their
  defaults live in one place, the task's record of :mod:`wbc.config.tasks`;
* the reference is set with one method name, ``set_reference(...)``;
* **a reference that was never set**: :meth:`Task.update` of an active task raises
  :class:`~wbc.exceptions.ReferenceNotSet` until ``set_reference`` has been called once (an
  inactive task needs none). Where a task has a neutral reference (hold the current value,
  zero, upright) its ``set_reference()`` with no arguments sets it; a subclass's
  ``set_reference`` ends with :meth:`Task._mark_reference_set`.

A task of one's own subclasses :class:`AccelerationTask` and writes, in ``_compute(model)``, its
Jacobian J, its drift :math:`\\dot J v` and its desired task acceleration :math:`a^d`; the base
class turns them into the QP rows (``examples/custom_task.py``).
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from typing import ClassVar

import numpy as np
from numpy.typing import ArrayLike

from wbc.exceptions import ReferenceNotSet, WbcError
from wbc.model.robot_model import RobotModel
from wbc.qp.layout import VariableLayout
from wbc.qp.problem import index_run
from wbc.qp.records import Objective

__all__ = [
    "AccelerationTask",
    "Task",
    "block_size",
    "count_feet",
    "index_run",
    "vector_parameter",
]


def vector_parameter(
    value: ArrayLike,
    size: int,
    name: str,
    *,
    nonnegative: bool = False,
    out: np.ndarray | None = None,
) -> np.ndarray:
    """A scalar or a length-``size`` sequence as a finite float vector (size,).

    Args:
        value: a scalar or ``size`` values.
        size: the vector's length.
        name: what it is, for the error message.
        nonnegative: refuse negative entries.
        out: if given, the vector (size,) is written into it (after the checks: on an error
            ``out`` is left as it was) and returned; otherwise a new array.

    Raises:
        WbcError: wrong length, a non-finite entry, or a negative one when ``nonnegative``.
    """
    if type(value) is float or type(value) is int:  # the per-tick fast path: no array made
        scalar = float(value)
        if not math.isfinite(scalar):
            raise WbcError(f"{name}: values must be finite, got {np.full(size, scalar)}")
        if nonnegative and scalar < 0.0:
            raise WbcError(f"{name}: values must be >= 0, got {np.full(size, scalar)}")
        if out is None:
            return np.full(size, scalar)
        out.fill(scalar)
        return out
    if type(value) is np.ndarray and value.shape == (size,) and value.dtype == np.float64:
        # the per-tick path of an array: Σx (Python floats) is finite only if every entry is
        # (a finite sum that overflows falls back to isfinite)
        if not math.isfinite(sum(value.tolist())) and not np.all(np.isfinite(value)):
            raise WbcError(f"{name}: values must be finite, got {value}")
        if nonnegative and np.any(value < 0.0):
            raise WbcError(f"{name}: values must be >= 0, got {value}")
        if out is None:
            return value.copy()
        out[...] = value
        return out
    array = np.asarray(value, dtype=float)
    if array.ndim == 0:
        array = np.full(size, float(array))
    elif array.shape != (size,):
        raise WbcError(f"{name}: expected a scalar or {size} values, got shape {array.shape}")
    # Σx is finite only if every entry is (a finite sum that overflows falls back to isfinite)
    if not math.isfinite(float(array.sum())) and not np.all(np.isfinite(array)):
        raise WbcError(f"{name}: values must be finite, got {array}")
    if nonnegative and np.any(array < 0.0):
        raise WbcError(f"{name}: values must be >= 0, got {array}")
    if out is None:
        return array.copy() if array is value else array
    out[:] = array
    return out


def block_size(layout: VariableLayout, name: str) -> int:
    """Size of block ``name`` of ``layout`` (WbcError listing the blocks when it is absent)."""
    block = layout.slice(name)
    return block.stop - block.start


def count_feet(layout: VariableLayout) -> int:
    """Number of consecutive wrench blocks ``w0``, ``w1``, … in ``layout``."""
    n = 0
    while f"w{n}" in layout:
        n += 1
    return n


class Task(ABC):
    """A weighted residual over the decision vector, rebuilt from the model each tick.

    Args:
        layout: decision-vector layout.
        rows: number of residual rows m (fixed for the task's life).
        weight: task weight [-], a scalar or one per row, all >= 0.
        priority: level in a strict hierarchy (0 = most important), >= 0.
        name: label for diagnostics.

    Attributes:
        objective: the preallocated record the assembler reads (A (m, n), b (m,), weight (m,)).
        layout: the layout it was built for.
    """

    #: Whether the task keeps its columns on a released (swing) contact's wrench block. A
    #: formulation zeroes those columns in every other task after :meth:`update`: a swing
    #: foot's wrench serves no task, and a regularisation that sees it holds it at zero.
    sees_released_wrenches: ClassVar[bool] = False

    def __init__(
        self,
        layout: VariableLayout,
        rows: int,
        *,
        weight: ArrayLike,
        priority: int,
        name: str = "task",
    ) -> None:
        if rows <= 0:
            raise WbcError(f"task {name!r}: row count must be > 0, got {rows}")
        self.layout = layout
        self.objective = Objective.zeros(name, rows, layout.size, 0.0, 0)
        self._active = True
        self._has_reference = False
        self._model: RobotModel | None = None  # the model last checked by _check_model
        # The A array whose constant entries (a task's fixed pattern) are written; None: to do.
        self._constants_in: np.ndarray | None = None
        self.set_priority(priority)
        self.set_weight(weight)

    @property
    def name(self) -> str:
        """Label of the task (the objective's name)."""
        return self.objective.name

    @property
    def rows(self) -> int:
        """Row count m."""
        return self.objective.rows

    @property
    def weight(self) -> np.ndarray:
        """Per-row weight (m,) [-] (the objective's array, not a copy)."""
        return self.objective.weight

    @property
    def priority(self) -> int:
        """Level in a strict hierarchy (0 = most important)."""
        return self.objective.priority

    @property
    def active(self) -> bool:
        """Whether :meth:`update` fills the rows."""
        return self._active

    @property
    def has_reference(self) -> bool:
        """Whether ``set_reference`` was called (see :class:`~wbc.exceptions.ReferenceNotSet`)."""
        return self._has_reference

    def set_priority(self, priority: int) -> None:
        """Set the level in a strict hierarchy: an integer >= 0 (0 = most important)."""
        if isinstance(priority, bool) or not isinstance(priority, int | np.integer):
            raise WbcError(f"task {self.name!r}: priority must be an integer, got {priority!r}")
        if priority < 0:
            raise WbcError(f"task {self.name!r}: priority must be >= 0, got {priority}")
        self.objective.priority = int(priority)

    def _mark_reference_set(self) -> None:
        """Record that the reference is set (the last line of a ``set_reference``)."""
        self._has_reference = True

    def set_weight(self, weight: ArrayLike) -> None:
        """Set the weight [-]: a scalar or one value per row, all >= 0."""
        self.objective.weight[:] = vector_parameter(
            weight, self.rows, f"task {self.name!r} weight", nonnegative=True
        )

    def set_active(self, active: bool) -> None:
        """Turn the task on or off; off zeroes its rows (0 = 0), the shape stays."""
        self._active = bool(active)
        if not self._active:
            self.objective.A[:] = 0.0
            self.objective.b[:] = 0.0
            self._constants_in = None

    def _constants_needed(self) -> bool:
        """Whether this tick's A must get the task's constant entries: once per A array (an
        assembler adopts the record's arrays) and again after the rows were zeroed.

        A task whose A has a fixed part (a selection, an identity) writes it only when this is
        True; the formulation zeroes only released wrench columns, which such parts avoid.
        """
        A = self.objective.A
        if self._constants_in is A:
            return False
        self._constants_in = A
        return True

    def update(self, model: RobotModel) -> Objective:
        """Fill A and b in place from the updated model and the current reference.

        Args:
            model: robot model after :meth:`RobotModel.update` at this tick's state.

        Returns:
            The task's own :attr:`objective` (same arrays every tick).

        Raises:
            ReferenceNotSet: the task is active and ``set_reference`` was never called.
        """
        if self._active:
            if not self._has_reference:
                raise ReferenceNotSet(
                    f"task {self.name!r} ({type(self).__name__}): update() before its reference "
                    f"was set; call set_reference(...) first"
                )
            if model is not self._model:  # sizes checked once per model
                self._check_model(model)
                self._model = model
            self._fill(model)
        return self.objective

    def _check_model(self, model: RobotModel) -> None:  # noqa: B027 - an optional hook
        """Raise WbcError if ``model`` does not fit the task (its sizes; called at the first
        :meth:`update` with that model, before :meth:`_fill`; none here)."""

    @abstractmethod
    def _fill(self, model: RobotModel) -> None:
        """Write this tick's A (only the task's own columns) and b."""

    def __repr__(self) -> str:
        state = "" if self._active else ", inactive"
        return f"{type(self).__name__}({self.name!r}, rows={self.rows}{state})"


class AccelerationTask(Task):
    """A task on the joint accelerations: :math:`J\\dot v + \\dot J v = a^d` (see module doc).

    A concrete task implements :meth:`_compute`, which writes into :attr:`jacobian`,
    :attr:`drift` and :attr:`desired`; the rows can be scaled by a constant (:attr:`row_scale`,
    e.g. a mass). While the rows are unscaled and J is recomputed each update, :attr:`jacobian`
    is A's dv columns themselves (J is written once, not copied).

    Attributes:
        drift: :math:`\\dot J v` (m,), valid after :meth:`update`.
        desired: desired task acceleration :math:`a^d` (m,), valid after :meth:`update`.
        row_scale: constant factor applied to the rows of A and b [-].
    """

    #: J (and row_scale) never change after the first update: A's dv columns are then written
    #: once per A array (a subclass whose J is a constant selection sets it).
    constant_jacobian: ClassVar[bool] = False

    def __init__(
        self,
        layout: VariableLayout,
        rows: int,
        *,
        weight: ArrayLike,
        priority: int,
        name: str = "task",
    ) -> None:
        super().__init__(layout, rows, weight=weight, priority=priority, name=name)
        self._dv = layout.slice("dv")
        self._nv = self._dv.stop - self._dv.start
        self.drift = np.zeros(rows)  # (m,)
        self.desired = np.zeros(rows)  # (m,)
        self.row_scale = 1.0
        self._A_in = self.objective.A
        self._A_dv = self._A_in[:, self._dv]  # (m, nv) view of A's dv columns
        # J's storage: A's dv columns, or an array of its own for a constant J (A is zeroed when
        # the task is off) and for scaled rows
        self._jacobian = np.zeros((rows, self._nv)) if self.constant_jacobian else self._A_dv

    @property
    def jacobian(self) -> np.ndarray:
        """J (m, nv), valid after :meth:`update` (write into it in ``_compute``)."""
        return self._jacobian

    def _check_model(self, model: RobotModel) -> None:
        if model.nv != self._nv:
            raise WbcError(
                f"task {self.name!r}: layout block 'dv' has {self._nv} entries, "
                f"the robot model has nv = {model.nv}"
            )

    def _fill(self, model: RobotModel) -> None:
        A = self.objective.A
        if A is not self._A_in:  # the rows were adopted (values copied): views of the new A
            in_rows = self._jacobian is self._A_dv
            self._A_in = A
            self._A_dv = A[:, self._dv]
            if in_rows:
                self._jacobian = self._A_dv
        self._compute(model)
        b = self.objective.b
        np.subtract(self.desired, self.drift, out=b)
        scale = self.row_scale
        jacobian = self._jacobian
        if scale != 1.0:
            b *= scale
            if jacobian is self._A_dv:  # scaled rows: J moves to an array of its own
                jacobian = self._jacobian = jacobian.copy()
                np.multiply(jacobian, scale, out=self._A_dv)
                return
        if jacobian is not self._A_dv and (not self.constant_jacobian or self._constants_needed()):
            if scale == 1.0:
                self._A_dv[...] = jacobian
            else:
                np.multiply(jacobian, scale, out=self._A_dv)

    def task_acceleration(self, dv: np.ndarray) -> np.ndarray:
        """Task acceleration :math:`J\\dot v + \\dot J v` (m,) for joint accelerations dv (nv,)."""
        return self.jacobian @ dv + self.drift

    @abstractmethod
    def _compute(self, model: RobotModel) -> None:
        """Write :attr:`jacobian`, :attr:`drift` and :attr:`desired` for this tick."""
