"""Strategies by name: a validated ``balance`` controller record → a Strategy object.

``alpha_split`` (the paper), ``wrench_qp`` and ``wbc_qp`` all implement
:class:`~wbc.distribution.strategy.Strategy`; their parameter records
(:mod:`wbc.config.strategies`) are handed over as they are (``wbc_qp`` through its one builder,
:func:`~wbc.distribution.wbc_qp.build_wbc_qp`).
"""

from __future__ import annotations

import numpy as np

from wbc.config.strategies import AlphaSplitConfig, WbcQpConfig, WrenchQpConfig
from wbc.distribution.alpha_split import AlphaSplit
from wbc.distribution.strategy import Strategy
from wbc.distribution.wbc_qp import build_wbc_qp
from wbc.distribution.wrench_qp import WrenchQp
from wbc.exceptions import WbcError
from wbc.model.robot_model import RobotModel

__all__ = ["make_strategy"]


def make_strategy(
    config: AlphaSplitConfig | WrenchQpConfig | WbcQpConfig, model: RobotModel, q_ref: np.ndarray
) -> Strategy:
    """The strategy of a ``balance`` controller record.

    Args:
        config: the validated record (its ``strategy`` selects the class).
        model: the controller's robot model.
        q_ref: standing joint positions (nj,), controller order (the posture reference).

    The failure policy's solver bounds (``config.failure.max_iter`` / ``time_limit``) go to
    every solver call of the QP strategies.
    """
    if isinstance(config, AlphaSplitConfig):
        return AlphaSplit()
    limits = {"max_iter": config.failure.max_iter, "time_limit": config.failure.time_limit}
    if isinstance(config, WrenchQpConfig):
        cone = config.constraints.contact_wrench_cone
        return WrenchQp(model, solver=config.solver, cone=cone, tasks=config.tasks, **limits)
    if isinstance(config, WbcQpConfig):
        return build_wbc_qp(config, model, np.asarray(q_ref, dtype=float), **limits)
    raise WbcError(f"no strategy for {type(config).__name__}")  # pragma: no cover
