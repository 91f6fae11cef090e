"""The paper's balance control with the alpha_split strategy, in MuJoCo, on the paper's first push.

Checks against physics computed independently of the controller:

* at rest, α is the paper's ≈ (0.49, 0.51) (ours: 0.5 ± 0.01, COM over the stance centre);
* the push (100 N forward, 0.15 s, at the phantom) moves the ICP by the LIP's closed form
  :math:`\\Delta\\xi = J / (m\\,\\omega_0)` when the COP is kept at the ICP (case "inside SZ": no
  correction, eq. 10 with :math:`\\xi^d = \\xi`);
* the case stays ``inside_sz`` and the ICP then stays where the push left it;
* α₀ grows (the forward push brings the ICP nearer the left foot, paper Fig. 7 (d));
* the measured COP (from MuJoCo's contact forces) stays inside the support polygon, and each
  foot's measured COP inside its sole (2 mm), in every double-support tick; the robot never falls.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import get_robot

from wbc.balance.cases import BalanceCase
from wbc.balance.polygon import ConvexPolygon
from wbc.balance.support import sole_corners
from wbc.config.balance import BalanceParams
from wbc.control.balance_controller import BalanceController
from wbc.distribution.alpha_split import AlphaSplit
from wbc.model.robot_model import RobotModel
from wbc.model.stance import compute_stance
from wbc.plant.mujoco_plant import MujocoPlant
from wbc.plant.push import Push

FORCE = 100.0  # [N], the paper's push 1: [0, 100, 0] in its (x right, y forward) axes
DURATION = 0.15  # [s]
START = 0.5  # [s]


@pytest.fixture(scope="module")
def run() -> dict[str, object]:
    robot = get_robot("exo12")
    stance = compute_stance(robot, width=0.22, stagger=0.10)
    plant = MujocoPlant(robot, pushes=(Push("phantom", (0, 0, 0), (FORCE, 0, 0), START, DURATION),))
    model = RobotModel(robot)
    controller = BalanceController(model, AlphaSplit(), BalanceParams(t_s=0.4))
    state = plant.reset(stance.q, settle_time=0.5, hold=controller.compute)
    controller.reset()
    half = robot.sole_half_size()
    rows: list[dict[str, object]] = []
    for _ in range(2000):
        tau = controller.compute(plant.measure())
        b = controller.last_balance
        r = controller.last_result
        assert b is not None and r is not None
        t = state.t
        feet = [(p.translation.copy(), p.rotation.copy()) for p in model.sole_placements_world]
        state = plant.step(tau)
        rows.append(
            {
                "t": t,
                "icp": b.icp.copy(),
                "icp_d": b.icp_d.copy(),
                "case": b.case,
                "alpha": r.alpha.copy(),
                "cop": state.contacts.cop_world[:2].copy(),
                "cop_feet": state.contacts.cop_feet_world[:, :2].copy(),
                "feet": feet,
                "fallen": state.fallen,
                "omega0": b.omega0,
            }
        )
    return {"rows": rows, "mass": model.mass, "half": half}


def _at(rows: list[dict[str, object]], t: float) -> dict[str, object]:
    return min(rows, key=lambda r: abs(float(r["t"]) - t))  # type: ignore[arg-type]


def test_rest_alpha_is_the_papers(run: dict[str, object]) -> None:
    rest = _at(run["rows"], START - 0.01)  # type: ignore[arg-type]
    np.testing.assert_allclose(rest["alpha"], [0.5, 0.5], atol=0.01)


def test_push_moves_icp_by_lip_closed_form(run: dict[str, object]) -> None:
    rows = run["rows"]
    before = _at(rows, START - 0.001)  # type: ignore[arg-type]
    after = _at(rows, START + DURATION + 0.05)  # type: ignore[arg-type]
    w0 = float(before["omega0"])
    expected = FORCE * DURATION / (float(run["mass"]) * w0)  # [m]
    shift = np.asarray(after["icp"]) - np.asarray(before["icp"])
    print(f"ICP shift {shift} m, LIP closed form ({expected:.4f}, 0) m")
    assert shift[0] == pytest.approx(expected, rel=0.10)
    assert abs(shift[1]) < 0.1 * expected


def test_no_correction_inside_sz_and_icp_stays(run: dict[str, object]) -> None:
    rows = run["rows"]
    assert all(r["case"] is BalanceCase.INSIDE_SZ for r in rows)
    assert all(np.array_equal(r["icp_d"], r["icp"]) for r in rows)
    settled = [r for r in rows if float(r["t"]) >= START + DURATION + 0.1]
    icps = np.array([r["icp"] for r in settled])
    drift = float(np.linalg.norm(icps[-1] - icps[0]))
    span = float(settled[-1]["t"]) - float(settled[0]["t"])  # type: ignore[arg-type]
    print(f"ICP drift after the push: {drift * 1000:.1f} mm over {span:.2f} s")
    assert drift < 0.01


def test_alpha_left_grows_with_forward_push(run: dict[str, object]) -> None:
    after = _at(run["rows"], START + DURATION + 0.3)  # type: ignore[arg-type]
    alpha = np.asarray(after["alpha"])
    assert alpha[0] > 0.6
    assert math.isclose(alpha.sum(), 1.0, abs_tol=1e-12)


def test_measured_cop_inside_support_and_soles(run: dict[str, object]) -> None:
    half = run["half"]
    for r in run["rows"]:  # type: ignore[union-attr]
        assert not r["fallen"]
        corners = [sole_corners(p, R, half) for p, R in r["feet"]]
        sp = ConvexPolygon.hull(np.vstack(corners))
        assert sp.signed_distance(r["cop"]) > -0.002
        for foot in range(2):
            cop = r["cop_feet"][foot]
            if np.isnan(cop[0]):
                continue
            assert ConvexPolygon.hull(corners[foot]).signed_distance(cop) > -0.002
