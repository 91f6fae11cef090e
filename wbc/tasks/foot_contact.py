"""FootContactTask: a stance sole held at its anchor (6 rows of sole acceleration).

.. math::
   J_i \\dot v + \\dot J_i v = a_i, \\qquad
   a_i = \\begin{bmatrix} K_p (p^a - p) - K_d \\dot p \\\\
         K_{p,R} \\log(R^a R^T) - K_{d,R}\\, \\omega \\end{bmatrix}

with :math:`J_i` the sole Jacobian (LOCAL_WORLD_ALIGNED, (6, nv)), :math:`\\dot J_i v` its
classical acceleration at :math:`\\dot v = 0`, (p, R) the sole placement, (ṗ, ω) its twist in world
axes and :math:`(p^a, R^a)` the anchor. The gains only correct drift and may all be 0 (a rigid
contact: zero sole acceleration). Units: linear rows [m/s²], angular rows [rad/s²]; gains
[1/s²] and [1/s].

The same rows serve as a hard constraint: :meth:`FootContactTask.equality` returns an
:class:`~wbc.qp.records.Equality` that shares the task's A and b arrays.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike

from wbc.exceptions import WbcError
from wbc.model.robot_model import RobotModel
from wbc.qp.layout import VariableLayout
from wbc.qp.records import Equality
from wbc.tasks.base import AccelerationTask

__all__ = ["FootContactTask"]


def _gain(value: float, name: str) -> float:
    gain = float(value)
    if not np.isfinite(gain) or gain < 0.0:
        raise WbcError(f"{name}: gain must be finite and >= 0, got {value!r}")
    return gain


class FootContactTask(AccelerationTask):
    """Stance-foot contact task on sole ``foot`` (6 rows).

    Args:
        layout: decision-vector layout (uses ``dv``).
        foot: sole index (0 = left, 1 = right).
        weight: weight [-], scalar or per row (6,) (unused when the rows are a hard equality).
        priority: hierarchy level.
        kp: position gain [1/s²].
        kd: linear velocity gain [1/s].
        kp_rot: orientation gain [1/s²] (None: kp).
        kd_rot: angular velocity gain [1/s] (None: kd).
        name: label (default ``contact{foot}``).

    The anchor is given by :meth:`set_reference`; without a placement it is the sole placement
    at the next :meth:`update`.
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
        kp_rot: float | None = None,
        kd_rot: float | None = None,
        name: str | None = None,
    ) -> None:
        if isinstance(foot, bool) or not isinstance(foot, int | np.integer) or foot < 0:
            raise WbcError(f"FootContactTask: foot must be an index >= 0, got {foot!r}")
        super().__init__(layout, 6, weight=weight, priority=priority, name=name or f"contact{foot}")
        self.foot = int(foot)
        self.kp = self.kd = self.kp_rot = self.kd_rot = 0.0
        self.set_gains(kp=kp, kd=kd, kp_rot=kp_rot, kd_rot=kd_rot)
        self.anchor: pin.SE3 | None = None
        self._equality = Equality(self.name, self.objective.A, self.objective.b)
        self._rows = (self.objective.A, self.objective.b)  # the arrays both records share

    def set_gains(
        self, *, kp: float, kd: float, kp_rot: float | None = None, kd_rot: float | None = None
    ) -> None:
        """Drift-correction gains [1/s², 1/s]; the rotational ones default to the linear ones."""
        self.kp = _gain(kp, f"{self.name}: kp")
        self.kd = _gain(kd, f"{self.name}: kd")
        self.kp_rot = _gain(kp if kp_rot is None else kp_rot, f"{self.name}: kp_rot")
        self.kd_rot = _gain(kd if kd_rot is None else kd_rot, f"{self.name}: kd_rot")
        self._rigid = self.kp == self.kd == self.kp_rot == self.kd_rot == 0.0
        self._damping_only = self.kp == self.kp_rot == 0.0
        self._minus_kd = -np.array([self.kd] * 3 + [self.kd_rot] * 3)  # (6,) [1/s]
        if self._rigid:
            self.desired[:] = 0.0

    def set_reference(self, placement: pin.SE3 | None = None) -> None:
        """Anchor sole placement (world); None: the sole's placement at the next update."""
        self.anchor = None if placement is None else pin.SE3(placement)
        self._mark_reference_set()

    def equality(self) -> Equality:
        """The rows as a hard constraint :math:`J_i\\dot v = a_i - \\dot J_i v` (shared arrays)."""
        self._share_rows()
        return self._equality

    def _share_rows(self) -> None:
        """Keep the objective and the equality on the same arrays: an assembler that adopts
        one record's arrays (:class:`~wbc.qp.problem.QpAssembler`) gives them to the other."""
        obj, eq = self.objective, self._equality
        A, b = self._rows
        if eq.A is not A or eq.b is not b:  # the equality's rows were adopted
            obj.A, obj.b = eq.A, eq.b
        elif obj.A is not A or obj.b is not b:  # the objective's
            eq.A, eq.b = obj.A, obj.b
        else:
            return
        self._rows = (obj.A, obj.b)

    def set_active(self, active: bool) -> None:
        """Turn the task on or off; off zeroes its rows (0 = 0), the shape stays."""
        self._share_rows()
        super().set_active(active)

    def _fill(self, model: RobotModel) -> None:
        self._share_rows()
        super()._fill(model)

    def _check_model(self, model: RobotModel) -> None:
        super()._check_model(model)
        if self.foot >= len(model.sole_frame_ids):
            raise WbcError(
                f"{self.name}: foot {self.foot} out of range; the model has "
                f"{len(model.sole_frame_ids)} soles"
            )

    def _compute(self, model: RobotModel) -> None:
        if self.anchor is None:
            self.anchor = pin.SE3(model.sole_placements_world[self.foot])
        self._jacobian[...] = model.J_soles[self.foot]
        self.drift[:] = model.sole_drifts[self.foot]
        a = self.desired
        if self._rigid:
            return  # zero gains: a = 0 (set once in set_gains)
        twist = model.sole_twists[self.foot]
        if self._damping_only:  # kp = kp_rot = 0 (the presets): a = -kd (ṗ, ω)
            np.multiply(twist, self._minus_kd, out=a)
            return
        placement = model.sole_placements_world[self.foot]
        a[:3] = self.kp * (self.anchor.translation - placement.translation) - self.kd * twist[:3]
        a[3:] = (
            self.kp_rot * pin.log3(self.anchor.rotation @ placement.rotation.T)
            - self.kd_rot * twist[3:]
        )
