"""``alpha_split``: the paper's distribution, eq. (19) and the Jacobian mapping of §4.2.

Each stance leg i carries the share :math:`\\alpha_i` of :math:`W_{act}`: its contact force is
:math:`f_i = \\alpha_i F_{act}` (eq. 19 for the force). Eq. (19) read literally for the moment,
:math:`m_{G,i} = \\alpha_i M_{act,G}` about the COM, puts *every* foot's COP at the global COP of
:math:`W_{act}` — in double support a point between the feet, outside both soles, which no foot can
produce (the feet would roll; in MuJoCo they slid 1.4 cm inward while settling). We keep eq. (19)
for the forces and the sum, and place the feet's COPs with eq. (1): the global COP of
:math:`W_{act}` (the desired COP of eq. 10 shifted by the trunk moment) is realised as
:math:`\\sum_i \\alpha_i p_i` with each :math:`p_i` inside its sole
(:func:`~wbc.distribution.cop_allocation.allocate_cops`); the yaw moment is split by α. When that
COP is reachable, :math:`\\sum_i w_i = W_{act}` exactly. The contact wrench about the sole origin
:math:`o_i` is then

.. math:: w_i = \\begin{bmatrix} f_i \\\\ (p_i - o_i) \\times f_i + \\mu_i e_z \\end{bmatrix}

and the joint torques are those that make exactly these contact wrenches act while the stance
feet stay put and the swing foot follows its trajectory
(:class:`~wbc.distribution.contact_dynamics.ContactTorqueMap`): the Jacobian mapping
:math:`-\\sum_i J_{i,j}^T w_i` plus the legs' own gravity, velocity and inertia terms from the
model. (The quasi-static map :math:`\\tau = h_j - \\sum_i J_{i,j}^T w_i` alone let the support
foot roll off its edge in single support.)
A swing leg has :math:`\\alpha = 0`. Torques are not clamped here: the plant's motors clamp them.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from wbc.balance.contact_plan import ContactPlan, Phase
from wbc.balance.geometry import alpha_interval_xy
from wbc.balance.layer import BalanceOutput
from wbc.balance.polygon import ConvexPolygon
from wbc.config.tasks import SwingFootTaskParams
from wbc.distribution.contact_dynamics import ContactTorqueMap
from wbc.distribution.cop_allocation import (
    allocate_cops_xy,
    cop_of_wrench_xy,
    realizable_alpha_range,
)
from wbc.distribution.foot_motion import STANCE_HOLD_GAINS, desired_foot_accelerations
from wbc.distribution.strategy import StrategyResult
from wbc.model.robot_model import RobotModel
from wbc.tasks.foot_acceleration import FootGains

__all__ = ["AlphaSplit", "foot_wrenches_from_com_wrench"]


def foot_wrenches_from_com_wrench(
    w_act: np.ndarray,
    alpha: np.ndarray,
    com: np.ndarray,
    sole_positions: np.ndarray,
    soles: Sequence[ConvexPolygon],
) -> np.ndarray:
    """Per-foot contact wrenches (n, 6) about the sole origins (see module docstring)."""
    cops = allocate_cops_xy(alpha, cop_of_wrench_xy(w_act, com), soles)
    fx, fy, fz, _, _, mz = w_act.tolist()
    cx, cy, _ = com.tolist()
    shares = np.asarray(alpha, float).tolist()
    rows = []
    yaw_of_cops = 0.0  # the yaw moment the COPs' forces already give about the COM
    for a, (px, py), (ox, oy, oz) in zip(shares, cops, sole_positions.tolist(), strict=True):
        f_x, f_y, f_z = a * fx, a * fy, a * fz  # f_i = α_i F_act
        rx, ry, rz = px - ox, py - oy, 0.0 - oz  # (p_i - o_i) × f_i, written out
        rows.append([f_x, f_y, f_z, ry * f_z - rz * f_y, rz * f_x - rx * f_z, rx * f_y - ry * f_x])
        yaw_of_cops += (px - cx) * f_y - (py - cy) * f_x
    yaw_total = mz - yaw_of_cops
    for a, row in zip(shares, rows, strict=True):
        row[5] += a * yaw_total
    return np.array(rows)


@dataclass
class AlphaSplit:
    """The paper's α-split strategy.

    Attributes:
        swing_gains: swing-foot tracking gains (acceleration level).
        hold_gains: stance-foot drift correction gains (acceleration level).

    The α applied is the layer's (the §4.2 law through its rate limit, each foot's share kept
    at least ``icp.alpha_min`` in double support), and the layer has already moved the desired
    COP to where eq. (1) can realise it with that α: the split applies both as they are.
    """

    swing_gains: FootGains = field(default_factory=lambda: FootGains.of(SwingFootTaskParams()))
    hold_gains: FootGains = STANCE_HOLD_GAINS
    realizable_alpha: bool = True
    min_alpha: float = 0.1
    name: str = "alpha_split"
    _torque_map: ContactTorqueMap | None = field(default=None, init=False, repr=False)

    def compute(
        self, model: RobotModel, balance: BalanceOutput, contacts: ContactPlan
    ) -> StrategyResult:
        """Joint torques (see module docstring)."""
        stance = contacts.stance
        alpha = [a if on else 0.0 for a, on in zip(balance.alpha.tolist(), stance, strict=True)]
        soles = balance.soles_inner
        if (
            not balance.alpha_realised  # open loop
            and self.realizable_alpha
            and contacts.phase is Phase.DOUBLE_SUPPORT
            and all(stance)
        ):
            inner = balance.sp_inner if balance.sp_inner is not None else balance.sp
            target_x, target_y = inner.project_xy(*cop_of_wrench_xy(balance.w_act, model.com))
            geometry = balance.geometry
            if geometry is None:
                target = np.array((target_x, target_y))
                interval = realizable_alpha_range(target, soles[0], soles[1])
            else:
                facets = geometry.alpha_facet_rows
                interval = None if facets is None else alpha_interval_xy(facets, target_x, target_y)
            if interval is not None:
                alpha[0] = min(interval[1], max(interval[0], alpha[0]))
            # Keep a load on both feet in double support: an unloaded stance foot has no
            # friction to hold it (one slid 12 cm in MuJoCo after a step).
            alpha[0] = min(1.0 - self.min_alpha, max(self.min_alpha, alpha[0]))
            alpha[1] = 1.0 - alpha[0]
        shares = np.array(alpha)
        wrenches = foot_wrenches_from_com_wrench(
            balance.w_act, shares, model.com, model.sole_positions, soles
        )
        accelerations = desired_foot_accelerations(
            model, contacts, self.hold_gains, self.swing_gains
        )
        torque_map = self._torque_map
        if torque_map is None or torque_map.model is not model:
            torque_map = self._torque_map = ContactTorqueMap(model, len(stance))
        tau, _ = torque_map.solve(stance, wrenches, accelerations)
        return StrategyResult(tau=tau, wrench_feet_world=wrenches, alpha=shares)
