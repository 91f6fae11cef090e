"""Robustness axes applied to a prepared run: the plant or the controller's view made different.

* :func:`scale_body_inertia`: a copy of the controller's Pinocchio model with one body's mass
  and rotational inertia scaled (the operator of unknown mass: both mass and COM are off);
* :func:`mismatch_controller`: the run's controller rebuilt on that model and settled again;
* :func:`set_ground_friction`: the plant's sliding friction coefficient;
* :func:`scale_torque_limits`: the plant's motor limits (clamp and MuJoCo ctrlrange);
* :class:`MeasurementFilter`: Gaussian joint-state noise and a one-tick delay between the
  measurement and the controller.

Nothing here edits the library's objects' code: the plant's arrays and a new controller only.
"""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np
import pinocchio as pin

from wbc.config.scenario import Scenario
from wbc.exceptions import ModelError
from wbc.model.measurement import Measurement
from wbc.model.robot import Robot
from wbc.model.robot_model import RobotModel
from wbc.model.stance import compute_stance
from wbc.plant.mujoco_plant import MujocoPlant
from wbc.sim.controllers import BalanceRun, make_controller
from wbc.sim.runner import PreparedRun

__all__ = [
    "MeasurementFilter",
    "mismatch_controller",
    "scale_body_inertia",
    "scale_torque_limits",
    "set_ground_friction",
]


def scale_body_inertia(robot: Robot, body: str, factor: float) -> pin.Model:
    """A copy of ``robot.pin_model`` with body ``body``'s inertia scaled by ``factor``.

    The body's inertia is read from MuJoCo (mass m, COM c and principal inertia in the body
    frame) and expressed in its Pinocchio parent joint with the body frame's placement; since the
    dynamic parameters :math:`\\pi = (m, m c, I_O)` are linear in the inertia, the joint's
    become :math:`\\pi_j + (f - 1)\\,\\pi_{body}` (a fixed body is merged into its parent
    joint's inertia by Pinocchio).

    Raises:
        ModelError: ``body`` is not a body of the robot.
    """
    mj = robot.mj_model
    bid = mujoco.mj_name2id(mj, mujoco.mjtObj.mjOBJ_BODY, body)
    model = pin.Model(robot.pin_model)
    if bid < 0 or not model.existFrame(body, pin.FrameType.BODY):
        raise ModelError(f"{robot.name}: no body {body!r} to scale")
    R = np.zeros(9)
    mujoco.mju_quat2Mat(R, mj.body_iquat[bid])
    R = R.reshape(3, 3)
    inertia_body = pin.Inertia(
        float(mj.body_mass[bid]), mj.body_ipos[bid].copy(), R @ np.diag(mj.body_inertia[bid]) @ R.T
    )
    frame = model.frames[model.getFrameId(body, pin.FrameType.BODY)]
    in_joint = frame.placement.act(inertia_body)
    joint = frame.parentJoint
    params = model.inertias[joint].toDynamicParameters() + (factor - 1.0) * (
        in_joint.toDynamicParameters()
    )
    model.inertias[joint] = pin.Inertia.FromDynamicParameters(params)
    return model


def mismatch_controller(
    prepared: PreparedRun, scenario: Scenario, body: str, factor: float
) -> PreparedRun:
    """``prepared`` with its controller rebuilt on a model whose ``body`` inertia is scaled by
    ``factor`` (:func:`scale_body_inertia`), the plant reset to the stance and settled again
    with it, as :func:`wbc.sim.runner.prepare_run` does."""
    robot = prepared.robot
    wrong = dataclasses.replace(robot, pin_model=scale_body_inertia(robot, body, factor))
    model = RobotModel(wrong)
    stance = compute_stance(robot, width=scenario.stance.width, stagger=scenario.stance.stagger)
    controller = make_controller(scenario.controller, model, stance.q[model.actuated_v + 1])
    state = prepared.plant.reset(
        stance.q, settle_time=scenario.stance.settle_time, hold=controller.compute
    )
    if isinstance(controller, BalanceRun):
        controller.controller.reset()
    return PreparedRun(robot, prepared.plant, model, controller, state)


def set_ground_friction(plant: MujocoPlant, mu: float) -> None:
    """Sliding friction μ of every geom of the plant (MuJoCo takes the larger of the two geoms'
    coefficients in a contact, so every contact gets μ)."""
    plant.model.geom_friction[:, 0] = mu


def scale_torque_limits(plant: MujocoPlant, factor: float) -> None:
    """The plant's motor torque limits scaled by ``factor``: its clamp and MuJoCo's
    ``ctrlrange`` [N m]."""
    plant.tau_min = plant.tau_min * factor
    plant.tau_max = plant.tau_max * factor
    plant.model.actuator_ctrlrange[:] = plant.model.actuator_ctrlrange * factor


class MeasurementFilter:
    """What the controller receives instead of the plant's measurement.

    Gaussian noise of standard deviation ``noise_q`` [rad] and ``noise_v`` [rad/s] on the
    actuated joints' angles and velocities; with ``delay`` = 1 the measurement of the previous
    tick (the first tick gets its own).

    Args:
        nq_base: configuration entries of the free-flyer base (7).
        nv_base: its velocity entries (6).
        rng: the run's generator (seeded by the campaign seed and the run's key).
    """

    def __init__(
        self,
        noise_q: float,
        noise_v: float,
        delay: int,
        rng: np.random.Generator,
        nq_base: int = 7,
        nv_base: int = 6,
    ) -> None:
        self.noise_q, self.noise_v, self.delay = noise_q, noise_v, delay
        self.rng = rng
        self.nq_base, self.nv_base = nq_base, nv_base
        self._previous: Measurement | None = None

    @property
    def active(self) -> bool:
        """Anything to do."""
        return self.noise_q > 0.0 or self.noise_v > 0.0 or self.delay > 0

    def __call__(self, measurement: Measurement) -> Measurement:
        """The measurement the controller reads at this tick."""
        if self.noise_q > 0.0 or self.noise_v > 0.0:
            q, v = measurement.q.copy(), measurement.v.copy()
            q[self.nq_base :] += self.rng.normal(0.0, self.noise_q, q.size - self.nq_base)
            v[self.nv_base :] += self.rng.normal(0.0, self.noise_v, v.size - self.nv_base)
            measurement = Measurement(measurement.t, q, v, measurement.foot_normal_forces)
        if self.delay == 0:
            return measurement
        previous, self._previous = self._previous, measurement
        return measurement if previous is None else previous
