"""Persistent backends (wbc.qp.backends) on sequences of per-tick QPs.

Sequences (tests/qp/qp_sequences.py): the ``wbc_qp`` strategy's QPs recorded over 0.3 s of a
closed-loop push in MuJoCo (double support, push, weight shift, swing: relaxed rows), and a
random drifting family whose active set changes 81 times in 300 ticks and whose "foot" rows are
relaxed to zero rows for the middle third.

Oracle: quadprog (Goldfarb–Idnani, called directly on a problem written out here, not through
wbc.qp or qpsolvers), its optimality certified at every tick by the KKT conditions with its own
multipliers (stationarity, feasibility, signs, complementarity). H is definite in both
sequences, so the optimum is unique and every solver must reach it.

Accuracy: the exact active-set solvers (daqp, quadprog) agree to ~1e-10. ProxQP stops on a dual
residual of ``eps_abs``: with the project's 1e-10 its x is off by up to eps_abs / λ_min(H)
(~1e-5 on the recorded QPs, whose smallest weights are 1e-5), so the 1e-6 comparison runs it at
eps_abs = 1e-12 and a separate test checks the default against that bound. OSQP is exact when
its polishing succeeds; on a few recorded ticks it fails (in the warm, cold and solve_qp paths
alike) and x is off along weakly weighted directions while the objective agrees: those ticks are
counted and compared by objective.
"""

from __future__ import annotations

import numpy as np
import pytest
import qpsolvers
import quadprog
from qp_sequences import drifting_sequence, record_closed_loop

from wbc.exceptions import InfeasibleProblem, SolverError
from wbc.qp.backends import PERSISTENT_SOLVERS, QpBackend, make_backend
from wbc.qp.problem import QpAssembler, QpProblem
from wbc.qp.records import Equality, Inequality, Objective
from wbc.qp.solve import Solution, solve_qp

SOLVERS = [s for s in ("daqp", "proxqp", "osqp", "quadprog") if s in qpsolvers.available_solvers]
PERSISTENT = [s for s in SOLVERS if s in PERSISTENT_SOLVERS]
#: Settings for the 1e-6 comparison (ProxQP's default eps_abs 1e-10 bounds x only to ~1e-5).
ACCURATE: dict[str, dict[str, float]] = {"proxqp": {"eps_abs": 1e-12}}
AGREE = 1e-6
#: Largest share of ticks where an OSQP answer (warm, cold or solve_qp) may be rough: its
#: polishing failed, or a cold start did not converge within max_iter.
OSQP_ROUGH_SHARE = 0.05


@pytest.fixture(scope="module", params=["recorded", "drifting"])
def sequence(request: pytest.FixtureRequest) -> list[QpProblem]:
    if request.param == "recorded":
        return record_closed_loop(0.3)
    return drifting_sequence(300)


@pytest.fixture(scope="module")
def references(sequence: list[QpProblem]) -> list[np.ndarray]:
    return [certified_reference(p) for p in sequence]


def certified_reference(p: QpProblem) -> np.ndarray:
    """quadprog's optimum of p, checked against the KKT conditions.

    Written out independently: zero equality rows dropped, a nonzero inequality row with
    equal sides (l = u: the weight shift's cap at f_min) an equality (as two inequalities
    both would be active and linearly dependent, which Goldfarb–Idnani calls inconsistent),
    each finite side of the other nonzero inequality rows and each finite bound one row of
    :math:`M x \\ge c`.
    """
    eq = p.A.any(axis=1)
    rows = p.C.any(axis=1)
    pinned = rows & (p.l == p.u)
    rows &= ~pinned
    up, lo = rows & (p.u < np.inf), rows & (p.l > -np.inf)
    ub, lb = p.ub < np.inf, p.lb > -np.inf
    eye = np.eye(p.n)
    M = np.vstack([p.A[eq], p.C[pinned], -p.C[up], p.C[lo], -eye[ub], eye[lb]])
    c = np.concatenate([p.b[eq], p.u[pinned], -p.u[up], p.l[lo], -p.ub[ub], p.lb[lb]])
    meq = int(eq.sum() + pinned.sum())
    x, _, _, _, lam, _ = quadprog.solve_qp(p.H, -p.g, M.T.copy(), c, meq)
    scale = max(1.0, np.abs(p.H @ x).max(), np.abs(p.g).max())
    slack = M @ x - c
    assert np.abs(p.H @ x + p.g - M.T @ lam).max() <= 1e-9 * scale  # stationarity
    assert np.abs(slack[:meq]).max(initial=0.0) <= 1e-8  # equalities
    assert slack[meq:].min(initial=0.0) >= -1e-8  # inequalities
    assert lam[meq:].min(initial=0.0) >= 0.0  # multiplier signs
    assert np.abs(lam[meq:] * slack[meq:]).max(initial=0.0) <= 1e-8 * scale  # complementarity
    return x


def _rough(solution: Solution) -> bool:
    """Not found, or an OSQP answer whose polishing failed (accurate to ADMM's tolerance only)."""
    return not solution.found or "polish failed" in solution.status


@pytest.mark.filterwarnings("ignore::UserWarning")
@pytest.mark.parametrize("solver", SOLVERS)
def test_warm_start_agrees_with_cold_solves_and_the_reference(
    solver: str, sequence: list[QpProblem], references: list[np.ndarray]
) -> None:
    """At every tick: warm-started == fresh backend (cold) == solve_qp == reference, to 1e-6."""
    settings = ACCURATE.get(solver, {})
    first = sequence[0]
    # Built from an empty problem of the same shape: the workspace is set up at the first solve.
    backend = make_backend(solver, QpProblem.zeros(first.n, first.n_eq, first.n_ineq), **settings)
    worst_cold = worst_ref = worst_old = 0.0
    rough = 0
    for k, (p, x_ref) in enumerate(zip(sequence, references, strict=True)):
        warm = backend.solve(p)
        cold = make_backend(solver, p, **settings).solve(p)
        old = solve_qp(p, solver, raise_on_failure=False, **settings)
        assert warm.found, f"tick {k}: {warm.status}"
        assert warm.warm_started == (k > 0 and solver in PERSISTENT_SOLVERS), k
        assert warm.primal_residual <= 1e-6
        if solver in PERSISTENT_SOLVERS:
            assert warm.dual_residual is not None
        rough += _rough(warm) or _rough(cold) or _rough(old)
        if _rough(warm):  # x is accurate along the well-weighted directions only
            objective_ref = p.objective(x_ref)
            assert abs(warm.objective - objective_ref) <= 1e-6 * max(1.0, abs(objective_ref)), k
            continue
        worst_ref = max(worst_ref, float(np.abs(warm.x - x_ref).max()))
        if not _rough(cold):
            worst_cold = max(worst_cold, float(np.abs(warm.x - cold.x).max()))
        if not _rough(old):
            worst_old = max(worst_old, float(np.abs(warm.x - old.x).max()))
    print(
        f"{solver}: |warm - cold| {worst_cold:.1e}, |warm - solve_qp| {worst_old:.1e}, "
        f"|warm - reference| {worst_ref:.1e}, rough ticks {rough}/{len(sequence)}"
    )
    assert worst_cold <= AGREE
    assert worst_old <= AGREE
    assert worst_ref <= AGREE
    if solver == "osqp":
        assert rough <= OSQP_ROUGH_SHARE * len(sequence)
    else:
        assert rough == 0
    if solver in PERSISTENT_SOLVERS:
        assert backend.solves == len(sequence)


@pytest.mark.skipif("proxqp" not in SOLVERS, reason="ProxQP not installed")
def test_proxqp_default_tolerance_bounds_its_error(
    sequence: list[QpProblem], references: list[np.ndarray]
) -> None:
    """At the project's eps_abs (1e-10) x is within a few eps_abs / λ_min(H) of the optimum."""
    backend = make_backend("proxqp", sequence[0])
    worst = 0.0
    for p, x_ref in zip(sequence, references, strict=True):
        sol = backend.solve(p)
        assert sol.found
        bound = max(1e-9, 10.0 * 1e-10 / np.linalg.eigvalsh(p.H)[0])
        error = float(np.abs(sol.x - x_ref).max())
        assert error <= bound
        worst = max(worst, error / bound)
    print(f"proxqp default: worst error / (10 eps_abs / lambda_min) = {worst:.2f}")


def _tick_problem() -> QpProblem:
    """A recorded-like tick that needs several iterations from a cold start."""
    return drifting_sequence(300)[40]


@pytest.mark.parametrize("solver", SOLVERS)
def test_wrong_solved_answers_are_rejected(solver: str) -> None:
    """A "solved" x with a constraint violation, or feasible but not optimal, is not found."""
    p = _tick_problem()
    backend = make_backend(solver, p)
    good = backend.solve(p)
    assert good.found
    true_attempt = backend._attempt

    def shifted(*args: object) -> object:
        attempt = true_attempt(*args)  # type: ignore[arg-type]
        return attempt._replace(x=attempt.x + 1e-3)

    backend._attempt = shifted  # type: ignore[method-assign]
    sol = backend.solve(p)
    assert not sol.found
    assert "but primal residual" in sol.status
    assert sol.primal_residual > 1e-6
    assert not backend.has_warm_start

    # Feasible but not optimal: the optimum of another cost over the same constraints.
    other = p.copy()
    other.g[:] = 0.0
    x_other = make_backend(solver, other).solve(other).x
    assert p.primal_residual(x_other) <= 1e-9
    if solver in PERSISTENT_SOLVERS:  # the dual residual is recomputed from the multipliers

        def elsewhere(*args: object) -> object:
            return true_attempt(*args)._replace(x=x_other)  # type: ignore[arg-type]

        backend._attempt = elsewhere  # type: ignore[method-assign]
    else:  # the fallback has the residual qpsolvers computed: make it large

        def elsewhere(*args: object) -> object:
            return true_attempt(*args)._replace(x=x_other, dual_residual=1.0)  # type: ignore[arg-type]

        backend._attempt = elsewhere  # type: ignore[method-assign]
    sol = backend.solve(p)
    assert not sol.found
    assert "but dual residual" in sol.status
    backend._attempt = true_attempt  # type: ignore[method-assign]
    assert backend.solve(p).found  # the workspace is still usable


@pytest.mark.filterwarnings("ignore::UserWarning")
@pytest.mark.parametrize("solver", SOLVERS)
def test_infeasible_problems_are_not_found_with_a_clear_status(solver: str) -> None:
    """x0 + x1 = 3 with 0 <= x <= 1: only the solver can tell; then a feasible tick solves."""
    p = QpProblem.zeros(2, 1, 1)
    p.H[:] = np.eye(2)
    p.A[:] = [[1.0, 1.0]]
    p.b[:] = 3.0
    p.C[:] = [[1.0, -1.0]]
    p.lb[:], p.ub[:] = 0.0, 1.0
    backend = make_backend(solver, p)
    feasible = p.copy()
    feasible.b[:] = 1.0
    assert backend.solve(feasible).found
    sol = backend.solve(p)  # warm, then a cold retry
    assert not sol.found
    assert "infeasible" in sol.status.lower() or "no solution" in sol.status.lower()
    assert np.all(np.isnan(sol.x)) or sol.primal_residual > 1e-6
    with pytest.raises(InfeasibleProblem, match=f"not solved by {solver}"):
        backend.solve(p, raise_on_failure=True)
    again = backend.solve(feasible)
    assert again.found and not again.warm_started  # no warm start from a failed tick
    np.testing.assert_allclose(again.x, [0.5, 0.5], atol=1e-8)

    # Trivially infeasible data never reach the solver.
    solves = backend.solves
    crossed = feasible.copy()
    crossed.l[:], crossed.u[:] = 1.0, 0.0
    sol = backend.solve(crossed)
    assert not sol.found
    assert sol.status == "infeasible: inequality rows [0] have l > u"
    relaxed = feasible.copy()
    relaxed.A[:] = 0.0  # a relaxed equality row that cannot hold: 0 = 1
    assert backend.solve(relaxed).status == "infeasible: equality rows [0] read 0 = b with b != 0"
    assert backend.solves == solves
    # the last accepted solution is still there (quadprog takes no warm start)
    assert backend.solve(feasible).warm_started == (solver != "quadprog")


@pytest.mark.parametrize("solver", PERSISTENT)
def test_max_iter_one_stops_at_once(solver: str) -> None:
    """max_iter = 1 on a tick that needs more: not found, the limit named, no hang."""
    p = _tick_problem()
    needed = make_backend(solver, p).solve(p, warm_start=False)
    assert needed.found and needed.iterations is not None and needed.iterations > 1
    backend = make_backend(solver, p, max_iter=1)
    assert "max_iter" in backend.honours
    sol = backend.solve(p)
    assert not sol.found
    status = sol.status.lower()
    assert "max_iter" in status or "maximum iterations" in status or "iteration limit" in status
    if solver in ("osqp", "daqp"):
        assert sol.iterations == 1
    else:  # ProxQP: one outer iteration, a few inner ones
        assert sol.iterations is not None and sol.iterations < needed.iterations + 5


@pytest.mark.parametrize("solver", [s for s in PERSISTENT if s != "proxqp"])
def test_time_limit_is_applied(solver: str, rng: np.random.Generator) -> None:
    """A 1 ns limit on a QP that needs more than 32 iterations (DAQP checks every 32)."""
    n, mi = 40, 120
    p = QpProblem.zeros(n, 0, mi)
    M = rng.standard_normal((n, n))
    p.H[:] = M @ M.T + np.eye(n)
    p.g[:] = 100.0 * rng.standard_normal(n)
    p.C[:] = rng.standard_normal((mi, n))
    p.u[:] = 1.0
    assert make_backend(solver, p).solve(p).iterations > 32
    backend = make_backend(solver, p, time_limit=1e-9, retry_cold=False)
    assert "time_limit" in backend.honours
    sol = backend.solve(p)
    assert not sol.found
    assert "time limit" in sol.status


def test_proxqp_says_it_has_no_time_limit() -> None:
    backend = make_backend("proxqp", _tick_problem(), time_limit=1e-3)
    assert backend.honours == frozenset({"max_iter"})


@pytest.mark.parametrize("solver", SOLVERS)
def test_warm_start_bookkeeping(solver: str) -> None:
    sequence = drifting_sequence(5)
    backend = make_backend(solver, sequence[0])
    uses_warm_start = solver != "quadprog"  # qpsolvers gives quadprog no initvals
    flags = [backend.solve(p).warm_started for p in sequence[:3]]
    assert flags == [False, uses_warm_start, uses_warm_start]
    assert not backend.solve(sequence[3], warm_start=False).warm_started
    backend.reset()
    assert not backend.has_warm_start
    assert not backend.solve(sequence[4]).warm_started


@pytest.mark.filterwarnings("ignore::UserWarning")
def test_osqp_pattern_grows_once_when_relaxed_rows_fill() -> None:
    """First tick in the relaxed phase: the foot's rows join the pattern at refill, once."""
    sequence = drifting_sequence(300)[150:260]  # relaxed until tick 200, filled after
    union = make_backend("osqp", sequence[0])
    dense = make_backend("osqp", sequence[0], sparsity="dense")
    for p in sequence:
        x_ref = certified_reference(p)
        for backend in (union, dense):
            sol = backend.solve(p)
            assert sol.found
            np.testing.assert_allclose(sol.x, x_ref, rtol=0, atol=AGREE)
    assert union.rebuilds == 1
    assert dense.rebuilds == 0


def test_assembler_workflow_of_the_module_docstring() -> None:
    """One backend per strategy, made from the assembler's problem before any assemble."""
    n = 4
    objective = Objective("track", np.eye(n), np.array([1.0, 2.0, -1.0, 0.5]), np.ones(n))
    equality = Equality("sum", np.ones((1, n)), np.array([1.0]))
    inequality = Inequality("cap", np.eye(n)[:2], np.full(2, -np.inf), np.array([0.2, 0.3]))
    asm = QpAssembler(n, [objective], [equality], [inequality])
    backends = {s: make_backend(s, asm.problem) for s in SOLVERS}
    for tick in range(5):
        objective.b[:] = [1.0, 2.0, -1.0, 0.5 + 0.1 * tick]
        p = asm.assemble()
        x_ref = certified_reference(p)
        for solver, backend in backends.items():
            sol = backend.solve(p)
            assert sol.found and sol.solver == solver
            np.testing.assert_allclose(sol.x, x_ref, rtol=0, atol=AGREE)


@pytest.mark.parametrize(("n_eq", "n_ineq"), [(0, 0), (1, 0), (0, 1)])
@pytest.mark.parametrize("solver", SOLVERS)
def test_problems_without_equality_or_inequality_rows(solver: str, n_eq: int, n_ineq: int) -> None:
    p = QpProblem.zeros(3, n_eq, n_ineq)
    p.H[:] = np.eye(3)
    p.g[:] = [-1.0, -2.0, -3.0]
    p.ub[:] = 1.5
    if n_eq:
        p.A[:] = [[1.0, 1.0, 0.0]]
        p.b[:] = 0.5
    if n_ineq:
        p.C[:] = [[0.0, 0.0, 1.0]]
        p.u[:] = 1.0
    backend = make_backend(solver, p)
    for _ in range(2):
        sol = backend.solve(p)
        assert sol.found
        np.testing.assert_allclose(sol.x, certified_reference(p), rtol=0, atol=AGREE)


def test_misuse_is_reported() -> None:
    p = _tick_problem()
    backend = make_backend("daqp", p)
    with pytest.raises(SolverError, match="make one backend per problem shape"):
        backend.solve(QpProblem.zeros(p.n, p.n_eq + 1, p.n_ineq))
    with pytest.raises(SolverError, match=r"ProxQP has no setting 'eps_ab'; its settings are: "):
        make_backend("proxsuite", p, eps_ab=1e-9)
    with pytest.raises(SolverError, match=r"DAQP has no setting 'max_iterations'"):
        make_backend("daqp", p, max_iterations=3)
    with pytest.raises(SolverError, match=r"OSQP has no setting 'polish_it'"):
        make_backend("osqp", p, polish_it=3)
    with pytest.raises(SolverError, match="applies to OSQP only"):
        make_backend("daqp", p, sparsity="dense")
    with pytest.raises(SolverError, match="max_iter must be a positive integer"):
        make_backend("daqp", p, max_iter=0)
    with pytest.raises(SolverError, match="time_limit must be > 0"):
        make_backend("osqp", p, time_limit=-1.0)
    with pytest.raises(SolverError, match="unknown QP solver 'nope'; installed solvers are"):
        make_backend("nope", p)


def test_alias_and_fallback_names() -> None:
    p = _tick_problem()
    backend: QpBackend = make_backend("proxsuite", p)
    assert backend.solver == "proxqp"
    fallback = make_backend("quadprog", p, max_iter=3)
    assert fallback.solver == "quadprog"
    assert fallback.honours == frozenset()  # quadprog has no limit; it terminates
    assert fallback.solve(p).found


@pytest.mark.skipif("proxqp" not in SOLVERS, reason="ProxQP not installed")
def test_proxqp_workspace_calls_are_bounded_without_a_configured_limit() -> None:
    """An infeasible problem (x0 >= 1 and x0 <= -1) that the tight infeasibility thresholds do
    not detect ends at the per-tick iteration cap, not after ProxQP's own 10 000 x 1 500."""
    from wbc.qp.backends import PER_TICK_PROXQP_LIMITS

    p = QpProblem.zeros(3, 0, 2)
    p.H[:] = np.eye(3)
    p.C[0, 0] = p.C[1, 0] = 1.0
    p.l[:] = [1.0, -np.inf]
    p.u[:] = [np.inf, -1.0]
    solution = make_backend("proxqp", p).solve(p)
    assert not solution.found
    assert 0 < solution.iterations <= PER_TICK_PROXQP_LIMITS["max_iter"]
