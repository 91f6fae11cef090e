"""``wbc_qp``: task-space inverse dynamics, one QP (or a strict sequence) per tick.

Decision vector :math:`x = [\\dot v, \\tau, w_0, w_1]` (:meth:`VariableLayout.inverse_dynamics`),
with the floating-base dynamics as an equality

.. math:: M\\dot v + h + D\\dot q = S^T\\tau + \\sum_i J_i^T w_i

each stance foot's contact wrench cone as inequalities (minimum normal force, COP inside the
sole, friction pyramid, yaw moment; :mod:`wbc.constraints.contact_wrench_cone`), a swing foot's
wrench out of the dynamics (its columns zeroed, its cone relaxed: the wrench regularisation
then holds it at exactly zero; bounds lb = ub = 0 instead made quadprog fail), the motors'
torque limits as bounds, and optionally joint acceleration
limits. The QP's size never changes: a swing foot's cone and contact rows are relaxed.

Tasks (:mod:`wbc.tasks`), all fed by the paper's ICP layer and the stepping logic:

* ``com``: COM acceleration :math:`\\ddot c^d = W_{act,f}/m - g`, i.e. eq. (11)'s LIP
  acceleration :math:`\\omega_0^2 (c - p^d)` toward the desired COP horizontally and the layer's
  height PD vertically (what eq. 15's force asks of the whole robot);
* ``cop``: the total ground COP at the layer's desired COP (eq. 10, projected);
* ``angular_momentum``: damping of the centroidal angular momentum;
* ``base_orientation``: the trunk upright;
* ``posture``: the standing joint posture, in what the tasks above leave free;
* ``foot_contact``: zero sole acceleration of a stance foot (hard: an equality);
* ``swing_foot``: the swing sole on the stepping trajectory;
* regularisation of τ, of the wrenches (toward the paper's α-split of eq. 19 for the forces:
  :math:`f_i = \\alpha_i F_{act}`) and of :math:`\\dot v`.

Priorities: ``weighted`` solves one QP with the tasks' weights; ``strict`` solves one QP per
priority level, each keeping the optimum of the levels above
(:func:`~wbc.qp.hierarchy.solve_assembler_hierarchy`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
import pinocchio as pin

from wbc.balance.layer import BalanceOutput
from wbc.constraints.contact_wrench_cone import ground_frame_of_sole
from wbc.constraints.dynamics import DynamicsConstraint
from wbc.constraints.joint_acceleration_limits import JointAccelerationLimits
from wbc.constraints.torque_limits import TorqueLimits
from wbc.control.stepping import ContactPlan
from wbc.distribution.strategy import StrategyResult
from wbc.distribution.swing_control import FootGains
from wbc.distribution.wrench_qp import ConeParams, make_cones, update_cones, vertical_shares
from wbc.exceptions import WbcError
from wbc.model.robot_model import RobotModel
from wbc.qp.hierarchy import HierarchySolution, solve_assembler_hierarchy
from wbc.qp.layout import VariableLayout
from wbc.qp.problem import QpAssembler
from wbc.qp.records import Equality, Objective
from wbc.qp.solve import Solution, resolve_solver, solve_qp
from wbc.tasks.angular_momentum import AngularMomentumTask
from wbc.tasks.base import Task
from wbc.tasks.base_orientation import BaseOrientationTask
from wbc.tasks.com import ComTask
from wbc.tasks.cop import CopTask
from wbc.tasks.foot_contact import FootContactTask
from wbc.tasks.posture import PostureTask
from wbc.tasks.regularization import (
    AccelerationRegularization,
    TorqueRegularization,
    WrenchRegularization,
)
from wbc.tasks.swing_foot import SwingFootTask

__all__ = ["STRICT_SETTINGS", "TASK_NAMES", "TaskSpec", "WbcQp", "default_task_specs"]

TASK_NAMES = (
    "com",
    "cop",
    "angular_momentum",
    "base_orientation",
    "posture",
    "foot_contact",
    "swing_foot",
    "torque_regularization",
    "wrench_regularization",
    "acceleration_regularization",
)


#: Solver settings for the strict hierarchy's reduced QPs (12 free variables, 76 inequality
#: rows). At their weighted-QP tolerances ProxQP (eps_abs 1e-10) reached its iteration limit and
#: OSQP (1e-9) ended "solved inaccurate" on talos_legs' double support; at 1e-6 both solve them.
#: The equalities stay exact either way (null-space parametrisation).
STRICT_SETTINGS: dict[str, dict[str, float | int]] = {
    "proxqp": {"eps_abs": 1e-6, "max_iter": 2000},
    "osqp": {"eps_abs": 1e-6, "eps_rel": 1e-6},
}


@dataclass(frozen=True)
class TaskSpec:
    """Weight, level and gains of one task of the stack.

    Attributes:
        weight: weight [-] (>= 0); 0 keeps the task's rows but makes them cost nothing.
        priority: level in a strict hierarchy (0 first).
        kp, kd: PD gains where the task has them [1/s², 1/s] (``angular_momentum``: kd is the
            damping [1/s]).
        kp_rot, kd_rot: rotational gains of the foot tasks [1/s², 1/s].
        hard: ``foot_contact`` only: an equality constraint instead of a weighted task.
        frame: ``base_orientation`` only: the frame kept upright, any frame fixed to the root
            body (None: the base body frame). Its angular Jacobian is the root joint's.
    """

    weight: float
    priority: int = 1
    kp: float = 0.0
    kd: float = 0.0
    kp_rot: float | None = None
    kd_rot: float | None = None
    hard: bool = False
    frame: str | None = None


def default_task_specs() -> dict[str, TaskSpec]:
    """The default stack (the values of the shipped presets).

    The regularisation weights (1e-5) keep cond(H) near 1e7: at 1e-6 on τ and v̇ (1.3e8) OSQP
    reached its iteration limit on talos_legs' double-support QP; DAQP, ProxQP and quadprog
    solved both.
    """
    return {
        "com": TaskSpec(100.0, 0),
        "cop": TaskSpec(1.0, 1),
        "angular_momentum": TaskSpec(1.0, 1, kd=10.0),
        "base_orientation": TaskSpec(10.0, 1, kp=100.0, kd=20.0),
        "posture": TaskSpec(0.1, 2, kp=50.0, kd=10.0),
        "foot_contact": TaskSpec(1.0e4, 0, kp=0.0, kd=20.0, hard=True),
        "swing_foot": TaskSpec(100.0, 0, kp=400.0, kd=40.0, kp_rot=400.0, kd_rot=40.0),
        "torque_regularization": TaskSpec(1.0e-5, 2),
        "wrench_regularization": TaskSpec(1.0e-5, 2),
        "acceleration_regularization": TaskSpec(1.0e-5, 2),
    }


@dataclass
class WbcQp:
    """The task-space inverse-dynamics strategy (see module docstring).

    Attributes:
        model: the controller's robot model (sizes the QP once).
        q_ref: the standing joint positions (nj,), controller order: the posture reference.
        solver: QP solver name (any installed in qpsolvers; ``proxsuite`` = ``proxqp``).
        priority: ``weighted`` (one QP) or ``strict`` (one QP per level).
        tasks: per task name, its :class:`TaskSpec` (missing names take the defaults).
        cone: contact wrench cone of each foot.
        torque_scale: fraction of the model's torque limits used as bounds (0, 1], or None for
            no torque bounds.
        joint_acceleration_limit: bound on the actuated joints' accelerations [rad/s²], or None.
    """

    model: RobotModel
    q_ref: np.ndarray
    solver: str = "proxqp"
    priority: Literal["weighted", "strict"] = "weighted"
    tasks: Mapping[str, TaskSpec] = field(default_factory=default_task_specs)
    cone: ConeParams = field(default_factory=ConeParams)
    torque_scale: float | None = 1.0
    joint_acceleration_limit: float | None = None
    name: str = "wbc_qp"

    def __post_init__(self) -> None:
        unknown = set(self.tasks) - set(TASK_NAMES)
        if unknown:
            raise WbcError(
                f"wbc_qp: unknown task(s) {sorted(unknown)}; tasks are: {', '.join(TASK_NAMES)}"
            )
        if self.priority not in ("weighted", "strict"):
            raise WbcError(f"wbc_qp: priority {self.priority!r}; allowed: weighted, strict")
        self.solver = resolve_solver(self.solver)
        specs = {**default_task_specs(), **dict(self.tasks)}
        self.specs = specs
        model = self.model
        nj = len(model.actuated_v)
        n_feet = len(model.sole_frame_ids)
        self.layout = layout = VariableLayout.inverse_dynamics(model.nv, nj, n_feet)
        self.mass = model.mass

        s = specs["com"]
        self.com = ComTask(layout, s.weight, 0.0, 0.0, s.priority)
        self.cop = CopTask(layout, specs["cop"].weight, specs["cop"].priority)
        s = specs["angular_momentum"]
        self.angular_momentum = AngularMomentumTask(layout, s.weight, s.kd, s.priority)
        s = specs["base_orientation"]
        self.base_orientation = BaseOrientationTask(
            layout, s.weight, s.kp, s.kd, s.priority, frame=s.frame
        )
        s = specs["posture"]
        self.posture = PostureTask(layout, s.weight, s.kp, s.kd, s.priority)
        self.posture.set_reference(np.asarray(self.q_ref, float))
        s = specs["foot_contact"]
        self.contact_hard = s.hard
        self.contacts = [
            FootContactTask(layout, i, s.weight, s.kp, s.kd, s.kp_rot, s.kd_rot, s.priority)
            for i in range(n_feet)
        ]
        s = specs["swing_foot"]
        gains = FootGains(
            s.kp,
            s.kd,
            s.kp if s.kp_rot is None else s.kp_rot,
            s.kd if s.kd_rot is None else s.kd_rot,
        )
        self.swings = [SwingFootTask(layout, i, s.weight, gains, s.priority) for i in range(n_feet)]
        for task in self.swings:
            task.set_active(False)
        s = specs["torque_regularization"]
        self.torque_reg = TorqueRegularization(layout, s.weight, s.priority)
        s = specs["wrench_regularization"]
        self.wrench_reg = WrenchRegularization(layout, s.weight, s.priority)
        s = specs["acceleration_regularization"]
        self.acceleration_reg = AccelerationRegularization(layout, s.weight, s.priority)

        self.dynamics = DynamicsConstraint(layout)
        self.cones = make_cones(layout, model, self.cone)
        task_list: list[Task] = [
            self.com,
            self.cop,
            self.angular_momentum,
            self.base_orientation,
            self.posture,
            *self.swings,
            self.torque_reg,
            self.wrench_reg,
            self.acceleration_reg,
        ]
        equalities: list[Equality] = [self.dynamics.equality]
        if self.contact_hard:
            equalities += [c.equality() for c in self.contacts]
        else:
            task_list += self.contacts
        self.task_list: list[Task] = task_list
        self.all_tasks: list[Task] = [*task_list, *(self.contacts if self.contact_hard else [])]
        objectives: list[Objective] = [t.objective for t in task_list]
        self.assembler = QpAssembler(
            layout, objectives, equalities, [c.inequality for c in self.cones]
        )
        self.torque_limits = (
            TorqueLimits.from_robot(layout, model.robot, self.torque_scale)
            if self.torque_scale is not None
            else None
        )
        self.acceleration_limits = (
            JointAccelerationLimits(layout, model.actuated_v, self.joint_acceleration_limit)
            if self.joint_acceleration_limit is not None
            else None
        )
        if self.torque_limits is not None:
            self.torque_limits.fill(self.assembler.lb, self.assembler.ub)
        if self.acceleration_limits is not None:
            self.acceleration_limits.fill(self.assembler.lb, self.assembler.ub)
        self._x = np.zeros(layout.size)
        self._stance_prev: tuple[bool, ...] = ()
        self.last_solution: Solution | HierarchySolution | None = None

    def compute(
        self, model: RobotModel, balance: BalanceOutput, contacts: ContactPlan
    ) -> StrategyResult:
        """Joint torques (see module docstring)."""
        stance = tuple(bool(s) for s in contacts.stance)
        self.dynamics.set_contacts(stance)
        self.dynamics.update(model)
        update_cones(self.cones, self.cone, model, balance, contacts)
        for i, on in enumerate(stance):
            contact = self.contacts[i]
            if on and (not self._stance_prev or not self._stance_prev[i]):
                # Anchor where the sole is at (re)contact, flat at its yaw (what the foot
                # contact's kp pulls toward, when it is > 0; the presets use kp = 0: with 100
                # the hard contact fought MuJoCo's compliant contact and exo12 fell).
                position = model.sole_placements_world[i].translation.copy()
                contact.set_anchor(pin.SE3(ground_frame_of_sole(model, i), position))
            contact.set_active(on)
            swing = self.swings[i]
            target = contacts.swing
            if not on and target is not None and target.foot == i:
                swing.set_active(True)
                swing.set_target(target.position, target.velocity, target.acceleration, target.yaw)
            else:
                swing.set_active(False)
        self._stance_prev = stance
        g = balance.omega0**2 * float(balance.com[2])  # the layer's g: ω0² = g / z
        gravity = np.array([0.0, 0.0, -g])
        self.com.set_reference(acceleration=balance.w_act[:3] / self.mass + gravity)
        self.cop.set_reference(balance.cop_d)
        alpha = np.where(stance, balance.alpha, 0.0)
        reference = np.zeros((len(stance), 6))
        reference[:, :3] = alpha[:, None] * balance.w_act[None, :3]
        self.wrench_reg.set_reference(reference)
        for task in self.all_tasks:
            task.update(model)
        # A swing foot's wrench must not serve any task (the COP task sums every foot): only the
        # regularisation sees it, and holds it at zero.
        for i, on in enumerate(stance):
            if not on:
                self.cop.objective.A[:, self.layout.wrench(i)] = 0.0
        if self.priority == "strict":
            solution: Solution | HierarchySolution = solve_assembler_hierarchy(
                self.assembler, self.solver, **STRICT_SETTINGS.get(self.solver, {})
            )
        else:
            solution = solve_qp(self.assembler.assemble(), self.solver, initvals=self._x)
        self.last_solution = solution
        self._x[:] = solution.x
        tau = solution.x[self.layout.slice("tau")].copy()
        wrenches = solution.x[self.layout.size - 6 * len(stance) :].reshape(-1, 6).copy()
        applied = vertical_shares(wrenches, alpha)
        return StrategyResult(tau=tau, wrench_feet_world=wrenches, alpha=applied)
