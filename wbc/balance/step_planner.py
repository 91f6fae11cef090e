"""Step planning of §3.1, case 3: extrapolate the ICP with eq. (7) and place the step.

When the ICP leaves the SP for the first time (time :math:`t_0`), with the COP held at
:math:`p_0`, the ICP at the minimal step time :math:`t_s` would be

.. math:: \\xi(t_s) = (\\xi(t_0) - p_0)\\, e^{\\omega_0 t_s} + p_0    \\quad (7)

and the step is placed so that :math:`\\xi(t_s)` is the centre of the next double-support polygon.
For two identical, equally oriented soles that polygon is centrally symmetric about the midpoint
of the sole centres, so the ideal swing-foot centre is
:math:`X_{step} = 2\\,\\xi(t_s) - X_{support}`.

Choices, following §3.1 where it speaks:

* :math:`p_0` is given by the layer (``icp.plan_cop``): the COP applied at :math:`t_0` (§3.1's
  wording) or, the default, the support sole's point nearest the ICP (the COP the single
  support can hold; measured better, see the README);
* the support leg is the one nearer the ICP at :math:`t_0` (the paper's push 3: left support);
* the ideal step is clipped to a reachable, collision-free box in the support foot's ground frame:
  forward offset in ``[-max_backward, max_forward]`` and lateral separation, on the swing foot's
  side, in ``[min_width, max_width]``. The swing sole lands parallel to the support sole;
* with ``stepping.placement: capture`` (:func:`place_step`) a clipped step is moved within the
  box when the clipped ideal captures the prediction less deeply than another reachable step:
  the ideal step of a diagonal push is often clipped sideways while its forward part is kept,
  which leaves the predicted ICP behind the new sole and outside the new polygon;
* the desired ICP during the step (``icp_target``) is the centre of the polygon the *clipped*
  step makes, :math:`\\xi^{(d)} = (X_{support} + X_{step})/2` (the hull of two equal, parallel
  soles is symmetric about that point), not eq. (7)'s prediction: when the step had to be
  clipped, the prediction lies outside the new polygon's stability zone
  (``icp_predicted`` keeps it);
* :math:`t_0`, :math:`p_0` and the step stay fixed until touchdown (§3.1).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from wbc.balance.lip import icp_extrapolate
from wbc.config.balance import StepLimits

__all__ = [
    "StepPlan",
    "capture_depth",
    "clip_step",
    "nearest_foot",
    "place_step",
    "placements",
    "plan_depth",
    "plan_step",
    "sole_half_size",
]


@dataclass(frozen=True)
class StepPlan:
    """A planned step, held from :math:`t_0` until touchdown.

    Attributes:
        t0: time the ICP left the SP [s].
        support: index of the support foot (0 left, 1 right).
        swing: index of the swing foot.
        icp_t0: ICP at t0 [m] (2,).
        cop_t0: COP held for the extrapolation [m] (2,).
        icp_predicted: :math:`\\xi(t_s)` of eq. (7) [m] (2,).
        icp_target: the desired ICP during the step, the centre of the polygon the clipped step
            makes, :math:`(X_{support} + X_{step})/2` [m] (2,); equal to ``icp_predicted`` when
            the step was not clipped.
        step_ideal: :math:`2\\xi(t_s) - X_{support}` [m] (2,).
        step_location: the clipped, reachable swing-foot centre [m] (2,).
        t_touchdown: :math:`t_0 + t_s`, the planned touchdown time [s].
        within_reach: eq. (7)'s prediction lies in the support polygon the clipped step makes
            (the hull of the support sole and the swing sole at ``step_location``); False: the
            step the box allows cannot capture the predicted ICP ("beyond reach"), and another
            step will be needed, if any can (set by the layer, which knows the soles, when the
            step is planned; ``stepping.adaptation: icp`` moves the step later and keeps this
            first verdict, which is what the count of steps planned beyond reach reports).
    """

    t0: float
    support: int
    swing: int
    icp_t0: np.ndarray
    cop_t0: np.ndarray
    icp_predicted: np.ndarray
    icp_target: np.ndarray
    step_ideal: np.ndarray
    step_location: np.ndarray
    t_touchdown: float
    within_reach: bool = True


def clip_step(
    ideal_xy: np.ndarray,
    support_xy: np.ndarray,
    support_yaw: float,
    swing: int,
    limits: StepLimits,
) -> np.ndarray:
    """``ideal_xy`` clipped to the step box of the support foot (its ground frame): forward
    offset in ``[-max_backward, max_forward]``, lateral separation on the swing foot's side
    (left foot at +y of the right one) in ``[min_width, max_width]`` [m] (2,)."""
    c, s = math.cos(support_yaw), math.sin(support_yaw)
    dx, dy = float(ideal_xy[0] - support_xy[0]), float(ideal_xy[1] - support_xy[1])
    forward, lateral = c * dx + s * dy, -s * dx + c * dy
    side = 1.0 if swing == 0 else -1.0
    forward = min(max(forward, -limits.max_backward), limits.max_forward)
    lateral = side * min(max(side * lateral, limits.min_width), limits.max_width)
    return np.array(
        [support_xy[0] + c * forward - s * lateral, support_xy[1] + s * forward + c * lateral]
    )


def capture_depth(
    point_local: np.ndarray, offsets_local: np.ndarray, half_size: tuple[float, float]
) -> np.ndarray:
    """How deep ``point_local`` lies in the double-support polygon that each step offset makes
    [-], all in the support sole's frame (origin at its centre).

    The polygon is the hull of the support sole S (half length and width ``half_size`` [m])
    and the same sole moved by the offset d, :math:`S \\oplus [0, d]`; with the sole's gauge
    :math:`g(v) = \\max(|v_x|/h_x, |v_y|/h_y)` the depth is

    .. math:: D(d) = 1 - \\min_{s \\in [0, 1]} g(q - s\\,d)

    1 on the segment between the sole centres, 0 on the polygon's boundary, negative outside.
    :math:`g(q - s d)` is convex and piecewise linear in s, so its minimum is at s = 0, s = 1,
    a zero of one term (:math:`s = q_x/d_x`, :math:`q_y/d_y`) or a crossing of the two
    (:math:`(q_x - s d_x)/h_x = \\pm (q_y - s d_y)/h_y`): all are evaluated, exactly.

    Shapes: points (..., 2) and offsets (..., n, 2) broadcast to depths (..., n); one point
    (2,) with offsets (n, 2) gives (n,)."""
    q = np.asarray(point_local, float)
    d = np.asarray(offsets_local, float)
    scale = np.array([1.0 / half_size[0], 1.0 / half_size[1]])
    a = (q * scale)[..., None, :]  # (..., 1, 2): the gauge's terms are |a - s b|
    b = d * scale  # (..., n, 2)
    num = np.concatenate([a, a[..., :1] - a[..., 1:], a[..., :1] + a[..., 1:]], axis=-1)
    den = np.concatenate([b, b[..., :1] - b[..., 1:], b[..., :1] + b[..., 1:]], axis=-1)
    s = np.zeros((*np.broadcast_shapes(num.shape, den.shape)[:-1], 6))  # s = 0 ...
    s[..., 1] = 1.0  # ... s = 1, and the four roots (0 where a term does not depend on s)
    np.divide(num, den, out=s[..., 2:], where=den != 0.0)
    np.clip(s, 0.0, 1.0, out=s)
    gauge = np.maximum(np.abs(a[..., 0:1] - s * b[..., 0:1]), np.abs(a[..., 1:2] - s * b[..., 1:2]))
    return 1.0 - gauge.min(axis=-1)


def _to_sole(yaw: float) -> np.ndarray:
    """Rotation (2, 2) from the ground plane to a sole's frame of yaw ``yaw`` [rad]: rows are
    the sole's forward and lateral axes."""
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, s], [-s, c]])


def sole_half_size(
    corners_xy: np.ndarray, centre_xy: np.ndarray, yaw: float
) -> tuple[float, float]:
    """Half length and half width [m] of a sole rectangle from its corners (4, 2), centre (2,)
    and yaw [rad], all in the world's ground plane."""
    return _sole_frame(corners_xy, centre_xy, yaw)[0]


def _sole_frame(
    corners_xy: np.ndarray, centre_xy: np.ndarray, yaw: float
) -> tuple[tuple[float, float], np.ndarray]:
    """The sole's half size [m] (:func:`sole_half_size`) and its rotation from the ground plane
    (:func:`_to_sole`), for work in the support sole's frame."""
    to_local = _to_sole(yaw)
    local = np.abs((np.asarray(corners_xy, float) - np.asarray(centre_xy, float)) @ to_local.T)
    return (float(local[:, 0].max()), float(local[:, 1].max())), to_local


def place_step(
    predicted_xy: np.ndarray,
    support_xy: np.ndarray,
    support_yaw: float,
    swing: int,
    limits: StepLimits,
    support_corners_xy: np.ndarray | None = None,
    *,
    depth_goal: float = 0.5,
    tolerance: float = 0.05,
) -> np.ndarray:
    """The swing sole's centre [m] (2,) for a predicted touchdown ICP :math:`\\xi`.

    The paper's step :math:`X = 2\\xi - X_{support}` (ξ at the centre of the new polygon),
    clipped to the box (:func:`clip_step`). Without ``support_corners_xy`` (the support sole's
    corners, world (4, 2)) that clipped step is the answer. With them, when the box clips, the
    step is chosen among 21 points of the box, evenly from the clipped ideal to the clipped ξ
    (the step that puts ξ on the new sole), by the :func:`capture_depth` D of ξ in the
    polygon each makes: of the steps whose D is at least :math:`\\min(D_{best}, D_{goal})` −
    ``tolerance``, the one nearest the ideal. So the clipped ideal is kept whenever ξ lies at
    least about half a sole inside its polygon (``depth_goal`` 0.5, in the sole's gauge) or as
    deep as any reachable step gets it; otherwise the sole moves the least toward ξ that gets
    it there (a diagonal push clipped sideways lands the sole beside the ICP, not ahead of it).
    """
    if support_corners_xy is None:
        ideal = 2.0 * np.asarray(predicted_xy, float) - np.asarray(support_xy, float)
        return clip_step(ideal, support_xy, support_yaw, swing, limits)
    return placements(
        np.asarray(predicted_xy, float)[None, :],
        support_xy,
        support_yaw,
        swing,
        limits,
        support_corners_xy,
        depth_goal=depth_goal,
        tolerance=tolerance,
    )[0][0]


def placements(
    predicted_xy: np.ndarray,
    support_xy: np.ndarray,
    support_yaw: float,
    swing: int,
    limits: StepLimits,
    support_corners_xy: np.ndarray,
    *,
    depth_goal: float = 0.5,
    tolerance: float = 0.05,
) -> tuple[np.ndarray, np.ndarray, float]:
    """:func:`place_step` with its support sole's corners for m predicted ICPs at once (m, 2)
    [m] (the step adaptation's touchdown times): the swing sole's centres (m, 2) [m], the
    :func:`capture_depth` of each predicted ICP in the polygon its step makes (m,) [-] and the
    support sole's smaller half size [m]."""
    support = np.asarray(support_xy, float)
    (hx, hy), to_local = _sole_frame(support_corners_xy, support, support_yaw)
    q = (np.asarray(predicted_xy, float) - support) @ to_local.T  # (m, 2)
    side = 1.0 if swing == 0 else -1.0
    lateral = sorted((side * limits.min_width, side * limits.max_width))
    low = np.array([-limits.max_backward, lateral[0]])
    high = np.array([limits.max_forward, lateral[1]])
    ideal = 2.0 * q
    clipped = np.clip(ideal, low, high)  # = clip_step, in the sole's frame
    if np.array_equal(clipped, ideal):  # every ideal step is reachable: the paper's steps,
        return support + ideal @ to_local, np.ones(len(q)), min(hx, hy)  # ξ on the segment
    onto = np.clip(q, low, high)
    offsets = clipped[:, None, :] + _PATH[None, :, None] * (onto - clipped)[:, None, :]
    depth = capture_depth(q, offsets, (hx, hy))  # (m, n)
    goal = np.minimum(depth.max(axis=1), depth_goal) - tolerance
    distance = np.sum((offsets - ideal[:, None, :]) ** 2, axis=-1)
    distance[depth < goal[:, None]] = np.inf
    index = np.argmin(distance, axis=1)
    rows = np.arange(len(q))
    return support + offsets[rows, index] @ to_local, depth[rows, index], min(hx, hy)


#: the candidates of :func:`placements`, from the clipped ideal (0) to the clipped ICP (1)
_PATH = np.linspace(0.0, 1.0, 21)


def nearest_foot(feet_xy: np.ndarray, point_xy: np.ndarray) -> int:
    """The foot whose centre is nearest ``point_xy`` (index 0 left), the paper's support."""
    return int(np.argmin(np.linalg.norm(np.asarray(feet_xy, float) - point_xy, axis=1)))


def plan_depth(
    plan: StepPlan, support_xy: np.ndarray, support_corners_xy: np.ndarray, yaw: float
) -> float:
    """:func:`capture_depth` [-] of the plan's predicted ICP in the polygon its step makes
    (the support sole, corners (4, 2) and yaw [rad], and the same sole at the step)."""
    support = np.asarray(support_xy, float)
    half, to_local = _sole_frame(support_corners_xy, support, yaw)
    q = (np.asarray(plan.icp_predicted, float) - support) @ to_local.T
    d = (np.asarray(plan.step_location, float) - support) @ to_local.T
    return float(capture_depth(q, d[None, :], half)[0])


def plan_step(
    t0: float,
    icp_t0: np.ndarray,
    cop_t0: np.ndarray,
    w0: float,
    t_s: float,
    feet_xy: np.ndarray,
    support_yaw: float,
    limits: StepLimits,
    feet_corners_xy: np.ndarray | None = None,
    support: int | None = None,
) -> StepPlan:
    """Plan the step (see module docstring).

    Args:
        t0: current time [s].
        icp_t0: ICP (2,) [m].
        cop_t0: the COP at t0 (2,) [m].
        w0: LIP frequency [1/s].
        t_s: minimal step time [s].
        feet_xy: foot centres (2, 2) [m], index 0 left.
        support_yaw: yaw of the support foot [rad].
        limits: reachable box.
        feet_corners_xy: the soles' corners (2, 4, 2) [m] for ``placement: capture``
            (:func:`place_step`); None: the ideal step clipped to the box.
        support: the support foot; None: the one whose centre is nearest the ICP.
    """
    if support is None:
        support = nearest_foot(feet_xy, icp_t0)
    swing = 1 - support
    target = icp_extrapolate(icp_t0, cop_t0, w0, t_s)
    ideal = 2.0 * target - feet_xy[support]
    corners = None if feet_corners_xy is None else feet_corners_xy[support]
    location = place_step(target, feet_xy[support], support_yaw, swing, limits, corners)
    return StepPlan(
        t0=t0,
        support=support,
        swing=swing,
        icp_t0=np.array(icp_t0, float),
        cop_t0=np.array(cop_t0, float),
        icp_predicted=target,
        icp_target=0.5 * (feet_xy[support] + location),
        step_ideal=ideal,
        step_location=location,
        t_touchdown=t0 + t_s,
    )
