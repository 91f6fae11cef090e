"""Scenario runner: builds robot, stance, plant and controller from a :class:`Scenario` and runs it.

One tick: ``plant.measure()`` → controller → ``plant.step`` → recorder row. The run stops at the end
of the scenario, at the first detected fall, or when the balance controller's failure policy
stops (:class:`~wbc.exceptions.ControllerStopped`: its tick is logged, with NaN torques and
contacts, since nothing is applied). A measurement that cannot be taken (a non-finite state)
goes to the controller's ``handle_measurement_fault`` (the failure policy) instead of ending the
loop. A :class:`RunSummary` is returned (and printed by ``wbc run``, which also draws the
figures: the runner does not import ``wbc.report``).
"""

from __future__ import annotations

import gc
import json
import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from datetime import datetime
from pathlib import Path

import numpy as np

from wbc.config.scenario import ControllerConfig, Scenario, check_frames
from wbc.control.failure_policy import OUTCOMES
from wbc.exceptions import ControllerStopped, ModelError, WbcError
from wbc.model.robot import Robot, load_robot
from wbc.model.robot_model import RobotModel
from wbc.model.stance import compute_stance
from wbc.plant.mujoco_plant import MujocoPlant, PlantState
from wbc.plant.push import Push
from wbc.sim.controllers import BalanceRun, ScenarioController, make_controller
from wbc.sim.recorder import Recorder

__all__ = [
    "PreparedRun",
    "RunSummary",
    "build_plant",
    "default_out_dir",
    "prepare_run",
    "run_prepared",
    "run_scenario",
]

LOG_FILE = "log.csv"
#: Support polygon of each phase, one JSON line whenever it changes (for Fig. 7 (c)).
POLYGON_FILE = "support_polygons.jsonl"


@dataclass(frozen=True)
class RunSummary:
    """Outcome of a run.

    Attributes:
        scenario: scenario name.
        robot: robot name.
        mass: robot mass [kg].
        simulated: simulated time after settling [s].
        fell: a fall was detected.
        fall_reason: why, or None.
        fall_time: when [s], or None.
        max_base_drift: largest horizontal base displacement from the settled stance [m].
        max_com_speed: largest horizontal COM speed [m/s].
        impulse_total: sum of the push impulses [N s], world axes.
        ticks: control ticks run.
        wall_time: wall-clock time of the loop [s].
        log_path: the CSV log.
        push_windows: ``(start, end)`` [s] of each push, for the figures ``wbc run`` draws.
        sz_ratio: the balance layer's SZ scale factor; None when the run has no balance layer
            (no Fig. 7).
        fallback_counts: ticks per failure-policy outcome (``accept``, ``retry``, ``hold``,
            ``safe``, ``stop``: the log's ``fallback`` column when every tick is logged); empty
            when the controller has no failure policy (joint PD).
        stopped: the failure policy's stop (``stopped by the failure policy at t = … s: …``),
            or None.
        stop_time: the stopping tick's time [s], or None.
    """

    scenario: str
    robot: str
    mass: float
    simulated: float
    fell: bool
    fall_reason: str | None
    fall_time: float | None
    max_base_drift: float
    max_com_speed: float
    impulse_total: tuple[float, float, float]
    ticks: int
    wall_time: float
    log_path: Path
    push_windows: tuple[tuple[float, float], ...] = ()
    sz_ratio: float | None = None
    fallback_counts: Mapping[str, int] = field(default_factory=dict)
    stopped: str | None = None
    stop_time: float | None = None

    def lines(self) -> list[str]:
        """Human-readable summary lines."""
        if self.stopped is not None:
            outcome = self.stopped
        elif self.fell:
            outcome = f"FELL at t = {self.fall_time:.3f} s ({self.fall_reason})"
        else:
            outcome = "standing"
        ix, iy, iz = self.impulse_total
        speed = self.simulated / max(self.wall_time, 1e-9)
        return [
            f"scenario      {self.scenario} ({self.robot}, {self.mass:.1f} kg)",
            f"simulated     {self.simulated:.3f} s in {self.ticks} ticks, "
            f"{self.wall_time:.2f} s wall ({speed:.2f}x real time)",
            f"pushes        total impulse ({ix:.2f}, {iy:.2f}, {iz:.2f}) N s",
            f"outcome       {outcome}",
            *self._fallback_lines(),
            f"base drift    {self.max_base_drift * 100:.2f} cm max (horizontal)",
            f"COM speed     {self.max_com_speed:.3f} m/s max (horizontal)",
            f"log           {self.log_path}",
        ]

    def _fallback_lines(self) -> list[str]:
        """``fallback      accept 298, retry 0, hold 2, safe 0, stop 0 (ticks)``, if counted."""
        if not self.fallback_counts:
            return []
        counts = ", ".join(f"{name} {self.fallback_counts.get(name, 0)}" for name in OUTCOMES)
        return [f"fallback      {counts} (ticks)"]


def default_out_dir(scenario: Scenario, root: Path = Path("runs")) -> Path:
    """A fresh output folder ``runs/<name>-<YYYYmmdd-HHMMSS>`` (suffixed if it exists)."""
    stamp = datetime.now().strftime("%Y%m%d-%H%M%S")
    out = root / f"{scenario.name}-{stamp}"
    k = 1
    while out.exists():
        out = root / f"{scenario.name}-{stamp}-{k}"
        k += 1
    return out


def _pushes(scenario: Scenario) -> list[Push]:
    return [
        Push(p.body, tuple(p.point), tuple(p.force), p.start, p.duration)  # type: ignore[arg-type]
        for p in scenario.pushes
    ]


def build_plant(scenario: Scenario, robot: Robot) -> MujocoPlant:
    """Plant for ``scenario``; a push on a body the robot lacks is reported at its YAML line.

    Raises:
        ConfigError: a push names an unknown body (the message lists the bodies).
    """
    plant = MujocoPlant(
        robot,
        period=scenario.control.period,
        substeps=scenario.control.substeps,
        min_base_height=scenario.fall.min_base_height,
    )
    for index, push in enumerate(_pushes(scenario)):
        try:
            plant.add_push(push)
        except ModelError:
            raise scenario.source.error(
                ("pushes", index, "body"),
                f"{push.body!r} is not a body of {robot.name}",
                allowed=plant.body_names(),
            ) from None
    return plant


@dataclass
class PreparedRun:
    """A scenario ready to tick: robot, plant settled in its stance, model and controller.

    Attributes:
        robot: the loaded robot.
        plant: the MuJoCo plant, reset to the stance and settled with the run's controller.
        model: the controller's robot model.
        controller: the scenario's controller (plans and phases reset after settling).
        state: the plant state the run starts from.
    """

    robot: Robot
    plant: MujocoPlant
    model: RobotModel
    controller: ScenarioController
    state: PlantState


def prepare_run(
    scenario: Scenario, controller_config: ControllerConfig | None = None
) -> PreparedRun:
    """Build and settle everything ``scenario`` needs; ``controller_config`` replaces its
    ``controller`` section (another solver or priority, for a benchmark).

    Raises:
        ConfigError: a push body or a task-stack frame the robot does not have (at its YAML line).
        ControllerStopped: the failure policy stopped while settling.
    """
    robot = load_robot(scenario.robot)
    # Frames named by the task stack, at their YAML line: base_orientation orients a frame
    # fixed to the root (free-flyer) body, so those are the allowed values.
    check_frames(scenario, [f.name for f in robot.pin_model.frames if f.parentJoint == 1])
    stance = compute_stance(robot, width=scenario.stance.width, stagger=scenario.stance.stagger)
    plant = build_plant(scenario, robot)
    model = RobotModel(robot)
    config = controller_config if controller_config is not None else scenario.controller
    controller = make_controller(config, model, stance.q[model.actuated_v + 1])
    try:
        state = plant.reset(
            stance.q, settle_time=scenario.stance.settle_time, hold=controller.compute
        )
    except ControllerStopped as stop:
        reason = f"while settling (the run's t = 0 is after it): {stop.reason}"
        raise stop.with_reason(reason) from stop
    if isinstance(controller, BalanceRun):
        controller.controller.reset()  # the run starts with no plan and double support
    return PreparedRun(robot, plant, model, controller, state)


_COLUMNS_STATE = (
    "t",
    "base_x",
    "base_y",
    "base_z",
    "com_x",
    "com_y",
    "com_z",
    "comd_x",
    "comd_y",
    "comd_z",
    "cop_meas_x",
    "cop_meas_y",
    "cop_left_x",
    "cop_left_y",
    "cop_right_x",
    "cop_right_y",
    "fz_left",
    "fz_right",
)


def _polygon_changed(polygon: np.ndarray, last: np.ndarray | None, tol: float = 5e-3) -> bool:
    """A new support phase: vertex count changed or a vertex moved by more than ``tol`` [m]."""
    if last is None or polygon.shape != last.shape:
        return True
    # Vertex order may rotate between ticks: match each vertex to its nearest in the other.
    distances = np.linalg.norm(polygon[:, None, :] - last[None, :, :], axis=2)
    return bool(distances.min(axis=1).max() > tol)


def run_scenario(scenario: Scenario, out_dir: Path | None = None) -> RunSummary:
    """Run ``scenario``; write ``log.csv`` into ``out_dir`` (a fresh ``runs/...`` if None).

    Raises:
        ConfigError: see :func:`prepare_run`.
        ControllerStopped: the failure policy stopped while settling (a stop during the run
            ends it with a summary instead).
        SimulationDiverged: MuJoCo diverged.
    """
    return run_prepared(scenario, prepare_run(scenario), out_dir)


def _measure(plant: MujocoPlant, controller: ScenarioController) -> np.ndarray:
    """This tick's torques: from the measurement, or the controller's answer to its absence."""
    try:
        measurement = plant.measure()
    except WbcError as error:  # a non-finite state: Measurement refuses it
        return controller.handle_measurement_fault(plant.time, error)
    return controller.compute(measurement)  # also updates the model at the measured (q, v)


def run_prepared(
    scenario: Scenario, prepared: PreparedRun, out_dir: Path | None = None
) -> RunSummary:
    """Run ``scenario`` from ``prepared`` (:func:`prepare_run`'s, possibly adjusted by the
    caller: a test's plant or strategy); write ``log.csv`` into ``out_dir``."""
    robot, plant, model = prepared.robot, prepared.plant, prepared.model
    controller, state = prepared.controller, prepared.state
    out = out_dir if out_dir is not None else default_out_dir(scenario)
    joints = robot.description.joint_names
    columns = (
        _COLUMNS_STATE
        + tuple(f"tau_{j}" for j in joints)
        + tuple(f"tau_applied_{j}" for j in joints)
        + controller.extra_columns
    )
    base0 = state.q[:2].copy()
    max_drift = 0.0
    max_speed = 0.0
    ticks = round(scenario.duration / scenario.control.period)
    every = scenario.log.every
    # The setup's objects (models, plant, solver workspaces) move to a generation the collector
    # never scans during the loop: a full collection of them took 38-65 ms inside one tick.
    gc.collect()
    gc.freeze()
    wall0 = time.perf_counter()
    tick = 0
    last_polygon: np.ndarray | None = None
    stopped: ControllerStopped | None = None
    nan_tail = (np.nan,) * (len(_COLUMNS_STATE) - 10 + 2 * len(joints))  # contacts and torques
    with (
        Recorder(out / LOG_FILE, columns) as recorder,
        (out / POLYGON_FILE).open("w", buffering=1, encoding="utf-8") as polygons,
    ):
        for tick in range(1, ticks + 1):
            t, base = state.t, state.q[:3].copy()
            try:
                tau = _measure(plant, controller)
            except ControllerStopped as stop:
                # Nothing is applied: the state at the tick's start, NaN contacts and torques.
                stopped = stop
                com, vcom = model.com.copy(), model.vcom.copy()
                recorder.append((t, *base, *com, *vcom, *nan_tail, *controller.extra_row()))
                break
            com, vcom, extra = model.com.copy(), model.vcom.copy(), controller.extra_row()
            polygon = controller.support_polygon()
            if polygon is not None and _polygon_changed(polygon, last_polygon):
                polygons.write(json.dumps({"t": t, "sp": polygon.tolist()}) + "\n")
                last_polygon = polygon
            state = plant.step(tau)
            if (tick - 1) % every == 0:
                # State at the tick's start; measured contact = the forces during the tick.
                c = state.contacts
                recorder.append(
                    (
                        t,
                        *base,
                        *com,
                        *vcom,
                        *c.cop_world[:2],
                        *c.cop_feet_world[0, :2],
                        *c.cop_feet_world[1, :2],
                        *c.normal_force,
                        *state.tau_clamped,
                        *state.tau_applied,
                        *extra,
                    )
                )
            max_drift = max(max_drift, float(np.linalg.norm(state.q[:2] - base0)))
            max_speed = max(max_speed, float(np.linalg.norm(vcom[:2])))
            if state.fallen:
                break
    wall = time.perf_counter() - wall0
    gc.unfreeze()
    impulse = (
        np.sum([p.impulse_world for p in _pushes(scenario)], axis=0)
        if scenario.pushes
        else np.zeros(3)
    )
    balance = controller.controller if isinstance(controller, BalanceRun) else None
    return RunSummary(
        scenario=scenario.name,
        robot=robot.name,
        mass=robot.mass,
        simulated=state.t,
        fell=state.fallen,
        fall_reason=state.fall_reason,
        fall_time=state.t if state.fallen else None,
        max_base_drift=max_drift,
        max_com_speed=max_speed,
        impulse_total=tuple(float(x) for x in impulse),  # type: ignore[arg-type]
        ticks=tick,
        wall_time=wall,
        log_path=out / LOG_FILE,
        push_windows=tuple((p.start, p.end) for p in scenario.pushes),
        sz_ratio=None if balance is None else balance.layer.params.sz_ratio,
        fallback_counts={} if balance is None else dict(balance.policy.counts),
        stopped=None if stopped is None else str(stopped),
        stop_time=None if stopped is None else stopped.t,
    )
