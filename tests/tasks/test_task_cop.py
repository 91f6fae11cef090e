"""CopTask against a brute-force COP: moments about the ground point summed foot by foot."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import get_robot
from manifold_fd import random_state

from wbc.exceptions import ReferenceNotSet, WbcError
from wbc.model.robot_model import RobotModel
from wbc.qp.layout import VariableLayout
from wbc.tasks import CopTask


def _moment_about(point: np.ndarray, origins: np.ndarray, wrenches: np.ndarray) -> np.ndarray:
    """Σ_i m_i + (o_i - P) × f_i, by brute force (3,)."""
    return sum(w[3:] + np.cross(o - point, w[:3]) for o, w in zip(origins, wrenches, strict=True))


def _brute_force_cop(origins: np.ndarray, wrenches: np.ndarray, z_ground: float) -> np.ndarray:
    """The ground point where the horizontal moment vanishes, solving the 2x2 system."""
    base = _moment_about(np.array([0.0, 0.0, z_ground]), origins, wrenches)[:2]
    # The horizontal moment is affine in (p_x, p_y): columns from unit displacements.
    columns = [
        _moment_about(np.array([*e, z_ground]), origins, wrenches)[:2] - base for e in np.eye(2)
    ]
    return np.linalg.solve(np.array(columns).T, -base)


@pytest.fixture
def setup():
    model = RobotModel(get_robot("talos_legs"))
    layout = VariableLayout.inverse_dynamics(model.nv, len(model.actuated_v))
    return model, layout


def test_residual_vanishes_exactly_at_the_brute_force_cop(setup, rng) -> None:
    model, layout = setup
    task = CopTask(layout, weight=[1.0, 2.0], priority=0)
    with pytest.raises(ReferenceNotSet, match="set_reference"):
        task.update(model)
    for _ in range(20):
        q, v = random_state(model.model, rng)  # soles anywhere, tilted
        model.update(q, v)
        origins = np.array([p.translation for p in model.sole_placements_world])
        wrenches = rng.standard_normal((2, 6)) * [30, 30, 200, 10, 10, 5]
        wrenches[:, 2] = np.abs(wrenches[:, 2]) + 50.0
        z_ground = float(rng.uniform(-0.1, 0.1))
        x = rng.standard_normal(layout.size)
        x[layout.wrench(0)], x[layout.wrench(1)] = wrenches
        cop = _brute_force_cop(origins, wrenches, z_ground)
        task.set_reference(cop, ground_height=z_ground)
        task.update(model)
        np.testing.assert_allclose(task.objective.residual(x), 0.0, atol=1e-9)
        # Elsewhere: the residual is the horizontal moment about the desired point.
        p_d = cop + rng.uniform(-0.2, 0.2, 2)
        task.set_reference(p_d, ground_height=z_ground)
        task.update(model)
        point = np.array([*p_d, z_ground])
        expected = _moment_about(point, origins, wrenches)[:2]
        np.testing.assert_allclose(task.objective.residual(x), expected, rtol=1e-10, atol=1e-9)
        assert np.linalg.norm(expected) > 1e-3
        # ... which is f_z (p_y - p_dy, p_dx - p_x) (the docstring's sign convention).
        f_z = wrenches[:, 2].sum()
        np.testing.assert_allclose(
            expected, f_z * np.array([cop[1] - p_d[1], p_d[0] - cop[0]]), rtol=1e-9
        )


def test_rows_touch_only_the_wrench_blocks(setup, rng) -> None:
    model, layout = setup
    q, v = random_state(model.model, rng)
    model.update(q, v)
    task = CopTask(layout, weight=1.0, priority=0)
    task.set_reference([0.0, 0.0])
    A = task.update(model).A
    assert not np.any(A[:, layout.slice("dv")]) and not np.any(A[:, layout.slice("tau")])
    assert np.any(A[:, layout.wrench(0)]) and np.any(A[:, layout.wrench(1)])
    task.set_active(False)
    assert not np.any(task.update(model).A)


def test_layout_without_wrenches_is_rejected() -> None:
    with pytest.raises(WbcError, match="no wrench block"):
        CopTask(VariableLayout([("dv", 18), ("tau", 12)]), weight=1.0, priority=0)
