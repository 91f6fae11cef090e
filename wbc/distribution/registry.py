"""Strategies by name: the YAML ``controller.strategy`` and its sections → a Strategy object.

``alpha_split`` (the paper), ``wrench_qp`` and ``wbc_qp`` all implement
:class:`~wbc.distribution.strategy.Strategy`; this is the one place that turns the validated
configuration records (:mod:`wbc.config.task_stack`) into them, so the config layer stays free
of numerics and the strategies free of YAML.
"""

from __future__ import annotations

import numpy as np

from wbc.config.scenario import BalanceControllerConfig
from wbc.config.task_stack import (
    ContactWrenchConeConfig,
    WbcQpConstraintsConfig,
    WbcQpTasksConfig,
    WrenchQpConstraintsConfig,
    WrenchQpTasksConfig,
)
from wbc.distribution.alpha_split import AlphaSplit
from wbc.distribution.strategy import Strategy
from wbc.distribution.wbc_qp import TASK_NAMES, TaskSpec, WbcQp
from wbc.distribution.wrench_qp import ConeParams, WrenchQp
from wbc.exceptions import WbcError
from wbc.model.robot_model import RobotModel

__all__ = ["STRATEGY_NAMES", "make_strategy"]

STRATEGY_NAMES = ("alpha_split", "wrench_qp", "wbc_qp")


def _cone(config: ContactWrenchConeConfig) -> ConeParams:
    return ConeParams(
        mu=config.mu,
        n_facets=config.n_facets,
        f_min=config.f_min,
        yaw_moment=config.yaw_moment,
        cop_margin=config.cop_margin,
        min_share=config.min_share,
    )


def _task_specs(tasks: WbcQpTasksConfig) -> dict[str, TaskSpec]:
    specs = {}
    for name in TASK_NAMES:
        record = getattr(tasks, name)
        fields = record.model_dump()
        specs[name] = TaskSpec(
            weight=fields["weight"],
            priority=fields.get("priority", 1),
            kp=fields.get("kp", 0.0),
            kd=fields.get("kd", 0.0),
            kp_rot=fields.get("kp_rot"),
            kd_rot=fields.get("kd_rot"),
            hard=fields.get("hard", False),
            frame=fields.get("frame"),
        )
    return specs


def make_strategy(
    config: BalanceControllerConfig, model: RobotModel, q_ref: np.ndarray
) -> Strategy:
    """The strategy of a ``balance`` controller section.

    Args:
        config: the validated section.
        model: the controller's robot model.
        q_ref: standing joint positions (nj,), controller order (the posture reference).
    """
    if config.strategy == "alpha_split":
        return AlphaSplit()
    if config.strategy == "wrench_qp":
        tasks, constraints = config.tasks, config.constraints
        if not isinstance(tasks, WrenchQpTasksConfig) or not isinstance(
            constraints, WrenchQpConstraintsConfig
        ):  # pragma: no cover - the config layer fills both
            raise WbcError("wrench_qp: tasks/constraints sections missing")
        return WrenchQp(
            model,
            solver=config.solver or "proxqp",
            cone=_cone(constraints.contact_wrench_cone),
            wrench_weight=tasks.wrench.weight,
            moment_weight=tasks.wrench.moment_weight,
            alpha_weight=tasks.alpha.weight,
            regularization=tasks.wrench_regularization.weight,
        )
    if config.strategy == "wbc_qp":
        tasks, constraints = config.tasks, config.constraints
        if not isinstance(tasks, WbcQpTasksConfig) or not isinstance(
            constraints, WbcQpConstraintsConfig
        ):  # pragma: no cover - the config layer fills both
            raise WbcError("wbc_qp: tasks/constraints sections missing")
        torque = constraints.torque_limits
        accel = constraints.joint_acceleration_limits
        return WbcQp(
            model,
            q_ref=np.asarray(q_ref, float),
            solver=config.solver or "proxqp",
            priority=config.priority or "weighted",
            tasks=_task_specs(tasks),
            cone=_cone(constraints.contact_wrench_cone),
            torque_scale=torque.scale if torque.enabled else None,
            joint_acceleration_limit=accel.max if accel.enabled else None,
        )
    raise WbcError(  # pragma: no cover - the config layer validates the name
        f"unknown strategy {config.strategy!r}; strategies: {', '.join(STRATEGY_NAMES)}"
    )
