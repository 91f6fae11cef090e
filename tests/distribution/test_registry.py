"""The YAML records reach the strategy objects, and each default lives in one place.

* every field of a ``wbc_qp`` stack in which every value differs from its default ends up in the
  tasks, contacts, cones and bounds that :func:`~wbc.distribution.wbc_qp.build_wbc_qp` builds
  (read back from the library objects, compared with the record);
* the strategy built without any YAML file (``WbcQpConfig()``) and the one built from a file
  that omits every task and constraint are the same, at the records' defaults;
* changing one default in its one place (the record's field) changes both;
* ``wrench_qp``'s fields reach its object; ``alpha_split`` needs no QP.
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import qpsolvers
import yaml
from conftest import get_robot

from wbc.config.fields import Record
from wbc.config.scenario import load_scenario
from wbc.config.strategies import AlphaSplitConfig, WbcQpConfig
from wbc.config.tasks import ComTaskParams, PostureTaskParams, WbcQpTasks
from wbc.distribution.alpha_split import AlphaSplit
from wbc.distribution.registry import make_strategy
from wbc.distribution.wbc_qp import WbcQp
from wbc.distribution.wrench_qp import WrenchQp
from wbc.model.robot_model import RobotModel

TASKS = Path(__file__).resolve().parents[2] / "tasks"

#: A value other than the default for every field of every wbc_qp task record.
CHANGED_TASKS: dict[str, dict[str, Any]] = {
    "com": {"weight": 7.0, "priority": 1},
    "cop": {"weight": 2.5, "priority": 2},
    "angular_momentum": {"weight": 3.0, "priority": 2, "kd": 4.0},
    "base_orientation": {"weight": 11.0, "priority": 3, "kp": 90.0, "kd": 15.0, "frame": "pelvis"},
    "posture": {"weight": 0.2, "priority": 1, "kp": 33.0, "kd": 4.0},
    "foot_contact": {"weight": 5.0e3, "priority": 1, "kp": 5.0, "kd": 25.0, "hard": False},
    "swing_foot": {
        "weight": 50.0,
        "priority": 1,
        "kp": 300.0,
        "kd": 30.0,
        "kp_rot": 200.0,
        "kd_rot": 20.0,
    },
    "torque_regularization": {"weight": 2.0e-5, "priority": 1},
    "wrench_regularization": {"weight": 3.0e-5, "priority": 1},
    "acceleration_regularization": {"weight": 4.0e-5, "priority": 1},
}
CHANGED_CONSTRAINTS: dict[str, dict[str, Any]] = {
    "contact_wrench_cone": {
        "mu": 0.55,
        "n_facets": 6,
        "f_min": 8.0,
        "yaw_moment": False,
        "cop_margin": 0.015,
        "min_share": 0.07,
        "shift_cap": False,
    },
    "torque_limits": {"enabled": True, "scale": 0.9},
    "joint_acceleration_limits": {"enabled": True, "max": 123.0},
}
SOLVER = "daqp" if "daqp" in qpsolvers.available_solvers else "quadprog"


def _model() -> RobotModel:
    return RobotModel(get_robot("exo12"))


def _build(config: WbcQpConfig) -> WbcQp:
    model = _model()
    strategy = make_strategy(config, model, np.zeros(len(model.actuated_v)))
    assert isinstance(strategy, WbcQp)
    return strategy


def _scalar(value: Any) -> float:
    """A gain or weight stored per row or per axis: the one value all rows share."""
    array = np.asarray(value, dtype=float).reshape(-1)
    assert np.all(array == array[0]), array
    return float(array[0])


def _reached_tasks(strategy: WbcQp) -> dict[str, dict[str, Any]]:
    """Every task record field as the library's objects hold it (the record's layout)."""
    formulation = strategy.formulation
    out: dict[str, dict[str, Any]] = {}
    for key, field in WbcQpTasks.model_fields.items():
        record: type[Record] = field.annotation  # type: ignore[assignment]
        for foot in range(len(formulation.contacts)):
            contact = formulation.contacts[foot]
            task = {"foot_contact": contact.task, "swing_foot": contact.swing}.get(key)
            if task is None:
                task = formulation.task(key)
            values: dict[str, Any] = {}
            for name in record.model_fields:
                if name == "weight":
                    values[name] = _scalar(task.weight)
                elif name == "priority":
                    values[name] = task.priority
                elif name == "hard":
                    values[name] = contact.hard
                    in_cost = any(t is contact.task for t in formulation.tasks)
                    assert in_cost is not contact.hard  # soft: a weighted task; hard: an equality
                elif name == "frame":
                    values[name] = task.frame
                elif key == "swing_foot":
                    values[name] = getattr(task.gains, name)
                else:
                    values[name] = _scalar(getattr(task, name))
            assert out.setdefault(key, values) == values  # both feet alike
    return out


def _reached_cone(strategy: WbcQp) -> dict[str, Any]:
    """The contact wrench cone record as the cones hold it (both feet alike)."""
    half = np.array(strategy.formulation.model.robot.sole_half_size())
    values: list[dict[str, Any]] = []
    for contact in strategy.formulation.contacts:
        cone = contact.cone
        margin = half - np.array(cone.half_size)
        assert margin[0] == pytest.approx(margin[1], abs=1e-12)
        values.append(
            {
                "mu": cone.mu,
                "n_facets": cone.n_facets,
                "f_min": cone.f_min,
                "yaw_moment": cone.yaw == "caron",
                "cop_margin": round(float(margin[0]), 12),
                "min_share": strategy.cone.min_share,  # read by the glue, per tick
                "shift_cap": strategy.cone.shift_cap,  # read by the glue, per tick
            }
        )
    assert values[0] == values[1]
    return values[0]


def _write_stack(tmp_path: Path, controller: dict[str, Any]) -> Path:
    """The exo12 wbc_qp preset with its ``controller`` section replaced."""
    data = yaml.safe_load((TASKS / "exo12_wbc_qp.yaml").read_text())
    data["controller"] = {"type": "balance", "strategy": "wbc_qp", **controller}
    path = tmp_path / "stack.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def test_every_wbc_qp_field_reaches_the_strategy(tmp_path: Path) -> None:
    defaults = WbcQpConfig()
    for key, values in CHANGED_TASKS.items():  # every field, each one changed
        default = getattr(defaults.tasks, key).model_dump()
        assert set(values) == set(default), key
        assert all(values[k] != default[k] for k in values), key
    for key, values in CHANGED_CONSTRAINTS.items():
        default = getattr(defaults.constraints, key).model_dump()
        assert set(values) == set(default), key
        kept = {"enabled"} if key == "torque_limits" else set()  # on, so that its scale shows
        assert {k for k in values if values[k] == default[k]} == kept, key
    controller = {
        "solver": SOLVER,
        "priority": "strict",
        "tasks": CHANGED_TASKS,
        "constraints": CHANGED_CONSTRAINTS,
    }
    config = load_scenario(_write_stack(tmp_path, controller)).controller
    assert isinstance(config, WbcQpConfig)
    strategy = _build(config)
    assert strategy.priority == "strict" and strategy.solver == SOLVER
    assert _reached_tasks(strategy) == CHANGED_TASKS
    assert _reached_cone(strategy) == CHANGED_CONSTRAINTS["contact_wrench_cone"]
    formulation = strategy.formulation
    robot = formulation.model.robot
    assert formulation.torque_limits is not None
    np.testing.assert_allclose(formulation.torque_limits.limits, 0.9 * robot.torque_limits())
    assert formulation.acceleration_limits is not None
    lb = np.full(strategy.layout.size, -np.inf)
    ub = np.full(strategy.layout.size, np.inf)
    formulation.acceleration_limits.fill(lb, ub)
    assert np.allclose(ub[formulation.model.actuated_v], 123.0)
    off = {"torque_limits": {"enabled": False}}
    config = load_scenario(_write_stack(tmp_path, {"constraints": off})).controller
    assert isinstance(config, WbcQpConfig)
    assert _build(config).formulation.torque_limits is None


def test_no_yaml_and_a_yaml_that_omits_everything_give_the_record_defaults(
    tmp_path: Path,
) -> None:
    library = _build(WbcQpConfig())
    config = load_scenario(_write_stack(tmp_path, {})).controller
    assert isinstance(config, WbcQpConfig)
    from_file = _build(config)
    defaults = WbcQpTasks().model_dump()
    assert _reached_tasks(library) == _reached_tasks(from_file) == defaults
    assert _reached_cone(library) == _reached_cone(from_file)
    assert library.priority == from_file.priority == WbcQpConfig().priority


def _all_records() -> list[type[Record]]:
    """Every record class (subclasses of :class:`Record`, parents before children)."""
    out: list[type[Record]] = []
    pending: list[type[Record]] = [Record]
    while pending:
        cls = pending.pop(0)
        out.append(cls)
        pending.extend(cls.__subclasses__())
    return out


def _rebuild_records() -> None:
    """Rebuild every record's validator: a record embeds the validators of those it holds, so
    as many passes as records nest (a task record sits 3 deep in a scenario) settle them."""
    records = _all_records()
    for _ in range(4):
        for cls in records:
            cls.model_rebuild(force=True)


@pytest.fixture
def patched_defaults(monkeypatch: pytest.MonkeyPatch) -> Iterator[None]:
    """COM weight 42 and posture kp 7 in their one place, the records' fields."""
    monkeypatch.setattr(ComTaskParams.model_fields["weight"], "default", 42.0)
    monkeypatch.setattr(PostureTaskParams.model_fields["kp"], "default", 7.0)
    _rebuild_records()
    yield
    monkeypatch.undo()
    _rebuild_records()


@pytest.mark.usefixtures("patched_defaults")
def test_changing_one_default_in_its_one_place_changes_both(tmp_path: Path) -> None:
    library = _build(WbcQpConfig())  # no YAML file at all
    # A file that gives the COM task and the posture but omits those two fields.
    controller = {"tasks": {"com": {"priority": 0}, "posture": {"weight": 0.1, "kd": 10.0}}}
    config = load_scenario(_write_stack(tmp_path, controller)).controller
    assert isinstance(config, WbcQpConfig)
    from_file = _build(config)
    for strategy in (library, from_file):
        reached = _reached_tasks(strategy)
        assert reached["com"]["weight"] == 42.0
        assert reached["posture"]["kp"] == 7.0
        assert np.all(strategy.com.weight == 42.0)


def test_the_defaults_are_restored_after_the_patch() -> None:
    assert _reached_tasks(_build(WbcQpConfig()))["com"]["weight"] == 100.0


def test_wrench_qp_fields_reach_the_strategy(tmp_path: Path) -> None:
    text = (TASKS / "exo12_wrench_qp.yaml").read_text()
    for old, new in {
        "moment_weight: 0.01": "moment_weight: 0.2",
        "yaw_weight: 0.3": "yaw_weight: 0.5",
        "alpha: {weight: 1.0e-5}": "alpha: {weight: 3.0e-4}",
        "      min_share: 0.05 ": "      min_share: 0.07 ",
    }.items():
        assert old in text, old
        text = text.replace(old, new)
    path = tmp_path / "wrench.yaml"
    path.write_text(text)
    config = load_scenario(path).controller
    model = _model()
    strategy = make_strategy(config, model, np.zeros(len(model.actuated_v)))  # type: ignore[arg-type]
    assert isinstance(strategy, WrenchQp)
    assert strategy.tasks.wrench.moment_weight == 0.2 and strategy.tasks.alpha.weight == 3.0e-4
    assert np.allclose(strategy.wrench.weight[3:5], 0.2) and strategy.cone.min_share == 0.07
    assert strategy.tasks.wrench.yaw_weight == 0.5 and strategy.wrench.weight[5] == 0.5
    assert np.allclose(strategy.alpha.weight, 3.0e-4)


def test_alpha_split_needs_no_qp() -> None:
    model = _model()
    strategy = make_strategy(AlphaSplitConfig(), model, np.zeros(len(model.actuated_v)))
    assert isinstance(strategy, AlphaSplit)
