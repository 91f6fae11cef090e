"""MuJoCo as the plant: fixed control period, torque motors, pushes, contact measurement, falls.

The plant speaks Pinocchio conventions to the rest of wbc (see :mod:`wbc.plant.conventions`):
:meth:`MujocoPlant.state` returns ``q`` (x, y, z, w quaternion) and ``v`` (base velocity in the base
frame), and :meth:`MujocoPlant.step` takes joint torques in the controller's joint order. What a
controller reads is :meth:`MujocoPlant.measure`, a :class:`~wbc.model.measurement.Measurement`
with no MuJoCo type in it (the same record a real robot's driver fills).

One :meth:`step` is one control period :math:`\\Delta t` made of ``substeps`` physics steps of
:math:`\\Delta t / n`. The torque command is clamped to the motor limits (both commanded and
clamped torques are reported; the applied torque is MuJoCo's ``actuator_force``). MuJoCo resets a
diverged simulation silently (``data.warning``): that becomes :class:`SimulationDiverged`.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import mujoco
import numpy as np

from wbc.exceptions import ModelError, SimulationDiverged
from wbc.model.description import SOLE_FRAMES
from wbc.model.measurement import Measurement
from wbc.model.robot import Robot
from wbc.plant.contact import ContactMeasurement, ContactSensor
from wbc.plant.conventions import JointMap
from wbc.plant.push import Push
from wbc.plant.scene import GROUND_GEOM, add_ground

__all__ = ["MujocoPlant", "PlantState"]

_DIVERGENCE_WARNINGS = np.array(
    [
        mujoco.mjtWarning.mjWARN_BADQPOS,
        mujoco.mjtWarning.mjWARN_BADQVEL,
        mujoco.mjtWarning.mjWARN_BADQACC,
    ],
    dtype=np.intp,
)


@dataclass(frozen=True)
class PlantState:
    """What the plant reports after a tick.

    Attributes:
        t: simulation time [s].
        q: configuration, Pinocchio conventions, shape (nq,).
        v: velocity, Pinocchio conventions, shape (nv,).
        tau_command: last commanded joint torques (controller order) [N m], shape (nj,).
        tau_clamped: the command clamped to the motor limits [N m], shape (nj,).
        tau_applied: actuator torque MuJoCo applied [N m], shape (nj,).
        contacts: measured foot wrenches and COPs of the last tick.
        base_height: base origin height [m].
        fall_reason: why the robot is considered fallen, or None.
    """

    t: float
    q: np.ndarray
    v: np.ndarray
    tau_command: np.ndarray
    tau_clamped: np.ndarray
    tau_applied: np.ndarray
    contacts: ContactMeasurement
    base_height: float
    fall_reason: str | None

    @property
    def fallen(self) -> bool:
        """True when a fall was detected."""
        return self.fall_reason is not None

    def measurement(self) -> Measurement:
        """What a controller may read of this state: t, q, v and the feet's normal forces."""
        return Measurement(self.t, self.q, self.v, self.contacts.normal_force)


class MujocoPlant:
    """Simulated robot on flat ground.

    Args:
        robot: loaded robot (both models).
        period: control period :math:`\\Delta t` [s].
        substeps: physics steps per control period.
        pushes: pushes to apply; bodies are checked now.
        min_base_height: base origin below this height is a fall [m].
        ground_friction: ground sliding friction coefficient [-].
        min_normal_force: per-foot load below which its COP is undefined [N].

    Raises:
        ModelError: a push names a body that does not exist (the message lists the bodies).
    """

    def __init__(
        self,
        robot: Robot,
        period: float = 1e-3,
        substeps: int = 1,
        pushes: Sequence[Push] = (),
        min_base_height: float = 0.4,
        ground_friction: float = 1.0,
        min_normal_force: float = 5.0,
    ) -> None:
        if period <= 0 or substeps < 1:
            raise ValueError("period must be > 0 and substeps >= 1")
        self.robot = robot
        self.period = period
        self.substeps = substeps
        self.min_base_height = min_base_height
        spec = add_ground(robot.description.build_mjspec(), friction=ground_friction)
        spec.option.timestep = period / substeps
        # Elliptic friction cones: the exact Coulomb cone, and contact forces readable directly.
        spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
        self.model: mujoco.MjModel = spec.compile()
        self.data = mujoco.MjData(self.model)
        self.joint_map = JointMap.build(self.model, robot.pin_model, robot.description.joint_names)
        ground = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_GEOM, GROUND_GEOM)
        sole_geoms = tuple(
            mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_GEOM, s) for s in SOLE_FRAMES
        )
        sole_sites = tuple(
            mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_SITE, s) for s in SOLE_FRAMES
        )
        if min(sole_geoms) < 0 or min(sole_sites) < 0:
            raise ModelError(f"{robot.name}: sole geoms and sites {SOLE_FRAMES} are required")
        self.contact_sensor = ContactSensor(
            self.model, sole_geoms, sole_sites, ground, min_normal_force
        )
        self._base_body = mujoco.mj_name2id(
            self.model, mujoco.mjtObj.mjOBJ_BODY, robot.description.base_body
        )
        ctrlrange = self.model.actuator_ctrlrange[self.joint_map.mj_actuator]
        self.tau_min, self.tau_max = ctrlrange[:, 0].copy(), ctrlrange[:, 1].copy()
        self._pushes: list[tuple[int, np.ndarray, np.ndarray, int, int]] = []
        for push in pushes:
            self.add_push(push)
        nj = len(self.joint_map.joint_names)
        self._tau_command = np.zeros(nj)
        self._tau_clamped = np.zeros(nj)
        self._tick = 0
        self._converted: tuple[int, np.ndarray, np.ndarray] | None = None
        self._warnings_seen = 0
        self._contacts = self.contact_sensor.measure(self.data)
        #: Called with the new state after every :meth:`step` (a video, a progress bar); they
        #: read the plant, never change it.
        self.observers: list[Callable[[PlantState], None]] = []

    # --- pushes --------------------------------------------------------------------------------
    def body_names(self) -> list[str]:
        """Names of the robot's bodies (where pushes may apply)."""
        return [self.model.body(i).name for i in range(1, self.model.nbody)]

    def add_push(self, push: Push) -> None:
        """Schedule a push.

        Raises:
            ModelError: unknown body; the message lists the bodies.
        """
        body = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, push.body)
        if body <= 0:
            raise ModelError(
                f"push on unknown body {push.body!r}; bodies are: {', '.join(self.body_names())}"
            )
        start, end = push.tick_window(self.period)
        self._pushes.append(
            (
                body,
                np.asarray(push.point_body, float),
                np.asarray(push.force_world, float),
                start,
                end,
            )
        )

    def _apply_pushes(self) -> None:
        if not self._pushes:
            return
        xfrc = self.data.xfrc_applied
        xfrc[:] = 0.0
        for body, point, force, start, end in self._pushes:
            if start <= self._tick < end:
                point_world = self.data.xpos[body] + self.data.xmat[body].reshape(3, 3) @ point
                xfrc[body, :3] += force
                xfrc[body, 3:] += np.cross(point_world - self.data.xipos[body], force)

    # --- state ---------------------------------------------------------------------------------
    @property
    def time(self) -> float:
        """Control time, tick count × period [s]."""
        return self._tick * self.period

    def state(self) -> PlantState:
        """Current state in Pinocchio conventions, with the last tick's contact measurement."""
        jmap = self.joint_map
        q = jmap.q_pin(self.data.qpos)
        v = jmap.v_pin(q, self.data.qvel)
        self._converted = (self._tick, q, v)  # measure() at this tick reuses the conversion
        base_height = float(q[2])
        contacts = self._contacts
        fall = None
        if base_height < self.min_base_height:
            fall = f"base height {base_height:.3f} m below {self.min_base_height:.3f} m"
        elif contacts.other_contact:
            fall = "a body other than the soles touches the ground"
        return PlantState(
            t=self.time,
            q=q,
            v=v,
            tau_command=self._tau_command.copy(),
            tau_clamped=self._tau_clamped.copy(),
            tau_applied=self.data.actuator_force[jmap.mj_actuator].copy(),
            contacts=contacts,
            base_height=base_height,
            fall_reason=fall,
        )

    def measure(self) -> Measurement:
        """The controller's input now: t, (q, v) in Pinocchio conventions, per-foot normal force.

        The foot loads are those of the last tick's contact measurement (the forces that acted
        during the tick), as :meth:`state` reports them; nothing of MuJoCo is in the record.
        """
        converted = self._converted
        if converted is not None and converted[0] == self._tick:
            q, v = converted[1], converted[2]  # the step's state() already converted them
        else:
            q = self.joint_map.q_pin(self.data.qpos)
            v = self.joint_map.v_pin(q, self.data.qvel)
        return Measurement(self.time, q, v, self._contacts.normal_force)

    # --- stepping ------------------------------------------------------------------------------
    def step(self, tau: np.ndarray) -> PlantState:
        """Apply joint torques ``tau`` (controller order) for one control period.

        Raises:
            SimulationDiverged: MuJoCo flagged a bad position/velocity/acceleration.
        """
        np.copyto(self._tau_command, tau)
        np.clip(tau, self.tau_min, self.tau_max, out=self._tau_clamped)
        self.data.ctrl[self.joint_map.mj_actuator] = self._tau_clamped
        self._apply_pushes()
        mujoco.mj_step(self.model, self.data, nstep=self.substeps)
        self._tick += 1
        self._check_divergence()
        self._contacts = self.contact_sensor.measure(self.data)
        state = self.state()
        for observe in self.observers:
            observe(state)
        return state

    def _check_divergence(self) -> None:
        count = int(self.data.warning.number[_DIVERGENCE_WARNINGS].sum())
        if count != self._warnings_seen:
            self._warnings_seen = count
            raise SimulationDiverged(
                f"MuJoCo diverged at t = {self.time:.4f} s (bad qpos/qvel/qacc); "
                "it would have reset the simulation silently"
            )

    def reset(
        self,
        q: np.ndarray,
        settle_time: float = 0.0,
        hold: Callable[[Measurement], np.ndarray] | None = None,
        kp: float = 800.0,
        kd: float = 40.0,
    ) -> PlantState:
        """Put the robot at configuration ``q`` at rest and let it settle on the ground.

        During ``settle_time`` (no pushes) the joints are held by ``hold`` (a function of a
        :class:`~wbc.model.measurement.Measurement` returning joint torques, e.g. a controller's
        ``compute``), by default a joint PD
        :math:`\\tau = k_p (q^{ref} - q) - k_d \\dot q`; then time restarts at 0. Settle with
        the controller that will run, so that nothing jumps when the run starts.

        Args:
            q: Pinocchio configuration (nq,), soles on the ground.
            settle_time: settling duration [s].
            hold: torque law used while settling.
            kp: holding stiffness [N m/rad].
            kd: holding damping [N m s/rad].
        """
        mujoco.mj_resetData(self.model, self.data)
        self._converted = None
        self._warnings_seen = 0
        jmap = self.joint_map
        jmap.qpos_mj(q, out=self.data.qpos)
        mujoco.mj_forward(self.model, self.data)
        q_ref = q[jmap.pin_q]
        saved, self._pushes = self._pushes, []
        self._tick = 0
        try:
            for _ in range(round(settle_time / self.period)):
                measurement = self.measure()
                if hold is None:
                    q_now, v_now = measurement.q, measurement.v
                    tau = kp * (q_ref - q_now[jmap.pin_q]) - kd * v_now[jmap.pin_v]
                else:
                    tau = hold(measurement)
                self.step(tau)
        finally:
            self._pushes = saved
        self._tick = 0
        self.data.time = 0.0
        self._contacts = self.contact_sensor.measure(self.data)
        self._tau_command[:] = 0.0
        self._tau_clamped[:] = 0.0
        return self.state()
