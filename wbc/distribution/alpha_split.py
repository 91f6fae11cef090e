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

from dataclasses import dataclass, field

import numpy as np

from wbc.balance.contact_plan import ContactPlan, Phase
from wbc.balance.geometry import alpha_interval
from wbc.balance.layer import BalanceOutput
from wbc.balance.polygon import ConvexPolygon
from wbc.config.tasks import SwingFootTaskParams
from wbc.distribution.contact_dynamics import ContactTorqueMap
from wbc.distribution.cop_allocation import allocate_cops, cop_of_wrench, realizable_alpha_range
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
    soles: list[ConvexPolygon],
) -> np.ndarray:
    """Per-foot contact wrenches (n, 6) about the sole origins (see module docstring)."""
    target = cop_of_wrench(w_act, com)
    cops = allocate_cops(alpha, target, soles)
    n = len(alpha)
    out = np.zeros((n, 6))
    forces = np.outer(alpha, w_act[:3])  # f_i = α_i F_act
    out[:, :3] = forces
    cop = np.zeros((n, 3))
    cop[:, :2] = cops
    r = cop - sole_positions  # (p_i - o_i) × f_i, written out (n, 3)
    fx, fy, fz = forces[:, 0], forces[:, 1], forces[:, 2]
    out[:, 3] = r[:, 1] * fz - r[:, 2] * fy
    out[:, 4] = r[:, 2] * fx - r[:, 0] * fz
    out[:, 5] = r[:, 0] * fy - r[:, 1] * fx
    rc = cop - com  # the yaw moment the COPs' forces already give about the COM
    yaw_total = w_act[5] - float(np.sum(rc[:, 0] * fy - rc[:, 1] * fx))
    out[:, 5] += np.asarray(alpha) * yaw_total
    return out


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
        alpha = np.where(contacts.stance, balance.alpha, 0.0)
        soles = list(balance.soles_inner)
        double = all(contacts.stance)
        open_loop = not balance.alpha_realised
        in_double_support = contacts.phase is Phase.DOUBLE_SUPPORT
        if open_loop and double and self.realizable_alpha and in_double_support:
            inner = balance.sp_inner if balance.sp_inner is not None else balance.sp
            target = inner.project(cop_of_wrench(balance.w_act, model.com))
            geometry = balance.geometry
            interval = (
                alpha_interval(geometry.alpha_facets, target)
                if geometry is not None
                else realizable_alpha_range(target, soles[0], soles[1])
            )
            if interval is not None:
                alpha[0] = min(interval[1], max(interval[0], alpha[0]))
            # Keep a load on both feet in double support: an unloaded stance foot has no
            # friction to hold it (one slid 12 cm in MuJoCo after a step).
            alpha[0] = min(1.0 - self.min_alpha, max(self.min_alpha, alpha[0]))
            alpha[1] = 1.0 - alpha[0]
        sole_positions = model.sole_positions
        wrenches = foot_wrenches_from_com_wrench(
            balance.w_act, alpha, model.com, sole_positions, soles
        )
        accelerations = desired_foot_accelerations(
            model, contacts, self.hold_gains, self.swing_gains
        )
        torque_map = self._torque_map
        if torque_map is None or torque_map.model is not model:
            torque_map = self._torque_map = ContactTorqueMap(model, len(contacts.stance))
        tau, _ = torque_map.solve(contacts.stance, wrenches, accelerations)
        return StrategyResult(tau=tau, wrench_feet_world=wrenches, alpha=alpha)
