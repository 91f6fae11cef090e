"""A scenario run with every QP the controller solves recorded (``wbc run --record-qps PATH``).

The recorder itself is :mod:`wbc.qp.recording`; this module gives it the run's context at each
solve: the tick and its time (the plant's clock, which the controller reads through its
measurement), whether a push acts (the scenario's push windows, on the plant's tick grid) and
the balance controller's case and stepping phase of this tick (set before the strategy runs).
The phase label is :func:`phase_of` of those three. QPs solved while the plant settles, before
the run's t = 0, are not recorded.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from wbc.balance.cases import BalanceCase
from wbc.balance.contact_plan import Phase
from wbc.config.scenario import ControllerConfig, PushConfig, Scenario
from wbc.plant.push import Push
from wbc.qp.recording import QpContext, QpRecorder
from wbc.sim.controllers import BalanceRun
from wbc.sim.runner import PreparedRun, RunSummary, prepare_run, run_prepared

__all__ = ["RecordedRun", "RunContext", "phase_of", "record_prepared", "record_scenario"]

_STEP_PHASES = {
    Phase.WEIGHT_SHIFT.value: "weight_shift",
    Phase.SWING.value: "swing",
    Phase.LANDING.value: "landing",
}


def phase_of(case: str, contact_phase: str, push_active: bool) -> str:
    """The phase label of a tick (one of :data:`wbc.qp.recording.PHASES`).

    A stepping phase (weight shift, swing, landing) names the tick whatever else happens, since
    it changes the contact set and so the QP; in double support a push acting gives ``push``,
    else an ICP outside the stability zone (the layer corrects it, or plans a step) gives
    ``correction``, else ``quiet_stance``.

    Args:
        case: the balance case (``inside_sz``, ``outside_sz``, ``outside_sp``), or "".
        contact_phase: the stepping phase (``double_support``, ...), or "".
        push_active: a push acts during the tick.
    """
    step = _STEP_PHASES.get(contact_phase)
    if step is not None:
        return step
    if push_active:
        return "push"
    if case in (BalanceCase.OUTSIDE_SZ.value, BalanceCase.OUTSIDE_SP.value):
        return "correction"
    return "quiet_stance"


class RunContext:
    """The :class:`~wbc.qp.recording.QpContext` of the tick being computed in a prepared run.

    Args:
        scenario: gives the push windows.
        prepared: the run (its plant's clock, its controller's last balance and contacts).
    """

    def __init__(self, scenario: Scenario, prepared: PreparedRun) -> None:
        self.plant = prepared.plant
        self.period = prepared.plant.period
        controller = prepared.controller
        self.balance = controller.controller if isinstance(controller, BalanceRun) else None
        self.windows = [self._window(p) for p in scenario.pushes]

    def _window(self, push: PushConfig) -> tuple[int, int]:
        """First tick and one-past-last tick the push acts on (any fraction of a tick)."""
        point, force = tuple(push.point), tuple(push.force)
        plant_push = Push(push.body, point, force, push.start, push.duration)  # type: ignore[arg-type]
        first, weights = plant_push.tick_weights(self.period)
        return first, first + len(weights)

    def __call__(self) -> QpContext:
        t = self.plant.time
        tick = round(t / self.period)
        push = any(start <= tick < end for start, end in self.windows)
        case = contact_phase = ""
        if self.balance is not None:
            b, c = self.balance.last_balance, self.balance.last_contacts
            case = "" if b is None else b.case.value
            contact_phase = "" if c is None else c.phase.value
        return QpContext(
            tick=tick,
            time=t,
            phase=phase_of(case, contact_phase, push),
            case=case,
            contact_phase=contact_phase,
            push_active=push,
        )


@dataclass(frozen=True)
class RecordedRun:
    """A run's summary and its QP recording.

    Attributes:
        summary: the run's summary (as ``wbc run`` prints it).
        path: the ``.npz`` written.
        problems: number of QPs recorded.
    """

    summary: RunSummary
    path: Path
    problems: int


def record_scenario(
    scenario: Scenario,
    out_dir: Path | None,
    path: Path,
    *,
    every: int = 1,
    controller_config: ControllerConfig | None = None,
) -> RecordedRun:
    """Run ``scenario`` (log in ``out_dir``) and record its QPs to ``path``.

    Args:
        scenario: the scenario.
        out_dir: the run's output folder (None: a fresh ``runs/...``).
        path: the ``.npz`` to write.
        every: record only every ``every``-th tick [-] (1: every QP solved).
        controller_config: replaces the scenario's controller section.

    Raises:
        ConfigError, ControllerStopped, SimulationDiverged: as :func:`wbc.sim.runner.run_scenario`.
        WbcError: the recording cannot be written.
    """
    prepared = prepare_run(scenario, controller_config)
    config = controller_config if controller_config is not None else scenario.controller
    return record_prepared(scenario, prepared, out_dir, path, every=every, config=config)


def record_prepared(
    scenario: Scenario,
    prepared: PreparedRun,
    out_dir: Path | None,
    path: Path,
    *,
    every: int = 1,
    config: ControllerConfig | None = None,
) -> RecordedRun:
    """:func:`record_scenario` from a prepared run (e.g. one a video already watches).

    Args:
        scenario, out_dir, path, every: as :func:`record_scenario`.
        prepared: :func:`~wbc.sim.runner.prepare_run`'s run of ``scenario``.
        config: the controller section the run was prepared with (None: the scenario's).
    """
    config = config if config is not None else scenario.controller
    recorder = QpRecorder(
        context=RunContext(scenario, prepared),
        every=every,
        scenario=scenario.name,
        strategy=str(getattr(config, "strategy", config.type)),
        robot=scenario.robot,
    )
    with recorder:
        summary = run_prepared(scenario, prepared, out_dir)
    recorder.save(path)
    return RecordedRun(summary, path, len(recorder.records))
