"""Controllers a scenario can run, behind one small interface for the runner and its log.

Each one computes torques from a :class:`~wbc.model.measurement.Measurement` (what the plant or a
real robot's driver reports, no simulator type) and names the extra log columns it fills:
``joint_pd`` none; ``balance`` the ICP layer's quantities (ICP, desired ICP and COP, case, α,
stepping phase) and the failure policy's outcome of the tick (``fallback``: accept, retry, hold,
safe, stop; :mod:`wbc.control.failure_policy`). A tick without a valid measurement goes to
``handle_measurement_fault``: the balance controller's failure policy answers it, the joint PD
has none and re-raises.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from wbc.config.scenario import ControllerConfig, JointPdConfig
from wbc.control.balance_controller import BalanceController
from wbc.control.failure_policy import FailurePolicy
from wbc.control.joint_pd import JointPD
from wbc.distribution.registry import make_strategy
from wbc.model.measurement import Measurement
from wbc.model.robot_model import RobotModel

__all__ = ["BALANCE_COLUMNS", "BalanceRun", "ScenarioController", "make_controller"]

BALANCE_COLUMNS = (
    "icp_x",
    "icp_y",
    "icp_d_x",
    "icp_d_y",
    "cop_d_x",
    "cop_d_y",
    "icp_disturbance_x",
    "icp_disturbance_y",
    "case",
    "alpha_0",
    "alpha_1",
    "alpha_law_0",
    "phase",
    "steps",
    "fallback",
)


class ScenarioController(Protocol):
    """What the runner needs from a controller."""

    extra_columns: tuple[str, ...]

    def compute(self, measurement: Measurement) -> np.ndarray:
        """Joint torques (nj,) [N m]; updates the model at the measurement's (q, v)."""
        ...

    def handle_measurement_fault(self, t: float, error: Exception) -> np.ndarray:
        """Joint torques (nj,) [N m] for a tick whose measurement could not be taken (``error``,
        e.g. a non-finite state), or ``error`` raised again."""
        ...

    def extra_row(self) -> tuple[float | str, ...]:
        """Values of ``extra_columns`` for the last :meth:`compute`."""
        ...

    def support_polygon(self) -> np.ndarray | None:
        """Vertices (n, 2) of the current support polygon, if the controller has one."""
        ...


@dataclass
class _JointPdRun:
    controller: JointPD
    extra_columns: tuple[str, ...] = ()

    def compute(self, measurement: Measurement) -> np.ndarray:
        return self.controller.compute(measurement.q, measurement.v)

    def handle_measurement_fault(self, t: float, error: Exception) -> np.ndarray:
        raise error  # no failure policy: the run ends with the measurement's error

    def extra_row(self) -> tuple[float | str, ...]:
        return ()

    def support_polygon(self) -> np.ndarray | None:
        return None


@dataclass
class BalanceRun:
    controller: BalanceController
    extra_columns: tuple[str, ...] = BALANCE_COLUMNS

    def compute(self, measurement: Measurement) -> np.ndarray:
        return self.controller.compute(measurement)

    def handle_measurement_fault(self, t: float, error: Exception) -> np.ndarray:
        return self.controller.handle_measurement_fault(t, error)

    def extra_row(self) -> tuple[float | str, ...]:
        """The layer's values of the last tick that had them (NaN before any), the applied α
        (NaN in safe mode and on a stop: no strategy result applied) and the tick's outcome."""
        b = self.controller.last_balance
        r = self.controller.last_result
        c = self.controller.last_contacts
        outcome = self.controller.last_outcome
        if outcome is None:
            raise RuntimeError("extra_row before compute")
        alpha = (np.nan, np.nan) if r is None else tuple(r.alpha)
        steps = float(self.controller.stepping.steps_taken)
        if b is None or c is None:  # no valid measurement yet
            return (*(np.nan,) * 8, "", *alpha, np.nan, "", steps, outcome.value)
        return (
            *b.icp,
            *b.icp_d,
            *b.cop_d,
            *b.icp_disturbance,
            b.case.value,
            *alpha,
            float(b.alpha[0]),
            c.phase.value,
            steps,
            outcome.value,
        )

    def support_polygon(self) -> np.ndarray | None:
        b = self.controller.last_balance
        return None if b is None else b.sp.vertices


def make_controller(
    config: ControllerConfig, model: RobotModel, q_ref: np.ndarray
) -> ScenarioController:
    """Controller for a scenario's ``controller`` section; ``q_ref`` (nj,) is the stance posture."""
    if isinstance(config, JointPdConfig):
        return _JointPdRun(JointPD(model, q_ref, config.kp, config.kd, config.gravity_compensation))
    strategy = make_strategy(config, model, q_ref)
    policy = FailurePolicy.from_config(config)
    return BalanceRun(
        BalanceController(model, strategy, config.icp, config.stepping, failure=policy)
    )
