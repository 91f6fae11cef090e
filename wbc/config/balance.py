"""Parameters of the paper's ICP layer and of its step planner (one record each, used as is by
:class:`wbc.balance.layer.BalanceLayer` and read from a scenario's ``controller.icp``)."""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from wbc.config.fields import (
    Bool,
    Fraction,
    NonNegativeFloat,
    PositiveFloat,
    Record,
    number,
)

__all__ = ["MAX_GRAVITY", "MAX_STEP_TIME", "BalanceParams", "StepLimits"]

MAX_STEP_TIME = 5.0
"""Longest minimal step time t_s of eq. (7) [s]. Eq. (7) extrapolates the ICP error by
:math:`e^{\\omega_0 t_s}`, about 3e7 at 5 s for exo12 (ω₀ ≈ 3.4 1/s): a step planned that far
ahead is no step (the paper's t_s is 1 s, a human step 0.3-1 s), and beyond ~200 s
``math.exp`` overflows in the middle of a run."""

MAX_GRAVITY = 30.0
"""Largest gravity g of the ICP layer [m/s²]: above any planet's surface gravity (Jupiter's is
24.8 m/s²; the plant's is 9.81); with ω₀ = √(g/z) it also keeps :math:`e^{\\omega_0 t_s}` of
eq. (7) finite."""


class StepLimits(Record):
    """Reachable, collision-free step box in the support foot's ground frame [m].

    Attributes:
        max_forward, max_backward: forward offset of the swing sole in ``[-max_backward,
            max_forward]`` [m].
        min_width, max_width: lateral separation of the soles, on the swing foot's side [m].
    """

    max_forward: PositiveFloat = 0.45
    max_backward: NonNegativeFloat = 0.25
    min_width: PositiveFloat = 0.16
    max_width: PositiveFloat = 0.40


class BalanceParams(Record):
    """Parameters of the ICP layer (the paper's values as defaults where it gives them).

    Attributes:
        k_icp: ICP gain :math:`K_{ICP}` of eq. (8) [1/s] (paper: 100).
        t_s: minimal step time of eq. (7) [s] (paper: 1), at most :data:`MAX_STEP_TIME` (5 s:
            eq. (7)'s extrapolation e^(ω₀ t_s) is then already 3e7).
        sz_ratio: SZ = SP scaled by this about its centroid (paper: 70 %).
        alpha_law: ``beta_gamma`` (§4.2, the paper's) or ``geometric`` (eq. 16).
        lam: λ < 0 of §4.2, convergence of α to 1 near the SP boundary.
        alpha_blend: β band where α's two branches are blended (0: the paper's law exactly).
        mode: ``open_loop`` (the step's desired ICP is eq. (7)'s unclipped prediction, the COP
            held open loop at X_COP,0 during the step, α = the §4.2 law as computed, clipped by
            ``alpha_split`` to what eq. (1) can realise) or
            ``closed_loop`` (the desired ICP is the centre of the clipped step's polygon, the COP
            follows eq. (10) with the time-to-touchdown gain, α follows the law through
            ``alpha_rate`` and the hold guard, and the COP is moved to where eq. (1) realises
            it with that α). ``open_loop`` is the default: the shipped QP presets fall with
            ``closed_loop``, and it trades better capture in most directions for worse in a few
            (measured in the README).
        plan_cop: the COP :math:`X_{COP,0}` of eq. (7): ``support_sole``, the support sole's
            (inner) point nearest the ICP at t0 — the COP single support can hold during the
            step — or ``t0``, the COP applied at t0 (§3.1's wording; in double support it lies
            between the feet, where the single support cannot keep it). See the README for the
            measured comparison.
        alpha_rate: largest rate of change of the applied α₀ in double support [1/s]: the
            applied α follows the §4.2 law (or, once a step is planned, full load on the support
            leg) from its last applied value, :math:`|\\Delta\\alpha_0| \\le` ``alpha_rate`` Δt.
            A contact change sets it (single support: 1 on the stance leg).
        alpha_shift_rate: the same limit [1/s] once a step is planned (the weight shift to the
            support leg before lift-off, which waits for the measured unloading of the swing
            foot).
        alpha_hold_gain: the applied α is kept in the interval where eq. (1) can still realise
            the COP of eq. (10) with this gain :math:`K_h` [1/s] (projected onto the inner SP),
            while no step is planned: the law may move the load, but not so far that the COP
            loses the authority to bring the ICP back toward the SZ at rate :math:`K_h`. 0 turns
            the guard off (the law through the rate limit alone: then the paper's push 2, scaled
            by 0.8, left the SP and the run fell after a step; see the README).
        alpha_min: smallest share of each foot in double support while no step is planned
            (the law's target is kept in [alpha_min, 1 − alpha_min]): an unloaded stance foot has
            no friction to hold it (one slid 12 cm in MuJoCo after a step). The desired COP is
            then moved to the nearest point eq. (1) can realise with the applied α
            (:func:`wbc.balance.geometry.realisable_cop`).
        cop_margin: the desired COP is projected onto the SP shrunk by this margin [m], so that
            no foot is asked to press on its very edge (where it starts to tip).
        step_cop_margin: during a step's single support, the desired COP is kept this much further
            inside the support sole [m] (on top of ``cop_margin``); 0 by default, 0.04 in the
            ``alpha_split`` scenarios. With ``mode: open_loop`` the COP held through the step,
            :math:`X_{COP,0}` of eq. (7) with ``plan_cop: support_sole``, is the support sole's
            point nearest the ICP in the sole shrunk by this margin. The closed-loop COP of eq. (10)
            with the time-to-touchdown gain sits on the sole's edge through most of the swing once
            the weight shift has let the ICP run ahead; with ``alpha_split`` (exact inverse
            dynamics, nothing keeps the foot from tipping) exo12 then fell forward after touchdown
            (paper scenario x 0.8 with 0 and 0.01 m; 500 N x 0.075 s from rest with 0 to 0.02 m) and
            stood with 0.03–0.04 m; the QP strategies, whose contact constraints hold the foot,
            stand with 0 and fell with 0.04 m after the paper scenario's push 3 (see the README).
        trunk_priority: when the trunk moment and the correction force together ask for a COP
            outside the SP, keep the moment and reduce the force (True), or keep the force.
        icp_priority_in_step: during a step, keep the correction force even with
            ``trunk_priority`` (with the trunk first during the swing too, the ICP ran 11 cm
            past the planned polygon centre and isolated 450 N / 600 N pushes ended in falls).
        kz, dz: COM height PD of :math:`W_{dyn}` [1/s², 1/s].
        leg_extension: κ of :mod:`wbc.balance.reach`: the held COM height is lowered where the
            stance legs would extend beyond this fraction of their straight length once the
            COM is over the ICP (exo12's standing knee bend of 0.7 rad is κ = 0.94).
        max_lowering: the most the COM height may be lowered for the legs' reach [m].
        k_rot, d_rot: trunk orientation PD of :math:`W_{dyn}` [N m/rad, N m s/rad].
        g: gravity [m/s²], at most :data:`MAX_GRAVITY` (30: above any planet's).
        geometry_tolerance: the support geometry (SP, SZ, inner soles, realisable α) is kept
            as it is until a stance sole's corner moves more than this [m]
            (:class:`wbc.balance.geometry.GeometryCache`; 0: refreshed whenever a stance foot
            moved, equal to a fresh computation to round-off). In MuJoCo a loaded stance sole's
            corners creep by a median 1.3 µm per 1 ms tick (exo12 wbc_qp preset), so with 0
            the geometry is refreshed on every tick; 1e-5 m (1/1000 of the default COP margin)
            skips most refreshes. When this was set, the exo12 wbc_qp preset's push 3 sat at a
            bifurcation: a geometry error of 3e-5 m (or the push scaled by 1.001) turned its
            3-step recovery into a 2-step one (the preset now stands through it without a
            step, since ``momentum: centroidal``).
        step_limits: reachable step box.
        disturbance: ``none`` (the paper's eq. 10) or ``observed``: the ICP's disturbance rate
            :math:`\\delta` is estimated every tick from the residual of the ICP dynamics with
            the last desired COP (:class:`wbc.balance.disturbance.IcpDisturbanceObserver`) and
            :math:`\\delta/\\omega_0` is added to the COP of eq. (10) while no step is planned,
            so that the COP answers a push at once, even inside the SZ. The robot presets set
            ``observed``; the default comparison (exo12, 16 directions) went from 22 to 28 %
            of the LIP's region (alpha_split), 24 → 29 % (wrench_qp), 24 → 32 % (wbc_qp); see
            the README.
        disturbance_time_constant: time constant τ of the observer's low-pass [s].
        momentum: what the ICP is computed from. ``linear`` (eq. 2, the paper's): the COM
            velocity alone. ``centroidal``: with the centroidal angular momentum L [kg m²/s]
            added as the linear momentum its removal through the ground gives,
            :math:`\\xi = c + (\\dot c + (L_y, -L_x)/(m z))/\\omega_0`
            (:func:`wbc.balance.lip.icp_with_angular_momentum`): a push above the COM leaves
            the body spinning, and stopping the spin moves the COM on by L/(m z). See the
            README for the measured comparison.
        step_cop: the COP of a step with ``mode: open_loop``, from its plan to touchdown.
            ``hold`` (the paper's open loop): :math:`X_{COP,0}`, fixed at :math:`t_0`, where
            eq. (7) extrapolated from. ``follow``: the support sole's point nearest the ICP
            measured now (in the sole shrunk by ``step_cop_margin``), so that the ICP moves
            straight away from the sole, the least it can, when the push goes on after
            :math:`t_0` or the body's spin moves it sideways. With ``adaptation: icp`` the step
            is re-aimed from that COP. Measured on exo12 (README): ``wbc_qp`` 157.5° 30.0 →
            50.5 N s; ``wrench_qp``, with its yaw weight, 135° 39.2 → 42.5; it lost 0° for
            ``alpha_split``.
        swing_reach: during a step, also lower the held COM height so that the swing leg
            reaches its landing point (:mod:`wbc.balance.reach` with the swing ankle at the
            step location and the COM where the LIP puts it at touchdown,
            :func:`wbc.balance.lip.com_extrapolate_xy`, with the tick's COP held). Without it
            only the stance legs bound the height, and a long step can ask for a swing leg
            longer than the leg: exo12's ``alpha_split`` then commanded up to 265,700 N m
            (hip, 180 N m motors) in a run that stood. Measured in the README.
    """

    k_icp: PositiveFloat = 100.0
    t_s: number(gt=0, le=MAX_STEP_TIME) = 1.0
    sz_ratio: Fraction = 0.7
    alpha_law: Literal["beta_gamma", "geometric"] = "beta_gamma"
    lam: number(lt=0) = -5.0
    alpha_blend: NonNegativeFloat = 0.1
    mode: Literal["open_loop", "closed_loop"] = "open_loop"
    plan_cop: Literal["support_sole", "t0"] = "support_sole"
    alpha_rate: PositiveFloat = 5.0
    alpha_shift_rate: PositiveFloat = 10.0
    alpha_min: number(ge=0, lt=0.5) = 0.1
    alpha_hold_gain: NonNegativeFloat = 2.0
    cop_margin: NonNegativeFloat = 0.01
    step_cop_margin: NonNegativeFloat = 0.0
    trunk_priority: Bool = True
    icp_priority_in_step: Bool = True
    kz: NonNegativeFloat = 100.0
    dz: NonNegativeFloat = 20.0
    leg_extension: Fraction = 0.97
    max_lowering: NonNegativeFloat = 0.12
    k_rot: NonNegativeFloat = 800.0
    d_rot: NonNegativeFloat = 80.0
    g: number(gt=0, le=MAX_GRAVITY) = 9.81
    geometry_tolerance: NonNegativeFloat = 1e-5
    step_limits: StepLimits = Field(default_factory=StepLimits)
    disturbance: Literal["none", "observed"] = "none"
    disturbance_time_constant: PositiveFloat = 0.01
    momentum: Literal["linear", "centroidal"] = "linear"
    step_cop: Literal["hold", "follow"] = "hold"
    swing_reach: Bool = False
