"""LIP and ICP relations of ``wbc.balance.lip`` (eqs. 2–13) against numerical integration.

The LIP :math:`\\ddot x = \\omega_0^2 (x - p)` is integrated with scipy's ``solve_ivp`` (tight
tolerances) or a fixed-step RK4 loop written here; eq. (4)/(5) are checked along the trajectory
with finite differences, eq. (7) against the integrated ICP, and the COP law of eq. (10),
recomputed inside the integration, against the closed-form exponential convergence of eq. (8).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from wbc.balance.lip import (
    GRAVITY,
    com_acceleration,
    cop_for_icp_rate,
    correction_force,
    icp,
    icp_extrapolate,
    icp_with_angular_momentum,
    omega0,
)

SEEDS = list(range(6))


def lip_rhs(
    w0: float, cop: Callable[[np.ndarray, np.ndarray], np.ndarray]
) -> Callable[[float, np.ndarray], np.ndarray]:
    """Right-hand side of the LIP with state (x, y, vx, vy) and a state-dependent COP."""

    def rhs(_t: float, s: np.ndarray) -> np.ndarray:
        x, v = s[:2], s[2:]
        return np.concatenate([v, w0 * w0 * (x - cop(x, v))])

    return rhs


def test_omega0_value_and_errors() -> None:
    assert omega0(0.9) == pytest.approx(math.sqrt(9.81 / 0.9), rel=1e-15)
    assert omega0(1.0, g=4.0) == pytest.approx(2.0, rel=1e-15)
    for z in (0.0, -0.5):
        with pytest.raises(ValueError):
            omega0(z)


@pytest.mark.parametrize("seed", SEEDS)
def test_icp_dynamics_eq4_eq5_along_integrated_lip(seed: int) -> None:
    rng = np.random.default_rng(seed)
    z = float(rng.uniform(0.6, 1.1))
    w0 = math.sqrt(GRAVITY / z)
    p = rng.normal(scale=0.05, size=2)
    x0, v0 = rng.normal(scale=0.05, size=2), rng.normal(scale=0.2, size=2)
    sol = solve_ivp(
        lip_rhs(w0, lambda x, v: p),
        (0.0, 0.6),
        np.concatenate([x0, v0]),
        method="DOP853",
        rtol=1e-12,
        atol=1e-13,
        dense_output=True,
    )
    h = 1e-5
    for t in np.linspace(0.05, 0.55, 11):
        s = sol.sol(t)
        x, v = s[:2], s[2:]
        xi = icp(x, v, w0)
        np.testing.assert_allclose(xi, x + v / w0, atol=1e-15)
        np.testing.assert_allclose(v, -w0 * (x - xi), atol=1e-10)  # eq. (4)
        sp, sm = sol.sol(t + h), sol.sol(t - h)
        xi_dot = (icp(sp[:2], sp[2:], w0) - icp(sm[:2], sm[2:], w0)) / (2 * h)
        np.testing.assert_allclose(xi_dot, w0 * (xi - p), rtol=1e-6, atol=1e-7)  # eq. (5)
        # eq. (3) with the library's acceleration against the integrated velocity's derivative
        a_fd = (sp[2:] - sm[2:]) / (2 * h)
        np.testing.assert_allclose(com_acceleration(x, p, w0), a_fd, rtol=1e-6, atol=1e-7)


@pytest.mark.parametrize("seed", SEEDS)
def test_icp_extrapolate_eq7_matches_integrated_icp(seed: int) -> None:
    rng = np.random.default_rng(10 + seed)
    w0 = math.sqrt(GRAVITY / float(rng.uniform(0.6, 1.1)))
    p = rng.normal(scale=0.05, size=2)
    x0, v0 = rng.normal(scale=0.05, size=2), rng.normal(scale=0.3, size=2)
    t_end = float(rng.uniform(0.2, 1.0))
    sol = solve_ivp(
        lip_rhs(w0, lambda x, v: p),
        (0.0, t_end),
        np.concatenate([x0, v0]),
        method="DOP853",
        rtol=1e-12,
        atol=1e-13,
    )
    x, v = sol.y[:2, -1], sol.y[2:, -1]
    xi_num = x + v / w0
    xi_pred = icp_extrapolate(x0 + v0 / w0, p, w0, t_end)
    np.testing.assert_allclose(xi_pred, xi_num, rtol=1e-9, atol=1e-10)
    # t = 0 is the identity; the ICP equal to the COP is a fixed point
    np.testing.assert_allclose(icp_extrapolate(x0 + v0 / w0, p, w0, 0.0), x0 + v0 / w0)
    np.testing.assert_allclose(icp_extrapolate(p, p, w0, 3.0), p, atol=1e-15)


@pytest.mark.parametrize("k_icp", [0.5, 3.0, 10.0])
def test_cop_law_eq10_gives_exponential_icp_convergence_eq8(k_icp: float) -> None:
    rng = np.random.default_rng(int(k_icp * 10))
    z = 0.85
    w0 = math.sqrt(GRAVITY / z)
    xi_d = rng.normal(scale=0.05, size=2)
    x0, v0 = rng.normal(scale=0.05, size=2), rng.normal(scale=0.3, size=2)
    xi0 = x0 + v0 / w0

    def cop(x: np.ndarray, v: np.ndarray) -> np.ndarray:
        return cop_for_icp_rate(x + v / w0, xi_d, w0, k_icp)

    # fixed-step RK4 with the COP recomputed at every stage evaluation
    rhs = lip_rhs(w0, cop)
    s = np.concatenate([x0, v0])
    dt, t = 1e-3, 0.0
    for _ in range(800):
        k1 = rhs(t, s)
        k2 = rhs(t + dt / 2, s + dt / 2 * k1)
        k3 = rhs(t + dt / 2, s + dt / 2 * k2)
        k4 = rhs(t + dt, s + dt * k3)
        s = s + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        t += dt
        xi = s[:2] + s[2:] / w0
        expected = xi_d + (xi0 - xi_d) * math.exp(-k_icp * t)
        np.testing.assert_allclose(xi, expected, atol=1e-9)


def test_cop_law_eq9_balance_and_bad_gain() -> None:
    rng = np.random.default_rng(4)
    w0 = 3.4
    for _ in range(10):
        xi, xi_d = rng.normal(size=(2, 2))
        k = float(rng.uniform(0.1, 200))
        p = cop_for_icp_rate(xi, xi_d, w0, k)
        np.testing.assert_allclose(w0 * (xi - p), k * (xi_d - xi), rtol=1e-12, atol=1e-12)
    for k in (0.0, -1.0):
        with pytest.raises(ValueError):
            cop_for_icp_rate(np.zeros(2), np.ones(2), w0, k)


def test_correction_force_eq13_is_mass_times_eq3() -> None:
    rng = np.random.default_rng(8)
    for _ in range(10):
        m, z = float(rng.uniform(20, 120)), float(rng.uniform(0.5, 1.2))
        x, p = rng.normal(scale=0.1, size=(2, 2))
        f = correction_force(m, x, p, z)
        np.testing.assert_allclose(f, m * com_acceleration(x, p, omega0(z)), rtol=1e-12)
        np.testing.assert_allclose(f, m * GRAVITY / z * (x - p), rtol=1e-12)
        g = float(rng.uniform(1.0, 20.0))
        np.testing.assert_allclose(correction_force(m, x, p, z, g=g), m * g / z * (x - p))


@pytest.mark.parametrize("z", [0.0, -0.5])
def test_correction_force_rejects_nonpositive_height(z: float) -> None:
    with pytest.raises(ValueError):
        correction_force(70.0, np.zeros(2), np.array([0.01, 0.0]), z)


@pytest.mark.parametrize("axis", [0, 1])
def test_icp_with_angular_momentum_is_where_the_cop_stops_the_robot(axis: int) -> None:
    """Planar COM under the moment balance about the COM (constant height z, mass m):
    m ẍ = m ω²(x − p) − L̇_y/z and m ÿ = m ω²(y − p_y) + L̇_x/z, the body's spin L removed
    quickly (L = L₀ e^{−t/τ}, τ = 2 ms), integrated with scipy. With the COP held at the ICP
    with the angular momentum, the ICP of eq. (2) ends on the COP (to the O(τ) left by the
    removal's finite time); with the COP at eq. (2)'s ICP it ends L₀/(m z ω) away."""
    mass, z, g, tau = 83.0, 0.62, 9.81, 0.002
    w0 = omega0(z, g)
    spin = 14.0  # |L₀| [kg m²/s]: a 40 N s push 0.35 m above the COM
    com, comd = (0.01, -0.02), (0.3, 0.2)
    momentum = (0.0, spin) if axis == 0 else (spin, 0.0)
    # dL/dt enters x through -L̇_y/z and y through +L̇_x/z: one sign s per axis.
    sign = -1.0 if axis == 0 else 1.0

    end = 12 * tau  # L is e^-12 of L₀ by then

    def final_icp(cop: float) -> float:
        def rhs(t: float, state: np.ndarray) -> list[float]:
            rate = -spin / tau * math.exp(-t / tau)  # L̇ of the removed component
            return [state[1], w0**2 * (state[0] - cop) + sign * rate / (mass * z)]

        sol = solve_ivp(rhs, (0.0, end), [com[axis], comd[axis]], rtol=1e-11, atol=1e-13)
        x, v = sol.y[:, -1]
        return x + v / w0

    with_spin = icp_with_angular_momentum(com, comd, momentum, mass, z, w0)[axis]
    plain = icp(np.array(com), np.array(comd), w0)[axis]
    shift = spin / (mass * z * w0)
    assert with_spin - plain == pytest.approx(shift if axis == 0 else -shift, rel=1e-12)
    # Held there, the COP ends under the ICP to O(τ L₀/(m z)) = 0.5 mm; held at eq. (2)'s, the
    # ICP ends the shift away, grown by eq. (5)'s divergence over the removal.
    assert abs(final_icp(with_spin) - with_spin) < 2.0 * tau * spin / (mass * z)
    missed = abs(final_icp(plain) - plain)
    assert missed == pytest.approx(shift * math.exp(w0 * end), abs=2.0 * tau * spin / (mass * z))


def test_icp_with_angular_momentum_without_spin_is_eq2() -> None:
    com, comd, w0 = (0.1, -0.2), (0.4, 0.3), omega0(0.8)
    expected = icp(np.array(com), np.array(comd), w0)
    got = icp_with_angular_momentum(com, comd, (0.0, 0.0), 50.0, 0.8, w0)
    np.testing.assert_allclose(got, expected, rtol=0, atol=1e-15)
