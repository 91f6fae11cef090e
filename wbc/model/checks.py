"""The checks of a scenario that need its robot's model, each a located one-line error.

:func:`check_scenario` is what ``wbc validate`` adds to the schema once the robot is loaded,
without any simulation: the bodies the pushes name, the frame the ``wbc_qp`` stack orients,
soles kept apart (the stance and the step limits, from the robot's sole size), the contact
parameters against the sole and the robot's weight, and the stance itself: the same inverse
kinematics the runner solves (:func:`wbc.model.stance.compute_stance`), whose solution must
also lie inside the joint ranges. Each mistake is reported as
``file:line: key.path: problem[; allowed: ...]`` through the scenario's source.
"""

from __future__ import annotations

import warnings

import mujoco
import numpy as np

from wbc.config.fields import render
from wbc.config.scenario import Scenario, check_frames
from wbc.exceptions import ModelError
from wbc.model.robot import Robot
from wbc.model.stance import Stance, compute_stance

__all__ = [
    "JOINT_RANGE_TOLERANCE",
    "body_names",
    "check_contact_parameters",
    "check_push_bodies",
    "check_scenario",
    "check_soles_apart",
    "check_stance",
    "root_frame_names",
]

JOINT_RANGE_TOLERANCE = 1e-6
"""How far [rad] a stance joint may lie outside its range and still count as inside (the IK
converges to 1e-10; a joint resting on its limit is inside)."""


def body_names(robot: Robot) -> list[str]:
    """Bodies of the robot a push may name (MuJoCo's, the world excluded)."""
    model = robot.mj_model
    return [model.body(i).name for i in range(1, model.nbody)]


def root_frame_names(robot: Robot) -> list[str]:
    """Frames fixed to the root (free-flyer) body: those ``base_orientation`` may orient."""
    return [frame.name for frame in robot.pin_model.frames if frame.parentJoint == 1]


def check_push_bodies(scenario: Scenario, robot: Robot) -> None:
    """Every push names a body of the robot.

    Raises:
        ConfigError: ``pushes[i].body: 'x' is not a body of ROBOT; allowed: ...``.
    """
    for index, push in enumerate(scenario.pushes):
        if mujoco.mj_name2id(robot.mj_model, mujoco.mjtObj.mjOBJ_BODY, push.body) <= 0:
            raise scenario.source.error(
                ("pushes", index, "body"),
                f"{push.body!r} is not a body of {robot.name}",
                allowed=body_names(robot),
            )


def _sole_size(robot: Robot) -> tuple[float, float]:
    """(length, width) of a sole [m]."""
    half_length, half_width = robot.sole_half_size()
    return 2 * half_length, 2 * half_width


def check_soles_apart(scenario: Scenario, robot: Robot) -> None:
    """The soles do not overlap, in the stance and in the steps the planner may take.

    Two level soles of length ``L`` and width ``W`` (the robot's sole box) whose centres are
    ``width`` apart sideways and ``stagger`` apart forward overlap when
    :math:`width \\le W` and :math:`|stagger| < L`. The step box's ``min_width`` is the
    smallest lateral separation of a step, so it must keep them apart at any forward offset.

    Raises:
        ConfigError: at ``stance.width`` or ``controller.icp.step_limits.min_width``.
    """
    length, width_sole = _sole_size(robot)
    size = f"{robot.name}'s soles are {length:g} m long and {width_sole:g} m wide"
    stance = scenario.stance
    if stance.width <= width_sole and abs(stance.stagger) < length:
        staggered = f", {stance.stagger:g} m staggered" if stance.stagger else ""
        raise scenario.source.error(
            ("stance", "width"),
            f"{stance.width:g} m puts the soles over each other ({size}{staggered}); allowed: "
            f"> {width_sole:g} m, or a stagger of at least {length:g} m",
        )
    icp = getattr(scenario.controller, "icp", None)
    if icp is not None and icp.step_limits.min_width <= width_sole:
        raise scenario.source.error(
            ("controller", "icp", "step_limits", "min_width"),
            f"{icp.step_limits.min_width:g} m lets a step put the soles over each other "
            f"({size}); allowed: > {width_sole:g} m",
        )


def check_contact_parameters(scenario: Scenario, robot: Robot) -> None:
    """Contact parameters that fit the sole and the robot's weight.

    * ``cop_margin`` (of the ICP layer, and of a QP strategy's contact wrench cone) shrinks the
      sole on every side: it must leave some sole, :math:`margin < \\min(L, W) / 2`;
    * ``f_min``, the least normal force of each stance foot: the two feet of a double stance
      carry the weight :math:`m g` between them, so :math:`2 f_{min} \\le m g`, or the QP can
      only push the robot up (``f_min: 1e308`` hung ProxQP).

    Raises:
        ConfigError: at the key at fault.
    """
    controller = scenario.controller
    icp = getattr(controller, "icp", None)
    if icp is None:
        return
    half = min(robot.sole_half_size())
    length, width_sole = _sole_size(robot)
    size = f"{robot.name}'s soles are {length:g} m long and {width_sole:g} m wide"
    margins = [(("controller", "icp", "cop_margin"), icp.cop_margin)]
    constraints = getattr(controller, "constraints", None)
    cone = getattr(constraints, "contact_wrench_cone", None)
    cone_key = ("controller", "constraints", "contact_wrench_cone")
    if cone is not None:
        margins.append(((*cone_key, "cop_margin"), cone.cop_margin))
    for key, margin in margins:
        if margin >= half:
            raise scenario.source.error(
                key, f"{margin:g} m leaves no sole ({size}); allowed: < {half:g} m"
            )
    if cone is not None:
        weight = robot.mass * float(np.linalg.norm(robot.mj_model.opt.gravity))
        if 2 * cone.f_min > weight:
            raise scenario.source.error(
                (*cone_key, "f_min"),
                f"{cone.f_min:g} N on each foot of a double stance is more than {robot.name}'s "
                f"weight ({weight:.1f} N) between the two; allowed: <= {weight / 2:.1f} N",
            )


def check_stance(scenario: Scenario, robot: Robot) -> Stance:
    """The runner's stance, solved here the same way, inside the joint ranges.

    Returns:
        the stance :func:`~wbc.model.stance.compute_stance` gives for the scenario.

    Raises:
        ConfigError: at ``stance.width``: the IK does not converge (soles out of reach), or its
            solution puts a joint outside its range.
    """
    stance = scenario.stance
    where = f"{robot.name} cannot stand with its soles {stance.width:g} m apart"
    if stance.stagger:
        where += f" and {stance.stagger:g} m staggered"
    try:
        with np.errstate(all="ignore"), warnings.catch_warnings():
            warnings.simplefilter("ignore")
            solved = compute_stance(robot, width=stance.width, stagger=stance.stagger)
    except (ModelError, np.linalg.LinAlgError, ValueError, FloatingPointError):
        raise scenario.source.error(
            ("stance", "width"), f"{where}: the stance inverse kinematics finds no configuration"
        ) from None
    model = robot.pin_model
    for joint in robot.description.joint_names:
        index = model.joints[model.getJointId(joint)].idx_q
        low, high = model.lowerPositionLimit[index], model.upperPositionLimit[index]
        angle = solved.q[index]
        if not low - JOINT_RANGE_TOLERANCE <= angle <= high + JOINT_RANGE_TOLERANCE:
            raise scenario.source.error(
                ("stance", "width"),
                f"{where}: the stance puts {joint} at {angle:.3f} rad, outside its range "
                f"[{low:.3f}, {high:.3f}] rad",
            )
    return solved


def check_scenario(scenario: Scenario, robot: Robot) -> Stance:
    """Every check of ``scenario`` that needs ``robot`` (see the module docstring): pushes,
    frames, contact parameters, soles apart, then the stance.

    Returns:
        the scenario's stance.

    Raises:
        ConfigError: the first mistake, located.
        ModelError: ``robot`` is not the scenario's robot.
    """
    if robot.name != scenario.robot:
        raise ModelError(
            f"scenario {render(scenario.name)} is for {scenario.robot}, not {robot.name}"
        )
    check_push_bodies(scenario, robot)
    check_frames(scenario, root_frame_names(robot))
    check_contact_parameters(scenario, robot)
    check_soles_apart(scenario, robot)
    return check_stance(scenario, robot)
