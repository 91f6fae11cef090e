"""The ``balance`` controller section: one record per distribution strategy, chosen by
``strategy`` (a discriminated union), each with only the keys it uses::

    controller:
      type: balance
      strategy: wbc_qp        # alpha_split | wrench_qp | wbc_qp
      solver: daqp            # QP strategies: an installed qpsolvers name ("proxsuite" = proxqp)
      priority: weighted      # wbc_qp: weighted (one QP) | strict (one QP per priority level)
      formulation: full       # wbc_qp: full (τ a variable) | reduced (τ eliminated, same τ)
      icp: {k_icp: 100.0}     # every strategy: the ICP layer (BalanceParams)
      stepping: {}            # every strategy: SteppingParams
      failure: {}             # every strategy: FailurePolicyParams (retry, hold, safe mode)
      tasks:                  # QP strategies: WrenchQpTasks | WbcQpTasks
        posture: {weight: 0.1, priority: 2, kp: 50.0, kd: 10.0}
      constraints:            # QP strategies: WrenchQpConstraints | WbcQpConstraints
        contact_wrench_cone: {mu: 0.7, n_facets: 4, f_min: 5.0, yaw_moment: true}

A key of another strategy is reported as such (``controller.tasks: not used by strategy
alpha_split; used by strategy: wrench_qp, wbc_qp``). The solver is checked against the solver
names in the validation context (``solvers``) when the caller gives them (the CLI gives the
installed ones); the config layer itself imports no solver.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Literal

from pydantic import Field, ValidationInfo, field_validator
from pydantic_core import PydanticCustomError

from wbc.config.balance import BalanceParams
from wbc.config.constraints import WbcQpConstraints, WrenchQpConstraints
from wbc.config.failure import FailurePolicyParams
from wbc.config.fields import Name, Record, config_value_error, tagged_union
from wbc.config.stepping import SteppingParams
from wbc.config.tasks import WbcQpTasks, WrenchQpTasks

__all__ = [
    "SOLVER_ALIASES",
    "STRATEGIES",
    "AlphaSplitConfig",
    "BalanceControllerConfig",
    "WbcQpConfig",
    "WrenchQpConfig",
    "resolve_solver_name",
]

SOLVER_ALIASES: Mapping[str, str] = {"proxsuite": "proxqp"}
"""Other names of qpsolvers solvers."""


def resolve_solver_name(name: str, available: tuple[str, ...] | None = None) -> str:
    """The qpsolvers name of ``name`` after aliases, checked against ``available`` if given.

    Raises:
        PydanticCustomError: not among ``available`` (the message lists them and the aliases).
    """
    canonical = SOLVER_ALIASES.get(name, name)
    if available is not None and canonical not in available:
        aliases = [f"{a} (alias of {t})" for a, t in SOLVER_ALIASES.items() if t in available]
        raise config_value_error(
            f"{name!r} is not an installed QP solver",
            allowed=[*available, *aliases],
            allowed_label="installed solvers",
        )
    return canonical


_MEMBERS: dict[str, type[Record]] = {}  # strategy name -> record, filled below


class _Strategy(Record):
    """Keys every strategy takes: the ICP layer, stepping and the failure policy."""

    type: Literal["balance"] = "balance"
    icp: BalanceParams = Field(default_factory=BalanceParams)
    stepping: SteppingParams = Field(default_factory=SteppingParams)
    failure: FailurePolicyParams = Field(default_factory=FailurePolicyParams)

    @classmethod
    def unknown_key_error(cls, key: str) -> PydanticCustomError:
        """A key of another strategy is named as such; anything else is an unknown key."""
        users = [name for name, record in _MEMBERS.items() if key in record.model_fields]
        if not users:
            return super().unknown_key_error(key)
        name = cls.model_fields["strategy"].default
        return config_value_error(
            f"not used by strategy {name}",
            key_path=(key,),
            allowed=users,
            allowed_label="used by strategy",
        )

    @field_validator(
        "icp", "stepping", "failure", "tasks", "constraints", mode="before", check_fields=False
    )
    @classmethod
    def _empty_is_default(cls, value: Any) -> Any:
        """An empty section keeps every default."""
        return {} if value is None else value


class AlphaSplitConfig(_Strategy):
    """The paper's distribution: α_i W_act per stance leg (eq. 19) through the legs' Jacobians."""

    strategy: Literal["alpha_split"] = "alpha_split"


class _QpStrategy(_Strategy):
    """A strategy that solves a QP each tick.

    Attributes:
        solver: qpsolvers name of the QP solver (aliases resolved: ``proxsuite`` -> ``proxqp``).
            Default DAQP (a dual active-set method: exact, the same answer every run): on the
            2,668 QPs of ``wbc bench``'s default set it succeeds on 100 % at qpbenchmark's
            default and low accuracy (ProxQP 91.9 %) and its median solve is 138 µs against
            ProxQP's 472 µs; in closed loop the wbc_qp tick is ≈ 25 % shorter with it.
    """

    solver: Name = "daqp"

    @field_validator("solver")
    @classmethod
    def _check_solver(cls, value: str, info: ValidationInfo) -> str:
        """Resolve aliases; check against the context's ``solvers`` when given."""
        available = (info.context or {}).get("solvers")
        return resolve_solver_name(value, None if available is None else tuple(available))


class WrenchQpConfig(_QpStrategy):
    """A 12-variable QP over the two foot wrenches; torques by the inverse-dynamics map."""

    strategy: Literal["wrench_qp"] = "wrench_qp"
    tasks: WrenchQpTasks = Field(default_factory=WrenchQpTasks)
    constraints: WrenchQpConstraints = Field(default_factory=WrenchQpConstraints)


class WbcQpConfig(_QpStrategy):
    """Task-space inverse dynamics over (v̇, τ, w₀, w₁).

    Attributes:
        priority: ``weighted`` (one QP) or ``strict`` (one QP per task priority level).
        formulation: ``full`` (τ a QP variable) or ``reduced`` (τ eliminated through the
            actuated rows of the dynamics: a QP over (v̇, w₀, w₁), the same τ).
    """

    strategy: Literal["wbc_qp"] = "wbc_qp"
    priority: Literal["weighted", "strict"] = "weighted"
    formulation: Literal["full", "reduced"] = "full"
    tasks: WbcQpTasks = Field(default_factory=WbcQpTasks)
    constraints: WbcQpConstraints = Field(default_factory=WbcQpConstraints)


_MEMBERS.update(
    {"alpha_split": AlphaSplitConfig, "wrench_qp": WrenchQpConfig, "wbc_qp": WbcQpConfig}
)
STRATEGIES: tuple[str, ...] = tuple(_MEMBERS)
"""Every strategy name, in the order the documentation lists them."""

BalanceControllerConfig = tagged_union("strategy", _MEMBERS, default="alpha_split")
"""The ``balance`` controller section, by its ``strategy`` (``alpha_split`` when omitted)."""
