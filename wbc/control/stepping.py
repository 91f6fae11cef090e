"""Stepping logic: the machine takes the step the paper's operator would take (§5, issue 3).

Phases, with transitions on time and on the measured contact forces:

``double_support`` —(the layer plans a step)→ ``weight_shift`` — α goes to the support leg
(a ramp over ``shift_time`` as a floor, or the layer's rate limit with ``icp.mode: closed_loop``)
until the swing foot's *measured* load falls under ``unload_fraction`` of the weight (or, with
``liftoff_timeout``, ``shift_time`` passes) →
``swing`` — the swing sole follows a :class:`SwingTrajectory` to the planned location (with
``adaptation: icp`` re-aimed each tick from the measured ICP, :meth:`SteppingLogic.adapt`); once
past ``early_touchdown`` of the swing, a measured load above ``touchdown_force`` lands it →
``landing`` — the sole is pressed down slowly until that load is measured (or ``landing_time``
passes; with ``touchdown: height`` a sole within ``touchdown_height`` of the ground at the
swing's end lands without the load) → ``double_support`` on the new feet, and the layer
releases its plan.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from wbc.balance.contact_plan import ContactPlan, Phase, SwingTarget
from wbc.balance.step_adaptation import adapt_step
from wbc.balance.step_planner import StepPlan
from wbc.balance.swing import RetargetedSwing, SwingTrajectory
from wbc.config.balance import StepLimits
from wbc.config.stepping import SteppingParams
from wbc.exceptions import WbcError

__all__ = ["SteppingLogic"]


class SteppingLogic:
    """Phase machine of a step (see module docstring).

    Args:
        weight: robot weight m g [N].
        params: stepping parameters.
    """

    def __init__(self, weight: float, params: SteppingParams | None = None) -> None:
        self.weight = weight
        self.params = params or SteppingParams()
        self.phase = Phase.DOUBLE_SUPPORT
        self._t_phase = 0.0
        self._trajectory: SwingTrajectory | RetargetedSwing | None = None
        self._landing_start: np.ndarray | None = None
        self._swing_yaw = 0.0
        self.steps_taken = 0
        #: touchdowns since the robot was last at rest (see ``max_steps``)
        self.steps_in_row = 0
        self.anchors: np.ndarray | None = None

    def reset(self) -> None:
        """Back to double support."""
        self.phase = Phase.DOUBLE_SUPPORT
        self._trajectory = None
        self.steps_taken = 0
        self.steps_in_row = 0
        self.anchors = None

    @property
    def may_step(self) -> bool:
        """A new step may be planned: fewer than ``max_steps`` steps in a row so far."""
        limit = self.params.max_steps
        return limit is None or self.steps_in_row < limit

    def adapt(
        self,
        t: float,
        plan: StepPlan,
        icp_xy: np.ndarray,
        cop_xy: np.ndarray,
        w0: float,
        support_xy: np.ndarray,
        support_yaw: float,
        limits: StepLimits,
        support_corners_xy: np.ndarray | None = None,
    ) -> StepPlan:
        """With ``adaptation: icp``, ``plan`` updated from the measured ICP during the weight
        shift and the swing (:func:`~wbc.balance.step_adaptation.adapt_step`), the swing sent
        to the new point; ``plan`` itself otherwise, or when the step moves by less than
        ``adaptation_threshold``.

        Args:
            t: time [s].
            plan: the layer's step plan.
            icp_xy: measured ICP (2,) [m]; cop_xy: the support sole's COP (2,) [m].
            w0: LIP frequency [1/s].
            support_xy: support sole centre (2,) [m]; support_yaw: its yaw [rad].
            limits: the reachable step box.
            support_corners_xy: the support sole's corners (4, 2) [m] for ``placement:
                capture``; None: the ideal step clipped to the box.
        """
        p = self.params
        if p.adaptation == "none" or self.phase not in (Phase.WEIGHT_SHIFT, Phase.SWING):
            return plan
        traj = self._trajectory
        if self.phase is Phase.SWING and traj is not None:
            t_nominal, t_earliest = plan.t_touchdown, traj.t_start + p.adaptation_min_swing
            t_nominal = max(t_nominal, traj.t_start + traj.duration)
        else:  # not lifted yet: the swing starts now at the earliest
            t_nominal = max(plan.t_touchdown, t + p.swing_duration)
            t_earliest = t + p.adaptation_min_swing
        update = adapt_step(
            t,
            icp_xy,
            cop_xy,
            w0,
            t_nominal,
            t_earliest,
            support_xy,
            support_yaw,
            plan.swing,
            limits,
            support_corners_xy,
        )
        moved = math.hypot(*(update.location - plan.step_location))
        if max(moved, abs(update.t_touchdown - plan.t_touchdown)) <= p.adaptation_threshold:
            return plan
        if self.phase is Phase.SWING and traj is not None:
            self._trajectory = RetargetedSwing.of(traj, t, update.location, update.t_touchdown)
        return replace(
            plan,
            step_location=update.location,
            t_touchdown=update.t_touchdown,
            icp_target=update.centre,
            icp_predicted=update.icp_touchdown,
        )

    def update(
        self,
        t: float,
        plan: StepPlan | None,
        normal_force: np.ndarray,
        sole_positions: np.ndarray,
        sole_yaws: np.ndarray,
    ) -> ContactPlan:
        """Advance the phase machine and say what each foot does.

        Args:
            t: time [s].
            plan: the layer's step plan (None when no step is planned).
            normal_force: measured per-foot normal force (2,) [N].
            sole_positions: sole origins from the model (2, 3) [m].
            sole_yaws: sole yaws (2,) [rad].
        """
        if self.anchors is None:
            self.anchors = np.array(sole_positions, dtype=float)
        return self._advance(t, plan, normal_force, sole_positions, sole_yaws)

    def _contacts(
        self,
        phase: Phase,
        stance: tuple[bool, bool],
        alpha_min_support: float,
        support: int | None,
        swing: SwingTarget | None,
        touchdown: bool = False,
    ) -> ContactPlan:
        """The tick's :class:`ContactPlan`, with a copy of the anchors."""
        assert self.anchors is not None
        return ContactPlan(
            phase, stance, alpha_min_support, support, swing, touchdown, self.anchors.copy()
        )

    def _advance(
        self,
        t: float,
        plan: StepPlan | None,
        normal_force: np.ndarray,
        sole_positions: np.ndarray,
        sole_yaws: np.ndarray,
    ) -> ContactPlan:
        p = self.params
        if self.phase is Phase.DOUBLE_SUPPORT:
            if plan is None:
                return self._contacts(Phase.DOUBLE_SUPPORT, (True, True), 0.0, None, None)
            self._enter(Phase.WEIGHT_SHIFT, t)
        if plan is None:
            raise WbcError("stepping: a step is in progress but the layer has no step plan")
        support, swing = plan.support, plan.swing
        stance_single = (support == 0, support == 1)

        if self.phase is Phase.WEIGHT_SHIFT:
            ramp = min(1.0, (t - self._t_phase) / p.shift_time)
            unloaded = normal_force[swing] < p.unload_fraction * self.weight
            if unloaded or (p.liftoff_timeout and ramp >= 1.0):
                end = np.array([plan.step_location[0], plan.step_location[1], 0.0])
                # The swing sole lands parallel to the support sole (the step planner keeps its
                # box in the support foot's frame); without a yaw target it drifted by ~45°.
                self._swing_yaw = float(sole_yaws[support])
                # Land when eq. (7) brings the ICP to the planned polygon centre, if time allows
                # (an adapted plan may ask for a swing down to ``adaptation_min_swing``).
                shortest = p.adaptation_min_swing if p.adaptation == "icp" else p.swing_duration
                duration = max(shortest, plan.t_touchdown - t)
                self._trajectory = SwingTrajectory(
                    sole_positions[swing].copy(), end, t, duration, p.swing_height
                )
                self._enter(Phase.SWING, t)
            else:
                return self._contacts(
                    Phase.WEIGHT_SHIFT, (True, True), 0.5 + 0.5 * ramp, support, None
                )

        traj = self._trajectory
        if traj is None:
            raise WbcError("stepping: swing phase without a trajectory")
        low = sole_positions[swing][2] < p.touchdown_height
        loaded = low and normal_force[swing] > p.touchdown_fraction * self.weight
        # touchdown: height — once the swing's time is up, a low sole has landed, loaded or not
        placed = low and p.touchdown == "height"
        if self.phase is Phase.SWING:
            s = traj.phase(t)
            if (s >= p.early_touchdown and loaded) or s >= 1.0:
                if loaded or placed:
                    return self._touchdown(t, plan.swing, sole_positions)
                self._enter(Phase.LANDING, t)
                self._landing_start = traj.end.copy()
            else:
                pos, vel, acc = traj.sample(t)
                target = SwingTarget(swing, pos, vel, acc, self._swing_yaw)
                return self._contacts(Phase.SWING, stance_single, 1.0, support, target)

        # LANDING: press the sole down slowly until the ground carries it (or, with
        # touchdown: height, until it is low).
        if loaded or placed or t - self._t_phase >= p.landing_time:
            return self._touchdown(t, plan.swing, sole_positions)
        if self._landing_start is None:
            raise WbcError("stepping: landing phase without a landing point")
        depth = p.landing_speed * (t - self._t_phase)
        pos = self._landing_start - np.array([0.0, 0.0, depth])
        vel = np.array([0.0, 0.0, -p.landing_speed])
        target = SwingTarget(swing, pos, vel, np.zeros(3), self._swing_yaw)
        return self._contacts(Phase.LANDING, stance_single, 1.0, support, target)

    def _enter(self, phase: Phase, t: float) -> None:
        self.phase = phase
        self._t_phase = t

    def _touchdown(self, t: float, swing: int, sole_positions: np.ndarray) -> ContactPlan:
        """Double support on the new feet; the landed sole is anchored where it is."""
        self._enter(Phase.DOUBLE_SUPPORT, t)
        self._trajectory = None
        self.steps_taken += 1
        self.steps_in_row += 1
        assert self.anchors is not None
        self.anchors[swing] = sole_positions[swing]
        return self._contacts(Phase.DOUBLE_SUPPORT, (True, True), 0.0, None, None, touchdown=True)
