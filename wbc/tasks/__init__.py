"""Tasks of the whole-body QP: weighted residuals filled in place from the robot model each tick.

Each task owns a fixed-size :class:`~wbc.qp.records.Objective`; tasks on the joint accelerations
share the residual form :math:`J\\dot v + \\dot J v - a^d` (see :mod:`wbc.tasks.base`). Every
task takes its gains and weight as keyword arguments (their defaults live in
:mod:`wbc.config.tasks`), has one reference setter, ``set_reference``, and raises
:class:`~wbc.exceptions.ReferenceNotSet` when updated before it.
"""

from wbc.tasks.angular_momentum import AngularMomentumTask
from wbc.tasks.base import AccelerationTask, Task
from wbc.tasks.base_orientation import BaseOrientationTask
from wbc.tasks.com import ComTask
from wbc.tasks.cop import CopTask
from wbc.tasks.foot_contact import FootContactTask
from wbc.tasks.posture import PostureTask
from wbc.tasks.regularization import (
    AccelerationRegularization,
    TorqueRegularization,
    WrenchRegularization,
)
from wbc.tasks.swing_foot import SwingFootTask

__all__ = [
    "AccelerationRegularization",
    "AccelerationTask",
    "AngularMomentumTask",
    "BaseOrientationTask",
    "ComTask",
    "CopTask",
    "FootContactTask",
    "PostureTask",
    "SwingFootTask",
    "Task",
    "TorqueRegularization",
    "WrenchRegularization",
]
