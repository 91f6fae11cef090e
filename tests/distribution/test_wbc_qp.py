"""wbc_qp on the controller's real problems: the solution against independent computations.

At perturbed standing states of both robots, in double and single support:

* the floating-base dynamics hold to 1e-8 on the solution, with M, h and the sole Jacobians
  recomputed by separate Pinocchio calls (crba, nonLinearEffects, computeFrameJacobian);
* the stance soles' accelerations are those the contact task asked for (hard equality);
* each stance foot's wrench, rotated into its sole frame, has its COP inside the shrunk sole,
  |f_t| <= μ f_z and f_z >= f_min; the swing foot's wrench is zero; |τ| <= the limits;
* every installed solver reaches the same optimum with the dynamics and constraints met (the
  QP's weights span 1e-6 to 1e4, so weakly weighted directions differ between solvers by up to
  ~1e-5 relative; the objective and the torques agree);
* strict priorities keep the top level at least as well as the weighted QP does.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
import qpsolvers
from qp_states import TickInputs, ground_frame, make_inputs

from wbc.config.strategies import WbcQpConfig
from wbc.distribution.wbc_qp import WbcQp, build_wbc_qp
from wbc.model.description import SOLE_FRAMES

CASES = [(r, s) for r in ("exo12", "talos_legs") for s in (False, True)]
SOLVERS = [s for s in ("daqp", "proxqp", "quadprog", "osqp") if s in qpsolvers.available_solvers]


def _build(inputs: TickInputs, **config: object) -> WbcQp:
    return build_wbc_qp(WbcQpConfig.model_validate(config), inputs.model, inputs.q_ref)


def _solve(inputs: TickInputs, solver: str = "daqp", priority: str = "weighted") -> WbcQp:
    strategy = _build(inputs, solver=solver, priority=priority)
    strategy.compute(inputs.model, inputs.balance, inputs.contacts)
    return strategy


def _independent_dynamics_residual(inputs: TickInputs, x: np.ndarray, strategy: WbcQp) -> float:
    model = inputs.model
    pm = model.model
    data = pm.createData()
    q, v = model.q, model.v
    M = pin.crba(pm, data, q)
    M = np.triu(M) + np.triu(M, 1).T
    h = pin.nonLinearEffects(pm, data, q, v)
    pin.computeJointJacobians(pm, data, q)
    pin.updateFramePlacements(pm, data)
    layout = strategy.layout
    dv, tau = x[layout.slice("dv")], x[layout.slice("tau")]
    generalized = np.zeros(model.nv)
    generalized[model.actuated_v] = tau - model.joint_damping * v[model.actuated_v]
    for i, name in enumerate(SOLE_FRAMES):
        if inputs.contacts.stance[i]:
            J = pin.getFrameJacobian(pm, data, pm.getFrameId(name), pin.LOCAL_WORLD_ALIGNED)
            generalized += J.T @ x[layout.wrench(i)]
    residual = M @ dv + h - generalized
    return float(np.max(np.abs(residual)))


@pytest.mark.parametrize(("robot", "single"), CASES)
def test_solution_satisfies_dynamics_contacts_cones_and_limits(robot: str, single: bool) -> None:
    inputs = make_inputs(robot, single)
    strategy = _solve(inputs)
    x = strategy.formulation.x
    dyn = _independent_dynamics_residual(inputs, x, strategy)
    print(f"{robot} {'single' if single else 'double'} support: dynamics residual {dyn:.2e}")
    assert dyn < 1e-8
    model, layout = inputs.model, strategy.layout
    dv = x[layout.slice("dv")]
    for i, on in enumerate(inputs.contacts.stance):
        w = x[layout.wrench(i)]
        if not on:
            assert np.all(np.abs(w) < 1e-9)
            continue
        contact = strategy.formulation.contacts[i].task
        np.testing.assert_allclose(
            model.J_soles[i] @ dv + model.sole_drifts[i], contact.desired, atol=1e-8
        )
        R = ground_frame(model.sole_placements_world[i].rotation)
        f, m = R.T @ w[:3], R.T @ w[3:]
        hx, hy = model.robot.sole_half_size()
        margin = strategy.cone.cop_margin
        cop = np.array([-m[1] / f[2], m[0] / f[2]])
        assert f[2] >= strategy.cone.f_min - 1e-8
        assert abs(cop[0]) <= hx - margin + 1e-9 and abs(cop[1]) <= hy - margin + 1e-9
        assert np.hypot(f[0], f[1]) <= strategy.cone.mu * f[2] + 1e-8
    tau = x[layout.slice("tau")]
    assert np.all(np.abs(tau) <= model.robot.torque_limits() + 1e-8)
    assert strategy.assembler.check(x).max_violation < 1e-8


@pytest.mark.parametrize("solver", SOLVERS)
@pytest.mark.parametrize(("robot", "single"), CASES)
def test_every_solver_solves_the_controllers_qp(robot: str, single: bool, solver: str) -> None:
    """Same optimum as DAQP, dynamics and constraints met (osqp is first-order: looser)."""
    inputs = make_inputs(robot, single)
    reference = _solve(inputs, "daqp")
    strategy = _solve(inputs, solver)
    x, x_ref = strategy.formulation.x, reference.formulation.x
    problem = strategy.assembler.assemble()
    f, f_ref = problem.objective(x), problem.objective(x_ref)
    gap = abs(f - f_ref) / max(1.0, abs(f_ref))
    dyn = _independent_dynamics_residual(inputs, x, strategy)
    violation = strategy.assembler.check(x).max_violation
    tau = np.max(np.abs(x[strategy.layout.slice("tau")] - x_ref[reference.layout.slice("tau")]))
    print(
        f"{robot} {solver}: objective gap {gap:.1e}, dynamics {dyn:.1e}, constraints "
        f"{violation:.1e}, |Δτ| {tau:.1e} N m"
    )
    loose = solver == "osqp"
    assert gap < (1e-4 if loose else 1e-7)
    assert dyn < (1e-6 if loose else 1e-8)
    assert violation < (1e-6 if loose else 1e-8)
    assert tau < (1.0 if loose else 0.05)


@pytest.mark.parametrize("solver", SOLVERS)
@pytest.mark.parametrize(("robot", "single"), CASES)
def test_strict_priority_keeps_the_top_level(robot: str, single: bool, solver: str) -> None:
    inputs = make_inputs(robot, single)
    weighted = _solve(inputs, "daqp", "weighted")
    strict = _solve(inputs, solver, "strict")
    top = [t.objective for t in strict.formulation.tasks if t.priority == 0]
    x_strict, x_weighted = strict.formulation.x, weighted.formulation.x

    def cost(x: np.ndarray) -> float:
        return sum(o.cost(x) for o in top)

    print(
        f"{robot} {solver}: top-level cost strict {cost(x_strict):.3e}, "
        f"weighted {cost(x_weighted):.3e}"
    )
    assert cost(x_strict) <= cost(x_weighted) + 1e-9
    assert _independent_dynamics_residual(inputs, x_strict, strict) < 1e-8
    assert not np.allclose(x_strict, x_weighted)


@pytest.mark.parametrize("robot", ["exo12", "talos_legs"])
def test_joint_acceleration_limits_bound_the_solution(robot: str) -> None:
    """A tight joint-acceleration bound is met; without torque limits τ may exceed them."""
    inputs = make_inputs(robot, single_support=True)
    free = _build(inputs, solver="daqp")
    free.compute(inputs.model, inputs.balance, inputs.contacts)
    joints = inputs.model.actuated_v
    unbounded = float(np.max(np.abs(free.formulation.x[free.layout.slice("dv")][joints])))
    bound = 0.5 * unbounded
    acceleration_limits = {"enabled": True, "max": bound}
    limited = _build(
        inputs, solver="daqp", constraints={"joint_acceleration_limits": acceleration_limits}
    )
    limited.compute(inputs.model, inputs.balance, inputs.contacts)
    dv = limited.formulation.x[limited.layout.slice("dv")]
    print(f"{robot}: max |v̇_j| {unbounded:.1f} free, {np.max(np.abs(dv[joints])):.1f} bounded")
    assert np.all(np.abs(dv[joints]) <= bound + 1e-8)
    assert _independent_dynamics_residual(inputs, limited.formulation.x, limited) < 1e-8
    no_limits = _build(inputs, solver="daqp", constraints={"torque_limits": {"enabled": False}})
    no_limits.compute(inputs.model, inputs.balance, inputs.contacts)
    assert np.all(np.isinf(no_limits.assembler.lb[no_limits.layout.slice("tau")]))
