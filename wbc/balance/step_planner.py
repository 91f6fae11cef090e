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

__all__ = ["StepPlan", "clip_step", "plan_step"]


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


def plan_step(
    t0: float,
    icp_t0: np.ndarray,
    cop_t0: np.ndarray,
    w0: float,
    t_s: float,
    feet_xy: np.ndarray,
    support_yaw: float,
    limits: StepLimits,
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
    """
    distances = np.linalg.norm(feet_xy - icp_t0, axis=1)
    support = int(np.argmin(distances))
    swing = 1 - support
    target = icp_extrapolate(icp_t0, cop_t0, w0, t_s)
    ideal = 2.0 * target - feet_xy[support]
    location = clip_step(ideal, feet_xy[support], support_yaw, swing, limits)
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
