"""Controller states for the QP-strategy tests: the ICP layer's output and a contact plan at a
perturbed standing state of a robot, in double or single support."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from conftest import get_robot

from wbc.balance.contact_plan import ContactPlan, Phase, SwingTarget
from wbc.balance.layer import BalanceLayer, BalanceOutput
from wbc.control.balance_controller import BalanceController
from wbc.distribution.alpha_split import AlphaSplit
from wbc.model.robot_model import RobotModel
from wbc.model.stance import compute_stance


def ground_frame(rotation: np.ndarray) -> np.ndarray:
    """Flat frame at a sole's yaw (written out here, independently of the library): the cones
    bound the wrench against the ground's normal."""
    yaw = np.arctan2(rotation[1, 0], rotation[0, 0])
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


@dataclass
class TickInputs:
    model: RobotModel
    balance: BalanceOutput
    contacts: ContactPlan
    q_ref: np.ndarray  # standing joint positions (nj,)


def make_inputs(robot_name: str, single_support: bool, seed: int = 0) -> TickInputs:
    """A standing robot with a random small velocity (and a push-like COM velocity)."""
    robot = get_robot(robot_name)
    stance = compute_stance(robot, width=0.2, stagger=0.05)
    model = RobotModel(robot)
    rng = np.random.default_rng(seed)
    v = 0.05 * rng.standard_normal(model.nv)
    v[0] += 0.2  # forward base velocity: the ICP moves ahead of the COM
    q = pin.integrate(model.model, stance.q, 0.01 * rng.standard_normal(model.nv))
    model.update(q, v)
    controller = BalanceController(model, AlphaSplit())
    layer = BalanceLayer(model.mass)
    stance_flags = (True, False) if single_support else (True, True)
    controller._stance = stance_flags  # the feet the layer sees
    feet = controller.feet_state()
    balance = layer.update(
        0.0, model.com, model.vcom, feet, model.base_rotation, model.base_omega_world
    )
    if single_support:
        right = model.sole_placements_world[1].translation
        swing = SwingTarget(
            foot=1,
            position=right + np.array([0.02, 0.0, 0.03]),
            velocity=np.array([0.3, 0.0, 0.1]),
            acceleration=np.zeros(3),
            yaw=0.0,
        )
        contacts = ContactPlan(Phase.SWING, stance_flags, 0.0, 0, swing)
    else:
        contacts = ContactPlan(Phase.DOUBLE_SUPPORT, stance_flags, 0.0, None, None)
    return TickInputs(model, balance, contacts, stance.q[model.actuated_v + 1].copy())
