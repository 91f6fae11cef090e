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
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from wbc.config.scenario import ControllerConfig, Scenario
from wbc.control.failure_policy import OUTCOMES
from wbc.exceptions import ControllerStopped, ModelError, WbcError
from wbc.model.checks import check_scenario
from wbc.model.robot import Robot, load_robot
from wbc.model.robot_model import RobotModel
from wbc.plant.mujoco_plant import MujocoPlant, PlantState
from wbc.plant.push import Push
from wbc.sim.controllers import BalanceRun, ScenarioController, make_controller
from wbc.sim.outputs import OutputFolder
from wbc.sim.recorder import Recorder

__all__ = [
    "RUN_FILES",
    "SETTLE_COLUMNS",
    "SETTLE_FILE",
    "PreparedRun",
    "RunInterrupted",
    "RunSummary",
    "build_plant",
    "default_out_dir",
    "prepare_in",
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
        impulse_total: impulse the plant applied [N s], world axes (the pushes' force
            integrated over the ticks run: less than requested if the run ended early).
        impulse_requested: sum of the scenario's push impulses :math:`F\\,\\Delta t` [N s].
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
        log_rows: rows written to the log [-].
        steps: steps taken (touchdowns of the stepping logic), None without a balance layer.
        steps_beyond_reach: steps planned whose eq. (7) ICP prediction the step the box allows
            cannot capture (:attr:`wbc.balance.step_planner.StepPlan.within_reach`).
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
    impulse_requested: tuple[float, float, float] | None = None
    log_rows: int = 0
    steps: int | None = None
    steps_beyond_reach: int = 0

    def lines(self) -> list[str]:
        """Human-readable summary lines."""
        if self.ticks == 0:
            outcome = "no control tick was run"
        elif self.stopped is not None:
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
            f"pushes        impulse applied ({ix:.2f}, {iy:.2f}, {iz:.2f}) N s{self._requested()}",
            f"outcome       {outcome}",
            *self._fallback_lines(),
            *self._step_lines(),
            f"base drift    {self.max_base_drift * 100:.2f} cm max (horizontal)",
            f"COM speed     {self.max_com_speed:.3f} m/s max (horizontal)",
            f"log           {self.log_path}",
        ]

    def _requested(self) -> str:
        """`` of (..) N s requested`` when the applied impulse differs from the requested."""
        req = self.impulse_requested
        if req is None or np.allclose(req, self.impulse_total, rtol=1e-9, atol=1e-9):
            return ""
        return f" of ({req[0]:.2f}, {req[1]:.2f}, {req[2]:.2f}) N s requested (run ended early)"

    def _step_lines(self) -> list[str]:
        """``steps         2 taken; 1 planned beyond reach (...)``, with a balance layer."""
        if self.steps is None:
            return []
        line = f"steps         {self.steps} taken"
        if self.steps_beyond_reach:
            line += (
                f"; {self.steps_beyond_reach} planned beyond reach (eq. 7's ICP outside the "
                "polygon the reachable step makes)"
            )
        return [line]

    def _fallback_lines(self) -> list[str]:
        """``fallback      accept 298, retry 0, hold 2, safe 0, stop 0 (ticks)``, if counted."""
        if not self.fallback_counts:
            return []
        counts = ", ".join(f"{name} {self.fallback_counts.get(name, 0)}" for name in OUTCOMES)
        return [f"fallback      {counts} (ticks)"]


#: Every file the runner itself writes into its output folder.
#: The settling's log: one row per settling tick (the run's t = 0 comes after it), flushed row by
#: row, so that a controller stop or Ctrl-C while settling keeps what happened.
SETTLE_FILE = "settle.csv"
RUN_FILES: tuple[str, ...] = (LOG_FILE, POLYGON_FILE, SETTLE_FILE)
#: Columns of ``settle.csv`` before the controller's own (``extra_columns``).
SETTLE_COLUMNS = ("t", "base_x", "base_y", "base_z", "fz_left", "fz_right")


def default_out_dir(scenario: Scenario, root: Path = Path("runs")) -> OutputFolder:
    """A new output folder ``runs/<safe name>-<YYYYmmdd-HHMMSS>[-k]``, created now
    (:meth:`OutputFolder.fresh`: never an existing folder)."""
    return OutputFolder.fresh(scenario.name, root)


def _output_folder(out: Path | OutputFolder | None, scenario: Scenario) -> OutputFolder:
    """The run's folder: claimed now when given as a path (it must be empty or absent)."""
    if isinstance(out, OutputFolder):
        return out
    if out is None:
        return default_out_dir(scenario)
    return OutputFolder.claim(out, names=RUN_FILES)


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
        fall=scenario.fall,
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
    scenario: Scenario,
    controller_config: ControllerConfig | None = None,
    *,
    settle_log: Callable[[], Path] | None = None,
) -> PreparedRun:
    """Build and settle everything ``scenario`` needs; ``controller_config`` replaces its
    ``controller`` section (another solver or priority, for a benchmark); ``settle_log`` gives
    the path of a CSV (:data:`SETTLE_COLUMNS` + the controller's columns) of every settling
    tick, written and flushed as the settling goes. It is called only once everything is
    built and checked, so that a configuration error leaves no file behind.

    Raises:
        ConfigError: a push body or a task-stack frame the robot does not have (at its YAML line).
        ControllerStopped: the failure policy stopped while settling.
    """
    robot = load_robot(scenario.robot)
    # What `wbc validate` checks with the robot (push bodies, frames at their YAML line, contact
    # parameters, soles apart, the stance's IK and joint ranges): the same function, so that
    # run refuses exactly what validate does.
    stance = check_scenario(scenario, robot)
    plant = build_plant(scenario, robot)
    model = RobotModel(robot)
    config = controller_config if controller_config is not None else scenario.controller
    controller = make_controller(config, model, stance.q[model.actuated_v + 1])
    recorder = None
    if settle_log is not None:
        recorder = Recorder(settle_log(), SETTLE_COLUMNS + controller.extra_columns)

        def record(state: PlantState) -> None:
            forces = state.contacts.normal_force
            recorder.append((state.t, *state.q[:3], *forces, *controller.extra_row()))

        plant.observers.append(record)
    try:
        state = plant.reset(
            stance.q, settle_time=scenario.stance.settle_time, hold=controller.compute
        )
    except ControllerStopped as stop:
        reason = f"while settling (the run's t = 0 is after it): {stop.reason}"
        if recorder is not None:
            reason += f"; {recorder.path} keeps the {recorder.rows} settling rows recorded"
        raise stop.with_reason(reason) from stop
    finally:
        if recorder is not None:
            plant.observers.remove(record)
            recorder.close()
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


def run_scenario(scenario: Scenario, out_dir: Path | OutputFolder | None = None) -> RunSummary:
    """Run ``scenario``; write ``log.csv`` into ``out_dir`` (a fresh ``runs/...`` if None).

    A path is claimed (:meth:`OutputFolder.claim`: empty or absent) before anything is loaded.

    Raises:
        ConfigError: see :func:`prepare_run`; :class:`~wbc.sim.outputs.OutputFolderError` for
            an output folder that cannot be used.
        ControllerStopped: the failure policy stopped while settling (a stop during the run
            ends it with a summary instead).
        SimulationDiverged: MuJoCo diverged.
        RunInterrupted: Ctrl-C; its message says what was kept.
    """
    folder = _output_folder(out_dir, scenario)
    return run_prepared(scenario, prepare_in(scenario, folder), folder)


def prepare_in(scenario: Scenario, folder: OutputFolder) -> PreparedRun:
    """:func:`prepare_run` for a run into ``folder``: its settling logged there
    (:data:`SETTLE_FILE`); on Ctrl-C a :class:`RunInterrupted` saying what was kept, on any
    other error the folder abandoned (its new, empty folders removed).

    Raises:
        RunInterrupted, and what :func:`prepare_run` raises.
    """
    try:
        return prepare_run(scenario, settle_log=lambda: folder.new_path(SETTLE_FILE))
    except KeyboardInterrupt:
        raise RunInterrupted.before_start(folder) from None
    except BaseException:
        folder.abandon()
        raise


class RunInterrupted(KeyboardInterrupt):
    """Ctrl-C ended a run; the message says at which stage and what the output folder keeps.

    Attributes:
        rows: log rows recorded (and flushed) [-].
        ticks: control ticks run [-].
        log_path: the log, or None when none was written.
    """

    def __init__(self, message: str, *, rows: int, ticks: int, log_path: Path | None) -> None:
        super().__init__(message)
        self.message = message
        self.rows = rows
        self.ticks = ticks
        self.log_path = log_path

    def __str__(self) -> str:
        return self.message

    @classmethod
    def before_start(cls, folder: OutputFolder) -> RunInterrupted:
        """Interrupted while loading or settling: no tick of the run recorded; what the
        settling's log keeps, or the folder's fate, said."""
        settle = folder.path / SETTLE_FILE
        if SETTLE_FILE in folder.created and settle.exists():
            folder.finish("interrupted")
            rows = max(0, settle.read_bytes().count(b"\n") - 1)
            return cls(
                "interrupted while settling (before the run's t = 0): no tick of the run was "
                f"recorded; {settle} keeps the {rows} settling rows recorded",
                rows=0,
                ticks=0,
                log_path=None,
            )
        made = folder.made_here
        folder.abandon()
        if made and not folder.path.exists():
            kept = f"the output folder {folder.path} it had created was removed (it was empty)"
        else:
            kept = f"nothing was written into {folder.path}"
        return cls(
            "interrupted while loading the robot or settling (before the run's t = 0): no "
            f"tick was recorded; {kept}",
            rows=0,
            ticks=0,
            log_path=None,
        )


def _measure(plant: MujocoPlant, controller: ScenarioController) -> np.ndarray:
    """This tick's torques: from the measurement, or the controller's answer to its absence."""
    try:
        measurement = plant.measure()
    except WbcError as error:  # a non-finite state: Measurement refuses it
        return controller.handle_measurement_fault(plant.time, error)
    return controller.compute(measurement)  # also updates the model at the measured (q, v)


def run_prepared(
    scenario: Scenario, prepared: PreparedRun, out_dir: Path | OutputFolder | None = None
) -> RunSummary:
    """Run ``scenario`` from ``prepared`` (:func:`prepare_run`'s, possibly adjusted by the
    caller: a test's plant or strategy); write ``log.csv`` into ``out_dir`` (a path is claimed
    now: it must be empty or absent).

    Raises:
        OutputFolderError: ``out_dir`` cannot be used, or holds a file this run would write.
        SimulationDiverged: MuJoCo diverged.
        RunInterrupted: Ctrl-C; the log keeps every row recorded before it.
    """
    robot, plant, model = prepared.robot, prepared.plant, prepared.model
    controller, state = prepared.controller, prepared.state
    folder = _output_folder(out_dir, scenario)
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
    folder.begin(scenario=scenario.name, robot=robot.name, source=str(scenario.source.path))
    log_path = folder.new_path(LOG_FILE)
    polygon_path = folder.new_path(POLYGON_FILE)
    # The setup's objects (models, plant, solver workspaces) move to a generation the collector
    # never scans during the loop: a full collection of them took 38-65 ms inside one tick.
    gc.collect()
    gc.freeze()
    wall0 = time.perf_counter()
    tick = 0
    last_polygon: np.ndarray | None = None  # the last one written
    seen_polygon: np.ndarray | None = None  # the last one compared
    stopped: ControllerStopped | None = None
    nan_tail = (np.nan,) * (len(_COLUMNS_STATE) - 10 + 2 * len(joints))  # contacts and torques
    recorder = Recorder(log_path, columns)
    try:
        with recorder, polygon_path.open("w", buffering=1, encoding="utf-8") as polygons:
            for tick in range(1, ticks + 1):
                t, base = state.t, state.q[:3].copy()
                try:
                    tau = _measure(plant, controller)
                except ControllerStopped as stop:
                    # Nothing is applied: the state at the tick's start, NaN contacts, torques.
                    stopped = stop
                    com, vcom = model.com.copy(), model.vcom.copy()
                    recorder.append((t, *base, *com, *vcom, *nan_tail, *controller.extra_row()))
                    break
                com, vcom, extra = model.com.copy(), model.vcom.copy(), controller.extra_row()
                polygon = controller.support_polygon()
                # The layer keeps its support geometry (the same array) until it is rebuilt:
                # the same array as the tick before was compared then.
                if polygon is not None and polygon is not seen_polygon:
                    seen_polygon = polygon
                    if _polygon_changed(polygon, last_polygon):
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
    except KeyboardInterrupt:
        gc.unfreeze()
        folder.finish("interrupted")
        raise _interrupted(recorder, log_path, tick, ticks, scenario.control.period) from None
    except BaseException:
        gc.unfreeze()
        folder.finish("failed")
        raise
    wall = time.perf_counter() - wall0
    gc.unfreeze()
    folder.finish("finished")
    fall_reason = state.fall_reason
    if stopped is None and fall_reason is None and tick > 0 and not state.contacts.in_contact.any():
        fall_reason = "flight: no sole contact at the end of the run"
    requested = (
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
        fell=fall_reason is not None,
        fall_reason=fall_reason,
        fall_time=state.t if fall_reason is not None else None,
        max_base_drift=max_drift,
        max_com_speed=max_speed,
        impulse_total=_vector(plant.impulse_applied),
        impulse_requested=_vector(requested),
        ticks=tick,
        wall_time=wall,
        log_path=log_path,
        push_windows=tuple((p.start, p.end) for p in scenario.pushes),
        sz_ratio=None if balance is None else balance.layer.params.sz_ratio,
        fallback_counts={} if balance is None else dict(balance.policy.counts),
        stopped=None if stopped is None else str(stopped),
        stop_time=None if stopped is None else stopped.t,
        log_rows=recorder.rows,
        steps=None if balance is None else balance.stepping.steps_taken,
        steps_beyond_reach=0 if balance is None else balance.layer.plans_beyond_reach,
    )


def _vector(x: np.ndarray) -> tuple[float, float, float]:
    return (float(x[0]), float(x[1]), float(x[2]))


def _interrupted(
    recorder: Recorder, log_path: Path, tick: int, ticks: int, period: float
) -> RunInterrupted:
    """What a Ctrl-C during the loop leaves: the rows flushed so far."""
    recorder.close()
    rows, last_t = recorder.rows_on_disk()
    if rows:
        kept = f"{log_path} keeps the {rows} rows recorded (up to t = {last_t:.3f} s)"
    else:
        kept = f"{log_path} holds its header and no row"
    return RunInterrupted(
        f"interrupted at t = {max(tick - 1, 0) * period:.3f} s, in tick {tick} of {ticks}: "
        f"{kept}; the log is flushed row by row",
        rows=rows,
        ticks=max(tick - 1, 0),
        log_path=log_path,
    )
