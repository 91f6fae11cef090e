"""ContactWrenchCone: linear inequalities keeping a foot's contact wrench physically feasible.

The wrench of foot i in the QP is :math:`w = (f, m)`, world axes, moment about the sole origin
(the centre of the sole's bottom face, :mod:`wbc.model.description`). The rows are written in
the ground frame under the sole (flat, at the sole's yaw: :func:`ground_frame_of_sole`; any
rotation can be given to :meth:`ContactWrenchCone.set_sole_rotation`),
:math:`w^s = (R^T f, R^T m)` with R that frame's rotation (to world), so
:math:`C = C^s\\,\\mathrm{diag}(R^T, R^T)` is rebuilt each update. In the sole frame, with
X, Y the half length and half width of the rectangular sole [m] and μ the friction coefficient:

1. unilateral contact (1 row): :math:`f_{min} \\le f_z \\le f_{max}` [N];
2. COP in the sole rectangle (4 rows): the COP is :math:`p = (-m_y/f_z,\\; m_x/f_z)`, so
   :math:`|m_x| \\le Y f_z` and :math:`|m_y| \\le X f_z`;
3. friction pyramid with n facets (n rows):
   :math:`\\cos(2\\pi k/n) f_x + \\sin(2\\pi k/n) f_y \\le \\mu\\cos(\\pi/n)\\, f_z`, a regular
   n-gon whose vertices lie on the cone :math:`\\lVert f_t\\rVert = \\mu f_z` (inner approximation);
4. yaw moment (``yaw="caron"``, 8 rows, plus 4 rows when n ≠ 4): the exact rows of Caron,
   Pham and Nakamura (ICRA 2015, "Stability of surface contacts for humanoid robots") for a
   rectangle whose four corners carry forces inside square pyramids
   :math:`|f_x|, |f_y| \\le \\mu_c f_z`, taken inscribed in the true cones,
   :math:`\\mu_c = \\mu/\\sqrt2`:

   .. math::
      \\tau_{min} \\le m_z \\le \\tau_{max}, \\quad
      \\tau_{min} = -\\mu_c (X + Y) f_z + |Y f_x - \\mu_c m_x| + |X f_y - \\mu_c m_y|, \\quad
      \\tau_{max} = \\mu_c (X + Y) f_z - |Y f_x + \\mu_c m_x| - |X f_y + \\mu_c m_y|,

   each absolute value expanded into its two signs. These rows are exact only together with the
   square friction rows :math:`|f_x|, |f_y| \\le \\mu_c f_z` (outside that square they
   over-estimate the yaw moment the corners can produce), so for n ≠ 4 those four rows are added
   and the friction set is the n-gon ∩ square (so with yaw rows, n > 4 gains little). Then
   every accepted wrench is produced by forces at the sole corners inside the friction cones:
   a conservative (inner) model of the contact.
   With n = 4 the set is exactly Caron's cone. ``yaw="none"`` leaves :math:`m_z` free (not
   conservative: only when the foot's yaw is held otherwise).

:meth:`ContactWrenchCone.set_active` ``(False)`` relaxes every row (:math:`-\\infty, +\\infty`)
for an unloaded or swing foot. The strategies then take that foot's wrench out of the dynamics
and the tasks and let a regularisation hold it at zero: bounding it to zero (lb = ub = 0) made
quadprog fail, and keeping the cone active with :math:`f_{max} = 0` (which pins every component
to 0, all but :math:`m_z` with ``yaw="none"``, through many degenerate rows) made ProxQP report
the problem primal infeasible. The row count never changes.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Literal

import numpy as np

from wbc.balance.contact_plan import ContactPlan, Phase
from wbc.balance.layer import BalanceOutput
from wbc.config.cone import ConeParams
from wbc.exceptions import WbcError
from wbc.model.robot_model import RobotModel
from wbc.qp.layout import VariableLayout
from wbc.qp.records import Inequality

__all__ = [
    "ContactWrenchCone",
    "ground_frame_of_sole",
    "make_cones",
    "sole_frame_cone_rows",
    "stance_force_bounds",
    "stance_min_force",
    "update_cones",
]

_YAW_MODES = ("caron", "none")


def ground_frame_of_sole(model: RobotModel, foot: int) -> np.ndarray:
    """Rotation (3, 3) of the ground frame under a sole: flat (z = the ground normal), at the
    sole's yaw.

    :meth:`ContactWrenchCone.update` writes the cone in this frame, not in the sole's own:
    friction and unilaterality are about the ground's normal. In a tilted sole's frame the cone
    let a foot that had rolled 9° after a wide step push with |f_t|/f_n = 0.71 against the
    ground (its cone's 0.49 met in the sole frame).
    """
    R = model.sole_placements_world[foot].rotation
    yaw = math.atan2(R[1, 0], R[0, 0])
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def sole_frame_cone_rows(
    half_size: tuple[float, float],
    mu: float,
    n_facets: int,
    yaw: str = "caron",
) -> np.ndarray:
    """Rows :math:`C^s` (m, 6) of the cone in the sole frame, all of the form :math:`C^s w^s \\le 0`
    except row 0 (:math:`f_z`, bounded by :math:`[f_{min}, f_{max}]`).

    Args:
        half_size: (X, Y) half length along sole x, half width along sole y [m].
        mu: friction coefficient [-].
        n_facets: facets of the friction pyramid.
        yaw: ``"caron"`` or ``"none"``.
    """
    X, Y = half_size
    rows: list[list[float]] = [[0.0, 0.0, 1.0, 0.0, 0.0, 0.0]]
    rows += [
        [0.0, 0.0, -Y, 1.0, 0.0, 0.0],  # m_x <= Y f_z
        [0.0, 0.0, -Y, -1.0, 0.0, 0.0],  # -m_x <= Y f_z
        [0.0, 0.0, -X, 0.0, 1.0, 0.0],  # m_y <= X f_z
        [0.0, 0.0, -X, 0.0, -1.0, 0.0],  # -m_y <= X f_z
    ]
    bound = mu * np.cos(np.pi / n_facets)
    for k in range(n_facets):
        angle = 2.0 * np.pi * k / n_facets
        rows.append([np.cos(angle), np.sin(angle), -bound, 0.0, 0.0, 0.0])
    if yaw == "caron":
        mu_c = mu / np.sqrt(2.0)
        if n_facets != 4:
            rows += [
                [1.0, 0.0, -mu_c, 0.0, 0.0, 0.0],
                [-1.0, 0.0, -mu_c, 0.0, 0.0, 0.0],
                [0.0, 1.0, -mu_c, 0.0, 0.0, 0.0],
                [0.0, -1.0, -mu_c, 0.0, 0.0, 0.0],
            ]
        for s1 in (1.0, -1.0):
            for s2 in (1.0, -1.0):
                # -m_z - mu_c (X+Y) f_z + s1 (Y f_x - mu_c m_x) + s2 (X f_y - mu_c m_y) <= 0
                rows.append([s1 * Y, s2 * X, -mu_c * (X + Y), -s1 * mu_c, -s2 * mu_c, -1.0])
                # m_z - mu_c (X+Y) f_z + s1 (Y f_x + mu_c m_x) + s2 (X f_y + mu_c m_y) <= 0
                rows.append([s1 * Y, s2 * X, -mu_c * (X + Y), s1 * mu_c, s2 * mu_c, 1.0])
    return np.array(rows)


class ContactWrenchCone:
    """Contact wrench cone of one rectangular sole (see the module docstring).

    Args:
        layout: decision-vector layout (uses ``w{foot}``).
        foot: sole index (0 = left, 1 = right).
        half_size: (X, Y) half length along sole x, half width along sole y [m], > 0
            (:meth:`wbc.model.robot.Robot.sole_half_size`).
        mu: friction coefficient [-], > 0.
        n_facets: facets of the friction pyramid, >= 3.
        f_min: minimum normal force [N], >= 0.
        f_max: maximum normal force [N], >= f_min (inf: none).
        yaw: ``"caron"`` (exact rectangular-sole yaw rows) or ``"none"``.
        name: label (default ``cwc{foot}``).

    Attributes:
        inequality: the preallocated record (C (m, n), l (m,), u (m,)).
        rows_sole: :math:`C^s` (m, 6), rows in the sole frame.

    Raises:
        WbcError: a parameter out of range (the message names it and its valid range).
    """

    def __init__(
        self,
        layout: VariableLayout,
        foot: int,
        half_size: tuple[float, float],
        mu: float,
        n_facets: int = 4,
        f_min: float = 0.0,
        f_max: float = np.inf,
        yaw: Literal["caron", "none"] = "caron",
        name: str | None = None,
    ) -> None:
        label = name or f"cwc{foot}"
        if isinstance(foot, bool) or not isinstance(foot, int | np.integer) or foot < 0:
            raise WbcError(f"{label}: foot must be an index >= 0, got {foot!r}")
        if len(half_size) != 2 or not all(np.isfinite(h) and h > 0.0 for h in half_size):
            raise WbcError(f"{label}: half_size must be two finite lengths > 0 [m], {half_size}")
        if not (np.isfinite(mu) and mu > 0.0):
            raise WbcError(f"{label}: friction coefficient mu must be finite and > 0, got {mu}")
        if isinstance(n_facets, bool) or not isinstance(n_facets, int | np.integer):
            raise WbcError(f"{label}: n_facets must be an integer >= 3, got {n_facets!r}")
        if n_facets < 3:
            raise WbcError(f"{label}: n_facets must be >= 3, got {n_facets}")
        if yaw not in _YAW_MODES:
            raise WbcError(f"{label}: yaw mode {yaw!r} unknown; modes are: {', '.join(_YAW_MODES)}")
        self.layout = layout
        self.foot = int(foot)
        self.half_size = (float(half_size[0]), float(half_size[1]))
        self.mu = float(mu)
        self.n_facets = int(n_facets)
        self.yaw = yaw
        self._block = layout.wrench(self.foot)
        self.rows_sole = sole_frame_cone_rows(self.half_size, self.mu, self.n_facets, yaw)
        m = self.rows_sole.shape[0]
        self.inequality = Inequality.zeros(label, m, layout.size)
        self._l_active = np.full(m, -np.inf)
        self._u_active = np.zeros(m)
        self.f_min, self.f_max = 0.0, np.inf
        self._active = True
        self._state: tuple[bool, float] | None = None  # what set_stance last applied
        self.set_normal_force_bounds(f_min, f_max)
        self.set_active(True)  # every row's bounds
        self._rotation = np.zeros((6, 6))
        # diag(R_z^T, R_z^T) of update's ground frame, a yaw: only the (x, y) entries change
        self._rotation_z = np.eye(6)
        self._block_in = self.inequality.C  # the C whose wrench block view is held
        self._C_block = self._block_in[:, self._block]  # (m, 6) view
        self.set_sole_rotation(np.eye(3))

    @property
    def name(self) -> str:
        """Label of the constraint."""
        return self.inequality.name

    @property
    def rows(self) -> int:
        """Row count (fixed)."""
        return self.inequality.rows

    @property
    def active(self) -> bool:
        """Whether the rows bound the wrench (False: relaxed)."""
        return self._active

    def set_normal_force_bounds(self, f_min: float, f_max: float = np.inf) -> None:
        """Normal force bounds [N]: :math:`0 \\le f_{min} \\le f_{max}` (f_max may be inf)."""
        f_min, f_max = float(f_min), float(f_max)
        if not (math.isfinite(f_min) and f_min >= 0.0):
            raise WbcError(f"{self.name}: f_min must be finite and >= 0 [N], got {f_min}")
        if math.isnan(f_max) or f_max < f_min:
            raise WbcError(f"{self.name}: f_max must be >= f_min = {f_min} [N], got {f_max}")
        self.f_min, self.f_max = f_min, f_max
        self._l_active[0] = f_min
        self._u_active[0] = f_max
        self._state = None
        if self._active:  # the other rows are already the active ones (set_active)
            self.inequality.l[0] = f_min
            self.inequality.u[0] = f_max

    def set_active(self, active: bool) -> None:
        """Bound the wrench (True) or relax every row (False); the shape stays."""
        self._active = bool(active)
        self._state = None
        if self._active:
            self.inequality.l[:] = self._l_active
            self.inequality.u[:] = self._u_active
        else:
            self.inequality.relax()

    def set_stance(self, active: bool, f_min: float, f_max: float = math.inf) -> None:
        """:meth:`set_normal_force_bounds` ``(f_min, f_max)`` and :meth:`set_active`
        ``(active)``, skipped when all are what the last call set (the per-tick path of a
        strategy)."""
        state = (bool(active), float(f_min), float(f_max))
        last = self._state
        if last is None or last[0] != state[0]:
            self.set_normal_force_bounds(f_min, f_max)
            self.set_active(active)
        elif last[1] != state[1] or last[2] != state[2]:  # only f_z's bounds change
            self.set_normal_force_bounds(f_min, f_max)
        self._state = state

    def set_sole_rotation(self, rotation_sole_to_world: np.ndarray) -> Inequality:
        """Rewrite C for a sole rotation R (3, 3): :math:`C = C^s\\,\\mathrm{diag}(R^T, R^T)`."""
        rotation = self._rotation  # diag(R^T, R^T) (6, 6), zero off the diagonal blocks
        R_T = rotation_sole_to_world.T
        rotation[:3, :3] = R_T
        rotation[3:, 3:] = R_T
        np.matmul(self.rows_sole, rotation, out=self.inequality.C[:, self._block])
        return self.inequality

    def update(self, model: RobotModel) -> Inequality:
        """Rotate the rows into the ground frame under the sole (:func:`ground_frame_of_sole`);
        returns :attr:`inequality`."""
        rotations = model.sole_rotations
        if self.foot >= len(rotations):
            raise WbcError(
                f"{self.name}: foot {self.foot} out of range; the model has {len(rotations)} soles"
            )
        R = rotations[self.foot]  # sole to world; its yaw as in ground_frame_of_sole
        yaw = math.atan2(R[1, 0], R[0, 0])
        c, s = math.cos(yaw), math.sin(yaw)
        rotation = self._rotation_z  # R_z^T = [[c, s, 0], [-s, c, 0], [0, 0, 1]], twice
        rotation[0, 0] = rotation[1, 1] = rotation[3, 3] = rotation[4, 4] = c
        rotation[0, 1] = rotation[3, 4] = s
        rotation[1, 0] = rotation[4, 3] = -s
        C = self.inequality.C
        if C is not self._block_in:  # the block's view, per C array
            self._block_in = C
            self._C_block = C[:, self._block]
        np.matmul(self.rows_sole, rotation, out=self._C_block)
        return self.inequality


def stance_min_force(cone: ConeParams, weight: float, contacts: ContactPlan) -> float:
    """Minimum normal force of a stance foot this tick [N] (see :attr:`ConeParams.min_share`).

    Args:
        cone: cone parameters.
        weight: the robot's weight m g [N].
        contacts: this tick's contact plan.
    """
    if all(contacts.stance) and contacts.phase is Phase.DOUBLE_SUPPORT:
        return max(cone.f_min, cone.min_share * weight)
    return cone.f_min


def stance_max_forces(
    cone: ConeParams, alpha: Sequence[float], force_z: float, f_min: float, contacts: ContactPlan
) -> tuple[float, ...]:
    """Maximum normal force of each foot this tick [N] (see :attr:`ConeParams.shift_cap`).

    During a step's weight shift the foot about to lift off (the one that is not
    ``contacts.support``) gets :math:`f_{z,i} \\le \\max(f_{min}, \\alpha_i F_{act,z})`; every
    other foot, and every foot outside a weight shift, is unbounded (inf).

    Args:
        cone: cone parameters.
        alpha: the applied α of the feet (the layer's, with the stepping logic's floor) [-].
        force_z: the vertical force the layer asks of the ground, :math:`F_{act,z}` [N].
        f_min: the stance feet's minimum normal force this tick [N].
        contacts: this tick's contact plan.
    """
    n = len(contacts.stance)
    if not cone.shift_cap or contacts.phase is not Phase.WEIGHT_SHIFT or contacts.support is None:
        return (math.inf,) * n
    limits = [math.inf] * n
    for foot in range(n):
        if foot != contacts.support:
            limits[foot] = max(f_min, float(alpha[foot]) * max(force_z, 0.0))
    return tuple(limits)


def make_cones(
    layout: VariableLayout, model: RobotModel, params: ConeParams
) -> list[ContactWrenchCone]:
    """One contact wrench cone per sole on ``layout``'s wrench blocks, on the sole shrunk by
    ``params.cop_margin``."""
    hx, hy = model.robot.sole_half_size()
    half = (hx - params.cop_margin, hy - params.cop_margin)
    yaw = "caron" if params.yaw_moment else "none"
    return [
        ContactWrenchCone(layout, i, half, params.mu, params.n_facets, params.f_min, yaw=yaw)
        for i in range(len(model.sole_frame_ids))
    ]


def stance_force_bounds(
    params: ConeParams, mass: float, balance: BalanceOutput, contacts: ContactPlan
) -> tuple[float, tuple[float, ...]]:
    """(minimum normal force of a stance foot [N], maximum normal force of each foot [N]) this
    tick: :func:`stance_min_force` of the weight with the layer's g (:math:`m\\,\\omega_0^2 z`)
    and :func:`stance_max_forces` of the layer's α and vertical actuator force."""
    weight = mass * balance.omega0**2 * float(balance.com[2])
    f_min = stance_min_force(params, weight, contacts)
    return f_min, stance_max_forces(params, balance.alpha, float(balance.w_act[2]), f_min, contacts)


def update_cones(
    cones: list[ContactWrenchCone],
    params: ConeParams,
    model: RobotModel,
    balance: BalanceOutput,
    contacts: ContactPlan,
) -> None:
    """Rotate each stance foot's cone into the ground frame under its sole, relax a swing
    foot's (its rows are then free: not rotated), and set the stance feet's minimum normal
    force (with the layer's g: :math:`\\omega_0^2 z`)."""
    f_min, f_max = stance_force_bounds(params, model.mass, balance, contacts)
    for cone, on, cap in zip(cones, contacts.stance, f_max, strict=True):
        if on:
            cone.update(model)  # ground frame at the sole's yaw
        cone.set_stance(on, f_min, cap)
