"""wrench_qp: the wrench distribution against independent computations.

* the wrench transport matrix G against the cross product written out;
* a W_act built from random wrenches inside the feet's cones is realised by the QP (summed about
  the COM by hand), each stance wrench inside its cone (COP in the shrunk sole, friction,
  minimum load), the swing foot's wrench zero, torques within the motors' limits;
* the paper's α becomes the vertical-force ratio anywhere in the range eq. (1) can realise
  (:func:`realizable_alpha_range` on the shrunk soles);
* every installed solver reaches the same optimum.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
import qpsolvers
from qp_states import ground_frame, make_inputs

from wbc.balance.polygon import ConvexPolygon
from wbc.balance.support import sole_corners
from wbc.distribution.cop_allocation import realizable_alpha_range
from wbc.distribution.wrench_qp import WrenchQp, wrench_about_point_matrix

CASES = [(r, s) for r in ("exo12", "talos_legs") for s in (False, True)]
SOLVERS = [s for s in ("daqp", "proxqp", "quadprog", "osqp") if s in qpsolvers.available_solvers]


def test_wrench_transport_matches_the_cross_product() -> None:
    rng = np.random.default_rng(3)
    for _ in range(20):
        f, m, o, p = rng.standard_normal((4, 3))
        moved = wrench_about_point_matrix(o, p) @ np.concatenate([f, m])
        np.testing.assert_allclose(moved[:3], f, atol=1e-14)
        np.testing.assert_allclose(moved[3:], m + np.cross(o - p, f), atol=1e-13)


def _total_about_com(model, wrenches: np.ndarray) -> np.ndarray:
    total = np.zeros(6)
    for i, w in enumerate(wrenches):
        o = model.sole_placements_world[i].translation
        total[:3] += w[:3]
        total[3:] += w[3:] + np.cross(o - model.com, w[:3])
    return total


def _feasible_w_act(model, stance, rng, margin: float, mu: float) -> np.ndarray:
    """W_act about the COM made of random wrenches well inside each stance foot's cone
    (COP within half the shrunk sole, |f_t| <= 0.1 μ f_z, no yaw moment: inside Caron's rows)."""
    hx, hy = model.robot.sole_half_size()
    wrenches = np.zeros((2, 6))
    for i, on in enumerate(stance):
        if not on:
            continue
        fz = rng.uniform(250.0, 450.0)
        ft = 0.1 * mu * fz * rng.uniform(-1.0, 1.0, 2) / np.sqrt(2.0)
        cop = 0.5 * rng.uniform(-1.0, 1.0, 2) * np.array([hx - margin, hy - margin])
        f = np.array([ft[0], ft[1], fz])
        m = np.array([cop[1] * fz, -cop[0] * fz, 0.0])  # COP (-m_y/f_z, m_x/f_z), sole frame
        R = model.sole_placements_world[i].rotation
        wrenches[i] = np.concatenate([R @ f, R @ m])
    return _total_about_com(model, wrenches)


@pytest.mark.parametrize(("robot", "single"), CASES)
@pytest.mark.parametrize("seed", range(3))
def test_feasible_w_act_is_realised_inside_the_cones(robot: str, single: bool, seed: int) -> None:
    inputs = make_inputs(robot, single)
    model, contacts = inputs.model, inputs.contacts
    strategy = WrenchQp(model, solver="daqp")
    rng = np.random.default_rng(seed)
    w_act = _feasible_w_act(model, contacts.stance, rng, strategy.cone.cop_margin, strategy.cone.mu)
    balance = replace(inputs.balance, w_act=w_act)
    result = strategy.compute(model, balance, contacts)
    error = np.abs(_total_about_com(model, result.wrench_feet_world) - w_act)
    print(f"{robot} {'single' if single else 'double'}: |ΣW - W_act| max {error.max():.2e}")
    # The soft α terms (weights 1e-5, 1e-6 against 1 for forces, 0.01 for moments) cost this
    # little of W_act: the forces to 1e-2 N, the horizontal moments to a COP shift < 1 mm.
    assert error[:3].max() < 1e-2  # [N]
    assert error[3:5].max() / w_act[2] < 1e-3  # [m]
    assert error[5] < 0.05  # yaw [N m]
    hx, hy = model.robot.sole_half_size()
    margin = strategy.cone.cop_margin
    f_min = strategy.cone.f_min if single else strategy.cone.min_share * model.mass * 9.81
    for i, on in enumerate(contacts.stance):
        w = result.wrench_feet_world[i]
        if not on:
            assert np.all(np.abs(w) < 1e-9)
            continue
        R = ground_frame(model.sole_placements_world[i].rotation)
        f, m = R.T @ w[:3], R.T @ w[3:]
        cop = np.array([-m[1] / f[2], m[0] / f[2]])
        assert f[2] >= f_min - 1e-6
        assert abs(cop[0]) <= hx - margin + 1e-9 and abs(cop[1]) <= hy - margin + 1e-9
        assert np.hypot(f[0], f[1]) <= strategy.cone.mu * f[2] + 1e-9
    assert np.all(np.abs(result.tau) <= model.robot.torque_limits() + 1e-9)


@pytest.mark.parametrize("robot", ["exo12", "talos_legs"])
@pytest.mark.parametrize("fraction", [0.1, 0.5, 0.9])
def test_alpha_sets_the_vertical_force_ratio(robot: str, fraction: float) -> None:
    """Vertical weight through a point P between the feet; α anywhere in the range eq. (1)
    can realise (computed independently from the shrunk soles) becomes the left foot's share."""
    inputs = make_inputs(robot, single_support=False)
    model = inputs.model
    strategy = WrenchQp(model, solver="daqp")
    margin = strategy.cone.cop_margin
    soles = [
        ConvexPolygon.hull(
            sole_corners(p.translation, p.rotation, model.robot.sole_half_size())
        ).shrunk(margin)
        for p in model.sole_placements_world
    ]
    centres = [p.translation for p in model.sole_placements_world]
    point = 0.5 * (centres[0] + centres[1])
    weight = np.array([0.0, 0.0, model.mass * 9.81])
    w_act = np.concatenate([weight, np.cross(point - model.com, weight)])
    lo, hi = realizable_alpha_range(point[:2], soles[0], soles[1])
    share_min = strategy.cone.min_share
    lo, hi = max(lo, share_min), min(hi, 1.0 - share_min)
    alpha0 = lo + fraction * (hi - lo)
    balance = replace(inputs.balance, w_act=w_act, alpha=np.array([alpha0, 1.0 - alpha0]))
    result = strategy.compute(model, balance, inputs.contacts)
    fz = result.wrench_feet_world[:, 2]
    share = fz[0] / fz.sum()
    print(f"{robot}: α0 = {alpha0:.3f} in [{lo:.3f}, {hi:.3f}] -> left share {share:.4f}")
    assert share == pytest.approx(alpha0, abs=2e-3)
    total = _total_about_com(model, result.wrench_feet_world)
    np.testing.assert_allclose(total, w_act, atol=1e-2)


@pytest.mark.parametrize("solver", SOLVERS)
@pytest.mark.parametrize(("robot", "single"), CASES)
def test_every_solver_reaches_the_same_optimum(robot: str, single: bool, solver: str) -> None:
    inputs = make_inputs(robot, single)
    args = (inputs.model, inputs.balance, inputs.contacts)
    reference = WrenchQp(inputs.model, solver="daqp")
    reference.compute(*args)
    strategy = WrenchQp(inputs.model, solver=solver)
    result = strategy.compute(*args)
    problem = strategy.assembler.assemble()
    f, f_ref = problem.objective(strategy._x), problem.objective(reference._x)
    gap = abs(f - f_ref) / max(1.0, abs(f_ref))
    violation = strategy.assembler.check(strategy._x).max_violation
    force = float(np.max(np.abs(result.wrench_feet_world - reference._x.reshape(-1, 6))[:, :3]))
    print(f"{robot} {solver}: objective gap {gap:.1e}, violation {violation:.1e}, |Δf| {force:.1e}")
    loose = solver == "osqp"  # first-order: polishing fails on the ill-conditioned split
    assert gap < (1e-4 if loose else 1e-7)
    assert violation < (1e-6 if loose else 1e-8)
    assert force < (2.0 if loose else 1e-3)
