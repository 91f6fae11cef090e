"""A loaded robot: its description, its Pinocchio model with sole frames, its compiled MuJoCo model.

:func:`load_robot` is the one entry point. It builds both sides from the description's source files
and adds to Pinocchio a frame for every MuJoCo site (soles, push points), placed from the compiled
MuJoCo model, so that a site and its frame are by construction the same point.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
import pinocchio as pin

from wbc.exceptions import ModelError
from wbc.model.description import SOLE_FRAMES, RobotDescription

__all__ = ["Robot", "add_site_frames", "load_robot"]


@dataclass(frozen=True)
class Robot:
    """Both models of one robot.

    Attributes:
        description: the recipe it came from.
        pin_model: Pinocchio model (free-flyer root, frames for every MuJoCo site).
        mj_model: compiled MuJoCo model of the robot alone (no ground).
    """

    description: RobotDescription
    pin_model: pin.Model
    mj_model: mujoco.MjModel

    @property
    def name(self) -> str:
        """Registry name."""
        return self.description.name

    @property
    def mass(self) -> float:
        """Total mass [kg]."""
        return float(pin.computeTotalMass(self.pin_model))

    def sole_half_size(self) -> tuple[float, float]:
        """(half length along sole x, half width along sole y) [m] of the ``left_sole`` box geom."""
        geom = mujoco.mj_name2id(self.mj_model, mujoco.mjtObj.mjOBJ_GEOM, SOLE_FRAMES[0])
        if geom < 0:
            raise ModelError(f"{self.name}: no sole geom {SOLE_FRAMES[0]!r}")
        size = self.mj_model.geom_size[geom]
        return float(size[0]), float(size[1])

    def torque_limits(self) -> np.ndarray:
        """Motor torque limits [N m], controller joint order, shape (n_joints,)."""
        limits = np.empty(len(self.description.joint_names))
        for k, joint in enumerate(self.description.joint_names):
            act = mujoco.mj_name2id(self.mj_model, mujoco.mjtObj.mjOBJ_ACTUATOR, joint)
            limits[k] = float(np.max(np.abs(self.mj_model.actuator_ctrlrange[act])))
        return limits

    def standing_configuration(self) -> np.ndarray:
        """Pinocchio configuration (nq,) of the standing posture, base at the origin, upright."""
        q = pin.neutral(self.pin_model)
        for joint, angle in self.description.standing_posture().items():
            q[self.pin_model.joints[self.pin_model.getJointId(joint)].idx_q] = angle
        return q


def add_site_frames(pin_model: pin.Model, mj_model: mujoco.MjModel) -> None:
    """Add to ``pin_model`` an operational frame for every named site of ``mj_model``.

    The site's placement in its MuJoCo body, composed with Pinocchio's body frame of the same
    name, gives the frame placement in its parent joint:

    .. math:: {}^{j}M_{site} = {}^{j}M_{body} \\; {}^{body}M_{site}

    A frame of that name already in the model is left as it is (the parity tests check it).
    """
    for site_id in range(mj_model.nsite):
        name = mujoco.mj_id2name(mj_model, mujoco.mjtObj.mjOBJ_SITE, site_id)
        if not name or pin_model.existFrame(name):
            continue
        body = mujoco.mj_id2name(mj_model, mujoco.mjtObj.mjOBJ_BODY, mj_model.site_bodyid[site_id])
        if not pin_model.existFrame(body, pin.FrameType.BODY):
            raise ModelError(f"site {name!r}: Pinocchio has no body frame {body!r}")
        body_frame = pin_model.frames[pin_model.getFrameId(body, pin.FrameType.BODY)]
        quat_wxyz = mj_model.site_quat[site_id]
        rotation = pin.Quaternion(*quat_wxyz).toRotationMatrix()  # Quaternion(w, x, y, z)
        placement = body_frame.placement * pin.SE3(rotation, mj_model.site_pos[site_id].copy())
        body_frame_id = pin_model.getFrameId(body, pin.FrameType.BODY)
        pin_model.addFrame(
            pin.Frame(
                name, body_frame.parentJoint, body_frame_id, placement, pin.FrameType.OP_FRAME
            )
        )


def _one_line(exc: BaseException) -> str:
    return " ".join(str(exc).split())


def load_robot(name: str) -> Robot:
    """Build both models of the robot called ``name``.

    Raises:
        ModelError: unknown robot (the message lists the robots), or missing/malformed files.
    """
    from wbc.model.registry import get_description

    description = get_description(name)
    try:
        spec = description.build_mjspec()
        mj_model = spec.compile()
    except ModelError:
        raise
    except (ValueError, OSError) as exc:
        raise ModelError(f"{name}: MuJoCo cannot load the model: {_one_line(exc)}") from exc
    try:
        pin_model = description.build_pinocchio()
    except ModelError:
        raise
    except (ValueError, RuntimeError, OSError) as exc:
        raise ModelError(f"{name}: Pinocchio cannot load the model: {_one_line(exc)}") from exc
    add_site_frames(pin_model, mj_model)
    for frame in SOLE_FRAMES:
        if not pin_model.existFrame(frame):
            raise ModelError(f"{name}: no sole frame {frame!r} (a site of that name is required)")
    for joint in description.joint_names:
        if not pin_model.existJointName(joint):
            raise ModelError(f"{name}: Pinocchio model has no joint {joint!r}")
        if mujoco.mj_name2id(mj_model, mujoco.mjtObj.mjOBJ_ACTUATOR, joint) < 0:
            raise ModelError(f"{name}: MuJoCo model has no actuator {joint!r}")
    return Robot(description=description, pin_model=pin_model, mj_model=mj_model)
