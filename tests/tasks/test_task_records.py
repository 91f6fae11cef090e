"""Tasks whose records an assembler adopts (their arrays become views of its stacks).

* a hard contact's equality and its objective stay one set of rows whichever record an
  assembler adopts, and the assembled QP sees the task's fill;
* a task's constant entries (a selection, an identity) are written again into a new array
  and after the task was switched off and on;
* ``vector_parameter`` writes into ``out`` only after its checks (on an error ``out`` keeps its
  values) and keeps its error messages.
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import get_robot

from wbc.exceptions import WbcError
from wbc.model.robot_model import RobotModel
from wbc.model.stance import compute_stance
from wbc.qp.layout import VariableLayout
from wbc.qp.problem import QpAssembler
from wbc.tasks import FootContactTask, PostureTask, TorqueRegularization
from wbc.tasks.base import vector_parameter


def _model() -> RobotModel:
    robot = get_robot("exo12")
    model = RobotModel(robot)
    rng = np.random.default_rng(1)
    model.update(compute_stance(robot, width=0.2, stagger=0.0).q, 0.1 * rng.standard_normal(18))
    return model


def _layout(model: RobotModel) -> VariableLayout:
    return VariableLayout.inverse_dynamics(model.nv, len(model.actuated_v), 2)


@pytest.mark.parametrize("as_equality", [True, False])
def test_a_contact_task_fills_the_rows_an_assembler_adopted(as_equality: bool) -> None:
    model = _model()
    layout = _layout(model)
    task = FootContactTask(layout, 0, weight=1.0, priority=0, kp=0.0, kd=20.0)
    task.set_reference()
    if as_equality:
        asm = QpAssembler(layout, equalities=[task.equality()])
    else:
        asm = QpAssembler(layout, objectives=[task.objective])
    task.update(model)
    p = asm.assemble()
    assert task.equality().A is task.objective.A and task.equality().b is task.objective.b
    expected = -20.0 * model.sole_twists[0] - model.sole_drifts[0]
    if as_equality:
        np.testing.assert_array_equal(p.A[:, layout.slice("dv")], model.J_soles[0])
        np.testing.assert_allclose(p.b, expected, rtol=1e-14, atol=1e-14)
    else:
        A_bar, b_bar = asm.stacked_objective
        np.testing.assert_array_equal(A_bar[:, layout.slice("dv")], model.J_soles[0])
        np.testing.assert_allclose(b_bar, expected, rtol=1e-14, atol=1e-14)
    task.set_active(False)  # relaxed rows: 0 = 0 in the assembled QP
    p = asm.assemble()
    if as_equality:
        assert not p.A.any() and not p.b.any()


def test_constant_entries_come_back_after_off_and_on_and_in_a_new_array() -> None:
    model = _model()
    layout = _layout(model)
    torque = TorqueRegularization(layout, weight=1.0, priority=2)
    torque.set_reference()
    posture = PostureTask(layout, weight=1.0, priority=2, kp=1.0, kd=1.0)
    posture.set_reference()
    for task in (torque, posture):
        task.update(model)
        before = task.objective.A.copy()
        assert before.any()
        task.set_active(False)
        assert not task.objective.A.any()
        task.set_active(True)
        task.update(model)
        np.testing.assert_array_equal(task.objective.A, before)
        QpAssembler(layout, [task.objective])  # adopted: the same values, a new array
        task.update(model)
        np.testing.assert_array_equal(task.objective.A, before)


def test_vector_parameter_checks_before_writing() -> None:
    out = np.array([1.0, 2.0, 3.0])
    with pytest.raises(WbcError, match="values must be finite"):
        vector_parameter([1.0, np.nan, 0.0], 3, "x", out=out)
    with pytest.raises(WbcError, match="values must be >= 0"):
        vector_parameter(-1.0, 3, "x", nonnegative=True, out=out)
    with pytest.raises(WbcError, match="expected a scalar or 3 values"):
        vector_parameter([1.0, 2.0], 3, "x", out=out)
    with pytest.raises(WbcError, match="values must be finite"):
        vector_parameter(float("inf"), 3, "x", out=out)
    np.testing.assert_array_equal(out, [1.0, 2.0, 3.0])
    assert vector_parameter(2, 3, "x", out=out) is out
    np.testing.assert_array_equal(out, 2.0)
    big = np.array([1e200, -1e200, 0.0])  # x·x overflows: the exact check decides
    np.testing.assert_array_equal(vector_parameter(big, 3, "x"), big)
    source = np.array([4.0, 5.0, 6.0])
    copied = vector_parameter(source, 3, "x")
    assert copied is not source and np.array_equal(copied, source)
