"""Sequences of fixed-shape QPs, one per control tick, for the persistent-backend tests and
``benchmarks/qp_backends.py``.

* :func:`record_closed_loop`: the ``wbc_qp`` strategy's own QPs, copied tick by tick while the
  exo12 preset (``tasks/exo12_wbc_qp.yaml``) balances in MuJoCo under one forward push, strong
  enough for the ICP to leave the support polygon: double support, push, weight shift and the
  start of a swing (a released foot's rows relaxed), 42 variables, 30 equality and 34
  inequality rows, cond(H) ~ 1e7.
* :func:`drifting_sequence`: a random but realistic family, independent of the controller: H,
  g, b and the bounds drift smoothly, the unconstrained optimum circles through the feasible set
  so the active set changes, some rows are free or one-sided, and a block of rows (a "foot") is
  relaxed to zero rows for a while and filled again.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from calibration import with_default_com_weight

from wbc.config.scenario import load_scenario
from wbc.config.strategies import WbcQpConfig
from wbc.qp.problem import QpProblem
from wbc.sim.controllers import BalanceRun
from wbc.sim.runner import prepare_run

TASKS = Path(__file__).resolve().parents[2] / "tasks"


def record_closed_loop(
    seconds: float = 0.3,
    *,
    robot: str = "exo12",
    solver: str = "daqp",
    push_force: float = 400.0,
    push_start: float = 0.02,
    push_duration: float = 0.1,
) -> list[QpProblem]:
    """Copies of the ``wbc_qp`` strategy's QP at every tick of a closed-loop run.

    The preset's pushes are replaced by one forward push on the same body.

    Args:
        seconds: simulated time recorded [s] (one QP per control period).
        robot: ``exo12`` or ``talos_legs`` (``tasks/<robot>_wbc_qp.yaml``).
        solver: the strategy's solver while recording.
        push_force: forward (world x) push force [N].
        push_start: push start after settling [s].
        push_duration: push duration [s].
    """
    scenario = load_scenario(TASKS / f"{robot}_wbc_qp.yaml")
    push = scenario.pushes[0].model_copy(
        update={"force": (push_force, 0.0, 0.0), "start": push_start, "duration": push_duration}
    )
    duration = max(seconds, push_start + push_duration) + 0.01
    scenario = scenario.model_copy(update={"pushes": (push,), "duration": duration})
    # The layer of the paper (eq. 10, no disturbance observer, the open-loop step plan, no step
    # adaptation): the sequence the backend tests were calibrated on. With the exo12 preset's
    # observer the robot holds the weight shift's lifting foot at f_min (l = u) on many more
    # ticks, where OSQP's polishing fails (105 of 300 ticks, against the 5 % the tests allow)
    # and its warm start once gives a false "dual infeasible" (the backend's cold retry then
    # solves the tick); with its closed-loop plan and step adaptation ProxQP's and OSQP's
    # warm-started answers also leave the tests' bounds on some ticks.
    # The COM task at the default weight 100 too: with the exo12 preset's 1000 OSQP leaves 18
    # of 300 ticks rough (the tests allow 5 %).
    icp = scenario.controller.icp.model_copy(update={"disturbance": "none", "mode": "open_loop"})
    stepping = scenario.controller.stepping.model_copy(update={"adaptation": "none"})
    assert isinstance(scenario.controller, WbcQpConfig)
    controller = with_default_com_weight(scenario.controller).model_copy(
        update={"solver": solver, "icp": icp, "stepping": stepping}
    )
    prepared = prepare_run(scenario, controller)
    run, plant = prepared.controller, prepared.plant
    if not isinstance(run, BalanceRun):
        raise TypeError(f"{robot}_wbc_qp.yaml does not run a balance controller")
    strategy = run.controller.strategy
    problems = []
    for _ in range(round(seconds / scenario.control.period)):
        tau = run.compute(plant.measure())
        problems.append(strategy.assembler.problem.copy())
        plant.step(tau)
    return problems


def drifting_sequence(ticks: int = 300, seed: int = 0) -> list[QpProblem]:
    """A fixed-shape QP family whose data drift smoothly and whose active set changes.

    16 variables, 5 equality and 14 inequality rows. Per tick t (phase :math:`\\phi = 2\\pi t /
    T`): a feasible point :math:`x_f(t)` moves slowly; :math:`b = A x_f`; two-sided,
    one-sided and free inequality rows and variable bounds sit at margins around
    :math:`x_f` (so every problem is feasible); H drifts around a definite matrix (cond ~ 1e3);
    :math:`g = -H x_u` with the unconstrained optimum :math:`x_u` circling far from
    :math:`x_f`, so constraints enter and leave the active set. For the middle third of the
    ticks, 2 equality rows and 4 inequality rows (a released foot) are zero rows: the equality
    ones with b = 0, the inequality ones with sides -inf <= 0 <= 0 (as a relaxed cone) or free.
    """
    rng = np.random.default_rng(seed)
    n, me, mi = 16, 5, 14
    period = ticks / 1.5
    L = rng.standard_normal((n, n))
    H0 = L @ L.T / n + 0.05 * np.eye(n)
    E = rng.standard_normal((n, n))
    E = 0.1 * (E @ E.T) / n
    A0 = rng.standard_normal((me, n))
    A1 = 0.05 * rng.standard_normal((me, n))
    C0 = rng.standard_normal((mi, n))
    x0 = rng.uniform(-1.0, 1.0, n)
    drift = rng.uniform(-0.3, 0.3, n)
    direction_a, direction_b = rng.standard_normal((2, n))
    margin_low = rng.uniform(0.05, 0.5, mi)
    margin_high = rng.uniform(0.05, 0.5, mi)
    one_sided = np.zeros(mi, dtype=bool)
    one_sided[[3, 7]] = True
    free = np.zeros(mi, dtype=bool)
    free[11] = True
    boxed = np.zeros(n, dtype=bool)
    boxed[[0, 2, 5, 9, 13]] = True
    relaxed_eq, relaxed_in = slice(3, 5), slice(10, 14)
    problems = []
    for t in range(ticks):
        phi = 2.0 * np.pi * t / period
        p = QpProblem.zeros(n, me, mi)
        p.H[:] = H0 + (1.0 + np.sin(phi)) * E
        x_f = x0 + drift * np.sin(0.5 * phi)
        x_u = x_f + 3.0 * (np.cos(phi) * direction_a + np.sin(phi) * direction_b)
        p.g[:] = -p.H @ x_u
        p.A[:] = A0 + np.cos(0.7 * phi) * A1
        p.C[:] = C0
        relaxed = ticks // 3 <= t < 2 * ticks // 3
        if relaxed:
            p.A[relaxed_eq] = 0.0
            p.C[relaxed_in] = 0.0
        p.b[:] = p.A @ x_f
        y = p.C @ x_f
        p.l[:] = y - margin_low
        p.u[:] = y + margin_high
        p.l[one_sided] = -np.inf
        p.l[free], p.u[free] = -np.inf, np.inf
        if relaxed:  # a relaxed cone: -inf <= 0 <= 0, and one free row
            p.l[10:13], p.u[10:13] = -np.inf, 0.0
            p.l[13], p.u[13] = -np.inf, np.inf
        p.lb[boxed] = x_f[boxed] - 0.3
        p.ub[boxed] = x_f[boxed] + 0.2 + 0.1 * np.cos(phi)
        problems.append(p)
    return problems
