"""Parameters of the stepping logic (:class:`wbc.control.stepping.SteppingLogic`), read from a
scenario's ``controller.stepping``."""

from __future__ import annotations

from typing import Literal

from wbc.config.fields import Bool, PositiveFloat, PositiveInt, Record, number

__all__ = ["SteppingParams"]


class SteppingParams(Record):
    """Phases of a step: weight shift, swing, landing.

    Attributes:
        shift_time: duration of the weight-shift ramp of the support leg's α floor (0.5 to 1)
            [s], and, with ``liftoff_timeout``, the longest weight shift before lift-off.
        unload_fraction: lift off when the swing foot's measured load is less than this fraction
            of the weight (0 < f < 1).
        liftoff_timeout: also lift off once ``shift_time`` has passed, unloaded or not (the
            controller before issue 13); false: only a measured load below ``unload_fraction``
            lifts the foot.
        swing_duration: shortest swing time [s]; the swing lasts until the plan's touchdown
            time :math:`t_0 + t_s` when that is later.
        swing_height: apex height of the sole [m].
        early_touchdown: fraction of the swing after which a measured load ends it (0–1).
        touchdown_fraction: load (fraction of the weight) that counts as touchdown (0 < f < 1).
        touchdown_height: ... and only with the sole origin this close to the ground [m].
        landing_time: longest landing phase [s].
        touchdown: what ends a step. ``load`` (the controller before): a measured load above
            ``touchdown_fraction`` with the sole within ``touchdown_height`` of the ground
            (after ``early_touchdown`` of the swing, or in the landing phase), or
            ``landing_time`` spent landing. ``height``: also, once the swing's time is up, the
            sole within ``touchdown_height`` of the ground, loaded or not: the foot is where the
            swing put it. Measured on exo12's ``wbc_qp`` (README): with ``load`` the sole of a
            long step hovered 1–2 mm above the ground, unloaded, for 50–80 ms after its swing,
            while the ICP ran on (its COM task outweighs the swing foot's).
        landing_speed: downward sole speed while landing [m/s].
        adaptation: ``none`` (the paper's plan: the step fixed at t0 until touchdown) or
            ``icp``: every tick of the weight shift and the swing, the step's location and
            touchdown time are updated from the measured ICP
            (:func:`wbc.balance.step_adaptation.adapt_step`), the swing sent to the new point
            (:class:`wbc.balance.swing.RetargetedSwing`) and the layer's desired ICP moved to the
            new polygon's centre.
        placement: where a step lands when the box clips eq. (7)'s ideal step
            :math:`2\\xi - X_{support}`: ``clip`` (the ideal clipped to the box, the controller
            before) or ``capture`` (the clipped ideal while it captures the predicted ICP at
            least half a sole deep, else the reachable step nearest the ideal that does, or
            that captures it deepest: :func:`wbc.balance.step_planner.place_step`). The layer's
            plan at t0 and the adaptation both use it; with ``capture`` the plan at t0 also
            takes as support the foot whose step captures eq. (7)'s prediction deeper (the
            nearest foot on a tie; ``clip``: the nearest, the paper's).
        adaptation_min_swing: with ``icp``, the shortest swing (lift-off to touchdown) the
            adaptation may shorten a step to [s].
        adaptation_threshold: ... the swing is sent to a new point only when it moves by more
            than this [m] or the touchdown by more than this many seconds ×1 m/s (1 mm: 1 ms).
        max_steps: most steps in a row: once that many touchdowns came without the robot
            back at rest in between (double support, no step planned, the ICP inside the
            support polygon), no new step is planned and the ICP is brought back toward the
            SZ as in case 2; None: no limit (a step is planned whenever the ICP leaves the SP).
    """

    shift_time: PositiveFloat = 0.12
    unload_fraction: number(gt=0, lt=1) = 0.05
    liftoff_timeout: Bool = True
    swing_duration: PositiveFloat = 0.35
    swing_height: PositiveFloat = 0.05
    early_touchdown: number(ge=0, le=1) = 0.7
    touchdown_fraction: number(gt=0, lt=1) = 0.1
    touchdown_height: PositiveFloat = 0.01
    landing_time: PositiveFloat = 0.3
    landing_speed: PositiveFloat = 0.2
    touchdown: Literal["load", "height"] = "load"
    adaptation: Literal["none", "icp"] = "none"
    placement: Literal["clip", "capture"] = "clip"
    adaptation_min_swing: PositiveFloat = 0.25
    adaptation_threshold: PositiveFloat = 0.001
    max_steps: PositiveInt | None = None
