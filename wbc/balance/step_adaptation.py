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
reachable box. When the box clips it, an earlier touchdown (not before the minimum swing
time) can bring the clipped polygon's centre closer to :math:`\\xi_{td}`: the time left is
chosen on a grid of ``[T_min, T]`` to minimise :math:`\\lVert\\xi_{td}(T) - (X_{support} +
X_{step}(T))/2\\rVert`, keeping the planned time unless an earlier one is better by more than
``min_gain``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from wbc.balance.lip import icp_extrapolate
from wbc.balance.step_planner import clip_step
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
        error: :math:`\\lVert\\xi_{td} - centre\\rVert` [m]; 0 when the box does not clip.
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
        grid: number of touchdown times tried in ``[t_earliest, t_touchdown]``.
        min_gain: an earlier touchdown is taken only if it reduces the error by this [m].
    """
    t_nominal = max(t_touchdown, t)
    t_first = min(max(t_earliest, t), t_nominal)

    def candidate(t_td: float) -> StepUpdate:
        predicted = icp_extrapolate(icp_xy, cop_xy, w0, t_td - t)
        location = clip_step(2.0 * predicted - support_xy, support_xy, support_yaw, swing, limits)
        centre = 0.5 * (np.asarray(support_xy, float) + location)
        error = math.hypot(*(predicted - centre))
        return StepUpdate(location, t_td, predicted, centre, error)

    best = candidate(t_nominal)
    if best.error <= min_gain or t_first >= t_nominal:
        return best
    for k in range(grid):
        t_td = t_first + (t_nominal - t_first) * k / grid
        option = candidate(t_td)
        if option.error < best.error - min_gain:
            best = option
    return best
