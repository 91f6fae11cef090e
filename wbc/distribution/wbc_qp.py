"""``wbc_qp``: the ICP layer's output as references of an inverse-dynamics formulation.

The QP is an :class:`~wbc.distribution.formulation.InverseDynamicsFormulation` (decision vector
:math:`x = [\\dot v, \\tau, w_0, w_1]`, floating-base dynamics, each stance foot's contact wrench
cone, torque limits, optionally joint-acceleration limits). :func:`build_wbc_qp` fills it from a
:class:`~wbc.config.strategies.WbcQpConfig` (the YAML stack), each task from its record of
:mod:`wbc.config.tasks`:

* ``com``: COM acceleration :math:`\\ddot c^d = W_{act,f}/m - g`, i.e. eq. (11)'s LIP
  acceleration :math:`\\omega_0^2 (c - p^d)` toward the desired COP horizontally and the layer's
  height PD vertically (what eq. 15's force asks of the whole robot);
* ``cop``: the total ground COP at the layer's desired COP (eq. 10, projected);
* ``angular_momentum``: damping of the centroidal angular momentum;
* ``base_orientation``: the trunk upright;
* ``posture``: the standing joint posture, in what the tasks above leave free;
* ``foot_contact``: zero sole acceleration of a stance foot (hard: an equality), one contact
  per sole;
* ``swing_foot``: the swing sole on the stepping trajectory;
* regularisation of τ, of the wrenches (toward the paper's α-split of eq. 19 for the forces:
  :math:`f_i = \\alpha_i F_{act}`) and of :math:`\\dot v`.

:class:`WbcQp` is the glue each tick: the contact plan sets the stance, the swing target and the
minimum normal force (:func:`~wbc.constraints.contact_wrench_cone.stance_min_force`); the
layer's output sets the COM, COP and wrench references. More tasks can be added to
:attr:`WbcQp.formulation` (``examples/custom_task.py``).

The QP is solved on a persistent, warm-started solver backend per QP shape
(:mod:`wbc.qp.backends`); ``max_iter`` / ``time_limit`` bound each solver call,
:meth:`WbcQp.reset_warm_start` makes the next solve cold, and a QP with no accepted solution
raises :class:`~wbc.exceptions.InfeasibleProblem` with the solver's status (the failure
policy's to handle). ``formulation: reduced`` solves the same QP with τ eliminated
(:mod:`wbc.distribution.formulation`).
"""

from __future__ import annotations

import time
from typing import Literal

import numpy as np

from wbc.balance.contact_plan import ContactPlan
from wbc.balance.layer import BalanceOutput
from wbc.config.cone import ConeParams
from wbc.config.strategies import WbcQpConfig
from wbc.constraints.contact_wrench_cone import stance_force_bounds
from wbc.distribution.formulation import InverseDynamicsFormulation
from wbc.distribution.strategy import StrategyResult
from wbc.distribution.wrench_qp import vertical_shares
from wbc.model.robot_model import RobotModel
from wbc.qp.hierarchy import HierarchySolution
from wbc.qp.layout import VariableLayout
from wbc.qp.problem import QpAssembler
from wbc.qp.solve import Solution
from wbc.tasks.angular_momentum import AngularMomentumTask
from wbc.tasks.base_orientation import BaseOrientationTask
from wbc.tasks.com import ComTask
from wbc.tasks.cop import CopTask
from wbc.tasks.posture import PostureTask
from wbc.tasks.regularization import (
    AccelerationRegularization,
    TorqueRegularization,
    WrenchRegularization,
)

__all__ = ["WbcQp", "build_wbc_qp"]


class WbcQp:
    """The ``wbc_qp`` strategy: references from the ICP layer and the contact plan.

    Args:
        formulation: the QP (contacts declared, tasks added).
        com: its COM task (reference: the layer's COM acceleration).
        cop: its COP task (reference: the layer's desired COP).
        wrench_regularization: its wrench regularisation (reference: the α-split of eq. 19).
        cone: the cones' record (``min_share``: the least share of the weight per stance foot in
            double support).
        max_iter: if given, the iteration limit of each solver call (else the formulation's,
            whose default is the solver's own).
        time_limit: if given, the time limit of each solver call [s] (else the formulation's).
    """

    name = "wbc_qp"

    def __init__(
        self,
        formulation: InverseDynamicsFormulation,
        *,
        com: ComTask,
        cop: CopTask,
        wrench_regularization: WrenchRegularization,
        cone: ConeParams,
        max_iter: int | None = None,
        time_limit: float | None = None,
    ) -> None:
        self.formulation = formulation
        self.com = com
        self.cop = cop
        self.wrench_regularization = wrench_regularization
        self.cone = cone
        if max_iter is not None or time_limit is not None:
            formulation.set_solver_limits(
                max_iter=formulation.max_iter if max_iter is None else max_iter,
                time_limit=formulation.time_limit if time_limit is None else time_limit,
            )
        n_feet = len(formulation.sole_frames)
        self._com_acceleration = np.zeros(3)
        self._wrench_reference = np.zeros((n_feet, 6))  # (α_i F_act, 0) per foot
        self._reference_forces = self._wrench_reference[:, :3]  # (n_feet, 3) view

    @property
    def max_iter(self) -> int | None:
        """Iteration limit of each solver call (None: the solver's own)."""
        return self.formulation.max_iter

    @property
    def time_limit(self) -> float | None:
        """Time limit of each solver call [s] (None: the solver's own)."""
        return self.formulation.time_limit

    def reset_warm_start(self) -> None:
        """Forget the solvers' warm starts: the next :meth:`compute` solves cold (a retry)."""
        self.formulation.reset_warm_start()

    @property
    def priority(self) -> Literal["weighted", "strict"]:
        """``weighted`` or ``strict`` (the formulation's)."""
        return self.formulation.priority

    @property
    def solver(self) -> str:
        """The QP solver's qpsolvers name."""
        return self.formulation.solver

    @property
    def layout(self) -> VariableLayout:
        """The decision vector's layout."""
        return self.formulation.layout

    @property
    def assembler(self) -> QpAssembler:
        """The formulation's preallocated assembler."""
        return self.formulation.assembler

    @property
    def last_solution(self) -> Solution | HierarchySolution | None:
        """The last tick's solver record."""
        return self.formulation.last_solution

    def set_references(
        self, model: RobotModel, balance: BalanceOutput, contacts: ContactPlan
    ) -> np.ndarray:
        """The stance, the COM, COP and wrench references of this tick (see :meth:`compute`);
        returns the α of the feet (n_feet,) [-], 0 for a swing foot."""
        omega2, z = balance.omega0**2, float(balance.com[2])
        g = omega2 * z  # the layer's g: ω0² = g / z
        f_min, f_max = stance_force_bounds(self.cone, model.mass, balance, contacts)
        w_act = balance.w_act
        formulation = self.formulation
        formulation.set_stance(
            contacts.stance, swing=contacts.swing, min_normal_force=f_min, max_normal_force=f_max
        )
        acceleration = self._com_acceleration  # F_act / m - g e_z
        np.divide(w_act[:3], model.mass, out=acceleration)
        acceleration[2] -= g
        self.com.set_reference(acceleration=acceleration)
        self.cop.set_reference(balance.cop_d)
        alpha = np.array(balance.alpha, dtype=float)
        if not all(contacts.stance):
            for foot, on in enumerate(contacts.stance):
                if not on:
                    alpha[foot] = 0.0  # a swing foot carries nothing
        np.multiply(alpha[:, None], w_act[:3], out=self._reference_forces)  # α_i F_act
        self.wrench_regularization.set_reference(self._wrench_reference)
        return alpha

    def compute(
        self, model: RobotModel, balance: BalanceOutput, contacts: ContactPlan
    ) -> StrategyResult:
        """Joint torques of this tick.

        .. math::
           \\ddot c^d = F_{act}/m - g\\,e_z, \\qquad p^d = \\text{COP}_d, \\qquad
           w_i^{ref} = (\\alpha_i F_{act}, 0)

        with g the layer's gravity (:math:`\\omega_0^2 = g / z_{com}`) and :math:`\\alpha_i = 0`
        for a swing foot.

        Raises:
            InfeasibleProblem: the QP has no accepted solution (the solver's status in the
                message); SolverError: the solver failed otherwise.
        """
        t0 = time.perf_counter()
        alpha = self.set_references(model, balance, contacts)
        glue = time.perf_counter() - t0
        result = self.formulation.compute(model)
        wrenches = result.wrench_feet_world
        applied = vertical_shares(wrenches, alpha)
        timings = dict(result.timings)
        timings["tasks"] = timings.get("tasks", 0.0) + glue
        return StrategyResult(
            tau=result.tau, wrench_feet_world=wrenches, alpha=applied, timings=timings
        )


def build_wbc_qp(
    config: WbcQpConfig,
    model: RobotModel,
    q_ref: np.ndarray,
    *,
    max_iter: int | None = None,
    time_limit: float | None = None,
) -> WbcQp:
    """The ``wbc_qp`` strategy of a validated record (every field of the YAML stack used).

    Args:
        config: the ``balance`` controller record with ``strategy: wbc_qp``.
        model: the controller's robot model.
        q_ref: standing joint positions (nj,) [rad], controller order: the posture reference.
        max_iter: iteration limit of each solver call (None: the solver's own).
        time_limit: time limit of each solver call [s] (None: the solver's own).
    """
    tasks, constraints = config.tasks, config.constraints
    formulation = InverseDynamicsFormulation(
        model,
        solver=config.solver,
        priority=config.priority,
        form=config.formulation,
        max_iter=max_iter,
        time_limit=time_limit,
    )
    layout = formulation.layout
    # Objective order (matters only for rounding): the tasks, the feet, the regularisations.
    com = formulation.add_task(ComTask(layout, **tasks.com.model_dump()))
    cop = formulation.add_task(CopTask(layout, **tasks.cop.model_dump()))
    params = tasks.angular_momentum.model_dump()
    formulation.add_task(AngularMomentumTask(layout, **params)).set_reference()
    params = tasks.base_orientation.model_dump()
    formulation.add_task(BaseOrientationTask(layout, **params)).set_reference()
    posture = PostureTask(layout, **tasks.posture.model_dump())
    posture.set_reference(np.asarray(q_ref, dtype=float))
    formulation.add_task(posture)
    cone = constraints.contact_wrench_cone
    for frame in formulation.sole_frames:
        formulation.add_contact(frame, cone, contact=tasks.foot_contact, swing=tasks.swing_foot)
    params = tasks.torque_regularization.model_dump()
    formulation.add_task(TorqueRegularization(layout, **params)).set_reference()
    wrench_regularization = WrenchRegularization(layout, **tasks.wrench_regularization.model_dump())
    formulation.add_task(wrench_regularization).set_reference()
    params = tasks.acceleration_regularization.model_dump()
    formulation.add_task(AccelerationRegularization(layout, **params)).set_reference()
    torque, acceleration = constraints.torque_limits, constraints.joint_acceleration_limits
    formulation.set_torque_limits(scale=torque.scale if torque.enabled else None)
    formulation.set_joint_acceleration_limits(
        limit=acceleration.max if acceleration.enabled else None
    )
    return WbcQp(
        formulation, com=com, cop=cop, wrench_regularization=wrench_regularization, cone=cone
    )
