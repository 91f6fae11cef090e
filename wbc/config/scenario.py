"""The scenario file: which robot, how it stands, how it is controlled, and how it is pushed.

A scenario is a YAML file (``tasks/<name>.yaml``) read by :func:`load_scenario` into a frozen
:class:`Scenario`. All quantities are SI: seconds, metres, newtons. Example::

    robot: exo12
    duration: 3.0             # [s]
    control: {period: 0.001, substeps: 1}
    stance: {layout: side_by_side, width: 0.20}
    controller: {type: joint_pd, kp: 800.0, kd: 40.0}
    pushes:
      - body: pelvis
        force: [100.0, 0.0, 0.0]   # world frame [N]
        start: 1.0
        duration: 0.15

The ``balance`` controller (``controller: {type: balance, strategy: ...}``) also takes, for its
QP strategies, a solver, a task stack and constraints: :mod:`wbc.config.task_stack`.

Every mistake is reported as one line naming the file, key path and line. Checks that need the
robot model (does ``pushes[0].body`` exist? ``controller.tasks.base_orientation.frame``?) happen
later, through ``scenario.source.error`` (:func:`wbc.config.task_stack.check_frames`).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Annotated, Any, Literal

from annotated_types import Ge, Gt, Le, Lt
from pydantic import (
    Discriminator,
    PrivateAttr,
    Strict,
    Tag,
    ValidationInfo,
    ValidatorFunctionWrapHandler,
    field_validator,
    model_validator,
)

from wbc.config.fields import (
    Bool,
    Float,
    KeyDiscriminator,
    Name,
    NonNegativeFloat,
    PositiveFloat,
    PositiveInt,
    Record,
    Vector3,
)
from wbc.config.task_stack import (
    ConstraintsConfig,
    PriorityMode,
    Strategy,
    TaskStackConfig,
    apply_strategy_rules,
    resolve_solver,
    validate_for_strategy,
)
from wbc.config.validation import config_value_error, validate
from wbc.config.yaml_source import ConfigSource, load_yaml_mapping

__all__ = [
    "FALLBACK_ROBOT_NAMES",
    "BalanceControllerConfig",
    "ControlConfig",
    "ControllerConfig",
    "FallConfig",
    "IcpLayerConfig",
    "JointPdConfig",
    "LogConfig",
    "PushConfig",
    "Scenario",
    "StanceConfig",
    "StepLimitsConfig",
    "SteppingConfig",
    "known_robot_names",
    "load_scenario",
]

FALLBACK_ROBOT_NAMES: tuple[str, ...] = ("exo12", "talos_legs")
"""Robots accepted while the registry (:mod:`wbc.model.registry`) cannot be imported."""

_TIME_TOLERANCE = 1e-9  # [s] so that start + duration == scenario duration is not rejected


def known_robot_names() -> tuple[str, ...]:
    """Names of the robots a scenario may use, from the robot registry.

    The registry is imported lazily, so reading a scenario does not import Pinocchio unless the
    registry needs it; when it cannot be imported, :data:`FALLBACK_ROBOT_NAMES` is used.

    Returns:
        The robot names.
    """
    try:
        from wbc.model.registry import robot_names
    except ImportError:
        return FALLBACK_ROBOT_NAMES
    names = robot_names() if callable(robot_names) else robot_names
    return tuple(str(name) for name in names)


_Record = Record  # base of every scenario section: frozen, unknown keys rejected


class ControlConfig(_Record):
    """Control loop timing.

    Attributes:
        period: control period [s].
        substeps: physics steps per control period; the physics timestep is
            ``period / substeps`` [s].
    """

    period: PositiveFloat = 0.001
    substeps: PositiveInt = 1

    @property
    def physics_timestep(self) -> float:
        """Physics timestep [s]."""
        return self.period / self.substeps


class StanceConfig(_Record):
    """Where the feet are at the start.

    Attributes:
        layout: ``side_by_side`` (soles level) or ``staggered`` (left sole shifted forward).
        width: lateral distance between the sole centres [m].
        stagger: forward offset of the left sole centre relative to the right one [m]; must be 0
            for ``side_by_side``.
        settle_time: time simulated before t = 0 to let the robot settle on the ground [s].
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


class JointPdConfig(_Record):
    r"""Joint-space PD around the initial posture, with optional gravity compensation.

    .. math:: \tau = K_p (q_0 - q) - K_d \dot q + g(q)

    Attributes:
        type: ``joint_pd``.
        kp: proportional gain [N m/rad].
        kd: derivative gain [N m s/rad].
        gravity_compensation: add the model's gravity torques g(q).
    """

    type: Literal["joint_pd"] = "joint_pd"
    kp: NonNegativeFloat = 800.0
    kd: NonNegativeFloat = 40.0
    gravity_compensation: Bool = True


class StepLimitsConfig(_Record):
    """Reachable step box in the support foot's ground frame [m] (``wbc.balance.step_planner``)."""

    max_forward: PositiveFloat = 0.45
    max_backward: NonNegativeFloat = 0.25
    min_width: PositiveFloat = 0.16
    max_width: PositiveFloat = 0.40


class IcpLayerConfig(_Record):
    """Parameters of the paper's ICP layer (defaults: the paper's values where it gives them).

    Attributes mirror :class:`wbc.balance.layer.BalanceParams`: ``k_icp`` [1/s] (paper 100),
    ``t_s`` [s] (paper 1), ``sz_ratio`` (paper 0.7, linear), ``alpha_law``, ``lam`` (< 0),
    ``alpha_blend``, ``cop_margin`` [m], ``trunk_priority``, ``icp_priority_in_step``,
    ``kz`` [1/s²], ``dz`` [1/s], ``leg_extension`` (κ, fraction of the straight leg),
    ``max_lowering`` [m],
    ``k_rot`` [N m/rad], ``d_rot`` [N m s/rad], ``step_limits``.
    """

    k_icp: PositiveFloat = 100.0
    t_s: PositiveFloat = 1.0
    sz_ratio: Annotated[float, Strict(), Gt(0), Le(1)] = 0.7
    alpha_law: Literal["beta_gamma", "geometric"] = "beta_gamma"
    lam: Annotated[float, Strict(), Lt(0)] = -5.0
    alpha_blend: NonNegativeFloat = 0.1
    cop_margin: NonNegativeFloat = 0.01
    trunk_priority: Bool = True
    icp_priority_in_step: Bool = True
    kz: NonNegativeFloat = 100.0
    dz: NonNegativeFloat = 20.0
    leg_extension: Annotated[float, Strict(), Gt(0), Le(1)] = 0.97
    max_lowering: NonNegativeFloat = 0.12
    k_rot: NonNegativeFloat = 800.0
    d_rot: NonNegativeFloat = 80.0
    step_limits: StepLimitsConfig = StepLimitsConfig()


class SteppingConfig(_Record):
    """Stepping phases (see :class:`wbc.control.stepping.SteppingParams`)."""

    shift_time: PositiveFloat = 0.12
    unload_fraction: Annotated[float, Strict(), Gt(0), Lt(1)] = 0.05
    swing_duration: PositiveFloat = 0.35
    swing_height: PositiveFloat = 0.05
    early_touchdown: Annotated[float, Strict(), Ge(0), Le(1)] = 0.7
    touchdown_fraction: Annotated[float, Strict(), Gt(0), Lt(1)] = 0.1
    touchdown_height: PositiveFloat = 0.01
    landing_time: PositiveFloat = 0.3
    landing_speed: PositiveFloat = 0.2


class BalanceControllerConfig(_Record):
    """The paper's balance control: ICP layer, a distribution strategy, stepping.

    ``solver``, ``priority``, ``tasks`` and ``constraints`` belong to the QP strategies (see
    :mod:`wbc.config.task_stack`): a file that gives them to a strategy that does not take them
    is an error, and a QP strategy gets their defaults when the file omits them, so
    ``BalanceControllerConfig(strategy="wbc_qp").tasks`` is the default ``wbc_qp`` stack.

    Attributes:
        type: ``balance``.
        strategy: distribution strategy: ``alpha_split`` (the paper's), ``wrench_qp`` or
            ``wbc_qp``.
        solver: qpsolvers name of the QP solver (aliases resolved: ``proxsuite`` -> ``proxqp``);
            ``"proxqp"`` by default for ``wrench_qp`` / ``wbc_qp``, ``None`` for ``alpha_split``.
        priority: ``weighted`` (one QP) or ``strict`` (one QP per task priority level);
            ``"weighted"`` by default for ``wbc_qp``, ``None`` for the other strategies.
        icp: ICP-layer parameters.
        stepping: stepping parameters.
        tasks: :class:`~wbc.config.task_stack.WrenchQpTasksConfig` (``wrench_qp``),
            :class:`~wbc.config.task_stack.WbcQpTasksConfig` (``wbc_qp``) or ``None``
            (``alpha_split``).
        constraints: :class:`~wbc.config.task_stack.WrenchQpConstraintsConfig`,
            :class:`~wbc.config.task_stack.WbcQpConstraintsConfig` or ``None``, likewise.
    """

    type: Literal["balance"] = "balance"
    strategy: Strategy = "alpha_split"
    solver: Name | None = None
    priority: PriorityMode | None = None
    icp: IcpLayerConfig = IcpLayerConfig()
    stepping: SteppingConfig = SteppingConfig()
    tasks: TaskStackConfig | None = None
    constraints: ConstraintsConfig | None = None

    @model_validator(mode="before")
    @classmethod
    def _strategy_keys(cls, data: Any) -> Any:
        """Reject keys the strategy does not take; fill the defaults of those it takes."""
        return apply_strategy_rules(data)

    @field_validator("solver")
    @classmethod
    def _check_solver(cls, value: str | None, info: ValidationInfo) -> str | None:
        """Accept an installed qpsolvers solver (or the ``solvers`` validation context's)."""
        if value is None:
            return None
        return resolve_solver(value, (info.context or {}).get("solvers"))

    @field_validator("tasks", "constraints", mode="wrap")
    @classmethod
    def _by_strategy(
        cls, value: Any, handler: ValidatorFunctionWrapHandler, info: ValidationInfo
    ) -> Any:
        """Validate the section as the records of the (already validated) strategy."""
        return validate_for_strategy(value, handler, info.data.get("strategy"))


ControllerConfig = Annotated[
    # Each member has a Literal ``type`` field and a Tag of the same name.
    Annotated[JointPdConfig, Tag("joint_pd")] | Annotated[BalanceControllerConfig, Tag("balance")],
    Discriminator(KeyDiscriminator("type", default="joint_pd")),
]
"""The controller section, chosen by its ``type`` key (``joint_pd`` when omitted)."""


class PushConfig(_Record):
    """An external force applied to one body for a time window.

    Attributes:
        body: name of the pushed body (checked against the robot model later).
        point: point of application in the body frame [m].
        force: force in the world frame [N].
        start: time the push starts [s].
        duration: length of the push [s].
    """

    body: Name
    point: Vector3 = (0.0, 0.0, 0.0)
    force: Vector3
    start: NonNegativeFloat
    duration: PositiveFloat

    @property
    def end(self) -> float:
        """Time the push ends [s]."""
        return self.start + self.duration


class FallConfig(_Record):
    """When the robot counts as fallen.

    Attributes:
        min_base_height: a base height below this is a fall [m].
    """

    min_base_height: PositiveFloat = 0.5


class LogConfig(_Record):
    """What the recorder keeps.

    Attributes:
        every: control ticks between recorded rows.
    """

    every: PositiveInt = 1


class Scenario(_Record):
    """A complete scenario file.

    Attributes:
        name: scenario name (the file stem when omitted).
        robot: robot name from the registry.
        duration: simulated time after settling [s].
        control: control loop timing.
        stance: initial foot placement.
        controller: the controller and its gains.
        pushes: external pushes, each inside ``[0, duration]``.
        fall: fall detection.
        log: recording.
    """

    name: Name
    robot: Name
    duration: PositiveFloat
    control: ControlConfig = ControlConfig()
    stance: StanceConfig = StanceConfig()
    controller: ControllerConfig = JointPdConfig()
    pushes: tuple[PushConfig, ...] = ()
    fall: FallConfig = FallConfig()
    log: LogConfig = LogConfig()

    _source: ConfigSource | None = PrivateAttr(default=None)

    @property
    def source(self) -> ConfigSource:
        """The file this scenario was read from, to report later mistakes at their line.

        A scenario built in code has a source named ``<scenario NAME>`` with no lines.
        """
        if self._source is None:
            return ConfigSource(Path(f"<scenario {self.name}>"), {})
        return self._source

    @model_validator(mode="before")
    @classmethod
    def _default_name(cls, data: Any, info: ValidationInfo) -> Any:
        """Use the file stem as the name when the file gives none."""
        source = (info.context or {}).get("source")
        if isinstance(data, dict) and "name" not in data and isinstance(source, ConfigSource):
            return {"name": source.path.stem, **data}
        return data

    @field_validator("robot")
    @classmethod
    def _check_robot(cls, value: str, info: ValidationInfo) -> str:
        """Accept only robots known to the registry (or the ``robots`` validation context)."""
        names = (info.context or {}).get("robots")
        allowed = tuple(names) if names is not None else known_robot_names()
        if value not in allowed:
            raise config_value_error(f"{value!r} is not a robot", allowed=allowed)
        return value

    @model_validator(mode="after")
    def _check_pushes_and_attach_source(self, info: ValidationInfo) -> Scenario:
        """Keep every push window inside ``[0, duration]``; remember the source file."""
        for index, push in enumerate(self.pushes):
            if push.end > self.duration + _TIME_TOLERANCE:
                raise config_value_error(
                    f"push window [{push.start:g}, {push.end:g}] s ends after the scenario "
                    f"duration {self.duration:g} s",
                    key_path=("pushes", index, "start"),
                )
        source = (info.context or {}).get("source")
        if isinstance(source, ConfigSource):
            self._source = source
        return self


def load_scenario(path: str | Path, *, robots: Sequence[str] | None = None) -> Scenario:
    """Read and validate a scenario file.

    Args:
        path: the YAML file; shown in messages exactly as given.
        robots: robot names to accept instead of the registry's (for tests and tools).

    Returns:
        The scenario, with ``scenario.source`` pointing at the file.

    Raises:
        ConfigError: one line ``file:line: key.path: problem[; allowed: ...]`` for a missing or
            malformed file or the first invalid value.
    """
    data, source = load_yaml_mapping(path)
    context = {"robots": tuple(robots)} if robots is not None else None
    return validate(Scenario, data, source, context=context)
