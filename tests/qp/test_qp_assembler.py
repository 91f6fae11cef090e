"""QpAssembler: H and g against a dense construction, in-place refills, fixed shapes, check()."""

from __future__ import annotations

import numpy as np
import pytest

from wbc.exceptions import WbcError
from wbc.qp.layout import VariableLayout
from wbc.qp.problem import QpAssembler, QpProblem
from wbc.qp.records import Equality, Inequality, Objective
from wbc.qp.solve import solve_qp


def _random_records(
    rng: np.random.Generator, n: int
) -> tuple[list[Objective], list[Equality], list[Inequality]]:
    objectives = [
        Objective("com", rng.standard_normal((3, n)), rng.standard_normal(3), rng.uniform(0, 5, 3)),
        Objective("posture", rng.standard_normal((n, n)), rng.standard_normal(n), np.ones(n), 2),
        Objective("zero_weight", rng.standard_normal((2, n)), rng.standard_normal(2), np.zeros(2)),
    ]
    equalities = [
        Equality("dyn", rng.standard_normal((4, n)), rng.standard_normal(4)),
        Equality("contact", rng.standard_normal((2, n)), rng.standard_normal(2)),
    ]
    l0 = rng.uniform(-2, -1, 5)
    l0[1] = -np.inf
    u1 = rng.uniform(1, 2, 3)
    u1[2] = np.inf
    inequalities = [
        Inequality("cone", rng.standard_normal((5, n)), l0, rng.uniform(1, 2, 5)),
        Inequality("cop", rng.standard_normal((3, n)), rng.uniform(-2, -1, 3), u1),
    ]
    return objectives, equalities, inequalities


def test_assemble_matches_dense_construction(rng: np.random.Generator) -> None:
    n, eps = 7, 1e-6
    objectives, equalities, inequalities = _random_records(rng, n)
    asm = QpAssembler(n, objectives, equalities, inequalities, regularization=eps)
    p = asm.assemble()

    A = np.vstack([o.A for o in objectives])
    W = np.diag(np.concatenate([o.weight for o in objectives]))
    b = np.concatenate([o.b for o in objectives])
    np.testing.assert_allclose(p.H, A.T @ W @ A + eps * np.eye(n), rtol=1e-13, atol=1e-12)
    np.testing.assert_allclose(p.g, -A.T @ W @ b, rtol=1e-13, atol=1e-12)
    np.testing.assert_array_equal(p.A, np.vstack([e.A for e in equalities]))
    np.testing.assert_array_equal(p.b, np.concatenate([e.b for e in equalities]))
    np.testing.assert_array_equal(p.C, np.vstack([i.C for i in inequalities]))
    np.testing.assert_array_equal(p.l, np.concatenate([i.l for i in inequalities]))
    np.testing.assert_array_equal(p.u, np.concatenate([i.u for i in inequalities]))
    assert np.all(np.isneginf(p.lb)) and np.all(np.isposinf(p.ub))

    # ½xᵀHx + gᵀx equals Σ cost up to the constant ½ Σ w b² (and the regularisation).
    x = rng.standard_normal(n)
    total = sum(o.cost(x) for o in objectives) - 0.5 * b @ W @ b + 0.5 * eps * x @ x
    assert p.objective(x) == pytest.approx(total, rel=1e-12)


def test_assemble_refills_in_place(rng: np.random.Generator) -> None:
    n = 5
    objectives, equalities, inequalities = _random_records(rng, n)
    asm = QpAssembler(n, objectives, equalities, inequalities)
    p = asm.assemble()
    arrays = [p.H, p.g, p.A, p.b, p.C, p.l, p.u, p.lb, p.ub]
    H_before = p.H.copy()

    objectives[0].A[:] = rng.standard_normal(objectives[0].A.shape)  # refilled in place
    equalities[1].b = rng.standard_normal(2)  # or replaced by a same-shape array
    assert asm.assemble() is p
    after = [p.H, p.g, p.A, p.b, p.C, p.l, p.u, p.lb, p.ub]
    assert all(a is b for a, b in zip(arrays, after, strict=True))
    assert not np.allclose(p.H, H_before)
    np.testing.assert_array_equal(p.b[4:], equalities[1].b)


def test_bounds_through_the_layout() -> None:
    layout = VariableLayout.inverse_dynamics(nv=6, nj=3, n_feet=2)
    asm = QpAssembler(layout, [Objective.zeros("reg", layout.size, layout.size, 1.0)])
    asm.set_bounds("tau", -np.array([1.0, 2.0, 3.0]), 4.0)
    asm.set_bounds("w1", 0.0, 0.0)
    p = asm.assemble()
    np.testing.assert_array_equal(p.lb[6:9], [-1.0, -2.0, -3.0])
    np.testing.assert_array_equal(p.ub[6:9], 4.0)
    np.testing.assert_array_equal(p.lb[15:21], 0.0)
    assert np.all(np.isneginf(p.lb[:6])) and np.all(np.isneginf(p.lb[9:15]))
    asm.relax_bounds("w1")
    assert np.all(np.isposinf(asm.assemble().ub[15:21]))
    with pytest.raises(WbcError, match="blocks are: dv, tau, w0, w1"):
        asm.set_bounds("w2", 0.0, 0.0)


def test_bad_records_raise(rng: np.random.Generator) -> None:
    with pytest.raises(WbcError, match=r"objective 'bad': matrix has shape \(2, 3\)"):
        QpAssembler(4, [Objective("bad", np.zeros((2, 3)), np.zeros(2), np.ones(2))])
    with pytest.raises(WbcError, match=r"inequality 'bad': vector has shape \(3,\)"):
        QpAssembler(4, inequalities=[Inequality("bad", np.zeros((2, 4)), np.zeros(3), np.ones(2))])
    obj = Objective("w", rng.standard_normal((2, 4)), np.zeros(2), np.ones(2))
    asm = QpAssembler(4, [obj])
    obj.weight[1] = -1.0
    with pytest.raises(WbcError, match="objective 'w' has a negative weight"):
        asm.assemble()


def test_fixed_shapes_across_relaxation() -> None:
    """Relaxing rows changes the solution, never the problem's shapes or arrays."""
    n = 2
    pull = Objective("pull", np.eye(n), np.array([1.0, 1.0]), np.ones(n))
    other = Objective("other", np.eye(n), np.array([-1.0, 3.0]), np.ones(n))
    limit = Inequality("limit", np.array([[1.0, 0.0]]), np.array([-np.inf]), np.array([-0.5]))
    tie = Equality("tie", np.array([[1.0, -1.0]]), np.array([0.0]))
    asm = QpAssembler(n, [pull, other], [tie], [limit], regularization=1e-12)

    def solve() -> np.ndarray:
        return solve_qp(asm.assemble(), "quadprog").x

    shapes = {k: getattr(asm.problem, k).shape for k in ("H", "g", "A", "b", "C", "l", "u")}
    # Unconstrained optimum (0, 2); x0 = x1 makes it (1, 1); x0 <= -0.5 makes it (-0.5, -0.5).
    np.testing.assert_allclose(solve(), [-0.5, -0.5], atol=1e-9)
    limit.relax()
    np.testing.assert_allclose(solve(), [1.0, 1.0], atol=1e-9)
    tie.A[:] = 0.0  # relaxed equality: 0 = 0
    np.testing.assert_allclose(solve(), [0.0, 2.0], atol=1e-9)
    pull.A[:] = 0.0  # zeroed objective
    pull.b[:] = 0.0
    np.testing.assert_allclose(solve(), [-1.0, 3.0], atol=1e-9)
    assert {k: getattr(asm.problem, k).shape for k in shapes} == shapes


def test_check_reports_each_record() -> None:
    n = 3
    eqs = [
        Equality("contact", np.array([[1.0, 0.0, 0.0]]), np.array([1.0])),
        Equality("contact", np.array([[0.0, 1.0, 0.0]]), np.array([0.0])),
    ]
    ineq = Inequality("cone", np.array([[0.0, 0.0, 1.0]]), np.array([0.0]), np.array([0.5]))
    obj = Objective("reg", np.eye(n), np.zeros(n), np.array([1.0, 2.0, 4.0]))
    asm = QpAssembler(n, [obj], eqs, [ineq], lb=np.full(n, -1.0), ub=np.full(n, 1.0))
    asm.assemble()
    res = asm.check(np.array([0.75, -0.25, 1.5]))
    assert res.equalities == pytest.approx({"contact": 0.25, "contact[1]": 0.25})
    assert res.inequalities == pytest.approx({"cone": 1.0})
    assert res.bounds == pytest.approx(0.5)
    assert res.costs == pytest.approx({"reg": 0.5 * (0.75**2 + 2 * 0.25**2 + 4 * 1.5**2)})
    assert res.max_violation == pytest.approx(1.0)
    assert res.worst() == "inequality cone: 1"
    assert asm.check(np.array([1.0, 0.0, 0.25])).max_violation == 0.0


def test_problem_zeros_is_free() -> None:
    p = QpProblem.zeros(3, 1, 2)
    assert (p.n, p.n_eq, p.n_ineq) == (3, 1, 2)
    assert p.primal_residual(np.array([1e6, -1e6, 0.0])) == 0.0
    with pytest.raises(WbcError):
        QpProblem.zeros(0)
