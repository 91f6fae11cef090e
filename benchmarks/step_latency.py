"""Per-tick latency of the controller, stage by stage, for every strategy on both robots.

Runs each preset (``tasks/<robot>_<strategy>.yaml``: quiet stance, the paper's three pushes, a
step on the third) in MuJoCo and times every control tick of ``BalanceController.compute``
(the plant step is not included) with the stages it reports in ``last_timings``:

* ``model``: the Pinocchio update (:meth:`RobotModel.update`);
* ``balance``: feet state, the ICP layer and the stepping logic;
* ``tasks``, ``assemble``, ``solve``: the QP strategies' task/constraint updates, QP assembly
  and solver call with its checks (absent for ``alpha_split``); ``solver_call``: the solver's own
  call within ``solve`` (the floor a faster wrapper cannot go below); ``torques``:
  ``wrench_qp``'s inverse-dynamics map from the wrenches to the torques;
* ``strategy``: the whole distribution strategy; ``total``: the whole tick.

For the QP strategies every installed solver of :data:`CANDIDATES` is run; the one with the
lowest median ``total`` is reported as the best (its name under ``"solver"``), and the preset's
own solver under ``"preset"``. Median, p95 and max are in microseconds.

Run::

    python benchmarks/step_latency.py [--seconds 8] [--robot exo12 talos_legs] [--json]

``--json`` prints one JSON object ``robot -> strategy -> stage -> {"median", "p95", "max"}``
(plus ``"solver"`` and ``"preset"``), nothing else.
"""

from __future__ import annotations

import argparse
import gc
import json
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
from _quiet import quiet_stdout

from wbc.config.scenario import load_scenario
from wbc.qp.solve import installed_solvers
from wbc.sim.controllers import BalanceRun
from wbc.sim.runner import prepare_run

TASKS = Path(__file__).resolve().parents[1] / "tasks"
STRATEGIES = ("alpha_split", "wrench_qp", "wbc_qp")
CANDIDATES = ("daqp", "proxqp", "osqp", "quadprog")
STAGES = (
    "model",
    "balance",
    "tasks",
    "assemble",
    "solve",
    "solver_call",
    "torques",
    "strategy",
    "total",
)


def _stats(values: list[float]) -> dict[str, float]:
    us = np.asarray(values) * 1e6
    return {
        "median": round(float(np.median(us)), 1),
        "p95": round(float(np.percentile(us, 95)), 1),
        "max": round(float(us.max()), 1),
    }


def run(robot: str, strategy: str, seconds: float, solver: str | None) -> dict[str, Any]:
    """Stage statistics [µs] of one preset run, with the solvers' own printing silenced."""
    with quiet_stdout():
        return _run(robot, strategy, seconds, solver)


def _run(robot: str, strategy: str, seconds: float, solver: str | None) -> dict[str, Any]:
    """Stage statistics [µs] of one preset run (``solver`` overrides the preset's)."""
    scenario = load_scenario(TASKS / f"{robot}_{strategy}.yaml")
    config = scenario.controller
    if solver is not None:
        config = config.model_copy(update={"solver": solver})
    prepared = prepare_run(scenario, config)
    plant, runner = prepared.plant, prepared.controller
    if not isinstance(runner, BalanceRun):
        raise SystemExit(f"{robot}_{strategy}: not a balance controller")
    controller = runner.controller
    samples: dict[str, list[float]] = {stage: [] for stage in STAGES}
    clock = time.perf_counter
    # As the runner does: the setup's objects out of the collector's reach during the loop.
    gc.collect()
    gc.freeze()
    ticks = round(min(seconds, scenario.duration) / scenario.control.period)
    for _ in range(ticks):
        measurement = plant.measure()
        t0 = clock()
        tau = runner.compute(measurement)
        elapsed = clock() - t0
        timings = dict(getattr(controller, "last_timings", None) or {})
        timings.setdefault("total", elapsed)
        for stage, value in timings.items():
            if stage in samples:
                samples[stage].append(value)
        if plant.step(tau).fallen:
            break
    gc.unfreeze()
    out: dict[str, Any] = {stage: _stats(v) for stage, v in samples.items() if v}
    out["solver"] = getattr(config, "solver", None)
    out["ticks"] = len(samples["total"])
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=8.0, help="simulated time per run [s]")
    parser.add_argument("--robot", nargs="+", default=["exo12", "talos_legs"])
    parser.add_argument("--strategy", nargs="+", default=list(STRATEGIES), choices=STRATEGIES)
    parser.add_argument("--json", action="store_true", help="print one JSON object only")
    args = parser.parse_args()
    solvers = [name for name in CANDIDATES if name in installed_solvers()]
    result: dict[str, dict[str, Any]] = {}
    for robot in args.robot:
        result[robot] = {}
        for strategy in args.strategy:
            if strategy == "alpha_split":
                best = run(robot, strategy, args.seconds, None)
                best["preset"] = dict(best)
            else:
                preset = run(robot, strategy, args.seconds, None)
                trials = {preset["solver"]: preset}
                for name in solvers:
                    if name not in trials:
                        trials[name] = run(robot, strategy, args.seconds, name)
                best = dict(min(trials.values(), key=lambda r: r["total"]["median"]))
                best["preset"] = preset
                best["all"] = {name: r["total"] for name, r in trials.items()}
            result[robot][strategy] = best
            if not args.json:
                _print(robot, strategy, best)
    if args.json:
        json.dump(result, sys.stdout, indent=1)
        print()


def _print(robot: str, strategy: str, best: dict[str, Any]) -> None:
    cells = [
        f"{stage} {best[stage]['median']:.0f}/{best[stage]['p95']:.0f}/{best[stage]['max']:.0f}"
        for stage in STAGES
        if stage in best
    ]
    preset = best["preset"]
    print(
        f"{robot:<10} {strategy:<11} best {best['solver'] or '-':<8} "
        + "  ".join(cells)
        + f"  | preset {preset['solver'] or '-'} total {preset['total']['median']:.0f}"
        + " µs (median/p95/max)",
        flush=True,
    )
    for name, total in best.get("all", {}).items():
        print(
            f"{'':<22} {name:<8} total {total['median']:.0f}/{total['p95']:.0f}/{total['max']:.0f}"
        )


if __name__ == "__main__":
    main()
