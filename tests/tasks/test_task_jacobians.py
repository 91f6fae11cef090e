"""Every joint-acceleration task: Jacobian and drift against finite differences on the manifold.

At random states (random base pose, joint angles inside their limits, random v) of both robots,
column k of a task's Jacobian must equal the derivative of its task quantity along
q ⊕ t e_k, and its drift :math:`\\dot J v` the derivative of :math:`J(q(t)) v` along
q(t) = q ⊕ t v; both computed from independent kinematics (manifold_fd).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TypeVar

import numpy as np
import pinocchio as pin
import pytest
from conftest import get_robot
from manifold_fd import (
    ROBOTS,
    assert_close,
    brute_force_com,
    brute_force_momentum,
    fd_drift,
    fd_jacobian,
    random_state,
)

from wbc.model.robot_model import RobotModel
from wbc.qp.layout import VariableLayout
from wbc.tasks import (
    AccelerationTask,
    AngularMomentumTask,
    BaseOrientationTask,
    ComTask,
    FootContactTask,
    PostureTask,
    SwingFootTask,
)
from wbc.tasks.base import Task

T = TypeVar("T", bound=Task)
UNIT = {"weight": 1.0, "priority": 0}  # weight and priority: the Jacobians do not depend on them
SWING_GAINS = {"kp": 400.0, "kd": 40.0, "kp_rot": 400.0, "kd_rot": 40.0}


def _neutral(task: T) -> T:
    """The task with its neutral reference (``set_reference()``: hold, zero or upright)."""
    task.set_reference()  # type: ignore[attr-defined]
    return task


@dataclass
class Case:
    """A task and independent callables for its quantity's derivatives."""

    task: AccelerationTask
    jacobian: Callable[[np.ndarray], np.ndarray]  # q -> J (m, nv), by finite differences
    rate: Callable[[np.ndarray, np.ndarray], np.ndarray]  # (q, v) -> J(q) v, independent


def _cases(model: RobotModel) -> list[Case]:
    pm = model.model
    data = pm.createData()
    layout = VariableLayout.inverse_dynamics(model.nv, len(model.actuated_v))
    mass = model.mass
    cases = [
        Case(
            _neutral(ComTask(layout, **UNIT, kp=10.0, kd=2.0)),
            lambda q: fd_jacobian(pm, q, lambda x: brute_force_com(pm, data, x)),
            lambda q, v: brute_force_momentum(pm, data, q, v)[:3] / mass,
        ),
        Case(
            _neutral(AngularMomentumTask(layout, **UNIT, kd=5.0)),
            # L = A_ang(q) v is linear in v: column k is the momentum at v = e_k.
            lambda q: np.array([brute_force_momentum(pm, data, q, e)[3:] for e in np.eye(pm.nv)]).T,
            lambda q, v: brute_force_momentum(pm, data, q, v)[3:],
        ),
        Case(
            _neutral(BaseOrientationTask(layout, **UNIT, kp=100.0, kd=20.0, frame=None)),
            lambda q: fd_jacobian(pm, q, lambda x: pin.XYZQUATToSE3(x[:7]).rotation, True),
            lambda q, v: pin.XYZQUATToSE3(q[:7]).rotation @ v[3:6],
        ),
    ]
    joint_q = np.array(
        [pm.joints[pm.getJointId(n)].idx_q for n in model.robot.description.joint_names]
    )
    joint_v = np.array(
        [pm.joints[pm.getJointId(n)].idx_v for n in model.robot.description.joint_names]
    )
    cases.append(
        Case(
            _neutral(PostureTask(layout, **UNIT, kp=100.0, kd=20.0)),
            lambda q: fd_jacobian(pm, q, lambda x: x[joint_q]),
            lambda q, v: v[joint_v],
        )
    )
    for foot, fid in enumerate(model.sole_frame_ids):

        def placement(x: np.ndarray, fid: int = fid) -> pin.SE3:
            pin.framesForwardKinematics(pm, data, x)
            return data.oMf[fid]

        def jacobian(q: np.ndarray, placement: Callable = placement) -> np.ndarray:
            return np.vstack(
                [
                    fd_jacobian(pm, q, lambda x: placement(x).translation.copy()),
                    fd_jacobian(pm, q, lambda x: placement(x).rotation.copy(), True),
                ]
            )

        def twist(q: np.ndarray, v: np.ndarray, fid: int = fid) -> np.ndarray:
            pin.forwardKinematics(pm, data, q, v)
            return pin.getFrameVelocity(pm, data, fid, pin.LOCAL_WORLD_ALIGNED).vector

        contact = _neutral(FootContactTask(layout, foot, **UNIT, kp=30.0, kd=5.0))
        swing = SwingFootTask(layout, foot, **UNIT, **SWING_GAINS)
        swing.set_reference(position=[0.1, 0.2, 0.05], velocity=[0.3, 0.0, 0.1], yaw=0.2)
        cases += [Case(contact, jacobian, twist), Case(swing, jacobian, twist)]
    return cases


@pytest.mark.parametrize("name", ROBOTS)
def test_jacobians_and_drifts_match_finite_differences(name: str) -> None:
    model = RobotModel(get_robot(name))
    rng = np.random.default_rng(7)
    cases = _cases(model)
    for _ in range(3):
        q, v = random_state(model.model, rng)
        model.update(q, v)
        for case in cases:
            task = case.task
            task.update(model)
            try:
                assert_close(task.jacobian, case.jacobian(q))
                assert_close(task.drift, fd_drift(model.model, q, v, case.rate))
            except AssertionError as error:
                raise AssertionError(f"{name}, {task!r}: {error}") from None
            # The residual form: A[:, dv] = J, b = a_d - drift.
            dv = task.layout.slice("dv")
            np.testing.assert_array_equal(task.objective.A[:, dv], task.jacobian)
            np.testing.assert_allclose(task.objective.b, task.desired - task.drift)


@pytest.mark.parametrize("name", ROBOTS)
def test_model_terms_match_independent_computations(name: str) -> None:
    """RobotModel's added terms: A_G, its drift, the COM drift and the base Jacobian/drift."""
    model = RobotModel(get_robot(name))
    pm, data = model.model, model.model.createData()
    rng = np.random.default_rng(11)
    for _ in range(2):
        q, v = random_state(pm, rng)
        model.update(q, v)
        assert_close(model.A_G @ v, brute_force_momentum(pm, data, q, v))
        assert_close(model.A_G[:3], model.mass * model.J_com, rtol=1e-10)
        assert_close(
            model.A_G_drift,
            fd_drift(pm, q, v, lambda x, w: brute_force_momentum(pm, data, x, w)),
        )
        assert_close(model.com_drift, model.A_G_drift[:3] / model.mass, rtol=1e-12)

        def base_twist(x: np.ndarray, w: np.ndarray) -> np.ndarray:
            placement = pin.XYZQUATToSE3(x[:7])
            return np.concatenate([placement.rotation @ w[:3], placement.rotation @ w[3:6]])

        assert_close(model.J_base @ v, base_twist(q, v))
        assert_close(model.base_drift, fd_drift(pm, q, v, base_twist))
        np.testing.assert_allclose(model.q[model.actuated_q], q[7:])


def test_linear_momentum_mode_scales_rows_by_the_mass() -> None:
    model = RobotModel(get_robot("exo12"))
    layout = VariableLayout.inverse_dynamics(model.nv, len(model.actuated_v))
    q, v = random_state(model.model, np.random.default_rng(3))
    model.update(q, v)
    acceleration = ComTask(layout, **UNIT, kp=4.0, kd=1.0)
    momentum = ComTask(layout, **UNIT, kp=4.0, kd=1.0, mode="linear_momentum")
    for task in (acceleration, momentum):
        task.set_reference(position=[0.0, 0.0, 0.8], velocity=[0.1, 0.0, 0.0])
        task.update(model)
    np.testing.assert_allclose(momentum.objective.A, model.mass * acceleration.objective.A)
    np.testing.assert_allclose(momentum.objective.b, model.mass * acceleration.objective.b)
    np.testing.assert_allclose(momentum.objective.A[:, layout.slice("dv")], model.A_G[:3])
