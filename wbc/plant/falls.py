"""Fall detection: the plant's judgement of whether the robot is still up, every tick.

The criteria and their thresholds are the scenario's ``fall`` record
(:class:`wbc.config.outcome.FallConfig`), checked in this order on the state after each tick;
the first met is the fall's reason, which starts with its kind:

* ``base low``: base origin height :math:`z_b <` ``min_base_height``;
* ``other contact``: a robot geom other than the soles touches the ground;
* ``flight``: the base origin rose more than ``max_base_rise`` above its settled height, or no
  sole was loaded (normal force above the contact sensor's minimum) for longer than
  ``max_flight_time``;
* ``tilt``: the angle between the base's z axis and the vertical,
  :math:`\\theta = \\arccos(1 - 2(q_x^2 + q_y^2))` for the unit quaternion
  :math:`(q_x, q_y, q_z, q_w)`, exceeds ``max_tilt``;
* ``joint range``: a joint is more than ``joint_range_margin`` outside its model range.
"""

from __future__ import annotations

import math

import numpy as np

from wbc.config.outcome import FallConfig

__all__ = ["FALL_KINDS", "FallDetector"]

#: The kinds a fall reason starts with, in the order they are checked.
FALL_KINDS: tuple[str, ...] = ("base low", "other contact", "flight", "tilt", "joint range")


class FallDetector:
    """Checks :class:`~wbc.config.outcome.FallConfig`'s criteria on each tick's state.

    Args:
        params: the thresholds.
        period: control period [s] (one :meth:`check` per period).
        joint_names: actuated joints, controller order.
        joint_range: their ranges (nj, 2) [rad or m]; a row of infinities for an unlimited one.

    Attributes:
        reference_height: the settled base origin height the rise is measured from [m].
        airborne_time: time since a sole was last loaded [s].
    """

    def __init__(
        self,
        params: FallConfig,
        period: float,
        joint_names: tuple[str, ...],
        joint_range: np.ndarray,
    ) -> None:
        self.params = params
        self.period = period
        self.joint_names = joint_names
        margin = params.joint_range_margin
        self._low = np.asarray(joint_range[:, 0], float) - margin  # (nj,)
        self._high = np.asarray(joint_range[:, 1], float) + margin  # (nj,)
        self._cos_max_tilt = math.cos(params.max_tilt)
        self.reference_height = math.nan
        self._airborne_ticks = 0

    @property
    def airborne_time(self) -> float:
        """Time since a sole was last loaded [s]."""
        return self._airborne_ticks * self.period

    def reset(self, base_height: float) -> None:
        """A new run from a settled state whose base origin is at ``base_height`` [m]."""
        self.reference_height = float(base_height)
        self._airborne_ticks = 0

    def check(
        self,
        q: np.ndarray,
        q_joints: np.ndarray,
        sole_loaded: bool,
        other_contact: bool,
    ) -> str | None:
        """The fall reason after one tick, or None.

        Args:
            q: configuration, Pinocchio conventions (base position, quaternion x, y, z, w).
            q_joints: actuated joint positions (nj,), controller order [rad or m].
            sole_loaded: a sole carried more than the minimum normal force during the tick.
            other_contact: a robot geom other than the soles touches the ground.
        """
        params = self.params
        self._airborne_ticks = 0 if sole_loaded else self._airborne_ticks + 1
        height = float(q[2])
        if height < params.min_base_height:
            return f"base low: base height {height:.3f} m below {params.min_base_height:.3f} m"
        if other_contact:
            return "other contact: a body other than the soles touches the ground"
        rise = height - self.reference_height
        if rise > params.max_base_rise:
            return (
                f"flight: base rose {rise:.3f} m above its settled height (bound "
                f"{params.max_base_rise:.3f} m)"
            )
        if self.airborne_time > params.max_flight_time + 1e-12:
            return (
                f"flight: no sole contact for {self.airborne_time:.3f} s (bound "
                f"{params.max_flight_time:.3f} s)"
            )
        cos_tilt = 1.0 - 2.0 * (float(q[3]) ** 2 + float(q[4]) ** 2)
        if cos_tilt < self._cos_max_tilt:
            tilt = math.acos(max(-1.0, min(1.0, cos_tilt)))
            return (
                f"tilt: trunk tilted {tilt:.3f} rad from the vertical (bound "
                f"{params.max_tilt:.3f} rad)"
            )
        outside = (q_joints < self._low) | (q_joints > self._high)
        if outside.any():
            j = int(np.flatnonzero(outside)[0])
            return (
                f"joint range: {self.joint_names[j]} at {q_joints[j]:.3f}, outside "
                f"[{self._low[j]:.3f}, {self._high[j]:.3f}] (range ± margin)"
            )
        return None
