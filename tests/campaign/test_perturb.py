"""Robustness axes: the controller's mismatched model and the measurement filter."""

from __future__ import annotations

import mujoco
import numpy as np
import pinocchio as pin
from conftest import get_robot

from wbc.campaign.perturb import MeasurementFilter, scale_body_inertia
from wbc.model.measurement import Measurement


def test_operator_mass_scaled_changes_mass_and_com_as_mujoco_says() -> None:
    """Mass and COM of the scaled model against MuJoCo's own body masses and COMs (world
    positions of the body COMs at the same configuration, the operator's mass scaled)."""
    robot = get_robot("exo12")
    factor = 1.3
    model = scale_body_inertia(robot, "phantom", factor)
    q = robot.standing_configuration()
    data = model.createData()
    com = pin.centerOfMass(model, data, q)
    mj = robot.mj_model
    mjd = mujoco.MjData(mj)
    mjd.qpos[:] = mj.qpos0
    # the standing posture in MuJoCo: the same joints by name, base at the same place
    for joint, angle in robot.description.standing_posture().items():
        mjd.qpos[mj.joint(joint).qposadr[0]] = angle
    mjd.qpos[:3] = q[:3]
    mjd.qpos[3:7] = [q[6], q[3], q[4], q[5]]
    mujoco.mj_forward(mj, mjd)
    masses = mj.body_mass.copy()
    masses[mj.body("phantom").id] *= factor
    expected = (masses[:, None] * mjd.xipos).sum(axis=0) / masses.sum()
    assert abs(pin.computeTotalMass(model) - masses.sum()) < 1e-9
    np.testing.assert_allclose(com, expected, atol=1e-9)
    assert abs(pin.computeTotalMass(robot.pin_model) - mj.body_mass.sum()) < 1e-9  # untouched


def _measurement(t: float) -> Measurement:
    return Measurement(t, np.r_[np.zeros(6), 1.0, np.full(12, t)], np.full(18, t), np.ones(2))


def test_one_tick_delay_gives_the_previous_measurement() -> None:
    delay = MeasurementFilter(0.0, 0.0, 1, np.random.default_rng(0))
    seen = [delay(_measurement(0.001 * k)).t for k in range(4)]
    assert seen == [0.0, 0.0, 0.001, 0.002]


def test_noise_only_on_the_joints_with_the_given_spread() -> None:
    noisy = MeasurementFilter(0.01, 0.1, 0, np.random.default_rng(0))
    q_err, v_err = [], []
    for _ in range(2000):
        m = _measurement(0.0)
        out = noisy(m)
        assert np.array_equal(out.q[:7], m.q[:7]) and np.array_equal(out.v[:6], m.v[:6])
        q_err.append(out.q[7:] - m.q[7:])
        v_err.append(out.v[6:] - m.v[6:])

    assert abs(np.std(q_err) - 0.01) < 0.0005
    assert abs(np.std(v_err) - 0.1) < 0.005
