"""Microseconds per 1 ms control tick of MujocoPlant: physics + state read + contact measurement.

Each robot stands on the ground (soles in contact, so the contact solver and the contact
measurement do real work) under a constant torque command; the timer wraps ``plant.step``, which
does the physics substeps, the divergence check, the contact measurement and the state
conversion to Pinocchio conventions.

Run: ``python benchmarks/plant_step.py [--ticks N] [--substeps N]``
"""

from __future__ import annotations

import argparse
import time

import mujoco
import numpy as np

from wbc.control.joint_pd import JointPD
from wbc.model.registry import robot_names
from wbc.model.robot import load_robot
from wbc.model.robot_model import RobotModel
from wbc.model.stance import compute_stance
from wbc.plant.mujoco_plant import MujocoPlant


def bench(name: str, ticks: int, substeps: int) -> np.ndarray:
    """Per-tick wall times [µs] of ``plant.step`` for robot ``name``."""
    robot = load_robot(name)
    stance = compute_stance(robot, width=0.2)
    plant = MujocoPlant(robot, substeps=substeps)
    model = RobotModel(robot)
    pd = JointPD(model, stance.q[model.actuated_v + 1], kp=800.0, kd=40.0)
    state = plant.reset(stance.q, settle_time=0.3, hold=lambda s: pd.compute(s.q, s.v))
    tau = pd.compute(state.q, state.v)  # hold torque, constant during the timing
    times = np.empty(ticks)
    clock = time.perf_counter_ns
    for k in range(ticks):
        t0 = clock()
        plant.step(tau)
        times[k] = (clock() - t0) * 1e-3
    return times


def breakdown(name: str, calls: int) -> dict[str, float]:
    """Median µs of each part of a tick, each timed alone at a settled stance."""
    robot = load_robot(name)
    stance = compute_stance(robot, width=0.2)
    plant = MujocoPlant(robot)
    plant.reset(stance.q, settle_time=0.3)
    parts = {
        "mj_step": lambda: mujoco.mj_step(plant.model, plant.data),
        "contacts": lambda: plant.contact_sensor.measure(plant.data),
        "state": plant.state,
    }
    out = {}
    clock = time.perf_counter_ns
    for label, call in parts.items():
        times = np.empty(calls)
        for k in range(calls):
            t0 = clock()
            call()
            times[k] = (clock() - t0) * 1e-3
        out[label] = float(np.median(times))
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ticks", type=int, default=3000)
    parser.add_argument("--substeps", type=int, default=1)
    args = parser.parse_args()
    print(
        f"{'robot':<12} {'median µs':>10} {'p95 µs':>8} {'max µs':>8}  ticks={args.ticks} "
        f"substeps={args.substeps}"
    )
    for name in robot_names():
        t = bench(name, args.ticks, args.substeps)
        print(f"{name:<12} {np.median(t):10.1f} {np.percentile(t, 95):8.1f} {t.max():8.1f}")
    print("breakdown, median µs of each part timed alone:")
    for name in robot_names():
        parts = breakdown(name, args.ticks)
        print(f"{name:<12} " + "  ".join(f"{k} {v:.1f}" for k, v in parts.items()))


if __name__ == "__main__":
    main()
