"""Desired sole accelerations of a tick from the contact plan: stance feet held, swing foot tracked.

Used by the strategies that map contact wrenches to torques through the exact inverse dynamics
(:class:`~wbc.distribution.contact_dynamics.ContactTorqueMap`): every foot gets a
desired classical sole acceleration (6,), LOCAL_WORLD_ALIGNED —

* a stance foot: a PD pull back to its anchor (its position at the last touchdown) at rest, flat
  at its current yaw, so the term only corrects drift;
* the swing foot: the swing trajectory's acceleration plus PD tracking
  (:func:`~wbc.tasks.foot_acceleration.foot_acceleration`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from wbc.balance.contact_plan import ContactPlan
from wbc.model.robot_model import RobotModel
from wbc.tasks.foot_acceleration import FootGains, as_floats, foot_acceleration_values

__all__ = ["STANCE_HOLD_GAINS", "desired_foot_accelerations"]

STANCE_HOLD_GAINS = FootGains(kp=100.0, kd=20.0, kp_rot=100.0, kd_rot=20.0)
"""Stance-foot drift correction of the Jacobian-map strategies [1/s², 1/s] (alpha_split,
wrench_qp)."""

_AT_REST = (0.0, 0.0, 0.0)  # the hold's target velocity and acceleration
_NONE = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)  # a foot neither in stance nor swinging


def desired_foot_accelerations(
    model: RobotModel, contacts: ContactPlan, hold_gains: FootGains, swing_gains: FootGains
) -> np.ndarray:
    """Desired sole accelerations (n_feet, 6) [m/s², rad/s²] (see module docstring)."""
    rows: list[Sequence[float]] = []
    swing = contacts.swing
    anchors = contacts.anchors
    for i, on in enumerate(contacts.stance):
        if on:
            rotation = model.sole_rotations[i]
            yaw = math.atan2(rotation[1, 0], rotation[0, 0])
            anchor = anchors[i] if anchors is not None else model.sole_positions[i]
            rows.append(
                foot_acceleration_values(
                    model, i, as_floats(anchor), _AT_REST, _AT_REST, yaw, hold_gains
                )
            )
        elif swing is not None and swing.foot == i:
            rows.append(
                foot_acceleration_values(
                    model,
                    i,
                    as_floats(swing.position),
                    as_floats(swing.velocity),
                    as_floats(swing.acceleration),
                    swing.yaw,
                    swing_gains,
                )
            )
        else:
            rows.append(_NONE)
    return np.array(rows)
