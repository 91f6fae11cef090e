"""Regularization tasks: identity residuals on their block, per-component wrench weights."""

from __future__ import annotations

import numpy as np
import pytest

from wbc.exceptions import WbcError
from wbc.qp.layout import VariableLayout
from wbc.tasks import AccelerationRegularization, TorqueRegularization, WrenchRegularization

LAYOUT = VariableLayout.inverse_dynamics(18, 12)


class _NoModel:
    """Regularizations read nothing from the model except its size (dv)."""

    nv = 18


def test_torque_regularization_residual_is_torque_minus_reference(rng) -> None:
    task = TorqueRegularization(LAYOUT, weight=0.1, priority=0)
    reference = rng.standard_normal(12)
    task.set_reference(reference)
    task.update(_NoModel())
    x = rng.standard_normal(LAYOUT.size)
    np.testing.assert_allclose(task.objective.residual(x), x[LAYOUT.slice("tau")] - reference)
    assert task.objective.cost(x) == pytest.approx(
        0.05 * np.sum((x[LAYOUT.slice("tau")] - reference) ** 2)
    )


def test_wrench_regularization_per_component_weights(rng) -> None:
    weights = np.array([1.0, 1.0, 0.1, 10.0, 10.0, 5.0])
    task = WrenchRegularization(LAYOUT, weight=weights, priority=0)
    np.testing.assert_allclose(task.weight, np.tile(weights, 2))
    reference = rng.standard_normal((2, 6))
    task.set_reference(reference)
    task.update(_NoModel())
    x = rng.standard_normal(LAYOUT.size)
    wrenches = np.stack([x[LAYOUT.wrench(0)], x[LAYOUT.wrench(1)]])
    np.testing.assert_allclose(task.objective.residual(x), (wrenches - reference).reshape(-1))
    assert not np.any(task.objective.A[:, LAYOUT.slice("dv")])
    with pytest.raises(WbcError, match="shape"):
        task.set_reference(np.zeros((3, 6)))
    with pytest.raises(WbcError, match=">= 0"):
        task.set_weight(-weights)


def test_acceleration_regularization_is_the_identity_on_dv(rng) -> None:
    task = AccelerationRegularization(LAYOUT, weight=1e-3, priority=0)
    task.set_reference()
    task.update(_NoModel())
    x = rng.standard_normal(LAYOUT.size)
    np.testing.assert_allclose(task.objective.residual(x), x[LAYOUT.slice("dv")])
    np.testing.assert_array_equal(task.jacobian, np.eye(18))
    assert not np.any(task.drift)
