"""BalanceLayer: the paper's ICP layer, one update per control tick (§2–§4).

Input: COM state, feet (centres, corners, which are stance feet). Output
(:class:`BalanceOutput`): ICP, SP and SZ, the case, the desired ICP (§3.1), the desired COP
(eq. 10, projected onto the SP), the correction and actuator wrenches (eqs. 12–15), the
leg-contribution coefficients α (§4) and the step plan (case 3), held from :math:`t_0` until
the stepping logic reports touchdown (:meth:`BalanceLayer.finish_step`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wbc.balance.alpha import alpha_from_beta_gamma, beta, gamma, geometric_alpha
from wbc.balance.cases import BalanceCase, classify
from wbc.balance.geometry import GeometryCache, SupportGeometry
from wbc.balance.lip import cop_for_icp_rate, correction_force, icp, omega0
from wbc.balance.polygon import ConvexPolygon
from wbc.balance.reach import reachable_com_height
from wbc.balance.step_planner import StepPlan, plan_step
from wbc.balance.wrench import actuator_wrench, correction_wrench, limit_to_support
from wbc.config.balance import BalanceParams

__all__ = ["BalanceLayer", "BalanceOutput", "FeetState"]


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
        geometry: the phase's support geometry these come from (rebuilt only when a stance
            foot moves or the contact set changes: :mod:`wbc.balance.geometry`).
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
    geometry: SupportGeometry | None = None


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
        p = self.params
        self.geometry = GeometryCache(p.sz_ratio, p.cop_margin, p.geometry_tolerance)

    def reset(self, z_ref: float | None = None) -> None:
        """Forget the step plan; hold ``z_ref`` (or the next COM height seen)."""
        self.plan = None
        self.z_ref = z_ref
        self.geometry.reset()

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
        geometry = self.geometry.get(feet.corners_xy, feet.stance)
        sp, sz = geometry.sp, geometry.sz
        soles_inner, sp_inner = geometry.soles_inner, geometry.sp_inner
        case = classify(xi, sp, sz)
        double = all(feet.stance)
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
            geometry=geometry,
        )
