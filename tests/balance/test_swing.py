"""Swing-foot trajectory (``wbc.balance.swing.SwingTrajectory``) against finite differences.

Velocity and acceleration are compared with central differences of the sampled position;
endpoints, rest conditions and the apex height against their closed-form values.
"""

from __future__ import annotations

import numpy as np
import pytest

from wbc.balance.swing import RetargetedSwing, SwingTrajectory, quintic_to_rest

TRAJS = [
    SwingTrajectory(np.array([0.0, -0.1, 0.0]), np.array([0.3, -0.12, 0.0]), 1.5, 0.6, 0.05),
    SwingTrajectory(np.array([0.1, 0.1, 0.02]), np.array([-0.2, 0.25, 0.07]), 0.0, 0.35, 0.08),
]


@pytest.mark.parametrize("traj", TRAJS)
def test_endpoints_and_rest(traj: SwingTrajectory) -> None:
    t0, t1 = traj.t_start, traj.t_start + traj.duration
    for t, p_ref in ((t0, traj.start), (t1, traj.end), (t0 - 0.3, traj.start), (t1 + 1, traj.end)):
        p, v, a = traj.sample(t)
        np.testing.assert_allclose(p, p_ref, atol=1e-15)
        np.testing.assert_allclose(v, 0.0, atol=1e-15)
        np.testing.assert_allclose(a, 0.0, atol=1e-15)
    # rest is approached smoothly: velocity is O(dt^2) and acceleration O(dt) near the ends
    dt = 1e-4
    for t in (t0 + dt, t1 - dt):
        _, v, a = traj.sample(t)
        assert np.linalg.norm(v) < 200 * dt**2 / traj.duration**3
        assert np.linalg.norm(a) < 200 * dt / traj.duration**3


@pytest.mark.parametrize("traj", TRAJS)
def test_derivatives_match_central_differences(traj: SwingTrajectory) -> None:
    h = 1e-5
    for s in np.linspace(0.02, 0.98, 25):
        t = traj.t_start + s * traj.duration
        p, v, a = traj.sample(t)
        pp, vp, _ = traj.sample(t + h)
        pm, vm, _ = traj.sample(t - h)
        np.testing.assert_allclose(v, (pp - pm) / (2 * h), atol=1e-6)
        np.testing.assert_allclose(a, (vp - vm) / (2 * h), atol=1e-5)
        np.testing.assert_allclose(a, (pp - 2 * p + pm) / h**2, atol=2e-3)


@pytest.mark.parametrize("traj", TRAJS)
def test_apex_and_straight_line_xy(traj: SwingTrajectory) -> None:
    p, v, _ = traj.sample(traj.t_start + 0.5 * traj.duration)
    mid = 0.5 * (traj.start + traj.end)
    np.testing.assert_allclose(p[:2], mid[:2], atol=1e-15)
    assert p[2] == pytest.approx(mid[2] + traj.height, abs=1e-15)
    # mid-swing velocity: σ'(1/2) = 15/8 along the displacement, the bump's slope is zero there
    np.testing.assert_allclose(v, 15 / 8 * (traj.end - traj.start) / traj.duration, atol=1e-12)
    # the xy path stays on the straight segment between the endpoints
    d = (traj.end - traj.start)[:2]
    for s in np.linspace(0.0, 1.0, 21):
        q = traj.sample(traj.t_start + s * traj.duration)[0][:2] - traj.start[:2]
        assert abs(q[0] * d[1] - q[1] * d[0]) < 1e-14
        assert -1e-12 <= (q @ d) / (d @ d) <= 1 + 1e-12
    # the height bump is the largest at mid-swing
    zs = [
        traj.sample(traj.t_start + s * traj.duration)[0][2]
        - (traj.start[2] + (traj.end[2] - traj.start[2]) * (10 * s**3 - 15 * s**4 + 6 * s**5))
        for s in np.linspace(0, 1, 101)
    ]
    assert int(np.argmax(zs)) == 50 and max(zs) == pytest.approx(traj.height, abs=1e-15)


# --- retargeted swing ----------------------------------------------------------------------------


def _numeric_derivative(f, t: float, h: float = 1e-6) -> np.ndarray:
    return (f(t + h) - f(t - h)) / (2 * h)


def test_quintic_to_rest_meets_its_boundary_conditions() -> None:
    p0, v0, a0, p1, T = (
        np.array([0.1, -0.2]),
        np.array([0.5, 0.3]),
        np.array([-2.0, 4.0]),
        (np.array([0.4, 0.1])),
        0.23,
    )
    c = quintic_to_rest(p0, v0, a0, p1, T)

    def p(t: float) -> np.ndarray:
        return sum(c[k] * t**k for k in range(6))

    np.testing.assert_allclose(p(0.0), p0, atol=1e-12)
    np.testing.assert_allclose(p(T), p1, atol=1e-12)
    np.testing.assert_allclose(_numeric_derivative(p, 0.0), v0, atol=1e-6)
    np.testing.assert_allclose(_numeric_derivative(p, T), 0.0, atol=1e-6)
    dp = lambda t: _numeric_derivative(p, t, 1e-5)  # noqa: E731
    np.testing.assert_allclose(_numeric_derivative(dp, 0.0, 1e-4), a0, atol=1e-4)
    np.testing.assert_allclose(_numeric_derivative(dp, T, 1e-4), 0.0, atol=1e-4)


def test_retargeted_swing_is_continuous_and_lands_at_the_new_point_and_time() -> None:
    swing = SwingTrajectory(np.array([0.0, -0.1, 0.0]), np.array([0.3, -0.1, 0.0]), 1.0, 0.35, 0.05)
    t_switch = 1.12
    moved = RetargetedSwing.of(swing, t_switch, np.array([0.38, -0.16]), 1.30)
    before, after = swing.sample(t_switch), moved.sample(t_switch)
    np.testing.assert_allclose(after[0], before[0], atol=1e-12)  # position
    np.testing.assert_allclose(after[1][:2], before[1][:2], atol=1e-12)  # horizontal velocity
    np.testing.assert_allclose(after[2][:2], before[2][:2], atol=1e-9)  # ... acceleration
    end = moved.sample(1.30)
    np.testing.assert_allclose(end[0], [0.38, -0.16, 0.0], atol=1e-12)
    assert moved.phase(1.30) == 1.0 and moved.duration == pytest.approx(0.30)
    # its velocities are the derivatives of its positions (horizontal and vertical)
    for t in (1.15, 1.2, 1.27):
        pos = lambda x: moved.sample(x)[0]  # noqa: E731
        np.testing.assert_allclose(_numeric_derivative(pos, t), moved.sample(t)[1], atol=1e-6)
    # retargeting again from the retargeted swing keeps continuity
    again = RetargetedSwing.of(moved, 1.2, np.array([0.36, -0.2]), 1.28)
    np.testing.assert_allclose(again.sample(1.2)[0], moved.sample(1.2)[0], atol=1e-12)
    np.testing.assert_allclose(again.sample(1.28)[0][:2], [0.36, -0.2], atol=1e-12)
