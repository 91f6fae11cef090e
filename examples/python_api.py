"""The Python API: a robot, a controller from a YAML stack, a control loop against MuJoCo.

What ``wbc run`` builds, written out layer by layer (:func:`wbc.sim.runner.prepare_run` does the
building and settling in one call): the validated YAML stack, the robot (MuJoCo and Pinocchio
from one source), the controller's model, the strategy of the stack's ``controller`` section
(``wbc_qp`` in the shipped preset), the ICP balance controller, the MuJoCo plant settled in the
stance, then one :class:`~wbc.model.measurement.Measurement` → τ → ``plant.step`` per tick, with
one forward push (the paper's first, 80 N for 0.15 s) on the robot's push body.

Run from the repository root::

    python3 examples/python_api.py [--duration 2.0] [--stack tasks/exo12_wbc_qp.yaml]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from wbc.config import load_scenario
from wbc.control.balance_controller import BalanceController
from wbc.distribution.registry import make_strategy
from wbc.model.robot import load_robot
from wbc.model.robot_model import RobotModel
from wbc.model.stance import compute_stance
from wbc.plant.mujoco_plant import MujocoPlant, PlantState
from wbc.plant.push import Push

STACK = Path(__file__).resolve().parents[1] / "tasks" / "exo12_wbc_qp.yaml"


def run(stack: Path = STACK, duration: float = 2.0) -> PlantState:
    """Balance the stack's robot in MuJoCo for ``duration`` [s]; returns the last plant state."""
    scenario = load_scenario(stack)  # the YAML stack, validated (robot, stance, controller)
    robot = load_robot(scenario.robot)  # MuJoCo and Pinocchio models from one source
    model = RobotModel(robot)  # the controller's model: one Pinocchio pass per tick
    stance = compute_stance(robot, width=scenario.stance.width, stagger=scenario.stance.stagger)
    config = scenario.controller  # strategy, solver, tasks, constraints, ICP layer, stepping
    strategy = make_strategy(config, model, q_ref=stance.q[model.actuated_q])
    controller = BalanceController(model, strategy, config.icp, config.stepping)
    plant = MujocoPlant(robot, period=scenario.control.period)
    plant.add_push(Push(robot.description.push_body, (0.0, 0.0, 0.0), (80.0, 0.0, 0.0), 0.5, 0.15))
    state = plant.reset(stance.q, settle_time=0.5, hold=controller.compute)
    controller.reset()  # no plan, double support: the run starts here
    for _ in range(round(duration / plant.period)):
        tau = controller.compute(plant.measure())  # t, q, v, foot loads -> joint torques [N m]
        state = plant.step(tau)
        if state.fallen:
            break
    return state


def main(argv: list[str] | None = None) -> None:
    """Command line: ``--duration`` [s] of simulation, ``--stack`` a YAML stack."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=2.0, help="simulated time [s]")
    parser.add_argument("--stack", type=Path, default=STACK, help="a scenario / task-stack YAML")
    args = parser.parse_args(argv)
    state = run(args.stack, args.duration)
    outcome = f"FELL ({state.fall_reason})" if state.fallen else "standing"
    base = np.round(state.q[:3], 3)
    print(f"t = {state.t:.3f} s: {outcome}, base at {base} m")


if __name__ == "__main__":
    main()
