"""solve_qp: every installed solver against a QP whose optimum is known from its KKT conditions."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import qpsolvers

from wbc.exceptions import InfeasibleProblem, SolverError
from wbc.qp.backends import make_backend
from wbc.qp.problem import QpAssembler, QpProblem
from wbc.qp.records import Equality, Inequality, Objective
from wbc.qp.solve import known_solvers, solve_qp

SOLVERS = [
    *qpsolvers.available_solvers,
    *(["proxsuite"] if "proxqp" in qpsolvers.available_solvers else []),
]
#: Accuracy reached on the KKT problem: exact active-set / tight proximal solvers, and OSQP
#: (ADMM + polishing; documented in wbc.qp.solve).
TOL = {"osqp": 1e-6}
PRECISE = 1e-8


def _known_qp(rng: np.random.Generator) -> tuple[QpAssembler, np.ndarray]:
    """A strictly convex QP with equalities, two-sided inequalities and bounds, optimum x_star.

    x_star, the active set and positive multipliers are drawn first; g then follows from
    stationarity, :math:`H x + g + A^T y + C^T (\\mu_u - \\mu_l) + \\nu_u - \\nu_l = 0`, so x_star
    is the unique optimum (H definite, strict complementarity).
    """
    n, me = 8, 2
    x_star = rng.uniform(-1, 1, n)
    L = np.linalg.cholesky(np.eye(n) + (M := rng.standard_normal((n, n))) @ M.T / n)
    H = L @ L.T
    A = rng.standard_normal((me, n))
    C = rng.standard_normal((6, n))
    y = rng.uniform(-1, 1, me)
    Cx = C @ x_star
    # Row 0 active at u, 1 active at l, 2 inactive two-sided, 3 inactive one-sided,
    # 4 free, 5 active one-sided at l.
    l = Cx + np.array([-1.0, 0.0, -0.7, -np.inf, -np.inf, 0.0])  # noqa: E741
    u = Cx + np.array([0.0, 1.0, 0.6, 0.5, np.inf, np.inf])
    mu = np.array([1.3, -0.8, 0.0, 0.0, 0.0, -0.5])  # μ_u - μ_l per row
    # Variable 0 at its upper bound, 1 at its lower bound, 2 boxed inactive, 3 lower-only.
    lb = np.full(n, -np.inf)
    ub = np.full(n, np.inf)
    ub[0], lb[1] = x_star[0], x_star[1]
    lb[2], ub[2] = x_star[2] - 0.3, x_star[2] + 0.4
    lb[3] = x_star[3] - 0.2
    nu = np.zeros(n)
    nu[0], nu[1] = 0.9, -0.6  # ν_u - ν_l
    g = -(H @ x_star + A.T @ y + C.T @ mu + nu)
    # As records: H = Lᵀ-rows objective split in two, g = -Lᵀᵀ b_o  =>  b_o = -L⁻¹ g.
    A_obj = L.T
    b_obj = -np.linalg.solve(L, g)
    objectives = [
        Objective("first", A_obj[:5], b_obj[:5], np.ones(5)),
        Objective("second", A_obj[5:] / 2.0, b_obj[5:] / 2.0, np.full(n - 5, 4.0)),
    ]
    equalities = [
        Equality("e0", A[:1], A[:1] @ x_star),
        Equality("e1", A[1:], A[1:] @ x_star),
    ]
    inequalities = [Inequality("i0", C[:2], l[:2], u[:2]), Inequality("i1", C[2:], l[2:], u[2:])]
    asm = QpAssembler(n, objectives, equalities, inequalities, lb=lb, ub=ub)
    return asm, x_star


@pytest.mark.parametrize("solver", SOLVERS)
def test_every_solver_finds_the_known_optimum(solver: str, rng: np.random.Generator) -> None:
    asm, x_star = _known_qp(rng)
    p = asm.assemble()
    tol = TOL.get(solver, PRECISE)
    sol = solve_qp(p, solver)
    assert sol.found
    assert sol.solver == ("proxqp" if solver == "proxsuite" else solver)
    np.testing.assert_allclose(sol.x, x_star, rtol=0, atol=tol)
    assert sol.objective == pytest.approx(p.objective(x_star), abs=tol)
    assert sol.primal_residual <= tol
    if sol.solver == "daqp":
        assert sol.iterations is None  # qpsolvers does not pass it on
    else:
        assert sol.iterations is not None and sol.iterations > 0
    if sol.dual_residual is not None:
        assert sol.dual_residual <= 1e3 * tol
    residuals = asm.check(sol.x)
    assert set(residuals.equalities) == {"e0", "e1"}
    assert residuals.max_violation <= tol
    # The solution is not merely feasible: x_star is 0.1 off in a direction that breaks rows.
    assert asm.check(x_star + 0.1).max_violation > 1e-3


@pytest.mark.parametrize("solver", qpsolvers.available_solvers)
def test_warm_start_is_accepted(solver: str, rng: np.random.Generator) -> None:
    asm, x_star = _known_qp(rng)
    sol = solve_qp(asm.assemble(), solver, initvals=x_star + 1e-3)
    np.testing.assert_allclose(sol.x, x_star, atol=TOL.get(solver, PRECISE))
    assert sol.warm_started == (solver != "quadprog")  # qpsolvers gives quadprog no initvals
    assert not solve_qp(asm.assemble(), solver).warm_started


def test_unknown_solver_lists_the_installed_ones() -> None:
    p = QpProblem.zeros(2)
    p.H[:] = np.eye(2)
    with pytest.raises(SolverError) as info:
        solve_qp(p, "no_such_solver")
    message = str(info.value)
    assert "\n" not in message
    assert "unknown QP solver 'no_such_solver'" in message
    for name in qpsolvers.available_solvers:
        assert name in message


def test_known_but_missing_solver_says_so() -> None:
    missing = [s for s in known_solvers() if s not in qpsolvers.available_solvers]
    if not missing:
        pytest.skip("every solver qpsolvers knows is installed")
    p = QpProblem.zeros(2)
    with pytest.raises(
        SolverError, match=f"'{missing[0]}' is known to qpsolvers but not installed"
    ):
        solve_qp(p, missing[0])


@pytest.mark.filterwarnings("ignore::UserWarning")
@pytest.mark.parametrize("solver", qpsolvers.available_solvers)
def test_infeasible_problem_raises(solver: str) -> None:
    """x0 + x1 = 3 with 0 <= x <= 1: only a solver can tell."""
    p = QpProblem.zeros(2, 1, 0)
    p.H[:] = np.eye(2)
    p.A[:] = [[1.0, 1.0]]
    p.b[:] = 3.0
    p.lb[:] = 0.0
    p.ub[:] = 1.0
    with pytest.raises(InfeasibleProblem, match=f"not solved by {solver}"):
        solve_qp(p, solver)
    sol = solve_qp(p, solver, raise_on_failure=False)
    assert not sol.found


def test_crossed_bounds_and_false_zero_rows_are_infeasible() -> None:
    p = QpProblem.zeros(2, 1, 1)
    p.H[:] = np.eye(2)
    p.C[:] = [[1.0, 0.0]]
    p.l[:], p.u[:] = 1.0, 0.0
    with pytest.raises(InfeasibleProblem, match=r"inequality rows \[0\] have l > u"):
        solve_qp(p, "daqp")
    assert not solve_qp(p, "daqp", raise_on_failure=False).found
    p.l[:], p.u[:] = -np.inf, np.inf
    p.b[:] = 1.0  # relaxed row A = 0 with b != 0
    with pytest.raises(InfeasibleProblem, match=r"equality rows \[0\] read 0 = b"):
        solve_qp(p, "daqp")
    p.b[:] = 0.0
    p.lb[1], p.ub[1] = 2.0, -2.0
    with pytest.raises(InfeasibleProblem, match=r"variables \[1\] have lb > ub"):
        solve_qp(p, "daqp")


def test_relaxed_rows_are_dropped_for_every_solver() -> None:
    """Zero and free rows (a relaxed foot) must not upset quadprog's independence requirement."""
    p = QpProblem.zeros(3, 3, 2)
    p.H[:] = np.eye(3)
    p.g[:] = [-1.0, -2.0, -3.0]
    p.A[0] = [1.0, 1.0, 0.0]  # rows 1 and 2 relaxed (0 = 0)
    p.C[0] = [0.0, 0.0, 1.0]
    p.u[0] = 1.0  # row 1 of C stays free
    for solver in qpsolvers.available_solvers:
        sol = solve_qp(p, solver)
        np.testing.assert_allclose(sol.x, [-0.5, 0.5, 1.0], atol=TOL.get(solver, PRECISE))


def test_quadprog_needs_a_definite_hessian() -> None:
    p = QpProblem.zeros(2)
    p.H[0, 0] = 1.0
    with pytest.raises(SolverError, match="regularization"):
        solve_qp(p, "quadprog")


def test_a_row_with_equal_sides_is_passed_as_an_equality() -> None:
    """A recorded wbc_qp QP (exo12 preset, a weight shift: the lifting foot's normal force
    capped at f_min, so that row has l = u = 5 N, and its friction and COP rows active at the
    same vertex; ``tests/qp/data/pinned_f_min_qp.npz``). Written as two inequalities the pinned
    row made quadprog report the constraints inconsistent; passed as one equality it solves.
    Checked against DAQP's persistent backend, which takes the two-sided rows as they are (not
    through solve_qp's conversion), and against the constraints written out here."""
    data = np.load(Path(__file__).parent / "data" / "pinned_f_min_qp.npz")
    p = QpProblem(**{k: data[k] for k in ("H", "g", "A", "b", "C", "l", "u", "lb", "ub")})
    pinned = p.C.any(axis=1) & (p.l == p.u)
    assert pinned.sum() == 1 and p.l[pinned][0] == 5.0
    sol = solve_qp(p, "quadprog")
    assert sol.found, sol.status
    x = sol.x
    Cx = p.C @ x
    assert np.abs(p.A @ x - p.b).max() < 1e-9
    assert (Cx >= p.l - 1e-9).all() and (Cx <= p.u + 1e-9).all()
    assert (x >= p.lb - 1e-9).all() and (x <= p.ub + 1e-9).all()
    native = make_backend("daqp", p).solve(p)
    assert native.found, native.status
    np.testing.assert_allclose(x, native.x, atol=1e-7)
