"""The balance controller runs on a hand-made :class:`Measurement`: no simulator anywhere.

Each shipped preset's controller (``tasks/exo12_{alpha_split,wrench_qp,wbc_qp}.yaml``, built as
:func:`wbc.sim.controllers.make_controller` builds it, but from the layers below ``wbc.sim``) is
fed the standing configuration of :func:`~wbc.model.stance.compute_stance` at rest, with the
weight on both feet. With ``wbc.plant`` made unimportable and MuJoCo's simulation entry points
(``MjData``, ``mj_step``) made to fail, the checks are, against Pinocchio computed independently
of the controller:

* the torques are finite, one per actuated joint, within the motors' limits;
* the strategy's contact wrenches carry the weight (:math:`\\sum_i f_{z,i} = m g`);
* the robot stays at rest: the acceleration implied by the torques and contact wrenches through
  the full dynamics, :math:`\\dot v = M^{-1}(S^T\\tau + \\sum_i J_i^T w_i - g)` with
  :math:`g` = ``rnea(q, 0, 0)``, leaves the stance soles unaccelerated;
* ``alpha_split`` and ``wrench_qp`` (quiet double stance, the exact inverse-dynamics map) balance
  gravity: :math:`g_b = \\sum_i J_{i,b}^T w_i` on the base rows (1e-9) and
  :math:`\\tau = g_j - \\sum_i J_{i,j}^T w_i` on the actuated rows, to 1e-6 of the largest gravity
  torque (the map's Tikhonov damping, 1e-8 on :math:`\\lVert\\tau\\rVert^2`, leaves ≈ 1e-5 N m).

A fresh interpreter then checks that building and running the three controllers never imports
``wbc.plant``.
"""

from __future__ import annotations

import subprocess
import sys
import textwrap
from collections.abc import Iterator
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from wbc.config.scenario import Scenario, load_scenario
from wbc.config.strategies import AlphaSplitConfig, WbcQpConfig, WrenchQpConfig
from wbc.control.balance_controller import BalanceController
from wbc.distribution.registry import make_strategy
from wbc.exceptions import WbcError
from wbc.model.measurement import Measurement
from wbc.model.robot import Robot, load_robot
from wbc.model.robot_model import RobotModel
from wbc.model.stance import compute_stance

TASKS = Path(__file__).resolve().parents[2] / "tasks"
PRESETS = ("exo12_alpha_split", "exo12_wrench_qp", "exo12_wbc_qp")
G = 9.81  # [m/s²], the models' gravity


@cache
def _robot(name: str) -> Robot:
    return load_robot(name)


@dataclass
class Standing:
    """A preset's controller and a hand-made measurement of the robot standing still."""

    scenario: Scenario
    robot: Robot
    model: RobotModel
    controller: BalanceController
    measurement: Measurement


def build_standing(preset: str) -> Standing:
    """The preset's controller, as ``make_controller`` builds it, and a standing measurement."""
    scenario = load_scenario(TASKS / f"{preset}.yaml")
    config = scenario.controller
    if not isinstance(config, AlphaSplitConfig | WrenchQpConfig | WbcQpConfig):
        raise WbcError(f"{preset}: not a balance controller")
    robot = _robot(scenario.robot)
    stance = compute_stance(robot, width=scenario.stance.width, stagger=scenario.stance.stagger)
    model = RobotModel(robot)
    strategy = make_strategy(config, model, stance.q[model.actuated_v + 1])
    controller = BalanceController(model, strategy, config.icp, config.stepping)
    weight = model.mass * G
    measurement = Measurement(
        t=0.0,
        q=stance.q,
        v=np.zeros(model.nv),
        foot_normal_forces=np.array([weight / 2, weight / 2]),
    )
    return Standing(scenario, robot, model, controller, measurement)


def _refuse(*_args: object, **_kwargs: object) -> None:
    raise AssertionError("the controller created a MuJoCo simulation object")


@pytest.fixture
def no_plant(monkeypatch: pytest.MonkeyPatch) -> Iterator[None]:
    """``wbc.plant`` unimportable, ``mujoco.MjData`` and ``mujoco.mj_step`` refusing to run."""
    for name in [m for m in sys.modules if m == "wbc.plant" or m.startswith("wbc.plant.")]:
        monkeypatch.setitem(sys.modules, name, None)
    monkeypatch.setitem(sys.modules, "wbc.plant", None)
    monkeypatch.setattr(mujoco, "MjData", _refuse)
    monkeypatch.setattr(mujoco, "mj_step", _refuse)
    yield


def test_no_plant_fixture_blocks_the_plant(no_plant: None) -> None:
    with pytest.raises(ImportError):
        __import__("wbc.plant.mujoco_plant")


@pytest.mark.parametrize("preset", PRESETS)
def test_torques_from_a_hand_made_measurement(preset: str, no_plant: None) -> None:
    standing = build_standing(preset)
    model, robot, measurement = standing.model, standing.robot, standing.measurement
    tau = standing.controller.compute(measurement)
    result = standing.controller.last_result
    assert result is not None
    nj = len(robot.description.joint_names)
    assert tau.shape == (nj,)
    assert np.all(np.isfinite(tau))
    assert np.all(np.abs(tau) <= robot.torque_limits())
    wrenches = result.wrench_feet_world  # (2, 6)
    assert wrenches.shape == (2, 6)
    weight = model.mass * G
    assert wrenches[:, 2].sum() == pytest.approx(weight, rel=1e-4)

    # Gravity from Pinocchio, independently of the controller's model object.
    pin_model = robot.pin_model
    data = pin_model.createData()
    q, zero = measurement.q, np.zeros(pin_model.nv)
    g = pin.rnea(pin_model, data, q, zero, zero)  # (nv,) = g(q)
    pin.computeJointJacobians(pin_model, data, q)
    pin.updateFramePlacements(pin_model, data)
    J = [
        pin.getFrameJacobian(pin_model, data, pin_model.getFrameId(f), pin.LOCAL_WORLD_ALIGNED)
        for f in ("left_sole", "right_sole")
    ]  # (6, nv) each
    contact = sum(J[i].T @ wrenches[i] for i in range(2))  # (nv,)
    joints = model.actuated_v
    generalized_tau = np.zeros(pin_model.nv)
    generalized_tau[joints] = tau
    M = pin.crba(pin_model, data, q)
    M = np.triu(M) + np.triu(M, 1).T
    vdot = np.linalg.solve(M, generalized_tau + contact - g)  # at v = 0: h = g
    foot_acceleration = max(float(np.abs(J[i] @ vdot).max()) for i in range(2))
    print(f"{preset}: implied sole acceleration {foot_acceleration:.2e} (m/s², rad/s²)")
    assert foot_acceleration < 1e-5

    if preset.endswith(("alpha_split", "wrench_qp")):
        base = g[:6] - contact[:6]
        actuated = g[joints] - contact[joints] - tau
        scale = float(np.abs(g[joints] - contact[joints]).max())
        print(
            f"{preset}: base residual {np.abs(base).max():.1e}, "
            f"actuated residual {np.abs(actuated).max():.1e} N m of {scale:.1f} N m"
        )
        assert np.abs(base).max() < 1e-9
        assert np.abs(actuated).max() < 1e-6 * scale


def test_measurement_validates_its_arrays() -> None:
    q, v, f = np.zeros(19), np.zeros(18), np.zeros(2)
    with pytest.raises(WbcError, match="foot_normal_forces"):
        Measurement(0.0, q, v, np.zeros(3))
    with pytest.raises(WbcError, match="nq = 18"):
        Measurement(0.0, np.zeros(18), v, f)
    with pytest.raises(WbcError, match="not finite"):
        Measurement(0.0, q, np.full(18, np.nan), f)
    m = Measurement(0.0, q, v, f)
    q[0] = 1.0  # the record holds a copy
    assert m.q[0] == 0.0
    with pytest.raises(ValueError):
        m.v[0] = 1.0


def test_controllers_never_import_the_plant() -> None:
    """A fresh interpreter builds and runs the three presets' controllers: no ``wbc.plant``."""
    script = textwrap.dedent(
        f"""
        import sys
        sys.path.insert(0, {str(Path(__file__).parent)!r})
        from test_measurement_input import PRESETS, build_standing
        for preset in PRESETS:
            standing = build_standing(preset)
            standing.controller.compute(standing.measurement)
        loaded = sorted(m for m in sys.modules if m == "wbc.plant" or m.startswith("wbc.plant."))
        print("plant modules:", loaded)
        sys.exit(1 if loaded else 0)
        """
    )
    done = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, timeout=300, check=False
    )
    assert done.returncode == 0, done.stdout + done.stderr
