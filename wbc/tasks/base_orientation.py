"""BaseOrientationTask: PD on the orientation of the floating base (trunk, pelvis).

Angular acceleration of the base frame, world axes (3 rows [rad/s²]):

.. math::
   J_{base,ang}\\dot v + \\dot J_{base,ang} v = \\dot\\omega^d, \\qquad
   \\dot\\omega^d = \\dot\\omega^{ff} + K_p\\, e_R + K_d (\\omega^d - \\omega),

with R the base rotation (base to world), ω its angular velocity (world axes) and the rotation
error, a rotation vector in world axes (:math:`R^d = \\exp([e_R]_\\times) R`),

.. math:: e_R = \\log(R^d R^T) \\quad [rad]

(the convention of :mod:`wbc.tasks.foot_acceleration`). The reference is

- a given rotation :math:`R^d`, or
- upright at a given yaw ψ: :math:`R^d = R_z(ψ)`, or
- with neither (``set_reference()``), upright keeping the current heading: the smallest
  rotation that takes the base z axis :math:`z_b` to the world z axis,
  :math:`e_R = \\operatorname{atan2}(\\lVert z_b \\times e_z\\rVert, z_b \\cdot e_z)\\,
  \\frac{z_b \\times e_z}{\\lVert z_b \\times e_z\\rVert}`, which has no vertical
  component: the task corrects tilt only (and damps every angular rate).

For a free-flyer root :math:`\\omega = R\\,v_{3:6}`, so :math:`J_{base,ang} = [0\\;R\\;0]` and the
drift is 0; the task still reads both from :class:`~wbc.model.robot_model.RobotModel`.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike

from wbc.exceptions import WbcError
from wbc.model.robot_model import RobotModel
from wbc.qp.layout import VariableLayout
from wbc.tasks.base import AccelerationTask, vector_parameter

__all__ = ["BaseOrientationTask", "rotation_z", "tilt_error"]


def rotation_z(yaw: float) -> np.ndarray:
    """:math:`R_z(ψ)` (3, 3) for a yaw ψ [rad]."""
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def tilt_error(rotation: np.ndarray) -> np.ndarray:
    """Rotation vector (3,) [rad], world axes, of the smallest rotation making R upright.

    Upside down (:math:`z_b = -e_z`) the axis is ambiguous; the world x axis is used.
    """
    return np.array(_tilt_error(rotation))


def _tilt_error(rotation: np.ndarray) -> list[float]:
    """:func:`tilt_error` as three floats."""
    x, y, cos_angle = rotation[:, 2].tolist()  # z_b; z_b × e_z = (y, -x, 0)
    sin_angle = math.hypot(y, x)
    if sin_angle < 1e-12:
        return [0.0, 0.0, 0.0] if cos_angle > 0.0 else [math.pi, 0.0, 0.0]
    k = math.atan2(sin_angle, cos_angle) / sin_angle
    return [k * y, k * -x, 0.0]


class BaseOrientationTask(AccelerationTask):
    """Base orientation PD, 3 rows of base angular acceleration (world axes) [rad/s²].

    Args:
        layout: decision-vector layout (uses ``dv``).
        weight: weight [-], scalar or per axis.
        priority: hierarchy level.
        kp: orientation gain [1/s²], scalar or per axis, >= 0.
        kd: angular velocity gain [1/s], scalar or per axis, >= 0.
        frame: the oriented frame, any frame fixed to the root body; None: the base body frame.
        name: label.

    Attributes:
        error: rotation error :math:`e_R` at the last update (3,) [rad].
    """

    def __init__(
        self,
        layout: VariableLayout,
        *,
        weight: ArrayLike,
        priority: int,
        kp: ArrayLike,
        kd: ArrayLike,
        frame: str | None,
        name: str = "base_orientation",
    ) -> None:
        super().__init__(layout, 3, weight=weight, priority=priority, name=name)
        #: the oriented frame: any frame fixed to the root body (None: the base body frame)
        self.frame = frame
        self.kp = np.zeros(3)
        self.kd = np.zeros(3)
        self.set_gains(kp=kp, kd=kd)
        self.rotation_ref: np.ndarray | None = None  # None: upright, current heading
        self.angular_velocity_ref = np.zeros(3)
        self.angular_acceleration_ff = np.zeros(3)
        self.error = np.zeros(3)
        self._frame_rotation: np.ndarray | None = None  # base body frame in its joint frame
        self._frame_is_body = False  # that rotation is the identity

    def set_gains(self, *, kp: ArrayLike, kd: ArrayLike) -> None:
        """PD gains: kp [1/s²], kd [1/s], scalars or per axis (3,), >= 0."""
        vector_parameter(kp, 3, f"{self.name}: kp", nonnegative=True, out=self.kp)
        vector_parameter(kd, 3, f"{self.name}: kd", nonnegative=True, out=self.kd)

    def set_reference(
        self,
        rotation: ArrayLike | None = None,
        yaw: float | None = None,
        angular_velocity: ArrayLike = 0.0,
        angular_acceleration: ArrayLike = 0.0,
    ) -> None:
        """Reference orientation (see the module docstring); give at most one of rotation, yaw.

        With neither: upright at the current heading (the task corrects tilt only).

        Args:
            rotation: :math:`R^d` (3, 3), base to world.
            yaw: upright at this yaw ψ [rad].
            angular_velocity: :math:`\\omega^d` (3,) [rad/s], world axes.
            angular_acceleration: feed-forward :math:`\\dot\\omega^{ff}` (3,) [rad/s²].

        Raises:
            WbcError: both rotation and yaw given, or rotation not a rotation matrix.
        """
        if rotation is not None and yaw is not None:
            raise WbcError(f"{self.name}: give a rotation or a yaw, not both")
        if rotation is not None:
            R = np.asarray(rotation, dtype=float)
            if R.shape != (3, 3) or not np.allclose(R.T @ R, np.eye(3), atol=1e-9):
                raise WbcError(f"{self.name}: rotation must be a (3, 3) rotation matrix")
            if np.linalg.det(R) <= 0.0:
                raise WbcError(f"{self.name}: rotation has determinant <= 0")
            self.rotation_ref = R.copy()
        elif yaw is not None:
            self.rotation_ref = rotation_z(float(yaw))
        else:
            self.rotation_ref = None
        self.angular_velocity_ref[:] = vector_parameter(
            angular_velocity, 3, f"{self.name}: angular_velocity"
        )
        self.angular_acceleration_ff[:] = vector_parameter(
            angular_acceleration, 3, f"{self.name}: angular_acceleration"
        )
        self._mark_reference_set()

    def base_frame_rotation(self, model: RobotModel) -> np.ndarray:
        """Rotation (3, 3) of the base body frame, body to world."""
        if self._frame_rotation is None:
            frame_id = model.base_frame_id
            if self.frame is not None:
                names = [f.name for f in model.model.frames]
                on_root = [f.name for f in model.model.frames if f.parentJoint == 1]
                if self.frame not in names:
                    raise WbcError(
                        f"{self.name}: frame {self.frame!r} not in the model; frames on the root "
                        f"body: {', '.join(on_root)}"
                    )
                frame_id = model.model.getFrameId(self.frame)
            frame = model.model.frames[frame_id]
            if frame.parentJoint != 1:
                on_root = [f.name for f in model.model.frames if f.parentJoint == 1]
                raise WbcError(
                    f"{self.name}: frame {frame.name!r} is not fixed to the root body; frames on "
                    f"it: {', '.join(on_root)}"
                )
            rotation = frame.placement.rotation.copy()
            self._frame_rotation = rotation
            self._frame_is_body = bool(np.array_equal(rotation, np.eye(3)))
        if self._frame_is_body:  # the root body's own frame: no product needed
            return model.base_rotation
        return model.base_rotation @ self._frame_rotation

    def _compute(self, model: RobotModel) -> None:
        R = self.base_frame_rotation(model)
        if self.rotation_ref is None:
            error = _tilt_error(R)
        else:
            error = pin.log3(self.rotation_ref @ R.T).tolist()
        self.error[:] = error
        self._jacobian[...] = model.J_base[3:]
        self.drift[...] = model.base_drift[3:]
        # ω̇^ff + K_p e_R + K_d (ω^d - ω), on floats
        ex, ey, ez = error
        fx, fy, fz = self.angular_acceleration_ff.tolist()
        kpx, kpy, kpz = self.kp.tolist()
        kdx, kdy, kdz = self.kd.tolist()
        rx, ry, rz = self.angular_velocity_ref.tolist()
        wx, wy, wz = model.base_omega_world.tolist()
        self.desired[:] = (
            fx + kpx * ex + kdx * (rx - wx),
            fy + kpy * ey + kdy * (ry - wy),
            fz + kpz * ez + kdz * (rz - wz),
        )
