"""The campaign file of ``wbc compare``: strategies, push directions, bisection and robustness axes.

A campaign (``tasks/campaigns/<name>.yaml``) runs the same push-recovery experiment with every
listed strategy (and solver) and finds, for each push direction, the largest impulse the robot
survives. Each run starts from a shipped preset scenario (``<presets>/<robot>_<strategy>.yaml``,
``presets`` relative to the campaign file) with its pushes replaced by the campaign's single
push. Example::

    name: default
    robot: exo12
    presets: ..                      # folder of the preset scenarios, from this file's folder
    strategies:
      - {strategy: alpha_split}
      - {strategy: wrench_qp, solver: daqp}
    directions: 16                   # push directions θ_k = 2πk/16 in the ground plane
    push: {body: phantom, point: [0, 0, 0], start: 0.3, duration: 0.1}   # [m], [s]
    recovery: 2.0                    # time after the push to come to rest [s]
    bisection: {tolerance: 0.05, max_runs: 12}
    axes:                            # each value one more capture-region plot
      friction: [0.5, 0.3]

Robustness axes (:class:`Axes`) are swept one at a time around the nominal
:class:`Condition`: the nominal condition, then each value of each axis with the others
nominal. This package describes and runs nothing (:mod:`wbc.campaign` runs it).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Annotated, Any, ClassVar, Literal, TypeVar

from pydantic import Field, ValidationInfo, field_validator, model_validator

from wbc.config.balance import BalanceParams
from wbc.config.fields import (
    Fraction,
    Name,
    NonNegativeFloat,
    NonNegativeInt,
    PositiveFloat,
    PositiveInt,
    Record,
    Vector3,
    config_value_error,
    expect,
    number,
)
from wbc.config.file_record import FileRecord
from wbc.config.stepping import SteppingParams
from wbc.config.strategies import resolve_solver_name
from wbc.config.validation import load_file

__all__ = [
    "STRATEGIES",
    "Axes",
    "BisectionConfig",
    "Campaign",
    "CampaignPush",
    "Condition",
    "OutcomeConfig",
    "PushTiming",
    "StrategyEntry",
    "SweepConfig",
    "TimingConfig",
    "load_campaign",
]

RecordT = TypeVar("RecordT", bound=Record)

STRATEGIES = ("alpha_split", "wrench_qp", "wbc_qp")
"""Distribution strategies a campaign compares (those with a balance layer)."""

_QP_STRATEGIES = ("wrench_qp", "wbc_qp")


class StrategyEntry(Record):
    """One compared controller: a strategy, optionally another solver or preset file.

    Attributes:
        strategy: ``alpha_split``, ``wrench_qp`` or ``wbc_qp``.
        solver: QP solver (qpsolvers name); None keeps the preset's. Not for ``alpha_split``.
        preset: preset scenario file name in the campaign's ``presets`` folder; None:
            ``<robot>_<strategy>.yaml``.
        icp: ICP-layer parameters that replace the preset's (``controller.icp``); only the
            keys written here are replaced, e.g. ``icp: {disturbance: observed}``. None: the
            preset's layer as it is.
        stepping: stepping parameters that replace the preset's (``controller.stepping``),
            the same way, e.g. ``stepping: {adaptation: icp, placement: capture}``.
    """

    strategy: Literal["alpha_split", "wrench_qp", "wbc_qp"]
    solver: Name | None = None
    preset: Name | None = None
    icp: BalanceParams | None = None
    stepping: SteppingParams | None = None

    def icp_updates(self) -> dict[str, Any]:
        """The layer parameters this entry replaces: the keys its ``icp`` spells out, nested
        records (``step_limits``) key by key, as plain data."""
        return _spelled_out(self.icp)

    def stepping_updates(self) -> dict[str, Any]:
        """The stepping parameters this entry replaces, as plain data."""
        return _spelled_out(self.stepping)

    def apply_icp(self, icp: BalanceParams) -> BalanceParams:
        """``icp`` (a preset's layer) with this entry's keys replaced, validated again."""
        return _replaced(icp, self.icp_updates())

    def apply_stepping(self, stepping: SteppingParams) -> SteppingParams:
        """``stepping`` (a preset's) with this entry's keys replaced, validated again."""
        return _replaced(stepping, self.stepping_updates())

    @field_validator("solver")
    @classmethod
    def _check_solver(cls, value: str | None, info: ValidationInfo) -> str | None:
        """Resolve aliases; check against the context's ``solvers`` when given."""
        if value is None:
            return None
        available = (info.context or {}).get("solvers")
        return resolve_solver_name(value, None if available is None else tuple(available))

    @model_validator(mode="after")
    def _solver_needs_qp(self) -> StrategyEntry:
        """``alpha_split`` solves no QP: a solver there is a mistake."""
        if self.solver is not None and self.strategy not in _QP_STRATEGIES:
            raise config_value_error(
                f"strategy {self.strategy} solves no QP",
                key_path=("solver",),
                allowed=_QP_STRATEGIES,
                allowed_label="strategies with a solver",
            )
        return self

    @property
    def label(self) -> str:
        """``wbc_qp`` or ``wbc_qp/daqp`` (with its solver when one is given), then the preset
        file when one is named (``wbc_qp/daqp@tuned.yaml``), then the replaced layer parameters
        (``wbc_qp/daqp+disturbance=observed``)."""
        label = self.strategy if self.solver is None else f"{self.strategy}/{self.solver}"
        if self.preset is not None:
            label += f"@{self.preset}"
        for key, value in _flat(self.icp_updates()):
            label += f"+{key}={value}"
        for key, value in _flat(self.stepping_updates()):
            label += f"+stepping.{key}={value}"
        return label


def _spelled_out(record: Record | None) -> dict[str, Any]:
    """The keys a YAML mapping spelled out for ``record``, nested records key by key."""
    return {} if record is None else record.model_dump(mode="json", exclude_unset=True)


def _replaced(record: RecordT, updates: dict[str, Any]) -> RecordT:
    """``record`` with ``updates`` written over it (nested keys one by one), validated again."""
    if not updates:
        return record
    return type(record).model_validate(_merged(record.model_dump(mode="json"), updates))


def _merged(base: dict[str, Any], updates: dict[str, Any]) -> dict[str, Any]:
    """``base`` with ``updates`` written over it, nested dicts key by key."""
    out = dict(base)
    for key, value in updates.items():
        old = out.get(key)
        out[key] = (
            _merged(old, value) if isinstance(old, dict) and isinstance(value, dict) else value
        )
    return out


def _flat(data: dict[str, Any], prefix: str = "") -> list[tuple[str, Any]]:
    """(dotted key, value) pairs of nested ``data``, in key order."""
    pairs: list[tuple[str, Any]] = []
    for key in sorted(data):
        value = data[key]
        if isinstance(value, dict):
            pairs += _flat(value, f"{prefix}{key}.")
        else:
            pairs.append((f"{prefix}{key}", value))
    return pairs


class CampaignPush(Record):
    """The single push of every run: on ``body`` at ``point`` (body frame [m]), from ``start``
    for ``duration`` [s], horizontal, of constant force :math:`F = J/T\\,(\\cos\\theta,
    \\sin\\theta, 0)` for impulse J [N s] and direction θ."""

    body: Name = "phantom"
    point: Vector3 = (0.0, 0.0, 0.0)
    start: NonNegativeFloat = 0.3
    duration: PositiveFloat = 0.1


PushTiming = Literal["quiet", "correction", "step"]
"""When the bisected push comes: in quiet stance (at the campaign push's ``start``), or at the
first tick of a correction (case 2, the ICP outside the stability zone) or of a step's swing
(the first tick out of double support) that a primer push (:class:`TimingConfig`) caused."""


class TimingConfig(Record):
    """The primer push of the ``push_timing`` axis: what puts the robot into a correction or a
    step before the bisected push arrives.

    The primer is a push on the campaign push's body and point, from its ``start``, for
    ``duration`` [s], horizontal in direction ``direction`` [deg] (0: forward +x, 90: left +y),
    of impulse ``correction`` or ``step`` [N s]. The bisected push then starts at the first
    tick the trigger holds (:data:`PushTiming`); if it has not by ``deadline`` [s] after the
    primer's start, the push starts then (the run's ``push_start`` records when it came).

    The defaults suit exo12's presets (from quiet stance, 0.1 s forward on the phantom): 32 N s
    takes every strategy's ICP out of the stability zone but not out of the support polygon,
    40 N s makes each of them step. (With the presets' ICP disturbance observer the COP answers
    the primer at once, so 28 N s, the value before it, no longer leaves the zone.)
    """

    direction: number(ge=-360.0, le=360.0) = 0.0
    duration: PositiveFloat = 0.1
    correction: PositiveFloat = 32.0
    step: PositiveFloat = 40.0
    deadline: PositiveFloat = 1.0


class BisectionConfig(Record):
    """Search of the largest survived impulse in one direction.

    The bracket starts at ``[0, upper · J_LIP(θ)]`` (J_LIP: the ideal LIP's limit in that
    direction, :mod:`wbc.campaign.lip_limit`) and is halved until
    ``hi - lo <= tolerance · hi``; if the robot survives at the upper end, it doubles.

    Attributes:
        tolerance: relative bracket width at the end (0 < t <= 1).
        upper: first upper end, as a fraction of the LIP limit (> 0).
        max_runs: most runs of one chain.
    """

    tolerance: Fraction = 0.05
    upper: PositiveFloat = 1.0
    max_runs: PositiveInt = 12


class SweepConfig(Record):
    """Search by sweep (``search: sweep``): impulses :math:`J_i = i \\cdot` ``step`` ·
    J_LIP(θ), i = 1, 2, ..., up to ``upper`` · J_LIP(θ), stopped after ``falls`` falls in a
    row (:mod:`wbc.campaign.sweep`). Slower than bisection; it shows whether survival is
    monotonic in the impulse (no stand–fall–stand).

    Attributes:
        step: impulse step, as a fraction of the LIP limit (0 < s <= 1).
        upper: last impulse, as a fraction of the LIP limit (>= step).
        falls: falls in a row that end the sweep (>= 1).
    """

    step: Fraction = 0.05
    upper: PositiveFloat = 1.0
    falls: PositiveInt = 3

    @model_validator(mode="after")
    def _upper_above_step(self) -> SweepConfig:
        """At least one impulse."""
        if self.upper < self.step:
            raise config_value_error(
                f"upper {self.upper:g} is below step {self.step:g}", key_path=("upper",)
            )
        return self


class OutcomeConfig(Record):
    """How a run ends.

    Attributes:
        rest_speed, rest_hold: stood (recovered) once, after the push, the robot is in double
            support with no step planned, the ICP inside the support polygon and the COM's
            horizontal speed below ``rest_speed`` [m/s], for ``rest_hold`` [s] without a break.
        fall_tilt: fell once the base tilts more than this from upright [deg] (besides the
            plant's own fall criteria), so that a run ends before the robot lies on the ground.
        max_iter: iteration limit of every QP solver call (the failure policy's ``max_iter``,
            deterministic, unlike a time limit); None: the preset's.
    """

    rest_speed: PositiveFloat = 0.1
    rest_hold: PositiveFloat = 0.1
    fall_tilt: number(gt=0, le=90) = 45.0
    max_iter: PositiveInt | None = 1000


class Condition(Record):
    """The values of every robustness axis in one run (the defaults: nominal).

    Attributes:
        push_body: body pushed; None: the campaign push's.
        push_start: push start [s]; None: the campaign push's.
        push_duration: push duration [s]; None: the campaign push's.
        push_timing: when the push comes (:data:`PushTiming`): ``quiet`` stance, or at the
            start of a ``correction`` or of a ``step`` caused by the campaign's primer push.
        operator_mass: the controller's model has the operator (phantom) body's mass and
            inertia scaled by this, the plant has the true one (so both mass and COM are off).
        friction: ground friction coefficient μ of the plant's contacts; None: the model's.
        noise_q: standard deviation of the Gaussian noise on the measured joint angles [rad].
        noise_v: ... on the measured joint velocities [rad/s].
        delay: control ticks between the measurement and its use (0 or 1).
        torque_scale: the motors' torque limits scaled by this (plant clamp and, for
            ``wbc_qp``, its torque-limit constraint).
    """

    push_body: Name | None = None
    push_start: NonNegativeFloat | None = None
    push_duration: PositiveFloat | None = None
    push_timing: PushTiming = "quiet"
    operator_mass: PositiveFloat = 1.0
    friction: PositiveFloat | None = None
    noise_q: NonNegativeFloat = 0.0
    noise_v: NonNegativeFloat = 0.0
    delay: NonNegativeInt = 0
    torque_scale: Fraction = 1.0

    @field_validator("delay")
    @classmethod
    def _one_tick_at_most(cls, value: int) -> int:
        """A delay of 0 or 1 tick."""
        if value > 1:
            raise config_value_error(f"expected 0 or 1 tick, got {value}", allowed=(0, 1))
        return value

    def label(self, nominal: Condition) -> str:
        """``nominal``, or the axis values that differ from ``nominal``: ``friction=0.3``."""
        changed = [
            f"{key}={value:g}" if isinstance(value, float) else f"{key}={value}"
            for key, value in self.model_dump().items()
            if value != getattr(nominal, key)
        ]
        return ", ".join(changed) if changed else "nominal"


def _values(item: Any, description: str) -> Any:
    return Annotated[tuple[item, ...], expect(description)]


class Axes(Record):
    """Robustness axes: each a list of :class:`Condition` values swept one at a time."""

    push_body: _values(Name, "a list of body names") = ()
    push_start: _values(NonNegativeFloat, "a list of numbers >= 0") = ()
    push_duration: _values(PositiveFloat, "a list of numbers > 0") = ()
    push_timing: _values(PushTiming, "a list of quiet, correction, step") = ()
    operator_mass: _values(PositiveFloat, "a list of numbers > 0") = ()
    friction: _values(PositiveFloat, "a list of numbers > 0") = ()
    noise_q: _values(NonNegativeFloat, "a list of numbers >= 0") = ()
    noise_v: _values(NonNegativeFloat, "a list of numbers >= 0") = ()
    delay: _values(NonNegativeInt, "a list of 0 or 1") = ()
    torque_scale: _values(Fraction, "a list of numbers > 0 and <= 1") = ()

    @model_validator(mode="after")
    def _check_values(self) -> Axes:
        """Each value must be valid for its :class:`Condition` field."""
        for key in type(self).model_fields:
            for index, value in enumerate(getattr(self, key)):
                try:
                    Condition.model_validate({key: value})
                except ValueError:
                    raise config_value_error(
                        f"{value!r} is not a valid {key}", key_path=(key, index)
                    ) from None
        return self


class Campaign(FileRecord):
    """A complete campaign file (``name`` defaults to the file stem).

    Attributes:
        name: campaign name (its output folder's marker).
        robot: the robot of every preset.
        presets: folder of the preset scenarios, relative to the campaign file.
        strategies: the compared controllers (distinct labels).
        directions: number of push directions, :math:`\\theta_k = 2\\pi k / n` (0: forward,
            +x; π/2: left, +y).
        push: the single push.
        timing: the primer push of the ``push_timing`` axis.
        recovery: time after the push's end the robot has to come to rest [s].
        outcome: how a run ends (stood, fell).
        search: how the largest survived impulse is searched: ``bisection`` (fast, assumes
            survival monotonic in the impulse) or ``sweep`` (a grid: checks it).
        bisection: the bisection's parameters.
        sweep: the sweep's parameters.
        condition: the nominal condition (every axis at its nominal value).
        axes: the robustness axes.
        seed: seed of the measurement noise (each run's own generator is seeded by it and
            the run's configuration hash).
    """

    kind: ClassVar[str] = "campaign"

    name: Name
    robot: Name = "exo12"
    presets: Name = ".."
    strategies: Annotated[tuple[StrategyEntry, ...], expect("a list of mappings")] = Field(
        min_length=1
    )
    directions: PositiveInt = 16
    push: CampaignPush = Field(default_factory=CampaignPush)
    timing: TimingConfig = Field(default_factory=TimingConfig)
    recovery: PositiveFloat = 2.0
    outcome: OutcomeConfig = Field(default_factory=OutcomeConfig)
    search: Literal["bisection", "sweep"] = "bisection"
    bisection: BisectionConfig = Field(default_factory=BisectionConfig)
    sweep: SweepConfig = Field(default_factory=SweepConfig)
    condition: Condition = Field(default_factory=Condition)
    axes: Axes = Field(default_factory=Axes)
    seed: NonNegativeInt = 0

    @property
    def presets_dir(self) -> Path:
        """The preset folder, from the campaign file's folder (the working folder if none)."""
        base = self._source.path.parent if self._source is not None else Path()
        return base / self.presets

    def preset_path(self, entry: StrategyEntry) -> Path:
        """The preset scenario of ``entry``."""
        return self.presets_dir / (entry.preset or f"{self.robot}_{entry.strategy}.yaml")

    def conditions(self) -> tuple[Condition, ...]:
        """The nominal condition, then each axis value with the other axes nominal."""
        out = [self.condition]
        for key in Axes.model_fields:
            for value in getattr(self.axes, key):
                changed = self.condition.model_copy(update={key: value})
                if changed not in out:
                    out.append(changed)
        return tuple(out)

    @model_validator(mode="after")
    def _distinct_labels(self) -> Campaign:
        """Distinct strategy labels."""
        seen: list[str] = []
        for index, entry in enumerate(self.strategies):
            if entry.label in seen:
                raise config_value_error(
                    f"{entry.label} is listed twice", key_path=("strategies", index)
                )
            seen.append(entry.label)
        return self


def load_campaign(
    path: str | Path,
    *,
    robots: Sequence[str] | None = None,
    solvers: Sequence[str] | None = None,
) -> Campaign:
    """Read and validate a campaign file.

    Args:
        path: the YAML file; shown in messages exactly as given.
        robots: robot names to accept (``None``: not checked here).
        solvers: QP solver names to accept (``None``: not checked here).

    Raises:
        ConfigError: one line ``file:line: key.path: problem[; allowed: ...]``.
    """
    return load_file(Campaign, path, robots=robots, solvers=solvers)
