"""MujocoPlant against physics: standing, quiet-stance COP, push impulses, clamping, divergence."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from conftest import get_robot, make_standing

from wbc.exceptions import ModelError, SimulationDiverged
from wbc.model.measurement import Measurement
from wbc.model.registry import robot_names
from wbc.model.stance import compute_stance
from wbc.plant.mujoco_plant import MujocoPlant
from wbc.plant.push import Push

ROBOTS = robot_names()


@pytest.mark.parametrize("name", ROBOTS)
def test_joint_pd_keeps_robot_standing_5s(name: str) -> None:
    standing = make_standing(name)
    base0 = standing.state.q[:3].copy()
    state = standing.run(5.0)
    assert not state.fallen, state.fall_reason
    assert state.t == pytest.approx(5.0)
    assert np.linalg.norm(state.q[:3] - base0) < 0.01


@pytest.mark.parametrize("name", ROBOTS)
def test_quiet_stance_cop_is_com_projection(name: str) -> None:
    standing = make_standing(name, settle=1.0)
    state = standing.run(0.2)
    standing.model.update(state.q, state.v)
    com = standing.model.com
    cop = state.contacts.cop_world
    assert np.linalg.norm(cop[:2] - com[:2]) < 2e-3
    # Contact forces carry the weight: sum of normal forces = m g within 0.5 %.
    weight = standing.model.mass * 9.81
    assert state.contacts.normal_force.sum() == pytest.approx(weight, rel=5e-3)
    # Each foot's COP lies under its sole.
    half = standing.robot.sole_half_size()
    for foot in range(2):
        pose = standing.model.sole_placements_world[foot]
        local = pose.rotation.T @ (state.contacts.cop_feet_world[foot] - pose.translation)
        assert abs(local[0]) <= half[0] + 1e-3 and abs(local[1]) <= half[1] + 1e-3


@pytest.mark.parametrize("name", ROBOTS)
def test_push_impulse_in_free_fall_changes_momentum_by_j(name: str) -> None:
    robot = get_robot(name)
    push = Push(robot.description.push_body, (0.02, -0.01, 0.05), (60.0, -30.0, 20.0), 0.010, 0.15)
    plant = MujocoPlant(robot, pushes=(push,))
    plant.model.opt.gravity[:] = 0.0
    q = compute_stance(robot, 0.2).q
    q[2] += 1.0  # in the air: no contact
    plant.reset(q)
    mass = robot.mass
    zero = np.zeros(len(robot.description.joint_names))

    def momentum() -> np.ndarray:
        mujoco.mj_subtreeVel(plant.model, plant.data)
        return mass * plant.data.subtree_linvel[1].copy()

    mujoco.mj_forward(plant.model, plant.data)
    p0 = momentum()
    for _ in range(200):
        plant.step(zero)
    mujoco.mj_forward(plant.model, plant.data)
    delta = momentum() - p0
    J = push.impulse_world
    assert np.linalg.norm(delta - J) <= 0.02 * np.linalg.norm(J)


@pytest.mark.parametrize("name", ROBOTS)
def test_push_on_ground_momentum_balance(name: str) -> None:
    """Δp = J_push + ∫Σ f_contact dt + m g Δt, with the contact forces measured by the plant."""
    robot = get_robot(name)
    push = Push(robot.description.push_body, (0.0, 0.0, 0.0), (40.0, 25.0, 0.0), 0.05, 0.15)
    standing = make_standing(name, pushes=(push,))
    plant, model = standing.plant, standing.model
    state = standing.state
    model.update(state.q, state.v)
    p0 = model.mass * model.vcom.copy()
    contact_impulse = np.zeros(3)

    def accumulate(s):
        contact_impulse[:] += s.contacts.force_total_world * plant.period

    state = standing.run(0.3, on_tick=accumulate)
    assert not state.fallen
    model.update(state.q, state.v)
    delta = model.mass * model.vcom - p0
    gravity_impulse = model.mass * np.array([0.0, 0.0, -9.81]) * 0.3
    J = push.impulse_world
    residual = delta - (J + contact_impulse + gravity_impulse)
    assert np.linalg.norm(residual) <= 0.02 * np.linalg.norm(J)


def test_torque_command_is_clamped_and_reported() -> None:
    standing = make_standing("exo12" if "exo12" in ROBOTS else ROBOTS[0], settle=0.05)
    plant = standing.plant
    tau = np.full(len(plant.tau_max), 1e6)
    tau[::2] = -1e6
    state = plant.step(tau)
    np.testing.assert_array_equal(state.tau_command, tau)
    expected = np.where(tau > 0, plant.tau_max, plant.tau_min)
    np.testing.assert_array_equal(state.tau_clamped, expected)
    np.testing.assert_allclose(state.tau_applied, expected)


def test_divergence_raises_instead_of_silent_reset() -> None:
    standing = make_standing(ROBOTS[0], settle=0.05)
    plant = standing.plant
    plant.data.qvel[0] = np.nan
    with pytest.raises(SimulationDiverged):
        plant.step(np.zeros(len(plant.tau_max)))


def test_push_on_unknown_body_is_a_clear_error() -> None:
    robot = get_robot(ROBOTS[0])
    with pytest.raises(ModelError, match=r"bodies are: .*phantom|bodies are: .*base_link"):
        MujocoPlant(robot, pushes=(Push("no_such_body", (0, 0, 0), (1, 0, 0), 0.0, 0.1),))


def test_fall_detected_when_robot_tips_over() -> None:
    robot = get_robot(ROBOTS[0])
    plant = MujocoPlant(robot)
    stance = compute_stance(robot, 0.2)
    state = plant.reset(stance.q)
    zero = np.zeros(len(plant.tau_max))
    for _ in range(4000):  # limp robot collapses
        state = plant.step(zero)
        if state.fallen:
            break
    assert state.fallen


@pytest.mark.parametrize("name", ROBOTS)
def test_contact_wrenches_match_mj_contact_force(name: str) -> None:
    """The one-pass efc_force reading equals the per-contact ``mj_contactForce`` sum."""
    push = Push(get_robot(name).description.push_body, (0, 0, 0), (80.0, -40.0, 0.0), 0.0, 0.1)
    standing = make_standing(name, pushes=(push,), settle=0.2)
    plant = standing.plant
    model, data = plant.model, plant.data
    sole_geoms = [model.geom(s).id for s in ("left_sole", "right_sole")]
    sole_sites = [model.site(s).id for s in ("left_sole", "right_sole")]
    force6 = np.zeros(6)
    for _ in range(50):
        state = standing.run(0.001)
        expected = np.zeros((2, 6))
        for i in range(data.ncon):
            contact = data.contact[i]
            foot = [k for k, g in enumerate(sole_geoms) if g in (contact.geom1, contact.geom2)]
            if not foot:
                continue
            mujoco.mj_contactForce(model, data, i, force6)
            f_world = contact.frame.reshape(3, 3).T @ force6[:3]
            if contact.geom1 == sole_geoms[foot[0]]:
                f_world = -f_world  # the force acts on geom2
            origin = data.site_xpos[sole_sites[foot[0]]]
            expected[foot[0], :3] += f_world
            expected[foot[0], 3:] += np.cross(contact.pos - origin, f_world)
        np.testing.assert_allclose(state.contacts.wrench_feet_world, expected, atol=1e-9)


@pytest.mark.parametrize("name", ROBOTS)
def test_measure_is_the_state_without_mujoco_types(name: str) -> None:
    """``measure()`` = (t, q, v, per-foot normal force) of ``state()``, frozen, Pinocchio sizes."""
    standing = make_standing(name, settle=0.3)
    standing.run(0.05)
    plant, state = standing.plant, standing.plant.state()
    measurement = plant.measure()
    assert isinstance(measurement, Measurement)
    assert measurement.t == state.t
    np.testing.assert_array_equal(measurement.q, state.q)
    np.testing.assert_array_equal(measurement.v, state.v)
    np.testing.assert_array_equal(measurement.foot_normal_forces, state.contacts.normal_force)
    from_state = state.measurement()
    for field in ("q", "v", "foot_normal_forces"):
        np.testing.assert_array_equal(getattr(from_state, field), getattr(measurement, field))
    pin_model = standing.robot.pin_model
    assert measurement.q.shape == (pin_model.nq,) and measurement.v.shape == (pin_model.nv,)
    # Standing: the feet carry the weight.
    weight = standing.model.mass * 9.81
    assert measurement.foot_normal_forces.sum() == pytest.approx(weight, rel=0.02)
    for value in vars(measurement).values():
        assert type(value).__module__.split(".")[0] not in {"mujoco", "wbc"}
    with pytest.raises(ValueError):
        measurement.q[0] = 1.0  # read-only: a measurement does not change once taken
