"""Pinocchio and MuJoCo agree on every robot: mass, COM, M(q), bias forces, sole frames, joint map.

Random configurations and velocities; MuJoCo quantities are converted to Pinocchio conventions with
:class:`wbc.plant.conventions.JointMap` (the one place that knows the conventions) and compared to
Pinocchio's own computation at 1e-8 relative tolerance.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from wbc.model.description import SOLE_FRAMES
from wbc.model.registry import robot_names
from wbc.model.robot import Robot, load_robot
from wbc.plant.conventions import JointMap

RTOL = 1e-8


@pytest.fixture(scope="module", params=robot_names())
def robot(request: pytest.FixtureRequest) -> Robot:
    return load_robot(request.param)


def _random_state(robot: Robot, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    model = robot.pin_model
    lower = model.lowerPositionLimit.copy()
    upper = model.upperPositionLimit.copy()
    lower[:3], upper[:3] = -1.0, 1.0
    lower[3:7], upper[3:7] = -1.0, 1.0
    q = rng.uniform(lower, upper)  # the seeded generator, not Pinocchio's own
    q[3:7] = rng.normal(size=4)
    q[3:7] /= np.linalg.norm(q[3:7])
    v = rng.normal(size=model.nv)
    return q, v


def _close(a: np.ndarray, b: np.ndarray) -> bool:
    return bool(np.linalg.norm(a - b) <= RTOL * max(1.0, np.linalg.norm(b)))


def test_joint_order_map(robot: Robot) -> None:
    jmap = JointMap.build(robot.mj_model, robot.pin_model, robot.description.joint_names)
    assert len(set(jmap.mj_dof)) == len(jmap.joint_names) == 12
    for k, name in enumerate(jmap.joint_names):
        assert robot.mj_model.joint(name).dofadr[0] == jmap.mj_dof[k]
        assert robot.pin_model.names[robot.pin_model.getJointId(name)] == name
        act = robot.mj_model.actuator(jmap.mj_actuator[k])
        assert act.trnid[0] == robot.mj_model.joint(name).id


def test_roundtrip_conversion(robot: Robot) -> None:
    rng = np.random.default_rng(0)
    jmap = JointMap.build(robot.mj_model, robot.pin_model, robot.description.joint_names)
    q, v = _random_state(robot, rng)
    qpos = jmap.qpos_mj(q)
    np.testing.assert_allclose(jmap.q_pin(qpos), q, atol=1e-14)
    np.testing.assert_allclose(jmap.v_pin(q, jmap.qvel_mj(q, v)), v, atol=1e-13)


def test_dynamics_agree(robot: Robot) -> None:
    rng = np.random.default_rng(42)
    mj_model, pin_model = robot.mj_model, robot.pin_model
    mj_data, pin_data = mujoco.MjData(mj_model), pin_model.createData()
    jmap = JointMap.build(mj_model, pin_model, robot.description.joint_names)
    assert np.isclose(mj_model.body_mass.sum(), pin.computeTotalMass(pin_model), rtol=RTOL)
    M_mj = np.zeros((mj_model.nv, mj_model.nv))
    for _ in range(10):
        q, v = _random_state(robot, rng)
        mj_data.qpos[:] = jmap.qpos_mj(q)
        mj_data.qvel[:] = jmap.qvel_mj(q, v)
        mujoco.mj_forward(mj_model, mj_data)
        mujoco.mj_fullM(mj_model, mj_data, M_mj)

        M_pin = pin.crba(pin_model, pin_data, q)
        M_pin = np.triu(M_pin) + np.triu(M_pin, 1).T
        assert _close(jmap.mass_matrix_pin(q, M_mj), M_pin)

        h_pin = pin.nonLinearEffects(pin_model, pin_data, q, v)
        assert _close(jmap.bias_pin(q, v, M_mj, mj_data.qfrc_bias), h_pin)

        com_pin = pin.centerOfMass(pin_model, pin_data, q, v)
        root = int(mj_model.jnt_bodyid[0])  # the free joint is joint 0: its body is the root
        assert _close(mj_data.subtree_com[root], com_pin)
        # COM velocity: MuJoCo's linear momentum / mass via mj_subtreeVel.
        mujoco.mj_subtreeVel(mj_model, mj_data)
        assert _close(mj_data.subtree_linvel[root], pin_data.vcom[0])

        pin.computeJointJacobians(pin_model, pin_data, q)
        pin.updateFramePlacements(pin_model, pin_data)
        T = jmap.velocity_transform(q)
        jacp, jacr = np.zeros((3, mj_model.nv)), np.zeros((3, mj_model.nv))
        for frame in SOLE_FRAMES:
            site = mj_model.site(frame).id
            fid = pin_model.getFrameId(frame)
            oMf = pin_data.oMf[fid]
            assert _close(mj_data.site_xpos[site], oMf.translation)
            assert _close(mj_data.site_xmat[site].reshape(3, 3), oMf.rotation)
            mujoco.mj_jacSite(mj_model, mj_data, jacp, jacr, site)
            J_pin = pin.getFrameJacobian(pin_model, pin_data, fid, pin.LOCAL_WORLD_ALIGNED)
            assert _close(np.vstack([jacp, jacr]) @ T, J_pin)


def test_model_compiles_and_steps_without_warning(robot: Robot) -> None:
    data = mujoco.MjData(robot.mj_model)
    mujoco.mj_resetData(robot.mj_model, data)
    data.qpos[2] = 2.0
    for _ in range(200):
        mujoco.mj_step(robot.mj_model, data)
    assert all(w.number == 0 for w in data.warning)
    assert np.all(np.isfinite(data.qpos))
