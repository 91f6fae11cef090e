"""When a run's outcome is a fall (the scenario's ``fall`` section).

The plant checks every tick (:class:`wbc.plant.falls.FallDetector`) and the run ends at the
first criterion met; a run that ends without a fall is reported *standing* only if a sole is
loaded at its last tick::

    fall:
      min_base_height: 0.5      # [m] base origin below this: fallen
      max_base_rise: 0.25       # [m] base origin this far above its settled height: flight
      max_flight_time: 0.1      # [s] no sole loaded for longer than this: flight
      max_tilt: 1.0             # [rad] base (trunk) z axis this far from the vertical
      joint_range_margin: 0.2   # [rad] a joint this far outside its model range

A body other than the soles touching the ground is always a fall. A sole counts as loaded when
its measured normal force exceeds the plant's ``min_normal_force`` (the same threshold below
which its COP is undefined).

MuJoCo's joint limits are soft: a landing step of exo12 (``tests/control/test_stepping_mujoco.py``,
500 N) drives the knee 0.055 rad past its range and the robot stands, so the margin is 0.2 rad
(11°): beyond it the state is not one the model describes. The largest base tilt in the shipped
scenarios' tests is 0.53 rad (the same step); ``max_tilt`` is 1 rad (57°).
"""

from __future__ import annotations

import math

from wbc.config.fields import NonNegativeFloat, PositiveFloat, Record, number

__all__ = ["FallConfig"]

#: an angle in (0, π] [rad]
TiltAngle = number(gt=0, le=math.pi)


class FallConfig(Record):
    """The fall criteria (see the module docstring).

    Attributes:
        min_base_height: base origin height below which the robot has fallen [m].
        max_base_rise: rise of the base origin above its settled height that counts as flight
            [m].
        max_flight_time: longest time with no sole loaded before it counts as flight [s].
        max_tilt: largest angle between the base's z axis and the world vertical [rad].
        joint_range_margin: how far a joint may be outside its model range (MuJoCo's soft
            limits let it pass a little) before the state counts as out of range [rad or m].
    """

    min_base_height: PositiveFloat = 0.5
    max_base_rise: PositiveFloat = 0.25
    max_flight_time: PositiveFloat = 0.1
    max_tilt: TiltAngle = 1.0
    joint_range_margin: NonNegativeFloat = 0.2
