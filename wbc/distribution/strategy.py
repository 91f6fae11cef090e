"""The interface every distribution strategy implements, and what it returns.

A strategy gets the updated :class:`~wbc.model.robot_model.RobotModel`, the layer's
:class:`~wbc.balance.layer.BalanceOutput` (α already adjusted for the step phase) and the
:class:`~wbc.balance.contact_plan.ContactPlan`, and returns joint torques in the controller's order.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from wbc.balance.contact_plan import ContactPlan
from wbc.balance.layer import BalanceOutput
from wbc.model.robot_model import RobotModel

__all__ = ["Strategy", "StrategyResult"]


@dataclass(frozen=True)
class StrategyResult:
    """Output of a strategy.

    Attributes:
        tau: joint torques, controller order (nj,) [N m].
        wrench_feet_world: commanded contact wrench of each foot, (force, moment about the sole
            origin), world axes (2, 6) [N, N m]; zero for a swing foot.
        alpha: the leg shares actually applied (2,).
    """

    tau: np.ndarray
    wrench_feet_world: np.ndarray
    alpha: np.ndarray


class Strategy(Protocol):
    """A distribution strategy."""

    name: str

    def compute(
        self, model: RobotModel, balance: BalanceOutput, contacts: ContactPlan
    ) -> StrategyResult:
        """Joint torques for this tick."""
        ...
