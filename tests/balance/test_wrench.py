"""Correction and actuator wrenches (``wbc.balance.wrench``, eqs. 12 and 15).

The orientation term is checked against scipy's rotation vector of :math:`R_{ref} R^T` with
:math:`R_{ref}` the ZYX-yaw part of the trunk rotation, and against the closed form for a pure
pitch; ground COPs are recomputed here from the horizontal moment about a ground point (a cross
product), and the support-polygon limit against a rectangle's clipping projection.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from wbc.balance.polygon import ConvexPolygon
from wbc.balance.wrench import actuator_wrench, correction_wrench, limit_to_support

RECT = ConvexPolygon.hull(np.array([[0.09, 0.14], [-0.09, 0.14], [-0.09, -0.14], [0.09, -0.14]]))


def ground_cop(w: np.ndarray, com: np.ndarray) -> np.ndarray:
    """Point P on z = 0 where the wrench's moment has no horizontal part: solve the 2x2 system
    M_P = M + (c - P) x F, (M_P)_x = (M_P)_y = 0, linear in P_xy (cross products below)."""
    f, m = w[:3], w[3:]

    def horizontal_moment(p_xy: np.ndarray) -> np.ndarray:
        return (m + np.cross(com - np.array([p_xy[0], p_xy[1], 0.0]), f))[:2]

    h0 = horizontal_moment(np.zeros(2))
    jac = np.stack([horizontal_moment(e) - h0 for e in np.eye(2)], axis=1)
    return np.linalg.solve(jac, -h0)


def test_correction_wrench_eq12() -> None:
    w = correction_wrench(np.array([12.5, -3.0]))
    np.testing.assert_array_equal(w, [12.5, -3.0, 0.0, 0.0, 0.0, 0.0])


def test_actuator_wrench_against_rotvec() -> None:
    rng = np.random.default_rng(0)
    for _ in range(20):
        yaw, pitch, roll = rng.uniform(-3, 3), rng.uniform(-0.6, 0.6), rng.uniform(-0.6, 0.6)
        R = Rotation.from_euler("ZYX", [yaw, pitch, roll]).as_matrix()
        omega = rng.normal(size=3)
        m, z, zd, zr = 72.0, 0.86, float(rng.normal(scale=0.1)), 0.9
        kz, dz, kr, dr, g = 100.0, 20.0, 800.0, 80.0, 9.81
        w_corr = correction_wrench(rng.normal(scale=30, size=2))
        w = actuator_wrench(w_corr, m, z, zd, zr, R, omega, kz, dz, kr, dr, g)
        np.testing.assert_allclose(w[:2], w_corr[:2], atol=1e-12)
        assert w[2] == pytest.approx(m * (g + kz * (zr - z) - dz * zd), rel=1e-13)
        R_ref = Rotation.from_euler("z", yaw).as_matrix()
        err = Rotation.from_matrix(R_ref @ R.T).as_rotvec()
        np.testing.assert_allclose(w[3:], kr * err - dr * omega, atol=1e-9)


def test_actuator_wrench_pure_pitch_and_upright() -> None:
    theta = 0.2
    R = Rotation.from_euler("y", theta).as_matrix()
    w = actuator_wrench(np.zeros(6), 50.0, 0.9, 0.0, 0.9, R, np.zeros(3), 1, 1, 300.0, 1, 9.81)
    np.testing.assert_allclose(w[3:], [0.0, -300.0 * theta, 0.0], atol=1e-12)  # restoring
    assert w[2] == pytest.approx(50.0 * 9.81)
    upright = Rotation.from_euler("z", 1.1).as_matrix()  # yaw only: no orientation error
    om = np.array([0.3, -0.2, 0.5])
    w = actuator_wrench(np.zeros(6), 50.0, 0.9, 0.0, 0.9, upright, om, 1, 1, 300.0, 7.0, 9.81)
    np.testing.assert_allclose(w[3:], -7.0 * om, atol=1e-12)


def test_limit_to_support() -> None:
    rng = np.random.default_rng(1)
    n_inside = n_outside = 0
    for _ in range(60):
        com = np.array([*rng.normal(scale=0.05, size=2), 0.9])
        w = np.array([*rng.normal(scale=80, size=2), 700.0, *rng.normal(scale=30, size=3)])
        cop = ground_cop(w, com)
        out = limit_to_support(w, com, RECT)
        np.testing.assert_array_equal(out[2:], w[2:])  # vertical force and moment kept
        new_cop = ground_cop(out, com)
        assert abs(new_cop[0]) <= 0.09 + 1e-9 and abs(new_cop[1]) <= 0.14 + 1e-9
        if abs(cop[0]) <= 0.09 and abs(cop[1]) <= 0.14:
            n_inside += 1
            np.testing.assert_array_equal(out, w)
        else:
            n_outside += 1
            clipped = np.clip(cop, [-0.09, -0.14], [0.09, 0.14])  # projection onto a box
            np.testing.assert_allclose(new_cop, clipped, atol=1e-9)
    assert n_inside > 5 and n_outside > 5
    w = np.array([100.0, 0.0, -5.0, 0.0, 0.0, 0.0])  # no vertical load: nothing to limit
    np.testing.assert_array_equal(limit_to_support(w, np.array([0, 0, 0.9]), RECT), w)
