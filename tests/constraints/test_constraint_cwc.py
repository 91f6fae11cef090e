"""ContactWrenchCone: sampled wrenches against the physics of a rectangular sole contact.

Independent references: the COP computed from the wrench, the friction cone |f_t| <= μ f_z, and
a linear program deciding whether forces at the four sole corners, each inside a square pyramid
inscribed in the friction cone, can produce the wrench (Caron et al. 2015's contact model).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from conftest import get_robot
from scipy.optimize import linprog

from wbc.constraints import ContactWrenchCone
from wbc.exceptions import WbcError
from wbc.model.robot_model import RobotModel
from wbc.qp.layout import VariableLayout

LAYOUT = VariableLayout.inverse_dynamics(18, 12)
HALF = (0.12, 0.055)
MU = 0.7
TOL = 1e-9


def _x(wrench_world: np.ndarray, foot: int = 0) -> np.ndarray:
    x = np.zeros(LAYOUT.size)
    x[LAYOUT.wrench(foot)] = wrench_world
    return x


def _accepts(cone: ContactWrenchCone, wrench_world: np.ndarray) -> bool:
    return cone.inequality.violation(_x(wrench_world, cone.foot)) <= TOL


def _sample_sole_wrenches(rng: np.random.Generator, n: int) -> np.ndarray:
    """Wrenches (n, 6) in the sole frame, spread around the cone's boundary."""
    X, Y = HALF
    f_z = rng.uniform(-20.0, 300.0, n)
    scale = np.abs(f_z) + 1.0
    w = np.empty((n, 6))
    w[:, 0] = rng.uniform(-1.2, 1.2, n) * MU * scale
    w[:, 1] = rng.uniform(-1.2, 1.2, n) * MU * scale
    w[:, 2] = f_z
    w[:, 3] = rng.uniform(-1.3, 1.3, n) * Y * scale
    w[:, 4] = rng.uniform(-1.3, 1.3, n) * X * scale
    w[:, 5] = rng.uniform(-0.5, 0.5, n) * MU * (X + Y) * scale
    return w


def _corner_forces_exist(w: np.ndarray, mu_pyramid: float) -> bool:
    """LP: do corner forces with |f_x|, |f_y| <= mu_pyramid f_z produce w (sole frame)?"""
    X, Y = HALF
    generators = []
    for corner in ([X, Y, 0.0], [X, -Y, 0.0], [-X, Y, 0.0], [-X, -Y, 0.0]):
        for sx in (1.0, -1.0):
            for sy in (1.0, -1.0):
                f = np.array([sx * mu_pyramid, sy * mu_pyramid, 1.0])
                generators.append(np.concatenate([f, np.cross(corner, f)]))
    G = np.array(generators).T
    result = linprog(np.zeros(G.shape[1]), A_eq=G, b_eq=w, bounds=(0, None), method="highs")
    return result.status == 0


@pytest.mark.parametrize("n_facets", [3, 4, 6, 8])
@pytest.mark.parametrize("yaw", ["caron", "none"])
def test_accepted_wrenches_are_physical(n_facets: int, yaw: str, rng) -> None:
    X, Y = HALF
    f_min = 10.0
    cone = ContactWrenchCone(LAYOUT, 0, HALF, MU, n_facets=n_facets, f_min=f_min, yaw=yaw)
    samples = _sample_sole_wrenches(rng, 3000)
    accepted = np.array([_accepts(cone, w) for w in samples])
    assert 0.02 < accepted.mean() < 0.9  # the sampling probes both sides
    for w in samples[accepted]:
        f_z = w[2]
        assert f_z >= f_min - 1e-9
        cop = np.array([-w[4], w[3]]) / f_z  # sole frame, about the sole origin
        assert abs(cop[0]) <= X + 1e-9 and abs(cop[1]) <= Y + 1e-9
        assert np.hypot(w[0], w[1]) <= MU * f_z + 1e-9
    if yaw == "caron":
        # Every accepted wrench comes from corner forces inside the friction cones.
        for w in samples[accepted][:150]:
            assert _corner_forces_exist(w, MU / np.sqrt(2.0))


def test_with_four_facets_the_cone_is_exactly_the_corner_force_model(rng) -> None:
    cone = ContactWrenchCone(LAYOUT, 0, HALF, MU, n_facets=4, yaw="caron")
    samples = _sample_sole_wrenches(rng, 400)
    samples[:, 2] = np.abs(samples[:, 2]) + 1.0
    agree = [_accepts(cone, w) == _corner_forces_exist(w, MU / np.sqrt(2.0)) for w in samples]
    assert all(agree)


def test_wrenches_outside_the_sole_or_the_friction_cone_are_rejected(rng) -> None:
    X, Y = HALF
    for n_facets in (3, 4, 8):
        cone = ContactWrenchCone(LAYOUT, 0, HALF, MU, n_facets=n_facets, f_min=5.0, yaw="none")
        f_z = 100.0
        assert _accepts(cone, np.array([0.0, 0.0, f_z, 0.0, 0.0, 0.0]))
        # COP just outside each edge (m_x = p_y f_z, m_y = -p_x f_z).
        for m in ([1.02 * Y * f_z, 0.0], [-1.02 * Y * f_z, 0.0], [0.0, 1.02 * X * f_z]):
            assert not _accepts(cone, np.array([0.0, 0.0, f_z, *m, 0.0]))
        # COP just inside the corner is fine.
        assert _accepts(cone, np.array([0.0, 0.0, f_z, 0.99 * Y * f_z, 0.99 * X * f_z, 0.0]))
        # Friction beyond μ is rejected in every direction; inside the inscribed circle of the
        # n-gon it is accepted (inner, not needlessly small).
        for angle in rng.uniform(0.0, 2.0 * np.pi, 50):
            direction = np.array([np.cos(angle), np.sin(angle)])
            outside = 1.001 * MU * f_z * direction
            inside = 0.999 * MU * np.cos(np.pi / n_facets) * f_z * direction
            assert not _accepts(cone, np.array([*outside, f_z, 0.0, 0.0, 0.0]))
            assert _accepts(cone, np.array([*inside, f_z, 0.0, 0.0, 0.0]))
        # Pulling, or pushing less than f_min.
        assert not _accepts(cone, np.array([0.0, 0.0, -1.0, 0.0, 0.0, 0.0]))
        assert not _accepts(cone, np.array([0.0, 0.0, 4.0, 0.0, 0.0, 0.0]))


def test_yaw_rows_bound_the_yaw_moment() -> None:
    X, Y = HALF
    cone = ContactWrenchCone(LAYOUT, 0, HALF, MU, yaw="caron")
    f_z = 100.0
    bound = MU / np.sqrt(2.0) * (X + Y) * f_z  # τ_max at a centred COP, no tangential force
    assert _accepts(cone, np.array([0.0, 0.0, f_z, 0.0, 0.0, 0.99 * bound]))
    assert not _accepts(cone, np.array([0.0, 0.0, f_z, 0.0, 0.0, 1.01 * bound]))
    assert not _accepts(cone, np.array([0.0, 0.0, f_z, 0.0, 0.0, -1.01 * bound]))
    free = ContactWrenchCone(LAYOUT, 0, HALF, MU, yaw="none")
    assert _accepts(free, np.array([0.0, 0.0, f_z, 0.0, 0.0, 10.0 * bound]))


def test_a_rotated_sole_gives_the_same_answer_for_the_rotated_wrench(rng) -> None:
    cone = ContactWrenchCone(LAYOUT, 1, HALF, MU, n_facets=6, f_min=5.0)
    samples = _sample_sole_wrenches(rng, 300)
    reference = [cone.inequality.C @ _x(w, 1) for w in samples]
    for R in (pin.exp3(np.array([0.0, 0.0, 0.8])), pin.exp3(rng.standard_normal(3))):
        cone.set_sole_rotation(R)
        for w, values in zip(samples, reference, strict=True):
            world = np.concatenate([R @ w[:3], R @ w[3:]])
            np.testing.assert_allclose(cone.inequality.C @ _x(world, 1), values, atol=1e-9)
    # update(model) uses the ground frame under the sole: flat, at the sole's yaw.
    model = RobotModel(get_robot("exo12"))
    q = model.robot.standing_configuration()
    q[3:7] = pin.Quaternion(pin.exp3(np.array([0.1, -0.2, 1.2]))).coeffs()
    model.update(q, np.zeros(model.nv))
    C = cone.update(model).C.copy()
    R = model.sole_placements_world[1].rotation
    yaw = np.arctan2(R[1, 0], R[0, 0])
    cone.set_sole_rotation(pin.exp3(np.array([0.0, 0.0, yaw])))
    np.testing.assert_allclose(C, cone.inequality.C, atol=1e-12)
    assert not np.any(C[:, LAYOUT.wrench(0)]) and not np.any(C[:, LAYOUT.slice("dv")])


def test_relaxed_rows_accept_anything_and_keep_their_shape(rng) -> None:
    cone = ContactWrenchCone(LAYOUT, 0, HALF, MU, n_facets=5, f_min=20.0)
    shape = cone.inequality.C.shape
    wild = rng.standard_normal(LAYOUT.size) * 1e4
    assert cone.inequality.violation(wild) > 0.0
    cone.set_active(False)
    assert cone.inequality.violation(wild) == 0.0
    assert cone.inequality.C.shape == shape and cone.rows == shape[0]
    cone.set_active(True)
    assert cone.inequality.violation(wild) > 0.0
    assert cone.inequality.l[0] == 20.0


def test_zero_maximum_normal_force_pins_the_wrench(rng) -> None:
    cone = ContactWrenchCone(LAYOUT, 0, HALF, MU, f_max=0.0)
    assert _accepts(cone, np.zeros(6))
    for _ in range(100):
        assert not _accepts(cone, rng.standard_normal(6) * 1e-3)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"mu": 0.0}, "mu"),
        ({"mu": -0.5}, "mu"),
        ({"n_facets": 2}, "n_facets"),
        ({"n_facets": 4.0}, "n_facets"),
        ({"half_size": (0.1, 0.0)}, "half_size"),
        ({"half_size": (-0.1, 0.05)}, "half_size"),
        ({"f_min": -1.0}, "f_min"),
        ({"f_min": 10.0, "f_max": 5.0}, "f_max"),
        ({"yaw": "exact"}, "modes are"),
        ({"foot": 2}, "w2"),
    ],
)
def test_invalid_parameters_raise(kwargs: dict, message: str) -> None:
    parameters = {"foot": 0, "half_size": HALF, "mu": MU} | kwargs
    with pytest.raises(WbcError, match=message):
        ContactWrenchCone(LAYOUT, **parameters)


@pytest.mark.parametrize("name", ["exo12", "talos_legs"])
def test_sole_origin_is_the_centre_of_the_sole_bottom_face(name: str) -> None:
    """The cone's rows assume it; check it on the MuJoCo models (sole geom and site)."""
    import mujoco

    robot = get_robot(name)
    m = robot.mj_model
    data = mujoco.MjData(m)
    mujoco.mj_forward(m, data)
    for sole in ("left_sole", "right_sole"):
        geom = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, sole)
        site = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, sole)
        R = data.geom_xmat[geom].reshape(3, 3)
        offset = R.T @ (data.site_xpos[site] - data.geom_xpos[geom])
        np.testing.assert_allclose(offset, [0.0, 0.0, -m.geom_size[geom][2]], atol=1e-12)
        np.testing.assert_allclose(data.site_xmat[site].reshape(3, 3), R, atol=1e-12)
        np.testing.assert_allclose(m.geom_size[geom][:2], robot.sole_half_size())
