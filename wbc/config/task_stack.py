"""Task stacks and constraints of the QP distribution strategies, as frozen records.

The ``balance`` controller section names a distribution strategy; the two QP strategies take a
solver, a task stack and constraints (see :class:`wbc.config.scenario.BalanceControllerConfig`)::

    controller:
      type: balance
      strategy: wbc_qp        # alpha_split | wrench_qp | wbc_qp
      solver: proxqp          # any installed qpsolvers name; "proxsuite" is an alias of "proxqp"
      priority: weighted      # weighted (one QP) | strict (one QP per priority level)
      tasks:
        posture: {weight: 0.1, priority: 2, kp: 50.0, kd: 10.0}
      constraints:
        contact_wrench_cone: {mu: 0.7, n_facets: 4, f_min: 5.0, yaw_moment: true}

Which keys a strategy takes (:data:`STRATEGY_KEYS`):

- ``alpha_split``: none of ``solver``, ``priority``, ``tasks``, ``constraints``;
- ``wrench_qp``: ``solver``; tasks (:class:`WrenchQpTasksConfig`) ``wrench``, ``alpha``,
  ``wrench_regularization``; constraints (:class:`WrenchQpConstraintsConfig`)
  ``contact_wrench_cone``;
- ``wbc_qp``: ``solver``, ``priority``; tasks (:class:`WbcQpTasksConfig`) ``com``, ``cop``,
  ``angular_momentum``, ``base_orientation``, ``posture``, ``foot_contact``, ``swing_foot``,
  ``torque_regularization``, ``wrench_regularization``, ``acceleration_regularization``;
  constraints (:class:`WbcQpConstraintsConfig`) ``contact_wrench_cone``, ``torque_limits``,
  ``joint_acceleration_limits``.

Every section is optional and every task or constraint omitted gets its default record, so
``BalanceControllerConfig(strategy="wbc_qp").tasks`` is the full default stack. A weight of 0
turns a task off. Mistakes are one line naming the file, line, key path and the alternatives::

    tasks/x.yaml:9: controller.tasks.comm: 'comm' is not a task of strategy wbc_qp; allowed
    tasks: com, cop, angular_momentum, ...

How the strategy selects the records: ``tasks`` and ``constraints`` are tagged unions whose tag
is the section's ``strategy``. A pydantic discriminator only sees the value it discriminates, so
:func:`validate_for_strategy` (a wrap validator of the controller section, run after
``strategy`` is validated) publishes the strategy in a :class:`~contextvars.ContextVar` for the
discriminator while the section is validated.

The solver name is checked against ``qpsolvers.available_solvers``. qpsolvers imports numpy,
which the config package otherwise avoids, so it is imported lazily, only when a file names (or
defaults to) a QP strategy. Frames cannot be checked without the robot model: the runner calls
:func:`check_frames` once the robot is loaded.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from contextvars import ContextVar
from types import MappingProxyType
from typing import TYPE_CHECKING, Annotated, Any, Literal, get_args

from annotated_types import Ge, Gt, Le, Lt
from pydantic import Discriminator, Strict, Tag, model_validator

from wbc.config.fields import (
    Bool,
    Name,
    NonNegativeFloat,
    NonNegativeInt,
    PositiveFloat,
    Record,
)
from wbc.config.validation import config_value_error

if TYPE_CHECKING:
    from wbc.config.scenario import Scenario

__all__ = [
    "DEFAULT_SOLVER",
    "QP_STRATEGIES",
    "SOLVER_ALIASES",
    "STRATEGIES",
    "STRATEGY_KEYS",
    "AccelerationRegularizationConfig",
    "AlphaTaskConfig",
    "AngularMomentumTaskConfig",
    "BaseOrientationTaskConfig",
    "ComTaskConfig",
    "ConstraintsConfig",
    "ContactWrenchConeConfig",
    "CopTaskConfig",
    "FootContactTaskConfig",
    "JointAccelerationLimitsConfig",
    "PostureTaskConfig",
    "PriorityMode",
    "Strategy",
    "SwingFootTaskConfig",
    "TaskConfig",
    "TaskStackConfig",
    "TorqueLimitsConfig",
    "TorqueRegularizationConfig",
    "WbcQpConstraintsConfig",
    "WbcQpTasksConfig",
    "WeightedTaskConfig",
    "WrenchQpConstraintsConfig",
    "WrenchQpRegularizationConfig",
    "WrenchQpTasksConfig",
    "WrenchRegularizationConfig",
    "WrenchTrackingTaskConfig",
    "apply_strategy_rules",
    "check_frames",
    "installed_solvers",
    "resolve_solver",
    "validate_for_strategy",
]

Strategy = Literal["alpha_split", "wrench_qp", "wbc_qp"]
"""Distribution strategy of the ``balance`` controller."""

STRATEGIES: tuple[str, ...] = get_args(Strategy)
"""Every strategy name, in the order the documentation lists them."""

QP_STRATEGIES: tuple[str, ...] = ("wrench_qp", "wbc_qp")
"""Strategies that solve a QP (and so take a ``solver``)."""

PriorityMode = Literal["weighted", "strict"]
"""``weighted``: one QP, weighted task sum; ``strict``: one QP per priority level (``wbc_qp``)."""

DEFAULT_SOLVER = "proxqp"
"""QP solver of the QP strategies when the file names none."""

SOLVER_ALIASES: Mapping[str, str] = MappingProxyType({"proxsuite": "proxqp"})
"""Other names of qpsolvers solvers (mirrors :data:`wbc.qp.solve.SOLVER_ALIASES`)."""

STRATEGY_KEYS: Mapping[str, tuple[str, ...]] = MappingProxyType(
    {
        "alpha_split": (),
        "wrench_qp": ("solver", "tasks", "constraints"),
        "wbc_qp": ("solver", "priority", "tasks", "constraints"),
    }
)
"""Keys of the controller section that only some strategies take, by strategy."""

_STRATEGY_ONLY_KEYS = ("solver", "priority", "tasks", "constraints")
_DEFAULTS: Mapping[str, Callable[[], Any]] = MappingProxyType(
    {
        "solver": lambda: DEFAULT_SOLVER,
        "priority": lambda: "weighted",
        "tasks": dict,
        "constraints": dict,
    }
)

_STRATEGY: ContextVar[str | None] = ContextVar("wbc_config_strategy", default=None)


# ---------------------------------------------------------------------------------------------
# Task records


class WeightedTaskConfig(Record):
    """A task of a single QP: a weight only.

    Attributes:
        weight: weight of the task's squared error in the cost [-] (>= 0; 0 turns it off).
    """

    weight: NonNegativeFloat = 1.0


class TaskConfig(WeightedTaskConfig):
    """A task of the ``wbc_qp`` stack: a weight and a priority level.

    Attributes:
        weight: weight of the task's squared error in the cost [-] (>= 0; 0 turns it off).
        priority: priority level, 0 = highest; used when ``priority: strict`` (one QP per level,
            each keeping the optimum of the levels above), ignored when ``weighted``.
    """

    priority: NonNegativeInt = 0


class WrenchTrackingTaskConfig(WeightedTaskConfig):
    """``wrench_qp`` task ``wrench``: the feet's total wrench about the COM tracks W_act (eq. 15).

    Attributes:
        weight: weight of the force rows [-].
        moment_weight: weight of the moment rows relative to the force rows [1/m²]: the force
            moves the ICP, the moment only turns the trunk (``WrenchQp.moment_weight``).
    """

    weight: NonNegativeFloat = 1.0
    moment_weight: NonNegativeFloat = 0.01


class AlphaTaskConfig(WeightedTaskConfig):
    """``wrench_qp`` task ``alpha``: the paper's α (eq. 16) as a soft target on each foot's share
    of the total vertical force.

    Attributes:
        weight: [-].
    """

    weight: NonNegativeFloat = 1.0e-5


class WrenchQpRegularizationConfig(WeightedTaskConfig):
    """``wrench_qp`` task ``wrench_regularization``: wrenches near the paper's α-split (eq. 19).

    Attributes:
        weight: [-].
    """

    weight: NonNegativeFloat = 1.0e-6


class ComTaskConfig(TaskConfig):
    """``wbc_qp`` task ``com``: COM acceleration from the ICP layer (eq. 11 and the height PD).

    The layer gives the reference acceleration, so the task has no gains of its own.

    Attributes:
        weight: [-].
        priority: level.
    """

    weight: NonNegativeFloat = 100.0
    priority: NonNegativeInt = 0


class CopTaskConfig(TaskConfig):
    """``wbc_qp`` task ``cop``: the total ground COP at the layer's desired COP.

    Attributes:
        weight: [-].
        priority: level.
    """

    weight: NonNegativeFloat = 1.0
    priority: NonNegativeInt = 1


class AngularMomentumTaskConfig(TaskConfig):
    r"""``wbc_qp`` task ``angular_momentum``: damp the centroidal angular momentum.

    .. math:: \dot L^{ref} = -k_d L

    Attributes:
        weight: [-].
        priority: level.
        kd: damping gain [1/s].
    """

    weight: NonNegativeFloat = 1.0
    priority: NonNegativeInt = 1
    kd: NonNegativeFloat = 10.0


class BaseOrientationTaskConfig(TaskConfig):
    r"""``wbc_qp`` task ``base_orientation``: keep a frame of the root body upright.

    The reference is upright at the frame's current heading (only tilt is corrected):

    .. math:: \dot\omega^{ref} = k_p\, e_{tilt}(R) - k_d \omega

    Attributes:
        weight: [-].
        priority: level.
        kp: stiffness [1/s²].
        kd: damping [1/s].
        frame: a frame fixed to the robot's root (free-flyer) body; ``None`` = the root body's
            own frame. Checked against the model by :func:`check_frames` once the robot is
            loaded.
    """

    weight: NonNegativeFloat = 10.0
    priority: NonNegativeInt = 1
    kp: NonNegativeFloat = 100.0
    kd: NonNegativeFloat = 20.0
    frame: Name | None = None


class PostureTaskConfig(TaskConfig):
    r"""``wbc_qp`` task ``posture``: joints towards the stance posture.

    .. math:: \ddot q^{ref} = k_p (q_0 - q) - k_d \dot q

    Attributes:
        weight: [-].
        priority: level.
        kp: stiffness [1/s²].
        kd: damping [1/s].
    """

    weight: NonNegativeFloat = 0.1
    priority: NonNegativeInt = 2
    kp: NonNegativeFloat = 50.0
    kd: NonNegativeFloat = 10.0


class FootContactTaskConfig(TaskConfig):
    r"""``wbc_qp`` task ``foot_contact``: a stance foot does not move.

    .. math:: J \dot v + \dot J v = -k_p e - k_d J v

    Attributes:
        weight: [-] (unused when ``hard``).
        priority: level (unused when ``hard``).
        kp: drift correction stiffness [1/s²].
        kd: damping [1/s].
        hard: as an equality constraint instead of a weighted task.
    """

    weight: NonNegativeFloat = 1.0e4
    priority: NonNegativeInt = 0
    kp: NonNegativeFloat = 0.0
    kd: NonNegativeFloat = 20.0
    hard: Bool = True


class SwingFootTaskConfig(TaskConfig):
    """``wbc_qp`` task ``swing_foot``: the swing foot follows the step planner's trajectory.

    Attributes:
        weight: [-].
        priority: level.
        kp: position stiffness [1/s²].
        kd: position damping [1/s].
        kp_rot: orientation stiffness [1/s²].
        kd_rot: orientation damping [1/s].
    """

    weight: NonNegativeFloat = 100.0
    priority: NonNegativeInt = 0
    kp: NonNegativeFloat = 400.0
    kd: NonNegativeFloat = 40.0
    kp_rot: NonNegativeFloat = 400.0
    kd_rot: NonNegativeFloat = 40.0


class TorqueRegularizationConfig(TaskConfig):
    """``wbc_qp`` task ``torque_regularization``: small joint torques.

    Attributes:
        weight: [-].
        priority: level.
    """

    weight: NonNegativeFloat = 1.0e-5
    priority: NonNegativeInt = 2


class WrenchRegularizationConfig(TaskConfig):
    """``wbc_qp`` task ``wrench_regularization``: small contact wrenches.

    Attributes:
        weight: [-].
        priority: level.
    """

    weight: NonNegativeFloat = 1.0e-5
    priority: NonNegativeInt = 2


class AccelerationRegularizationConfig(TaskConfig):
    """``wbc_qp`` task ``acceleration_regularization``: small joint accelerations.

    Attributes:
        weight: [-].
        priority: level.
    """

    weight: NonNegativeFloat = 1.0e-5
    priority: NonNegativeInt = 2


# ---------------------------------------------------------------------------------------------
# Constraint records


class ContactWrenchConeConfig(Record):
    """Each stance foot's contact wrench cone: COP inside the sole, friction pyramid, min force.

    Attributes:
        mu: friction coefficient [-] (> 0).
        n_facets: facets of the linearised friction pyramid (>= 3).
        f_min: minimum normal force of a stance foot [N] (>= 0).
        yaw_moment: bound the yaw moment too (Caron et al.'s wrench cone); ``False`` leaves it
            free (``ContactWrenchCone(yaw="caron" | "none")``).
        cop_margin: the COP rows use each sole shrunk by this much [m] (>= 0).
        min_share: in double support each foot carries at least this fraction of the weight
            (0 <= min_share < 0.5).
    """

    mu: PositiveFloat = 0.7
    n_facets: Annotated[int, Strict(), Ge(3)] = 4
    f_min: NonNegativeFloat = 5.0
    yaw_moment: Bool = True
    cop_margin: NonNegativeFloat = 0.01
    min_share: Annotated[float, Strict(), Ge(0), Lt(0.5)] = 0.05


class TorqueLimitsConfig(Record):
    """Joint torque bounds.

    Attributes:
        enabled: add the bounds.
        scale: fraction of the model's torque limits allowed (0 < scale <= 1).
    """

    enabled: Bool = True
    scale: Annotated[float, Strict(), Gt(0), Le(1)] = 1.0


class JointAccelerationLimitsConfig(Record):
    """Bounds on the actuated joints' accelerations.

    Attributes:
        enabled: add the bounds.
        max: bound on each joint's acceleration magnitude [rad/s²] (> 0).
    """

    enabled: Bool = False
    max: PositiveFloat = 500.0


# ---------------------------------------------------------------------------------------------
# Sections by strategy


def _check_names(data: Any, record: type[Record], strategy: str, kind: str) -> Any:
    """Reject a key that is not a task (constraint) of ``strategy``, listing those that are."""
    if not isinstance(data, dict):
        return data
    allowed = list(record.model_fields)
    sections = _TASK_SECTIONS if kind == "task" else _CONSTRAINT_SECTIONS
    for key in data:
        if key in allowed:
            continue
        owners = [name for name, other in sections.items() if key in other.model_fields]
        if owners:
            message = f"{key!r} is a {kind} of strategy {' and '.join(owners)}, not of {strategy}"
        else:
            message = f"{key!r} is not a {kind} of strategy {strategy}"
        raise config_value_error(
            message, key_path=(key,), allowed=allowed, allowed_label=f"allowed {kind}s"
        )
    return data


class WrenchQpTasksConfig(Record):
    """Tasks of ``strategy: wrench_qp`` (one QP over the feet's contact wrenches).

    Attributes:
        wrench: track W_act about the COM.
        alpha: the paper's α as a soft target on the vertical-force ratio.
        wrench_regularization: small contact wrenches.
    """

    wrench: WrenchTrackingTaskConfig = WrenchTrackingTaskConfig()
    alpha: AlphaTaskConfig = AlphaTaskConfig()
    wrench_regularization: WrenchQpRegularizationConfig = WrenchQpRegularizationConfig()

    @model_validator(mode="before")
    @classmethod
    def _known_tasks(cls, data: Any) -> Any:
        """Name the tasks of this strategy when the file names another one."""
        return _check_names(data, cls, "wrench_qp", "task")


class WbcQpTasksConfig(Record):
    """Task stack of ``strategy: wbc_qp`` (inverse-dynamics QP: accelerations, wrenches, torques).

    Attributes:
        com: COM acceleration from the ICP layer.
        cop: total COP at the desired COP.
        angular_momentum: damp the centroidal angular momentum.
        base_orientation: keep a body upright.
        posture: joints towards the stance posture.
        foot_contact: stance feet do not move.
        swing_foot: swing foot trajectory.
        torque_regularization: small torques.
        wrench_regularization: small contact wrenches.
        acceleration_regularization: small joint accelerations.
    """

    com: ComTaskConfig = ComTaskConfig()
    cop: CopTaskConfig = CopTaskConfig()
    angular_momentum: AngularMomentumTaskConfig = AngularMomentumTaskConfig()
    base_orientation: BaseOrientationTaskConfig = BaseOrientationTaskConfig()
    posture: PostureTaskConfig = PostureTaskConfig()
    foot_contact: FootContactTaskConfig = FootContactTaskConfig()
    swing_foot: SwingFootTaskConfig = SwingFootTaskConfig()
    torque_regularization: TorqueRegularizationConfig = TorqueRegularizationConfig()
    wrench_regularization: WrenchRegularizationConfig = WrenchRegularizationConfig()
    acceleration_regularization: AccelerationRegularizationConfig = (
        AccelerationRegularizationConfig()
    )

    @model_validator(mode="before")
    @classmethod
    def _known_tasks(cls, data: Any) -> Any:
        """Name the tasks of this strategy when the file names another one."""
        return _check_names(data, cls, "wbc_qp", "task")


class WrenchQpConstraintsConfig(Record):
    """Constraints of ``strategy: wrench_qp``.

    Attributes:
        contact_wrench_cone: each stance foot's wrench cone.
    """

    contact_wrench_cone: ContactWrenchConeConfig = ContactWrenchConeConfig()

    @model_validator(mode="before")
    @classmethod
    def _known_constraints(cls, data: Any) -> Any:
        """Name the constraints of this strategy when the file names another one."""
        return _check_names(data, cls, "wrench_qp", "constraint")


class WbcQpConstraintsConfig(Record):
    """Constraints of ``strategy: wbc_qp`` (the floating-base dynamics are always imposed).

    Attributes:
        contact_wrench_cone: each stance foot's wrench cone.
        torque_limits: joint torque bounds.
        joint_acceleration_limits: joint acceleration bounds.
    """

    contact_wrench_cone: ContactWrenchConeConfig = ContactWrenchConeConfig()
    torque_limits: TorqueLimitsConfig = TorqueLimitsConfig()
    joint_acceleration_limits: JointAccelerationLimitsConfig = JointAccelerationLimitsConfig()

    @model_validator(mode="before")
    @classmethod
    def _known_constraints(cls, data: Any) -> Any:
        """Name the constraints of this strategy when the file names another one."""
        return _check_names(data, cls, "wbc_qp", "constraint")


_TASK_SECTIONS: Mapping[str, type[Record]] = MappingProxyType(
    {"wrench_qp": WrenchQpTasksConfig, "wbc_qp": WbcQpTasksConfig}
)
_CONSTRAINT_SECTIONS: Mapping[str, type[Record]] = MappingProxyType(
    {"wrench_qp": WrenchQpConstraintsConfig, "wbc_qp": WbcQpConstraintsConfig}
)


def _strategy_tag(value: Any) -> str | None:
    """Tag of a ``tasks`` / ``constraints`` value: the section's strategy.

    While :func:`validate_for_strategy` runs, the strategy it publishes; otherwise (a record
    validated on its own) the strategy of the record's class.
    """
    strategy = _STRATEGY.get()
    if strategy is not None:
        return strategy
    for sections in (_TASK_SECTIONS, _CONSTRAINT_SECTIONS):
        for name, record in sections.items():
            if isinstance(value, record):
                return name
    return None


TaskStackConfig = Annotated[
    Annotated[WrenchQpTasksConfig, Tag("wrench_qp")] | Annotated[WbcQpTasksConfig, Tag("wbc_qp")],
    Discriminator(_strategy_tag),
]
"""The ``tasks`` section: :class:`WrenchQpTasksConfig` or :class:`WbcQpTasksConfig` by strategy."""

ConstraintsConfig = Annotated[
    Annotated[WrenchQpConstraintsConfig, Tag("wrench_qp")]
    | Annotated[WbcQpConstraintsConfig, Tag("wbc_qp")],
    Discriminator(_strategy_tag),
]
"""The ``constraints`` section, by strategy."""


@contextmanager
def _strategy_scope(strategy: str | None) -> Iterator[None]:
    """Publish ``strategy`` to :func:`_strategy_tag` for the duration of the block."""
    token = _STRATEGY.set(strategy)
    try:
        yield
    finally:
        _STRATEGY.reset(token)


def validate_for_strategy(value: Any, handler: Callable[[Any], Any], strategy: Any) -> Any:
    """Validate a ``tasks`` / ``constraints`` value as the records of ``strategy``.

    For a ``mode="wrap"`` field validator of the controller section: ``handler`` is pydantic's
    validator of the field (a :data:`TaskStackConfig` or :data:`ConstraintsConfig`).

    Args:
        value: the raw value (or a record).
        handler: pydantic's validator of the field.
        strategy: the section's validated strategy (``None`` when it was invalid).

    Returns:
        The validated record (or ``None``).
    """
    with _strategy_scope(strategy if isinstance(strategy, str) else None):
        return handler(value)


def apply_strategy_rules(data: Any) -> Any:
    """Check which strategy-only keys a controller section has, and fill their defaults.

    A key that the section's strategy does not take (``tasks`` under ``alpha_split``,
    ``priority`` under ``wrench_qp``) is an error naming the strategies that take it; a key the
    strategy takes and the file omits (or leaves empty) gets its default (``solver: proxqp``,
    ``priority: weighted``, the default task and constraint records).

    Args:
        data: the raw controller section (a model ``mode="before"`` validator's input).

    Returns:
        The section with the defaults filled in (``data`` itself when it is not a mapping or
        its strategy is not a known name: the field validators report those).

    Raises:
        PydanticCustomError: a key the strategy does not take (see :func:`config_value_error`).
    """
    if not isinstance(data, dict):
        return data
    strategy = data.get("strategy", STRATEGIES[0])
    if not isinstance(strategy, str) or strategy not in STRATEGY_KEYS:
        return data
    used = STRATEGY_KEYS[strategy]
    for key in data:
        if key in _STRATEGY_ONLY_KEYS and key not in used and data[key] is not None:
            users = [name for name in STRATEGIES if key in STRATEGY_KEYS[name]]
            raise config_value_error(
                f"not used by strategy {strategy}",
                key_path=(key,),
                allowed=users,
                allowed_label="used by strategy",
            )
    filled = dict(data)
    for key in used:
        if filled.get(key) is None:
            filled[key] = _DEFAULTS[key]()
    return filled


# ---------------------------------------------------------------------------------------------
# Checks that need more than the file


def installed_solvers() -> tuple[str, ...]:
    """Names of the QP solvers qpsolvers can use here (``qpsolvers.available_solvers``).

    qpsolvers (and with it numpy) is imported here, lazily, and only here in the config package.

    Returns:
        The solver names.

    Raises:
        ImportError: qpsolvers is not installed.
    """
    import qpsolvers  # lazy: qpsolvers imports numpy

    return tuple(str(name) for name in qpsolvers.available_solvers)


def resolve_solver(name: str, available: Sequence[str] | None = None) -> str:
    """The qpsolvers name of a solver named in a file, after aliases.

    Args:
        name: the name as written (``proxqp``, ``proxsuite``, ``osqp``, ...).
        available: solver names to accept instead of :func:`installed_solvers` (tests, tools).

    Returns:
        The canonical name (``"proxsuite"`` -> ``"proxqp"``).

    Raises:
        PydanticCustomError: the solver is not installed (the message lists those that are) or
            qpsolvers cannot be imported.
    """
    if available is None:
        try:
            available = installed_solvers()
        except ImportError:
            raise config_value_error(
                f"cannot check solver {name!r}: qpsolvers is not installed (pip install qpsolvers)"
            ) from None
    canonical = SOLVER_ALIASES.get(name, name)
    if canonical not in available:
        aliases = [
            f"{alias} (alias of {target})"
            for alias, target in SOLVER_ALIASES.items()
            if target in available
        ]
        raise config_value_error(
            f"{name!r} is not an installed QP solver",
            allowed=[*available, *aliases],
            allowed_label="installed solvers",
        )
    return canonical


def check_frames(scenario: Scenario, frame_names: Sequence[str]) -> None:
    """Check the frames a scenario's task stack names against the robot model.

    Call it once the robot is loaded (the runner does). Today one key names a frame:
    ``controller.tasks.base_orientation.frame`` (``wbc_qp``; ``null`` = the root body).

    Args:
        scenario: the loaded scenario.
        frame_names: the frames of the robot model (e.g. Pinocchio's ``model.frames`` names).

    Raises:
        ConfigError: ``file:line: controller.tasks.base_orientation.frame: 'x' is not a frame of
            ROBOT; allowed: ...`` (the frame names).
    """
    tasks = getattr(scenario.controller, "tasks", None)
    if not isinstance(tasks, WbcQpTasksConfig):
        return
    frame = tasks.base_orientation.frame
    if frame is not None and frame not in frame_names:
        raise scenario.source.error(
            ("controller", "tasks", "base_orientation", "frame"),
            f"{frame!r} is not a frame of {scenario.robot} fixed to its root body",
            allowed=frame_names,
        )
