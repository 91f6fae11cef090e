"""InverseDynamicsFormulation: tasks, contacts and bounds of a task-space inverse-dynamics QP.

TSID's architecture on this codebase's records / assembler / solve split. The decision vector
is :math:`x = [\\dot v \\;(n_v),\\; \\tau \\;(n_j),\\; w_0 \\;(6), \\dots, w_{n-1} \\;(6)]`
(:meth:`~wbc.qp.layout.VariableLayout.inverse_dynamics`), one wrench block per sole of the
model, fixed at construction: tasks can be built on :attr:`InverseDynamicsFormulation.layout` at
any time and the QP keeps its size across contact phases (a released contact's rows are relaxed,
not removed). Each tick it solves

.. math::
   \\min_x \\; \\sum_k \\tfrac12 \\lVert \\mathrm{diag}(\\sqrt{w_k})(A_k x - b_k) \\rVert^2
   \\quad \\text{s.t.} \\quad
   \\begin{cases}
   M\\dot v + h + D v = S^T\\tau + \\sum_{i \\in \\mathcal S} J_i^T w_i
     & \\text{(floating-base dynamics)} \\\\
   J_i \\dot v + \\dot J_i v = a_i, \\; i \\in \\mathcal S
     & \\text{(hard contacts)} \\\\
   w_i \\in \\mathcal C_i, \\; i \\in \\mathcal S
     & \\text{(contact wrench cones)} \\\\
   |\\tau| \\le \\tau^{max}, \\; |\\dot v_j| \\le \\ddot q^{max}
     & \\text{(optional bounds)}
   \\end{cases}

with :math:`\\mathcal S` the contacts in stance (:meth:`~InverseDynamicsFormulation.set_stance`)
and the sum over the tasks (:meth:`~InverseDynamicsFormulation.add_task`). A released contact's
wrench leaves the dynamics, its cone is relaxed, its columns are zeroed in every task except the
ones that see released wrenches (:attr:`wbc.tasks.base.Task.sees_released_wrenches`: the wrench
regularisation, which then holds it at exactly zero; bounds lb = ub = 0 instead made quadprog
fail), its motion rows are zeroed and its swing task, if it has a target, tracks it.

Priorities: ``weighted`` solves one QP with the tasks' weights; ``strict`` solves one QP per
priority level, each keeping the optimum of the levels above
(:func:`~wbc.qp.hierarchy.solve_assembler_hierarchy`). Each QP shape has its persistent solver
backend (:func:`~wbc.qp.backends.make_backend`: created once, warm-started from the last
accepted solution, "found" only when the residuals re-check), bounded by ``max_iter`` and
``time_limit`` where the solver has them; :meth:`InverseDynamicsFormulation.reset_warm_start`
makes the next solve cold.

Forms: ``full`` solves for :math:`x = [\\dot v, \\tau, w]`. ``reduced`` eliminates τ: the
actuated rows of the dynamics define it,
:math:`\\tau = M_a \\dot v + h_a + D v_a - \\sum_i J_{i,a}^T w_i`, so the QP is over
:math:`(\\dot v, w)` with only the six floating-base rows of the dynamics as equalities and the
torque bounds as inequality rows (:class:`~wbc.qp.problem.Elimination`): the same QP on the
set where the eliminated rows hold, with nj variables and nj equality rows fewer and nj
inequality rows more, τ recovered from the solution.

The :class:`~wbc.qp.problem.QpAssembler` is built at the first :meth:`compute` after the set of
tasks or contacts changed and refilled in place every tick after that: the tasks and
constraints write into their rows of its stacked arrays (the records' arrays are views of
them), a task with weight 0 or off (a released contact's motion task, a swing task without
a target) is not updated, a released cone is not rotated, and H is formed once per tick.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import Literal, TypeVar

import numpy as np
import pinocchio as pin

from wbc.balance.contact_plan import SwingTarget
from wbc.config.cone import ConeParams
from wbc.config.tasks import FootContactTaskParams, SwingFootTaskParams
from wbc.constraints.contact_wrench_cone import ContactWrenchCone, ground_frame_of_sole, make_cones
from wbc.constraints.dynamics import DynamicsConstraint
from wbc.constraints.joint_acceleration_limits import JointAccelerationLimits
from wbc.constraints.torque_limits import TorqueLimits
from wbc.distribution.diagnosis import violated_records
from wbc.exceptions import InfeasibleProblem, WbcError
from wbc.model.robot_model import RobotModel
from wbc.qp.backends import QpBackend, make_backend
from wbc.qp.hierarchy import HierarchyBackends, HierarchySolution, solve_assembler_hierarchy
from wbc.qp.layout import VariableLayout
from wbc.qp.problem import Elimination, QpAssembler, QpProblem
from wbc.qp.records import Equality
from wbc.qp.solve import Solution, resolve_solver
from wbc.tasks.base import AccelerationTask, Task
from wbc.tasks.foot_contact import FootContactTask
from wbc.tasks.swing_foot import SwingFootTask

__all__ = [
    "FORMS",
    "STRICT_SETTINGS",
    "Contact",
    "InverseDynamicsFormulation",
    "InverseDynamicsResult",
]

#: Solver settings for the strict hierarchy's reduced QPs (12 free variables, 76 inequality
#: rows). At their weighted-QP tolerances ProxQP (eps_abs 1e-10) reached its iteration limit and
#: OSQP (1e-9) ended "solved inaccurate" on talos_legs' double support; at 1e-6 both solve them.
#: The equalities stay exact either way (null-space parametrisation).
STRICT_SETTINGS: dict[str, dict[str, float | int]] = {
    "proxqp": {"eps_abs": 1e-6, "max_iter": 2000},
    "osqp": {"eps_abs": 1e-6, "eps_rel": 1e-6},
}

_PRIORITIES = ("weighted", "strict")
#: Variable block → the YAML key of its bounds (a failed solve names the violated ones).
_BOUND_KEYS = {
    "tau": "controller.constraints.torque_limits",
    "dv": "controller.constraints.joint_acceleration_limits",
}

#: The QP's forms: ``full`` over (v̇, τ, w), ``reduced`` over (v̇, w) with τ eliminated.
FORMS = ("full", "reduced")

TaskT = TypeVar("TaskT", bound=Task)


@dataclass(frozen=True)
class InverseDynamicsResult:
    """What one :meth:`InverseDynamicsFormulation.compute` returns.

    Attributes:
        tau: joint torques, controller order (nj,) [N m].
        dv: generalized accelerations :math:`\\dot v` (nv,) [m/s², rad/s²].
        wrench_feet_world: contact wrench of each sole (force, moment about the sole origin),
            world axes (n_soles, 6) [N, N m]; zero for a released one.
        solution: the solver's record (residuals re-checked), or the strict hierarchy's; its x
            is the full decision vector in either form (in ``reduced`` form its residuals and
            objective are the reduced QP's).
        timings: ``tasks`` (task and constraint updates), ``assemble``, ``solve`` (the solver
            backend's calls) [s], from ``time.perf_counter``; in strict mode ``assemble``
            includes the null-space projections of the levels.
    """

    tau: np.ndarray
    dv: np.ndarray
    wrench_feet_world: np.ndarray
    solution: Solution | HierarchySolution
    timings: Mapping[str, float] = field(default_factory=dict)


@dataclass(eq=False)
class Contact:
    """A sole that can support the robot (see :meth:`InverseDynamicsFormulation.add_contact`).

    Attributes:
        frame: the sole frame's name.
        foot: its index: wrench block ``w{foot}`` of the layout, sole ``foot`` of the model.
        cone: its contact wrench cone (relaxed while the contact is released).
        cone_params: the cone's record (its ``f_min`` is the default minimum normal force).
        task: its motion task (the sole held at its anchor): an equality when ``hard``.
        hard: the motion rows are an equality constraint rather than a weighted task.
        swing: the task tracking a swing target while the contact is released, or None.
        in_stance: whether the contact supports the robot this tick.
        anchored: whether the motion task's anchor was set since the contact last touched down.
    """

    frame: str
    foot: int
    cone: ContactWrenchCone
    cone_params: ConeParams
    task: FootContactTask
    hard: bool
    swing: SwingFootTask | None
    in_stance: bool = True
    anchored: bool = False
    #: (in stance, f_min, tracking a target, f_max) last applied to the cone and tasks
    #: (None: never)
    applied: tuple[bool, float, bool, float] | None = field(default=None, repr=False)

    @property
    def equality(self) -> Equality:
        """The motion rows as a hard constraint (arrays shared with :attr:`task`)."""
        return self.task.equality()


class InverseDynamicsFormulation:
    """A task-space inverse-dynamics QP built from tasks and contacts (see module docstring).

    Args:
        model: the controller's robot model (sizes the QP: nv, nj, one wrench block per sole).
        solver: QP solver name (any installed in qpsolvers; ``proxsuite`` = ``proxqp``).
        priority: ``weighted`` (one QP) or ``strict`` (one QP per priority level).
        form: ``full`` (τ a variable) or ``reduced`` (τ eliminated; module docstring).
        max_iter: iteration limit of each solver call (None: the solver's own), where the
            solver has one (:attr:`wbc.qp.backends.QpBackend.honours`).
        time_limit: time limit of each solver call [s] (None: the solver's own), where the
            solver has one.

    Attributes:
        layout: the decision vector's layout.
        dynamics: the floating-base dynamics (always imposed).
        sole_frames: the model's sole frames: the possible contacts, in wrench-block order.
        tasks: the weighted tasks, in the order of their QP objectives.
        contacts: the declared contacts, in the order they were added.
        torque_limits: the torque bounds, or None.
        acceleration_limits: the joint-acceleration bounds, or None.
        last_solution: the last tick's solver record (also a rejected one, before the error),
            or None before the first.

    Raises:
        WbcError: an unknown priority or form.
        SolverError: a solver that is not installed, or a limit out of range.
    """

    def __init__(
        self,
        model: RobotModel,
        *,
        solver: str,
        priority: Literal["weighted", "strict"],
        form: Literal["full", "reduced"] = "full",
        max_iter: int | None = None,
        time_limit: float | None = None,
    ) -> None:
        if priority not in _PRIORITIES:
            raise WbcError(f"wbc_qp: priority {priority!r}; allowed: {', '.join(_PRIORITIES)}")
        if form not in FORMS:
            raise WbcError(f"wbc_qp: formulation {form!r}; allowed: {', '.join(FORMS)}")
        self.model = model
        self.solver = resolve_solver(solver)
        self.priority: Literal["weighted", "strict"] = priority
        self.form: Literal["full", "reduced"] = form
        # The limits are checked by the backends' own rules, on a throwaway one-variable backend.
        make_backend(self.solver, QpProblem.zeros(1), max_iter=max_iter, time_limit=time_limit)
        self.max_iter = max_iter
        self.time_limit = time_limit
        self._backend: QpBackend | None = None  # the weighted QP's
        self._hierarchy: HierarchyBackends | None = None  # the strict levels'
        self._elimination: Elimination | None = None
        self.sole_frames = tuple(model.model.frames[f].name for f in model.sole_frame_ids)
        nj = len(model.actuated_v)
        self.layout = VariableLayout.inverse_dynamics(model.nv, nj, len(self.sole_frames))
        self.dynamics = DynamicsConstraint(self.layout)
        self.dynamics.set_contacts([False] * len(self.sole_frames))
        self.tasks: list[Task] = []
        self.contacts: list[Contact] = []
        self._contact_of_foot: dict[int, Contact] = {}
        self.torque_limits: TorqueLimits | None = None
        self.acceleration_limits: JointAccelerationLimits | None = None
        self._lb = np.full(self.layout.size, -np.inf)
        self._ub = np.full(self.layout.size, np.inf)
        self._assembler: QpAssembler | None = None
        self._holds_released = False
        self._wrench_tasks: list[Task] = []  # tasks whose rows may touch a wrench block
        self._released: list[slice] = [self.layout.wrench(i) for i in range(len(self.sole_frames))]
        self._dynamics_flags: tuple[bool, ...] = (False,) * len(self.sole_frames)
        self._hard_contacts: list[Contact] = []
        # the assembler's weighted-objective flags, and the update methods of those tasks
        self._weighted_flags: list[bool] | None = None
        self._weighted_updates: list[Callable[[RobotModel], object]] = []
        self._x = np.zeros(self.layout.size)
        # the result's blocks of x (the layout is fixed): τ, v̇, and the wrenches from w0 on
        self._tau_block = self.layout.slice("tau")
        self._dv_block = self.layout.slice("dv")
        self._wrench_start = self.layout.wrench(0).start
        self.last_solution: Solution | HierarchySolution | None = None

    # --- building --------------------------------------------------------------------------

    def add_task(
        self, task: TaskT, *, weight: float | np.ndarray | None = None, priority: int | None = None
    ) -> TaskT:
        """Add a weighted task to the cost (its objective follows the ones added before).

        Args:
            task: a task built on :attr:`layout`.
            weight: if given, replaces the task's weight [task units⁻²] (scalar or per row).
            priority: if given, replaces the task's priority level (0 = most important).

        Returns:
            ``task`` (so that ``com = f.add_task(ComTask(...))`` keeps a handle).

        Raises:
            WbcError: the task is already in, or was built on another layout.
        """
        if any(t is task for t in self.tasks):
            raise WbcError(f"task {task.name!r} is already in the formulation")
        layout = task.layout
        if layout is not self.layout and (
            layout.names != self.layout.names or layout.size != self.layout.size
        ):
            raise WbcError(
                f"task {task.name!r} was built on {layout!r}; build it on the formulation's "
                f"layout {self.layout!r}"
            )
        if weight is not None:
            task.set_weight(weight)
        if priority is not None:
            task.set_priority(priority)
        self.tasks.append(task)
        self._assembler = None
        return task

    def add_contact(
        self,
        frame: str,
        cone: ConeParams,
        *,
        contact: FootContactTaskParams,
        swing: SwingFootTaskParams | None,
    ) -> Contact:
        """Declare a sole as a contact: its wrench enters the dynamics while it is in stance,
        its contact wrench cone bounds the wrench, and its motion task holds the sole.

        .. math:: J_i \\dot v + \\dot J_i v = a_i \\quad \\text{(equality when hard)}, \\qquad
           w_i \\in \\mathcal C_i

        The motion task's anchor is where the sole is at (re)contact, flat at its yaw. The
        contact starts in stance; its tasks' objectives follow the tasks added before.

        Args:
            frame: a sole frame of the model (:attr:`sole_frames`).
            cone: its contact wrench cone (on the sole shrunk by ``cone.cop_margin``).
            contact: its motion task (gains [1/s², 1/s]; ``hard``: an equality constraint).
            swing: the task that tracks a swing target while released; None: the contact never
                swings (:meth:`set_stance` refuses a target for it).

        Returns:
            The new :class:`Contact`.

        Raises:
            WbcError: ``frame`` is not a sole of the model, or is already a contact.
        """
        if frame not in self.sole_frames:
            raise WbcError(
                f"contact frame {frame!r} is not a sole of {self.model.robot.name}; soles are: "
                f"{', '.join(self.sole_frames)}"
            )
        foot = self.sole_frames.index(frame)
        if foot in self._contact_of_foot:
            raise WbcError(f"{frame!r} is already a contact")
        layout = self.layout
        # One cone per sole is built, the contact's kept: the cone helper is the strategies'.
        cone_constraint = make_cones(layout, self.model, cone)[foot]
        motion = FootContactTask(
            layout,
            foot,
            weight=contact.weight,
            priority=contact.priority,
            kp=contact.kp,
            kd=contact.kd,
        )
        swing_task = None
        if swing is not None:
            swing_task = SwingFootTask(layout, foot, **swing.model_dump())
            swing_task.set_active(False)
            self.tasks.append(swing_task)
        if not contact.hard:
            self.tasks.append(motion)
        entry = Contact(frame, foot, cone_constraint, cone, motion, contact.hard, swing_task)
        self.contacts.append(entry)
        self._contact_of_foot[foot] = entry
        self._set_dynamics_contacts()
        self._assembler = None
        return entry

    def set_torque_limits(self, *, scale: float | None) -> None:
        """Bound the torques, :math:`|\\tau| \\le s\\,\\tau^{max}` (the robot's motor limits);
        ``scale`` s in (0, 1], or None for no bounds."""
        block = self.layout.slice("tau")
        self._lb[block], self._ub[block] = -np.inf, np.inf
        self.torque_limits = None
        if scale is not None:
            self.torque_limits = TorqueLimits.from_robot(self.layout, self.model.robot, scale)
            self.torque_limits.fill(self._lb, self._ub)

    def set_joint_acceleration_limits(self, *, limit: float | None) -> None:
        """Bound the actuated joints' accelerations, :math:`|\\dot v_j| \\le \\ddot q^{max}`;
        ``limit`` [rad/s²] > 0, or None for no bounds."""
        block = self.layout.slice("dv")
        self._lb[block], self._ub[block] = -np.inf, np.inf
        self.acceleration_limits = None
        if limit is not None:
            self.acceleration_limits = JointAccelerationLimits(
                self.layout, self.model.actuated_v, limit
            )
            self.acceleration_limits.fill(self._lb, self._ub)

    # --- lookups ----------------------------------------------------------------------------

    def task(self, name: str) -> Task:
        """The task called ``name`` (swing and soft contact tasks included).

        Raises:
            WbcError: no such task (the message lists the names).
        """
        for task in self.tasks:
            if task.name == name:
                return task
        names = ", ".join(t.name for t in self.tasks)
        raise WbcError(f"no task {name!r} in the formulation; tasks are: {names}")

    def contact(self, frame: str) -> Contact:
        """The contact on sole ``frame``.

        Raises:
            WbcError: no contact there (the message lists the contacts).
        """
        for contact in self.contacts:
            if contact.frame == frame:
                return contact
        frames = ", ".join(c.frame for c in self.contacts) or "none"
        raise WbcError(f"no contact on {frame!r}; contacts: {frames}")

    @property
    def assembler(self) -> QpAssembler:
        """The preallocated assembler (built now if the tasks or contacts changed)."""
        if self._assembler is None:
            self._assembler = self._build()
        return self._assembler

    @property
    def x(self) -> np.ndarray:
        """The last accepted solution (n,), the full decision vector; do not modify."""
        return self._x

    @property
    def elimination(self) -> Elimination | None:
        """The τ elimination of the ``reduced`` form (None in ``full`` form)."""
        _ = self.assembler
        return self._elimination

    @property
    def backend(self) -> QpBackend | None:
        """The weighted QP's persistent solver backend (None before the first build)."""
        return self._backend

    @property
    def level_backends(self) -> HierarchyBackends | None:
        """The strict levels' persistent backends (None before the first build)."""
        return self._hierarchy

    def reset_warm_start(self) -> None:
        """Forget the solvers' warm starts: the next solve (every level) starts cold."""
        if self._backend is not None:
            self._backend.reset()
        if self._hierarchy is not None:
            self._hierarchy.reset()

    def set_solver_limits(self, *, max_iter: int | None, time_limit: float | None) -> None:
        """Iteration and time limits of each solver call from the next tick (None: the
        solver's own); the backends are made again (cold)."""
        make_backend(self.solver, QpProblem.zeros(1), max_iter=max_iter, time_limit=time_limit)
        self.max_iter, self.time_limit = max_iter, time_limit
        self._backend = None
        self._hierarchy = None

    def _build(self) -> QpAssembler:
        equalities = [self.dynamics.equality]
        equalities += [c.equality for c in self.contacts if c.hard]
        inequalities = [c.cone.inequality for c in self.contacts]
        self._holds_released = any(t.sees_released_wrenches for t in self.tasks)
        # An AccelerationTask writes only the dv columns: only the others can touch a wrench.
        self._wrench_tasks = [
            t
            for t in self.tasks
            if not t.sees_released_wrenches and not isinstance(t, AccelerationTask)
        ]
        self._hard_contacts = [c for c in self.contacts if c.hard]
        assembler = QpAssembler(
            self.layout,
            [t.objective for t in self.tasks],
            equalities,
            inequalities,
            lb=self._lb,
            ub=self._ub,
            shared_rows=True,  # the rows are the problem's: no copies (check() after solving)
        )
        self._elimination = None
        problem = assembler.problem
        if self.form == "reduced":
            # τ's columns, and the dynamics' actuated rows (the first equality): -S^T there.
            # Only those rows involve τ (the contacts act on v̇, the cones on the wrenches).
            tau = self.layout.slice("tau")
            columns = np.arange(tau.start, tau.stop)
            self._elimination = Elimination(
                assembler, columns, self.model.actuated_v, free_rows=True
            )
            problem = self._elimination.problem
        shape = (problem.n, problem.n_eq, problem.n_ineq)
        backend = self._backend
        if backend is None or (backend.n, backend.n_eq, backend.n_ineq) != shape:
            self._backend = make_backend(
                self.solver, problem, max_iter=self.max_iter, time_limit=self.time_limit
            )
        if self._hierarchy is None:
            settings = dict(STRICT_SETTINGS.get(self.solver, {}))
            level_max_iter = settings.pop("max_iter", None)  # the levels' own, unless limited
            max_iter = level_max_iter if self.max_iter is None else self.max_iter
            self._hierarchy = HierarchyBackends(
                self.solver, max_iter=max_iter, time_limit=self.time_limit, **settings
            )
        return assembler

    # --- each tick ----------------------------------------------------------------------------

    def set_stance(
        self,
        stance: Sequence[bool],
        *,
        swing: SwingTarget | None = None,
        min_normal_force: float | None = None,
        max_normal_force: Sequence[float] | None = None,
    ) -> None:
        """Which contacts support the robot, and the swing target.

        A contact in stance: wrench in the dynamics, cone active with
        :math:`f_z \\ge f_{min}`, motion task on (re-anchored at touchdown). A released one:
        wrench out of the dynamics and of the tasks (but a wrench regularisation), cone
        relaxed, motion rows zeroed; its swing task tracks ``swing`` if the target is its foot.

        Args:
            stance: one flag per sole (:attr:`sole_frames` order); a sole must be a contact to
                be in stance.
            swing: target of a released foot (ignored for a foot in stance, e.g. during the
                weight shift before lift-off), or None.
            min_normal_force: :math:`f_{min}` of every stance contact this tick [N]; None: each
                cone record's ``f_min``.
            max_normal_force: :math:`f_{max}` of each sole this tick [N] (inf: none), e.g. the
                weight shift's cap (:func:`~wbc.constraints.contact_wrench_cone.stance_max_forces`);
                None: none.

        Raises:
            WbcError: wrong number of flags, a stance sole that is no contact, or a swing target
                for a contact without a swing task.
        """
        flags = tuple(map(bool, stance))
        if len(flags) != len(self.sole_frames):
            raise WbcError(
                f"set_stance: {len(flags)} flags for {len(self.sole_frames)} soles "
                f"({', '.join(self.sole_frames)})"
            )
        contact_of_foot = self._contact_of_foot
        for foot, on in enumerate(flags):
            contact = contact_of_foot.get(foot)
            target = swing if not on and swing is not None and swing.foot == foot else None
            if contact is None:
                if on or target is not None:
                    frames = ", ".join(c.frame for c in self.contacts) or "none"
                    raise WbcError(
                        f"set_stance: {self.sole_frames[foot]!r} is not a contact; "
                        f"contacts: {frames}"
                    )
                continue
            tracking = target is not None
            if tracking and contact.swing is None:
                raise WbcError(f"set_stance: contact {contact.frame!r} has no swing task")
            f_min = contact.cone_params.f_min if min_normal_force is None else min_normal_force
            applied = contact.applied
            if applied is None or applied[0] != on or applied[2] != tracking:
                # a phase change: cone on or relaxed, task switches
                contact.cone.set_active(on)
                contact.task.set_active(on)
                if contact.swing is not None:
                    contact.swing.set_active(tracking)
                applied = None
            f_min = float(f_min)
            f_max = math.inf if max_normal_force is None else float(max_normal_force[foot])
            if applied is None or applied[1] != f_min or applied[3] != f_max:  # the bounds
                contact.cone.set_normal_force_bounds(f_min, f_max)
                contact.applied = (on, f_min, tracking, f_max)
            if not on:
                contact.anchored = False
            contact.in_stance = on
            if target is not None and contact.swing is not None:
                contact.swing.set_reference(
                    target.position, target.velocity, target.acceleration, target.yaw
                )
        # the contacts in the dynamics are the stance flags (a non-contact's is False, above)
        if flags != self._dynamics_flags:
            self._set_dynamics_contacts()

    def _set_dynamics_contacts(self) -> None:
        on = [False] * len(self.sole_frames)
        for contact in self.contacts:
            on[contact.foot] = contact.in_stance
        flags = tuple(on)
        if flags != self._dynamics_flags:
            self.dynamics.set_contacts(on)
            self._released = [self.layout.wrench(i) for i, s in enumerate(on) if not s]
            self._dynamics_flags = flags

    def update_records(self, model: RobotModel) -> QpAssembler:
        """Fill every task and constraint record from the updated model (the ``tasks`` stage of
        :meth:`compute`, before the assembly); returns the assembler whose rows they are.

        Raises:
            WbcError: a released contact's wrench that no task holds.
            ReferenceNotSet: an active task (weight > 0) without a reference.
        """
        assembler = self.assembler
        if self._released and not self._holds_released:
            raise WbcError(
                "a released contact's wrench is free: add a task that holds it, a "
                "WrenchRegularization (its weight may be tiny)"
            )
        self.dynamics.update(model)
        for contact in self.contacts:
            if not contact.in_stance:
                continue  # a released cone's rows are free (±inf): no need to rotate them
            contact.cone.update(model)  # ground frame at the sole's yaw
            if not contact.anchored:
                # Anchor where the sole is at (re)contact, flat at its yaw (what the contact's
                # kp pulls toward when > 0; the presets use kp = 0: with 100 the hard contact
                # fought MuJoCo's compliant contact and exo12 fell).
                position = model.sole_placements_world[contact.foot].translation.copy()
                placement = pin.SE3(ground_frame_of_sole(model, contact.foot), position)
                contact.task.set_reference(placement)
                contact.anchored = True
        # A task with weight 0 adds nothing (its rows are scaled by 0): it is not updated. The
        # weighted tasks' update methods are listed again only when the flags list is a new one
        # (the assembler makes a new list when the weights change).
        weighted = assembler.weighted_objectives()
        if weighted is not self._weighted_flags:
            self._weighted_updates = [
                task.update for task, on in zip(self.tasks, weighted, strict=True) if on
            ]
            self._weighted_flags = weighted
        for update in self._weighted_updates:
            update(model)
        for contact in self._hard_contacts:
            if contact.in_stance:
                contact.task.update(model)
        # A released wrench must serve no task (the COP task sums every foot): only the tasks
        # that see released wrenches (the regularisation) keep its columns, and hold it at zero.
        for block in self._released:
            for task in self._wrench_tasks:
                task.objective.A[:, block] = 0.0
        return assembler

    def compute(self, model: RobotModel) -> InverseDynamicsResult:
        """Fill every record from the updated model, assemble, solve.

        Args:
            model: the robot model after :meth:`RobotModel.update` at this tick's state.

        Returns:
            τ, v̇, the wrenches and the solver's record.

        Raises:
            WbcError: a released wrench that no task holds (add a
                :class:`~wbc.tasks.regularization.WrenchRegularization`).
            ReferenceNotSet: an active task (weight > 0) without a reference.
            InfeasibleProblem: no solution found (the solver's status in the message; the
                record is :attr:`last_solution`); the warm start is then dropped.
            SolverError: the solver failed otherwise.
        """
        t0 = time.perf_counter()
        assembler = self.update_records(model)
        t1 = time.perf_counter()
        if self.priority == "strict":
            hierarchy = self._hierarchy
            if hierarchy is None:  # pragma: no cover - made with the assembler
                raise WbcError("internal: the strict levels' backends were not made")
            solution: Solution | HierarchySolution = solve_assembler_hierarchy(
                assembler, self.solver, elimination=self._elimination, backends=hierarchy
            )
            t3 = time.perf_counter()
            solve = sum(s.solve_time + s.build_time for s in solution.levels if s is not None)
            t2 = t3 - solve
            self.last_solution = solution
        else:
            elimination = self._elimination
            problem = assembler.assemble() if elimination is None else elimination.assemble()
            t2 = time.perf_counter()
            backend = self._backend
            if backend is None:  # pragma: no cover - made with the assembler
                raise WbcError("internal: the QP's backend was not made")
            solution = backend.solve(problem)
            t3 = time.perf_counter()
            if elimination is not None:  # x in the full layout (NaN when none was found)
                x_full = elimination.expand(solution.x) if solution.found else self._x * np.nan
                solution = replace(solution, x=x_full)
            self.last_solution = solution
            if not solution.found:
                where = (
                    violated_records(
                        assembler, self.layout, solution.x, self.sole_frames, _BOUND_KEYS
                    )
                    if elimination is None
                    else "the reduced formulation's rows are not diagnosed"
                )
                raise InfeasibleProblem(
                    f"QP ({problem.n} variables, {problem.n_eq} equality, {problem.n_ineq} "
                    f"inequality rows) not solved by {self.solver}: {solution.status}; {where}"
                )
        x = solution.x
        self._x[:] = x
        return InverseDynamicsResult(
            tau=x[self._tau_block].copy(),
            dv=x[self._dv_block].copy(),
            wrench_feet_world=x[self._wrench_start :].reshape(-1, 6).copy(),
            solution=solution,
            # "solver": the solver's own call(s), within "solve" (the rest: checks, copies)
            timings={
                "tasks": t1 - t0,
                "assemble": t2 - t1,
                "solve": t3 - t2,
                "solver_call": solution.solve_time,
            },
        )
