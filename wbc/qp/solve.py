"""Solve a :class:`~wbc.qp.problem.QpProblem` with any solver qpsolvers knows, and check it.

:func:`solve_qp` converts the fixed-shape problem into qpsolvers' form

.. math::

    \\min_x \\tfrac12 x^T P x + q^T x \\quad\\text{s.t.}\\quad G x \\le h,\\; A x = b,\\;
    lb \\le x \\le ub

in a compact copy: an inequality row with a finite upper side gives :math:`C_i x \\le u_i`, one
with a finite lower side gives :math:`-C_i x \\le -l_i`, a free row (:math:`\\pm\\infty`) is
skipped, and all-zero equality or inequality rows (relaxed rows) are dropped after checking that
they hold (:math:`0 = b_i` needs :math:`b_i = 0`). The :class:`~wbc.qp.problem.QpProblem` itself
keeps its shape. Bounds are passed as ``lb``/``ub`` (infinite entries are free for every
installed solver), or omitted when all are infinite.

The result is not trusted: the primal residual is recomputed on the original problem and a
"solved" answer whose residual exceeds ``primal_tol`` counts as not found.

Every call converts the problem and builds the solver's workspace afresh. A controller solving
a QP of one shape every tick should keep one persistent backend instead
(:func:`wbc.qp.backends.make_backend`: workspaces kept, warm starts, the same :class:`Solution`).

Solver notes (qpsolvers 4.13, measured on the tests' problems and on
``benchmarks/qp_assembly.py``'s):

- ``daqp`` (dual active set): exact to machine precision once the active set is found;
  qpsolvers passes on neither its iteration count nor its exit flag (status is "solved" or
  "failed"); ``primal_tol`` is set to 1e-9 (DAQP's default 1e-6 accepts inequality violations
  up to that).
- ``quadprog`` (Goldfarb–Idnani dual active set): exact to machine precision; needs a positive
  definite H (give :class:`~wbc.qp.problem.QpAssembler` a ``regularization``) and linearly
  independent equality rows: an exactly duplicated row passes, but a dependent stack whose
  right-hand side is off by rounding (1e-13) is reported as "no solution", where daqp, osqp
  and proxqp solve it; ignores ``initvals``.
- ``proxqp`` (alias ``proxsuite``; proximal augmented Lagrangian, dense backend): defaults here
  ``eps_abs=1e-10, eps_rel=0`` (one or two iterations more than 1e-9), which gives primal
  residuals ≲ 1e-10 and x within ~1e-9 on the tests' problems (3e-7 on the benchmark's,
  |x| ≤ 300); the workspace is rebuilt at each call (no persistent warm start, so
  ``initvals`` helps little; :mod:`wbc.qp.backends` keeps one).
- ``osqp`` (ADMM, first order): defaults here ``eps_abs=eps_rel=1e-9``, ``polishing=True``,
  ``max_iter=20000``, ``raise_error=False``. When polishing succeeds the result is exact to
  ~1e-15 (the tests' well-conditioned problems); when it fails (status "solved, polish
  failed", e.g. on the benchmark's whole-body-shaped QP, cond(H) ~ 3e8) the ADMM iterate has
  primal residuals ~2e-10 but x is only within ~2e-5 of the exact solvers' (|x| ≤ 300) along
  weakly penalised directions; with OSQP's own 1e-3 tolerances errors reach 1e-4 … 1e-3. The
  setup (sparse conversion, factorisation) is redone at every call and costs about twice the
  solve. OSQP prints "Polishing not needed" to stdout, even when not verbose, when no
  inequality is active. Infeasibility is detected through its certificates (``eps_prim_inf``).
  Loosening ``eps_abs`` needs a looser ``primal_tol`` too, or a "solved" answer is rejected.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

import numpy as np
import qpsolvers
import scipy.sparse as spa
from qpsolvers.exceptions import ParamError, ProblemError, QPError

from wbc.config.strategies import SOLVER_ALIASES
from wbc.exceptions import InfeasibleProblem, SolverError, WbcError
from wbc.qp.problem import QpProblem
from wbc.qp.proxqp_backend import solve_proxqp

__all__ = [
    "DEFAULT_SETTINGS",
    "SOLVER_ALIASES",
    "Solution",
    "installed_solvers",
    "known_solvers",
    "resolve_solver",
    "solve_qp",
]


#: Default settings per solver (overridden by the caller's keyword arguments).
DEFAULT_SETTINGS: dict[str, dict[str, Any]] = {
    "daqp": {"primal_tol": 1e-9},
    "osqp": {
        "eps_abs": 1e-9,
        "eps_rel": 1e-9,
        "polishing": True,
        # polishing with a small sigma and refinement solved the whole-body QPs exactly where
        # the defaults (sigma 1e-6, 3 refinements) left "polish failed" and 4e-5 off
        "sigma": 1e-8,
        "polish_refine_iter": 10,
        "max_iter": 20000,
        "raise_error": False,
    },
    # ProxQP runs through wbc.qp.proxqp_backend (its PROXQP_SETTINGS apply).
}


#: Solvers that qpsolvers calls without the primal warm start ``initvals``.
_IGNORES_INITVALS = frozenset({"quadprog"})


def _dispatch(
    qp: qpsolvers.Problem, name: str, initvals: np.ndarray | None, kwargs: dict[str, Any]
) -> qpsolvers.Solution:
    """ProxQP through :mod:`wbc.qp.proxqp_backend`; every other solver through qpsolvers."""
    if name == "proxqp" and isinstance(qp.P, np.ndarray):
        return solve_proxqp(qp, initvals, **kwargs)
    return qpsolvers.solve_problem(qp, name, initvals=initvals, **kwargs)


@dataclass(frozen=True)
class Solution:
    """Outcome of one QP solve.

    Attributes:
        x: primal solution (n,); NaN-filled when the solver returned none.
        found: the solver reported success *and* the primal residual is within tolerance.
        status: the solver's status string ("solved", "PROXQP_MAX_ITER_REACHED", ...).
        solver: qpsolvers' name of the solver used.
        iterations: solver iterations, None when the solver does not report them (daqp).
        solve_time: time in the solver call [s].
        build_time: time converting the problem into the solver's form [s].
        primal_residual: largest equality, inequality or bound violation of x on the original
            problem (``inf`` without x).
        dual_residual: :math:`\\lVert H x + g + A^T y + G^T z + z_{box}\\rVert_\\infty`, None when
            the solver gives no multipliers.
        objective: :math:`\\tfrac12 x^T H x + g^T x` (``nan`` without x).
        warm_started: x comes from a solve started at the previous tick's solution (a
            persistent backend of :mod:`wbc.qp.backends`, or ``initvals`` given here).
    """

    x: np.ndarray
    found: bool
    status: str
    solver: str
    iterations: int | None
    solve_time: float
    build_time: float
    primal_residual: float
    dual_residual: float | None
    objective: float
    warm_started: bool = False


def installed_solvers() -> tuple[str, ...]:
    """The solvers qpsolvers can use here."""
    return tuple(str(name) for name in qpsolvers.available_solvers)


def known_solvers() -> tuple[str, ...]:
    """Every solver name qpsolvers knows, installed or not."""
    suffix = "_solve_qp"
    names = [n[: -len(suffix)] for n in qpsolvers.solvers.__all__ if n.endswith(suffix)]
    return tuple(sorted(names))


def resolve_solver(solver: str) -> str:
    """qpsolvers' name of an installed solver.

    Args:
        solver: a qpsolvers name or an alias of :data:`SOLVER_ALIASES`.

    Raises:
        SolverError: unknown name, or known but not installed; the message lists the installed
            solvers.
    """
    name = SOLVER_ALIASES.get(solver, solver)
    if name in qpsolvers.available_solvers:
        return name
    installed = ", ".join(qpsolvers.available_solvers)
    if name in known_solvers():
        raise SolverError(
            f"QP solver {solver!r} is known to qpsolvers but not installed; "
            f"installed solvers are: {installed}"
        )
    raise SolverError(f"unknown QP solver {solver!r}; installed solvers are: {installed}")


def _compact(problem: QpProblem, tol: float) -> tuple[Any, ...]:
    """qpsolvers' (G, h, A, b, lb, ub) from the fixed-shape problem; drops free and zero rows,
    and passes an inequality row with equal sides (l = u) as an equality.

    Uses ndarray methods rather than ``np.*`` wrappers: at these sizes the wrappers' overhead
    (3-5 µs a call) would be most of the cost.

    Raises:
        InfeasibleProblem: crossed bounds, or a zero row that cannot hold.
    """
    p = problem
    zero_eq, zero_in = p.zero_rows()
    reason = p.trivial_infeasibility(tol, zero_eq, zero_in)
    if reason is not None:
        raise InfeasibleProblem(reason)
    A, b = p.A, p.b
    if zero_eq.any():
        keep = ~zero_eq
        A, b = A[keep], b[keep]
    A_out = A if A.shape[0] else None
    b_out = b if A.shape[0] else None

    G_out = h_out = None
    C, l, u = p.C, p.l, p.u  # noqa: E741
    if C.shape[0]:
        has_u = u < np.inf
        has_l = l > -np.inf
        if zero_in.any():
            has_u &= ~zero_in
            has_l &= ~zero_in
        pinned = has_u & (l == u)
        if pinned.any():  # l = u: one equality row, not two inequalities that are both active
            has_u &= ~pinned  # and dependent (quadprog then calls the constraints inconsistent)
            has_l &= ~pinned
            A_rows, b_rows = C[pinned], u[pinned]
            A_out = A_rows if A_out is None else np.vstack([A_out, A_rows])
            b_out = b_rows if b_out is None else np.concatenate([b_out, b_rows])
        idx_u = has_u.nonzero()[0]
        idx_l = has_l.nonzero()[0]
        n_u = idx_u.shape[0]
        m = n_u + idx_l.shape[0]
        if m:
            G_out = np.empty((m, p.n))
            h_out = np.empty(m)
            C.take(idx_u, axis=0, out=G_out[:n_u])
            C.take(idx_l, axis=0, out=G_out[n_u:])
            u.take(idx_u, out=h_out[:n_u])
            l.take(idx_l, out=h_out[n_u:])
            G_out[n_u:] *= -1.0
            h_out[n_u:] *= -1.0

    lb, ub = p.lb, p.ub
    lb_out = lb if (lb > -np.inf).any() else None
    ub_out = ub if (ub < np.inf).any() else None
    return G_out, h_out, A_out, b_out, lb_out, ub_out


def _status_and_iterations(name: str, result: qpsolvers.Solution) -> tuple[str, int | None]:
    """The solver's own status string and iteration count, where qpsolvers passes them on."""
    extras = result.extras or {}
    info = extras.get("info")
    if name == "osqp" and info is not None:
        polish_failed = getattr(info, "status_polish", 0) == -1
        return str(info.status) + (", polish failed" if polish_failed else ""), int(info.iter)
    if name == "proxqp" and info is not None:
        return info.status.name, int(info.iter)
    if name == "quadprog" and "iterations" in extras:
        return "solved", int(np.atleast_1d(extras["iterations"])[0])
    if name == "quadprog" and not result.found:
        # qpsolvers returns "not found" only for quadprog's "no solution" error
        return "no solution (quadprog: constraints inconsistent)", None
    if info is not None and hasattr(info, "iter"):
        return str(getattr(info, "status", "solved" if result.found else "failed")), int(info.iter)
    return ("solved" if result.found else "failed"), None


def solve_qp(
    problem: QpProblem,
    solver: str,
    initvals: np.ndarray | None = None,
    *,
    raise_on_failure: bool = True,
    primal_tol: float = 1e-6,
    **settings: Any,
) -> Solution:
    """Solve :math:`\\min \\tfrac12 x^T H x + g^T x` s.t. the problem's constraints.

    Args:
        problem: the QP (not modified).
        solver: a name in ``qpsolvers.available_solvers`` or an alias ("proxsuite").
        initvals: primal warm start (n,), or None; ignored by quadprog.
        raise_on_failure: raise :class:`~wbc.exceptions.InfeasibleProblem` when no solution is
            found; otherwise return it with ``found=False``.
        primal_tol: largest constraint violation accepted from a "solved" answer [units of the
            constraint rows].
        **settings: solver settings forwarded to qpsolvers, over :data:`DEFAULT_SETTINGS`.

    Returns:
        The :class:`Solution`.

    Raises:
        SolverError: unknown or uninstalled solver, bad settings, or a problem the solver
            cannot take (quadprog with a singular H).
        InfeasibleProblem: the solver found no solution (or one with a residual above
            ``primal_tol``) and ``raise_on_failure`` is set.
    """
    name = resolve_solver(solver)
    t0 = time.perf_counter()
    try:
        G, h, A, b, lb, ub = _compact(problem, primal_tol)
    except InfeasibleProblem as e:
        if raise_on_failure:
            raise
        nan = np.full(problem.n, np.nan)
        return Solution(nan, False, str(e), name, None, 0.0, 0.0, np.inf, None, np.nan)
    P = problem.H
    if name in qpsolvers.sparse_solvers and name not in qpsolvers.dense_solvers:
        P = spa.csc_matrix(P)
        G = spa.csc_matrix(G) if G is not None else None
        A = spa.csc_matrix(A) if A is not None else None
    qp = qpsolvers.Problem(P, problem.g, G, h, A, b, lb, ub)
    build_time = time.perf_counter() - t0
    kwargs = {**DEFAULT_SETTINGS.get(name, {}), **settings}
    try:
        result = _dispatch(qp, name, initvals, kwargs)
    except ProblemError as e:
        hint = "; give the assembler a regularization > 0" if "definite" in str(e) else ""
        raise SolverError(f"{name} cannot take this problem: {e}{hint}") from e
    except (ParamError, TypeError, AttributeError) as e:
        raise SolverError(f"{name}: invalid settings {sorted(kwargs)}: {e}") from e
    except (QPError, ValueError) as e:
        raise SolverError(f"{name} failed: {e}") from e

    warm_started = initvals is not None and name not in _IGNORES_INITVALS
    if initvals is not None and not result.found:
        warm_started = False
        # A warm start far from the new optimum (a contact change) can make ProxQP stop with
        # PRIMAL_INFEASIBLE on a feasible problem (seen in the wrench QP after a touchdown):
        # retry once from a cold start before giving up.
        try:
            result = _dispatch(qp, name, None, kwargs)
        except (ProblemError, ParamError, TypeError, QPError, ValueError, AttributeError) as e:
            raise SolverError(f"{name} failed on the cold retry: {e}") from e
    status, iterations = _status_and_iterations(name, result)
    x = result.x
    has_x = x is not None and x.shape == (problem.n,) and bool(np.all(np.isfinite(x)))
    if has_x:
        primal = problem.primal_residual(x)
        objective = problem.objective(x)
        dual = float(result.dual_residual()) if result.found else np.inf
        dual_residual = dual if np.isfinite(dual) else None
    else:
        x = np.full(problem.n, np.nan)
        primal, objective, dual_residual = np.inf, np.nan, None
    found = bool(result.found) and has_x and primal <= primal_tol
    if result.found and not found:
        status = f"{status}, but primal residual {primal:.3g} > {primal_tol:g}"
    if not found:
        try:
            problem.validate()
        except WbcError as e:
            status = f"{status} ({e})"
    solution = Solution(
        x=x,
        found=found,
        status=status,
        solver=name,
        iterations=iterations,
        solve_time=float(result.solve_time or 0.0),
        build_time=build_time + float(result.build_time or 0.0),
        primal_residual=primal,
        dual_residual=dual_residual,
        objective=objective,
        warm_started=warm_started,
    )
    if not found and raise_on_failure:
        raise InfeasibleProblem(
            f"QP ({problem.n} variables, {problem.n_eq} equality, {problem.n_ineq} inequality "
            f"rows) not solved by {name}: {status}"
        )
    return solution
