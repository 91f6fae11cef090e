"""The interface every distribution strategy implements, and what it returns.

A strategy gets the updated :class:`~wbc.model.robot_model.RobotModel`, the layer's
:class:`~wbc.balance.layer.BalanceOutput` (α already adjusted for the step phase) and the
:class:`~wbc.balance.contact_plan.ContactPlan`, and returns joint torques in the controller's order.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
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
        timings: where the strategy's time went [s] (``time.perf_counter``): the QP strategies
            give ``tasks`` (task and constraint updates, references), ``assemble`` (the QP's
            arrays) and ``solve`` (the solver backend's calls), ``wrench_qp`` also ``torques``
            (the wrenches' inverse-dynamics map); empty when a strategy does not report them.
    """

    tau: np.ndarray
    wrench_feet_world: np.ndarray
    alpha: np.ndarray
    timings: Mapping[str, float] = field(default_factory=dict)


class Strategy(Protocol):
    """A distribution strategy."""

    name: str

    def compute(
        self, model: RobotModel, balance: BalanceOutput, contacts: ContactPlan
    ) -> StrategyResult:
        """Joint torques for this tick."""
        ...
