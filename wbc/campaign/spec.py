"""One run of a campaign as plain data, and the hash that keys its result.

A :class:`RunSpec` holds everything a worker needs to rebuild the run (the scenario record as
JSON data: MuJoCo and Pinocchio objects do not pickle), so it travels to a process pool or a
Dask worker as is. Its :attr:`RunSpec.key` is the SHA-256 of its full configuration — the
scenario's ``model_dump`` (controller, solver, stance, push), the strategy label, the push
direction and impulse, the axis values, the outcome criteria and the noise seed — so a result is
reused only for the very same configuration.
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path
from typing import Any

from wbc.config.campaign import Campaign, Condition, StrategyEntry
from wbc.config.scenario import PushConfig, Scenario, load_scenario
from wbc.config.strategies import WbcQpConfig

__all__ = ["SPEC_VERSION", "RunSpec", "build_spec", "direction_angle"]

SPEC_VERSION = 3
"""Bumped when the meaning of a run's result changes (metrics, criteria), so that old results
are not reused (3: the ``steps_beyond_reach`` metric)."""

_IMPULSE_DIGITS = 6  # impulses rounded to 1e-6 N s in the key and the run (as Chain.digits)


def direction_angle(k: int, n: int) -> float:
    """:math:`\\theta_k = 2\\pi k / n` [rad] (0: forward +x, π/2: left +y)."""
    return 2.0 * math.pi * k / n


@dataclass(frozen=True)
class RunSpec:
    """One run: a preset scenario with one push of impulse ``impulse`` in direction ``theta``.

    Attributes:
        label: the strategy entry's label (``wbc_qp`` or ``wbc_qp/daqp``).
        condition: label of the axis values (``nominal``, ``friction=0.3``).
        direction: index k of the direction.
        theta: direction [rad].
        impulse: J [N s].
        scenario: the run's scenario, ``Scenario.model_dump(mode="json")`` (push included).
        axes: the :class:`~wbc.config.campaign.Condition` values, ``model_dump``.
        outcome: how the run ends (:class:`~wbc.config.campaign.OutcomeConfig`), ``model_dump``.
        seed: noise seed of the campaign.
        timed_push: for a ``push_timing`` other than ``quiet``, the bisected push (a
            ``PushConfig`` dump whose ``start`` is the earliest it may come: the primer's
            start), applied by the run at its trigger; the scenario's only push is then the
            primer. None: the scenario's push is the bisected one.
    """

    label: str
    condition: str
    direction: int
    theta: float
    impulse: float
    scenario: dict[str, Any] = field(repr=False)
    axes: dict[str, Any] = field(repr=False)
    outcome: dict[str, Any] = field(repr=False)
    seed: int = 0
    timed_push: dict[str, Any] | None = field(default=None, repr=False)
    deadline: float | None = None

    @property
    def key(self) -> str:
        """SHA-256 (hex) of the full configuration."""
        payload = {
            "version": SPEC_VERSION,
            "label": self.label,
            "theta": round(self.theta, 12),
            "impulse": round(self.impulse, _IMPULSE_DIGITS),
            "scenario": self.scenario,
            "axes": self.axes,
            "outcome": self.outcome,
            "seed": self.seed,
            "timed_push": self.timed_push,
            "deadline": self.deadline,
        }
        text = json.dumps(payload, sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()

    def scenario_record(self) -> Scenario:
        """The scenario, validated again from its data."""
        return Scenario.model_validate(self.scenario)

    def condition_record(self) -> Condition:
        """The axis values."""
        return Condition.model_validate(self.axes)

    def bisected_push(self) -> PushConfig:
        """The push whose impulse the bisection searches (``start``: see ``timed_push``)."""
        if self.timed_push is not None:
            return PushConfig.model_validate(self.timed_push)
        return self.scenario_record().pushes[0]


@cache
def _preset(path: Path) -> Scenario:
    return load_scenario(path)


def build_spec(
    campaign: Campaign,
    entry: StrategyEntry,
    condition: Condition,
    direction: int,
    impulse: float,
) -> RunSpec:
    """The run of ``entry`` under ``condition``, pushed with ``impulse`` [N s] in direction
    ``direction`` (of ``campaign.directions``).

    The preset's pushes are replaced by one push of force :math:`J/T (\\cos\\theta,
    \\sin\\theta, 0)` [N] on [start, start + T]; the scenario lasts until ``recovery`` after
    it. For a ``push_timing`` other than ``quiet`` the scenario's push is the campaign's primer
    (:class:`~wbc.config.campaign.TimingConfig`) from ``start``, the bisected push is kept in
    :attr:`RunSpec.timed_push` for the run to apply at its trigger, and the scenario lasts
    until ``recovery`` after the latest end that push can have. The entry's solver replaces
    the preset's, the campaign's ``outcome.max_iter`` the failure policy's; for ``wbc_qp`` the
    torque-limit constraint's scale is multiplied by the condition's ``torque_scale`` (the
    controller knows its motors).
    """
    scenario = _preset(campaign.preset_path(entry))
    push = campaign.push
    start = push.start if condition.push_start is None else condition.push_start
    duration = push.duration if condition.push_duration is None else condition.push_duration
    body = push.body if condition.push_body is None else condition.push_body
    impulse = round(float(impulse), _IMPULSE_DIGITS)
    theta = direction_angle(direction, campaign.directions)
    force = impulse / duration
    push_record = PushConfig(
        body=body,
        point=push.point,
        force=(force * math.cos(theta), force * math.sin(theta), 0.0),
        start=start,
        duration=duration,
    )
    pushes: tuple[PushConfig, ...] = (push_record,)
    timed_push: dict[str, Any] | None = None
    deadline: float | None = None
    end = start + duration
    if condition.push_timing != "quiet":
        timing = campaign.timing
        primer_impulse = timing.correction if condition.push_timing == "correction" else timing.step
        heading = math.radians(timing.direction)
        primer_force = primer_impulse / timing.duration
        pushes = (
            PushConfig(
                body=body,
                point=push.point,
                force=(primer_force * math.cos(heading), primer_force * math.sin(heading), 0.0),
                start=start,
                duration=timing.duration,
            ),
        )
        timed_push = push_record.model_dump(mode="json")
        deadline = start + timing.deadline
        end = max(start + timing.duration, deadline + duration)
    controller = scenario.controller
    update: dict[str, Any] = {}
    if entry.solver is not None:
        update["solver"] = entry.solver
    if entry.icp is not None:
        update["icp"] = entry.apply_icp(controller.icp)
    if entry.stepping is not None:
        update["stepping"] = entry.apply_stepping(controller.stepping)
    if campaign.outcome.max_iter is not None:
        update["failure"] = controller.failure.model_copy(
            update={"max_iter": campaign.outcome.max_iter}
        )
    if isinstance(controller, WbcQpConfig) and condition.torque_scale != 1.0:
        limits = controller.constraints.torque_limits
        scaled = limits.model_copy(update={"scale": limits.scale * condition.torque_scale})
        update["constraints"] = controller.constraints.model_copy(update={"torque_limits": scaled})
    if update:
        controller = controller.model_copy(update=update)
    run = scenario.model_copy(
        update={
            "pushes": pushes,
            "duration": end + campaign.recovery,
            "controller": controller,
        }
    )
    return RunSpec(
        label=entry.label,
        condition=condition.label(campaign.condition),
        direction=direction,
        theta=theta,
        impulse=impulse,
        scenario=run.model_dump(mode="json"),
        axes=condition.model_dump(mode="json"),
        outcome=campaign.outcome.model_dump(mode="json"),
        seed=campaign.seed,
        timed_push=timed_push,
        deadline=deadline,
    )
