"""Torque and joint-acceleration bounds written into caller-owned variable bound arrays."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import get_robot

from wbc.constraints import JointAccelerationLimits, TorqueLimits
from wbc.exceptions import WbcError
from wbc.model.robot_model import RobotModel
from wbc.qp.layout import VariableLayout


@pytest.mark.parametrize("name", ["exo12", "talos_legs"])
def test_torque_limits_fill_only_the_tau_slice(name: str) -> None:
    robot = get_robot(name)
    layout = VariableLayout.inverse_dynamics(robot.pin_model.nv, len(robot.torque_limits()))
    lb, ub = np.full(layout.size, -7.0), np.full(layout.size, 7.0)
    TorqueLimits.from_robot(layout, robot, scale=0.9).fill(lb, ub)
    tau = layout.slice("tau")
    np.testing.assert_allclose(ub[tau], 0.9 * robot.torque_limits())
    np.testing.assert_allclose(lb[tau], -0.9 * robot.torque_limits())
    outside = np.ones(layout.size, dtype=bool)
    outside[tau] = False
    assert np.all(lb[outside] == -7.0) and np.all(ub[outside] == 7.0)


def test_torque_limit_arguments_are_checked() -> None:
    layout = VariableLayout.inverse_dynamics(18, 12)
    with pytest.raises(WbcError, match="12 values"):
        TorqueLimits(layout, np.ones(11))
    with pytest.raises(WbcError, match="> 0"):
        TorqueLimits(layout, np.zeros(12))
    with pytest.raises(WbcError, match="scale"):
        TorqueLimits(layout, np.ones(12), scale=1.5)
    with pytest.raises(WbcError, match="shape"):
        TorqueLimits(layout, np.ones(12)).fill(np.zeros(3), np.zeros(3))


def test_joint_acceleration_limits_bound_the_actuated_entries_only() -> None:
    model = RobotModel(get_robot("talos_legs"))
    layout = VariableLayout.inverse_dynamics(model.nv, len(model.actuated_v))
    lb, ub = np.full(layout.size, -np.inf), np.full(layout.size, np.inf)
    limits = np.linspace(100.0, 200.0, len(model.actuated_v))
    JointAccelerationLimits(layout, model.actuated_v, limits).fill(lb, ub)
    dv = layout.slice("dv")
    np.testing.assert_allclose(ub[dv][model.actuated_v], limits)
    np.testing.assert_allclose(lb[dv][model.actuated_v], -limits)
    assert np.all(np.isinf(ub[dv][:6])) and np.all(np.isinf(ub[layout.slice("tau")]))
    with pytest.raises(WbcError, match="> 0"):
        JointAccelerationLimits(layout, model.actuated_v, 0.0)
    with pytest.raises(WbcError, match="indices"):
        JointAccelerationLimits(layout, [40], 1.0)
