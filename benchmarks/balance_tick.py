"""Milliseconds per control tick of the paper's balance controller (alpha_split), exo12 standing.

Times ``BalanceController.compute`` alone (model update, ICP layer, stepping logic, α-split
distribution with its inverse-dynamics solve) on the plant's state, in quiet double support.

Run: ``python benchmarks/balance_tick.py [--ticks N]``
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from wbc.config.balance import BalanceParams
from wbc.control.balance_controller import BalanceController
from wbc.distribution.alpha_split import AlphaSplit
from wbc.model.robot import load_robot
from wbc.model.robot_model import RobotModel
from wbc.model.stance import compute_stance
from wbc.plant.mujoco_plant import MujocoPlant


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ticks", type=int, default=2000)
    args = parser.parse_args()
    robot = load_robot("exo12")
    stance = compute_stance(robot, width=0.22, stagger=0.10)
    plant = MujocoPlant(robot)
    model = RobotModel(robot)
    controller = BalanceController(model, AlphaSplit(), BalanceParams(t_s=0.4))
    plant.reset(stance.q, settle_time=0.2, hold=controller.compute)
    controller.reset()
    times = np.empty(args.ticks)
    clock = time.perf_counter_ns
    for k in range(args.ticks):
        t0 = clock()
        tau = controller.compute(plant.measure())
        times[k] = (clock() - t0) * 1e-6
        plant.step(tau)
    print(
        f"balance tick (exo12, alpha_split, double support): median {np.median(times):.2f} ms, "
        f"p95 {np.percentile(times, 95):.2f} ms, max {times.max():.2f} ms, ticks={args.ticks}"
    )


if __name__ == "__main__":
    main()
