"""The ICP disturbance observer (``wbc.balance.disturbance``) and the layer's use of it.

The plant is the ideal LIP under a constant external force, integrated by ``solve_ivp``
(c̈ = ω²(c − p) + F/m, the COP p held over each 1 ms tick), independent of the observer's
closed-form residual. Expected values: δ = F/(m ω) [m/s]; with the COP of eq. (10) plus δ/ω
the ICP stops moving, without it the ICP drifts at δ.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from balance_states import MASS, W0, Z, feet_state
from scipy.integrate import solve_ivp

from wbc.balance.disturbance import IcpDisturbanceObserver
from wbc.balance.layer import BalanceLayer
from wbc.config.balance import BalanceParams

DT = 1e-3


def lip_tick(com: np.ndarray, comd: np.ndarray, cop: np.ndarray, force: np.ndarray):
    """One tick of the pushed LIP, integrated numerically: (com, comd) after DT."""

    def f(_t: float, s: np.ndarray) -> np.ndarray:
        return np.concatenate([s[2:], W0 * W0 * (s[:2] - cop) + force / MASS])

    sol = solve_ivp(f, (0.0, DT), np.concatenate([com, comd]), rtol=1e-11, atol=1e-13)
    return sol.y[:2, -1], sol.y[2:, -1]


def test_observer_recovers_the_push_rate_of_an_integrated_lip() -> None:
    force = np.array([-120.0, 250.0])
    expected = force / (MASS * W0)
    obs = IcpDisturbanceObserver(0.01)
    com, comd = np.zeros(2), np.zeros(2)
    rng = np.random.default_rng(3)
    history = []
    last_cop: tuple[float, float] | None = None
    for k in range(200):
        cop = rng.uniform(-0.05, 0.05, 2)  # any COP held over the tick
        xi = com + comd / W0
        obs.update(k * DT, *xi, last_cop, W0)
        history.append(obs.delta)
        com, comd = lip_tick(com, comd, cop, force)
        last_cop = (float(cop[0]), float(cop[1]))
    # first-order low-pass of a step: after 199 updates (~18 τ) the estimate is the truth
    np.testing.assert_allclose(history[-1], expected, rtol=1e-6)
    # ... and one time constant after the start it is at 1 - e^{-1} of it (± the discrete lag)
    np.testing.assert_allclose(np.array(history[11]) / expected, 1 - math.exp(-1.0), atol=0.03)


def test_observer_reads_zero_without_a_push_and_resets() -> None:
    obs = IcpDisturbanceObserver(0.005)
    com, comd = np.array([0.01, -0.02]), np.array([0.05, 0.0])
    cop = np.array([0.02, -0.01])
    for k in range(50):
        xi = com + comd / W0
        obs.update(k * DT, *xi, None if k == 0 else tuple(cop), W0)
        com, comd = lip_tick(com, comd, cop, np.zeros(2))
    assert max(abs(d) for d in obs.delta) < 1e-8
    obs.delta = (1.0, 1.0)
    obs.reset()
    assert obs.delta == (0.0, 0.0)
    with pytest.raises(ValueError, match="time constant"):
        IcpDisturbanceObserver(0.0)


def _closed_loop(params: BalanceParams, force: np.ndarray, ticks: int) -> list[np.ndarray]:
    """The layer in closed loop with the pushed LIP: the ICP at every tick."""
    layer = BalanceLayer(MASS, params)
    feet = feet_state()
    com, comd = np.zeros(2), np.zeros(2)
    icps = []
    for k in range(ticks):
        out = layer.update(
            k * DT,
            np.array([com[0], com[1], Z]),
            np.array([comd[0], comd[1], 0.0]),
            feet,
            np.eye(3),
            np.zeros(3),
        )
        icps.append(out.icp.copy())
        com, comd = lip_tick(com, comd, out.cop_d, force)
    return icps


@pytest.mark.parametrize("mode", ["open_loop", "closed_loop"])
def test_layer_holds_the_icp_under_a_steady_push_only_when_observing(mode: str) -> None:
    """A steady sideways push of 60 N (δ = 0.26 m/s) inside the SZ: the paper's case 1 leaves
    the COP at the ICP and the ICP drifts at δ until it leaves the SZ (y > 0.105 m); with the
    observer the COP moves by δ/ω and the ICP stops within a few time constants. In
    ``closed_loop`` the applied α must also leave that COP realisable (the α hold guard sees the
    same disturbance; without it the ICP drifted on at 0.13 m/s)."""
    force = np.array([0.0, 60.0])
    delta = force[1] / (MASS * W0)
    paper = _closed_loop(BalanceParams(mode=mode), force, 300)
    observed = _closed_loop(BalanceParams(disturbance="observed", mode=mode), force, 300)
    # the paper's eq. (10): the ICP drifts at δ while inside the SZ
    rate = (paper[150][1] - paper[100][1]) / (50 * DT)
    assert rate == pytest.approx(delta, rel=5e-3)
    # observed: after 0.1 s (10 τ) the ICP has stopped, and it never left the SZ
    drift = abs(observed[299][1] - observed[100][1])
    assert drift < 1e-4
    assert max(abs(p[1]) for p in observed) < 0.7 * 0.15
    assert abs(observed[299][1]) < 0.2 * abs(paper[299][1])


def test_without_the_observer_the_output_reads_zero() -> None:
    """``disturbance: none`` (the paper's eq. 10): no observer, δ = (0, 0) in the output (and
    so in the log's icp_disturbance_x/y), even under a push."""
    layer = BalanceLayer(MASS, BalanceParams())
    assert layer.observer is None
    com, comd = np.zeros(2), np.zeros(2)
    for k in range(20):
        out = layer.update(
            k * DT,
            np.array([*com, Z]),
            np.array([*comd, 0.0]),
            feet_state(),
            np.eye(3),
            np.zeros(3),
        )
        assert out.icp_disturbance == (0.0, 0.0)
        com, comd = lip_tick(com, comd, out.cop_d, np.array([0.0, 60.0]))
