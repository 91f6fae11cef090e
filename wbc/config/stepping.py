"""Parameters of the stepping logic (:class:`wbc.control.stepping.SteppingLogic`), read from a
scenario's ``controller.stepping``."""

from __future__ import annotations

from wbc.config.fields import PositiveFloat, Record, number

__all__ = ["SteppingParams"]


class SteppingParams(Record):
    """Phases of a step: weight shift, swing, landing.

    Attributes:
        unload_fraction: lift off when the swing foot's measured load is less than this fraction
            of the weight (0 < f < 1); the layer moves the load to the support leg meanwhile
            (``icp.alpha_rate``).
        swing_duration: shortest swing time [s]; the swing lasts until the plan's touchdown
            time :math:`t_0 + t_s` when that is later.
        swing_height: apex height of the sole [m].
        early_touchdown: fraction of the swing after which a measured load ends it (0–1).
        touchdown_fraction: load (fraction of the weight) that counts as touchdown (0 < f < 1).
        touchdown_height: ... and only with the sole origin this close to the ground [m].
        landing_time: longest landing phase [s].
        landing_speed: downward sole speed while landing [m/s].
    """

    unload_fraction: number(gt=0, lt=1) = 0.05
    swing_duration: PositiveFloat = 0.35
    swing_height: PositiveFloat = 0.05
    early_touchdown: number(ge=0, le=1) = 0.7
    touchdown_fraction: number(gt=0, lt=1) = 0.1
    touchdown_height: PositiveFloat = 0.01
    landing_time: PositiveFloat = 0.3
    landing_speed: PositiveFloat = 0.2
