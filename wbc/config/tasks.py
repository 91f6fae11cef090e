r"""Parameters of the QP strategies' tasks, one record per task, and each strategy's stack.

A task record gives the task's weight (0 turns it off), its priority level where the strategy
has levels (``wbc_qp``, ``priority: strict``: 0 first) and its gains; the same record is read
from the YAML stack and handed to the task's constructor by the strategy's builder. A stack
(:class:`WbcQpTasks`, :class:`WrenchQpTasks`) names every task of its strategy; a task left out
of a file keeps its default record.
"""

from __future__ import annotations

from pydantic import Field, model_validator

from wbc.config.fields import (
    Bool,
    Name,
    NonNegativeFloat,
    NonNegativeInt,
    Record,
    Section,
    config_value_error,
)

__all__ = [
    "AccelerationRegularizationParams",
    "AlphaTaskParams",
    "AngularMomentumTaskParams",
    "BaseOrientationTaskParams",
    "ComTaskParams",
    "CopTaskParams",
    "FootContactTaskParams",
    "PostureTaskParams",
    "SwingFootTaskParams",
    "TaskParams",
    "TorqueRegularizationParams",
    "WbcQpTasks",
    "WrenchQpRegularizationParams",
    "WrenchQpTasks",
    "WrenchRegularizationParams",
    "WrenchTaskParams",
]


class TaskParams(Record):
    """A task of the ``wbc_qp`` stack.

    Attributes:
        weight: weight of the task's squared error in the cost [-] (>= 0; 0 turns it off).
        priority: level in a strict hierarchy, 0 = highest (ignored when ``weighted``).
    """

    weight: NonNegativeFloat = 1.0
    priority: NonNegativeInt = 0


class ComTaskParams(TaskParams):
    """``com``: COM acceleration from the ICP layer (eq. 11, height PD); no gains of its own."""

    weight: NonNegativeFloat = 100.0
    priority: NonNegativeInt = 0


class CopTaskParams(TaskParams):
    """``cop``: the total ground COP at the layer's desired COP (eq. 10, projected)."""

    weight: NonNegativeFloat = 1.0
    priority: NonNegativeInt = 1


class AngularMomentumTaskParams(TaskParams):
    r"""``angular_momentum``: :math:`\dot L^{ref} = -k_d L`; ``kd`` [1/s]."""

    weight: NonNegativeFloat = 1.0
    priority: NonNegativeInt = 1
    kd: NonNegativeFloat = 10.0


class BaseOrientationTaskParams(TaskParams):
    r"""``base_orientation``: a root-body frame upright at its heading,
    :math:`\dot\omega^{ref} = k_p e_{tilt}(R) - k_d \omega`.

    Attributes:
        kp: stiffness [1/s²]. kd: damping [1/s].
        frame: a frame fixed to the root body (``None``: the root body's own frame); checked
            against the model once the robot is loaded.
    """

    weight: NonNegativeFloat = 10.0
    priority: NonNegativeInt = 1
    kp: NonNegativeFloat = 100.0
    kd: NonNegativeFloat = 20.0
    frame: Name | None = None


class PostureTaskParams(TaskParams):
    r"""``posture``: :math:`\ddot q^{ref} = k_p (q_0 - q) - k_d \dot q`; kp [1/s²], kd [1/s]."""

    weight: NonNegativeFloat = 0.1
    priority: NonNegativeInt = 2
    kp: NonNegativeFloat = 50.0
    kd: NonNegativeFloat = 10.0


class FootContactTaskParams(TaskParams):
    r"""``foot_contact``: a stance sole stays, :math:`J\dot v + \dot J v = -k_p e - k_d J v`.

    Attributes:
        kp: drift correction stiffness [1/s²] (0 in the presets: 100 fought MuJoCo's compliant
            contact and exo12 fell). kd: damping [1/s].
        hard: an equality constraint instead of a weighted task (weight, priority unused).
    """

    weight: NonNegativeFloat = 1.0e4
    priority: NonNegativeInt = 0
    kp: NonNegativeFloat = 0.0
    kd: NonNegativeFloat = 20.0
    hard: Bool = True


class SwingFootTaskParams(TaskParams):
    """``swing_foot``: the swing sole on the stepping trajectory; position gains kp [1/s²],
    kd [1/s], orientation gains kp_rot [1/s²], kd_rot [1/s]."""

    weight: NonNegativeFloat = 100.0
    priority: NonNegativeInt = 0
    kp: NonNegativeFloat = 400.0
    kd: NonNegativeFloat = 40.0
    kp_rot: NonNegativeFloat = 400.0
    kd_rot: NonNegativeFloat = 40.0


class TorqueRegularizationParams(TaskParams):
    """``torque_regularization``: small joint torques. The regularisation weights (1e-5) keep
    cond(H) near 1e7: at 1e-6 on τ and v̇ OSQP reached its iteration limit on talos_legs."""

    weight: NonNegativeFloat = 1.0e-5
    priority: NonNegativeInt = 2


class WrenchRegularizationParams(TaskParams):
    """``wrench_regularization``: contact wrenches near the α-split of eq. (19)."""

    weight: NonNegativeFloat = 1.0e-5
    priority: NonNegativeInt = 2


class AccelerationRegularizationParams(TaskParams):
    """``acceleration_regularization``: small joint accelerations."""

    weight: NonNegativeFloat = 1.0e-5
    priority: NonNegativeInt = 2


class WrenchTaskParams(Record):
    """``wrench_qp`` ``wrench``: the feet's wrench about the COM tracks W_act (eq. 15).

    Attributes:
        weight: weight of the force rows [-].
        moment_weight: weight of the roll and pitch moment rows relative to the force rows
            [1/m²]: the force moves the ICP, the moment only turns the trunk.
        yaw_weight: weight of the yaw moment row relative to the force rows [1/m²]. The
            Caron yaw rows of a sole shrink as its COP nears an edge,
            :math:`\\tau_{max} = \\mu_c (X + Y) f_z - |Y f_x + \\mu_c m_x|
            - |X f_y + \\mu_c m_y|`, so in single support the QP trades yaw moment against
            COP; above ``moment_weight`` it moves the COP inward rather than let the base yaw
            (``tests/distribution/test_wrench_qp_yaw.py``).
    """

    weight: NonNegativeFloat = 1.0
    moment_weight: NonNegativeFloat = 0.01
    yaw_weight: NonNegativeFloat = 0.01


class AlphaTaskParams(Record):
    """``wrench_qp`` ``alpha``: the paper's α (eq. 16) as a soft target on each foot's share of
    the vertical force; ``weight`` [-]."""

    weight: NonNegativeFloat = 1.0e-5


class WrenchQpRegularizationParams(Record):
    """``wrench_qp`` ``wrench_regularization``: wrenches near the α-split of eq. (19). Small, so
    it only picks among the splits that realise W_act (1e-3 left the COP 8 mm short)."""

    weight: NonNegativeFloat = 1.0e-6


def _no_objective_error(objectives: list[str]) -> Exception:
    """The error of a stack whose objectives all have weight 0."""
    return config_value_error(
        "no active objective: every task that keeps the robot up has weight 0 (the "
        "regularisations alone let it collapse); give one of them a weight > 0",
        allowed=objectives,
        allowed_label="objectives",
    )


class WrenchQpTasks(Section, strategy="wrench_qp", kind="task"):
    """Tasks of ``strategy: wrench_qp`` (one QP over the feet's contact wrenches).

    At least one objective (``wrench`` or ``alpha``) has a weight > 0: with both at 0 the QP
    only keeps the wrenches small and the robot collapses.
    """

    wrench: WrenchTaskParams = Field(default_factory=WrenchTaskParams)
    alpha: AlphaTaskParams = Field(default_factory=AlphaTaskParams)
    wrench_regularization: WrenchQpRegularizationParams = Field(
        default_factory=WrenchQpRegularizationParams
    )

    @model_validator(mode="after")
    def _check_objective(self) -> WrenchQpTasks:
        """Refuse a stack with no active objective."""
        if self.wrench.weight == 0 and self.alpha.weight == 0:
            raise _no_objective_error(["wrench", "alpha"])
        return self


class WbcQpTasks(Section, strategy="wbc_qp", kind="task"):
    """Task stack of ``strategy: wbc_qp`` (inverse dynamics over accelerations, wrenches,
    torques), in the order the builder adds them.

    At least one objective that keeps the robot up has a weight > 0: ``com``, ``cop``,
    ``angular_momentum``, ``base_orientation``, ``posture``, or ``foot_contact`` with
    ``hard: false`` (a hard contact is a constraint, not an objective). The regularisations only
    keep their variables small, and ``swing_foot`` acts during a step only: with every objective
    at 0 the QP lets the robot collapse.
    """

    com: ComTaskParams = Field(default_factory=ComTaskParams)
    cop: CopTaskParams = Field(default_factory=CopTaskParams)
    angular_momentum: AngularMomentumTaskParams = Field(default_factory=AngularMomentumTaskParams)
    base_orientation: BaseOrientationTaskParams = Field(default_factory=BaseOrientationTaskParams)
    posture: PostureTaskParams = Field(default_factory=PostureTaskParams)
    foot_contact: FootContactTaskParams = Field(default_factory=FootContactTaskParams)
    swing_foot: SwingFootTaskParams = Field(default_factory=SwingFootTaskParams)
    torque_regularization: TorqueRegularizationParams = Field(
        default_factory=TorqueRegularizationParams
    )
    wrench_regularization: WrenchRegularizationParams = Field(
        default_factory=WrenchRegularizationParams
    )
    acceleration_regularization: AccelerationRegularizationParams = Field(
        default_factory=AccelerationRegularizationParams
    )

    @model_validator(mode="after")
    def _check_objective(self) -> WbcQpTasks:
        """Refuse a stack with no active objective."""
        tasks = ("com", "cop", "angular_momentum", "base_orientation", "posture")
        active = [name for name in tasks if getattr(self, name).weight > 0]
        if not self.foot_contact.hard and self.foot_contact.weight > 0:
            active.append("foot_contact")
        if not active:
            raise _no_objective_error([*tasks, "foot_contact (hard: false)"])
        return self
