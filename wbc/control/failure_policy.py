"""The failure policy: what the balance controller applies when a tick gives no valid torques.

DESIGN.md §2, last arrow: ``Strategy.compute -> failure policy -> plant.step``. Each tick ends in
one of five outcomes (:class:`Outcome`, the log's ``fallback`` column):

========  ==========================================================================================
accept    the strategy's torques, untouched (every tick where the strategy succeeds)
retry     the first attempt failed; the strategy's warm start was dropped
          (``reset_warm_start()``, if it has one) and the second attempt's torques are applied
hold      no valid torques this tick: the last valid torques again (at most ``hold_ticks`` in a row)
safe      then the safe mode, gravity compensation with joint damping
          :math:`\\tau = g_j(q) - D\\,\\dot q_j` (at most ``safe_mode_ticks`` in a row)
stop      then :class:`~wbc.exceptions.ControllerStopped`: tick, time, phase, priority level
          (when known), the last failure and the YAML key likely at fault
========  ==========================================================================================

A tick *fails* when the strategy raises (any ``Exception``: an
:class:`~wbc.exceptions.InfeasibleProblem`, a :class:`~wbc.exceptions.SolverError`, a NumPy
error), returns a result whose ``solution`` says ``found=False`` (a persistent backend's
:class:`~wbc.qp.solve.Solution`), or returns torques that are not finite or of the wrong shape;
and when there is no valid measurement (:meth:`FailurePolicy.fail`: a non-finite measured state,
an error of the ICP layer). The consecutive failing ticks form an *episode*: hold, then safe,
then stop. The first accepted tick ends it and the counts start again at the next failure. The
hold needs a valid command of this run; without one the episode starts in safe mode. Without a
valid measurement the safe mode uses the last valid configuration and no damping (the velocity
is unknown): :math:`\\tau = g_j(q_{last})`.

Hooks a strategy may offer (looked up by name; none is required):

* ``reset_warm_start()``: forget the warm start (persistent backends: ``backend.reset()``). The
  cold retry happens only when the strategy has it: recomputing a strategy with no state to drop
  would repeat the same failure at twice the cost.
* ``set_solver_limits(*, max_iter, time_limit)``: bound every later solver call
  (:func:`wbc.qp.backends.make_backend`'s ``max_iter`` [-] and ``time_limit`` [s]); called once
  by :meth:`FailurePolicy.attach` when ``controller.failure`` sets either.
* an exception or a solution with a ``level`` attribute: the strict hierarchy's failing priority
  level, reported in the stop status.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from enum import StrEnum
from typing import Any, Literal

import numpy as np
import pinocchio as pin

from wbc.balance.contact_plan import ContactPlan
from wbc.balance.layer import BalanceOutput
from wbc.config.failure import FailurePolicyParams
from wbc.config.strategies import AlphaSplitConfig, WbcQpConfig, WrenchQpConfig
from wbc.distribution.strategy import Strategy, StrategyResult
from wbc.exceptions import ControllerStopped, InfeasibleProblem
from wbc.model.robot_model import RobotModel

__all__ = [
    "OUTCOMES",
    "Failure",
    "FailureKind",
    "FailurePolicy",
    "Outcome",
    "PolicyStep",
    "compute_safe_torque",
    "compute_static_torque",
]

StrategyConfig = AlphaSplitConfig | WrenchQpConfig | WbcQpConfig
FailureKind = Literal["exception", "not_found", "non_finite", "measurement", "balance"]

_MAX_STATUS_CHARS = 240
#: words of a solver status that ran out of iterations (ProxQP, OSQP, DAQP, ...) or of time
_ITERATION_LIMIT_WORDS = ("max_iter", "maximum iterations", "iteration limit", "iter_limit")
_TIME_LIMIT_WORDS = ("time_limit", "time limit")


class Outcome(StrEnum):
    """What one tick applied (logged by name in the ``fallback`` column)."""

    ACCEPT = "accept"
    RETRY = "retry"
    HOLD = "hold"
    SAFE = "safe"
    STOP = "stop"


OUTCOMES: tuple[str, ...] = tuple(o.value for o in Outcome)
"""Every outcome's name, in escalation order."""


@dataclass(frozen=True)
class Failure:
    """Why a tick's torques were not the strategy's.

    Attributes:
        kind: ``exception`` (the strategy raised), ``not_found`` (its solution says so),
            ``non_finite`` (its torques), ``measurement`` (no valid measured state) or
            ``balance`` (the ICP layer or the stepping logic raised).
        status: the solver's status or the exception's text, one line.
        level: the failing priority level of a strict hierarchy, None when not known.
        error: the exception, if one was raised.
    """

    kind: FailureKind
    status: str
    level: int | None = None
    error: BaseException | None = None


@dataclass(frozen=True)
class PolicyStep:
    """One tick's decision.

    Attributes:
        outcome: accept, retry, hold or safe (a stop raises instead).
        tau: joint torques to apply (nj,) [N m], finite.
        result: the strategy result the torques come from (the held one on a hold), None in
            safe mode.
        failure: on a hold or safe tick, why the strategy's torques were not used; on a
            retry, why the first attempt failed; None on accept.
    """

    outcome: Outcome
    tau: np.ndarray
    result: StrategyResult | None
    failure: Failure | None = None


def compute_safe_torque(
    model: RobotModel,
    q: np.ndarray,
    v: np.ndarray | None,
    damping: float,
    data: pin.Data | None = None,
) -> np.ndarray:
    """Safe-mode torques: gravity compensation with joint damping, controller order (nj,) [N m].

    .. math:: \\tau = g_j(q) - D\\,\\dot q_j

    with :math:`g_j` the actuated rows of the generalized gravity of the controller's model.

    Args:
        model: the controller's model.
        q: configuration, Pinocchio conventions (nq,).
        v: generalized velocity (nv,) [m/s, rad/s]; None: no damping (unknown velocity).
        damping: D [N m s/rad].
        data: a Pinocchio data of ``model.model`` to compute in; None: the model's own (which
            :meth:`~wbc.model.robot_model.RobotModel.gravity` uses).
    """
    tau = _gravity(model, q, data)[model.actuated_v]
    if v is not None and damping > 0.0:
        tau -= damping * np.asarray(v)[model.actuated_v]
    return tau


def compute_static_torque(
    model: RobotModel,
    force_world: np.ndarray,
    alpha: np.ndarray,
    stance: tuple[bool, ...],
    data: pin.Data | None = None,
) -> np.ndarray:
    """Quasi-static joint torques (nj,) [N m] that carry ``force_world`` on the stance soles.

    .. math:: \\tau_s = g_j(q) - \\sum_{i\\ \\text{stance}} J_{i,j}^T
       \\begin{bmatrix} \\alpha_i f \\\\ 0 \\end{bmatrix}

    (the force shared by α, applied at each sole origin; the model at this tick's state). A
    rough measure of what any distribution needs, used to name the torque limits as the likely
    fault of an infeasible QP.

    Args:
        model: the updated model.
        force_world: total ground force to carry, world axes (3,) [N] (the layer's
            :math:`F_{act}`).
        alpha: leg shares (n_feet,).
        stance: stance flag per foot.
        data: as for :func:`compute_safe_torque`.
    """
    g = _gravity(model, model.q, data)
    wrenches = np.zeros((len(stance), 6))  # (n_feet, 6)
    for i, on in enumerate(stance):
        if on:
            wrenches[i, :3] = alpha[i] * force_world
    generalized = np.einsum("kij,ki->j", model.J_soles, wrenches)  # Σ J_iᵀ w_i (nv,)
    return (g - generalized)[model.actuated_v]


def _gravity(model: RobotModel, q: np.ndarray, data: pin.Data | None) -> np.ndarray:
    """:math:`g(q)` (nv,), in ``data`` when given (else the model's own data)."""
    if data is None:
        return model.gravity(q)
    return pin.computeGeneralizedGravity(model.model, data, q).copy()


def _one_line(text: str) -> str:
    line = " ".join(text.split())
    return line if len(line) <= _MAX_STATUS_CHARS else line[: _MAX_STATUS_CHARS - 3] + "..."


def _describe(error: BaseException) -> str:
    """``InfeasibleProblem: QP (...) not solved by proxqp: ...``, on one line."""
    return _one_line(f"{type(error).__name__}: {error}")


def _level_of(item: object) -> int | None:
    level = getattr(item, "level", None)
    return level if isinstance(level, int) and not isinstance(level, bool) else None


class FailurePolicy:
    """accept → retry cold → hold → safe mode → stop (see the module docstring).

    Args:
        params: the ``controller.failure`` record (defaults when None).
        config: the strategy's record, to name the YAML key likely at fault; None: keys are
            named without it.

    Attributes:
        params: the record.
        counts: ticks per outcome since the last :meth:`reset` (every name of :data:`OUTCOMES`).
        last_outcome: the last tick's outcome, None before the first.
        last_failure: the last failure, None before the first.
        tick: ticks since the last :meth:`reset`.
        limits_applied: the strategy took ``max_iter``/``time_limit`` (its
            ``set_solver_limits``); None when neither is set.
    """

    def __init__(
        self, params: FailurePolicyParams | None = None, *, config: StrategyConfig | None = None
    ) -> None:
        self.params = params if params is not None else FailurePolicyParams()
        self.config = config
        self.limits_applied: bool | None = None
        self.counts: dict[str, int] = {}
        # g(q) is computed in a data of its own: the model's data stays as the update left it
        # for a cold retry of the strategy in the same tick.
        self._data: tuple[pin.Model, pin.Data] | None = None
        self.reset()

    @classmethod
    def from_config(cls, config: StrategyConfig) -> FailurePolicy:
        """The policy of a ``balance`` controller record (its ``failure`` section)."""
        return cls(config.failure, config=config)

    def reset(self) -> None:
        """Forget the last valid command, the episode and the counts (a new run)."""
        self.counts = dict.fromkeys(OUTCOMES, 0)
        self.tick = 0
        self.last_outcome: Outcome | None = None
        self.last_failure: Failure | None = None
        self._last_valid: StrategyResult | None = None
        self._phase: str | None = None
        self._episode_start: float | None = None
        self._first_failure: Failure | None = None
        self._key: str | None = None
        self._detail = ""
        self._held = 0
        self._safe = 0
        self._failing = 0

    def attach(self, strategy: Strategy) -> None:
        """Give the strategy the solver limits (its ``set_solver_limits``, when it has one)."""
        max_iter, time_limit = self.params.max_iter, self.params.time_limit
        if max_iter is None and time_limit is None:
            self.limits_applied = None
            return
        setter: Callable[..., Any] | None = getattr(strategy, "set_solver_limits", None)
        self.limits_applied = callable(setter)
        if setter is not None:
            setter(max_iter=max_iter, time_limit=time_limit)

    # --- each tick ----------------------------------------------------------------------------

    def compute(
        self,
        strategy: Strategy,
        model: RobotModel,
        balance: BalanceOutput,
        contacts: ContactPlan,
        t: float,
    ) -> PolicyStep:
        """The strategy's torques if valid, else the fallback of this episode.

        Args:
            strategy: the distribution strategy.
            model: the model, updated at this tick's state.
            balance: the layer's output (α adjusted for the phase).
            contacts: the contact plan.
            t: the measurement's time [s].

        Raises:
            ControllerStopped: the episode has used every hold and safe-mode tick allowed.
        """
        self.tick += 1
        self._phase = contacts.phase.value
        attempt = self._attempt(strategy, model, balance, contacts)
        outcome, recovered = Outcome.ACCEPT, None
        if isinstance(attempt, Failure) and self.params.retry_cold:
            reset = getattr(strategy, "reset_warm_start", None)
            if callable(reset):
                self._note(attempt, t, model, balance, contacts)
                reset()
                outcome, recovered = Outcome.RETRY, attempt
                attempt = self._attempt(strategy, model, balance, contacts)
        if isinstance(attempt, Failure):
            self._note(attempt, t, model, balance, contacts)
            return self._fallback(model, t, attempt, state_valid=True)
        if self._first_failure is not None or self._failing:  # an episode to end
            self._end_episode()
        self._last_valid = attempt
        return self._record(PolicyStep(outcome, attempt.tau, attempt, recovered))

    def fail(
        self,
        model: RobotModel,
        t: float,
        error: BaseException,
        *,
        kind: Literal["measurement", "balance"],
    ) -> PolicyStep:
        """A tick with no strategy attempt: no valid measurement, or the layer raised.

        Args:
            model: the model; with ``kind="measurement"`` it holds the last valid state.
            t: the tick's time [s].
            error: what went wrong.
            kind: ``measurement`` (the model was not updated: the safe mode uses the last
                valid q and no damping) or ``balance`` (the model is at this tick's state).

        Raises:
            ControllerStopped: the episode has used every hold and safe-mode tick allowed.
        """
        self.tick += 1
        failure = Failure(kind, _describe(error), _level_of(error), error)
        self._note(failure, t, model, None, None)
        return self._fallback(model, t, failure, state_valid=kind != "measurement")

    # --- internals ----------------------------------------------------------------------------

    def _attempt(
        self,
        strategy: Strategy,
        model: RobotModel,
        balance: BalanceOutput,
        contacts: ContactPlan,
    ) -> StrategyResult | Failure:
        """The strategy's result if valid, else why not."""
        try:
            result = strategy.compute(model, balance, contacts)
        except Exception as exc:  # any failure of the strategy is the policy's to handle
            return Failure("exception", _describe(exc), _level_of(exc), exc)
        solution = getattr(result, "solution", None)
        if solution is not None and getattr(solution, "found", True) is False:
            status = _one_line(str(getattr(solution, "status", "not found")))
            return Failure("not_found", f"not solved: {status}", _level_of(solution))
        tau = result.tau
        nj = len(model.actuated_v)
        if not isinstance(tau, np.ndarray) or tau.shape != (nj,):
            shape = getattr(tau, "shape", None)
            return Failure("non_finite", f"torques of shape {shape}, expected ({nj},)")
        # A finite sum has no NaN or infinite term (the elementwise test only when it is not:
        # finite terms can still overflow the sum).
        if not math.isfinite(sum(tau.tolist())):
            finite = np.isfinite(tau)
            if not finite.all():
                bad = nj - int(finite.sum())
                return Failure("non_finite", f"{bad} of {nj} torques not finite")
        return result

    def _note(
        self,
        failure: Failure,
        t: float,
        model: RobotModel,
        balance: BalanceOutput | None,
        contacts: ContactPlan | None,
    ) -> None:
        """Remember the failure; at an episode's first, the time and the key likely at fault."""
        self.last_failure = failure
        if self._first_failure is None:
            self._first_failure = failure
            self._episode_start = t
            self._key, self._detail = self._suspect(failure, model, balance, contacts)

    def _end_episode(self) -> None:
        self._first_failure = None
        self._episode_start = None
        self._key, self._detail = None, ""
        self._held = self._safe = self._failing = 0

    def _record(self, step: PolicyStep) -> PolicyStep:
        self.counts[step.outcome.value] += 1
        self.last_outcome = step.outcome
        return step

    def _fallback(
        self, model: RobotModel, t: float, failure: Failure, *, state_valid: bool
    ) -> PolicyStep:
        params = self.params
        self._failing += 1
        if self._last_valid is not None and self._held < params.hold_ticks:
            self._held += 1
            held = self._last_valid
            return self._record(PolicyStep(Outcome.HOLD, held.tau.copy(), held, failure))
        if params.safe_mode_ticks is None or self._safe < params.safe_mode_ticks:
            self._safe += 1
            v = model.v if state_valid else None
            tau = compute_safe_torque(model, model.q, v, params.safe_damping, self._data_of(model))
            return self._record(PolicyStep(Outcome.SAFE, tau, None, failure))
        self.counts[Outcome.STOP.value] += 1
        self.last_outcome = Outcome.STOP
        raise self._stop_error(t, failure) from failure.error

    def _stop_error(self, t: float, failure: Failure) -> ControllerStopped:
        first = self._first_failure or failure
        who = (
            "no valid measurement"
            if failure.kind == "measurement"
            else "no valid torques"
            if self.config is None
            else f"{self.config.strategy} gave no valid torques"
        )
        since = self._episode_start if self._episode_start is not None else t
        where = f"tick {self.tick}" + (f", phase {self._phase}" if self._phase else "")
        fallbacks = f"{self._held} held, {self._safe} in safe mode"
        if self._last_valid is None:
            fallbacks += ", no valid command of this run to hold"
        parts = [f"{who} for {self._failing} ticks since t = {since:.3f} s ({where}; {fallbacks})"]
        level = failure.level if failure.level is not None else first.level
        if level is not None:
            parts.append(f"priority level {level}")
        if first is not failure and first.status != failure.status:
            parts.append(f"first failure: {first.status}")
        parts.append(f"last failure: {failure.status}")
        if self._key is not None:
            parts.append(f"likely at fault: {self._key}{self._detail}")
        return ControllerStopped(
            "; ".join(parts),
            tick=self.tick,
            t=t,
            phase=self._phase,
            level=level,
            status=failure.status,
            key=self._key,
            counts=self.counts,
        )

    def _suspect(
        self,
        failure: Failure,
        model: RobotModel,
        balance: BalanceOutput | None,
        contacts: ContactPlan | None,
    ) -> tuple[str | None, str]:
        """The YAML key likely at fault and a detail to print after it (a heuristic)."""
        if failure.kind == "measurement":
            return None, ""
        status = failure.status.lower()
        if any(word in status for word in _ITERATION_LIMIT_WORDS):
            return "controller.failure.max_iter", " (the solver ran out of iterations)"
        if any(word in status for word in _TIME_LIMIT_WORDS):
            return "controller.failure.time_limit", " (the solver ran out of time)"
        config = self.config
        if config is None or failure.kind == "balance":
            return ("controller.icp", "") if failure.kind == "balance" else (None, "")
        if isinstance(config, AlphaSplitConfig):
            return "controller.icp", ""
        infeasible = failure.kind == "not_found" or isinstance(failure.error, InfeasibleProblem)
        if failure.kind == "exception" and not infeasible:
            return "controller.solver", ""
        if isinstance(config, WbcQpConfig):
            limits = config.constraints.torque_limits
            if limits.enabled and balance is not None and contacts is not None:
                detail = self._torque_limit_detail(model, balance, contacts, limits.scale)
                if detail:
                    return "controller.constraints.torque_limits.scale", detail
            if config.constraints.joint_acceleration_limits.enabled:
                return "controller.constraints.joint_acceleration_limits.max", ""
            if limits.enabled and limits.scale < 1.0:
                return "controller.constraints.torque_limits.scale", ""
        if isinstance(config, WbcQpConfig) and config.priority == "strict":
            return "controller.priority", " (the strict hierarchy; try weighted)"
        return "controller.constraints.contact_wrench_cone", ""

    def _data_of(self, model: RobotModel) -> pin.Data:
        """This policy's Pinocchio data for ``model`` (created at its first use)."""
        if self._data is None or self._data[0] is not model.model:
            self._data = (model.model, model.model.createData())
        return self._data[1]

    def _torque_limit_detail(
        self, model: RobotModel, balance: BalanceOutput, contacts: ContactPlan, scale: float
    ) -> str:
        """`` (left_knee needs ≈ 33 N m, limit 2 N m)`` when carrying the weight needs more
        than the scaled torque limits at some joint, else ``""``."""
        data = self._data_of(model)
        limits = scale * np.asarray(model.robot.torque_limits(), dtype=float)
        alpha = np.where(contacts.stance, balance.alpha, 0.0)
        force = balance.w_act[:3]
        need = np.abs(compute_static_torque(model, force, alpha, contacts.stance, data))
        ratio = need / np.maximum(limits, 1e-12)
        j = int(np.argmax(ratio))
        if ratio[j] <= 1.0:
            return ""
        name = model.robot.description.joint_names[j]
        return (
            f" ({name} needs ≈ {need[j]:.3g} N m to carry the weight, "
            f"limit {limits[j]:.3g} N m at scale {scale:g})"
        )
