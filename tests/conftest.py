"""Shared fixtures: robots loaded once per session, a standing plant with a joint PD controller."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pytest

from wbc.control.joint_pd import JointPD
from wbc.model.robot import Robot, load_robot
from wbc.model.robot_model import RobotModel
from wbc.model.stance import compute_stance
from wbc.plant.mujoco_plant import MujocoPlant, PlantState
from wbc.plant.push import Push

_ROBOTS: dict[str, Robot] = {}


def get_robot(name: str) -> Robot:
    """Load a robot once per test session."""
    if name not in _ROBOTS:
        _ROBOTS[name] = load_robot(name)
    return _ROBOTS[name]


@dataclass
class Standing:
    """A robot standing in MuJoCo under joint PD, settled."""

    robot: Robot
    plant: MujocoPlant
    model: RobotModel
    controller: JointPD
    state: PlantState

    def run(
        self, seconds: float, on_tick: Callable[[PlantState], None] | None = None
    ) -> PlantState:
        state = self.state
        for _ in range(round(seconds / self.plant.period)):
            state = self.plant.step(self.controller.compute(state.q, state.v))
            if on_tick is not None:
                on_tick(state)
            if state.fallen:
                break
        self.state = state
        return state


def make_standing(
    name: str, pushes: tuple[Push, ...] = (), width: float = 0.2, settle: float = 0.5
) -> Standing:
    robot = get_robot(name)
    stance = compute_stance(robot, width=width)
    plant = MujocoPlant(robot, pushes=pushes)
    model = RobotModel(robot)
    controller = JointPD(model, stance.q[model.actuated_v + 1], kp=800.0, kd=40.0)
    state = plant.reset(stance.q, settle_time=settle, hold=lambda s: controller.compute(s.q, s.v))
    return Standing(robot, plant, model, controller, state)


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(1234)
