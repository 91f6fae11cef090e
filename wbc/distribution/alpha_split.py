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

and the joint torques that produce these contact wrenches while the legs carry themselves are,
from the joint rows of :math:`M\\dot v + h = S^T\\tau + \\sum_i J_i^T w_i` at :math:`\\dot v = 0`,

.. math:: \\tau = h_j(q, v) - \\sum_{i \\in stance} J_{i,j}^T w_i \\; + \\; \\tau_{swing}

with :math:`J_{i,j}` the joint columns of sole i's ``LOCAL_WORLD_ALIGNED`` Jacobian and
:math:`\\tau_{swing}` the swing-leg tracking torques (:mod:`wbc.distribution.swing_control`).
A swing leg has :math:`\\alpha = 0`. Torques are not clamped here: the plant's motors clamp them.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from wbc.balance.layer import BalanceOutput
from wbc.balance.polygon import ConvexPolygon
from wbc.distribution.cop_allocation import allocate_cops, cop_of_wrench, realizable_alpha_range
from wbc.control.stepping import ContactPlan, Phase, SwingTarget
from wbc.distribution.strategy import StrategyResult
from wbc.distribution.swing_control import SwingGains, swing_leg_torques
from wbc.model.robot_model import RobotModel

__all__ = ["AlphaSplit", "foot_wrenches_from_com_wrench"]


def foot_wrenches_from_com_wrench(
    w_act: np.ndarray,
    alpha: np.ndarray,
    com: np.ndarray,
    sole_positions: np.ndarray,
    soles: list[ConvexPolygon],
) -> np.ndarray:
    """Per-foot contact wrenches (n, 6) about the sole origins (see module docstring)."""
    target = cop_of_wrench(w_act, com)
    cops = allocate_cops(alpha, target, soles)
    out = np.zeros((len(alpha), 6))
    yaw_total = w_act[5]
    for i, a in enumerate(alpha):
        f = a * w_act[:3]
        out[i, :3] = f
        cop = np.array([cops[i][0], cops[i][1], 0.0])
        out[i, 3:] = np.cross(cop - sole_positions[i], f)
        yaw_total -= float(np.cross(cop - com, f)[2])
    for i, a in enumerate(alpha):
        out[i, 5] += a * yaw_total
    return out


@dataclass
class AlphaSplit:
    """The paper's α-split strategy.

    Attributes:
        swing_gains: swing-foot tracking gains.
        hold_gains: stance-foot holding gains (zero effect on a foot that does not move).
        realizable_alpha: limit α to the range where eq. (1) can realise the desired COP (the
            per-foot COPs are kept ``cop_margin`` inside the sole edges, see the layer).
    """

    swing_gains: SwingGains = field(default_factory=SwingGains)
    hold_gains: SwingGains = field(
        default_factory=lambda: SwingGains(kp=2000.0, kd=60.0, kp_rot=200.0, kd_rot=10.0, mass=0.0)
    )
    realizable_alpha: bool = True
    name: str = "alpha_split"

    def compute(
        self, model: RobotModel, balance: BalanceOutput, contacts: ContactPlan
    ) -> StrategyResult:
        """Joint torques (see module docstring)."""
        alpha = np.where(contacts.stance, balance.alpha, 0.0)
        soles = list(balance.soles_inner)
        double = all(contacts.stance)
        if double and self.realizable_alpha and contacts.phase is Phase.DOUBLE_SUPPORT:
            inner = balance.sp_inner if balance.sp_inner is not None else balance.sp
            target = inner.project(cop_of_wrench(balance.w_act, model.com))
            interval = realizable_alpha_range(target, soles[0], soles[1])
            if interval is not None:
                alpha[0] = min(interval[1], max(interval[0], alpha[0]))
                alpha[1] = 1.0 - alpha[0]
        sole_positions = np.array([p.translation for p in model.sole_placements_world])
        wrenches = foot_wrenches_from_com_wrench(
            balance.w_act, alpha, model.com, sole_positions, soles
        )
        joints = model.actuated_v
        tau = model.h[joints].copy()
        for i, on in enumerate(contacts.stance):
            if on:
                tau -= model.J_soles[i][:, joints].T @ wrenches[i]
                if contacts.anchors is not None:
                    yaw = float(np.arctan2(*model.sole_placements_world[i].rotation[[1, 0], 0]))
                    hold = SwingTarget(i, contacts.anchors[i], np.zeros(3), np.zeros(3), yaw)
                    tau += swing_leg_torques(model, hold, self.hold_gains)
        if contacts.swing is not None:
            tau += swing_leg_torques(model, contacts.swing, self.swing_gains)
        return StrategyResult(tau=tau, wrench_feet_world=wrenches, alpha=alpha)
