"""The YAML records reach the strategy objects: every field of a non-default task stack ends up
in the WbcQp / WrenchQp it builds, and the library's default stack equals the YAML defaults."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from conftest import get_robot

from wbc.config.scenario import BalanceControllerConfig, load_scenario
from wbc.distribution.alpha_split import AlphaSplit
from wbc.distribution.registry import make_strategy
from wbc.distribution.wbc_qp import TASK_NAMES, WbcQp, default_task_specs
from wbc.distribution.wrench_qp import WrenchQp
from wbc.model.robot_model import RobotModel

TASKS = Path(__file__).resolve().parents[2] / "tasks"

WBC_QP_CHANGES = {
    "    com: {weight: 100.0, priority: 0}": "    com: {weight: 7.0, priority: 1}",
    "kp: 50.0, kd: 10.0}": "kp: 33.0, kd: 4.0}",
    "      mu: 0.7 ": "      mu: 0.55 ",
    "      n_facets: 4 ": "      n_facets: 6 ",
}


def _model() -> RobotModel:
    return RobotModel(get_robot("exo12"))


def test_default_stack_equals_the_yaml_defaults() -> None:
    config = BalanceControllerConfig(strategy="wbc_qp")
    model = _model()
    strategy = make_strategy(config, model, np.zeros(len(model.actuated_v)))
    assert isinstance(strategy, WbcQp)
    assert strategy.specs == default_task_specs()
    assert set(strategy.specs) == set(TASK_NAMES)


def test_every_wbc_qp_field_reaches_the_strategy(tmp_path: Path) -> None:
    text = (TASKS / "exo12_wbc_qp.yaml").read_text()
    for old, new in WBC_QP_CHANGES.items():
        assert old in text, old
        text = text.replace(old, new)
    text = text.replace("      enabled: false", "      enabled: true").replace(
        "      max: 500.0", "      max: 123.0"
    )
    text = text.replace("priority: weighted", "priority: strict")
    path = tmp_path / "stack.yaml"
    path.write_text(text)
    config = load_scenario(path).controller
    assert isinstance(config, BalanceControllerConfig)
    model = _model()
    strategy = make_strategy(config, model, np.zeros(len(model.actuated_v)))
    assert isinstance(strategy, WbcQp)
    assert strategy.priority == "strict"
    assert float(strategy.com.weight[0]) == 7.0 and strategy.com.priority == 1
    assert np.all(strategy.posture.kp == 33.0) and np.all(strategy.posture.kd == 4.0)
    assert strategy.cones[0].mu == 0.55 and strategy.cones[0].n_facets == 6
    assert strategy.acceleration_limits is not None
    lb = np.full(strategy.layout.size, -np.inf)
    ub = np.full(strategy.layout.size, np.inf)
    strategy.acceleration_limits.fill(lb, ub)
    assert np.allclose(ub[model.actuated_v], 123.0)


def test_wrench_qp_fields_reach_the_strategy(tmp_path: Path) -> None:
    text = (TASKS / "exo12_wrench_qp.yaml").read_text()
    text = text.replace("moment_weight: 0.01", "moment_weight: 0.2").replace(
        "alpha: {weight: 1.0e-5}", "alpha: {weight: 3.0e-4}"
    )
    text = text.replace("      min_share: 0.05 ", "      min_share: 0.07 ")
    path = tmp_path / "wrench.yaml"
    path.write_text(text)
    config = load_scenario(path).controller
    model = _model()
    strategy = make_strategy(config, model, np.zeros(len(model.actuated_v)))
    assert isinstance(strategy, WrenchQp)
    assert strategy.moment_weight == 0.2 and strategy.alpha_weight == 3.0e-4
    assert np.allclose(strategy.wrench.weight[3:], 0.2) and strategy.cone.min_share == 0.07


def test_alpha_split_needs_no_qp() -> None:
    model = _model()
    strategy = make_strategy(BalanceControllerConfig(), model, np.zeros(len(model.actuated_v)))
    assert isinstance(strategy, AlphaSplit)
