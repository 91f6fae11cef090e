"""BalanceLayer: the paper's ICP layer, one update per control tick (§2–§4).

Input: COM state, feet (centres, corners, which are stance feet). Output
(:class:`BalanceOutput`): ICP, SP and SZ, the case, the desired ICP (§3.1), the desired COP
(eq. 10, moved to the nearest point eq. (1) can realise with the applied α), the correction and
actuator wrenches (eqs. 12–15), the leg-contribution coefficients α (§4) and the step plan
(case 3), held from :math:`t_0` until the stepping logic reports touchdown
(:meth:`BalanceLayer.finish_step`).

Order within a tick, and why:

1. ICP, case; in case 3 (double support, no plan yet) the step is planned with eq. (7) from
   :math:`X_{COP,0}` (``plan_cop``: the support sole's point nearest the ICP — with ``mode:
   open_loop``, which holds that COP through the step, in the sole shrunk by
   ``step_cop_margin`` — or the COP applied at :math:`t_0`, the previous tick's) and the
   desired ICP is the centre of the clipped step's polygon (:mod:`wbc.balance.step_planner`).
2. α: the §4.2 law (kept in [``alpha_min``, 1 − ``alpha_min``]) while no step is planned, full
   load on the support leg once one is (the weight shift); the applied α moves toward it by at
   most ``alpha_rate`` Δt per tick from its last applied value. With no step planned it is then
   kept where eq. (1) can still realise the COP that brings the ICP back at the rate
   ``alpha_hold_gain`` (the guard; the law alone took that authority away, see
   :class:`~wbc.config.balance.BalanceParams`). Single support: 1 on the stance leg.
3. Desired COP: eq. (10); during a step with the time-to-touchdown gain
   :func:`~wbc.balance.lip.touchdown_gain`, so that eq. (7) holds at touchdown from the ICP
   measured now (closed loop: a push that goes on after :math:`t_0` is corrected), in single
   support kept ``step_cop_margin`` further inside the support sole (``mode: open_loop``: no
   eq. (10) during a step, the COP is :math:`X_{COP,0}` held, ``step_cop: hold``, or the
   support sole's point nearest the ICP now, ``follow``). It is then
   moved to the nearest point eq. (1) can realise with the applied α
   (:class:`~wbc.balance.geometry.RealisableCop`), so that the distribution can apply α as
   it is and the COP together. With ``disturbance: observed`` and no step planned, the
   observed disturbance rate δ of the ICP adds :math:`\\delta/\\omega_0` to eq. (10)'s COP
   first (:mod:`wbc.balance.disturbance`), so the COP answers a push before the ICP leaves
   the SZ.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any, Literal

import numpy as np

from wbc.balance.alpha import alpha_from_beta_gamma, beta_gamma_xy, geometric_alpha
from wbc.balance.cases import BalanceCase, classify_xy
from wbc.balance.disturbance import IcpDisturbanceObserver
from wbc.balance.geometry import GeometryCache, RealisableCop, SupportGeometry, alpha_interval_xy
from wbc.balance.lip import (
    com_extrapolate_xy,
    cop_for_icp_rate_xy,
    correction_force_xy,
    icp_with_angular_momentum,
    omega0,
    touchdown_gain,
)
from wbc.balance.polygon import ConvexPolygon, as_xy
from wbc.balance.reach import reachable_com_height
from wbc.balance.step_planner import StepPlan, nearest_foot, plan_depth, plan_step
from wbc.balance.wrench import actuator_wrench_values, limit_to_support_values
from wbc.config.balance import BalanceParams

__all__ = ["BalanceLayer", "BalanceOutput", "FeetState"]

#: depths D of two supports' steps closer than this are a tie (the nearest foot is kept), and
#: a prediction this close to the step polygon's edge still counts as captured [-]
_DEPTH_TIE = 1e-9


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
        cop_d_raw: eq. (10) before projection (2,); cop_d: the nearest point of it eq. (1) can
            realise with ``alpha`` (2,).
        case: the §2.1 case.
        sp, sz: support polygon and stability zone.
        alpha: the applied leg coefficients (2,) (rate-limited, see the module docstring);
        alpha_law: the §4.2 law's (or eq. 16's) value this tick (2,), before the rate limit;
        beta: eq. (17) (2,); gamma: eq. (18).
        k_icp: the gain of eq. (10) used this tick [1/s] (the time-to-touchdown gain in a step).
        alpha_realised: the layer applied α itself and moved the COP to where eq. (1) realises
            it (``mode: closed_loop``); False: the distribution may still adapt α (``open_loop``).
        w_corr, w_act: wrenches about the COM (6,).
        plan: the active step plan, or None.
        feet_corners: sole corners used (one (4, 2) array per foot).
        soles_inner: each sole polygon shrunk by ``cop_margin``.
        sp_inner: hull of the stance feet's ``soles_inner``: where COPs are placed.
        geometry: the phase's support geometry these come from (rebuilt only when a stance
            foot moves or the contact set changes: :mod:`wbc.balance.geometry`).
        icp_disturbance: the observed disturbance rate δ of the ICP (x, y) [m/s]
            (:mod:`wbc.balance.disturbance`; ``icp.disturbance: observed``), else (0, 0).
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
    alpha_law: np.ndarray | None = None
    k_icp: float = 0.0
    alpha_realised: bool = False
    feet_corners: tuple[np.ndarray, ...] = ()
    soles_inner: tuple[ConvexPolygon, ...] = ()
    sp_inner: ConvexPolygon | None = None
    geometry: SupportGeometry | None = None
    icp_disturbance: tuple[float, float] = (0.0, 0.0)


def _balance_output(**fields: Any) -> BalanceOutput:
    """A :class:`BalanceOutput` from every one of its fields, set at once in the instance dict
    (the frozen dataclass's ``__init__`` sets each of its 24 fields with ``object.__setattr__``,
    most of the record's cost on a control tick; it has no post-init to run)."""
    out = object.__new__(BalanceOutput)
    out.__dict__.update(fields)
    return out


def _shrunk(sole: ConvexPolygon, margin: float) -> ConvexPolygon:
    """``sole`` shrunk by ``margin`` [m], or ``sole`` itself when nothing would be left."""
    shrunk = sole.shrunk(margin)
    return sole if shrunk.is_degenerate else shrunk


class BalanceLayer:
    """The ICP layer. Stateful for the step plan, the held COM height and the last applied α and
    desired COP.

    Args:
        mass: total mass [kg].
        params: layer parameters.
        step_placement: ``clip`` or ``capture``, the stepping's ``placement``
            (:class:`~wbc.config.stepping.SteppingParams`): how the plan at t0 places a step
            the box clips (:func:`~wbc.balance.step_planner.place_step`).
    """

    def __init__(
        self,
        mass: float,
        params: BalanceParams | None = None,
        step_placement: Literal["clip", "capture"] = "clip",
    ) -> None:
        self.mass = mass
        self.params = params or BalanceParams()
        self.step_placement = step_placement
        self.plan: StepPlan | None = None
        self.z_ref: float | None = None
        self._alpha_last: float | None = None  # α₀
        self._cop_last: np.ndarray | None = None
        self._t_last: float | None = None
        self._support_sole_cache: tuple[ConvexPolygon, ConvexPolygon] | None = None
        #: steps planned whose eq. (7) prediction the reachable step cannot capture
        #: (:attr:`StepPlan.within_reach` False), since construction or the last :meth:`reset`
        self.plans_beyond_reach = 0
        p = self.params
        self.geometry = GeometryCache(p.sz_ratio, p.cop_margin, p.geometry_tolerance)
        #: the ICP disturbance observer (``disturbance: observed``), or None
        self.observer = (
            IcpDisturbanceObserver(p.disturbance_time_constant)
            if p.disturbance == "observed"
            else None
        )

    def reset(self, z_ref: float | None = None) -> None:
        """Forget the step plan; hold ``z_ref`` (or the next COM height seen)."""
        self.plan = None
        self.z_ref = z_ref
        self._alpha_last = None
        self._cop_last = None
        self._t_last = None
        self.plans_beyond_reach = 0
        self.geometry.reset()
        if self.observer is not None:
            self.observer.reset()

    def adapt_plan(self, plan: StepPlan) -> None:
        """Replace the held step plan by its adaptation (same t0 and support; a new location,
        touchdown time and desired ICP: :meth:`wbc.control.stepping.SteppingLogic.adapt`)."""
        self.plan = plan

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
        may_step: bool = True,
        angular_momentum: np.ndarray | None = None,
    ) -> BalanceOutput:
        """One tick of the layer (see module docstring); ``may_step`` False: no new step is
        planned in case 3 (the ICP is brought back toward the SZ as in case 2).
        ``angular_momentum``: the centroidal angular momentum (3,) [kg m²/s], world axes, which
        the ICP includes with ``momentum: centroidal`` (required then; ignored with
        ``linear``).

        The ground-plane work runs on Python floats (points as x, y pairs); the output's arrays
        are built once at the end."""
        p = self.params
        cx, cy, cz = np.asarray(com, float).tolist()
        vx, vy, vz = np.asarray(comd, float).tolist()
        if self.z_ref is None:
            self.z_ref = cz
        w0 = omega0(cz, p.g)
        if p.momentum == "centroidal":
            if angular_momentum is None:
                raise ValueError("icp.momentum: centroidal needs the angular momentum")
            lx, ly, _ = np.asarray(angular_momentum, float).tolist()
            x, y = icp_with_angular_momentum((cx, cy), (vx, vy), (lx, ly), self.mass, cz, w0)
        else:
            x, y = cx + vx / w0, cy + vy / w0  # the ICP, eq. (2)
        geometry = self.geometry.get(feet.corners_xy, feet.stance)
        sp, sz = geometry.sp, geometry.sz
        soles_inner, sp_inner = geometry.soles_inner, geometry.sp_inner
        case = classify_xy(x, y, sp, sz)
        double = all(feet.stance)
        if self.plan is None and case is BalanceCase.OUTSIDE_SP and double and may_step:
            xi = np.array([x, y])
            nearest = nearest_foot(feet.centers_xy, xi)
            capture = self.step_placement == "capture"
            # capture: the support whose step captures eq. (7)'s prediction deeper (the
            # nearest foot on a tie); clip: the nearest foot, the paper's. The depth D of the
            # prediction in the step's polygon also says whether the step captures (D >= 0).
            plan: StepPlan | None = None
            depth = -math.inf
            for support in (nearest, 1 - nearest) if capture else (nearest,):
                candidate = plan_step(
                    t,
                    xi,
                    self._plan_cop(soles_inner[support], xi),
                    w0,
                    p.t_s,
                    feet.centers_xy,
                    float(feet.yaw[support]),
                    p.step_limits,
                    feet.corners_xy if capture else None,
                    support,
                )
                score = plan_depth(
                    candidate,
                    feet.centers_xy[support],
                    feet.corners_xy[support],
                    float(feet.yaw[support]),
                )
                if plan is None or score > depth + _DEPTH_TIE:
                    plan, depth = candidate, score
            assert plan is not None
            if depth < -_DEPTH_TIE:  # the prediction outside the polygon the step makes
                plan = replace(plan, within_reach=False)
                self.plans_beyond_reach += 1
            self.plan = plan
        plan = self.plan
        k_icp = p.k_icp
        open_loop = p.mode == "open_loop"
        if plan is not None and open_loop:
            x_d, y_d = as_xy(plan.icp_predicted)
        elif plan is not None:
            x_d, y_d = as_xy(plan.icp_target)
            # Eq. (10) with the gain that makes eq. (7) hold at touchdown, from the ICP now.
            k_icp = touchdown_gain(w0, plan.t_touchdown - t, p.k_icp)
        elif case is BalanceCase.OUTSIDE_SZ or case is BalanceCase.OUTSIDE_SP:
            x_d, y_d = sz.project_xy(x, y)
        else:
            x_d, y_d = x, y
        delta = (0.0, 0.0)
        shift_x = shift_y = 0.0  # δ/ω₀: eq. (10) under the observed disturbance (no step)
        if self.observer is not None:
            last = None if self._cop_last is None else as_xy(self._cop_last)
            delta = self.observer.update(t, x, y, last, w0)
            if plan is None:
                shift_x, shift_y = delta[0] / w0, delta[1] / w0
        cop_raw = cop_for_icp_rate_xy(x, y, x_d, y_d, w0, k_icp)
        cop_raw = (cop_raw[0] + shift_x, cop_raw[1] + shift_y)
        if plan is not None and open_loop:
            if p.step_cop == "follow":  # the support sole's point nearest the ICP now
                cop_raw = self._support_sole(soles_inner[plan.support]).project_xy(x, y)
            else:  # hold: open loop, where eq. (7) assumed it
                cop_raw = as_xy(plan.cop_t0)

        (f0x, f0y), (f1x, f1y) = np.asarray(feet.centers_xy, float).tolist()
        b0, gam = beta_gamma_xy(x, y, f0x, f0y, f1x, f1y, sp if double else None)
        if not double:
            alpha_law = np.array([1.0, 0.0]) if feet.stance[0] else np.array([0.0, 1.0])
        elif p.alpha_law == "geometric":
            alpha_law = geometric_alpha((cx, cy), (f0x, f0y), (f1x, f1y))
        else:
            alpha_law = alpha_from_beta_gamma(b0, gam, p.lam, p.alpha_blend)
        realisable: RealisableCop | ConvexPolygon = sp_inner
        if open_loop:
            alpha = np.array(alpha_law, float)
            cop_d = sp_inner.project_xy(*cop_raw)
        else:
            facets = geometry.alpha_facet_rows if double else None
            interval = None
            if facets is not None and plan is None and p.alpha_hold_gain > 0.0:
                hold_x, hold_y = cop_for_icp_rate_xy(x, y, x_d, y_d, w0, p.alpha_hold_gain)
                hold = (hold_x + shift_x, hold_y + shift_y)  # the same disturbance
                interval = alpha_interval_xy(facets, *sp_inner.project_xy(*hold))
            alpha_values = self._applied_alpha(t, alpha_law.tolist(), feet.stance, interval)
            alpha = np.array(alpha_values)
            realisable = RealisableCop(soles_inner, alpha_values, facets)
            if not double and plan is not None and p.step_cop_margin > 0.0:
                realisable = self._support_sole(sp_inner)
            cop_d = realisable.project_xy(*cop_raw)
        z_hold = self.z_ref
        if feet.hips_world is not None and feet.ankles_world is not None:
            z_reach = reachable_com_height(
                (cx, cy, cz),
                (x, y),
                feet.hips_world,
                feet.ankles_world,
                feet.stance,
                feet.leg_length,
                p.leg_extension,
            )
            if p.swing_reach and plan is not None:
                z_reach = min(
                    z_reach, self._swing_reach(t, feet, plan, cx, cy, cz, vx, vy, cop_d, w0)
                )
            z_hold = max(min(self.z_ref, z_reach), self.z_ref - p.max_lowering)
        force_xy = correction_force_xy(self.mass, cx, cy, cop_d[0], cop_d[1], cz, p.g)
        w_act = actuator_wrench_values(
            force_xy,
            self.mass,
            cz,
            vz,
            z_hold,
            trunk_rotation,
            np.asarray(trunk_omega_world, float).tolist(),
            p.kz,
            p.dz,
            p.k_rot,
            p.d_rot,
            p.g,
        )
        if p.trunk_priority and (plan is None or not p.icp_priority_in_step):
            w_act = limit_to_support_values(w_act, (cx, cy, cz), realisable)
        cop_d_array = np.array(cop_d)
        self._cop_last = cop_d_array
        return _balance_output(
            t=t,
            omega0=w0,
            com=np.array((cx, cy, cz)),
            comd=np.array((vx, vy, vz)),
            icp=np.array((x, y)),
            icp_d=np.array((x_d, y_d)),
            cop_d_raw=np.array(cop_raw),
            cop_d=cop_d_array,
            case=case,
            sp=sp,
            sz=sz,
            alpha=alpha,
            beta=np.array((b0, 1.0 - b0)),
            gamma=gam,
            w_corr=np.array((force_xy[0], force_xy[1], 0.0, 0.0, 0.0, 0.0)),
            w_act=np.array(w_act),
            plan=plan,
            alpha_law=alpha_law,
            k_icp=k_icp,
            alpha_realised=not open_loop,
            feet_corners=tuple(feet.corners_xy),
            soles_inner=soles_inner,
            sp_inner=sp_inner,
            geometry=geometry,
            icp_disturbance=delta,
        )

    def _plan_cop(self, sole: ConvexPolygon, xi: np.ndarray) -> np.ndarray:
        """X_COP,0 of eq. (7) for a step on ``sole`` (the support's inner sole): its point
        nearest the ICP (with ``open_loop``, which holds that COP through the step, in the
        sole shrunk by ``step_cop_margin``), or the COP applied at t0 (``plan_cop: t0``)."""
        p = self.params
        if p.plan_cop == "t0" and self._cop_last is not None:
            return self._cop_last
        if p.mode == "open_loop":
            sole = self._support_sole(sole)
        return sole.project(xi)

    def _swing_reach(
        self,
        t: float,
        feet: FeetState,
        plan: StepPlan,
        cx: float,
        cy: float,
        cz: float,
        vx: float,
        vy: float,
        cop: tuple[float, float],
        w0: float,
    ) -> float:
        """``swing_reach``: the highest COM height [m] at which the swing leg reaches its
        landing point: :func:`~wbc.balance.reach.reachable_com_height` for the swing leg alone,
        its ankle at the step location (its offset from the sole centre kept, at the support
        ankle's height) and the COM where the LIP puts it at touchdown with ``cop`` held."""
        assert feet.hips_world is not None and feet.ankles_world is not None
        swing, support = plan.swing, plan.support
        ankles = np.array(feet.ankles_world, float)
        offset = ankles[swing, :2] - np.asarray(feet.centers_xy[swing], float)
        ankles[swing, :2] = np.asarray(plan.step_location, float) + offset
        ankles[swing, 2] = ankles[support, 2]
        target = com_extrapolate_xy(
            cx, cy, vx, vy, cop[0], cop[1], w0, max(plan.t_touchdown - t, 0.0)
        )
        return reachable_com_height(
            (cx, cy, cz),
            target,
            feet.hips_world,
            ankles,
            (swing == 0, swing == 1),
            feet.leg_length,
            self.params.leg_extension,
        )

    def _support_sole(self, sole: ConvexPolygon) -> ConvexPolygon:
        """A support's inner sole shrunk by ``step_cop_margin`` (``sole`` itself with no
        margin), kept while the sole is: X_COP,0 of the plan, the ``follow`` COP and, in
        single support, the closed loop's realisable COP all use it."""
        if self.params.step_cop_margin <= 0.0:
            return sole
        cache = self._support_sole_cache
        if cache is None or cache[0] is not sole:
            cache = (sole, _shrunk(sole, self.params.step_cop_margin))
            self._support_sole_cache = cache
        return cache[1]

    def _applied_alpha(
        self,
        t: float,
        alpha_law: list[float],
        stance: tuple[bool, bool],
        hold: tuple[float, float] | None = None,
    ) -> tuple[float, float]:
        """α applied this tick (module docstring, step 2), remembered for the next one.

        .. math:: \\alpha_0(t) = \\alpha_0(t - \\Delta t)
                  + \\operatorname{clip}(\\alpha_0^{*} - \\alpha_0(t - \\Delta t),
                  -r\\Delta t, r\\Delta t)

        with :math:`\\alpha_0^*` the law kept in [``alpha_min``, 1 − ``alpha_min``] (1 on the
        support leg once a step is planned) and r = ``alpha_rate`` [1/s] (``alpha_shift_rate``
        once a step is planned); then, with no step planned, kept in ``hold``: the interval of
        α₀ where eq. (1) realises the COP of eq. (10) with ``alpha_hold_gain`` (the guard wins
        over ``alpha_min``: with the floor applied after it, the paper scenario's push 3 ended
        in a fall after three more steps).
        """
        p = self.params
        if not all(stance):
            alpha = (alpha_law[0], alpha_law[1])
        else:
            rate = p.alpha_rate
            if self.plan is not None:
                target0 = 1.0 if self.plan.support == 0 else 0.0
                rate = p.alpha_shift_rate
            else:
                target0 = min(1.0 - p.alpha_min, max(p.alpha_min, alpha_law[0]))
            last, t_last = self._alpha_last, self._t_last
            if last is None or t_last is None or t <= t_last:
                a0 = target0
            else:
                step = rate * (t - t_last)
                a0 = last + min(step, max(-step, target0 - last))
            if hold is not None:  # the COP keeps its hold on the ICP (``alpha_hold_gain``)
                a0 = min(hold[1], max(hold[0], a0))
            alpha = (a0, 1.0 - a0)
        self._alpha_last, self._t_last = alpha[0], t
        return alpha
