"""Per-tick cost of each distribution strategy on the paper's pushes, with its QP solve time.

Runs a preset (``tasks/<robot>_<strategy>.yaml``) in MuJoCo for ``--seconds`` of simulated time
(the first push included) and times ``BalanceController.compute`` per tick; for the QP
strategies also the solver's own time of the tick's QP (``Solution.solve_time``, or the sum
over the levels of a strict hierarchy). The plant step is not included.

Run: ``python benchmarks/strategy_tick.py [--robot exo12] [--seconds 2] [--solver NAME]
[--priority weighted|strict]``
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from wbc.config.scenario import load_scenario
from wbc.sim.controllers import BalanceRun
from wbc.sim.runner import prepare_run

TASKS = Path(__file__).resolve().parents[1] / "tasks"


def _stats(values: np.ndarray) -> str:
    ms = values * 1e3
    return f"{np.median(ms):7.3f} {np.percentile(ms, 95):7.3f} {ms.max():7.3f}"


def run(robot: str, strategy: str, seconds: float, solver: str | None, priority: str | None):
    scenario = load_scenario(TASKS / f"{robot}_{strategy}.yaml")
    controller_config = scenario.controller
    updates = {}
    if solver is not None and strategy != "alpha_split":
        updates["solver"] = solver
    if priority is not None and strategy == "wbc_qp":
        updates["priority"] = priority
    if updates:
        controller_config = controller_config.model_copy(update=updates)
    prepared = prepare_run(scenario, controller_config)
    plant, run_ = prepared.plant, prepared.controller
    assert isinstance(run_, BalanceRun)
    ticks = round(seconds / scenario.control.period)
    total, solve = np.empty(ticks), np.full(ticks, np.nan)
    clock = time.perf_counter
    for k in range(ticks):
        t0 = clock()
        tau = run_.compute(plant.measure())
        total[k] = clock() - t0
        solution = getattr(run_.controller.strategy, "last_solution", None)
        if solution is not None:
            solve[k] = solution.solve_time
        plant.step(tau)
    return total, solve


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robot", default="exo12", choices=("exo12", "talos_legs"))
    parser.add_argument("--seconds", type=float, default=2.0)
    parser.add_argument("--solver", default=None, help="override the presets' QP solver")
    parser.add_argument("--priority", default=None, choices=("weighted", "strict"))
    args = parser.parse_args()
    print(f"{args.robot}, {args.seconds} s simulated per strategy; times in ms")
    print(f"{'strategy':<12} {'tick: median    p95     max':<28} {'QP solve: median  p95    max'}")
    for strategy in ("alpha_split", "wrench_qp", "wbc_qp"):
        total, solve = run(args.robot, strategy, args.seconds, args.solver, args.priority)
        qp = _stats(solve[np.isfinite(solve)]) if np.isfinite(solve).any() else "      -"
        print(f"{strategy:<12} {_stats(total):<28} {qp}")


if __name__ == "__main__":
    main()
