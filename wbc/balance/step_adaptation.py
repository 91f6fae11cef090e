"""Step adaptation: the step's location and timing updated during the step from the measured ICP.

The paper's plan (§3.1, :mod:`wbc.balance.step_planner`) is open loop: fixed at :math:`t_0`
from eq. (7). A push that goes on after :math:`t_0`, a model error or a COP that cannot be held
move the ICP off that prediction. As in the DCM stepping literature (Englsberger et al.,
"Three-dimensional bipedal walking control based on divergent component of motion", 2015;
Khadiv et al., "Walking control based on step timing adaptation", 2020), the touchdown ICP is
predicted every tick from the *measured* ICP :math:`\\xi` and the COP :math:`p` the support
foot applies,

.. math:: \\xi_{td}(T) = p + (\\xi - p)\\,e^{\\omega_0 T}

for the time left :math:`T = t_{td} - t`, and the swing foot is sent where that ICP is the
centre of the new double-support polygon, :math:`X_{step} = 2\\xi_{td} - X_{support}` (two equal,
parallel soles: the polygon is symmetric about the midpoint of their centres), clipped to the
reachable box (or, with ``stepping.placement: capture``, placed in the box by
:func:`~wbc.balance.step_planner.place_step`). When the box clips it, an earlier touchdown
(not before the minimum swing time) can bring the clipped polygon's centre closer to
:math:`\\xi_{td}`: the time left is chosen on a grid of ``[T_min, T]`` to minimise
:math:`\\lVert\\xi_{td}(T) - (X_{support} + X_{step}(T))/2\\rVert`, keeping the planned time
unless an earlier one is better by more than ``min_gain``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from wbc.balance.lip import icp_extrapolate
from wbc.balance.step_planner import clip_step, placements
from wbc.config.balance import StepLimits

__all__ = ["StepUpdate", "adapt_step"]


@dataclass(frozen=True)
class StepUpdate:
    """The adapted step.

    Attributes:
        location: swing-sole centre, clipped to the box [m] (2,).
        t_touchdown: touchdown time [s].
        icp_touchdown: predicted ICP at touchdown, :math:`\\xi_{td}` [m] (2,).
        centre: centre of the polygon the step makes, :math:`(X_{support} + X_{step})/2`
            [m] (2,).
        error: how far the step leaves :math:`\\xi_{td}` from where the plan wants it [m]; 0
            when the box does not clip. Without the support sole's corners (``placement:
            clip``) :math:`\\lVert\\xi_{td} - centre\\rVert`; with them (``capture``)
            :math:`(1 - D)\\,h`, D the :func:`~wbc.balance.step_planner.capture_depth` of
            :math:`\\xi_{td}` in the step's polygon and h the sole's half width (0 on the segment
            between the two sole centres).
    """

    location: np.ndarray
    t_touchdown: float
    icp_touchdown: np.ndarray
    centre: np.ndarray
    error: float


def adapt_step(
    t: float,
    icp_xy: np.ndarray,
    cop_xy: np.ndarray,
    w0: float,
    t_touchdown: float,
    t_earliest: float,
    support_xy: np.ndarray,
    support_yaw: float,
    swing: int,
    limits: StepLimits,
    support_corners_xy: np.ndarray | None = None,
    *,
    grid: int = 16,
    min_gain: float = 1e-3,
) -> StepUpdate:
    """The step that puts the predicted touchdown ICP at the new polygon's centre (module
    docstring).

    Args:
        t: now [s].
        icp_xy: measured ICP (2,) [m].
        cop_xy: the support foot's COP (2,) [m], held until touchdown in the prediction.
        w0: LIP frequency [1/s].
        t_touchdown: the planned touchdown time [s].
        t_earliest: earliest touchdown time the swing allows [s] (≤ ``t_touchdown``).
        support_xy: support sole centre (2,) [m]; support_yaw: its yaw [rad].
        swing: index of the swing foot (0 left, 1 right).
        limits: the reachable box.
        support_corners_xy: the support sole's corners (4, 2) [m]: the step is placed by
            :func:`~wbc.balance.step_planner.place_step` with them (``placement:
            capture``); None: the ideal clipped to the box.
        grid: number of touchdown times tried in ``[t_earliest, t_touchdown]``.
        min_gain: an earlier touchdown is taken only if it reduces the error by this [m].
    """
    t_nominal = max(t_touchdown, t)
    t_first = min(max(t_earliest, t), t_nominal)
    earlier = (
        []
        if t_first >= t_nominal
        else [t_first + (t_nominal - t_first) * k / grid for k in range(grid)]
    )
    if support_corners_xy is not None:
        return _adapt_capture(
            t,
            icp_xy,
            cop_xy,
            w0,
            [t_nominal, *earlier],
            support_xy,
            support_yaw,
            swing,
            limits,
            support_corners_xy,
            min_gain,
        )

    def candidate(t_td: float) -> StepUpdate:
        predicted = icp_extrapolate(icp_xy, cop_xy, w0, t_td - t)
        location = clip_step(2.0 * predicted - support_xy, support_xy, support_yaw, swing, limits)
        centre = 0.5 * (np.asarray(support_xy, float) + location)
        error = math.hypot(*(predicted - centre))
        return StepUpdate(location, t_td, predicted, centre, error)

    options = [candidate(t_nominal)]
    if options[0].error > min_gain:
        options += [candidate(t_td) for t_td in earlier]
    return options[_best([o.error for o in options], min_gain)]


def _best(errors: list[float], min_gain: float) -> int:
    """Index of the touchdown time taken: the planned one (index 0) unless a later entry (an
    earlier time) has an error smaller by more than ``min_gain`` than the best so far [m]."""
    best = 0
    if errors[0] > min_gain:
        for k in range(1, len(errors)):
            if errors[k] < errors[best] - min_gain:
                best = k
    return best


def _adapt_capture(
    t: float,
    icp_xy: np.ndarray,
    cop_xy: np.ndarray,
    w0: float,
    times: list[float],
    support_xy: np.ndarray,
    support_yaw: float,
    swing: int,
    limits: StepLimits,
    support_corners_xy: np.ndarray,
    min_gain: float,
) -> StepUpdate:
    """:func:`adapt_step` with ``placement: capture``: the touchdown times ``times`` [s]
    (the planned one first) all placed at once by :func:`~wbc.balance.step_planner.placements`,
    the error :math:`(1 - D)\\,h`, the same scan as with the clip (:func:`_best`)."""
    cop = np.asarray(cop_xy, float)
    grow = np.exp(w0 * (np.asarray(times) - t))[:, None]
    predicted = (np.asarray(icp_xy, float) - cop) * grow + cop  # eq. (7) at each time
    locations, depths, half = placements(
        predicted, support_xy, support_yaw, swing, limits, support_corners_xy
    )
    errors = (np.maximum(0.0, 1.0 - depths) * half).tolist()
    best = _best(errors, min_gain)
    location = locations[best]
    centre = 0.5 * (np.asarray(support_xy, float) + location)
    return StepUpdate(location, times[best], predicted[best], centre, errors[best])
