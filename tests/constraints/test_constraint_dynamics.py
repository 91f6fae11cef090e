"""DynamicsConstraint against Pinocchio's ABA with the contact wrenches as external forces."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from conftest import get_robot

from wbc.constraints import DynamicsConstraint
from wbc.exceptions import WbcError
from wbc.model.robot_model import RobotModel
from wbc.qp.layout import VariableLayout

ROBOTS = ("exo12", "talos_legs")


def _random_state(model: pin.Model, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    q = pin.neutral(model)
    q[:3] = rng.uniform(-0.5, 0.5, 3)
    quat = rng.standard_normal(4)
    q[3:7] = quat / np.linalg.norm(quat)
    q[7:] = rng.uniform(model.lowerPositionLimit[7:], model.upperPositionLimit[7:])
    return q, rng.standard_normal(model.nv)


def _aba_acceleration(
    model: RobotModel, q, v, tau, wrenches, feet=(0, 1), damping: np.ndarray | None = None
) -> np.ndarray:
    """v̇ from ABA: joint torques minus damping, sole wrenches as external joint forces."""
    pm = model.model
    data = pm.createData()
    pin.framesForwardKinematics(pm, data, q)
    joints_v = np.array(
        [pm.joints[pm.getJointId(n)].idx_v for n in model.robot.description.joint_names]
    )
    damping = np.asarray(pm.damping)[joints_v] if damping is None else damping
    tau_full = np.zeros(pm.nv)
    tau_full[joints_v] = tau - damping * v[joints_v]
    fext = pin.StdVec_Force()
    for _ in range(pm.njoints):
        fext.append(pin.Force.Zero())
    for foot in feet:
        fid = pm.getFrameId(("left_sole", "right_sole")[foot])
        joint = pm.frames[fid].parentJoint
        origin = data.oMf[fid].translation
        f, m = wrenches[foot, :3], wrenches[foot, 3:]
        # (force, moment about the sole origin, world axes) -> spatial force at the world origin
        force_world = pin.Force(f, m + np.cross(origin, f))
        fext[joint] = fext[joint] + data.oMi[joint].actInv(force_world)
    return pin.aba(pm, data, q, v, tau_full, fext)


@pytest.mark.parametrize("name", ROBOTS)
def test_equality_holds_at_the_aba_acceleration(name: str, rng) -> None:
    model = RobotModel(get_robot(name))
    nj = len(model.actuated_v)
    layout = VariableLayout.inverse_dynamics(model.nv, nj)
    constraint = DynamicsConstraint(layout)
    for _ in range(5):
        q, v = _random_state(model.model, rng)
        tau = rng.uniform(-50.0, 50.0, nj)
        wrenches = rng.standard_normal((2, 6)) * [50, 50, 300, 20, 20, 10]
        model.update(q, v)
        equality = constraint.update(model)
        dv = _aba_acceleration(model, q, v, tau, wrenches)
        x = np.concatenate([dv, tau, wrenches[0], wrenches[1]])
        assert equality.violation(x) <= 1e-8
        # Not trivially satisfied: other accelerations or wrenches break it.
        x_wrong = x.copy()
        x_wrong[layout.wrench(1)] += 1.0
        assert equality.violation(x_wrong) > 1e-3


def test_damping_enters_on_the_actuated_joints(rng) -> None:
    model = RobotModel(get_robot("exo12"))
    assert np.any(model.joint_damping > 0.0)
    layout = VariableLayout.inverse_dynamics(model.nv, len(model.actuated_v))
    q, v = _random_state(model.model, rng)
    model.update(q, v)
    equality = DynamicsConstraint(layout).update(model)
    tau, wrenches = rng.standard_normal(12), np.zeros((2, 6))
    undamped = _aba_acceleration(model, q, v, tau, wrenches, damping=np.zeros(12))
    x = np.concatenate([undamped, tau, np.zeros(12)])
    assert equality.violation(x) > 1e-3  # the plant's damping is not optional


def test_a_foot_out_of_contact_has_no_effect(rng) -> None:
    model = RobotModel(get_robot("talos_legs"))
    layout = VariableLayout.inverse_dynamics(model.nv, len(model.actuated_v))
    constraint = DynamicsConstraint(layout)
    constraint.set_contacts([True, False])
    q, v = _random_state(model.model, rng)
    model.update(q, v)
    equality = constraint.update(model)
    assert not np.any(equality.A[:, layout.wrench(1)])
    tau, wrenches = rng.standard_normal(12), rng.standard_normal((2, 6)) * 100
    dv = _aba_acceleration(model, q, v, tau, wrenches, feet=(0,))
    assert equality.violation(np.concatenate([dv, tau, wrenches[0], wrenches[1]])) <= 1e-8
    with pytest.raises(WbcError, match="contact flags"):
        constraint.set_contacts([True])


def test_layout_model_mismatch_is_reported() -> None:
    model = RobotModel(get_robot("exo12"))
    model.update(model.q, model.v)
    with pytest.raises(WbcError, match="nv"):
        DynamicsConstraint(VariableLayout.inverse_dynamics(model.nv, 11)).update(model)
