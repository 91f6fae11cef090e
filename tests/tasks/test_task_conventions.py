"""Conventions every task of wbc.tasks follows (wbc/tasks/base.py):

* its constructor takes the fields of its record (wbc.config.tasks) as keyword-only arguments
  with no default of its own (the record is the one place of each default), and accepts the
  record's values as they are;
* one reference setter, ``set_reference``; no other ``set_target``/``set_anchor`` spelling;
* the reference policy: an active task updated before ``set_reference`` raises
  ``ReferenceNotSet`` (a ``WbcError``); an inactive one does not; after ``set_reference`` (with no
  arguments where the task has a neutral reference) it updates.
"""

from __future__ import annotations

import inspect
from typing import Any

import numpy as np
import pytest
from conftest import get_robot
from manifold_fd import random_state

from wbc.config import tasks as records
from wbc.exceptions import ReferenceNotSet, WbcError
from wbc.model.robot_model import RobotModel
from wbc.qp.layout import VariableLayout
from wbc.tasks import (
    AccelerationRegularization,
    AngularMomentumTask,
    BaseOrientationTask,
    ComTask,
    CopTask,
    FootContactTask,
    PostureTask,
    SwingFootTask,
    Task,
    TorqueRegularization,
    WrenchRegularization,
)

#: task class, its record, leading positional arguments after the layout, a reference
PAIRS: list[tuple[type[Task], type[records.TaskParams], tuple[Any, ...], dict[str, Any]]] = [
    (ComTask, records.ComTaskParams, (), {}),
    (CopTask, records.CopTaskParams, (), {"cop": [0.0, 0.0]}),
    (AngularMomentumTask, records.AngularMomentumTaskParams, (), {}),
    (BaseOrientationTask, records.BaseOrientationTaskParams, (), {}),
    (PostureTask, records.PostureTaskParams, (), {}),
    (FootContactTask, records.FootContactTaskParams, (0,), {}),
    (SwingFootTask, records.SwingFootTaskParams, (1,), {"position": [0.0, -0.1, 0.05]}),
    (TorqueRegularization, records.TorqueRegularizationParams, (), {}),
    (WrenchRegularization, records.WrenchRegularizationParams, (), {}),
    (AccelerationRegularization, records.AccelerationRegularizationParams, (), {}),
]
#: record fields that configure the strategy, not the task
NOT_TASK_ARGUMENTS = {"hard"}  # foot_contact: an equality instead of a weighted task

IDS = [cls.__name__ for cls, *_ in PAIRS]


def _build(cls: type[Task], record: type[records.TaskParams], args: tuple[Any, ...]) -> Task:
    model = RobotModel(get_robot("exo12"))
    layout = VariableLayout.inverse_dynamics(model.nv, len(model.actuated_v))
    params = {k: v for k, v in record().model_dump().items() if k not in NOT_TASK_ARGUMENTS}
    return cls(layout, *args, **params)  # type: ignore[call-arg]


@pytest.mark.parametrize(("cls", "record", "args", "reference"), PAIRS, ids=IDS)
def test_record_fields_are_keyword_arguments_without_defaults(
    cls: type[Task], record: type[records.TaskParams], args: tuple, reference: dict
) -> None:
    parameters = inspect.signature(cls.__init__).parameters
    for name in record.model_fields:
        if name in NOT_TASK_ARGUMENTS:
            continue
        parameter = parameters.get(name)
        assert parameter is not None, f"{cls.__name__} takes no {name!r}"
        assert parameter.kind is inspect.Parameter.KEYWORD_ONLY, (cls.__name__, name)
        assert parameter.default is inspect.Parameter.empty, (cls.__name__, name)
    task = _build(cls, record, args)  # the record's values are accepted as they are
    assert task.priority == record().priority
    np.testing.assert_array_equal(task.weight, record().weight)


@pytest.mark.parametrize(("cls", "record", "args", "reference"), PAIRS, ids=IDS)
def test_one_setter_name(
    cls: type[Task], record: type[records.TaskParams], args: tuple, reference: dict
) -> None:
    assert callable(getattr(cls, "set_reference", None))
    assert not any(hasattr(cls, name) for name in ("set_target", "set_anchor"))


@pytest.mark.parametrize(("cls", "record", "args", "reference"), PAIRS, ids=IDS)
def test_update_before_set_reference_raises_reference_not_set(
    cls: type[Task], record: type[records.TaskParams], args: tuple, reference: dict
) -> None:
    model = RobotModel(get_robot("exo12"))
    q, v = random_state(model.model, np.random.default_rng(0))
    model.update(q, v)
    task = _build(cls, record, args)
    assert not task.has_reference
    with pytest.raises(ReferenceNotSet, match=r"set_reference") as raised:
        task.update(model)
    assert isinstance(raised.value, WbcError)
    assert task.name in str(raised.value)
    task.set_active(False)  # an inactive task needs no reference: its rows stay 0 = 0
    assert not np.any(task.update(model).A)
    task.set_active(True)
    task.set_reference(**reference)  # type: ignore[attr-defined]
    assert task.has_reference
    objective = task.update(model)
    assert np.any(objective.A)
