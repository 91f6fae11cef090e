"""``icp.momentum: centroidal``: the controller's ICP includes the body's angular momentum.

At a spinning state of the standing robot (seeded), the layer's ICP is checked against
:math:`c + (\\dot c + (L_y, -L_x)/(m z))/\\omega_0` with c, ċ and L from Pinocchio's own
``centerOfMass`` / ``computeCentroidalMomentum`` (not the controller's model), and with
``linear`` against eq. (2); the dynamics behind the formula are checked in
``tests/balance/test_lip.py``.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

from tests.control.test_measurement_input import build_standing
from wbc.model.measurement import Measurement


@pytest.mark.parametrize("momentum", ["linear", "centroidal"])
def test_controller_icp_includes_the_angular_momentum(momentum: str) -> None:
    standing = build_standing("exo12_wbc_qp")
    controller, robot = standing.controller, standing.robot
    controller.layer.params = controller.layer.params.model_copy(update={"momentum": momentum})
    rng = np.random.default_rng(11)  # seeded: reproducible
    v = np.zeros(standing.model.nv)
    v[3:6] = (0.4, -0.6, 0.1)  # the base spinning (body axes) ...
    v[6:] = rng.normal(size=len(v) - 6) * 0.3  # ... and the legs moving
    q = standing.measurement.q
    controller.compute(Measurement(0.0, q, v, standing.measurement.foot_normal_forces))
    icp = controller.last_balance.icp

    model, data = robot.pin_model, robot.pin_model.createData()
    com = pin.centerOfMass(model, data, q, v)
    comd = data.vcom[0]
    spin = pin.computeCentroidalMomentum(model, data, q, v).angular
    mass = pin.computeTotalMass(model)
    w0 = math.sqrt(controller.layer.params.g / com[2])
    expected = com[:2] + comd[:2] / w0
    if momentum == "centroidal":
        expected += np.array((spin[1], -spin[0])) / (mass * com[2] * w0)
    assert abs(spin[1]) > 1.0  # a spin that moves the ICP by centimetres, as meant
    np.testing.assert_allclose(icp, expected, rtol=0, atol=1e-12)


def test_centroidal_without_the_angular_momentum_is_refused() -> None:
    """No silent fall-back to eq. (2): a layer asked for the centroidal ICP needs L."""
    standing = build_standing("exo12_wbc_qp")
    controller = standing.controller
    controller.compute(standing.measurement)  # the model at the standing state
    model = controller.model
    with pytest.raises(ValueError, match="centroidal needs the angular momentum"):
        controller.layer.update(
            0.0,
            model.com,
            model.vcom,
            controller.feet_state(),
            model.base_rotation,
            model.base_omega_world,
        )
