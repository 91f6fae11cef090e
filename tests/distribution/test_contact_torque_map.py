"""The contact-torque map solves the floating-base dynamics with the feet's accelerations.

Checked at random states (around the standing posture, seeded) of both robots against the
equations themselves, rebuilt here from the model's M, h, sole Jacobians and drifts:
M v̇ + h + D v_j = Sᵀτ + Σ Jᵢᵀwᵢ, Jᵢ v̇ + J̇ᵢv = aᵢ.
The map solves the normal equations (squared condition number): residuals to 1e-5, not 1e-12.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from wbc.distribution.contact_dynamics import ContactTorqueMap
from wbc.model.robot import load_robot
from wbc.model.robot_model import RobotModel


@pytest.mark.parametrize("robot_name", ["exo12", "talos_legs"])
@pytest.mark.parametrize("stance", [(True, True), (True, False)])
def test_solution_meets_the_dynamics_and_the_foot_accelerations(
    robot_name: str, stance: tuple[bool, bool]
) -> None:
    rng = np.random.default_rng(7)  # every draw from this seeded generator: reproducible
    robot = load_robot(robot_name)
    model = RobotModel(robot)
    torque_map = ContactTorqueMap(model, 2, regularization=1e-12)
    standing = robot.standing_configuration()
    for _ in range(3):
        # Around the standing posture (knees bent: away from the straight-knee singularity,
        # where the normal equations' squared condition number would eat the tolerance).
        q = standing.copy()
        q[:3] += rng.normal(size=3) * 0.05
        q[3:7] = pin.Quaternion(pin.exp3(rng.normal(size=3) * 0.1)).coeffs()
        q[7:] += rng.uniform(-0.2, 0.2, size=model.model.nq - 7)
        model.update(q, rng.normal(size=model.nv) * 0.2)
        wrenches = rng.normal(size=(2, 6)) * np.array([30, 30, 300, 5, 5, 2])
        accelerations = rng.normal(size=(2, 6)) * 0.1
        tau, dv = torque_map.solve(stance, wrenches, accelerations)
        generalized = np.zeros(model.nv)
        generalized[model.actuated_v] = tau
        for foot in range(2):
            if stance[foot]:
                generalized += model.J_soles[foot].T @ wrenches[foot]
        damping = np.zeros(model.nv)
        damping[model.actuated_v] = model.joint_damping * model.v[model.actuated_v]
        scale = 1.0 + np.abs(model.h).max()
        assert np.abs(model.M @ dv + model.h + damping - generalized).max() < 1e-5 * scale
        for foot in range(2):
            achieved = model.J_soles[foot] @ dv + model.sole_drifts[foot]
            np.testing.assert_allclose(achieved, accelerations[foot], atol=1e-5)
