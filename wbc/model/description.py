"""Robot description: what wbc needs to know about a robot, independent of how it is built.

A :class:`RobotDescription` is a recipe: it builds the MuJoCo side (an ``MjSpec`` of the robot
alone,
without ground) and the Pinocchio side (a ``pinocchio.Model`` with a free-flyer root) from the same
source files, and names the frames and joints the controller uses. Sole frames are MuJoCo *sites*
and Pinocchio *frames* of the same name, placed at the centre of the sole's bottom face, z up,
x forward.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass

import mujoco
import pinocchio as pin

__all__ = ["SOLE_FRAMES", "RobotDescription"]

#: Sole frame names, paper order: index 0 = left, 1 = right.
SOLE_FRAMES: tuple[str, str] = ("left_sole", "right_sole")


@dataclass(frozen=True)
class RobotDescription:
    """Recipe and metadata of one robot.

    Attributes:
        name: registry name (``exo12``, ``talos_legs``).
        summary: one line for ``wbc models``.
        build_mjspec: returns a fresh ``MjSpec`` of the robot alone (free joint, actuators named as
            their joints, sole box geoms named ``left_sole``/``right_sole`` and sole sites of the
            same names). The plant adds the ground.
        build_pinocchio: returns the matching ``pinocchio.Model`` (free-flyer root). Frames for the
            sole sites are added by :func:`wbc.model.robot.load_robot`.
        joint_names: actuated joints, controller order (left leg then right leg).
        base_body: name of the floating base body (MuJoCo body = Pinocchio body frame).
        push_body: default body where pushes apply.
        standing_posture: returns joint angles [rad] of a standing posture with knees slightly bent
            and feet flat (joints not listed: 0). A callable, so that listing robots reads no file.
        source: where the model files come from (for ``wbc models`` and errors).
    """

    name: str
    summary: str
    build_mjspec: Callable[[], mujoco.MjSpec]
    build_pinocchio: Callable[[], pin.Model]
    joint_names: tuple[str, ...]
    base_body: str
    push_body: str
    standing_posture: Callable[[], Mapping[str, float]] = dict
    source: str = ""
