"""Fault campaign: randomised faulted episodes through the runner, and checks that what each
episode reports is what the physics did.

An episode is a shipped balance preset (robot, stance, controller) run for a short time from
its settled stance with random pushes (up to 2.5 times a capture limit, some upward, some
shorter than a physics step), sometimes a foot lifted by an upward force on it, and random
faults of :mod:`wbc.sim.faults`. It goes through :func:`wbc.sim.runner.run_prepared` as a
``wbc run`` would. The result is classified:

* **crash**: the run raised (anything but :class:`~wbc.exceptions.SimulationDiverged`, which is
  its own class, *diverged*), or the worker process died;
* **hang**: the episode took longer than the wall-time bound (the worker is killed);
* **silent reset**: MuJoCo's time did not advance by exactly one period per tick, or MuJoCo
  raised a bad-state warning the run did not report;
* **wrong outcome**: the summary contradicts an independent monitor that reads MuJoCo's raw
  data every tick (base height and rise from ``qpos``, tilt from its quaternion, joints against
  ``jnt_range``, sole loads from ``mj_contactForce``; the impulse from ``xfrc_applied``
  integrated over every physics step through ``mjcb_control``): "standing" while a fall
  criterion holds or held, a fall reported at another tick than the first criterion met or
  for a reason the physics does not show, an impulse reported that differs from the one
  applied (or from the one requested when the run went to its end), a tick or log-row count
  that differs from the ticks run.

Episodes run in worker processes (``spawn``): each settles every preset once, keeps a
snapshot of the settled plant (:meth:`~wbc.plant.mujoco_plant.MujocoPlant.snapshot`) and
restores it for each episode, so an episode costs only its own ticks.
"""

from __future__ import annotations

import contextlib
import math
import multiprocessing as mp
import shutil
import tempfile
import time
import traceback
from collections import deque
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from multiprocessing.connection import Connection, wait
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from wbc.config.outcome import FallConfig
from wbc.config.scenario import PushConfig, Scenario, load_scenario
from wbc.exceptions import SimulationDiverged
from wbc.model.description import SOLE_FRAMES
from wbc.plant.mujoco_plant import MujocoPlant, PlantSnapshot
from wbc.plant.push import Push
from wbc.plant.scene import GROUND_GEOM
from wbc.sim.controllers import BalanceRun
from wbc.sim.faults import Fault, FaultyPlant, SolverFailureInjector
from wbc.sim.runner import PreparedRun, RunSummary, prepare_run, run_prepared

__all__ = [
    "ALL_PRESETS",
    "EXO12_PRESETS",
    "CampaignReport",
    "EpisodeResult",
    "EpisodeSpec",
    "make_episode",
    "run_campaign",
]

ROOT = Path(__file__).resolve().parents[2]
EXO12_PRESETS: tuple[str, ...] = tuple(
    str(ROOT / "tasks" / f"exo12_{s}.yaml") for s in ("alpha_split", "wrench_qp", "wbc_qp")
)
ALL_PRESETS: tuple[str, ...] = EXO12_PRESETS + tuple(
    str(ROOT / "tasks" / f"talos_legs_{s}.yaml") for s in ("alpha_split", "wrench_qp", "wbc_qp")
)
#: Step length used for the capture limit of the push sizes [m].
CAPTURE_STEP = 0.5
#: Push impulses are drawn up to this multiple of the capture limit [-].
PUSH_SCALE_MAX = 2.5
GRAVITY = 9.81  # [m/s²]
#: ``controller.failure.max_iter`` the campaign runs the presets with. With the presets' own
#: (none: ProxQP's 10 000 outer iterations of up to 1 500 inner steps each) a ProxQP call on the
#: QP of a robot hit far beyond its capture limit did not return for minutes (episode 2 of
#: seed 0); at 50 such a call takes 0.5 s and the shipped presets' runs are unchanged (every
#: tick accepted, measured on exo12_wbc_qp). OSQP needs more: its ADMM iterations fail at 100.
SOLVER_MAX_ITER = 50
PROBLEM_CLASSES = ("crash", "hang", "silent_reset", "wrong_outcome")
_IMPULSE_RTOL = 1e-9


@dataclass(frozen=True)
class EpisodeSpec:
    """One episode: a preset, a duration, pushes and faults."""

    index: int
    preset: str
    duration: float
    pushes: tuple[Push, ...]
    faults: tuple[Fault, ...]


@dataclass(frozen=True)
class EpisodeResult:
    """What an episode did, and what the checks found.

    Attributes:
        outcome: ``standing``, ``fell``, ``stopped`` (the failure policy), ``diverged``,
            ``crash`` or ``hang``.
        reason: the fall reason, the stop, or the error.
        problems: ``(class, text)`` for every check that failed (class in
            :data:`PROBLEM_CLASSES`).
        wall_time: the episode's wall-clock time [s] (NaN for a hang).
    """

    index: int
    preset: str
    outcome: str
    reason: str | None
    problems: tuple[tuple[str, str], ...]
    wall_time: float
    ticks: int = 0
    faults: tuple[str, ...] = ()
    impulse_requested: float = 0.0
    impulse_applied: float = 0.0


@dataclass
class CampaignReport:
    """Every episode's result, and the counts."""

    results: list[EpisodeResult] = field(default_factory=list)

    def count(self, problem: str) -> int:
        """Episodes with at least one problem of class ``problem``."""
        return sum(any(c == problem for c, _ in r.problems) for r in self.results)

    def outcomes(self) -> dict[str, int]:
        """Episodes per outcome."""
        counts: dict[str, int] = {}
        for r in self.results:
            counts[r.outcome] = counts.get(r.outcome, 0) + 1
        return counts

    @property
    def clean(self) -> bool:
        """No crash, hang, silent reset or wrong outcome."""
        return all(self.count(p) == 0 for p in PROBLEM_CLASSES)

    def episode_times(self) -> np.ndarray:
        """Wall times of the episodes that finished [s]."""
        return np.array([r.wall_time for r in self.results if math.isfinite(r.wall_time)])


# --- episodes ---------------------------------------------------------------------------------


def make_episode(
    index: int,
    seed: int,
    presets: Sequence[str],
    duration: float,
    prepared: Callable[[str], tuple[PreparedRun, Scenario]],
) -> EpisodeSpec:
    """The ``index``-th random episode of campaign ``seed`` (deterministic).

    Args:
        prepared: the settled run of a preset (for the robot's mass, COM height and bodies).
    """
    rng = np.random.default_rng([seed, index])
    preset = presets[index % len(presets)]
    run, scenario = prepared(preset)
    period = scenario.control.period
    ticks = round(duration / period)
    mass = run.robot.mass
    omega = math.sqrt(GRAVITY / float(run.model.com[2]))
    capture = mass * omega * CAPTURE_STEP  # impulse moving the ICP by one long step [N s]
    push_body = run.robot.description.push_body
    pushes: list[Push] = []
    for _ in range(int(rng.integers(0, 3))):
        length = float(10.0 ** rng.uniform(math.log10(2e-4), math.log10(0.2)))
        length = min(length, 0.5 * duration)
        start = float(rng.uniform(0.02, duration - length))
        size = float(rng.uniform(0.0, PUSH_SCALE_MAX)) * capture
        angle = float(rng.uniform(0.0, 2.0 * math.pi))
        direction = np.array([math.cos(angle), math.sin(angle), 0.0])
        if rng.random() < 0.2:  # upward: flight
            direction = direction * 0.3 + np.array([0.0, 0.0, 1.0])
            direction /= np.linalg.norm(direction)
        force = tuple(float(x) for x in direction * size / length)
        point = tuple(float(x) for x in rng.uniform(-0.05, 0.05, 3))
        pushes.append(Push(push_body, point, force, start, length))  # type: ignore[arg-type]
    if rng.random() < 0.25:  # a foot lifted off the ground by an upward force on it
        plant = run.plant
        foot = int(rng.integers(0, 2))
        sole = mujoco.mj_name2id(plant.model, mujoco.mjtObj.mjOBJ_GEOM, SOLE_FRAMES[foot])
        body = plant.model.body(int(plant.model.geom_bodyid[sole])).name
        length = float(rng.uniform(0.03, 0.15))
        start = float(rng.uniform(0.02, duration - length))
        lift = float(rng.uniform(0.3, 1.0)) * mass * GRAVITY
        pushes.append(Push(body, (0.0, 0.0, 0.0), (0.0, 0.0, lift), start, length))
    faults: list[Fault] = []
    nj = len(run.robot.description.joint_names)
    lengths = {
        "nan_reading": (1, 50),
        "frozen_reading": (5, 200),
        "contact_dropped": (10, 300),
        "torque_dropped": (1, 30),
        "solver_failure": (1, 600),
    }
    for kind, (low, high) in lengths.items():
        if rng.random() < 0.3:
            index_ = int(rng.integers(0, nj if kind == "nan_reading" else 2))
            faults.append(
                Fault(
                    kind,  # type: ignore[arg-type]
                    start=int(rng.integers(0, ticks)),
                    ticks=int(rng.integers(low, high + 1)),
                    index=index_,
                    velocity=bool(rng.random() < 0.3),
                )
            )
    return EpisodeSpec(index, preset, duration, tuple(pushes), tuple(faults))


# --- the independent monitor ------------------------------------------------------------------


class _Monitor:
    """Reads MuJoCo's raw data after every tick; knows the fall criteria, not the detector."""

    def __init__(self, plant: MujocoPlant, fall: FallConfig) -> None:
        m = plant.model
        self.fall = fall
        self.period = plant.period
        self.min_force = plant.min_normal_force
        self.ground = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, GROUND_GEOM)
        self.soles = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, s) for s in SOLE_FRAMES]
        self.base = mujoco.mj_name2id(
            m, mujoco.mjtObj.mjOBJ_BODY, plant.robot.description.base_body
        )
        self.free_qpos = plant.joint_map.mj_free_qpos
        addresses, low, high = [], [], []
        for name in plant.joint_map.joint_names:
            jid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, name)
            if m.jnt_limited[jid]:
                addresses.append(int(m.jnt_qposadr[jid]))
                low.append(m.jnt_range[jid, 0] - fall.joint_range_margin)
                high.append(m.jnt_range[jid, 1] + fall.joint_range_margin)
        self.joint_qpos = np.array(addresses, dtype=np.intp)
        self.low, self.high = np.array(low), np.array(high)
        self.warning_kinds = [
            mujoco.mjtWarning.mjWARN_BADQPOS,
            mujoco.mjtWarning.mjWARN_BADQVEL,
            mujoco.mjtWarning.mjWARN_BADQACC,
        ]
        self._force = np.zeros(6)
        self._rotation = np.zeros(9)

    def reset(self, plant: MujocoPlant) -> None:
        d = plant.data
        self.reference = float(d.qpos[self.free_qpos + 2])
        self.ticks = 0
        self.airborne = 0
        self.first_violation: tuple[int, str] | None = None
        self.time_errors = 0
        self.warnings0 = sum(int(d.warning[k].number) for k in self.warning_kinds)
        self.last: dict[str, Any] = {}

    def after_step(self, plant: MujocoPlant) -> None:
        m, d = plant.model, plant.data
        self.ticks += 1
        if abs(d.time - self.ticks * self.period) > 1e-9 * max(1, self.ticks):
            self.time_errors += 1
        loads = [0.0, 0.0]
        other = False
        for i in range(d.ncon):
            contact = d.contact[i]
            g1, g2 = int(contact.geom1), int(contact.geom2)
            if self.ground not in (g1, g2):
                continue
            geom = g2 if g1 == self.ground else g1
            if geom in self.soles:
                mujoco.mj_contactForce(m, d, i, self._force)
                f_world = contact.frame.reshape(3, 3).T @ self._force[:3]
                sign = 1.0 if g1 == self.ground else -1.0  # the force acts on geom2
                loads[self.soles.index(geom)] += sign * f_world[2]
            elif m.geom_bodyid[geom] != 0:
                other = True
        loaded = any(f > self.min_force for f in loads)
        self.airborne = 0 if loaded else self.airborne + 1
        height = float(d.qpos[self.free_qpos + 2])
        # xmat is of the step's start (mj_step integrates after the kinematics): rotate from
        # the quaternion now in qpos (w, x, y, z), MuJoCo's own conversion
        mujoco.mju_quat2Mat(self._rotation, d.qpos[self.free_qpos + 3 : self.free_qpos + 7])
        tilt = math.acos(max(-1.0, min(1.0, float(self._rotation[8]))))
        q = d.qpos[self.joint_qpos]
        joints_out = bool(((q < self.low) | (q > self.high)).any())
        fall = self.fall
        criteria = {
            "base low": height < fall.min_base_height,
            "other contact": other,
            "flight": height - self.reference > fall.max_base_rise
            or self.airborne * self.period > fall.max_flight_time + 1e-12,
            "tilt": tilt > fall.max_tilt,
            "joint range": joints_out,
        }
        met = [kind for kind, on in criteria.items() if on]
        if met and self.first_violation is None:
            self.first_violation = (self.ticks, met[0])
        self.last = {"criteria": criteria, "loaded": loaded, "height": height, "tilt": tilt}

    def warnings(self, plant: MujocoPlant) -> int:
        return sum(int(plant.data.warning[k].number) for k in self.warning_kinds) - self.warnings0


def _check(
    spec: EpisodeSpec,
    summary: RunSummary,
    monitor: _Monitor,
    measured_impulse: np.ndarray,
    planned_ticks: int,
    log_path: Path,
) -> list[tuple[str, str]]:
    """Every contradiction between the summary and the monitor."""
    problems: list[tuple[str, str]] = []
    wrong = "wrong_outcome"
    if monitor.time_errors:
        problems.append(("silent_reset", f"MuJoCo time jumped on {monitor.time_errors} ticks"))
    first = monitor.first_violation
    last = monitor.last
    ran = summary.ticks if summary.stopped is None else summary.ticks - 1  # a stop applies none
    if monitor.ticks != ran:
        problems.append((wrong, f"{summary.ticks} ticks reported, {monitor.ticks} stepped"))
    with log_path.open("rb") as log:
        rows = sum(1 for _ in log) - 1
    if rows != summary.ticks or rows != summary.log_rows:
        problems.append((wrong, f"{rows} log rows for {summary.ticks} ticks reported"))
    if summary.stopped is not None:
        if first is not None:
            problems.append((wrong, f"stopped, but the robot had fallen at tick {first[0]}"))
    elif summary.fell:
        reason = summary.fall_reason or ""
        kind = reason.split(":", 1)[0]
        if reason == "flight: no sole contact at the end of the run":
            if summary.ticks != planned_ticks or last.get("loaded", True):
                problems.append((wrong, "no sole contact at the end reported, but a sole is"))
        elif first is None:
            problems.append((wrong, f"fell ({reason}) but no fall criterion held"))
        elif first != (summary.ticks, kind) and not (
            first[0] == summary.ticks and last["criteria"].get(kind, False)
        ):
            problems.append((wrong, f"fell at tick {summary.ticks} ({reason}); monitor: {first}"))
    else:
        if summary.ticks != planned_ticks:
            problems.append((wrong, f"standing after {summary.ticks} of {planned_ticks} ticks"))
        if first is not None:
            problems.append((wrong, f"standing, but {first[1]} at tick {first[0]}"))
        if not last.get("loaded", False):
            problems.append((wrong, "standing with no sole loaded at the end"))
    applied = np.asarray(summary.impulse_total)
    scale = max(1.0, float(np.linalg.norm(measured_impulse)))
    if np.linalg.norm(applied - measured_impulse) > _IMPULSE_RTOL * scale:
        problems.append((wrong, f"impulse reported {applied}, applied {measured_impulse}"))
    if summary.ticks == planned_ticks and summary.stopped is None and not summary.fell:
        requested = np.sum([p.impulse_world for p in spec.pushes], axis=0) if spec.pushes else 0
        if np.linalg.norm(measured_impulse - requested) > _IMPULSE_RTOL * scale:
            problems.append((wrong, f"impulse requested {requested}, applied {measured_impulse}"))
    return problems


# --- one worker -------------------------------------------------------------------------------


class EpisodeRunner:
    """Runs episodes in this process: presets settled once, restored for each episode."""

    def __init__(
        self,
        presets: Sequence[str],
        seed: int,
        duration: float,
        solver_max_iter: int | None = None,
    ) -> None:
        self.solver_max_iter = solver_max_iter
        self.presets = tuple(presets)
        self.seed = seed
        self.duration = duration
        self._cache: dict[str, tuple[PreparedRun, Scenario, PlantSnapshot]] = {}
        self._impulse = np.zeros(3)
        for preset in self.presets:
            self._prepared(preset)

    def _meter(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        """``mjcb_control``: called in every physics step, installed only during an episode."""
        self._impulse += data.xfrc_applied[:, :3].sum(axis=0) * model.opt.timestep

    def _prepared(self, preset: str) -> tuple[PreparedRun, Scenario]:
        if preset not in self._cache:
            scenario = load_scenario(preset).model_copy(update={"pushes": ()})
            if self.solver_max_iter is not None:
                config = scenario.controller
                failure = config.failure.model_copy(update={"max_iter": self.solver_max_iter})
                controller = config.model_copy(update={"failure": failure})
                scenario = scenario.model_copy(update={"controller": controller})
            prepared = prepare_run(scenario)
            self._cache[preset] = (prepared, scenario, prepared.plant.snapshot())
        prepared, scenario, _ = self._cache[preset]
        return prepared, scenario

    def spec(self, index: int) -> EpisodeSpec:
        return make_episode(index, self.seed, self.presets, self.duration, self._prepared)

    def run(self, index: int) -> EpisodeResult:
        spec = self.spec(index)
        prepared, base, snapshot = self._cache[spec.preset]
        plant = prepared.plant
        plant.clear_pushes()
        for push in spec.pushes:
            plant.add_push(push)
        state = plant.restore(snapshot)
        controller = prepared.controller
        if not isinstance(controller, BalanceRun):
            raise TypeError(f"{spec.preset}: the campaign runs balance presets only")
        balance = controller.controller
        balance.reset()
        reset_warm = getattr(balance.strategy, "reset_warm_start", None)
        if callable(reset_warm):
            reset_warm()
        monitor = _Monitor(plant, base.fall)
        monitor.reset(plant)
        faulty = FaultyPlant(plant, spec.faults, on_step=monitor.after_step)
        strategy = balance.strategy
        balance.strategy = SolverFailureInjector(strategy, spec.faults, lambda: faulty.tick)
        pushes = tuple(
            PushConfig(
                body=p.body,
                point=p.point_body,
                force=p.force_world,
                start=p.start,
                duration=p.duration,
            )
            for p in spec.pushes
        )
        scenario = base.model_copy(update={"duration": spec.duration, "pushes": pushes})
        planned = round(spec.duration / scenario.control.period)
        run = PreparedRun(prepared.robot, faulty, prepared.model, controller, state)  # type: ignore[arg-type]
        folder = Path(tempfile.mkdtemp(prefix="wbc-fault-"))
        self._impulse[:] = 0.0
        kinds = tuple(f.kind for f in spec.faults)
        requested = (
            float(np.linalg.norm(np.sum([p.impulse_world for p in spec.pushes], axis=0)))
            if spec.pushes
            else 0.0
        )
        t0 = time.perf_counter()
        mujoco.set_mjcb_control(self._meter)  # global: removed again below
        try:
            summary = run_prepared(scenario, run, folder / "run")
        except SimulationDiverged as error:
            return EpisodeResult(
                index,
                spec.preset,
                "diverged",
                str(error),
                (),
                time.perf_counter() - t0,
                monitor.ticks,
                kinds,
                requested,
            )
        except Exception:
            return EpisodeResult(
                index,
                spec.preset,
                "crash",
                traceback.format_exc(),
                (("crash", traceback.format_exc(limit=3)),),
                time.perf_counter() - t0,
                monitor.ticks,
                kinds,
                requested,
            )
        finally:
            mujoco.set_mjcb_control(None)
            wall = time.perf_counter() - t0
            balance.strategy = strategy
        measured = self._impulse.copy()
        try:
            problems = _check(spec, summary, monitor, measured, planned, summary.log_path)
            warnings = monitor.warnings(plant)
            if warnings:
                problems.append(("silent_reset", f"{warnings} MuJoCo bad-state warnings"))
        finally:
            shutil.rmtree(folder, ignore_errors=True)
        if summary.stopped is not None:
            outcome, reason = "stopped", summary.stopped
        elif summary.fell:
            outcome, reason = "fell", summary.fall_reason
        else:
            outcome, reason = "standing", None
        return EpisodeResult(
            index,
            spec.preset,
            outcome,
            reason,
            tuple(problems),
            wall,
            summary.ticks,
            kinds,
            requested,
            float(np.linalg.norm(summary.impulse_total)),
        )


def _worker(
    conn: Connection,
    presets: tuple[str, ...],
    seed: int,
    duration: float,
    solver_max_iter: int | None,
) -> None:
    """A worker process: settle, say ready, then run the episodes it is sent (None: stop)."""
    runner = EpisodeRunner(presets, seed, duration, solver_max_iter)
    conn.send("ready")
    while True:
        try:
            index = conn.recv()
        except EOFError:  # the campaign is gone
            return
        if index is None:
            return
        try:
            result = runner.run(index)
        except Exception:
            text = traceback.format_exc()
            result = EpisodeResult(index, "?", "crash", text, (("crash", text),), math.nan)
        conn.send(result)


@dataclass
class _Slot:
    process: Any
    conn: Connection
    ready: bool = False
    index: int | None = None
    started: float = 0.0


def run_campaign(
    episodes: int,
    *,
    seed: int = 0,
    presets: Sequence[str] = EXO12_PRESETS,
    duration: float = 1.0,
    workers: int = 2,
    solver_max_iter: int | None = SOLVER_MAX_ITER,
    timeout: float = 30.0,
    setup_timeout: float = 600.0,
    progress: Callable[[EpisodeResult], None] | None = None,
) -> CampaignReport:
    """Run ``episodes`` random faulted episodes in ``workers`` processes.

    Args:
        episodes: how many.
        seed: the campaign's seed (episode ``i`` is the same for a seed, whatever the workers).
        presets: balance presets to draw the robots and controllers from (in turn).
        duration: simulated time per episode [s].
        workers: worker processes.
        solver_max_iter: ``controller.failure.max_iter`` given to every preset (None: the
            presets' own, i.e. the solvers' limits; see :data:`SOLVER_MAX_ITER`).
        timeout: wall-time bound of one episode [s]; beyond it the episode is a hang.
        setup_timeout: wall-time bound of a worker's setup (loading, settling) [s].
        progress: called with each result as it arrives.
    """
    ctx = mp.get_context("spawn")
    pending = deque(range(episodes))
    report = CampaignReport()

    def start() -> _Slot:
        parent, child = ctx.Pipe()
        process = ctx.Process(
            target=_worker,
            args=(child, tuple(presets), seed, duration, solver_max_iter),
            daemon=True,
        )
        process.start()
        child.close()
        return _Slot(process, parent, started=time.monotonic())

    def record(result: EpisodeResult) -> None:
        report.results.append(result)
        if progress is not None:
            progress(result)

    slots = [start() for _ in range(max(1, min(workers, episodes)))]
    try:
        while pending or any(s.index is not None for s in slots):
            for slot in slots:
                if slot.ready and slot.index is None and pending:
                    slot.index = pending.popleft()
                    slot.started = time.monotonic()
                    slot.conn.send(slot.index)
            ready = wait([s.conn for s in slots], timeout=0.1)
            now = time.monotonic()
            for i, slot in enumerate(slots):
                if slot.conn in ready:
                    try:
                        message = slot.conn.recv()
                    except (EOFError, OSError):  # the worker died
                        if not slot.ready:
                            raise RuntimeError("a campaign worker died while settling") from None
                        if slot.index is not None:
                            record(
                                EpisodeResult(
                                    slot.index,
                                    "?",
                                    "crash",
                                    "worker died",
                                    (("crash", "worker process died"),),
                                    math.nan,
                                )
                            )
                        slot.process.kill()
                        slots[i] = start()
                        continue
                    if message == "ready":
                        slot.ready = True
                    else:
                        record(message)
                        slot.index = None
                    continue
                bound = timeout if slot.ready else setup_timeout
                if now - slot.started > bound:
                    if slot.index is not None:
                        text = f"no result after {bound:g} s"
                        record(
                            EpisodeResult(
                                slot.index, "?", "hang", text, (("hang", text),), math.nan
                            )
                        )
                    elif not slot.ready:
                        raise RuntimeError(f"a worker did not settle within {bound:g} s")
                    slot.process.kill()
                    slots[i] = start()
            if not pending and all(s.index is None for s in slots):
                break
    finally:
        for slot in slots:
            with contextlib.suppress(OSError, ValueError):
                slot.conn.send(None)
            slot.process.join(timeout=2.0)
            if slot.process.is_alive():
                slot.process.kill()
    report.results.sort(key=lambda r: r.index)
    return report
