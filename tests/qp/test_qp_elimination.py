"""Elimination, the assembler's record adoption and the stacked problem's checks.

* a QP with variables defined by equality rows (:math:`A_{R,E} = -I`) has, after
  :class:`~wbc.qp.problem.Elimination`, the optimum of the full QP (solved by quadprog on
  both), for rows that involve the eliminated variables elsewhere too (the general path) and
  with ``free_rows``; misuse is refused;
* the assembler's records become views of its stacks: filled in place they reach the problem,
  a replaced array is adopted again, two assemblers sharing a record stay right;
* a problem from ``QpProblem.zeros`` (rows in one stack) gives the same primal residual, zero
  rows and trivial infeasibility as one built from separate arrays.
"""

from __future__ import annotations

import numpy as np
import pytest

from wbc.exceptions import WbcError
from wbc.qp.problem import Elimination, QpAssembler, QpProblem
from wbc.qp.records import Equality, Inequality, Objective
from wbc.qp.solve import solve_qp

N, M = 9, 3  # variables, eliminated ones (the last M, as τ in the whole-body layout's middle)
E = np.array([3, 4, 5])  # eliminated columns


def _records(
    rng: np.random.Generator, free: bool
) -> tuple[list[Objective], list[Equality], list[Inequality], np.ndarray, np.ndarray]:
    """Objectives, a defining equality (rows 1..3 read -I on E) and other rows, bounds."""
    objectives = [
        Objective("a", rng.standard_normal((4, N)), rng.standard_normal(4), rng.uniform(1, 2, 4)),
        Objective("reg", np.eye(N), np.zeros(N), np.full(N, 1e-2)),
    ]
    defining = np.zeros((4, N))  # row 0: another row; rows 1..3 define x_E
    defining[:, :3] = rng.standard_normal((4, 3))
    defining[:, 6:] = rng.standard_normal((4, 3))
    defining[1:, E] = -np.eye(M)
    if not free:
        defining[0, E] = rng.standard_normal(M)
    other = rng.standard_normal((2, N))
    cone = rng.standard_normal((3, N))
    if free:
        other[:, E] = 0.0
        cone[:, E] = 0.0
    x0 = 0.1 * rng.standard_normal(N)  # feasible by construction; the objectives pull away
    equalities = [
        Equality("defining", defining, defining @ x0),
        Equality("other", other, other @ x0),
    ]
    inequalities = [Inequality("cone", cone, cone @ x0 - 0.05, cone @ x0 + 0.05)]
    lb, ub = np.full(N, -np.inf), np.full(N, np.inf)
    lb[E], ub[E] = x0[E] - 0.02, x0[E] + 0.02  # on eliminated variables: rows of the reduced QP
    lb[0], ub[0] = x0[0] - 0.02, x0[0] + 0.02
    return objectives, equalities, inequalities, lb, ub


@pytest.mark.parametrize("free", [False, True])
@pytest.mark.parametrize("seed", range(5))
def test_elimination_keeps_the_optimum(free: bool, seed: int) -> None:
    rng = np.random.default_rng(seed)
    objectives, equalities, inequalities, lb, ub = _records(rng, free)
    asm = QpAssembler(N, objectives, equalities, inequalities, lb=lb, ub=ub, regularization=1e-9)
    elimination = Elimination(asm, E, np.array([1, 2, 3]), free_rows=free)
    full = asm.assemble()
    x_full = solve_qp(full, "quadprog").x
    z = solve_qp(elimination.assemble(), "quadprog").x
    x = elimination.expand(z)
    np.testing.assert_allclose(x, x_full, atol=1e-9)
    active = np.count_nonzero(np.minimum(x - lb, ub - x) < 1e-9)
    gap = np.abs(x - x_full).max()
    print(f"seed {seed}, free rows {free}: {active} active bounds, |Δx| {gap:.1e}")
    assert asm.check(x).max_violation < 1e-9  # the full problem's rows, eliminated ones too
    reduced = elimination.problem
    assert (reduced.n, reduced.n_eq, reduced.n_ineq) == (N - M, 6 - M, 3 + M)
    T, t = elimination.transform
    np.testing.assert_allclose(T @ z + t, x, atol=1e-14)


def test_elimination_refuses_misuse(rng: np.random.Generator) -> None:
    objectives, equalities, inequalities, lb, ub = _records(rng, free=False)
    asm = QpAssembler(N, objectives, equalities, inequalities, lb=lb, ub=ub)
    with pytest.raises(WbcError, match="distinct equality rows"):
        Elimination(asm, E, np.array([1, 1, 2]))
    with pytest.raises(WbcError, match="do not read -I"):
        Elimination(asm, E, np.array([0, 1, 2])).assemble()
    with pytest.raises(WbcError, match="free_rows, but"):
        Elimination(asm, E, np.array([1, 2, 3]), free_rows=True).assemble()


def test_records_are_views_of_the_stacks(rng: np.random.Generator) -> None:
    obj = Objective("o", rng.standard_normal((2, 3)), rng.standard_normal(2), np.ones(2))
    eq = Equality("e", rng.standard_normal((1, 3)), rng.standard_normal(1))
    ineq = Inequality("i", rng.standard_normal((2, 3)), np.full(2, -1.0), np.full(2, 1.0))
    values = obj.A.copy()
    asm = QpAssembler(3, [obj], [eq], [ineq])
    np.testing.assert_array_equal(obj.A, values)  # the values are kept
    p = asm.assemble()
    eq.A[0, 1] = 7.0  # in place: reaches the stack
    ineq.u[1] = 0.25
    asm.assemble()
    assert p.A[0, 1] == 7.0 and p.u[1] == 0.25
    obj.b = np.array([1.0, 2.0])  # replaced: adopted again
    asm.assemble()
    np.testing.assert_allclose(asm.stacked_objective[1], [1.0, 2.0])
    obj.b[0] = 3.0  # the new array is the record's view now
    asm.assemble()
    np.testing.assert_allclose(asm.stacked_objective[1], [3.0, 2.0])
    other = QpAssembler(3, [obj])  # a second assembler takes the record over ...
    obj.A[:] = 1.0
    H_other = other.assemble().H.copy()
    H = asm.assemble().H  # ... and the first one takes it back, values included
    np.testing.assert_allclose(H, H_other)
    np.testing.assert_allclose(H, np.full((3, 3), 2.0))


def test_shared_rows_are_the_problems_own(rng: np.random.Generator) -> None:
    eq = Equality("e", rng.standard_normal((2, 3)), rng.standard_normal(2))
    ineq = Inequality("i", rng.standard_normal((1, 3)), np.full(1, -1.0), np.full(1, 1.0))
    obj = Objective("o", np.eye(3), np.zeros(3), np.ones(3))
    asm = QpAssembler(3, [obj], [eq], [ineq], shared_rows=True)
    p = asm.assemble()
    assert np.shares_memory(eq.A, p.A) and np.shares_memory(ineq.u, p.u)
    eq.b[1] = 4.0
    assert p.b[1] == 4.0  # no copy needed
    np.testing.assert_array_equal(asm.assemble().C, ineq.C)


def test_stacked_checks_match_the_separate_ones(rng: np.random.Generator) -> None:
    for trial in range(20):
        stacked = QpProblem.zeros(5, 3, 4)
        stacked.A[:] = rng.standard_normal((3, 5))
        stacked.b[:] = rng.standard_normal(3)
        stacked.C[:] = rng.standard_normal((4, 5))
        stacked.l[:] = rng.uniform(-2.0, 0.0, 4)
        stacked.u[:] = rng.uniform(0.0, 2.0, 4)
        stacked.lb[:] = -1.0
        stacked.ub[:] = 1.0
        stacked.u[0] = np.inf
        if trial % 3 == 0:
            stacked.A[1] = 0.0  # a relaxed row
            stacked.C[2] = 0.0
        if trial % 4 == 1:
            stacked.l[3] = 5.0  # crossed sides
        if trial % 5 == 2:
            stacked.lb[2] = 2.0  # crossed bounds
        if trial % 6 == 3:
            stacked.b[1] = 0.5
            stacked.A[1] = 0.0  # 0 = 0.5
        separate = stacked.copy()
        x = rng.standard_normal(5) * 2.0
        assert stacked.primal_residual(x) == pytest.approx(separate.primal_residual(x), abs=1e-14)
        for mine, theirs in zip(stacked.zero_rows(), separate.zero_rows(), strict=True):
            np.testing.assert_array_equal(mine, theirs)
        assert stacked.trivial_infeasibility(1e-6) == separate.trivial_infeasibility(1e-6)
    reassigned = QpProblem.zeros(2, 1, 1)
    reassigned.b = np.array([3.0])  # a field no longer a view: the separate path is used
    assert reassigned.primal_residual(np.zeros(2)) == 3.0
