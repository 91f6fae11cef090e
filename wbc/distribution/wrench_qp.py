"""``wrench_qp``: a small QP distributes the ICP layer's W_act over the feet under their cones.

Decision vector: the two foot wrenches :math:`x = [w_0, w_1]` (12,), each (force, moment about
the sole origin :math:`o_i`), world axes. The wrench of foot i about the COM c is
:math:`G_i w_i` with

.. math:: G_i = \\begin{bmatrix} I & 0 \\\\ [o_i - c]_\\times & I \\end{bmatrix}

and the QP is

.. math::
   \\min_x \\; \\tfrac12 \\lVert \\sum_i G_i w_i - W_{act} \\rVert^2_{W}
   + \\tfrac{w_\\alpha}{2} \\big( f_{z,0} - \\alpha_0 (f_{z,0} + f_{z,1}) \\big)^2
   + \\tfrac{\\epsilon}{2} \\lVert x - x_\\alpha \\rVert^2
   \\quad \\text{s.t.} \\quad w_i \\in \\mathcal{C}_i

with :math:`\\mathcal{C}_i` each stance foot's contact wrench cone
(:class:`~wbc.constraints.contact_wrench_cone.ContactWrenchCone`: minimum normal force, COP in
the sole, friction pyramid, yaw moment). A swing foot's wrench leaves the total (its columns
zeroed, its cone relaxed) and the regularisation, whose reference is zero for it, holds it at
exactly zero, so the QP's shape never changes. (Pinning it through the cone with
:math:`f_{max} = 0` made ProxQP report the problem primal infeasible; bounds lb = ub = 0 made
quadprog fail.)

The paper's α (eq. 16–18, §4.2) is a soft target on the vertical-force ratio, and the
regularisation pulls toward the α-split of eq. (19) for the forces,
:math:`x_\\alpha = [\\alpha_i F_{act}, 0]`, not toward zero (a pull to zero biases the total;
the weight is small so that it only picks among the splits that realise W_act: at 1e-3 the α
target outweighed a 3 N / 3.5 N m miss of W_act, the realised COP stayed 8 mm short of the
desired one and the paper's push 2 ended in a step). The split of the moments is the QP's to
choose, which is what lets each foot's COP stay inside its own sole (the issue that forced
``alpha_split`` to re-derive the foot COPs from eq. 1).

Torques: the same exact inverse-dynamics map as ``alpha_split``
(:class:`~wbc.distribution.contact_dynamics.ContactTorqueMap`), then limited to the
motors' torque limits (a map, not a QP over τ: the limits are enforced by clipping, counted in
:attr:`WrenchQp.clipped_ticks`).

The QP keeps its shape across contact phases and is solved on one persistent, warm-started
solver backend (:func:`~wbc.qp.backends.make_backend`, bounded by ``max_iter`` /
``time_limit``; :meth:`WrenchQp.reset_warm_start` makes the next solve cold; ProxQP, for now,
through the stateless backend: see :meth:`WrenchQp._make_backend`); a QP with no accepted
solution raises :class:`~wbc.exceptions.InfeasibleProblem` with the solver's status.
Each tick the transport blocks :math:`G_i` are rewritten in place (only their
:math:`[o_i - c]_\\times` entries change while a foot stays in stance).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from wbc.balance.contact_plan import ContactPlan
from wbc.balance.layer import BalanceOutput
from wbc.config.cone import ConeParams
from wbc.config.tasks import SwingFootTaskParams, WrenchQpTasks
from wbc.constraints.contact_wrench_cone import make_cones, update_cones
from wbc.distribution.contact_dynamics import ContactTorqueMap
from wbc.distribution.diagnosis import violated_records
from wbc.distribution.foot_motion import STANCE_HOLD_GAINS, desired_foot_accelerations
from wbc.distribution.strategy import StrategyResult
from wbc.exceptions import InfeasibleProblem
from wbc.model.robot_model import RobotModel
from wbc.qp.backends import QpBackend, QpsolversBackend, make_backend
from wbc.qp.layout import VariableLayout
from wbc.qp.problem import QpAssembler
from wbc.qp.records import Objective
from wbc.qp.solve import Solution, resolve_solver
from wbc.tasks.foot_acceleration import FootGains

__all__ = [
    "WrenchQp",
    "vertical_shares",
    "wrench_about_point_matrix",
]


def wrench_about_point_matrix(origin: np.ndarray, point: np.ndarray) -> np.ndarray:
    """G (6, 6): a wrench about ``origin`` expressed about ``point`` (same axes).

    .. math:: (f, m_p) = (f,\\; m_o + (o - p) \\times f)
    """
    G = np.eye(6)
    r = np.asarray(origin, float) - np.asarray(point, float)
    G[3:, :3] = np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])
    return G


def vertical_shares(wrenches: np.ndarray, fallback: np.ndarray) -> np.ndarray:
    """Each foot's share of the total vertical force (n,), or ``fallback`` with no load."""
    fz = wrenches[:, 2]
    total = sum(fz.tolist())  # on Python floats (for two feet the same sum as NumPy's)
    return fz / total if total > 0.0 else fallback


@dataclass
class WrenchQp:
    """The wrench-distribution QP strategy (see module docstring).

    Attributes:
        model: the controller's robot model (sizes the QP once).
        solver: QP solver name (any that qpsolvers has installed; ``proxsuite`` = ``proxqp``).
        cone: contact wrench cone parameters.
        tasks: weights of the W_act tracking (force rows; roll/pitch and yaw moment rows
            relative to them [1/m²]: the force moves the ICP, the moment only turns the trunk —
            with equal weights the QP bent the force by 68 N to win moment in single support
            and the ICP ran 5 cm past the step plan; a heavier yaw row makes the QP move the
            COP off a sole edge rather than give up the heading), of the α target and of the
            regularisation :math:`\\lVert x - x_\\alpha \\rVert^2`.
        torque_scale: fraction of the model's torque limits the output is clipped to.
        swing_gains, hold_gains: sole acceleration gains (as ``alpha_split``).
        max_iter: iteration limit of each solver call (None: the solver's own).
        time_limit: time limit of each solver call [s] (None: the solver's own).
    """

    model: RobotModel
    solver: str = "proxqp"
    cone: ConeParams = field(default_factory=ConeParams)
    tasks: WrenchQpTasks = field(default_factory=WrenchQpTasks)
    torque_scale: float = 1.0
    swing_gains: FootGains = field(default_factory=lambda: FootGains.of(SwingFootTaskParams()))
    hold_gains: FootGains = STANCE_HOLD_GAINS
    name: str = "wrench_qp"
    max_iter: int | None = None
    time_limit: float | None = None
    _torque_map: ContactTorqueMap | None = field(default=None, init=False, repr=False)

    def __post_init__(self) -> None:
        self.solver = resolve_solver(self.solver)
        n_feet = len(self.model.sole_frame_ids)
        self.layout = VariableLayout([(f"w{i}", 6) for i in range(n_feet)])
        n = self.layout.size
        tasks = self.tasks
        self.wrench = Objective.zeros("wrench", 6, n, tasks.wrench.weight)
        self.wrench.weight[3:5] = tasks.wrench.weight * tasks.wrench.moment_weight
        self.wrench.weight[5] = tasks.wrench.weight * tasks.wrench.yaw_weight
        self.alpha = Objective.zeros("alpha", 1, n, tasks.alpha.weight)
        weights = np.full(n, tasks.wrench_regularization.weight)
        self.reg = Objective("wrench_regularization", np.eye(n), np.zeros(n), weights)
        self.cones = make_cones(self.layout, self.model, self.cone)
        self.assembler = QpAssembler(
            self.layout,
            objectives=[self.wrench, self.alpha, self.reg],
            inequalities=[c.inequality for c in self.cones],
            shared_rows=True,  # the cones' rows are the problem's: no copies
        )
        self.limits = self.torque_scale * self.model.robot.torque_limits()
        self.last_solution: Solution | None = None
        self.clipped_ticks = 0
        self._x = np.zeros(n)  # the last accepted solution
        self.backend = self._make_backend()
        # The transport block G_i of a stance foot: I on the diagonal (written at touchdown),
        # [o_i - c]x below it (each tick).
        self._blocks = [self.layout.wrench(i) for i in range(n_feet)]
        self._in_total = [False] * n_feet  # whose G_i is in the wrench rows now
        self._reg_forces = self.reg.b.reshape(n_feet, 6)[:, :3]  # (n_feet, 3) view
        # the entries f_z0, f_z1 of the alpha row
        self._fz = [block.start + 2 for block in self._blocks]

    def _make_backend(self) -> QpBackend:
        problem = self.assembler.problem
        if self.solver != "proxqp":
            return make_backend(
                self.solver, problem, max_iter=self.max_iter, time_limit=self.time_limit
            )
        # ProxQP's persistent workspace (wbc.qp.backends) is made with box constraints; on this
        # QP, which has no variable bounds, they took its warm-started solves from ~8 to ~190
        # iterations a tick through a push, and to 1e5-1e6 iterations (seconds a tick) after
        # the paper's third push. Until that backend leaves the box out of a bound-free QP,
        # ProxQP runs here through the stateless backend: a fresh workspace each tick (no box),
        # warm-started from the last solution, with the same Solution and residual checks.
        settings = {} if self.max_iter is None else {"max_iter": self.max_iter}
        return QpsolversBackend(
            "proxqp", problem, settings=settings, max_iter=self.max_iter, time_limit=self.time_limit
        )

    def reset_warm_start(self) -> None:
        """Forget the solver's warm start: the next :meth:`compute` solves cold (a retry)."""
        self.backend.reset()

    def compute(
        self, model: RobotModel, balance: BalanceOutput, contacts: ContactPlan
    ) -> StrategyResult:
        """Joint torques (see module docstring).

        Raises:
            InfeasibleProblem: the QP has no accepted solution (the solver's status in the
                message; the record is :attr:`last_solution`).
        """
        t0 = time.perf_counter()
        com = model.com
        update_cones(self.cones, self.cone, model, balance, contacts)
        A = self.wrench.A
        stance = contacts.stance
        arms = (model.sole_positions - com).tolist()  # o_i - c per sole (n_soles, 3) [m]
        for i, on in enumerate(stance):
            block = self._blocks[i]
            if on:
                G = A[:, block]  # (6, 6) view
                if not self._in_total[i]:
                    G[:] = np.eye(6)
                    self._in_total[i] = True
                rx, ry, rz = arms[i]
                G[3, 1], G[3, 2], G[4, 0] = -rz, ry, rz  # [o_i - c]x
                G[4, 2], G[5, 0], G[5, 1] = -rx, -ry, rx
            elif self._in_total[i]:  # out of the total: the regularisation holds it at 0
                A[:, block] = 0.0
                self._in_total[i] = False
        w_act = balance.w_act
        self.wrench.b[:] = w_act
        alpha = np.where(stance, balance.alpha, 0.0)
        np.multiply(alpha[:, None], w_act[None, :3], out=self._reg_forces)
        row = self.alpha.A[0]  # zero but at f_z0, f_z1
        fz0, fz1 = self._fz
        if all(stance):
            # f_z0 - α0 (f_z0 + f_z1) = (1 - α0) f_z0 - α0 f_z1
            a0 = float(alpha[0])
            row[fz0], row[fz1] = 1.0 - a0, -a0
        else:
            row[fz0] = row[fz1] = 0.0
        t1 = time.perf_counter()
        problem = self.assembler.assemble()
        t2 = time.perf_counter()
        solution = self.backend.solve(problem)
        t3 = time.perf_counter()
        self.last_solution = solution
        if not solution.found:
            feet = [self.model.model.frames[f].name for f in self.model.sole_frame_ids]
            where = violated_records(self.assembler, self.layout, solution.x, feet, {})
            raise InfeasibleProblem(
                f"QP ({problem.n} variables, {problem.n_eq} equality, {problem.n_ineq} "
                f"inequality rows) not solved by {self.solver}: {solution.status}; {where}"
            )
        self._x[:] = solution.x
        wrenches = solution.x.reshape(-1, 6).copy()
        accelerations = desired_foot_accelerations(
            model, contacts, self.hold_gains, self.swing_gains
        )
        torque_map = self._torque_map
        if torque_map is None or torque_map.model is not model:
            torque_map = self._torque_map = ContactTorqueMap(model, len(contacts.stance))
        tau, _ = torque_map.solve(contacts.stance, wrenches, accelerations)
        limits = self.limits
        clipped = np.minimum(np.maximum(tau, -limits), limits)
        if np.count_nonzero(clipped != tau):
            self.clipped_ticks += 1
        applied = vertical_shares(wrenches, alpha)
        t4 = time.perf_counter()
        timings = {
            "tasks": t1 - t0,
            "assemble": t2 - t1,
            "solve": t3 - t2,
            "solver_call": solution.solve_time,  # the solver's own call, within "solve"
            "torques": t4 - t3,
        }
        return StrategyResult(
            tau=clipped, wrench_feet_world=wrenches, alpha=applied, timings=timings
        )
