"""wrench_qp's yaw weight: in single support, near a sole edge, the QP trades the yaw moment of
W_act against the COP, and the optimum is the one of an independent contact model.

The independent model is the sole as four corner points (of the sole shrunk by the cone's COP
margin), each pushing with a force inside the square pyramid :math:`|f_x|, |f_y| \\le \\mu_c f_z`,
:math:`\\mu_c = \\mu/\\sqrt2`, written here from scratch: the foot's wrench about its origin is
:math:`\\sum_k (f_k, (c_k - o) \\times f_k)`. Caron, Pham and Nakamura's rows, which the QP
uses, are exactly the set of wrenches such corner forces make, so the two optima (same cost)
must agree. SciPy's SLSQP solves the corner problem.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from qp_states import ground_frame, make_inputs
from scipy.optimize import minimize

from wbc.config.tasks import WrenchQpTasks, WrenchTaskParams
from wbc.distribution.wrench_qp import WrenchQp


def _about_com(origin: np.ndarray, com: np.ndarray, w: np.ndarray) -> np.ndarray:
    return np.concatenate([w[:3], w[3:] + np.cross(origin - com, w[:3])])


def _corner_optimum(strategy: WrenchQp, model, w_act: np.ndarray) -> np.ndarray:
    """The support foot's wrench (world axes, about its sole origin) that minimises the QP's
    cost over corner forces inside their pyramids, by SLSQP."""
    cone = strategy.cone
    hx, hy = model.robot.sole_half_size()
    hx, hy = hx - cone.cop_margin, hy - cone.cop_margin
    placement = model.sole_placements_world[0]
    o = placement.translation
    R = ground_frame(placement.rotation)
    corners = [R @ np.array([sx * hx, sy * hy, 0.0]) for sx in (1, -1) for sy in (1, -1)]
    mu_c = cone.mu / np.sqrt(2.0)
    params = strategy.tasks.wrench  # the cost's weights, from the parameters
    weights = params.weight * np.array(
        [1.0, 1.0, 1.0, params.moment_weight, params.moment_weight, params.yaw_weight]
    )
    eps = strategy.tasks.wrench_regularization.weight
    reg_ref = np.concatenate([w_act[:3], np.zeros(3)])  # x_α of the support foot (α = 1)

    def wrench(u: np.ndarray) -> np.ndarray:
        forces = [R @ f for f in u.reshape(4, 3)]  # ground-frame components -> world
        f = np.sum(forces, axis=0)
        m = np.sum([np.cross(c, fk) for c, fk in zip(corners, forces, strict=True)], axis=0)
        return np.concatenate([f, m])

    def cost(u: np.ndarray) -> float:
        w = wrench(u)
        e = _about_com(o, model.com, w) - w_act
        return 0.5 * float(weights @ e**2) + 0.5 * eps * float(np.sum((w - reg_ref) ** 2))

    rows = []  # each corner: mu_c fz -+ fx >= 0, mu_c fz -+ fy >= 0, fz >= 0
    for k in range(4):
        for axis in (0, 1):
            for sign in (1.0, -1.0):
                row = np.zeros(12)
                row[3 * k + 2], row[3 * k + axis] = mu_c, -sign
                rows.append(row)
        row = np.zeros(12)
        row[3 * k + 2] = 1.0
        rows.append(row)
    A = np.array(rows)
    u0 = np.tile([0.0, 0.0, w_act[2] / 4.0], 4)
    result = minimize(
        cost,
        u0,
        method="SLSQP",
        constraints=[{"type": "ineq", "fun": lambda u: A @ u, "jac": lambda u: A}],
        options={"ftol": 1e-14, "maxiter": 2000},
    )
    assert result.success, result.message
    return wrench(result.x)


def _edge_w_act(model) -> np.ndarray:
    """Body weight through a COP 2 mm inside the shrunk sole's front edge, a small forward
    force, and a yaw moment about the COM of 30 N m (about twice the yaw the corners can give
    with the COP at that edge, well within what they give with the COP at the centre)."""
    hx, _ = model.robot.sole_half_size()
    placement = model.sole_placements_world[0]
    R = ground_frame(placement.rotation)
    cop = placement.translation + R @ np.array([hx - 0.012, 0.0, 0.0])
    force = R @ np.array([30.0, 0.0, model.mass * 9.81])
    moment = np.cross(cop - model.com, force) + np.array([0.0, 0.0, 30.0])
    return np.concatenate([force, moment])


def _strategy(model, yaw_weight: float) -> WrenchQp:
    tasks = WrenchQpTasks(wrench=WrenchTaskParams(yaw_weight=yaw_weight))
    return WrenchQp(model, solver="daqp", tasks=tasks)


@pytest.mark.parametrize("yaw_weight", [0.01, 0.1, 1.0])
def test_single_support_optimum_equals_the_corner_model(yaw_weight: float) -> None:
    inputs = make_inputs("exo12", single_support=True)
    model = inputs.model
    w_act = _edge_w_act(model)
    strategy = _strategy(model, yaw_weight)
    result = strategy.compute(model, replace(inputs.balance, w_act=w_act), inputs.contacts)
    qp = result.wrench_feet_world[0]
    corner = _corner_optimum(strategy, model, w_act)
    print(f"yaw weight {yaw_weight}: QP {np.round(qp, 3)}\n  corners {np.round(corner, 3)}")
    np.testing.assert_allclose(qp[:3], corner[:3], atol=0.05)  # [N]
    np.testing.assert_allclose(qp[3:], corner[3:], atol=0.01)  # [N m]
    np.testing.assert_allclose(result.wrench_feet_world[1], 0.0, atol=1e-9)


def test_a_heavier_yaw_moves_the_cop_inward_and_keeps_the_yaw() -> None:
    inputs = make_inputs("exo12", single_support=True)
    model = inputs.model
    w_act = _edge_w_act(model)
    placement = model.sole_placements_world[0]
    R = ground_frame(placement.rotation)
    outcome = {}
    for yaw_weight in (0.01, 1.0):
        strategy = _strategy(model, yaw_weight)
        w = strategy.compute(model, replace(inputs.balance, w_act=w_act), inputs.contacts)
        w0 = w.wrench_feet_world[0]
        f, m = R.T @ w0[:3], R.T @ w0[3:]
        cop_x = -m[1] / f[2]  # along the sole [m]
        yaw = _about_com(placement.translation, model.com, w0)[5]
        outcome[yaw_weight] = (cop_x, yaw)
        print(f"yaw weight {yaw_weight}: COP x {cop_x * 1e3:.1f} mm, yaw {yaw:.2f} N m of 30")
    (cop_light, yaw_light), (cop_heavy, yaw_heavy) = outcome[0.01], outcome[1.0]
    assert yaw_heavy > yaw_light + 5.0  # [N m]: the heavy weight keeps more of the yaw ...
    assert cop_heavy < cop_light - 0.005  # [m]: ... by moving the COP off the edge
    assert yaw_heavy > 0.8 * 30.0  # and most of it
