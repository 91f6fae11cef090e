"""Persistent QP solver backends: one workspace per (solver, problem shape), warm-started.

A controller that solves a QP of fixed shape every tick (the shape a
:class:`~wbc.qp.problem.QpAssembler` keeps across contact phases by relaxing rows instead of
removing them) creates **one backend once** and calls it each tick; the result is the same
:class:`~wbc.qp.solve.Solution` record :func:`~wbc.qp.solve.solve_qp` returns::

    import numpy as np

    from wbc.exceptions import InfeasibleProblem
    from wbc.qp import QpAssembler, make_backend


    class MyStrategy:
        def __init__(self, assembler: QpAssembler, solver: str = "daqp") -> None:
            self.assembler = assembler
            # The shape comes from the problem; its values may still be unset: the solver's
            # workspace is set up at the first solve.
            self.backend = make_backend(solver, assembler.problem, max_iter=200, time_limit=5e-4)

        def compute(self) -> np.ndarray:
            solution = self.backend.solve(self.assembler.assemble())  # warm start by default
            if not solution.found:  # solve() does not raise: the caller's failure policy decides
                raise InfeasibleProblem(solution.status)  # or hold the last torques, safe mode...
            return solution.x

What each backend keeps between ticks:

- ``proxqp``: a ``proxsuite.proxqp.dense.QP(n, n_eq, n_in, box_constraints=True)``, ``init`` at
  the first solve, then ``update`` (every array) and ``solve`` from the previous result
  (``InitialGuess.WARM_START_WITH_PREVIOUS_RESULT``), with the project's tolerances and
  infeasibility thresholds (:data:`~wbc.qp.proxqp_backend.PROXQP_SETTINGS`). ProxQP 0.8 takes
  ``±inf`` sides and bounds (checked: the same iterates as with ``±1e20``).
- ``osqp``: an ``osqp.OSQP`` set up once on the constraint stack :math:`[A; C; I]` (equalities
  as :math:`b \\le A x \\le b`, the identity carrying the variable bounds) with a **fixed sparsity
  pattern**, then ``update(q, l, u, Px, Ax)`` (values only) and ``warm_start(x, y)`` from the last
  accepted solution, with :data:`~wbc.qp.solve.DEFAULT_SETTINGS` ``["osqp"]``. The pattern is
  the structural nonzeros: an entry once nonzero stays in it, zero or not at later ticks.
  ``sparsity="union"`` (default) starts from the first problem's nonzeros (plus the diagonal of
  H) and, on a tick with a nonzero outside it, sets OSQP up again on the union (counted in
  :attr:`OsqpBackend.rebuilds`; e.g. at a first touchdown, when a foot's rows relaxed at the
  first tick are filled); ``sparsity="dense"`` takes every entry of the upper triangle of H and
  of :math:`[A; C]` and never rebuilds, at the price of a dense factorisation.
- ``daqp``: DAQP's own call ``daqp.solve(H, f, [C; A], bupper, blower, sense)`` (DAQP's simple
  bounds for :math:`lb \\le x \\le ub`, sense 5 for the equality rows) on the rows of the
  problem's own stack (a :meth:`~wbc.qp.problem.QpProblem.zeros` problem keeps them in DAQP's
  order: no copy) and on sides and flags allocated once; the warm start is the working set of
  the last accepted solution (the constraints with a nonzero multiplier, at their upper or
  lower side), passed as DAQP's sense flags. DAQP refactors H at every call, which it must
  since H changes each tick; its ``Model`` workspace was slower here (:class:`DaqpBackend`).
  Infinite sides are passed as ``±1e30`` (DAQP's infinity).
- any other installed qpsolvers name (``quadprog``, ...): stateless, through
  :func:`~wbc.qp.solve.solve_qp` with the last solution as ``initvals`` (ignored by quadprog).

Bounds on a tick's work (``make_backend(max_iter=..., time_limit=...)``):

============  =======================================  ======================================
solver        ``max_iter``                             ``time_limit`` [s]
============  =======================================  ======================================
``proxqp``    yes: ProxQP's outer (proximal)           **no**: ProxQP 0.8 has no time limit;
              iterations; each runs at most            bound it with ``max_iter`` (and the
              ``max_iter_in`` (1500) inner steps       ``max_iter_in`` setting)
``osqp``      yes: ADMM iterations                     yes: OSQP's ``time_limit``, checked
                                                       during the iterations
``daqp``      yes: DAQP's ``iter_limit`` (active-set   yes: DAQP's ``time_limit``, checked
              changes)                                 every 32 iterations (measured), so a
                                                       call overshoots by up to 32 of them
others        no (quadprog has none; it terminates)    no
============  =======================================  ======================================

:attr:`QpBackend.honours` lists them per backend. Without ``max_iter`` the solvers' own limits
apply (ProxQP 10000, OSQP 20000 here, DAQP 10000).

Acceptance, the same for every backend (qpbenchmark's rule: "solved" *and* residuals):

1. before any solver runs, :meth:`~wbc.qp.problem.QpProblem.screen` (its
   :meth:`~wbc.qp.problem.QpProblem.trivial_infeasibility`: crossed sides or bounds, a relaxed
   zero row that cannot hold) gives ``found=False`` with the reason;
2. a solution is found only when the solver reports success, x is finite, the primal residual
   recomputed on the problem is at most ``accept_primal_tol`` (absolute, like ``solve_qp``'s
   ``primal_tol``) and, where the solver returns multipliers (all but some fallbacks), the dual
   residual :math:`\\lVert H x + g + A^T y + C^T z + z_{box} \\rVert_\\infty` is at most
   ``accept_dual_tol`` :math:`\\cdot \\max(1, \\lVert H x \\rVert_\\infty,
   \\lVert g \\rVert_\\infty)` (relative, so that it does not depend on the cost's units).
   The residuals are computed on work arrays allocated once: a few NumPy calls a solve.

Relaxed rows: an all-zero row that holds is handed to the solver as a free row (infinite sides,
and no equality flag for DAQP), so that it can never enter a working set, e.g. through a warm
start from a tick where that row was active; its multiplier comes back 0.
Warm starts come only from an accepted solution; when a warm-started solve is not accepted, the
backend retries once from a cold start (``retry_cold``), as ``solve_qp`` does: a warm start far
from the new optimum (a contact change) can make ProxQP stop with ``PRIMAL_INFEASIBLE`` on a
feasible problem.
"""

from __future__ import annotations

import inspect
import math
import time
from abc import ABC, abstractmethod
from collections.abc import Mapping
from dataclasses import replace
from typing import Any, Literal, NamedTuple

import daqp
import numpy as np
import osqp
import proxsuite
import scipy.sparse as spa

from wbc.exceptions import InfeasibleProblem, SolverError
from wbc.qp import recording
from wbc.qp.problem import QpProblem
from wbc.qp.proxqp_backend import PROXQP_SETTINGS
from wbc.qp.solve import _IGNORES_INITVALS, DEFAULT_SETTINGS, Solution, resolve_solver, solve_qp

__all__ = [
    "PERSISTENT_SOLVERS",
    "DaqpBackend",
    "OsqpBackend",
    "ProxqpBackend",
    "QpBackend",
    "QpsolversBackend",
    "make_backend",
]

#: Solvers with their own backend here (workspace or arrays kept, warm start); any other
#: installed solver gets the stateless fallback.
PERSISTENT_SOLVERS = ("daqp", "osqp", "proxqp")

_DAQP_INF = 1e30  # DAQP's infinity
_DAQP_EQUALITY = 5  # sense flags: ACTIVE (1) | IMMUTABLE (4)
_DAQP_ACTIVE, _DAQP_LOWER = 1, 2
_DAQP_EXIT = {
    2: "soft optimal",
    1: "solved",
    -1: "primal infeasible",
    -2: "cycling",
    -3: "unbounded",
    -4: "iteration limit reached",
    -5: "nonconvex (H not positive definite)",
    -6: "overdetermined initial working set",
    -7: "time limit reached",
    -8: "unsupported problem",
}
_OSQP_EXTRA_SETTINGS = frozenset({"rho", "solver_type", "cg_preconditioner"})


class _Attempt(NamedTuple):
    """One solver call's raw outcome, before the residual checks.

    Multipliers follow :math:`H x + g + A^T y + C^T z + z_{box} = 0` at the optimum; when the
    solver gives none, ``dual_residual`` may carry the residual computed elsewhere.
    """

    x: np.ndarray | None
    y: np.ndarray | None  # (me,)
    z: np.ndarray | None  # (mi,)
    z_box: np.ndarray | None  # (n,)
    solved: bool
    status: str
    iterations: int | None
    solve_time: float  # [s]
    build_time: float  # [s]
    dual_residual: float | None = None
    raw: Any = None  # solver-specific data kept for the next warm start


class QpBackend(ABC):
    """A solver workspace for QPs of one shape, reused and warm-started at every :meth:`solve`.

    Create one with :func:`make_backend`. Subclasses implement :meth:`_attempt`, one solver call
    on the problem; this class does the shape and feasibility checks, the residual checks, the
    warm-start bookkeeping and the cold retry.

    Args:
        problem: gives the shape (n, n_eq, n_ineq); its values are not read here.
        max_iter: iteration limit per solver call, where the solver has one (:attr:`honours`).
        time_limit: time limit per solver call [s], where the solver has one.
        accept_primal_tol: largest constraint violation accepted [units of the rows].
        accept_dual_tol: largest relative dual residual accepted [-] (module docstring).
        retry_cold: retry once from a cold start when a warm-started solve is not accepted.

    Attributes:
        solver: qpsolvers' name of the solver.
        honours: which of ``max_iter``, ``time_limit`` the solver applies.
        solves: calls that reached the solver (retries not counted).
        cold_retries: cold retries after a rejected warm-started solve.

    Raises:
        SolverError: a limit or tolerance out of range.
    """

    solver: str
    honours: frozenset[str] = frozenset()
    #: strict-hierarchy level this workspace solves (set by the hierarchy), -1 for a single QP
    level: int = -1

    def __init__(
        self,
        problem: QpProblem,
        *,
        max_iter: int | None = None,
        time_limit: float | None = None,
        accept_primal_tol: float = 1e-6,
        accept_dual_tol: float = 1e-6,
        retry_cold: bool = True,
    ) -> None:
        if max_iter is not None and (
            isinstance(max_iter, bool) or not isinstance(max_iter, int | np.integer) or max_iter < 1
        ):
            raise SolverError(f"max_iter must be a positive integer, got {max_iter!r}")
        if time_limit is not None and not 0.0 < time_limit < np.inf:
            raise SolverError(f"time_limit must be > 0 and finite [s], got {time_limit!r}")
        tolerances = {"accept_primal_tol": accept_primal_tol, "accept_dual_tol": accept_dual_tol}
        for name, tol in tolerances.items():
            if not 0.0 < tol < np.inf:
                raise SolverError(f"{name} must be > 0 and finite, got {tol!r}")
        self.n, self.n_eq, self.n_ineq = problem.n, problem.n_eq, problem.n_ineq
        self.max_iter = None if max_iter is None else int(max_iter)
        self.time_limit = None if time_limit is None else float(time_limit)
        self.accept_primal_tol = float(accept_primal_tol)
        self.accept_dual_tol = float(accept_dual_tol)
        self.retry_cold = retry_cold
        self.solves = 0
        self.cold_retries = 0
        self._warm = False  # the solver holds an accepted solution to start from
        self._last: _Attempt | None = None  # the last accepted attempt
        self._shaped: object = None  # the stack of the last problem whose shapes were checked
        n = self.n  # work arrays of the residual checks
        self._Hx, self._r, self._force = np.empty(n), np.empty(n), np.empty(n)

    @property
    def has_warm_start(self) -> bool:
        """The next :meth:`solve` can start from an accepted solution."""
        return self._warm

    def reset(self) -> None:
        """Forget the last solution: the next :meth:`solve` starts cold."""
        self._warm = False

    def solve(
        self, problem: QpProblem, *, warm_start: bool = True, raise_on_failure: bool = False
    ) -> Solution:
        """Solve this tick's problem (same shape as the backend's), warm-started by default.

        Args:
            problem: the QP (not modified).
            warm_start: start from the last accepted solution, if any; False: a cold start on
                the same workspace (no rebuild).
            raise_on_failure: raise instead of returning ``found=False``.

        Returns:
            The :class:`~wbc.qp.solve.Solution`; ``warm_started`` tells whether x comes from a
            warm-started call. ``build_time`` covers the checks, the copies into the solver's
            arrays and its update (its setup at the first call); ``solve_time`` the solver's
            solve call(s) [s].

        Raises:
            SolverError: the problem's shape differs from the backend's.
            InfeasibleProblem: no solution and ``raise_on_failure``.
        """
        t0 = time.perf_counter()
        stack = problem._stacked()
        if stack is None or stack is not self._shaped:  # a stacked problem keeps its shapes
            self._check_shape(problem)
            self._shaped = stack
        zero_eq, zero_in, reason = problem.screen(self.accept_primal_tol)
        if reason is not None:
            solution = _no_solution(problem, self.solver, f"infeasible: {reason}")
            solution = replace(solution, build_time=time.perf_counter() - t0)
        else:
            check_time = time.perf_counter() - t0
            self.solves += 1
            warm = warm_start and self._warm
            attempt = self._attempt(problem, zero_eq, zero_in, warm)
            solution = self._check(problem, attempt, warm, check_time)
            if warm and self.retry_cold and not solution.found:
                self.cold_retries += 1
                retry = self._attempt(problem, zero_eq, zero_in, False)
                cold = self._check(problem, retry, False, 0.0)
                solution = replace(
                    cold,
                    status=f"{cold.status} (cold retry; the warm start gave: {solution.status})",
                    solve_time=solution.solve_time + cold.solve_time,
                    build_time=solution.build_time + cold.build_time,
                )
                attempt = retry
            self._warm = solution.found
            if solution.found:
                self._last = attempt
        recording.notify(self, problem, solution)  # to a QpRecorder, if one is active
        if raise_on_failure and not solution.found:
            raise InfeasibleProblem(
                f"QP ({self.n} variables, {self.n_eq} equality, {self.n_ineq} inequality rows) "
                f"not solved by {self.solver}: {solution.status}"
            )
        return solution

    @abstractmethod
    def _attempt(
        self,
        problem: QpProblem,
        zero_eq: np.ndarray | None,
        zero_in: np.ndarray | None,
        warm: bool,
    ) -> _Attempt:
        """One solver call on ``problem``; ``zero_eq``/``zero_in`` mask its relaxed rows (they
        hold: checked), both None when it has none; ``warm``: start from :attr:`_last`."""

    def _check_shape(self, problem: QpProblem) -> None:
        n = self.n
        shapes = (problem.H.shape, problem.g.shape, problem.A.shape, problem.C.shape)
        if shapes != ((n, n), (n,), (self.n_eq, n), (self.n_ineq, n)):
            raise SolverError(
                f"{self.solver} backend for {n} variables, {self.n_eq} equality and "
                f"{self.n_ineq} inequality rows got a problem with {problem.g.shape[0]} "
                f"variables, {problem.A.shape[0]} equality and {problem.C.shape[0]} inequality "
                "rows: make one backend per problem shape"
            )

    def _check(self, problem: QpProblem, a: _Attempt, warm: bool, check_time: float) -> Solution:
        """The :class:`Solution` of an attempt, "solved" accepted only with residuals in bounds."""
        x = a.x
        n = self.n
        status = a.status
        dual: float | None = None
        has_x = False
        if x is not None and x.shape == (n,):
            g = problem.g
            Hx = problem.H.dot(x, out=self._Hx)
            objective = 0.5 * float(x.dot(Hx)) + float(g.dot(x))
            # A finite objective needs a finite x (an inf or NaN entry makes every entry of
            # H x, so x^T H x, inf or NaN): the entries are looked at only when it is not.
            has_x = math.isfinite(objective) or np.count_nonzero(np.isfinite(x)) == n
        if x is not None and has_x:
            primal = problem.primal_residual(x)
            force = self._multiplier_force(problem, a)
            if force is not None:
                r = np.add(Hx, g, out=self._r)  # stationarity: H x + g + A^T y + C^T z + z_box
                r += force
                dual = float(np.abs(r, out=r).max())
            elif a.dual_residual is not None:
                dual = float(a.dual_residual)
            found = a.solved
            if found and not primal <= self.accept_primal_tol:
                found = False
                status = f"{status}, but primal residual {primal:.3g} > {self.accept_primal_tol:g}"
            elif found and dual is not None and not dual <= self.accept_dual_tol:
                rejection = self._dual_rejection(dual, Hx, g)
                if rejection is not None:
                    found = False
                    status = f"{status}, {rejection}"
        else:
            x = np.full(n, np.nan)
            primal, objective, found = np.inf, np.nan, False
            if a.solved:
                status = f"{status}, but x is missing or not finite"
        return Solution(
            x,
            found,
            status,
            self.solver,
            a.iterations,
            a.solve_time,
            check_time + a.build_time,
            primal,
            dual,
            objective,
            warm,
        )

    def _multiplier_force(self, problem: QpProblem, a: _Attempt) -> np.ndarray | None:
        """:math:`A^T y + C^T z + z_{box}` (n,) of the attempt's multipliers, None without
        them (a work array: valid until the next call)."""
        if a.y is None or a.z is None or a.z_box is None:
            return None
        force = np.add(problem.A.T @ a.y, a.z_box, out=self._force)
        force += problem.C.T @ a.z
        return force

    def _dual_rejection(self, dual: float, Hx: np.ndarray, g: np.ndarray) -> str | None:
        """Why a dual residual above ``accept_dual_tol`` is too large relative to the cost's
        scale (>= 1), or None."""
        scale = max(1.0, float(np.abs(Hx).max()), float(np.abs(g).max()))
        if dual <= self.accept_dual_tol * scale:
            return None
        return f"but dual residual {dual:.3g} > {self.accept_dual_tol:g} x {scale:.3g}"


def _no_solution(problem: QpProblem, solver: str, status: str) -> Solution:
    nan = np.full(problem.n, np.nan)
    return Solution(nan, False, status, solver, None, 0.0, 0.0, np.inf, None, np.nan)


def _check_setting_names(solver: str, names: Mapping[str, Any], valid: set[str]) -> None:
    unknown = sorted(set(names) - valid)
    if unknown:
        raise SolverError(
            f"{solver} has no setting {', '.join(map(repr, unknown))}; "
            f"its settings are: {', '.join(sorted(valid))}"
        )


#: Iteration caps of the per-tick ProxQP workspace (unless the caller sets them): with ProxQP's
#: own (10 000 outer × 1 500 inner) and the tight infeasibility thresholds of
#: :data:`~wbc.qp.proxqp_backend.PROXQP_SETTINGS`, one call on the QP of a robot pushed far past
#: its capture limit ran for minutes (issue 10's fault campaign). The controller's accepted
#: solves take a few dozen outer iterations (a cap of 50 kept every tick of the exo12 wbc_qp
#: preset), so these bound a call without changing an accepted one.
PER_TICK_PROXQP_LIMITS: dict[str, int] = {"max_iter": 1000, "max_iter_in": 150}


class ProxqpBackend(QpBackend):
    """ProxQP's dense workspace, ``init`` once, ``update`` + ``solve`` per tick (module docstring).

    Args:
        problem: gives the shape.
        settings: attributes of ``proxsuite.proxqp.Settings`` over
            :data:`~wbc.qp.proxqp_backend.PROXQP_SETTINGS` (``initial_guess`` is the backend's).
        **common: :class:`QpBackend`'s keyword arguments.

    Raises:
        SolverError: an unknown setting (the message lists ProxQP's).
    """

    solver = "proxqp"
    honours = frozenset({"max_iter"})

    def __init__(
        self, problem: QpProblem, *, settings: Mapping[str, Any] | None = None, **common: Any
    ) -> None:
        super().__init__(problem, **common)
        self._qp = proxsuite.proxqp.dense.QP(self.n, self.n_eq, self.n_ineq, True)
        merged = {**PROXQP_SETTINGS, **PER_TICK_PROXQP_LIMITS, **(settings or {})}
        if self.max_iter is not None:
            merged["max_iter"] = self.max_iter
        valid = {k for k in dir(self._qp.settings) if not k.startswith("_")} - {"initial_guess"}
        _check_setting_names("ProxQP", merged, valid)
        for key, value in merged.items():
            setattr(self._qp.settings, key, value)
        self._initialized = False
        self._l = np.empty(self.n_ineq)
        self._u = np.empty(self.n_ineq)

    def _attempt(
        self,
        problem: QpProblem,
        zero_eq: np.ndarray | None,
        zero_in: np.ndarray | None,
        warm: bool,
    ) -> _Attempt:
        t0 = time.perf_counter()
        p, qp = problem, self._qp
        l, u = p.l, p.u  # noqa: E741
        if zero_in is not None and np.count_nonzero(zero_in):  # relaxed rows: free
            l, u = self._l, self._u  # noqa: E741
            np.copyto(l, p.l)
            np.copyto(u, p.u)
            l[zero_in] = -np.inf
            u[zero_in] = np.inf
        guess = proxsuite.proxqp.InitialGuess
        qp.settings.initial_guess = (
            guess.WARM_START_WITH_PREVIOUS_RESULT
            if warm
            else guess.EQUALITY_CONSTRAINED_INITIAL_GUESS  # what a fresh workspace does
        )
        A, b = (p.A, p.b) if self.n_eq else (None, None)
        C = p.C if self.n_ineq else None
        if not self.n_ineq:
            l = u = None  # noqa: E741
        if self._initialized:
            qp.update(p.H, p.g, A, b, C, l, u, p.lb, p.ub)
        else:
            qp.init(p.H, p.g, A, b, C, l, u, p.lb, p.ub)
            self._initialized = True
        t1 = time.perf_counter()
        qp.solve()
        t2 = time.perf_counter()
        result, info = qp.results, qp.results.info
        z = result.z  # (mi + n,): the inequality rows, then the box
        return _Attempt(
            x=np.array(result.x),
            y=np.array(result.y) if self.n_eq else np.zeros(0),
            z=np.array(z[: self.n_ineq]),
            z_box=np.array(z[self.n_ineq :]),
            solved=info.status == proxsuite.proxqp.QPSolverOutput.PROXQP_SOLVED,
            status=info.status.name,
            iterations=int(info.iter),
            solve_time=t2 - t1,
            build_time=t1 - t0,
        )


class OsqpBackend(QpBackend):
    """OSQP on a fixed sparsity pattern, ``update`` + ``warm_start`` per tick (module docstring).

    Args:
        problem: gives the shape.
        settings: OSQP settings over :data:`~wbc.qp.solve.DEFAULT_SETTINGS` ``["osqp"]``.
        sparsity: ``"union"`` (grow the pattern when needed) or ``"dense"`` (every entry).
        **common: :class:`QpBackend`'s keyword arguments.

    Attributes:
        rebuilds: setups after the first one, each because the pattern grew.

    Raises:
        SolverError: an unknown setting (the message lists OSQP's) or sparsity.
    """

    solver = "osqp"
    honours = frozenset({"max_iter", "time_limit"})

    def __init__(
        self,
        problem: QpProblem,
        *,
        settings: Mapping[str, Any] | None = None,
        sparsity: Literal["union", "dense"] = "union",
        **common: Any,
    ) -> None:
        super().__init__(problem, **common)
        if sparsity not in ("union", "dense"):
            raise SolverError(f"sparsity must be 'union' or 'dense', got {sparsity!r}")
        merged = {**DEFAULT_SETTINGS["osqp"], "verbose": False, **(settings or {})}
        merged.pop("raise_error", None)  # an argument of solve() in OSQP 1.x
        if self.max_iter is not None:
            merged["max_iter"] = self.max_iter
        if self.time_limit is not None:
            merged["time_limit"] = self.time_limit
        fields = osqp.ext_builtin.OSQPSettings.__dict__
        valid = {k for k in fields if not k.startswith("_")} | _OSQP_EXTRA_SETTINGS
        _check_setting_names("OSQP", merged, valid)
        self._settings = merged
        self._rho = float(merged.get("rho", 0.1))  # OSQP's default rho
        self.sparsity = sparsity
        self.rebuilds = 0
        n, me, mi = self.n, self.n_eq, self.n_ineq
        m = me + mi + n
        self._K = np.zeros((m, n))  # (me + mi + n, n): [A; C; I]
        self._K[me + mi :] = np.eye(n)
        self._lK = np.empty(m)
        self._uK = np.empty(m)
        self._solver: Any = None
        self._fresh = True  # no solve yet on this OSQP object
        upper = np.triu(np.ones((n, n), dtype=bool))
        self._upper = upper.ravel()
        if sparsity == "dense":
            self._set_pattern(upper, np.ones((m, n), dtype=bool))

    def _set_pattern(self, H_mask: np.ndarray, K_mask: np.ndarray) -> None:
        """Store the pattern: CSC (column-major) gather indices and the entries outside it."""
        n = self.n
        self._H_mask, self._K_mask = H_mask, K_mask
        cols, rows = np.nonzero(H_mask.T)  # column by column, rows ascending: CSC order
        self._P_take = rows * n + cols
        self._P_rows, self._P_ptr = rows, np.concatenate([[0], np.cumsum(H_mask.sum(axis=0))])
        cols, rows = np.nonzero(K_mask.T)
        self._K_take = rows * n + cols
        self._K_rows, self._K_ptr = rows, np.concatenate([[0], np.cumsum(K_mask.sum(axis=0))])
        self._P_out = np.flatnonzero(self._upper & ~H_mask.ravel())
        self._K_out = np.flatnonzero(~K_mask.ravel())

    def _setup(self, problem: QpProblem) -> None:
        n, m = self.n, self._K.shape[0]
        P = spa.csc_matrix(
            (problem.H.ravel().take(self._P_take), self._P_rows, self._P_ptr), shape=(n, n)
        )
        A = spa.csc_matrix(
            (self._K.ravel().take(self._K_take), self._K_rows, self._K_ptr), shape=(m, n)
        )
        solver = osqp.OSQP()
        try:
            solver.setup(P, problem.g, A, self._lK, self._uK, **self._settings)
        except (ValueError, TypeError) as e:
            raise SolverError(f"OSQP setup failed: {e}") from e
        self._solver = solver
        self._fresh = True

    def _attempt(
        self,
        problem: QpProblem,
        zero_eq: np.ndarray | None,
        zero_in: np.ndarray | None,
        warm: bool,
    ) -> _Attempt:
        t0 = time.perf_counter()
        p, n, me, mi = problem, self.n, self.n_eq, self.n_ineq
        K, l, u = self._K, self._lK, self._uK  # noqa: E741
        K[:me] = p.A
        K[me : me + mi] = p.C
        l[:me] = p.b
        u[:me] = p.b
        l[me : me + mi] = p.l
        u[me : me + mi] = p.u
        l[me + mi :] = p.lb
        u[me + mi :] = p.ub
        if zero_eq is not None and zero_in is not None:  # relaxed rows: free
            l[:me][zero_eq] = -np.inf
            u[:me][zero_eq] = np.inf
            l[me : me + mi][zero_in] = -np.inf
            u[me : me + mi][zero_in] = np.inf
        H_flat, K_flat = p.H.ravel(), K.ravel()
        if self._solver is None:
            if self.sparsity == "union":
                H_mask = np.triu(p.H != 0.0) | np.eye(n, dtype=bool)
                self._set_pattern(H_mask, K != 0.0)
            self._setup(p)
        elif np.count_nonzero(H_flat.take(self._P_out)) + np.count_nonzero(
            K_flat.take(self._K_out)
        ):  # a nonzero outside the pattern: grow it
            self._set_pattern(self._H_mask | np.triu(p.H != 0.0), self._K_mask | (K != 0.0))
            self._setup(p)
            self.rebuilds += 1
        else:
            self._solver.update(
                q=p.g, l=l, u=u, Px=H_flat.take(self._P_take), Ax=K_flat.take(self._K_take)
            )
        solver = self._solver
        last = self._last
        if warm and last is not None and last.y is not None:
            y_stacked = (last.y, last.z, last.z_box)
            solver.warm_start(x=last.x, y=np.concatenate(y_stacked))
        elif not self._fresh:
            solver.update_settings(rho=self._rho)  # forget the adapted step size too
            solver.warm_start(x=np.zeros(n), y=np.zeros(K.shape[0]))
        t1 = time.perf_counter()
        result = solver.solve(raise_error=False)
        t2 = time.perf_counter()
        self._fresh = False
        info = result.info
        status = str(info.status) + (", polish failed" if info.status_polish == -1 else "")
        x, y = result.x, result.y
        has_y = y is not None and y.shape == (K.shape[0],)
        return _Attempt(
            x=None if x is None else np.array(x),
            y=np.array(y[:me]) if has_y else None,
            z=np.array(y[me : me + mi]) if has_y else None,
            z_box=np.array(y[me + mi :]) if has_y else None,
            solved=info.status_val == osqp.SolverStatus.OSQP_SOLVED,
            status=status,
            iterations=int(info.iter),
            solve_time=t2 - t1,
            build_time=t1 - t0,
        )


class DaqpBackend(QpBackend):
    """DAQP's own call on arrays allocated once, warm-started by its sense flags (module docstring).

    ``daqp.solve`` rather than the ``daqp.Model`` workspace: on the recorded whole-body QP
    (42 variables) ``Model.update`` + ``solve`` took 53 µs where ``daqp.solve`` (its setup, a
    Cholesky factorisation, included) took 34 µs from the same warm start (DAQP 0.11,
    measured), and the factorisation must be redone every tick anyway since H changes.

    Constraint order in DAQP's arrays: the n simple bounds, the inequality rows C, the equality
    rows A; the multipliers come back in that order, that of the problem's stack
    :math:`K = [I; C; A]`, so that :math:`A^T y + C^T z + z_{box} = K^T \\lambda` is one product.
    The rows are the problem's own (a problem built from separate arrays is copied into this
    backend's); its sides are clipped to ``±1e30`` into arrays of this backend, where the relaxed
    rows are freed. The call converts and copies nothing (float64 C-contiguous arrays,
    ``np.intc`` flags); of its ~30 µs on the whole-body QP (42 variables, 1 iteration from the
    warm start; DAQP 0.11, measured) DAQP's setup (Cholesky factorisation, the equality rows'
    reduction) takes ~25, its Python wrapper 3-5 (the settings, the result arrays, the
    workspace's allocation), which a call through its C symbols would save only in part.

    Args:
        problem: gives the shape.
        settings: keyword settings of ``daqp.solve`` over :data:`~wbc.qp.solve.DEFAULT_SETTINGS`
            ``["daqp"]`` (``primal_tol`` there is DAQP's own feasibility tolerance).
        **common: :class:`QpBackend`'s keyword arguments.

    Raises:
        SolverError: an unknown setting (the message lists DAQP's).
    """

    solver = "daqp"
    honours = frozenset({"max_iter", "time_limit"})

    def __init__(
        self, problem: QpProblem, *, settings: Mapping[str, Any] | None = None, **common: Any
    ) -> None:
        super().__init__(problem, **common)
        merged = {**DEFAULT_SETTINGS["daqp"], **(settings or {})}
        if self.max_iter is not None:
            merged["iter_limit"] = self.max_iter
        if self.time_limit is not None:
            merged["time_limit"] = self.time_limit
        _check_setting_names("DAQP", merged, _daqp_setting_names())
        self._settings = merged
        n, me, mi = self.n, self.n_eq, self.n_ineq
        m = n + mi + me
        # DAQP's arrays: its rows [C; A] and sides, for a problem that does not hold them in
        # its own stack (one not made by QpProblem.zeros); its clipped sides, its flags
        self._G = np.zeros((mi + me, n))  # (mi + me, n): [C; A]
        self._upper, self._lower = np.empty(m), np.empty(m)  # [ub; u; b], [lb; l; b]
        self._bu, self._bl = np.empty(m), np.empty(m)
        self._sense = np.zeros(m, dtype=np.intc)
        self._sense[n + mi :] = _DAQP_EQUALITY
        self._eq_freed = False  # some equality rows' flags were cleared (relaxed rows)
        self._status = {flag: f"{text} (exitflag {flag})" for flag, text in _DAQP_EXIT.items()}

    def _daqp_rows(self, problem: QpProblem) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """DAQP's rows :math:`[C; A]` and the sides :math:`[ub; u; b]`, :math:`[lb; l; b]`:
        the problem's own stack when it has one (no copy), else this backend's copies."""
        p, n, mi = problem, self.n, self.n_ineq
        stack = p._stacked()
        if stack is not None:
            np.copyto(stack.upper_b, p.b)
            return stack.rows, stack.upper, stack.lower
        G, upper, lower = self._G, self._upper, self._lower
        G[:mi], G[mi:] = p.C, p.A
        upper[:n], upper[n : n + mi], upper[n + mi :] = p.ub, p.u, p.b
        lower[:n], lower[n : n + mi], lower[n + mi :] = p.lb, p.l, p.b
        return G, upper, lower

    def _attempt(
        self,
        problem: QpProblem,
        zero_eq: np.ndarray | None,
        zero_in: np.ndarray | None,
        warm: bool,
    ) -> _Attempt:
        t0 = time.perf_counter()
        p, n, mi = problem, self.n, self.n_ineq
        bu, bl, sense = self._bu, self._bl, self._sense
        G, upper, lower = self._daqp_rows(p)
        np.minimum(upper, _DAQP_INF, out=bu)  # DAQP's infinity
        np.maximum(lower, -_DAQP_INF, out=bl)
        if self._eq_freed:
            sense[n + mi :] = _DAQP_EQUALITY
            self._eq_freed = False
        if zero_in is not None and zero_eq is not None:  # relaxed rows: free
            bu[n : n + mi][zero_in] = _DAQP_INF  # (DAQP would ignore a zero row)
            bl[n : n + mi][zero_in] = -_DAQP_INF
            bu[n + mi :][zero_eq] = _DAQP_INF
            bl[n + mi :][zero_eq] = -_DAQP_INF
            sense[n + mi :][zero_eq] = 0
            self._eq_freed = True
        mutable = sense[: n + mi]
        mutable.fill(0)
        if warm and self._last is not None:
            # The last accepted working set: rows with a nonzero multiplier, at the side it
            # pushes against, if that side is still finite (not a row relaxed since). A loop
            # over those few rows (at most n; 0-9 on the controller's QPs) costs less than the
            # six whole-array NumPy calls of the same test.
            lam = self._last.raw
            for i in lam[: n + mi].nonzero()[0].tolist():
                if lam[i] > 0.0:
                    if bu[i] < _DAQP_INF:
                        mutable[i] = _DAQP_ACTIVE
                elif lam[i] < 0.0 and bl[i] > -_DAQP_INF:
                    mutable[i] = _DAQP_ACTIVE | _DAQP_LOWER
        H, g = np.ascontiguousarray(p.H), np.ascontiguousarray(p.g)  # DAQP reads raw memory
        t1 = time.perf_counter()
        x, _, exitflag, info = daqp.solve(H, g, G, bu, bl, sense, **self._settings)
        t2 = time.perf_counter()
        lam = info["lam"]
        solved = exitflag == 1
        status = self._status.get(exitflag)
        return _Attempt(
            x if solved else None,  # no iterate is worth keeping otherwise
            lam[n + mi :],
            lam[n : n + mi],
            lam[:n],
            solved,
            f"unknown (exitflag {exitflag})" if status is None else status,
            int(info["iterations"]),
            t2 - t1,
            t1 - t0,
            None,
            lam,
        )

    def _multiplier_force(self, problem: QpProblem, a: _Attempt) -> np.ndarray | None:
        """:math:`[I; C; A]^T \\lambda` of DAQP's multipliers (in that order): one product with
        the problem's stack, or two with this backend's copy of the rows."""
        stack = problem._stacked()
        if stack is not None:
            return a.raw.dot(stack.K, out=self._force)
        n = self.n
        force = a.raw[n:].dot(self._G, out=self._force)
        force += a.raw[:n]
        return force


def _daqp_setting_names() -> set[str]:
    """Keyword settings of ``daqp.solve`` (its signature, less the problem's arrays)."""
    data = {"H", "f", "A", "bupper", "blower", "sense", "break_points", "is_avi"}
    data |= {"primal_start", "dual_start"}
    return set(inspect.signature(daqp.solve).parameters) - data


class QpsolversBackend(QpBackend):
    """Stateless fallback: :func:`~wbc.qp.solve.solve_qp` per tick, warm-started by ``initvals``.

    The checks are the base class's (the dual one on the residual qpsolvers computes from the
    solver's multipliers, where it returns them). ``solve_qp`` retries cold by itself, so this
    backend does not retry again. Neither ``max_iter`` nor ``time_limit`` is applied (pass the
    solver's own settings, if it has any).

    Args:
        solver: an installed qpsolvers name.
        problem: gives the shape.
        settings: forwarded to :func:`~wbc.qp.solve.solve_qp`.
        **common: :class:`QpBackend`'s keyword arguments.

    Raises:
        SolverError: from :func:`~wbc.qp.solve.solve_qp` (e.g. quadprog with a singular H).
    """

    honours = frozenset()

    def __init__(
        self,
        solver: str,
        problem: QpProblem,
        *,
        settings: Mapping[str, Any] | None = None,
        **common: Any,
    ) -> None:
        super().__init__(problem, **common)
        self.solver = resolve_solver(solver)
        self.retry_cold = False
        self._settings = dict(settings or {})
        self._uses_initvals = self.solver not in _IGNORES_INITVALS

    def _attempt(
        self,
        problem: QpProblem,
        zero_eq: np.ndarray | None,
        zero_in: np.ndarray | None,
        warm: bool,
    ) -> _Attempt:
        last = self._last
        initvals = last.x if warm and self._uses_initvals and last is not None else None
        sol = solve_qp(
            problem,
            self.solver,
            initvals=initvals,
            raise_on_failure=False,
            primal_tol=self.accept_primal_tol,
            **self._settings,
        )
        return _Attempt(
            x=sol.x if sol.found else None,
            y=None,
            z=None,
            z_box=None,
            solved=sol.found,
            status=sol.status,
            iterations=sol.iterations,
            solve_time=sol.solve_time,
            build_time=sol.build_time,
            dual_residual=sol.dual_residual,
        )

    def _check(self, problem: QpProblem, a: _Attempt, warm: bool, check_time: float) -> Solution:
        # warm_started only when initvals reached the solver
        return super()._check(problem, a, warm and self._uses_initvals, check_time)


def make_backend(
    solver: str,
    problem: QpProblem,
    *,
    max_iter: int | None = None,
    time_limit: float | None = None,
    accept_primal_tol: float = 1e-6,
    accept_dual_tol: float = 1e-6,
    retry_cold: bool = True,
    sparsity: Literal["union", "dense"] = "union",
    **settings: Any,
) -> QpBackend:
    """A persistent backend for QPs of ``problem``'s shape (one per strategy; see the module).

    Args:
        solver: a qpsolvers name or alias (``"proxsuite"``); ``daqp``, ``osqp`` and ``proxqp``
            get a persistent workspace, any other installed solver the stateless fallback.
        problem: gives the shape; its values are not read (the workspace is set up at the first
            :meth:`~QpBackend.solve`).
        max_iter: iteration limit per solver call (ProxQP, OSQP, DAQP).
        time_limit: time limit per solver call [s] (OSQP, DAQP; not ProxQP).
        accept_primal_tol: largest constraint violation accepted [units of the rows].
        accept_dual_tol: largest relative dual residual accepted [-].
        retry_cold: retry once cold when a warm-started solve is not accepted.
        sparsity: OSQP's pattern, ``"union"`` or ``"dense"`` (module docstring); OSQP only.
        **settings: the solver's own settings, over the project's defaults.

    Returns:
        The backend; :attr:`QpBackend.honours` says which limits its solver applies.

    Raises:
        SolverError: unknown or uninstalled solver (the installed ones are listed), an unknown
            setting (the solver's are listed), a limit out of range, or ``sparsity`` given for
            another solver than OSQP.
    """
    name = resolve_solver(solver)
    common: dict[str, Any] = {
        "max_iter": max_iter,
        "time_limit": time_limit,
        "accept_primal_tol": accept_primal_tol,
        "accept_dual_tol": accept_dual_tol,
        "retry_cold": retry_cold,
    }
    if name == "osqp":
        return OsqpBackend(problem, settings=settings, sparsity=sparsity, **common)
    if sparsity != "union":
        raise SolverError(f"sparsity={sparsity!r} applies to OSQP only, not to {name}")
    if name == "proxqp":
        return ProxqpBackend(problem, settings=settings, **common)
    if name == "daqp":
        return DaqpBackend(problem, settings=settings, **common)
    return QpsolversBackend(name, problem, settings=settings, **common)
