"""A robot's leg geometry, and stepping parameters carried to it from another robot.

The stepping parameters (the step box, eq. (7)'s step time t_s, the swing) were tuned on exo12.
Another robot gets its own by dynamic similarity, the rule by which legged machines and animals
of different size move alike (Alexander & Jayes 1983: equal Froude numbers): lengths scale with
the leg length L, times with the LIP's time constant :math:`1/\\omega_0 = \\sqrt{z/g}` (z the
standing COM height). From a reference robot (unprimed) to a target (primed):

.. math::
   x' = x\\,\\frac{L'}{L} \\quad (\\text{max\\_forward, max\\_backward, max\\_width,
   swing\\_height}), \\qquad
   t' = t\\,\\sqrt{\\frac{z'}{z}} \\quad (t_s, \\text{swing\\_duration, shift\\_time}),

and the narrowest step keeps the reference's clearance between the soles, scaled:
:math:`w'_{min} = W' + (w_{min} - W)\\,L'/L`, W the sole width (a scaled :math:`w_{min}` alone
would put talos_legs' wider soles 4 mm apart). With these, the ICP travels the same number of
sole lengths in a step on both robots, and the step box is the same fraction of the leg.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from wbc.config.balance import BalanceParams, StepLimits
from wbc.config.stepping import SteppingParams
from wbc.model.description import SOLE_FRAMES
from wbc.model.robot import Robot

__all__ = [
    "LegGeometry",
    "hip_and_ankle_joints",
    "leg_geometry",
    "similar_stepping",
    "straight_leg_length",
]


@dataclass(frozen=True)
class LegGeometry:
    """What the similarity rule needs of a robot.

    Attributes:
        name: the robot's registry name.
        leg_length: hip–ankle distance of the straight leg [m].
        sole_width: width of a sole [m].
        com_height: COM height above the soles in the standing posture [m].
    """

    name: str
    leg_length: float
    sole_width: float
    com_height: float


def hip_and_ankle_joints(model: pin.Model, sole_frame: int) -> tuple[int, int]:
    """The leg's hip joint (first of the sole's chain) and ankle joint (last but one: the two
    ankle axes meet at one point on both robots), as Pinocchio joint indices."""
    chain = [j for j in model.supports[model.frames[sole_frame].parentJoint] if j > 1]
    return chain[0], chain[-2]


def straight_leg_length(model: pin.Model, hip: int, ankle: int) -> float:
    """Hip–ankle distance [m] in the neutral (straight-leg) configuration."""
    data = model.createData()
    pin.forwardKinematics(model, data, pin.neutral(model))
    return float(np.linalg.norm(data.oMi[hip].translation - data.oMi[ankle].translation))


def leg_geometry(robot: Robot) -> LegGeometry:
    """The left leg's length, the sole width and the standing COM height of ``robot``."""
    model = robot.pin_model
    sole = model.getFrameId(SOLE_FRAMES[0])
    hip, ankle = hip_and_ankle_joints(model, sole)
    data = model.createData()
    q = robot.standing_configuration()
    pin.framesForwardKinematics(model, data, q)
    com = pin.centerOfMass(model, data, q)
    ground = min(data.oMf[model.getFrameId(f)].translation[2] for f in SOLE_FRAMES)
    return LegGeometry(
        name=robot.name,
        leg_length=straight_leg_length(model, hip, ankle),
        sole_width=2.0 * robot.sole_half_size()[1],
        com_height=float(com[2] - ground),
    )


def similar_stepping(
    icp: BalanceParams,
    stepping: SteppingParams,
    reference: LegGeometry,
    target: LegGeometry,
) -> tuple[BalanceParams, SteppingParams]:
    """The reference robot's stepping parameters carried to ``target`` (module docstring).

    Lengths are rounded to 1 mm and times to 1 ms, as a preset writes them; every other
    parameter is the reference's.

    Args:
        icp: the reference's ICP-layer parameters (``t_s``, ``step_limits``).
        stepping: the reference's stepping parameters.
        reference, target: the two robots' geometry.

    Returns:
        ``(icp, stepping)`` for the target.
    """
    length = target.leg_length / reference.leg_length
    time = math.sqrt(target.com_height / reference.com_height)
    box = icp.step_limits
    clearance = box.min_width - reference.sole_width
    limits = StepLimits(
        max_forward=_rounded(box.max_forward * length),
        max_backward=_rounded(box.max_backward * length),
        min_width=_rounded(target.sole_width + clearance * length),
        max_width=_rounded(box.max_width * length),
    )
    new_icp = icp.model_copy(update={"t_s": _rounded(icp.t_s * time), "step_limits": limits})
    new_stepping = stepping.model_copy(
        update={
            "swing_duration": _rounded(stepping.swing_duration * time),
            "shift_time": _rounded(stepping.shift_time * time),
            "swing_height": _rounded(stepping.swing_height * length),
        }
    )
    return new_icp, new_stepping


def _rounded(value: float) -> float:
    """To 1 mm [m] or 1 ms [s]."""
    return round(value, 3)
