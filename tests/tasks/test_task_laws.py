"""Task laws: residual form, feedback signs, convergence under kinematic rollouts, life cycle."""

from __future__ import annotations

from typing import TypeVar

import numpy as np
import pinocchio as pin
import pytest
from conftest import get_robot
from kinematic_rollout import rollout, solve_accelerations
from manifold_fd import ROBOTS, brute_force_momentum, random_state

from wbc.exceptions import ReferenceNotSet, WbcError
from wbc.model.robot_model import RobotModel
from wbc.model.stance import compute_stance
from wbc.qp.layout import VariableLayout
from wbc.tasks import (
    AccelerationRegularization,
    AngularMomentumTask,
    BaseOrientationTask,
    ComTask,
    FootContactTask,
    PostureTask,
    SwingFootTask,
)
from wbc.tasks.base import Task
from wbc.tasks.base_orientation import rotation_z, tilt_error

T = TypeVar("T", bound=Task)
UNIT = {"weight": 1.0, "priority": 0}
SWING_GAINS = {"kp": 400.0, "kd": 40.0, "kp_rot": 400.0, "kd_rot": 40.0}


def _neutral(task: T) -> T:
    """The task with its neutral reference (``set_reference()``: hold, zero or upright)."""
    task.set_reference()  # type: ignore[attr-defined]
    return task


def _setup(name: str = "exo12", seed: int = 0):
    model = RobotModel(get_robot(name))
    layout = VariableLayout.inverse_dynamics(model.nv, len(model.actuated_v))
    q, v = random_state(model.model, np.random.default_rng(seed))
    model.update(q, v)
    return model, layout, q, v


def _yaw(R: np.ndarray) -> float:
    return float(np.arctan2(R[1, 0], R[0, 0]))


def _all_acceleration_tasks(layout: VariableLayout) -> list:
    swing = SwingFootTask(layout, 1, **UNIT, **SWING_GAINS)
    swing.set_reference([0.0, -0.1, 0.1], yaw=0.3)
    return [
        _neutral(ComTask(layout, **UNIT, kp=[1.0, 2.0, 3.0], kd=0.5)),
        _neutral(AngularMomentumTask(layout, **UNIT, kd=3.0)),
        _neutral(BaseOrientationTask(layout, **UNIT, kp=100.0, kd=20.0, frame=None)),
        _neutral(PostureTask(layout, **UNIT, kp=100.0, kd=20.0)),
        _neutral(FootContactTask(layout, 0, **UNIT, kp=10.0, kd=1.0)),
        swing,
        _neutral(AccelerationRegularization(layout, weight=1e-6, priority=0)),
    ]


@pytest.mark.parametrize("name", ROBOTS)
def test_residual_is_task_acceleration_error_and_vanishes_when_met(name: str) -> None:
    model, layout, _, _ = _setup(name, seed=4)
    rng = np.random.default_rng(5)
    for task in _all_acceleration_tasks(layout):
        task.update(model)
        x = rng.standard_normal(layout.size)
        dv = x[layout.slice("dv")]
        expected = task.jacobian @ dv + task.drift - task.desired
        np.testing.assert_allclose(task.objective.residual(x), expected, atol=1e-9)
        assert np.max(np.abs(expected)) > 1e-3  # a random x does not meet the task
        # The minimum-norm dv meeting the reference acceleration zeroes the residual.
        dv_star = np.linalg.lstsq(task.jacobian, task.desired - task.drift, rcond=None)[0]
        x[layout.slice("dv")] = dv_star
        np.testing.assert_allclose(task.objective.residual(x), 0.0, atol=1e-8)


def test_com_law_and_hold_reference() -> None:
    model, layout, _, _ = _setup()
    task = _neutral(ComTask(layout, **UNIT, kp=[0.0, 0.0, 50.0], kd=[0.0, 0.0, 10.0]))
    task.update(model)
    np.testing.assert_allclose(task.position_ref, model.com)  # holds where it starts
    reference = model.com + np.array([0.1, -0.2, 0.05])
    feed_forward = np.array([0.3, -0.4, 0.0])
    task.set_reference(position=reference, velocity=[0.0, 0.0, 0.2], acceleration=feed_forward)
    task.update(model)
    expected = feed_forward + np.array([0.0, 0.0, 50.0]) * (reference - model.com)
    expected += np.array([0.0, 0.0, 10.0]) * (np.array([0.0, 0.0, 0.2]) - model.vcom)
    np.testing.assert_allclose(task.desired, expected)


def test_com_task_brings_the_com_to_its_reference() -> None:
    robot = get_robot("talos_legs")
    model = RobotModel(robot)
    layout = VariableLayout.inverse_dynamics(model.nv, len(model.actuated_v))
    q0 = compute_stance(robot, width=0.2).q
    model.update(q0, np.zeros(model.nv))
    target = model.com + np.array([0.03, -0.02, -0.04])
    task = ComTask(layout, **UNIT, kp=100.0, kd=20.0)
    task.set_reference(position=target)
    posture = _neutral(PostureTask(layout, weight=1e-4, priority=0, kp=100.0, kd=20.0))
    error0 = np.linalg.norm(target - model.com)
    rollout(model, q0, np.zeros(model.nv), [task, posture], seconds=0.8)
    assert np.linalg.norm(target - model.com) < 0.02 * error0


def test_angular_momentum_law_damps_toward_reference() -> None:
    model, layout, q, v = _setup(seed=9)
    task = AngularMomentumTask(layout, **UNIT, kd=[2.0, 3.0, 4.0])
    task.set_reference(momentum=[1.0, 0.0, -1.0], rate=[0.5, 0.0, 0.0])
    task.update(model)
    L = brute_force_momentum(model.model, model.model.createData(), q, v)[3:]
    np.testing.assert_allclose(task.momentum, L, rtol=1e-9, atol=1e-9)
    expected = np.array([0.5, 0.0, 0.0]) - np.array([2.0, 3.0, 4.0]) * (L - [1.0, 0.0, -1.0])
    np.testing.assert_allclose(task.desired, expected, rtol=1e-9)
    # Rollout: dL/dt = -K L exactly, so each axis decays as exp(-K t) (up to Euler steps).
    task.set_reference()
    q, v = rollout(model, q, v, [task], seconds=0.5, dt=0.001)
    L_end = brute_force_momentum(model.model, model.model.createData(), q, v)[3:]
    np.testing.assert_allclose(L_end, L * np.exp(-0.5 * np.array([2.0, 3.0, 4.0])), rtol=5e-3)


def test_posture_law_sign_and_convergence() -> None:
    model, layout, q, _ = _setup(seed=2)
    v = np.zeros(model.nv)
    model.update(q, v)
    task = PostureTask(layout, **UNIT, kp=100.0, kd=20.0)
    q_j = q[model.actuated_q]
    reference = q_j + np.linspace(-0.1, 0.1, len(q_j))
    task.set_reference(reference)
    task.update(model)
    # At rest the desired acceleration points toward the reference, joint by joint.
    np.testing.assert_allclose(task.desired, 100.0 * (reference - q_j))
    assert np.all(np.sign(task.desired) == np.sign(reference - q_j))
    q_end, _ = rollout(model, q, v, [task], seconds=0.8)
    error0 = np.max(np.abs(reference - q_j))
    assert np.max(np.abs(reference - q_end[model.actuated_q])) < 0.02 * error0


def test_posture_holds_the_first_configuration_until_given_positions() -> None:
    model, layout, q, _ = _setup(seed=3)
    task = _neutral(PostureTask(layout, **UNIT, kp=10.0, kd=0.0))
    task.update(model)
    np.testing.assert_allclose(task.positions_ref, q[model.actuated_q])
    np.testing.assert_allclose(task.desired, 0.0, atol=1e-12)


def test_tilt_error_is_the_smallest_uprighting_rotation() -> None:
    rng = np.random.default_rng(0)
    for _ in range(20):
        R = pin.exp3(rng.standard_normal(3))
        e = tilt_error(R)
        assert abs(e[2]) < 1e-15
        upright = pin.exp3(e) @ R
        np.testing.assert_allclose(upright[:, 2], [0.0, 0.0, 1.0], atol=1e-12)
    np.testing.assert_allclose(tilt_error(rotation_z(0.7)), 0.0)


@pytest.mark.parametrize("yaw", [None, 0.4])
def test_base_orientation_task_uprights_the_base(yaw: float | None) -> None:
    model, layout, q, _ = _setup(seed=6)
    v = np.zeros(model.nv)
    q[3:7] = pin.Quaternion(pin.exp3(np.array([0.3, -0.2, 1.0]))).coeffs()
    model.update(q, v)
    task = BaseOrientationTask(layout, **UNIT, kp=100.0, kd=20.0, frame=None)
    task.set_reference(yaw=yaw)
    task.update(model)
    # At rest the commanded angular acceleration is kp times the rotation error.
    np.testing.assert_allclose(task.desired, 100.0 * task.error)
    # Default: the heading the smallest uprighting rotation gives (the error axis stays fixed).
    R0 = model.base_rotation
    expected_heading = yaw if yaw is not None else _yaw(pin.exp3(tilt_error(R0)) @ R0)
    rollout(model, q, v, [task], seconds=1.0)
    R = model.base_rotation
    assert R[2, 2] > 1.0 - 1e-4  # upright
    assert abs(_yaw(R) - expected_heading) < 1e-3


def test_base_orientation_target_rotation_and_errors() -> None:
    model, layout, _, _ = _setup(seed=8)
    task = BaseOrientationTask(layout, **UNIT, kp=100.0, kd=20.0, frame=None)
    target = pin.exp3(np.array([0.1, 0.2, 0.3]))
    task.set_reference(rotation=target)
    task.update(model)
    np.testing.assert_allclose(task.error, pin.log3(target @ model.base_rotation.T))
    with pytest.raises(WbcError, match="not both"):
        task.set_reference(rotation=target, yaw=0.1)
    with pytest.raises(WbcError, match="rotation"):
        task.set_reference(rotation=2.0 * np.eye(3))


def test_foot_contact_holds_anchor_and_shares_arrays_with_its_equality() -> None:
    model, layout, q, _ = _setup(seed=1)
    v = np.zeros(model.nv)
    model.update(q, v)
    task = _neutral(FootContactTask(layout, 0, **UNIT, kp=100.0, kd=20.0))
    equality = task.equality()
    assert equality.A is task.objective.A and equality.b is task.objective.b
    task.update(model)
    np.testing.assert_allclose(task.desired, 0.0, atol=1e-12)  # at the anchor, at rest
    anchor = model.sole_placements_world[0].copy()
    anchor.translation = anchor.translation + np.array([0.01, -0.02, 0.01])
    anchor.rotation = pin.exp3(np.array([0.0, 0.05, 0.02])) @ anchor.rotation
    task.set_reference(anchor)
    task.update(model)
    np.testing.assert_allclose(task.desired[:3], 100.0 * np.array([0.01, -0.02, 0.01]))
    np.testing.assert_allclose(equality.b, task.desired - task.drift)
    rollout(model, q, v, [task], seconds=0.8)
    placement = model.sole_placements_world[0]
    assert np.linalg.norm(placement.translation - anchor.translation) < 1e-3
    assert np.linalg.norm(pin.log3(anchor.rotation @ placement.rotation.T)) < 1e-3
    task.set_active(False)
    assert not np.any(equality.A) and not np.any(equality.b)
    task.update(model)
    assert not np.any(equality.A)


@pytest.mark.parametrize("name", ROBOTS)
def test_swing_foot_task_tracks_its_target(name: str) -> None:
    robot = get_robot(name)
    model = RobotModel(robot)
    layout = VariableLayout.inverse_dynamics(model.nv, len(model.actuated_v))
    q0 = compute_stance(robot, width=0.2).q
    model.update(q0, np.zeros(model.nv))
    start = model.sole_placements_world[1].translation.copy()
    target = start + np.array([0.05, -0.02, 0.04])
    swing = SwingFootTask(layout, 1, **UNIT, **SWING_GAINS)
    with pytest.raises(ReferenceNotSet, match="set_reference"):
        swing.update(model)
    swing.set_reference(target, yaw=0.1)
    # rigid: zero gains, zero sole acceleration
    stance = _neutral(FootContactTask(layout, 0, **UNIT, kp=0.0, kd=0.0))
    anchor = model.sole_placements_world[0].copy()
    # soft: must not move the stance
    posture = _neutral(PostureTask(layout, weight=1e-6, priority=0, kp=10.0, kd=5.0))
    rollout(model, q0, np.zeros(model.nv), [stance, swing, posture], seconds=0.6)
    np.testing.assert_allclose(stance.desired, 0.0)
    held = model.sole_placements_world[0]
    assert np.linalg.norm(held.translation - anchor.translation) < 1e-4
    placement = model.sole_placements_world[1]
    assert np.linalg.norm(placement.translation - target) < 2e-3
    assert abs(_yaw(placement.rotation) - 0.1) < 5e-3


def test_life_cycle_inactive_rows_and_validation() -> None:
    model, layout, _, _ = _setup()
    task = _neutral(ComTask(layout, weight=[1.0, 2.0, 3.0], priority=0, kp=1.0))
    task.update(model)
    A_before = task.objective.A.copy()
    assert np.any(A_before)
    task.set_active(False)
    task.update(model)
    assert task.objective.A.shape == A_before.shape
    assert not np.any(task.objective.A) and not np.any(task.objective.b)
    task.set_active(True)
    task.update(model)
    np.testing.assert_allclose(task.objective.A, A_before)
    np.testing.assert_allclose(task.weight, [1.0, 2.0, 3.0])
    with pytest.raises(WbcError, match="weight"):
        ComTask(layout, weight=-1.0, priority=0)
    with pytest.raises(WbcError, match="weight"):
        ComTask(layout, weight=[1.0, 2.0], priority=0)
    with pytest.raises(WbcError, match="priority"):
        ComTask(layout, weight=1.0, priority=-1)
    with pytest.raises(WbcError, match="kp"):
        ComTask(layout, **UNIT, kp=-1.0)
    with pytest.raises(WbcError, match="modes are"):
        ComTask(layout, **UNIT, mode="momentum")  # type: ignore[arg-type]
    with pytest.raises(WbcError, match="blocks are"):
        ComTask(VariableLayout([("tau", 12)]), **UNIT)


def test_a_task_on_a_wrong_sized_layout_says_so() -> None:
    model = RobotModel(get_robot("exo12"))
    model.update(model.q, model.v)
    task = ComTask(VariableLayout.inverse_dynamics(model.nv + 1, len(model.actuated_v)), **UNIT)
    task.set_reference()
    with pytest.raises(WbcError, match="nv"):
        task.update(model)


def test_rollout_solver_is_exact_for_a_single_task() -> None:
    model, layout, _, _ = _setup(seed=12)
    task = _neutral(ComTask(layout, **UNIT, kp=5.0, kd=1.0))
    dv = solve_accelerations(model, [task])
    np.testing.assert_allclose(task.task_acceleration(dv), task.desired, atol=1e-6)
