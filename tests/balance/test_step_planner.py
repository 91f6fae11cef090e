"""Step placement of §3.1 case 3 (``wbc.balance.step_planner.plan_step``).

The extrapolated ICP is compared with a numerical integration of eq. (5) under the held COP; the
step with the centre of the next double-support polygon (scipy hull centroid of both soles) and,
when the ideal step is out of reach, with a brute-force nearest point of the reachable box; the
desired ICP is the centroid of the polygon the (clipped) step makes.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.spatial import ConvexHull

from wbc.balance.step_planner import plan_step
from wbc.config.balance import StepLimits

W0 = math.sqrt(9.81 / 0.9)
HALF = np.array([0.1, 0.05])


def rot(yaw: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s], [s, c]])


def feet(yaw: float, width: float = 0.2) -> np.ndarray:
    return np.array([rot(yaw) @ [0.0, width / 2], rot(yaw) @ [0.0, -width / 2]])


def integrate_icp(xi0: np.ndarray, cop: np.ndarray, t: float) -> np.ndarray:
    sol = solve_ivp(
        lambda _t, xi: W0 * (xi - cop), (0.0, t), xi0, method="DOP853", rtol=1e-12, atol=1e-14
    )
    return sol.y[:, -1]


def hull_centroid(points: np.ndarray) -> np.ndarray:
    """Area centroid of the hull of ``points`` by fan triangulation (scipy vertex order)."""
    v = points[ConvexHull(points).vertices]
    total, moment = 0.0, np.zeros(2)
    for i in range(1, len(v) - 1):
        u, w = v[i] - v[0], v[i + 1] - v[0]
        area = 0.5 * abs(u[0] * w[1] - u[1] * w[0])
        total += area
        moment += area * (v[0] + v[i] + v[i + 1]) / 3
    return moment / total


def sole(center: np.ndarray, yaw: float) -> np.ndarray:
    local = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]]) * HALF
    return center + local @ rot(yaw).T


@pytest.mark.parametrize(
    ("icp_local", "cop_local", "t_s", "support"),
    [
        ((0.12, 0.01), (0.1, 0.01), 0.3, 0),  # forward, slightly left: left support
        ((0.115, -0.01), (0.1, -0.01), 0.25, 1),  # forward, slightly right: right support
        ((-0.11, 0.0), (-0.1, 0.0), 0.2, 0),  # backward on the bisector (tie: first foot)
    ],
)
@pytest.mark.parametrize("yaw", [0.0, 0.7])
def test_step_inside_box_centres_next_support_on_target(
    icp_local: tuple[float, float],
    cop_local: tuple[float, float],
    t_s: float,
    support: int,
    yaw: float,
) -> None:
    R = rot(yaw)
    xy = feet(yaw)
    icp0, cop0 = R @ np.array(icp_local), R @ np.array(cop_local)
    plan = plan_step(0.4, icp0, cop0, W0, t_s, xy, yaw, StepLimits())
    d = np.linalg.norm(xy - icp0, axis=1)
    if d[0] != d[1]:
        assert plan.support == int(np.argmin(d))
    assert plan.support == support and plan.swing == 1 - support
    assert plan.t0 == 0.4
    target = integrate_icp(icp0, cop0, t_s)
    np.testing.assert_allclose(plan.icp_predicted, target, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(plan.icp_target, target, rtol=1e-10, atol=1e-12)  # not clipped
    np.testing.assert_allclose(plan.step_location, plan.step_ideal, atol=1e-12)  # not clipped
    mid = 0.5 * (plan.step_location + xy[support])
    np.testing.assert_allclose(mid, target, atol=1e-10)
    corners = np.vstack([sole(xy[support], yaw), sole(plan.step_location, yaw)])
    np.testing.assert_allclose(hull_centroid(corners), target, atol=1e-10)


def _box_nearest(
    ideal: np.ndarray, support_xy: np.ndarray, yaw: float, side: float, lim: StepLimits
) -> np.ndarray:
    """Brute force: nearest point of the reachable box (sampled in the support frame)."""
    fx = np.linspace(-lim.max_backward, lim.max_forward, 351)
    ly = side * np.linspace(lim.min_width, lim.max_width, 241)
    gx, gy = np.meshgrid(fx, ly)
    pts = support_xy + np.stack([gx.ravel(), gy.ravel()], axis=1) @ rot(yaw).T
    return pts[np.argmin(np.linalg.norm(pts - ideal, axis=1))]


@pytest.mark.parametrize("yaw", [0.0, -0.4])
@pytest.mark.parametrize(
    ("icp_local", "cop_local"),
    [
        ((0.2, 0.03), (0.1, 0.03)),  # far forward: forward clip
        ((-0.2, 0.05), (-0.1, 0.05)),  # far backward
        ((0.05, 0.2), (0.05, 0.15)),  # sideways to the left: swing foot would cross over
        ((0.12, -0.5), (0.1, -0.15)),  # far right: swing foot would cross over
        ((0.12, -0.01), (0.1, -0.05)),  # right support, ICP runs left: separation > max_width
    ],
)
def test_step_clipped_to_box(
    icp_local: tuple[float, float], cop_local: tuple[float, float], yaw: float
) -> None:
    lim = StepLimits()
    R = rot(yaw)
    xy = feet(yaw)
    icp0, cop0 = R @ np.array(icp_local), R @ np.array(cop_local)
    plan = plan_step(0.0, icp0, cop0, W0, 1.0, xy, yaw, lim)
    sup = plan.support
    target = integrate_icp(icp0, cop0, 1.0)
    np.testing.assert_allclose(plan.icp_predicted, target, rtol=1e-10, atol=1e-10)
    np.testing.assert_allclose(plan.step_ideal, 2 * target - xy[sup], rtol=1e-10, atol=1e-10)
    # The desired ICP is the centre of the polygon the clipped step makes (hull of both soles).
    corners = np.vstack([sole(xy[sup], yaw), sole(plan.step_location, yaw)])
    np.testing.assert_allclose(plan.icp_target, hull_centroid(corners), atol=1e-10)
    side = 1.0 if plan.swing == 0 else -1.0  # the left foot stands at +y of the right one
    local = R.T @ (plan.step_location - xy[sup])
    assert -lim.max_backward - 1e-12 <= local[0] <= lim.max_forward + 1e-12
    assert lim.min_width - 1e-12 <= side * local[1] <= lim.max_width + 1e-12
    brute = _box_nearest(plan.step_ideal, xy[sup], yaw, side, lim)
    d_plan = np.linalg.norm(plan.step_location - plan.step_ideal)
    assert d_plan <= np.linalg.norm(brute - plan.step_ideal) + 1e-12
    assert not np.allclose(plan.step_location, plan.step_ideal)  # clipping was needed
