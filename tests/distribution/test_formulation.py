"""InverseDynamicsFormulation on its own: the TSID-style API and its mistakes.

* a formulation written out by hand (tasks, contacts, bounds) assembles exactly the QP that
  ``build_wbc_qp`` assembles from the same records;
* ``add_task``'s weight and priority replace the task's; a task added after a solve is in the
  next QP (the assembler is rebuilt) and a heavy user task is met;
* the result's τ, v̇ and wrenches are the solution's blocks, a released foot's wrench is 0;
* every mistake is a WbcError naming the alternatives.
"""

from __future__ import annotations

import numpy as np
import pytest
from qp_states import TickInputs, make_inputs

from wbc.config.strategies import WbcQpConfig
from wbc.config.tasks import FootContactTaskParams, SwingFootTaskParams, WbcQpTasks
from wbc.distribution.formulation import InverseDynamicsFormulation
from wbc.distribution.wbc_qp import WbcQp, build_wbc_qp
from wbc.exceptions import WbcError
from wbc.model.robot_model import RobotModel
from wbc.qp.layout import VariableLayout
from wbc.tasks import (
    AccelerationRegularization,
    AccelerationTask,
    AngularMomentumTask,
    BaseOrientationTask,
    ComTask,
    CopTask,
    PostureTask,
    TorqueRegularization,
    WrenchRegularization,
)

SOLVER = "daqp"


class KneeAccelerationTask(AccelerationTask):
    """One joint's acceleration at a given value: :math:`\\dot v_k = a` (1 row [rad/s²])."""

    def __init__(self, layout: VariableLayout, *, joint: int, weight: float, priority: int) -> None:
        super().__init__(layout, 1, weight=weight, priority=priority, name="knee")
        self.joint = joint
        self.value = 0.0

    def set_reference(self, acceleration: float) -> None:
        self.value = float(acceleration)
        self._mark_reference_set()

    def _compute(self, model: RobotModel) -> None:
        self.jacobian[0, :] = 0.0
        self.jacobian[0, self.joint] = 1.0
        self.drift[0] = 0.0
        self.desired[0] = self.value


def _by_hand(inputs: TickInputs) -> InverseDynamicsFormulation:
    """The default wbc_qp stack written with the formulation's API."""
    tasks = WbcQpTasks()
    f = InverseDynamicsFormulation(inputs.model, solver=SOLVER, priority="weighted")
    layout = f.layout
    f.add_task(ComTask(layout, weight=tasks.com.weight, priority=tasks.com.priority))
    f.add_task(CopTask(layout, weight=tasks.cop.weight, priority=tasks.cop.priority))
    f.add_task(AngularMomentumTask(layout, **tasks.angular_momentum.model_dump())).set_reference()
    f.add_task(BaseOrientationTask(layout, **tasks.base_orientation.model_dump())).set_reference()
    f.add_task(PostureTask(layout, **tasks.posture.model_dump())).set_reference(inputs.q_ref)
    cone = WbcQpConfig().constraints.contact_wrench_cone
    for frame in ("left_sole", "right_sole"):
        f.add_contact(frame, cone, contact=tasks.foot_contact, swing=tasks.swing_foot)
    for cls, params in (
        (TorqueRegularization, tasks.torque_regularization),
        (WrenchRegularization, tasks.wrench_regularization),
        (AccelerationRegularization, tasks.acceleration_regularization),
    ):
        f.add_task(cls(layout, **params.model_dump())).set_reference()
    f.set_torque_limits(scale=1.0)
    f.set_joint_acceleration_limits(limit=None)
    return f


def _strategy(inputs: TickInputs) -> WbcQp:
    return build_wbc_qp(WbcQpConfig(solver=SOLVER), inputs.model, inputs.q_ref)


@pytest.mark.parametrize("single", [False, True])
def test_a_hand_written_formulation_assembles_the_builders_qp(single: bool) -> None:
    inputs = make_inputs("exo12", single)
    strategy = _strategy(inputs)
    strategy.compute(inputs.model, inputs.balance, inputs.contacts)
    by_hand = _by_hand(inputs)
    glue = WbcQp(
        by_hand,
        com=by_hand.task("com"),  # type: ignore[arg-type]
        cop=by_hand.task("cop"),  # type: ignore[arg-type]
        wrench_regularization=by_hand.task("wrench_regularization"),  # type: ignore[arg-type]
        cone=WbcQpConfig().constraints.contact_wrench_cone,
    )
    glue.compute(inputs.model, inputs.balance, inputs.contacts)
    expected, actual = strategy.assembler.problem, by_hand.assembler.problem
    for name in ("H", "g", "A", "b", "C", "l", "u", "lb", "ub"):
        np.testing.assert_array_equal(getattr(actual, name), getattr(expected, name), name)
    np.testing.assert_array_equal(by_hand.x, strategy.formulation.x)


def test_result_blocks_and_released_wrench() -> None:
    inputs = make_inputs("talos_legs", single_support=True)
    strategy = _strategy(inputs)
    f = strategy.formulation
    f.set_stance(inputs.contacts.stance, swing=inputs.contacts.swing)
    strategy.com.set_reference(acceleration=[0.0, 0.0, 0.0])
    strategy.cop.set_reference(inputs.balance.cop_d)
    result = f.compute(inputs.model)
    x, layout = result.solution.x, f.layout
    np.testing.assert_array_equal(result.tau, x[layout.slice("tau")])
    np.testing.assert_array_equal(result.dv, x[layout.slice("dv")])
    np.testing.assert_array_equal(result.wrench_feet_world[0], x[layout.wrench(0)])
    assert np.all(np.abs(result.wrench_feet_world[1]) < 1e-9)  # the swing foot carries nothing
    assert f.contact("right_sole").swing is not None and f.contact("right_sole").swing.active
    assert f.assembler.check(x).max_violation < 1e-8


def test_add_task_sets_weight_and_priority_and_a_late_task_enters_the_qp() -> None:
    inputs = make_inputs("exo12", single_support=False)
    strategy = _strategy(inputs)
    f = strategy.formulation
    strategy.compute(inputs.model, inputs.balance, inputs.contacts)
    rows = f.assembler.problem.n  # same variables before and after
    knee = int(inputs.model.actuated_v[3])  # left knee
    free = float(f.x[f.layout.slice("dv")][knee])
    task = KneeAccelerationTask(f.layout, joint=knee, weight=1.0, priority=0)
    task.set_reference(free + 5.0)
    assert f.add_task(task, weight=1e4, priority=2) is task
    assert float(task.weight[0]) == 1e4 and task.priority == 2
    strategy.compute(inputs.model, inputs.balance, inputs.contacts)
    assert f.assembler.problem.n == rows and f.assembler.objectives[-1] is task.objective
    achieved = float(f.x[f.layout.slice("dv")][knee])
    print(f"knee v̇: {free:.3f} free, {achieved:.3f} with the task asking {free + 5.0:.3f}")
    assert abs(achieved - (free + 5.0)) < 0.05 * 5.0


def test_mistakes_name_the_alternatives() -> None:
    inputs = make_inputs("exo12", single_support=False)
    model = inputs.model
    cone = WbcQpConfig().constraints.contact_wrench_cone
    contact, swing = FootContactTaskParams(), SwingFootTaskParams()
    with pytest.raises(WbcError, match="priority 'loose'; allowed: weighted, strict"):
        InverseDynamicsFormulation(model, solver=SOLVER, priority="loose")  # type: ignore[arg-type]
    f = InverseDynamicsFormulation(model, solver=SOLVER, priority="weighted")
    with pytest.raises(WbcError, match="not a sole of exo12; soles are: left_sole, right_sole"):
        f.add_contact("left_foot", cone, contact=contact, swing=swing)
    f.add_contact("left_sole", cone, contact=contact, swing=None)
    with pytest.raises(WbcError, match="already a contact"):
        f.add_contact("left_sole", cone, contact=contact, swing=swing)
    with pytest.raises(WbcError, match="2 soles"):
        f.set_stance([True])
    with pytest.raises(WbcError, match="'right_sole' is not a contact; contacts: left_sole"):
        f.set_stance([True, True])
    target = make_inputs("exo12", single_support=True).contacts.swing
    left_target = type(target)(0, target.position, target.velocity, target.acceleration, 0.0)
    with pytest.raises(WbcError, match="'left_sole' has no swing task"):
        f.set_stance([False, False], swing=left_target)
    with pytest.raises(WbcError, match="no contact on 'right_sole'; contacts: left_sole"):
        f.contact("right_sole")
    com = f.add_task(ComTask(f.layout, weight=1.0, priority=0))
    com.set_reference()
    with pytest.raises(WbcError, match="already in the formulation"):
        f.add_task(com)
    other = VariableLayout.inverse_dynamics(model.nv, len(model.actuated_v), 1)
    with pytest.raises(WbcError, match="formulation's layout"):
        f.add_task(PostureTask(other, weight=1.0, priority=0, kp=1.0, kd=1.0))
    with pytest.raises(WbcError, match="no task 'posture' in the formulation; tasks are: com"):
        f.task("posture")
    f.set_stance([True, False])
    with pytest.raises(WbcError, match="WrenchRegularization"):  # w1 is free: nothing holds it
        f.compute(model)
