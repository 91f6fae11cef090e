"""Parameters of the QP strategies' constraints, and each strategy's constraint section.

The floating-base dynamics of ``wbc_qp`` are always imposed and take no parameters; the contact
wrench cone's record is :class:`wbc.config.cone.ConeParams`.
"""

from __future__ import annotations

from pydantic import Field

from wbc.config.cone import ConeParams
from wbc.config.fields import Bool, Fraction, PositiveFloat, Record, Section

__all__ = [
    "JointAccelerationLimitsParams",
    "TorqueLimitsParams",
    "WbcQpConstraints",
    "WrenchQpConstraints",
]


class TorqueLimitsParams(Record):
    """Joint torque bounds: ``enabled``; ``scale``, the fraction of the model's limits (0, 1]."""

    enabled: Bool = True
    scale: Fraction = 1.0


class JointAccelerationLimitsParams(Record):
    """Bounds on the actuated joints' accelerations: ``enabled``; ``max`` [rad/s²] (> 0)."""

    enabled: Bool = False
    max: PositiveFloat = 500.0


class WrenchQpConstraints(Section, strategy="wrench_qp", kind="constraint"):
    """Constraints of ``strategy: wrench_qp``."""

    contact_wrench_cone: ConeParams = Field(default_factory=ConeParams)


class WbcQpConstraints(Section, strategy="wbc_qp", kind="constraint"):
    """Constraints of ``strategy: wbc_qp``."""

    contact_wrench_cone: ConeParams = Field(default_factory=ConeParams)
    torque_limits: TorqueLimitsParams = Field(default_factory=TorqueLimitsParams)
    joint_acceleration_limits: JointAccelerationLimitsParams = Field(
        default_factory=JointAccelerationLimitsParams
    )
