"""A task of one's own in a ``wbc_qp`` stack: turn the pelvis to a heading while balancing.

:class:`PelvisYawTask` subclasses :class:`~wbc.tasks.base.AccelerationTask` and gives only its
Jacobian, drift and desired value; the base class turns them into the QP rows. The pelvis
heading ψ (yaw of the root body, world z) follows a PD law in angular acceleration,

.. math::
   J_{\\omega_z} \\dot v + \\dot J_{\\omega_z} v = \\dot\\omega_z^d, \\qquad
   \\dot\\omega_z^d = k_p\\, \\mathrm{wrap}(\\psi^d - \\psi) - k_d\\, \\omega_z

with :math:`J_{\\omega_z}` the last row of the root body's Jacobian (LOCAL_WORLD_ALIGNED: ω in
world axes) and its drift; for a trunk near upright :math:`\\dot\\psi = \\omega_z`. The preset's
``base_orientation`` task only corrects tilt (upright at the current heading), so the heading is
free for this task; the posture task pulls the hip rotations back a little.

The stack is the shipped ``tasks/exo12_wbc_qp.yaml`` (its pushes left out); after settling, the
task is added with ``formulation.add_task(task)`` and asks for the pelvis turned by ``--turn``
rad. Run from the repository root::

    python3 examples/custom_task.py [--duration 2.0] [--turn 0.1]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import mujoco
import numpy as np
from numpy.typing import ArrayLike

from wbc.config import load_scenario
from wbc.distribution.wbc_qp import WbcQp
from wbc.exceptions import WbcError
from wbc.model.robot_model import RobotModel
from wbc.plant.mujoco_plant import MujocoPlant
from wbc.qp.layout import VariableLayout
from wbc.sim.controllers import BalanceRun
from wbc.sim.runner import PreparedRun, prepare_run
from wbc.tasks.base import AccelerationTask

STACK = Path(__file__).resolve().parents[1] / "tasks" / "exo12_wbc_qp.yaml"


def yaw_of(rotation: np.ndarray) -> float:
    """Heading ψ [rad] of a rotation (3, 3): the angle of its x axis about world z."""
    return float(np.arctan2(rotation[1, 0], rotation[0, 0]))


def wrap(angle: float) -> float:
    """An angle [rad] in (-π, π]."""
    return float(np.arctan2(np.sin(angle), np.cos(angle)))


class PelvisYawTask(AccelerationTask):
    """The root body's heading at a target ψ^d, 1 row of world-z angular acceleration [rad/s²].

    Args:
        layout: decision-vector layout (uses ``dv``).
        weight: weight [s⁴/rad²].
        priority: hierarchy level (``priority: strict`` stacks).
        kp: heading gain [1/s²], >= 0.
        kd: yaw-rate gain [1/s], >= 0.

    Attributes:
        error: :math:`\\mathrm{wrap}(\\psi^d - \\psi)` at the last update [rad].
    """

    def __init__(
        self, layout: VariableLayout, *, weight: ArrayLike, priority: int, kp: float, kd: float
    ) -> None:
        super().__init__(layout, 1, weight=weight, priority=priority, name="pelvis_yaw")
        if not (kp >= 0.0 and kd >= 0.0):
            raise WbcError(f"pelvis_yaw: gains must be >= 0, got kp = {kp}, kd = {kd}")
        self.kp, self.kd = float(kp), float(kd)
        self.yaw_ref = 0.0
        self.error = 0.0

    def set_reference(self, yaw: float) -> None:
        """Target heading ψ^d [rad], world."""
        self.yaw_ref = float(yaw)
        self._mark_reference_set()

    def _compute(self, model: RobotModel) -> None:
        self.error = wrap(self.yaw_ref - yaw_of(model.base_rotation))
        self.jacobian[0] = model.J_base[5]  # ω_z = J_base[5] v (world axes)
        self.drift[0] = model.base_drift[5]
        self.desired[0] = self.kp * self.error - self.kd * model.base_omega_world[2]


def mujoco_heading(plant: MujocoPlant, body: str) -> float:
    """Heading ψ [rad] of a free-jointed body in MuJoCo's own state: its joint's quaternion in
    ``qpos`` (``xmat`` would be the pose before the last step's integration)."""
    joint = plant.model.body(body).jntadr[0]
    address = plant.model.jnt_qposadr[joint]
    rotation = np.zeros(9)
    mujoco.mju_quat2Mat(rotation, plant.data.qpos[address + 3 : address + 7])  # (w, x, y, z)
    return yaw_of(rotation.reshape(3, 3))


def prepare(stack: Path = STACK) -> tuple[PreparedRun, WbcQp]:
    """The stack's robot settled in MuJoCo under its ``wbc_qp`` controller (no pushes)."""
    scenario = load_scenario(stack)
    prepared = prepare_run(scenario.model_copy(update={"pushes": ()}))
    run = prepared.controller
    if not isinstance(run, BalanceRun) or not isinstance(run.controller.strategy, WbcQp):
        raise WbcError(f"{stack}: the example needs a balance controller with strategy wbc_qp")
    return prepared, run.controller.strategy


def add_pelvis_yaw(strategy: WbcQp, yaw: float) -> PelvisYawTask:
    """A :class:`PelvisYawTask` toward ``yaw`` [rad] added to the strategy's formulation."""
    formulation = strategy.formulation
    task = PelvisYawTask(formulation.layout, weight=10.0, priority=1, kp=100.0, kd=20.0)
    task.set_reference(yaw)
    return formulation.add_task(task)  # in the QP from the next tick on


def run(duration: float = 2.0, turn: float = 0.1, stack: Path = STACK) -> np.ndarray:
    """Turn the pelvis by ``turn`` [rad] for ``duration`` [s]; returns the heading error after
    each tick [rad], measured in MuJoCo's state (not the controller's model)."""
    prepared, strategy = prepare(stack)
    plant, pelvis = prepared.plant, prepared.robot.description.base_body
    target = mujoco_heading(plant, pelvis) + turn
    add_pelvis_yaw(strategy, target)
    errors = []
    for _ in range(round(duration / plant.period)):
        tau = prepared.controller.compute(plant.measure())
        state = plant.step(tau)
        errors.append(wrap(target - mujoco_heading(plant, pelvis)))
        if state.fallen:
            raise WbcError(f"fell at t = {state.t:.3f} s ({state.fall_reason})")
    return np.array(errors)


def main(argv: list[str] | None = None) -> None:
    """Command line: ``--duration`` [s], ``--turn`` [rad], ``--stack`` a wbc_qp YAML stack."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=2.0, help="simulated time [s]")
    parser.add_argument("--turn", type=float, default=0.1, help="pelvis turn asked [rad]")
    parser.add_argument("--stack", type=Path, default=STACK, help="a wbc_qp task-stack YAML")
    args = parser.parse_args(argv)
    errors = run(args.duration, args.turn, args.stack)
    print(
        f"pelvis heading error (MuJoCo): {np.degrees(args.turn):.2f} deg asked, "
        f"{np.degrees(errors[-1]):.2f} deg left after {args.duration:.1f} s"
    )


if __name__ == "__main__":
    main()
