"""The scenario file: which robot, how it stands, how it is controlled, and how it is pushed.

A scenario is a YAML file (``tasks/<name>.yaml``) read by :func:`load_scenario` into a frozen
:class:`Scenario`. All quantities are SI: seconds, metres, newtons. Example::

    robot: exo12
    duration: 3.0             # [s]
    control: {period: 0.001, substeps: 1}
    stance: {layout: side_by_side, width: 0.20}
    controller: {type: joint_pd, kp: 800.0, kd: 40.0}
    pushes:
      - {body: pelvis, force: [100.0, 0.0, 0.0], start: 1.0, duration: 0.15}   # world [N]

The ``balance`` controller (``controller: {type: balance, strategy: ...}``) is
:mod:`wbc.config.strategies`. Names that need the robot model or the installed solvers are
checked against the ``robots`` / ``solvers`` the caller passes (the CLI passes the registry's and
qpsolvers'); frames later, with :func:`check_frames`, once the model is loaded.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Annotated, ClassVar, Literal

from pydantic import Field, ValidationInfo, model_validator

from wbc.config.fields import (
    Bool,
    Float,
    Name,
    NonNegativeFloat,
    PositiveFloat,
    PositiveInt,
    Record,
    Vector3,
    config_value_error,
    expect,
    integer,
    number,
    tagged_union,
)
from wbc.config.file_record import FileRecord
from wbc.config.outcome import FallConfig
from wbc.config.strategies import BalanceControllerConfig, WbcQpConfig
from wbc.config.validation import load_file
from wbc.config.yaml_source import ConfigSource

__all__ = [
    "MAX_CONTROL_PERIOD",
    "MAX_ICP_GAIN_PERIOD",
    "MAX_PHYSICS_STEPS",
    "MAX_RUN_TICKS",
    "MAX_SUBSTEPS",
    "ControlConfig",
    "ControllerConfig",
    "FallConfig",
    "JointPdConfig",
    "LogConfig",
    "PushConfig",
    "Scenario",
    "StanceConfig",
    "check_frames",
    "load_scenario",
]

_TIME_TOLERANCE = 1e-9  # [s] so that start + duration == scenario duration is not rejected

MAX_CONTROL_PERIOD = 0.01
"""Longest control period [s], hence also the longest physics step (``period / substeps``).

Both robots' MuJoCo contacts have the default soft-contact time constant of 0.02 s
(``solref``); MuJoCo needs a physics step of at most half of it and otherwise silently softens
the contact to twice the step (its ``refsafe``), so a longer step simulates another ground. A
torque held over a longer control tick acts open loop over that whole contact transient, and
the paper's ICP feedback (eq. 8, K_ICP = 100 1/s) sampled every Δt behaves as
:math:`e_{k+1} \\approx (1 - K_{ICP}\\,\\Delta t)\\,e_k`, which overshoots beyond
:math:`K_{ICP}\\,\\Delta t = 1`, i.e. Δt = 0.01 s (see :data:`MAX_ICP_GAIN_PERIOD`). A period of
0.3 s was accepted and its integration artefact reported as a fall."""

MAX_ICP_GAIN_PERIOD = 1.0
"""Largest :math:`K_{ICP}\\,\\Delta t` [-] of a balance controller (``controller.icp.k_icp`` times
``control.period``): the sampled ICP error :math:`e_{k+1} \\approx (1 - K_{ICP}\\,\\Delta t)\\,e_k`
changes sign every tick beyond 1 and diverges beyond 2."""

MAX_SUBSTEPS = 100
"""Most physics steps per control tick. At the default 1 ms period that is a 10 µs physics step,
five times finer than anything these contacts need (MuJoCo's 1-2 ms already resolves their
20 ms time constant); each step costs 7-15 µs, so more only slow the run down (``substeps:
1000000000`` ran for ten minutes and ignored Ctrl-C)."""

MAX_RUN_TICKS = 1_000_000
"""Most control ticks of a run, settling included (``(settle_time + duration) / period``). A tick
costs 1.5-4 ms of wall time, so a million is half an hour to an hour; beyond that the duration
or the period is a mistake (``duration: 1e308`` overflowed the tick count)."""

MAX_PHYSICS_STEPS = 10_000_000
"""Most MuJoCo steps of a run, settling included (run ticks times ``substeps``): at 7-15 µs a
step, ten million are a few minutes of physics alone."""


class ControlConfig(Record):
    """Control loop timing.

    Attributes:
        period: control period Δt [s], 0 < Δt <= :data:`MAX_CONTROL_PERIOD` (0.01 s: half the
            robots' 20 ms contact time constant, and K_ICP Δt <= 1 at the paper's gain; see
            there). The physics step ``period / substeps`` is no longer.
        substeps: physics steps per period, 1 to :data:`MAX_SUBSTEPS` (100: a 10 µs physics
            step at 1 kHz, finer than these contacts need).
    """

    period: number(gt=0, le=MAX_CONTROL_PERIOD) = 0.001
    substeps: integer(ge=1, le=MAX_SUBSTEPS) = 1

    @property
    def physics_timestep(self) -> float:
        """Physics timestep ``period / substeps`` [s]."""
        return self.period / self.substeps


class StanceConfig(Record):
    """Where the feet are at the start.

    Attributes:
        layout: ``side_by_side`` (soles level) or ``staggered`` (left sole shifted forward).
        width: lateral distance between the sole centres [m].
        stagger: forward offset of the left sole centre [m]; 0 for ``side_by_side``.
        settle_time: time simulated before t = 0 to let the robot settle [s].
    """

    layout: Literal["side_by_side", "staggered"] = "side_by_side"
    width: PositiveFloat = 0.20
    stagger: Float = 0.0
    settle_time: NonNegativeFloat = 0.5

    @model_validator(mode="after")
    def _check_stagger(self) -> StanceConfig:
        """Reject a forward offset on a side-by-side stance."""
        if self.layout == "side_by_side" and self.stagger != 0.0:
            raise config_value_error(
                f"must be 0 for layout 'side_by_side', got {self.stagger!r}; "
                "use layout: staggered for a forward offset",
                key_path=("stagger",),
            )
        return self


class JointPdConfig(Record):
    r"""Joint-space PD around the initial posture, :math:`\tau = K_p (q_0 - q) - K_d \dot q + g(q)`.

    Attributes:
        kp: [N m/rad]. kd: [N m s/rad]. gravity_compensation: add the model's g(q).
    """

    type: Literal["joint_pd"] = "joint_pd"
    kp: NonNegativeFloat = 800.0
    kd: NonNegativeFloat = 40.0
    gravity_compensation: Bool = True


ControllerConfig = tagged_union(
    "type", {"joint_pd": JointPdConfig, "balance": BalanceControllerConfig}, default="joint_pd"
)
"""The controller section, chosen by its ``type`` key (``joint_pd`` when omitted)."""


class PushConfig(Record):
    """An external force on one body for a time window: ``body``; ``point`` in the body frame
    [m]; ``force`` in the world frame [N]; ``start`` and ``duration`` [s]."""

    body: Name
    point: Vector3 = (0.0, 0.0, 0.0)
    force: Vector3
    start: NonNegativeFloat
    duration: PositiveFloat

    @property
    def end(self) -> float:
        """Time the push ends [s]."""
        return self.start + self.duration


class LogConfig(Record):
    """What the recorder keeps: one row every ``every`` control ticks."""

    every: PositiveInt = 1


class Scenario(FileRecord):
    """A complete scenario file (``name`` defaults to the file stem; ``duration`` [s] after
    settling; every push inside ``[0, duration]``)."""

    kind: ClassVar[str] = "scenario"

    name: Name
    robot: Name
    duration: PositiveFloat
    control: ControlConfig = Field(default_factory=ControlConfig)
    stance: StanceConfig = Field(default_factory=StanceConfig)
    controller: ControllerConfig = JointPdConfig()
    pushes: Annotated[tuple[PushConfig, ...], expect("a list of mappings")] = ()
    fall: FallConfig = Field(default_factory=FallConfig)
    log: LogConfig = Field(default_factory=LogConfig)

    @model_validator(mode="after")
    def _check_ticks(self, info: ValidationInfo) -> Scenario:
        """At least one control tick; at most :data:`MAX_RUN_TICKS` ticks and
        :data:`MAX_PHYSICS_STEPS` physics steps with settling; K_ICP Δt bounded."""
        source = (info.context or {}).get("source")
        written = source.lines if isinstance(source, ConfigSource) else {}
        period, settle = self.control.period, self.stance.settle_time
        substeps = self.control.substeps
        if self.duration < period * (1.0 - 1e-9):
            if ("control", "period") in written:
                message, key = (
                    f"{period:g} s is longer than the scenario's duration {self.duration:g} s: "
                    "no control tick would run",
                    ("control", "period"),
                )
            else:
                message, key = (
                    f"{self.duration:g} s is shorter than one control period "
                    f"(control.period: {period:g} s): no control tick would run",
                    ("duration",),
                )
            raise config_value_error(message, key_path=key)
        ticks = (settle + self.duration) / period
        if ticks > MAX_RUN_TICKS:
            key = ("stance", "settle_time") if settle > self.duration else ("duration",)
            raise config_value_error(
                f"{settle:g} s of settling and {self.duration:g} s of scenario at a {period:g} s "
                f"control period are {ticks:.4g} control ticks; a run takes at most "
                f"{MAX_RUN_TICKS}",
                key_path=key,
            )
        if ticks * substeps > MAX_PHYSICS_STEPS:
            raise config_value_error(
                f"{substeps} physics steps in each of {ticks:.4g} control ticks (duration and "
                f"settling) are {ticks * substeps:.4g} physics steps; a run takes at most "
                f"{MAX_PHYSICS_STEPS}",
                key_path=("control", "substeps"),
            )
        icp = getattr(self.controller, "icp", None)
        if icp is not None and icp.k_icp * period > MAX_ICP_GAIN_PERIOD:
            product = f"is {icp.k_icp * period:.3g} > {MAX_ICP_GAIN_PERIOD:g}: the sampled ICP "
            product += "feedback overshoots every tick"
            if ("control", "period") in written:
                message, key = (
                    f"{period:g} s times controller.icp.k_icp {icp.k_icp:g} 1/s {product}; "
                    f"allowed: control.period <= {MAX_ICP_GAIN_PERIOD / icp.k_icp:g} s for this "
                    "gain",
                    ("control", "period"),
                )
            else:
                message, key = (
                    f"{icp.k_icp:g} 1/s times control.period {period:g} s {product}; allowed: "
                    f"k_icp <= {MAX_ICP_GAIN_PERIOD / period:g} 1/s at this period",
                    ("controller", "icp", "k_icp"),
                )
            raise config_value_error(message, key_path=key)
        return self

    @model_validator(mode="after")
    def _check_pushes(self) -> Scenario:
        """Keep every push window inside ``[0, duration]``."""
        for index, push in enumerate(self.pushes):
            if push.end > self.duration + _TIME_TOLERANCE:
                raise config_value_error(
                    f"push window [{push.start:g}, {push.end:g}] s ends after the scenario "
                    f"duration {self.duration:g} s",
                    key_path=("pushes", index, "start"),
                )
        return self


def load_scenario(
    path: str | Path,
    *,
    robots: Sequence[str] | None = None,
    solvers: Sequence[str] | None = None,
) -> Scenario:
    """Read and validate a scenario file.

    Args:
        path: the YAML file; shown in messages exactly as given.
        robots: robot names to accept (``None``: not checked here).
        solvers: QP solver names to accept (``None``: not checked here).

    Raises:
        ConfigError: one line ``file:line: key.path: problem[; allowed: ...]``.
    """
    return load_file(Scenario, path, robots=robots, solvers=solvers)


def check_frames(scenario: Scenario, frame_names: Sequence[str]) -> None:
    """Check the frame a ``wbc_qp`` stack names (``tasks.base_orientation.frame``) once the
    robot model is loaded.

    Raises:
        ConfigError: ``file:line: controller.tasks.base_orientation.frame: 'x' is not a frame
            of ROBOT fixed to its root body; allowed: ...``.
    """
    controller = scenario.controller
    if not isinstance(controller, WbcQpConfig):
        return
    frame = controller.tasks.base_orientation.frame
    if frame is not None and frame not in frame_names:
        raise scenario.source.error(
            ("controller", "tasks", "base_orientation", "frame"),
            f"{frame!r} is not a frame of {scenario.robot} fixed to its root body",
            allowed=frame_names,
        )
