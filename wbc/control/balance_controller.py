"""BalanceController: one control tick from a measurement to joint torques (DESIGN.md §2).

:class:`~wbc.model.measurement.Measurement` (from the plant or a real robot's driver: no
simulator type) → ``RobotModel.update`` (one Pinocchio pass) → ``BalanceLayer.update`` (the
paper) → ``SteppingLogic.update`` (phases of a step) → α adjusted to the phase →
``Strategy.compute`` inside the failure policy (:mod:`wbc.control.failure_policy`: accept,
retry cold, hold, safe mode, stop).
The last tick's records stay available (``last_balance``, ``last_contacts``, ``last_result``,
``last_outcome``) for the recorder, and the time of each stage (``last_timings``) for the
benchmarks. A measurement that could not be taken (a non-finite state) goes to
:meth:`BalanceController.handle_measurement_fault`, which the policy answers too.
"""

from __future__ import annotations

import copy
import time
from collections.abc import Mapping
from dataclasses import replace

import numpy as np

from wbc.balance.cases import BalanceCase
from wbc.balance.contact_plan import ContactPlan, Phase
from wbc.balance.layer import BalanceLayer, BalanceOutput, FeetState
from wbc.balance.support import sole_corners_local
from wbc.config.balance import BalanceParams
from wbc.config.failure import FailurePolicyParams
from wbc.config.stepping import SteppingParams
from wbc.control.failure_policy import FailurePolicy, Outcome
from wbc.control.stepping import SteppingLogic
from wbc.distribution.strategy import Strategy, StrategyResult
from wbc.model.leg_geometry import hip_and_ankle_joints, straight_leg_length
from wbc.model.measurement import Measurement
from wbc.model.robot_model import RobotModel

__all__ = ["BalanceController"]


class BalanceController:
    """ICP balance control with a selectable distribution strategy.

    Args:
        model: the controller's robot model.
        strategy: distribution strategy.
        balance: ICP-layer parameters.
        stepping: stepping parameters.
        failure: the failure policy, or its parameters (``FailurePolicy(failure)``; defaults
            when None). Its solver limits are given to the strategy now
            (:meth:`~wbc.control.failure_policy.FailurePolicy.attach`).

    Attributes:
        policy: the failure policy.
        last_timings: the last :meth:`compute`'s stages [s] (``time.perf_counter``):
            ``model`` (the Pinocchio update), ``balance`` (ICP layer, stepping, α),
            ``strategy`` (the strategy inside the policy, retries and fallback included),
            ``total``, and the strategy's own (``tasks``, ``assemble``, ``solve``, ...) when its
            result carries a ``timings`` mapping.
    """

    def __init__(
        self,
        model: RobotModel,
        strategy: Strategy,
        balance: BalanceParams | None = None,
        stepping: SteppingParams | None = None,
        *,
        failure: FailurePolicy | FailurePolicyParams | None = None,
    ) -> None:
        self.model = model
        self.strategy = strategy
        self.policy = failure if isinstance(failure, FailurePolicy) else FailurePolicy(failure)
        self.policy.attach(strategy)
        params = balance or BalanceParams()
        self.stepping = SteppingLogic(model.mass * params.g, stepping)
        self.layer = BalanceLayer(model.mass, params, self.stepping.params.placement)
        self.half_size = model.robot.sole_half_size()
        self._local_corners = sole_corners_local(self.half_size)
        # Per leg: the hip joint (first of the chain) and the ankle joint (last but one: the two
        # ankle axes meet at one point on both robots), and the straight leg's hip–ankle length.
        self._leg_joints = [
            hip_and_ankle_joints(model.model, model.sole_frame_ids[foot])
            for foot in range(len(model.leg_v))
        ]
        # The same joints' centres, every hip then every ankle: views of Pinocchio's placements
        # (data.oMi[j] and its translation are references into the data, updated in place).
        oMi = model.data.oMi
        self._hip_translations = [oMi[h].translation for h, _ in self._leg_joints]
        self._ankle_translations = [oMi[a].translation for _, a in self._leg_joints]
        self.leg_length = straight_leg_length(model.model, *self._leg_joints[0])
        self._stance: tuple[bool, bool] = (True, True)
        self.last_balance: BalanceOutput | None = None
        self.last_contacts: ContactPlan | None = None
        self.last_result: StrategyResult | None = None
        self.last_timings: dict[str, float] = {}

    @property
    def last_outcome(self) -> Outcome | None:
        """The last tick's outcome (accept, retry, hold, safe, stop), None before the first."""
        return self.policy.last_outcome

    def reset(self) -> None:
        """Forget plans, phases and the failure policy's episode and counts (a new run)."""
        self.layer.reset()
        self.stepping.reset()
        self.policy.reset()
        self._stance = (True, True)

    def feet_state(self) -> FeetState:
        """Feet and leg joints from the model's kinematics, with the current stance flags."""
        model = self.model
        positions, rotations = model.sole_positions, model.sole_rotations
        centers = positions[:, :2].copy()
        # Each sole's corners: (R c_local + o)_xy, all feet at once (sole_corners, batched).
        corners_3d = self._local_corners @ rotations.transpose(0, 2, 1)
        corners_3d += positions[:, None, :]
        corners = tuple(corners_3d[:, :, :2])
        yaw = np.arctan2(rotations[:, 1, 0], rotations[:, 0, 0])
        return FeetState(
            centers,
            corners,  # type: ignore[arg-type]
            yaw,
            self._stance,
            np.array(self._hip_translations),
            np.array(self._ankle_translations),
            self.leg_length,
        )

    def _angular_momentum(self) -> np.ndarray | None:
        """The centroidal angular momentum :math:`(A_G v)_{3:6}` (3,) [kg m²/s], world axes,
        where the layer's ICP includes it (``icp.momentum: centroidal``), else None."""
        if self.layer.params.momentum != "centroidal":
            return None
        model = self.model
        return model.A_G[3:6] @ model.v

    def compute(self, measurement: Measurement) -> np.ndarray:
        """Joint torques (nj,) [N m] for one measurement; updates the model at its (q, v).

        The strategy's torques whenever it succeeds (untouched); otherwise the failure
        policy's (a retry's, the last valid ones held, or the safe mode's). An error of the ICP
        layer or the stepping logic goes to the policy too (no strategy attempt).

        Args:
            measurement: time, (q, v) in Pinocchio conventions and the measured normal force
                of each foot (the stepping logic's weight-shift and touchdown events).

        Raises:
            ControllerStopped: the failure policy gave up (the error says when, why and the
                YAML key likely at fault).
        """
        clock = time.perf_counter
        t0 = clock()
        model = self.model
        model.update(measurement.q, measurement.v)
        t1 = clock()
        self.last_result = None
        t2 = t1
        try:
            try:
                balance, contacts = self._balance(measurement)
            except Exception as exc:  # the policy's to handle, as the strategy's errors
                t2 = clock()
                step = self.policy.fail(model, measurement.t, exc, kind="balance")
            else:
                t2 = clock()
                self.last_balance, self.last_contacts = balance, contacts
                step = self.policy.compute(self.strategy, model, balance, contacts, measurement.t)
        finally:
            t3 = clock()
            timings = {"model": t1 - t0, "balance": t2 - t1, "strategy": t3 - t2, "total": t3 - t0}
            self.last_timings = timings
        self.last_result = step.result
        if step.outcome in (Outcome.ACCEPT, Outcome.RETRY):
            extra = getattr(step.result, "timings", None)
            if extra and isinstance(extra, Mapping):  # none to add from an empty one
                self.last_timings = {**extra, **timings}
        return step.tau

    def handle_measurement_fault(self, t: float, error: BaseException) -> np.ndarray:
        """Joint torques (nj,) [N m] for a tick without a valid measurement.

        The model is not updated (it keeps the last valid state); the failure policy holds the
        last valid torques, then runs the safe mode at the last valid configuration (no
        damping: the velocity is unknown), then stops.

        Args:
            t: the tick's time [s].
            error: why there is no measurement (``Measurement`` raises on a non-finite state).

        Raises:
            ControllerStopped: the failure policy gave up.
        """
        t0 = time.perf_counter()
        self.last_result = None
        try:
            step = self.policy.fail(self.model, t, error, kind="measurement")
        finally:
            self.last_timings = {"total": time.perf_counter() - t0}
        self.last_result = step.result
        return step.tau

    def _balance(self, measurement: Measurement) -> tuple[BalanceOutput, ContactPlan]:
        """ICP layer, stepping logic and the phase's α, at the updated model."""
        model = self.model
        feet = self.feet_state()
        t = measurement.t
        stepping = self.stepping
        balance = self.layer.update(
            t,
            model.com,
            model.vcom,
            feet,
            model.base_rotation,
            model.base_omega_world,
            stepping.may_step,
            self._angular_momentum(),
        )
        if (
            self.layer.plan is None
            and all(feet.stance)
            and balance.case is not BalanceCase.OUTSIDE_SP
        ):
            stepping.steps_in_row = 0  # at rest again: ``max_steps`` counts afresh
        plan = self.layer.plan
        if plan is not None and self.stepping.params.adaptation != "none":
            s = plan.support
            # the COP the support sole applies: the commanded one, inside that sole
            cop = balance.soles_inner[s].project(balance.cop_d)
            adapted = self.stepping.adapt(
                t,
                plan,
                balance.icp,
                cop,
                balance.omega0,
                feet.centers_xy[s],
                float(feet.yaw[s]),
                self.layer.params.step_limits,
                feet.corners_xy[s] if self.stepping.params.placement == "capture" else None,
            )
            if adapted is not plan:
                self.layer.adapt_plan(adapted)
                balance = replace(balance, plan=adapted, icp_d=adapted.icp_target)
        sole_positions = model.sole_positions.copy()
        contacts = self.stepping.update(
            t, self.layer.plan, measurement.foot_normal_forces, sole_positions, feet.yaw
        )
        if contacts.touchdown:
            self.layer.finish_step()
        self._stance = contacts.stance
        # Once the swing foot is off, all on the support. During the weight shift: with
        # ``icp.mode: closed_loop`` the layer moves α to the support leg (its rate limit); in
        # ``open_loop`` the stepping logic's ramp is a floor on the support leg's α.
        if contacts.support is not None:
            s = contacts.support
            alpha = balance.alpha.copy()
            if contacts.phase is not Phase.WEIGHT_SHIFT:
                alpha[s] = 1.0
            elif not balance.alpha_realised:
                alpha[s] = max(alpha[s], contacts.alpha_min_support)
            alpha[1 - s] = 1.0 - alpha[s]
            balance = _with_alpha(balance, alpha)
        return balance, contacts


def _with_alpha(balance: BalanceOutput, alpha: np.ndarray) -> BalanceOutput:
    """``dataclasses.replace(balance, alpha=alpha)`` as a shallow copy (the record has no
    ``__post_init__`` to run again; a third of the cost of rebuilding its two dozen fields)."""
    out = copy.copy(balance)
    object.__setattr__(out, "alpha", alpha)  # the frozen dataclass's own way to set a field
    return out
