"""Strict task priorities as a sequence of QPs in shrinking null spaces.

Level k minimises its own objectives subject to every constraint *and* to every higher level
keeping its optimum. With :math:`\\bar A_j = \\sqrt{W_j} A_j` the row-scaled matrix of level j,
the cost of level j is strictly convex in :math:`y_j = \\bar A_j x`, so its optimal value
:math:`y_j^*` is unique and the set of level-j optima is exactly the feasible x with
:math:`\\bar A_j x = y_j^*`. Rather than stacking these as equality rows (rank deficient as soon
as two levels share a direction, which breaks quadprog and slows the others), the free set is
parametrised

.. math::

    x = \\bar x_k + N_k z, \\qquad N_{k+1} = N_k \\, \\mathcal N(\\bar A_k N_k), \\qquad
    \\bar x_{k+1} = x_k^*

with :math:`N_0` an orthonormal basis of the null space of the equality stack :math:`E`,
:math:`\\bar x_0` its least-squares solution, and :math:`\\mathcal N(\\cdot)` an orthonormal
null-space basis from an SVD with a relative rank tolerance. Level k solves the reduced QP in z

.. math::

    \\min_z \\tfrac12 \\lVert \\bar A_k N_k z - (\\bar b_k - \\bar A_k \\bar x_k) \\rVert^2
    + \\tfrac{\\varepsilon}{2} \\lVert \\mathcal N(\\bar A_k N_k)^T z \\rVert^2
    \\quad\\text{s.t.}\\quad l - C \\bar x_k \\le C N_k z \\le u - C \\bar x_k,\\;
    lb - \\bar x_k \\le N_k z \\le ub - \\bar x_k

(bounds become inequality rows). No equality rows remain, so every solver, quadprog included,
gets a well-posed problem. Because later levels only move along :math:`N_{k+1}`, which
:math:`\\bar A_k` annihilates, the residuals of every higher level are kept *exactly* (to the
rounding of the null-space basis, ~1e-14 relative), and the inequalities stay constraints at
every level, so those active at a higher level stay satisfied.

The damping :math:`\\tfrac{\\varepsilon}{2} \\lVert \\mathcal N(\\bar A_k N_k)^T z \\rVert^2`
(default ε = 1e-9) acts only on the directions level k does not see, which makes the reduced
Hessian definite and picks, among level k's optima, the one nearest the previous level's
solution (freedom left after the last level is resolved the same way). Without active
inequalities coupling those directions with the ones level k sees, level k's optimum is exact;
with them, its cost may exceed the optimum by O(ε).

Per tick: :func:`solve_assembler_hierarchy` reads an assembler's stacked rows (no re-stacking
of the records; optionally the QP after an :class:`~wbc.qp.problem.Elimination` of variables)
and, given a :class:`HierarchyBackends`, solves each level's reduced QP on a persistent
backend (:func:`~wbc.qp.backends.make_backend`, one per level and reduced shape, warm-started
from the last tick: for an active-set solver the warm start is the set of active constraint
rows, which does not depend on the null-space basis).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from wbc.exceptions import InfeasibleProblem, WbcError
from wbc.qp.backends import QpBackend, QpsolversBackend, make_backend
from wbc.qp.layout import VariableLayout
from wbc.qp.problem import Elimination, QpAssembler, QpProblem
from wbc.qp.records import Equality, Inequality, Objective
from wbc.qp.solve import Solution, resolve_solver, solve_qp

__all__ = [
    "HierarchyBackends",
    "HierarchySolution",
    "group_by_priority",
    "null_space",
    "solve_assembler_hierarchy",
    "solve_hierarchy",
]


@dataclass(frozen=True)
class HierarchySolution:
    """Outcome of a strict-priority solve.

    Attributes:
        x: solution (n,).
        level_costs: :math:`\\sum \\tfrac12 w r^2` of each level at x.
        levels: the reduced QP's :class:`~wbc.qp.solve.Solution` per level, None for a level
            that had no freedom left (or no rows).
        free_dims: dimension of the free space each level optimised over.
        solver: qpsolvers' name of the solver used.
        solve_time: total time in the solver calls [s].
        primal_residual: largest equality, inequality or bound violation of x.
    """

    x: np.ndarray
    level_costs: tuple[float, ...]
    levels: tuple[Solution | None, ...]
    free_dims: tuple[int, ...]
    solver: str
    solve_time: float
    primal_residual: float


class HierarchyBackends:
    """Persistent solver backends for the levels' reduced QPs, one per (level, shape).

    A level's reduced QP has :math:`r` variables (the free dimension left by the levels above,
    which changes with the contact phase) and the constraint rows plus the variable bounds as
    inequality rows; each (level, r, rows) gets its own :class:`~wbc.qp.backends.QpBackend`,
    created at its first use and warm-started from then on.

    Args:
        solver: a qpsolvers name or alias.
        max_iter: iteration limit per solver call (None: the solver's own).
        time_limit: time limit per solver call [s] (None: the solver's own).
        accept_dual_tol: largest relative dual residual accepted [-].
        **settings: the solver's own settings (e.g. ProxQP's ``eps_abs``).
    """

    def __init__(
        self,
        solver: str,
        *,
        max_iter: int | None = None,
        time_limit: float | None = None,
        accept_dual_tol: float = 1e-6,
        **settings: Any,
    ) -> None:
        self.solver = resolve_solver(solver)
        self.max_iter = max_iter
        self.time_limit = time_limit
        self.accept_dual_tol = accept_dual_tol
        self.settings = dict(settings)
        #: Whether the levels start from the last tick's solution. Not for ProxQP: its warm
        #: start is a primal point, in a null-space basis that changes from tick to tick (an
        #: active-set solver's warm start is the active rows, which do not depend on it).
        self.warm_start = self.solver != "proxqp"
        self._workspaces: dict[tuple[int, int, int], tuple[QpProblem, QpBackend]] = {}

    def workspace(
        self, level: int, n: int, n_ineq: int, primal_tol: float
    ) -> tuple[QpProblem, QpBackend]:
        """The reduced problem's arrays and its backend for (level, n, n_ineq), made once."""
        key = (level, n, n_ineq)
        entry = self._workspaces.get(key)
        if entry is None:
            problem = QpProblem.zeros(n, 0, n_ineq)
            common: dict[str, Any] = {
                "max_iter": self.max_iter,
                "time_limit": self.time_limit,
                "accept_primal_tol": primal_tol,
                "accept_dual_tol": self.accept_dual_tol,
            }
            if self.solver == "proxqp":
                # A level's QP has no variable bounds (they are rows). ProxQP's persistent
                # workspace (wbc.qp.backends) is made with box constraints, which on bound-free
                # QPs slowed its warm-started solves by 20x and, on some ticks, to 1e5
                # iterations (80 ms); until it leaves the box out, the stateless backend (a
                # fresh workspace per tick) is used, cold (see warm_start).
                settings = dict(self.settings)
                if self.max_iter is not None:
                    settings["max_iter"] = self.max_iter
                backend: QpBackend = QpsolversBackend(
                    "proxqp", problem, settings=settings, **common
                )
            else:
                backend = make_backend(self.solver, problem, **common, **self.settings)
            backend.level = level  # for a QpRecorder (wbc.qp.recording)
            entry = (problem, backend)
            self._workspaces[key] = entry
        return entry

    @property
    def backends(self) -> list[QpBackend]:
        """Every backend made so far."""
        return [backend for _, backend in self._workspaces.values()]

    def reset(self) -> None:
        """Forget every warm start: the next solve of each level starts cold."""
        for backend in self.backends:
            backend.reset()


def group_by_priority(objectives: Sequence[Objective]) -> list[list[Objective]]:
    """Objectives grouped by their ``priority`` field, most important (lowest) first."""
    levels: dict[int, list[Objective]] = {}
    for obj in objectives:
        levels.setdefault(obj.priority, []).append(obj)
    return [levels[k] for k in sorted(levels)]


def null_space(M: np.ndarray, rank_tol: float = 1e-9, scale: float | None = None) -> np.ndarray:
    """Orthonormal basis of the null space of M (m, r), shape (r, r - rank).

    A singular value counts towards the rank when it exceeds ``rank_tol * scale``.

    Args:
        M: (m, r).
        rank_tol: relative rank tolerance [-].
        scale: reference magnitude, default the largest singular value of M. Pass the norm of
            the unprojected matrix so that rows implied by higher levels (projected to ~1e-16)
            do not count.
    """
    r = M.shape[1]
    if M.shape[0] == 0 or r == 0:
        return np.eye(r)
    _, s, Vt = np.linalg.svd(M, full_matrices=True)
    ref = s[0] if scale is None else scale
    rank = int(np.count_nonzero(s > rank_tol * ref)) if ref > 0.0 else 0
    return Vt[rank:].T.copy()


def _stack_level(objectives: Sequence[Objective], n: int) -> tuple[np.ndarray, np.ndarray]:
    """:math:`\\bar A = [\\sqrt{W_j} A_j]`, :math:`\\bar b = [\\sqrt{W_j} b_j]` of one level."""
    if not objectives:
        return np.zeros((0, n)), np.zeros(0)
    for obj in objectives:
        if obj.A.shape[1] != n or obj.b.shape != (obj.rows,) or obj.weight.shape != (obj.rows,):
            raise WbcError(f"objective {obj.name!r} does not match {n} variables")
        if np.any(obj.weight < 0.0):
            raise WbcError(f"objective {obj.name!r} has a negative weight")
    sqrt_w = np.sqrt(np.concatenate([o.weight for o in objectives]))
    A = np.vstack([o.A for o in objectives]) * sqrt_w[:, None]
    b = np.concatenate([o.b for o in objectives]) * sqrt_w
    return A, b


def solve_hierarchy(
    layout: VariableLayout | int,
    levels: Sequence[Sequence[Objective]],
    equalities: Sequence[Equality] = (),
    inequalities: Sequence[Inequality] = (),
    lb: np.ndarray | None = None,
    ub: np.ndarray | None = None,
    solver: str = "daqp",
    *,
    regularization: float = 1e-9,
    rank_tol: float = 1e-9,
    primal_tol: float = 1e-6,
    backends: HierarchyBackends | None = None,
    **settings: Any,
) -> HierarchySolution:
    """Solve objectives in strict priority order (``levels[0]`` most important).

    Args:
        layout: the decision vector's layout (or its size n).
        levels: objectives per level; a level's objectives are summed with their weights
            (``Objective.priority`` is ignored here; see :func:`group_by_priority`).
        equalities: hard :math:`A x = b`, kept at every level.
        inequalities: hard :math:`l \\le C x \\le u`, kept at every level.
        lb: variable lower bound (n,) or None.
        ub: variable upper bound (n,) or None.
        solver: any name :func:`~wbc.qp.solve.solve_qp` accepts.
        regularization: damping ε of each reduced QP along the directions its level does not
            see [cost units / x²], > 0.
        rank_tol: relative rank tolerance of the null-space bases [-].
        primal_tol: accepted constraint violation [units of the rows].
        backends: persistent backends for the levels' QPs (their solver and settings are used:
            ``solver`` and ``settings`` are then ignored), or None: one
            :func:`~wbc.qp.solve.solve_qp` call per level.
        **settings: forwarded to the solver.

    Returns:
        The :class:`HierarchySolution`.

    Raises:
        InfeasibleProblem: inconsistent equalities, or a level's QP has no solution.
        SolverError: unknown solver or solver failure.
        WbcError: malformed records or no level.
    """
    n = layout.size if isinstance(layout, VariableLayout) else int(layout)
    if not levels:
        raise WbcError("solve_hierarchy needs at least one level of objectives")
    stacked = [_stack_level(objectives, n) for objectives in levels]
    E = np.vstack([eq.A for eq in equalities]) if equalities else np.zeros((0, n))  # (me, n)
    e = np.concatenate([eq.b for eq in equalities]) if equalities else np.zeros(0)
    C = np.vstack([i.C for i in inequalities]) if inequalities else np.zeros((0, n))
    l = np.concatenate([i.l for i in inequalities]) if inequalities else np.zeros(0)  # noqa: E741
    u = np.concatenate([i.u for i in inequalities]) if inequalities else np.zeros(0)
    return _solve_levels(
        n,
        stacked,
        E,
        e,
        C,
        l,
        u,
        np.full(n, -np.inf) if lb is None else lb,
        np.full(n, np.inf) if ub is None else ub,
        solver,
        regularization=regularization,
        rank_tol=rank_tol,
        primal_tol=primal_tol,
        backends=backends,
        settings=settings,
    )


def _solve_levels(
    n: int,
    levels: Sequence[tuple[np.ndarray, np.ndarray]],
    E: np.ndarray,
    e: np.ndarray,
    C: np.ndarray,
    l: np.ndarray,  # noqa: E741
    u: np.ndarray,
    lb: np.ndarray,
    ub: np.ndarray,
    solver: str,
    *,
    regularization: float,
    rank_tol: float,
    primal_tol: float,
    backends: HierarchyBackends | None,
    settings: dict[str, Any],
) -> HierarchySolution:
    """The hierarchy on stacked arrays: per level :math:`(\\bar A_k, \\bar b_k)`, the equality
    stack (E, e), the inequality stack (C, l, u) and the bounds (see the module docstring)."""
    name = backends.solver if backends is not None else resolve_solver(solver)
    if not levels:
        raise WbcError("solve_hierarchy needs at least one level of objectives")
    if regularization <= 0.0:
        raise WbcError(f"regularization must be > 0, got {regularization}")

    # Equalities: x = x_bar + N z spans every solution of E x = e.
    if E.shape[0]:
        x_bar = np.linalg.lstsq(E, e, rcond=None)[0]
        gap = float(np.max(np.abs(E @ x_bar - e)))
        if gap > primal_tol:
            raise InfeasibleProblem(f"the equality rows are inconsistent (residual {gap:.3g})")
        N = null_space(E, rank_tol, np.linalg.norm(E))
    else:
        x_bar, N = np.zeros(n), np.eye(n)

    # Inequalities and bounds as one two-sided stack [C; I].
    C_full = np.vstack([C, np.eye(n)])  # (mi + n, n)
    l_full = np.concatenate([l, lb])
    u_full = np.concatenate([u, ub])
    if C_full.shape != (l_full.size, n) or u_full.shape != l_full.shape:
        raise WbcError("inequality or bound shapes do not match the number of variables")
    C_norms = np.linalg.norm(C_full, axis=1)
    m_in = C_full.shape[0]

    solutions: list[Solution | None] = []
    free_dims: list[int] = []
    solve_time = 0.0
    for k, (A_bar, b_bar) in enumerate(levels):
        r = N.shape[1]
        free_dims.append(r)
        if r == 0 or A_bar.shape[0] == 0:
            solutions.append(None)
            continue
        M = A_bar @ N  # (m_k, r)
        N_M = null_space(M, rank_tol, np.linalg.norm(A_bar))  # (r, r - rank)
        if backends is None:
            reduced, backend = QpProblem.zeros(r, 0, m_in), None
        else:
            reduced, backend = backends.workspace(k, r, m_in, primal_tol)
        np.dot(M.T, M, out=reduced.H)
        reduced.H += regularization * (N_M @ N_M.T)  # damp only what level k does not see
        np.dot(M.T, b_bar - A_bar @ x_bar, out=reduced.g)
        np.negative(reduced.g, out=reduced.g)
        CN = C_full @ N  # (mi + n, r)
        # Rows the free space no longer moves: make them exactly zero, so that the solve checks
        # l <= C x_bar <= u to tolerance instead of handing a solver a ~1e-17 row.
        tiny = np.linalg.norm(CN, axis=1) <= rank_tol * C_norms
        CN[tiny] = 0.0
        reduced.C[:] = CN
        Cx = C_full @ x_bar
        np.subtract(l_full, Cx, out=reduced.l)
        np.subtract(u_full, Cx, out=reduced.u)
        if backend is None:
            sol = solve_qp(reduced, name, primal_tol=primal_tol, **settings)
        else:
            warm = backends is not None and backends.warm_start
            sol = backend.solve(reduced, warm_start=warm, raise_on_failure=True)
        solutions.append(sol)
        solve_time += sol.solve_time
        x_bar = x_bar + N @ sol.x
        N = N @ N_M

    x = x_bar
    residual = max(
        float(np.max(np.abs(E @ x - e), initial=0.0)),
        float(np.max(l_full - C_full @ x, initial=0.0)),
        float(np.max(C_full @ x - u_full, initial=0.0)),
    )
    if residual > primal_tol:
        raise InfeasibleProblem(
            f"strict hierarchy ({len(levels)} levels, {name}) ends with a constraint violation "
            f"of {residual:.3g} > {primal_tol:g}"
        )
    costs = []
    for A_bar, b_bar in levels:
        r_k = A_bar @ x - b_bar
        costs.append(0.5 * float(r_k @ r_k))
    return HierarchySolution(
        x=x,
        level_costs=tuple(costs),
        levels=tuple(solutions),
        free_dims=tuple(free_dims),
        solver=name,
        solve_time=solve_time,
        primal_residual=residual,
    )


def solve_assembler_hierarchy(
    assembler: QpAssembler,
    solver: str = "daqp",
    *,
    elimination: Elimination | None = None,
    backends: HierarchyBackends | None = None,
    **options: Any,
) -> HierarchySolution:
    """:func:`solve_hierarchy` on an assembler's records, levels from ``Objective.priority``.

    Reads the assembler's stacked rows (:meth:`~wbc.qp.problem.QpAssembler.refresh`: the
    objectives grouped by :meth:`~wbc.qp.problem.QpAssembler.priority_levels`, its equalities,
    inequalities and current bounds :attr:`~wbc.qp.problem.QpAssembler.lb` /
    :attr:`~wbc.qp.problem.QpAssembler.ub`); the assembler's own ``regularization`` is not used.

    Args:
        assembler: the weighted QP's assembler.
        solver: any name :func:`~wbc.qp.solve.solve_qp` accepts.
        elimination: solve the levels on the QP after this elimination of variables (built on
            ``assembler``); the returned x is then the full one, the level costs and residuals
            those of the reduced QPs (the same costs).
        backends: persistent backends for the levels' QPs (see :func:`solve_hierarchy`).
        **options: keyword arguments of :func:`solve_hierarchy` (``regularization``, ...).
    """
    regularization = options.pop("regularization", 1e-9)
    rank_tol = options.pop("rank_tol", 1e-9)
    primal_tol = options.pop("primal_tol", 1e-6)
    if elimination is None:
        assembler.refresh(constraints=False)
        A_bar, b_bar = assembler.stacked_objective
        levels = [(A_bar[rows], b_bar[rows]) for _, rows in assembler.priority_levels()]
        E, e, C, l, u = assembler.stacked_constraints  # noqa: E741
        lb, ub = assembler.lb, assembler.ub
    else:
        if elimination.assembler is not assembler:
            raise WbcError("the elimination was built on another assembler")
        p = elimination.assemble()
        A_bar, b_bar = assembler.stacked_objective
        T, t = elimination.transform
        levels = []
        for _, rows in assembler.priority_levels():
            A_k = A_bar[rows]
            levels.append((A_k @ T, b_bar[rows] - A_k @ t))
        E, e, C, l, u, lb, ub = p.A, p.b, p.C, p.l, p.u, p.lb, p.ub  # noqa: E741
    result = _solve_levels(
        E.shape[1],
        levels,
        E,
        e,
        C,
        l,
        u,
        lb,
        ub,
        solver,
        regularization=regularization,
        rank_tol=rank_tol,
        primal_tol=primal_tol,
        backends=backends,
        settings=options,
    )
    if elimination is None:
        return result
    return replace(result, x=elimination.expand(result.x))
