"""MuJoCo as the plant: fixed control period, torque motors, pushes, contact measurement, falls.

The plant speaks Pinocchio conventions to the rest of wbc (see :mod:`wbc.plant.conventions`):
:meth:`MujocoPlant.state` returns ``q`` (x, y, z, w quaternion) and ``v`` (base velocity in the base
frame), and :meth:`MujocoPlant.step` takes joint torques in the controller's joint order. What a
controller reads is :meth:`MujocoPlant.measure`, a :class:`~wbc.model.measurement.Measurement`
with no MuJoCo type in it (the same record a real robot's driver fills).

One :meth:`step` is one control period :math:`\\Delta t` made of ``substeps`` physics steps of
:math:`\\Delta t / n`, run in chunks of at most :data:`PHYSICS_CHUNK` steps per MuJoCo call so
that Ctrl-C (Python's signal check between calls) is answered within one chunk. The torque
command is clamped to the motor limits (both commanded and clamped torques are reported; the
applied torque is MuJoCo's ``actuator_force``). MuJoCo resets a diverged simulation silently
(``data.warning``): that becomes :class:`SimulationDiverged`.

Pushes are applied exactly (:meth:`wbc.plant.push.Push.tick_weights`): a push covering a fraction
of a tick is applied over that tick with its force scaled by the fraction, so
:math:`\\int F\\,dt = F\\,\\Delta t_{push}` whatever the window; the impulse the plant
applied so far is :attr:`MujocoPlant.impulse_applied`. Falls are judged every tick by a
:class:`~wbc.plant.falls.FallDetector` (the scenario's ``fall`` record).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import mujoco
import numpy as np

from wbc.config.outcome import FallConfig
from wbc.exceptions import ModelError, SimulationDiverged
from wbc.model.description import SOLE_FRAMES
from wbc.model.measurement import Measurement
from wbc.model.robot import Robot
from wbc.plant.contact import ContactMeasurement, ContactSensor
from wbc.plant.conventions import JointMap
from wbc.plant.falls import FallDetector
from wbc.plant.push import Push
from wbc.plant.scene import GROUND_GEOM, add_ground

__all__ = ["PHYSICS_CHUNK", "MujocoPlant", "PlantState"]

#: Most physics steps in one MuJoCo call [-]: ≈ 30-100 ms of exo12 physics on this machine, the
#: longest a Ctrl-C waits inside :meth:`MujocoPlant.step`.
PHYSICS_CHUNK = 1000

_DIVERGENCE_WARNINGS = np.array(
    [
        mujoco.mjtWarning.mjWARN_BADQPOS,
        mujoco.mjtWarning.mjWARN_BADQVEL,
        mujoco.mjtWarning.mjWARN_BADQACC,
    ],
    dtype=np.intp,
)


@dataclass(frozen=True)
class PlantSnapshot:
    """A copy of the plant's physics state (:meth:`MujocoPlant.snapshot`).

    Attributes:
        data: a copy of MuJoCo's ``MjData``.
        contacts: the contact measurement at that time.
        reference_height: the fall detector's settled base height [m].
    """

    data: mujoco.MjData
    contacts: ContactMeasurement
    reference_height: float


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
        fall: the fall criteria (:class:`~wbc.config.outcome.FallConfig`; its defaults if None).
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
        fall: FallConfig | None = None,
        ground_friction: float = 1.0,
        min_normal_force: float = 5.0,
    ) -> None:
        if period <= 0 or substeps < 1:
            raise ValueError("period must be > 0 and substeps >= 1")
        self.robot = robot
        self.period = period
        self.substeps = substeps
        self.fall = fall if fall is not None else FallConfig()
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
        #: per-foot load above which a sole counts as loaded (its COP defined) [N]
        self.min_normal_force = min_normal_force
        self.contact_sensor = ContactSensor(
            self.model, sole_geoms, sole_sites, ground, min_normal_force
        )
        self._base_body = mujoco.mj_name2id(
            self.model, mujoco.mjtObj.mjOBJ_BODY, robot.description.base_body
        )
        ctrlrange = self.model.actuator_ctrlrange[self.joint_map.mj_actuator]
        self.tau_min, self.tau_max = ctrlrange[:, 0].copy(), ctrlrange[:, 1].copy()
        self._pushes: list[tuple[int, np.ndarray, np.ndarray, int, np.ndarray]] = []
        for push in pushes:
            self.add_push(push)
        nj = len(self.joint_map.joint_names)
        joint_range = np.full((nj, 2), [-np.inf, np.inf])
        for j, name in enumerate(self.joint_map.joint_names):
            jid = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_JOINT, name)
            if jid >= 0 and self.model.jnt_limited[jid]:
                joint_range[j] = self.model.jnt_range[jid]
        self.fall_detector = FallDetector(
            self.fall, period, self.joint_map.joint_names, joint_range
        )
        self._fall_reason: str | None = None
        #: impulse the pushes applied since the last reset [N s], world axes (3,)
        self.impulse_applied = np.zeros(3)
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
        first, weights = push.tick_weights(self.period)
        self._pushes.append(
            (
                body,
                np.asarray(push.point_body, float),
                np.asarray(push.force_world, float),
                first,
                weights,
            )
        )

    def clear_pushes(self) -> None:
        """Remove every scheduled push."""
        self._pushes = []
        self.data.xfrc_applied[:] = 0.0

    def _apply_pushes(self) -> None:
        if not self._pushes:
            return
        xfrc = self.data.xfrc_applied
        xfrc[:] = 0.0
        tick = self._tick
        active = False
        for body, point, force, first, weights in self._pushes:
            k = tick - first
            if 0 <= k < len(weights):
                scaled = weights[k] * force  # the fraction of this tick the push covers
                point_world = self.data.xpos[body] + self.data.xmat[body].reshape(3, 3) @ point
                xfrc[body, :3] += scaled
                xfrc[body, 3:] += np.cross(point_world - self.data.xipos[body], scaled)
                active = True
        if active:
            # constant over the tick's physics steps: impulse = force x period
            self.impulse_applied += xfrc[:, :3].sum(axis=0) * self.period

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
        return PlantState(
            t=self.time,
            q=q,
            v=v,
            tau_command=self._tau_command.copy(),
            tau_clamped=self._tau_clamped.copy(),
            tau_applied=self.data.actuator_force[jmap.mj_actuator].copy(),
            contacts=contacts,
            base_height=base_height,
            fall_reason=self._fall_reason,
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
        for done in range(0, self.substeps, PHYSICS_CHUNK):
            mujoco.mj_step(self.model, self.data, nstep=min(PHYSICS_CHUNK, self.substeps - done))
        self._tick += 1
        self._check_divergence()
        self._contacts = contacts = self.contact_sensor.measure(self.data)
        state = self.state()
        if self._fall_reason is None:
            self._fall_reason = self.fall_detector.check(
                state.q,
                state.q[self.joint_map.pin_q],
                bool(contacts.in_contact.any()),
                contacts.other_contact,
            )
            if self._fall_reason is not None:
                state = dataclasses.replace(state, fall_reason=self._fall_reason)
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
        self.fall_detector.reset(float(q[2]))
        self._fall_reason = None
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
        self.data.xfrc_applied[:] = 0.0
        self.impulse_applied[:] = 0.0
        self._fall_reason = None
        state = self.state()
        self.fall_detector.reset(state.base_height)  # the rise is measured from here
        return state

    def snapshot(self) -> PlantSnapshot:
        """The plant's state now (after :meth:`reset`), for :meth:`restore`."""
        data = mujoco.MjData(self.model)
        mujoco.mj_copyData(data, self.model, self.data)
        return PlantSnapshot(data, self._contacts, self.fall_detector.reference_height)

    def restore(self, snapshot: PlantSnapshot) -> PlantState:
        """Back to a :meth:`snapshot` taken after :meth:`reset`: time 0, the same physics state,
        no push applied yet (scheduled pushes stay), fall detection restarted."""
        mujoco.mj_copyData(self.data, self.model, snapshot.data)
        self._tick = 0
        self.data.time = 0.0
        self._converted = None
        self._warnings_seen = int(self.data.warning.number[_DIVERGENCE_WARNINGS].sum())
        self._contacts = snapshot.contacts
        self._tau_command[:] = 0.0
        self._tau_clamped[:] = 0.0
        self.data.xfrc_applied[:] = 0.0
        self.impulse_applied[:] = 0.0
        self._fall_reason = None
        self.fall_detector.reset(snapshot.reference_height)
        return self.state()
