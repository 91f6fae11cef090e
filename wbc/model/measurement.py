"""Measurement: what the controller reads from the robot each tick, with no simulator type in it.

The MuJoCo plant fills it (:meth:`wbc.plant.mujoco_plant.MujocoPlant.measure`); a real robot's
driver fills it from its estimator and its foot load cells. It is the first arrow of one control
tick (DESIGN.md §2): ``Measurement -> RobotModel.update(q, v) -> BalanceLayer -> Strategy -> τ``.

Conventions (Pinocchio's, the controller's model):

* ``q`` (nq,): free-flyer base position in world axes [m], base orientation as a unit quaternion
  **(x, y, z, w)**, then one angle per one-dof joint [rad] in the Pinocchio model's joint order;
* ``v`` (nv,): base linear and angular velocity **both in the base (local) frame** [m/s, rad/s],
  then the joint velocities [rad/s];
* ``foot_normal_forces`` (2,): the measured normal (world z) ground reaction force under each
  foot [N], index 0 the left foot, 1 the right foot (the order of
  :data:`wbc.model.description.SOLE_FRAMES`); 0 for a foot in the air.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from wbc.exceptions import WbcError

__all__ = ["N_FEET", "Measurement"]

#: feet of a measurement (left, right)
N_FEET = 2


def _read_only_vector(name: str, value: np.ndarray, size: int | None = None) -> np.ndarray:
    """A read-only float copy of ``value``, checked to be 1-D (of ``size`` if given) and finite."""
    array = np.array(value, dtype=float)
    if array.ndim != 1 or (size is not None and array.shape[0] != size):
        expected = "a 1-D array" if size is None else f"shape ({size},)"
        raise WbcError(f"Measurement.{name}: expected {expected}, got shape {array.shape}")
    if not np.isfinite(array).all():
        raise WbcError(f"Measurement.{name}: not finite: {array}")
    array.flags.writeable = False
    return array


@dataclass(frozen=True)
class Measurement:
    """The robot's state and foot loads at one control tick (see the module docstring).

    The arrays are copied and made read-only, so a measurement cannot change after it is taken.

    Attributes:
        t: time of the measurement [s].
        q: configuration, Pinocchio conventions (nq,) [m, -, rad].
        v: generalized velocity, Pinocchio conventions (nv,) [m/s, rad/s].
        foot_normal_forces: measured normal force per foot (2,) [N], index 0 left.

    Raises:
        WbcError: an array of the wrong shape, or a non-finite value.
    """

    t: float
    q: np.ndarray
    v: np.ndarray
    foot_normal_forces: np.ndarray

    def __post_init__(self) -> None:
        if not math.isfinite(self.t):
            raise WbcError(f"Measurement.t: not finite: {self.t}")
        object.__setattr__(self, "t", float(self.t))
        object.__setattr__(self, "q", _read_only_vector("q", self.q))
        object.__setattr__(self, "v", _read_only_vector("v", self.v))
        if self.q.shape[0] != self.v.shape[0] + 1:
            raise WbcError(
                f"Measurement: nq = {self.q.shape[0]} and nv = {self.v.shape[0]}; a free-flyer "
                "robot with one-dof joints has nq = nv + 1 (one quaternion)"
            )
        forces = _read_only_vector("foot_normal_forces", self.foot_normal_forces, N_FEET)
        object.__setattr__(self, "foot_normal_forces", forces)
