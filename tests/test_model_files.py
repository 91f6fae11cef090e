"""Model files compile and step with no warning; stances put flat soles where asked."""

from __future__ import annotations

import mujoco
import numpy as np
import pinocchio as pin
import pytest
from conftest import get_robot

from wbc.model.description import SOLE_FRAMES
from wbc.model.exo12 import exo12_path
from wbc.model.registry import robot_names
from wbc.model.stance import compute_stance, sole_targets


def test_exo12_scene_compiles_and_stands_from_keyframe_without_warning() -> None:
    model = mujoco.MjModel.from_xml_path(str(exo12_path().with_name("scene.xml")))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    for _ in range(500):
        mujoco.mj_step(model, data)
    assert all(w.number == 0 for w in data.warning)
    assert np.isfinite(data.qpos).all()


def test_exo12_zero_posture_soles_on_ground_and_mass_in_range() -> None:
    robot = get_robot("exo12")
    data = mujoco.MjData(robot.mj_model)
    mujoco.mj_forward(robot.mj_model, data)
    for frame in SOLE_FRAMES:
        assert abs(data.site(frame).xpos[2]) < 1e-9
    assert 70.0 <= robot.mass <= 90.0
    assert 0.8 <= data.subtree_com[1][2] <= 1.0  # COM height [m]


@pytest.mark.parametrize("name", robot_names())
@pytest.mark.parametrize(("width", "stagger"), [(0.2, 0.0), (0.24, 0.12), (0.18, -0.08)])
def test_stance_places_flat_soles_and_com_over_their_centre(
    name: str, width: float, stagger: float
) -> None:
    robot = get_robot(name)
    stance = compute_stance(robot, width=width, stagger=stagger)
    model, data = robot.pin_model, robot.pin_model.createData()
    pin.framesForwardKinematics(model, data, stance.q)
    targets = sole_targets(width, stagger)
    for k, frame in enumerate(SOLE_FRAMES):
        placement = data.oMf[model.getFrameId(frame)]
        np.testing.assert_allclose(placement.translation, targets[k], atol=1e-8)
        np.testing.assert_allclose(placement.rotation, np.eye(3), atol=1e-8)
    com = pin.centerOfMass(model, data, stance.q)
    np.testing.assert_allclose(com[:2], targets.mean(axis=0)[:2], atol=1e-8)
    lower, upper = model.lowerPositionLimit[7:], model.upperPositionLimit[7:]
    assert np.all(stance.q[7:] >= lower) and np.all(stance.q[7:] <= upper)
