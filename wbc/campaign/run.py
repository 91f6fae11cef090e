"""One campaign run in MuJoCo, tick by tick, and its metrics.

The run is built from its :class:`~wbc.campaign.spec.RunSpec` with
:func:`wbc.sim.runner.prepare_run` (robot, stance, plant with the push, controller, settled),
the robustness axes applied (:mod:`wbc.campaign.perturb`), then ticked here:
``plant.measure()`` → (noise, delay) → controller → ``plant.step``. It ends

For a ``push_timing`` other than ``quiet`` the scenario's push is the campaign's primer and the
bisected push (:attr:`~wbc.campaign.spec.RunSpec.timed_push`) is scheduled on the plant at the
first tick, from the primer's start, where the controller's output at that tick shows the
trigger: a ``correction`` (the balance case is ``outside_sz``) or a ``step`` (the contact phase
is no longer double support: the swing has begun); at the spec's ``deadline`` it is scheduled
whatever the case. ``push_start`` and ``push_trigger`` record when and why.

* **stood** once the robot is at rest after the push: double support, no step planned, the ICP
  inside the support polygon and the COM's horizontal speed below ``rest_speed`` for
  ``rest_hold`` without a break (then it stays up: the ICP can be held where it is);
* **fell** at the plant's fall (base too low, a body other than the soles on the ground), the
  base tilted more than ``fall_tilt`` from upright, a stop
  of the controller's failure policy, a diverged simulation, or when the scenario ends without
  the robot at rest (``not at rest ...``).

Metrics, from the controller's ``last_balance`` / ``last_contacts`` and MuJoCo's measurements,
from the (first) push's start to the run's end:

* ICP tracking :math:`e = |\\xi - \\xi^d|`: RMS and peak [m];
* COP margin: per stance foot (normal force above 5 % of the weight) the measured COP in its
  sole frame, :math:`\\min(h_x - |x|, h_y - |y|)`, minimum over the run [m] (< 0: outside);
* commanded torques: peak :math:`\\max|\\tau|` [N m], RMS over ticks and joints [N m], peak as a
  fraction of the motor limits;
* friction: measured :math:`|f_t| / f_n` of the loaded feet over the ground's μ, peak [-];
* steps taken, and those planned beyond reach (eq. 7's ICP outside the polygon the
  reachable step makes: ``steps_beyond_reach``); the bisected push's start [s] and trigger
  (``time``: quiet stance, ``correction`` / ``step``: its trigger held, ``deadline``: it did
  not); the impulse the plant applied, primer included, ``impulse_x``, ``impulse_y`` [N s]
  (world axes);
* control tick time (``last_timings['total']``) median and max [µs].
"""

from __future__ import annotations

import hashlib
import math
import time
from dataclasses import asdict, dataclass

import numpy as np

from wbc.balance.cases import BalanceCase
from wbc.balance.contact_plan import Phase
from wbc.campaign.perturb import (
    MeasurementFilter,
    mismatch_controller,
    scale_torque_limits,
    set_ground_friction,
)
from wbc.campaign.spec import RunSpec
from wbc.exceptions import ControllerStopped, SimulationDiverged, WbcError
from wbc.plant.push import Push
from wbc.sim.controllers import BalanceRun
from wbc.sim.runner import prepare_run

__all__ = ["OPERATOR_BODY", "RunResult", "execute"]

OPERATOR_BODY = "phantom"
"""The body whose inertia ``operator_mass`` scales in the controller's model."""

_LOADED_FRACTION = 0.05  # a foot carries more than this share of the weight: COP and friction


@dataclass(frozen=True)
class RunResult:
    """What one run measured (see the module docstring for the definitions and units)."""

    stood: bool
    reason: str
    t_end: float
    steps: int
    steps_beyond_reach: int
    push_start: float
    push_trigger: str
    impulse_x: float
    impulse_y: float
    icp_rms: float
    icp_peak: float
    cop_margin_min: float
    tau_peak: float
    tau_rms: float
    tau_peak_ratio: float
    friction_usage: float
    tick_median_us: float
    tick_max_us: float
    wall: float

    def as_dict(self) -> dict[str, object]:
        """Plain data (JSON)."""
        return asdict(self)


def _rng(spec: RunSpec) -> np.random.Generator:
    digest = hashlib.sha256(f"{spec.seed}:{spec.key}".encode()).digest()
    return np.random.default_rng(int.from_bytes(digest[:8], "little"))


def execute(spec: RunSpec) -> dict[str, object]:
    """Run ``spec`` and return :meth:`RunResult.as_dict` (plain data, for any executor)."""
    return run_spec(spec).as_dict()


def run_spec(spec: RunSpec) -> RunResult:
    """Run ``spec`` in MuJoCo (see the module docstring)."""
    wall0 = time.perf_counter()
    scenario = spec.scenario_record()
    condition = spec.condition_record()
    prepared = prepare_run(scenario)
    if condition.operator_mass != 1.0:
        prepared = mismatch_controller(prepared, scenario, OPERATOR_BODY, condition.operator_mass)
    plant, runner, robot = prepared.plant, prepared.controller, prepared.robot
    model = prepared.model
    if not isinstance(runner, BalanceRun):
        raise WbcError(f"{scenario.name}: a campaign needs a balance controller")
    controller = runner.controller
    mu = 1.0 if condition.friction is None else condition.friction
    if condition.friction is not None:
        set_ground_friction(plant, condition.friction)
    else:
        mu = float(plant.model.geom_friction[:, 0].max())
    if condition.torque_scale != 1.0:
        scale_torque_limits(plant, condition.torque_scale)
    filt = MeasurementFilter(condition.noise_q, condition.noise_v, condition.delay, _rng(spec))
    limits = robot.torque_limits()
    hx, hy = robot.sole_half_size()
    sites = [plant.model.site(s).id for s in ("left_sole", "right_sole")]
    loaded = _LOADED_FRACTION * robot.mass * 9.81
    first_push = scenario.pushes[0]
    push = spec.bisected_push()
    timing = condition.push_timing
    pending = spec.timed_push is not None
    deadline = math.inf if spec.deadline is None else spec.deadline
    push_start, push_end = (math.nan, math.inf) if pending else (push.start, push.end)
    push_trigger = "time"
    outcome = spec.outcome
    rest_speed, rest_hold = float(outcome["rest_speed"]), float(outcome["rest_hold"])
    cos_tilt = math.cos(math.radians(float(outcome["fall_tilt"])))
    period = scenario.control.period
    ticks = round(scenario.duration / period)
    hold_ticks = max(1, round(rest_hold / period))

    icp_sq, icp_peak, n_icp = 0.0, 0.0, 0
    tau_sq, tau_peak, tau_ratio, n_tau = 0.0, 0.0, 0.0, 0
    margin, friction = math.inf, 0.0
    tick_times: list[float] = []
    quiet = 0
    stood, reason = False, ""
    t_end = 0.0
    try:
        for _ in range(ticks):
            measurement = plant.measure()
            if filt.active:
                measurement = filt(measurement)
            tau = runner.compute(measurement)
            b, c = controller.last_balance, controller.last_contacts
            tick_times.append(controller.last_timings.get("total", math.nan))
            t = plant.time
            if pending and t >= push.start - 1e-12:
                if timing == "correction":
                    due = b is not None and b.case is BalanceCase.OUTSIDE_SZ
                else:
                    due = c is not None and c.phase is not Phase.DOUBLE_SUPPORT
                if due or t >= deadline - 1e-12:
                    plant.add_push(
                        Push(push.body, push.point, push.force, t, push.duration)  # type: ignore[arg-type]
                    )
                    pending, push_start, push_end = False, t, t + push.duration
                    push_trigger = timing if due else "deadline"
            poses = [
                (plant.data.site_xpos[s].copy(), plant.data.site_xmat[s].reshape(3, 3).copy())
                for s in sites
            ]
            state = plant.step(tau)
            t_end = state.t
            if t >= first_push.start and b is not None:
                e = float(math.hypot(*(b.icp - b.icp_d)))
                icp_sq += e * e
                icp_peak = max(icp_peak, e)
                n_icp += 1
                tau_sq += float(tau @ tau)
                tau_peak = max(tau_peak, float(np.abs(tau).max()))
                tau_ratio = max(tau_ratio, float((np.abs(tau) / limits).max()))
                n_tau += tau.size
                m = state.contacts
                for foot, (p, R) in enumerate(poses):
                    f = m.wrench_feet_world[foot, :3]
                    if m.normal_force[foot] > loaded:
                        x, y = (R.T @ (m.cop_feet_world[foot] - p))[:2]
                        margin = min(margin, hx - abs(x), hy - abs(y))
                        friction = max(friction, math.hypot(f[0], f[1]) / f[2] / mu)
            if state.fallen:
                reason = str(state.fall_reason)
                break
            upright = float(model.base_rotation[2, 2])  # cos of the base's tilt, at the tick
            if upright < cos_tilt:
                reason = f"base tilted {math.degrees(math.acos(max(-1.0, upright))):.0f} deg"
                break
            at_rest = (
                t >= push_end
                and b is not None
                and c is not None
                and c.phase is Phase.DOUBLE_SUPPORT
                and b.plan is None
                and b.sp.contains(b.icp)
                and math.hypot(b.comd[0], b.comd[1]) < rest_speed
            )
            quiet = quiet + 1 if at_rest else 0
            if quiet >= hold_ticks:
                stood, reason = True, "at rest"
                break
        else:
            reason = f"not at rest by t = {t_end:.2f} s"
    except ControllerStopped as stop:
        reason = f"controller stopped: {stop.reason}"
    except SimulationDiverged as error:
        reason = f"diverged: {error}"
    times = np.array(tick_times) * 1e6
    return RunResult(
        stood=stood,
        reason=reason,
        t_end=round(t_end, 6),
        steps=int(controller.stepping.steps_taken),
        steps_beyond_reach=int(controller.layer.plans_beyond_reach),
        push_start=round(push_start, 6),
        push_trigger=push_trigger,
        impulse_x=float(plant.impulse_applied[0]),
        impulse_y=float(plant.impulse_applied[1]),
        icp_rms=math.sqrt(icp_sq / n_icp) if n_icp else math.nan,
        icp_peak=icp_peak,
        cop_margin_min=margin if math.isfinite(margin) else math.nan,
        tau_peak=tau_peak,
        tau_rms=math.sqrt(tau_sq / n_tau) if n_tau else math.nan,
        tau_peak_ratio=tau_ratio,
        friction_usage=friction,
        tick_median_us=float(np.nanmedian(times)) if times.size else math.nan,
        tick_max_us=float(np.nanmax(times)) if times.size else math.nan,
        wall=time.perf_counter() - wall0,
    )
