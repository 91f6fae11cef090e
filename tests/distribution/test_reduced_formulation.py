"""``formulation: reduced`` (τ eliminated) against the full QP and against the dynamics.

* the reduced QP's torques equal the full QP's to 1e-8 N m (an exact active-set solver on
  both) on perturbed standing states of both robots, in double and single support, with the
  torque limits slack and with several of them active;
* its torques, accelerations and wrenches meet the floating-base dynamics recomputed by
  separate Pinocchio calls (all nv rows, not only the six it keeps), its torques their limits;
* every installed solver solves it, in weighted and strict priority;
* the YAML key reaches the formulation; an unknown form is refused with the allowed ones.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
import qpsolvers
from qp_states import TickInputs, make_inputs

from wbc.config.strategies import WbcQpConfig
from wbc.distribution.formulation import InverseDynamicsFormulation
from wbc.distribution.wbc_qp import WbcQp, build_wbc_qp
from wbc.exceptions import WbcError
from wbc.model.description import SOLE_FRAMES

CASES = [(r, s) for r in ("exo12", "talos_legs") for s in (False, True)]
SOLVERS = [s for s in ("daqp", "proxqp", "quadprog", "osqp") if s in qpsolvers.available_solvers]
EXACT = "daqp" if "daqp" in qpsolvers.available_solvers else "quadprog"


def _strategy(inputs: TickInputs, form: str, solver: str = EXACT, **config: object) -> WbcQp:
    record = WbcQpConfig.model_validate({"solver": solver, "formulation": form, **config})
    return build_wbc_qp(record, inputs.model, inputs.q_ref)


def _dynamics_residual(inputs: TickInputs, strategy: WbcQp) -> float:
    """max |M v̇ + h - Sᵀ(τ - D v) - Σ J_iᵀ w_i| with M, h, J_i from separate Pinocchio calls."""
    model = inputs.model
    pm = model.model
    data = pm.createData()
    q, v = model.q, model.v
    M = pin.crba(pm, data, q)
    M = np.triu(M) + np.triu(M, 1).T
    h = pin.nonLinearEffects(pm, data, q, v)
    pin.computeJointJacobians(pm, data, q)
    pin.updateFramePlacements(pm, data)
    x, layout = strategy.formulation.x, strategy.layout
    generalized = np.zeros(model.nv)
    damping = model.joint_damping * v[model.actuated_v]
    generalized[model.actuated_v] = x[layout.slice("tau")] - damping
    for i, name in enumerate(SOLE_FRAMES):
        if inputs.contacts.stance[i]:
            J = pin.getFrameJacobian(pm, data, pm.getFrameId(name), pin.LOCAL_WORLD_ALIGNED)
            generalized += J.T @ x[layout.wrench(i)]
    return float(np.max(np.abs(M @ x[layout.slice("dv")] + h - generalized)))


@pytest.mark.parametrize("scale", [1.0, 0.3, 0.1])
@pytest.mark.parametrize(("robot", "single"), CASES)
def test_reduced_gives_the_full_torques(robot: str, single: bool, scale: float) -> None:
    inputs = make_inputs(robot, single)
    limits = {"torque_limits": {"enabled": True, "scale": scale}}
    taus = {}
    for form in ("full", "reduced"):
        strategy = _strategy(inputs, form, constraints=limits)
        result = strategy.compute(inputs.model, inputs.balance, inputs.contacts)
        taus[form] = result.tau
        assert _dynamics_residual(inputs, strategy) < 1e-8
    bound = scale * inputs.model.robot.torque_limits()
    active = int(np.count_nonzero(np.abs(taus["full"]) >= bound - 1e-9))
    gap = float(np.max(np.abs(taus["full"] - taus["reduced"])))
    support = "single" if single else "double"
    print(f"{robot} {support} support, limits x{scale}: {active} active, |Δτ| {gap:.1e} N m")
    assert gap < 1e-8
    assert np.all(np.abs(taus["reduced"]) <= bound + 1e-8)
    if scale == 0.1:
        assert active > 0  # the limits shape this optimum


def test_the_reduced_qp_is_smaller() -> None:
    inputs = make_inputs("exo12", single_support=False)
    full = _strategy(inputs, "full").formulation
    reduced = _strategy(inputs, "reduced").formulation
    nj = len(inputs.model.actuated_v)
    p, r = full.assembler.problem, reduced.elimination.problem  # type: ignore[union-attr]
    assert (r.n, r.n_eq, r.n_ineq) == (p.n - nj, p.n_eq - nj, p.n_ineq + nj)
    assert full.elimination is None


@pytest.mark.parametrize("priority", ["weighted", "strict"])
@pytest.mark.parametrize("solver", SOLVERS)
@pytest.mark.parametrize(("robot", "single"), CASES)
def test_every_solver_solves_the_reduced_qp(
    robot: str, single: bool, solver: str, priority: str
) -> None:
    inputs = make_inputs(robot, single)
    args = (inputs.model, inputs.balance, inputs.contacts)
    full = _strategy(inputs, "full", solver, priority=priority)
    reduced = _strategy(inputs, "reduced", solver, priority=priority)
    tau_full = full.compute(*args).tau
    tau_reduced = reduced.compute(*args).tau
    gap = float(np.max(np.abs(tau_full - tau_reduced)))
    dyn = _dynamics_residual(inputs, reduced)
    print(f"{robot} {solver} {priority}: |Δτ| full/reduced {gap:.1e} N m, dynamics {dyn:.1e}")
    # OSQP is first order, and ProxQP runs the strict levels at eps_abs 1e-6 (STRICT_SETTINGS):
    # on QPs whose weakest weights are 1e-5, x is then known to ~0.1 along those directions.
    loose = solver == "osqp" or (solver == "proxqp" and priority == "strict")
    assert dyn < (1e-6 if loose else 1e-8)
    assert gap < (0.5 if loose else 1e-5)
    assert np.all(np.abs(tau_reduced) <= inputs.model.robot.torque_limits() + 1e-6)


def test_the_yaml_key_reaches_the_formulation() -> None:
    inputs = make_inputs("exo12", single_support=False)
    assert _strategy(inputs, "reduced").formulation.form == "reduced"
    assert build_wbc_qp(WbcQpConfig(), inputs.model, inputs.q_ref).formulation.form == "full"
    with pytest.raises(ValueError, match="full"):
        WbcQpConfig.model_validate({"formulation": "small"})
    with pytest.raises(WbcError, match="formulation 'small'; allowed: full, reduced"):
        InverseDynamicsFormulation(
            inputs.model,
            solver=EXACT,
            priority="weighted",
            form="small",  # type: ignore[arg-type]
        )
