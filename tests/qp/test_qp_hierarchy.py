"""solve_hierarchy: strict priorities against closed-form and hand-solved lexicographic optima."""

from __future__ import annotations

import numpy as np
import pytest
import qpsolvers
import scipy.linalg

from wbc.exceptions import InfeasibleProblem, WbcError
from wbc.qp.hierarchy import (
    group_by_priority,
    null_space,
    solve_assembler_hierarchy,
    solve_hierarchy,
)
from wbc.qp.problem import QpAssembler
from wbc.qp.records import Equality, Inequality, Objective
from wbc.qp.solve import solve_qp

SOLVERS = qpsolvers.available_solvers
TOL = {"osqp": 1e-6}
PRECISE = 1e-8


def _weighted_lstsq(objectives: list[Objective]) -> tuple[np.ndarray, np.ndarray]:
    w = np.sqrt(np.concatenate([o.weight for o in objectives]))
    return np.vstack([o.A for o in objectives]) * w[:, None], np.concatenate(
        [o.b for o in objectives]
    ) * w


def _two_level_problem(
    rng: np.random.Generator,
) -> tuple[Equality, list[Objective], list[Objective]]:
    """n = 6, one equality; level 1 has 3 rows of rank 2 that cannot all hold; level 2 is full."""
    n = 6
    eq = Equality("eq", rng.standard_normal((1, n)), rng.standard_normal(1))
    A1 = rng.standard_normal((3, n))
    A1[2] = A1[0] + A1[1]
    b1 = rng.standard_normal(3)
    b1[2] = b1[0] + b1[1] + 2.0  # inconsistent with the rows' dependency: optimum cost > 0
    level1 = [Objective("task", A1, b1, np.array([1.0, 2.0, 0.5]), priority=0)]
    level2 = [
        Objective("posture", rng.standard_normal((4, n)), rng.standard_normal(4), np.ones(4)),
        Objective("reg", np.eye(n)[:2], np.array([3.0, -2.0]), np.array([0.1, 0.3])),
    ]
    return eq, level1, level2


@pytest.mark.parametrize("solver", SOLVERS)
def test_two_levels_match_the_lexicographic_optimum(solver: str, rng: np.random.Generator) -> None:
    eq, level1, level2 = _two_level_problem(rng)
    tol = TOL.get(solver, PRECISE)
    result = solve_hierarchy(6, [level1, level2], [eq], solver=solver)

    # Independent construction: pseudo-inverse and scipy's null space, level by level.
    x_e = np.linalg.pinv(eq.A) @ eq.b
    N_e = scipy.linalg.null_space(eq.A)  # (6, 5)
    A1, b1 = _weighted_lstsq(level1)
    z1 = np.linalg.pinv(A1 @ N_e) @ (b1 - A1 @ x_e)
    x1 = x_e + N_e @ z1
    cost1_opt = 0.5 * float(np.sum((A1 @ x1 - b1) ** 2))
    assert cost1_opt > 0.1  # level 1 cannot be met exactly...
    N_1 = N_e @ scipy.linalg.null_space(A1 @ N_e)
    assert N_1.shape == (6, 3)  # ...and leaves three directions free
    A2, b2 = _weighted_lstsq(level2)
    z2 = np.linalg.lstsq(A2 @ N_1, b2 - A2 @ x1, rcond=None)[0]
    x_ref = x1 + N_1 @ z2

    # (a) level 1 keeps its optimum, (b) level 2 is minimal among level-1 optima.
    assert result.level_costs[0] == pytest.approx(cost1_opt, abs=PRECISE)
    assert result.level_costs[1] == pytest.approx(sum(o.cost(x_ref) for o in level2), abs=tol)
    np.testing.assert_allclose(result.x, x_ref, atol=tol)
    assert result.free_dims == (5, 3)
    assert result.primal_residual <= tol

    # The same hierarchy from an assembler's records (level1 has priority 0, level2 1).
    asm = QpAssembler(6, [*level2, *level1], [eq])
    np.testing.assert_allclose(solve_assembler_hierarchy(asm, solver).x, result.x, atol=tol)

    # (c) the weighted QP of the same objectives is a different compromise.
    weighted = solve_qp(asm.assemble(), solver).x
    assert np.max(np.abs(weighted - result.x)) > 1e-2
    assert sum(o.cost(weighted) for o in level1) > cost1_opt + 1e-3
    assert sum(o.cost(weighted) for o in level2) < result.level_costs[1] - 1e-3


@pytest.mark.parametrize("solver", SOLVERS)
def test_constraints_active_at_any_level_are_kept(solver: str) -> None:
    """n = 3 with x0 <= 1 and x0 + x1 >= 1.5.

    Level 1 wants x0 = 3: the bound stops it at x0 = 1 (cost 2) and leaves x1, x2 free.
    Level 2 wants x = (-5, 0, 0): with x0 held at 1, x1 goes to the inequality, 0.5.
    The weighted compromise instead moves x0 to -1/6 (x1 = 5/3 on the inequality).
    """
    tol = TOL.get(solver, PRECISE)
    level1 = [Objective("reach", np.array([[1.0, 0.0, 0.0]]), np.array([3.0]), np.ones(1))]
    level2 = [Objective("rest", np.eye(3), np.array([-5.0, 0.0, 0.0]), np.ones(3))]
    ineq = Inequality("sum", np.array([[1.0, 1.0, 0.0]]), np.array([1.5]), np.array([np.inf]))
    ub = np.array([1.0, np.inf, np.inf])
    result = solve_hierarchy(3, [level1, level2], [], [ineq], ub=ub, solver=solver)
    np.testing.assert_allclose(result.x, [1.0, 0.5, 0.0], atol=tol)
    assert result.level_costs[0] == pytest.approx(2.0, abs=PRECISE)
    assert result.level_costs[1] == pytest.approx(0.5 * (36.0 + 0.25), abs=tol)

    asm = QpAssembler(3, [*level1, *level2], inequalities=[ineq], ub=ub)
    np.testing.assert_allclose(solve_qp(asm.assemble(), solver).x, [-1 / 6, 5 / 3, 0.0], atol=tol)


def test_implied_level_does_not_consume_freedom() -> None:
    """A level whose rows higher levels already fix keeps its (forced) cost and frees nothing."""
    e0 = np.eye(3)[:1]
    levels = [
        [Objective("x0", e0, np.array([1.0]), np.ones(1))],
        [Objective("2x0", 2.0 * e0, np.array([5.0]), np.ones(1))],
        [Objective("rest", np.eye(3)[1:], np.array([3.0, -4.0]), np.ones(2))],
    ]
    result = solve_hierarchy(3, levels, solver="quadprog")
    assert result.free_dims == (3, 2, 2)
    assert result.levels[1] is not None
    np.testing.assert_allclose(result.x, [1.0, 3.0, -4.0], atol=1e-12)
    assert result.level_costs == pytest.approx((0.0, 4.5, 0.0), abs=1e-12)


def test_no_freedom_left_skips_lower_levels() -> None:
    levels = [
        [Objective("all", np.eye(2), np.array([1.0, 2.0]), np.ones(2))],
        [Objective("late", np.eye(2), np.zeros(2), np.ones(2))],
    ]
    result = solve_hierarchy(2, levels, solver="daqp")
    assert result.free_dims == (2, 0)
    assert result.levels[1] is None
    np.testing.assert_allclose(result.x, [1.0, 2.0], atol=1e-12)


def test_infeasible_and_malformed_hierarchies_raise() -> None:
    level = [Objective("a", np.eye(2), np.zeros(2), np.ones(2))]
    bad_eq = [
        Equality("x0=0", np.array([[1.0, 0.0]]), np.array([0.0])),
        Equality("x0=1", np.array([[1.0, 0.0]]), np.array([1.0])),
    ]
    with pytest.raises(InfeasibleProblem, match="equality rows are inconsistent"):
        solve_hierarchy(2, [level], bad_eq)
    with pytest.raises(InfeasibleProblem):
        solve_hierarchy(2, [level], lb=np.array([1.0, 0.0]), ub=np.array([0.0, 0.0]))
    with pytest.raises(WbcError, match="at least one level"):
        solve_hierarchy(2, [])


def test_group_by_priority_and_null_space() -> None:
    a = Objective.zeros("a", 1, 2, 1.0, priority=2)
    b = Objective.zeros("b", 1, 2, 1.0, priority=0)
    c = Objective.zeros("c", 1, 2, 1.0, priority=2)
    assert group_by_priority([a, b, c]) == [[b], [a, c]]
    M = np.array([[1.0, 1.0, 0.0], [2.0, 2.0, 1e-14]])
    N = null_space(M)  # the 1e-14 is below the relative rank tolerance: rank 1
    assert N.shape == (3, 2)
    np.testing.assert_allclose(N.T @ N, np.eye(2), atol=1e-12)
    np.testing.assert_allclose(M[:1] @ N, 0.0, atol=1e-12)
    assert null_space(M, rank_tol=1e-16).shape == (3, 1)
    assert null_space(np.zeros((2, 3))).shape == (3, 3)
