"""BalanceLayer: the paper's ICP layer, one update per control tick (§2–§4).

Input: COM state, feet (centres, corners, which are stance feet). Output
(:class:`BalanceOutput`): ICP, SP and SZ, the case, the desired ICP (§3.1), the desired COP
(eq. 10, projected onto the SP), the correction and actuator wrenches (eqs. 12–15), the
leg-contribution coefficients α (§4) and the step plan (case 3), held from :math:`t_0` until
the stepping logic reports touchdown (:meth:`BalanceLayer.finish_step`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from wbc.balance.alpha import alpha_from_beta_gamma, beta, gamma, geometric_alpha
from wbc.balance.cases import BalanceCase, classify
from wbc.balance.lip import cop_for_icp_rate, correction_force, icp, omega0
from wbc.balance.polygon import ConvexPolygon
from wbc.balance.reach import reachable_com_height
from wbc.balance.step_planner import StepLimits, StepPlan, plan_step
from wbc.balance.support import stability_zone, support_polygon
from wbc.balance.wrench import actuator_wrench, correction_wrench, limit_to_support

__all__ = ["BalanceLayer", "BalanceOutput", "BalanceParams", "FeetState"]


@dataclass(frozen=True)
class BalanceParams:
    """Parameters of the ICP layer (paper's values as defaults where it gives them).

    Attributes:
        k_icp: ICP gain :math:`K_{ICP}` of eq. (8) [1/s] (paper: 100).
        t_s: minimal step time of eq. (7) [s] (paper: 1).
        sz_ratio: SZ = SP scaled by this about its centroid (paper: 70 %).
        alpha_law: ``beta_gamma`` (§4.2, the paper's) or ``geometric`` (eq. 16).
        lam: λ < 0 of §4.2, convergence of α to 1 near the SP boundary.
        alpha_blend: β band where α's two branches are blended (0: the paper's law exactly).
        step_limits: reachable step box.
        cop_margin: the desired COP is projected onto the SP shrunk by this margin [m], so that
            no foot is asked to press on its very edge (where it starts to tip).
        trunk_priority: when the trunk moment and the correction force together ask for a COP
            outside the SP, keep the moment and reduce the force (True), or keep the force and
            let the moment be cut by the support (False).
        icp_priority_in_step: during a step, keep the correction force (the ICP then follows
            eq. 7 to the planned touchdown point) even with ``trunk_priority``. With the trunk
            first during the swing too, the ICP ran 11 cm past the planned polygon centre and
            isolated 450 N / 600 N pushes ended in falls; with this, both end standing.
        kz, dz: COM height PD of :math:`W_{dyn}` [1/s², 1/s].
        leg_extension: κ of :mod:`wbc.balance.reach`: the held COM height is lowered where the
            stance legs would have to extend beyond this fraction of their straight length once
            the COM is over the ICP (exo12's standing knee bend of 0.7 rad is κ = 0.94).
        max_lowering: the most the COM height may be lowered for the legs' reach [m].
        k_rot, d_rot: trunk orientation PD of :math:`W_{dyn}` [N m/rad, N m s/rad].
        g: gravity [m/s²].
    """

    k_icp: float = 100.0
    t_s: float = 1.0
    sz_ratio: float = 0.7
    alpha_law: Literal["beta_gamma", "geometric"] = "beta_gamma"
    lam: float = -5.0
    alpha_blend: float = 0.1
    step_limits: StepLimits = field(default_factory=StepLimits)
    cop_margin: float = 0.01
    trunk_priority: bool = True
    icp_priority_in_step: bool = True
    kz: float = 100.0
    dz: float = 20.0
    leg_extension: float = 0.97
    max_lowering: float = 0.12
    k_rot: float = 800.0
    d_rot: float = 80.0
    g: float = 9.81


@dataclass(frozen=True)
class FeetState:
    """Feet as the controller sees them (from the model's kinematics).

    Attributes:
        centers_xy: sole centres (2, 2) [m], index 0 left.
        corners_xy: sole corners, one (4, 2) array per foot [m].
        yaw: sole yaw angles (2,) [rad].
        stance: which feet support the robot (both in double support) (2,) bool.
        hips_world, ankles_world: hip and ankle joint centres (2, 3) [m], for the legs' reach
            (:mod:`wbc.balance.reach`); None to hold the COM height regardless.
        leg_length: hip–ankle distance of a straight leg [m].
    """

    centers_xy: np.ndarray
    corners_xy: tuple[np.ndarray, np.ndarray]
    yaw: np.ndarray
    stance: tuple[bool, bool]
    hips_world: np.ndarray | None = None
    ankles_world: np.ndarray | None = None
    leg_length: float = 0.0


@dataclass(frozen=True)
class BalanceOutput:
    """Everything the layer decided this tick (world frame, SI).

    Attributes:
        t: time [s].
        omega0: LIP frequency [1/s].
        com, comd: COM position and velocity (3,).
        icp: current ICP (2,); icp_d: desired ICP (2,).
        cop_d_raw: eq. (10) before projection (2,); cop_d: projected onto the SP (2,).
        case: the §2.1 case.
        sp, sz: support polygon and stability zone.
        alpha, beta: leg coefficients (2,); gamma: eq. (18).
        w_corr, w_act: wrenches about the COM (6,).
        plan: the active step plan, or None.
        feet_corners: sole corners used (one (4, 2) array per foot).
        soles_inner: each sole polygon shrunk by ``cop_margin``.
        sp_inner: hull of the stance feet's ``soles_inner``: where COPs are placed.
    """

    t: float
    omega0: float
    com: np.ndarray
    comd: np.ndarray
    icp: np.ndarray
    icp_d: np.ndarray
    cop_d_raw: np.ndarray
    cop_d: np.ndarray
    case: BalanceCase
    sp: ConvexPolygon
    sz: ConvexPolygon
    alpha: np.ndarray
    beta: np.ndarray
    gamma: float
    w_corr: np.ndarray
    w_act: np.ndarray
    plan: StepPlan | None
    feet_corners: tuple[np.ndarray, ...] = ()
    soles_inner: tuple[ConvexPolygon, ...] = ()
    sp_inner: ConvexPolygon | None = None


class BalanceLayer:
    """The ICP layer. Stateful only for the step plan and the held COM height.

    Args:
        mass: total mass [kg].
        params: layer parameters.
    """

    def __init__(self, mass: float, params: BalanceParams | None = None) -> None:
        self.mass = mass
        self.params = params or BalanceParams()
        self.plan: StepPlan | None = None
        self.z_ref: float | None = None

    def reset(self, z_ref: float | None = None) -> None:
        """Forget the step plan; hold ``z_ref`` (or the next COM height seen)."""
        self.plan = None
        self.z_ref = z_ref

    def finish_step(self) -> None:
        """Touchdown: release :math:`t_0` and the step location (end of §3.1's hold)."""
        self.plan = None

    def update(
        self,
        t: float,
        com: np.ndarray,
        comd: np.ndarray,
        feet: FeetState,
        trunk_rotation: np.ndarray,
        trunk_omega_world: np.ndarray,
    ) -> BalanceOutput:
        """One tick of the layer (see module docstring)."""
        p = self.params
        if self.z_ref is None:
            self.z_ref = float(com[2])
        w0 = omega0(float(com[2]), p.g)
        xi = icp(com[:2], comd[:2], w0)
        sp = support_polygon(list(feet.corners_xy), list(feet.stance))
        sz = stability_zone(sp, p.sz_ratio)
        case = classify(xi, sp, sz)
        double = all(feet.stance)

        soles_inner = tuple(ConvexPolygon.hull(c).shrunk(p.cop_margin) for c in feet.corners_xy)
        sp_inner = ConvexPolygon.hull(
            np.vstack([s.vertices for s, on in zip(soles_inner, feet.stance, strict=True) if on])
        )
        if self.plan is None and case is BalanceCase.OUTSIDE_SP and double:
            support = int(np.argmin(np.linalg.norm(feet.centers_xy - xi, axis=1)))
            # The COP eq. (7) holds during the step: the support sole's point nearest the ICP,
            # the least divergence a single support allows.
            cop0 = soles_inner[support].project(xi)
            self.plan = plan_step(
                t, xi, cop0, w0, p.t_s, feet.centers_xy, float(feet.yaw[support]), p.step_limits
            )
        if self.plan is not None:
            icp_d = self.plan.icp_target
        elif case is BalanceCase.OUTSIDE_SZ or case is BalanceCase.OUTSIDE_SP:
            icp_d = sz.project(xi)
        else:
            icp_d = xi.copy()

        cop_raw = cop_for_icp_rate(xi, icp_d, w0, p.k_icp)
        if self.plan is not None:
            # During a step the COP stays where eq. (7) assumed it, so that the ICP follows eq. (7)
            # and reaches ICP(t_s) when the foot lands. (Eq. 10 with K_ICP = 100 would pin the COP
            # at the support sole's far edge: the ICP then reached ICP(t_s) early and was 0.23 m
            # past the planned polygon centre at touchdown.)
            cop_raw = self.plan.cop_t0
        cop_d = sp_inner.project(cop_raw)
        z_hold = self.z_ref
        if feet.hips_world is not None and feet.ankles_world is not None:
            z_reach = reachable_com_height(
                com,
                xi,
                feet.hips_world,
                feet.ankles_world,
                feet.stance,
                feet.leg_length,
                p.leg_extension,
            )
            z_hold = max(min(self.z_ref, z_reach), self.z_ref - p.max_lowering)
        f_corr = correction_force(self.mass, com[:2], cop_d, float(com[2]), p.g)
        w_corr = correction_wrench(f_corr)
        w_act = actuator_wrench(
            w_corr,
            self.mass,
            float(com[2]),
            float(comd[2]),
            z_hold,
            trunk_rotation,
            trunk_omega_world,
            p.kz,
            p.dz,
            p.k_rot,
            p.d_rot,
            p.g,
        )
        if p.trunk_priority and (self.plan is None or not p.icp_priority_in_step):
            w_act = limit_to_support(w_act, com, sp_inner)

        f0, f1 = feet.centers_xy
        b = beta(xi, f0, f1)
        gam = gamma(xi, f0, f1, sp) if double else 0.0
        if not double:
            alpha = np.array([1.0, 0.0]) if feet.stance[0] else np.array([0.0, 1.0])
        elif p.alpha_law == "geometric":
            alpha = geometric_alpha(com[:2], f0, f1)
        else:
            alpha = alpha_from_beta_gamma(float(b[0]), gam, p.lam, p.alpha_blend)
        return BalanceOutput(
            t=t,
            omega0=w0,
            com=np.array(com, float),
            comd=np.array(comd, float),
            icp=xi,
            icp_d=np.asarray(icp_d, float),
            cop_d_raw=cop_raw,
            cop_d=cop_d,
            case=case,
            sp=sp,
            sz=sz,
            alpha=alpha,
            beta=b,
            gamma=gam,
            w_corr=w_corr,
            w_act=w_act,
            plan=self.plan,
            feet_corners=tuple(feet.corners_xy),
            soles_inner=soles_inner,
            sp_inner=sp_inner,
        )
