"""The physical limit: capture region of the ideal linear inverted pendulum (LIP), in closed form.

For the robot's mass m, COM height z (:math:`\\omega = \\sqrt{g/z}`), stance and push duration
T, a horizontal push of impulse J in direction u (constant force F = J u / T on [0, T]) starting
from rest (ICP :math:`\\xi_0` = COM ground projection) moves the ICP as

.. math::
   \\dot\\xi = \\omega(\\xi - p) + \\frac{F}{m\\omega}, \\qquad
   \\xi(t) = e^{\\omega t}\\xi_0 - \\int_0^t \\omega e^{\\omega(t-s)} p(s)\\,ds
            + \\frac{F}{m\\omega^2}\\left(e^{\\omega t} - e^{\\omega(t - \\min(t, T))}\\right)

(for constant p and t = T: :math:`\\xi(T) = p + (\\xi_0 - p)e^{\\omega T} + F/(m\\omega^2)
(e^{\\omega T} - 1)`). The robot is captured when the ICP is inside the support polygon once the
push is over (the COP can then be held on it). With the controller's own limits:

* **in place**: the COP p stays in the double-support polygon SP. Since the reachable set is
  convex, a constant p loses nothing, and :math:`\\xi(T) \\in SP` for some p ⇔
  :math:`J \\kappa_0 u \\in e^{\\omega T}(SP - \\xi_0)`, :math:`\\kappa_0 = (e^{\\omega T} - 1)
  / (T m \\omega^2)`: :math:`J_0(\\theta) = e^{\\omega T} \\rho_{SP - \\xi_0}(\\theta) / \\kappa_0`
  with ρ the distance from the origin to the polygon's boundary along u.
* **one step** with support foot k: planned at the push's start (the ideal knows the push), the
  COP in SP until lift-off :math:`t_l`, then in the support sole :math:`S_k`; touchdown at
  :math:`t_e = \\max(t_l + t_{swing}, t_s)` (the stepping logic's minimum swing time and eq. 7's
  minimum step time), :math:`t_l \\ge \\max(0, t_s - t_{swing})`, :math:`t_e \\ge T`. The swing
  sole lands at an offset δ in the step planner's box :math:`B_k`
  (:class:`~wbc.config.balance.StepLimits`, support foot frame); the new SP is
  :math:`\\mathrm{hull}(S_k \\cup S_k + \\delta) = S_k \\oplus [0, \\delta]`, and their union over
  δ is :math:`R_k = S_k \\oplus \\mathrm{hull}(\\{0\\} \\cup B_k)`. Captured ⇔

  .. math:: J \\kappa u \\in R_k \\oplus c_1 SP \\oplus c_2 S_k - e^{\\omega t_e}\\xi_0,\\quad
     c_1 = e^{\\omega t_e} - e^{\\omega (t_e - t_l)},\\ c_2 = e^{\\omega(t_e - t_l)} - 1,\\
     \\kappa = \\frac{e^{\\omega T} - 1}{T m \\omega^2} e^{\\omega (t_e - T)}

  (Minkowski sums of convex polygons), maximised over k and a grid of :math:`t_l`.

* **two steps** (``steps=2``): the first as above up to its touchdown :math:`t_1` (on offset
  δ ∈ :math:`B_k`, no capture asked then), the second lifted at once, the COP in the landed
  sole :math:`S_k + \\delta` until its touchdown :math:`t_2 = t_1 + \\max(t_{swing}, t_s)`
  (each step with the same minimum times), :math:`t_2 \\ge T`, landing at δ₂ in the box of
  the new support, :math:`B_j`. The final SP is :math:`S_k + \\delta + [0, \\delta_2]`, and,
  since δ enters linearly through the final polygon and the COP in the landed sole,

  .. math:: J \\kappa_2 u \\in (1 + c_2 + c_3) S_k \\oplus c_1 SP \\oplus (1 + c_3) B_k \\oplus
     \\mathrm{hull}(\\{0\\} \\cup B_j) - e^{\\omega t_2}\\xi_0

  with :math:`c_1 = e^{\\omega t_2} - e^{\\omega(t_2 - t_l)}`, :math:`c_2 = e^{\\omega(t_2 -
  t_l)} - e^{\\omega(t_2 - t_1)}`, :math:`c_3 = e^{\\omega(t_2 - t_1)} - 1`. No double support
  between the steps (a lower bound of the ideal's two-step set).

The limit :math:`J_{LIP}(\\theta)` is the largest J of the interval of captured impulses that
starts at 0 (the union of the in-place and one-step sets along the ray; with ``steps=2`` the
two-step sets too).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from wbc.balance.polygon import ConvexPolygon
from wbc.config.balance import StepLimits
from wbc.config.scenario import Scenario
from wbc.config.strategies import AlphaSplitConfig, WbcQpConfig, WrenchQpConfig
from wbc.model.description import SOLE_FRAMES
from wbc.model.robot import Robot
from wbc.model.stance import compute_stance

__all__ = [
    "LipProblem",
    "StepCase",
    "capture_impulse",
    "capture_region",
    "lip_problem",
    "minkowski",
    "ray_interval",
]


@dataclass(frozen=True)
class StepCase:
    """One way to recover: in place (``support`` None), or one or two steps, the first on
    ``support``.

    Attributes:
        support: support foot of the first step (0 left, 1 right), or None for in place.
        t_lift: lift-off time after the push's start [s] (in place: 0).
        t_end: time the ICP must be inside the (new) support polygon [s].
        polygon: the set Q of :math:`J\\kappa u` that are captured [m].
        kappa: ICP displacement per impulse, κ [m/(N s)].
        steps: steps taken (0, 1 or 2).
    """

    support: int | None
    t_lift: float
    t_end: float
    polygon: ConvexPolygon
    kappa: float
    steps: int = 1


@dataclass(frozen=True)
class LipProblem:
    """The ideal LIP of one robot, stance and push duration, with the controller's limits.

    Attributes:
        mass: total mass m [kg].
        omega: :math:`\\omega = \\sqrt{g / z_{COM}}` [1/s].
        icp0: ICP at rest = COM ground projection (2,) [m].
        soles: sole rectangles, world (left, right) [m].
        sole_yaws: their yaws [rad].
        push_duration: T [s].
        step_limits: the step planner's box.
        t_s: minimum step time of eq. (7) [s].
        swing_duration: minimum swing time [s].
        lift_grid: lift-off times searched after the earliest one [s].
    """

    mass: float
    omega: float
    icp0: np.ndarray
    soles: tuple[ConvexPolygon, ConvexPolygon]
    sole_yaws: tuple[float, float]
    push_duration: float
    step_limits: StepLimits
    t_s: float
    swing_duration: float
    lift_grid: tuple[float, ...] = tuple(0.01 * k for k in range(61))

    @property
    def support_polygon(self) -> ConvexPolygon:
        """Double-support polygon: hull of both soles [m]."""
        return ConvexPolygon.hull(np.vstack([s.vertices for s in self.soles]))

    def step_box(self, support: int) -> ConvexPolygon:
        """Offsets δ (world axes) of the swing sole centre from the support sole centre that
        the step planner allows: forward in [-max_backward, max_forward], lateral separation
        in [min_width, max_width] on the swing foot's side (left foot at +y) [m]."""
        lim = self.step_limits
        side = 1.0 if support == 1 else -1.0  # the swing foot is the other one
        xs = (-lim.max_backward, lim.max_forward)
        ys = (side * lim.min_width, side * lim.max_width)
        local = np.array([[x, y] for x in xs for y in ys])
        c, s = math.cos(self.sole_yaws[support]), math.sin(self.sole_yaws[support])
        return ConvexPolygon.hull(local @ np.array([[c, s], [-s, c]]))  # rows: R @ local_i

    def step_region(self, support: int) -> ConvexPolygon:
        """:math:`R_k = S_k \\oplus \\mathrm{hull}(\\{0\\} \\cup B_k)`: every point some
        one-step support polygon on ``support`` contains [m]."""
        reach = ConvexPolygon.hull(np.vstack([[0.0, 0.0], self.step_box(support).vertices]))
        return minkowski(self.soles[support], reach)

    def cases(self, steps: int = 1) -> list[StepCase]:
        """The in-place case and every (support foot, lift-off time) case of one step, and of
        two steps when ``steps`` is 2."""
        if steps not in (1, 2):
            raise ValueError(f"steps must be 1 or 2, got {steps}")
        w, m, T = self.omega, self.mass, self.push_duration
        sp = self.support_polygon
        grow = math.exp(w * T)
        per_impulse = (grow - 1.0) / (T * m * w * w)
        in_place = StepCase(
            None, 0.0, T, ConvexPolygon(grow * (sp.vertices - self.icp0)), per_impulse, 0
        )
        out = [in_place]
        earliest = max(0.0, self.t_s - self.swing_duration)
        second = max(self.swing_duration, self.t_s)
        for support in (0, 1):
            region = self.step_region(support)
            reach_next = ConvexPolygon.hull(
                np.vstack([[0.0, 0.0], self.step_box(1 - support).vertices])
            )
            for extra in self.lift_grid:
                t_lift = earliest + extra
                t_end = max(t_lift + self.swing_duration, self.t_s, T)
                c1 = math.exp(w * t_end) - math.exp(w * (t_end - t_lift))
                c2 = math.exp(w * (t_end - t_lift)) - 1.0
                q = minkowski(minkowski(region, scale(sp, c1)), scale(self.soles[support], c2))
                kappa = per_impulse * math.exp(w * (t_end - T))
                shifted = ConvexPolygon(q.vertices - math.exp(w * t_end) * self.icp0)
                out.append(StepCase(support, t_lift, t_end, shifted, kappa, 1))
                if steps == 1:
                    continue
                t_1 = max(t_lift + self.swing_duration, self.t_s)
                t_2 = max(t_1 + second, T)
                c1 = math.exp(w * t_2) - math.exp(w * (t_2 - t_lift))
                c2 = math.exp(w * (t_2 - t_lift)) - math.exp(w * (t_2 - t_1))
                c3 = math.exp(w * (t_2 - t_1)) - 1.0
                q = minkowski(
                    minkowski(scale(self.soles[support], 1.0 + c2 + c3), scale(sp, c1)),
                    minkowski(scale(self.step_box(support), 1.0 + c3), reach_next),
                )
                shifted = ConvexPolygon(q.vertices - math.exp(w * t_2) * self.icp0)
                out.append(
                    StepCase(
                        support, t_lift, t_2, shifted, per_impulse * math.exp(w * (t_2 - T)), 2
                    )
                )
        return out


def scale(polygon: ConvexPolygon, factor: float) -> ConvexPolygon:
    """``factor`` · polygon (about the origin), factor ≥ 0."""
    return ConvexPolygon(factor * polygon.vertices)


def minkowski(a: ConvexPolygon, b: ConvexPolygon) -> ConvexPolygon:
    """Minkowski sum :math:`a \\oplus b` of two convex polygons (hull of the vertex sums)."""
    sums = (a.vertices[:, None, :] + b.vertices[None, :, :]).reshape(-1, 2)
    return ConvexPolygon.hull(sums)


def ray_interval(polygon: ConvexPolygon, u: np.ndarray) -> tuple[float, float] | None:
    """The interval :math:`\\{t \\ge 0 : t u \\in Q\\}` of a proper convex polygon, or None.

    With the inward normals N and offsets c of Q (:math:`N_i x \\ge c_i` inside), each edge
    bounds t by :math:`t\\,N_i u \\ge c_i`.
    """
    normals, offsets = polygon.halfplanes
    lo, hi = 0.0, math.inf
    for n, c in zip(normals @ u, offsets, strict=True):
        if abs(n) < 1e-12:
            if c > 1e-12:
                return None
        elif n > 0:
            lo = max(lo, c / n)
        else:
            hi = min(hi, c / n)
    return (lo, hi) if lo <= hi else None


def capture_impulse(
    problem: LipProblem, theta: float, cases: list[StepCase] | None = None
) -> float:
    """:math:`J_{LIP}(\\theta)` [N s]: the largest impulse in direction θ (0: +x, π/2: +y)
    such that every smaller one is captured by one of ``cases`` (default: in place or with one
    step, :meth:`LipProblem.cases`)."""
    u = np.array([math.cos(theta), math.sin(theta)])
    intervals = []
    for case in cases if cases is not None else problem.cases():
        hit = ray_interval(case.polygon, u)
        if hit is not None:
            intervals.append((hit[0] / case.kappa, hit[1] / case.kappa))
    reach = 0.0
    for lo, hi in sorted(intervals):
        if lo > reach + 1e-9:
            break
        reach = max(reach, hi)
    return reach


def capture_region(problem: LipProblem, thetas: np.ndarray, steps: int = 1) -> np.ndarray:
    """:math:`J_{LIP}` [N s] at every direction of ``thetas`` [rad], with at most ``steps``
    steps (1 or 2)."""
    cases = problem.cases(steps)
    return np.array([capture_impulse(problem, float(t), cases) for t in thetas])


def lip_problem(
    robot: Robot, scenario: Scenario, push_duration: float, model: pin.Model | None = None
) -> LipProblem:
    """The ideal LIP of ``robot`` in ``scenario``'s stance with its balance controller's
    limits (``controller.icp.step_limits``, ``icp.t_s``, ``stepping.swing_duration``) for a
    push of ``push_duration`` [s]: COM and soles at the computed stance, the full sole
    rectangles (the physical limit: no COP margin), mass from ``model`` (the robot's own
    by default) [kg].

    Raises:
        ValueError: the scenario has no balance controller.
    """
    controller = scenario.controller
    if not isinstance(controller, AlphaSplitConfig | WrenchQpConfig | WbcQpConfig):
        raise ValueError(f"scenario {scenario.name}: no balance controller, no LIP limit")
    pin_model = model if model is not None else robot.pin_model
    stance = compute_stance(robot, width=scenario.stance.width, stagger=scenario.stance.stagger)
    data = pin_model.createData()
    com = pin.centerOfMass(pin_model, data, stance.q)
    pin.framesForwardKinematics(pin_model, data, stance.q)
    hx, hy = robot.sole_half_size()
    corners = np.array([[hx, hy], [-hx, hy], [-hx, -hy], [hx, -hy]])
    soles, yaws = [], []
    for name in SOLE_FRAMES:
        placement = data.oMf[pin_model.getFrameId(name)]
        R = placement.rotation
        soles.append(ConvexPolygon.hull(placement.translation[:2] + corners @ R[:2, :2].T))
        yaws.append(math.atan2(R[1, 0], R[0, 0]))
    ground = float(np.mean([data.oMf[pin_model.getFrameId(f)].translation[2] for f in SOLE_FRAMES]))
    icp = controller.icp
    return LipProblem(
        mass=float(pin.computeTotalMass(pin_model)),
        omega=math.sqrt(icp.g / (com[2] - ground)),
        icp0=com[:2].copy(),
        soles=(soles[0], soles[1]),
        sole_yaws=(yaws[0], yaws[1]),
        push_duration=push_duration,
        step_limits=icp.step_limits,
        t_s=icp.t_s,
        swing_duration=controller.stepping.swing_duration,
    )
