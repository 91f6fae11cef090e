"""exo12: the project's 12-DOF active leg exoskeleton with its phantom (``models/exo12/exo12.xml``).

One MJCF file feeds both sides: MuJoCo (``MjSpec.from_file``) and Pinocchio
(``buildModelFromMJCF``). The file is kept within what Pinocchio's MJCF parser reads faithfully:
one hinge per body, explicit inertials, no ``<include>``/``<default>`` masses. The parser reads the
joints' armature, damping and the sites (as frames); it drops the actuators, so torque limits come
from the MuJoCo side (:meth:`wbc.model.robot.Robot.torque_limits`).
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import pinocchio as pin

from wbc.exceptions import ModelError
from wbc.model.description import RobotDescription
from wbc.model.paths import models_dir

__all__ = ["EXO12", "exo12_path"]

_SIDES = ("left", "right")
_JOINTS = tuple(
    f"{side}_{joint}"
    for side in _SIDES
    for joint in (
        "hip_flexion",
        "hip_abduction",
        "hip_rotation",
        "knee",
        "ankle_flexion",
        "ankle_pronosupination",
    )
)


def exo12_path() -> Path:
    """Path of ``exo12.xml``."""
    return models_dir() / "exo12" / "exo12.xml"


def _checked_path() -> Path:
    path = exo12_path()
    if not path.is_file():
        raise ModelError(f"exo12: model file {path} not found")
    return path


def _build_mjspec() -> mujoco.MjSpec:
    path = _checked_path()
    try:
        return mujoco.MjSpec.from_file(str(path))
    except ValueError as exc:
        raise ModelError(f"exo12: {path}: {' '.join(str(exc).split())}") from exc


def _build_pinocchio() -> pin.Model:
    path = _checked_path()
    try:
        return pin.buildModelFromMJCF(str(path))
    except (ValueError, RuntimeError) as exc:
        message = " ".join(str(exc).split())
        raise ModelError(f"exo12: Pinocchio cannot parse {path}: {message}") from exc


def _standing_posture() -> dict[str, float]:
    """Knees flexed 0.7 rad, hips and ankles sharing the flexion so the soles stay flat.

    The hip-ankle distance is then 0.84 cos(0.35) = 0.789 m, 5 cm short of full extension: the
    reserve a stance leg needs when the COM moves over it at constant height (with 0.35 rad the
    reserve was 1.3 cm and the support knee hit its stop while stepping).
    """
    posture: dict[str, float] = {}
    for side in _SIDES:
        posture[f"{side}_hip_flexion"] = _HIP_SIGN * 0.35
        posture[f"{side}_knee"] = _KNEE_SIGN * 0.7
        posture[f"{side}_ankle_flexion"] = _ANKLE_SIGN * 0.35
    return posture


# Signs of the flexion joints (see models/exo12/README.md): a crouch with feet flat.
_HIP_SIGN = -1.0
_KNEE_SIGN = 1.0
_ANKLE_SIGN = -1.0

EXO12 = RobotDescription(
    name="exo12",
    summary="12-DOF active leg exoskeleton with its phantom (models/exo12, written for wbc)",
    build_mjspec=_build_mjspec,
    build_pinocchio=_build_pinocchio,
    joint_names=_JOINTS,
    base_body="pelvis",
    push_body="phantom",
    standing_posture=_standing_posture,
    source="models/exo12/exo12.xml",
)
