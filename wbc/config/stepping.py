"""Parameters of the stepping logic (:class:`wbc.control.stepping.SteppingLogic`), read from a
scenario's ``controller.stepping``."""

from __future__ import annotations

from wbc.config.fields import Bool, PositiveFloat, Record, number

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
        landing_speed: downward sole speed while landing [m/s].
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
