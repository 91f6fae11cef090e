"""ProxQP through its workspace object, so that every setting of the solver can be given.

qpsolvers calls ``proxsuite.proxqp.dense.solve``, whose signature has no infeasibility
thresholds. On the wrench-distribution QPs of a contact change ProxQP 0.8 then stops with
``PROXQP_PRIMAL_INFEASIBLE`` on feasible problems that DAQP and quadprog solve to 1e-15 (its
default ``eps_primal_inf`` is 1e-4): with ``eps_primal_inf = eps_dual_inf = 1e-12`` the same
problems solve in about 12 iterations. This module builds the dense ``QP`` object with those
settings and returns a ``qpsolvers.Solution`` so the rest of :func:`wbc.qp.solve.solve_qp`
(residual checks, the common record) stays solver-agnostic.

Box bounds are passed as ProxQP's inequality rows (an identity block), as qpsolvers does.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np
import proxsuite
import qpsolvers

__all__ = ["PROXQP_SETTINGS", "solve_proxqp"]

#: Settings applied unless the caller overrides them.
PROXQP_SETTINGS: dict[str, Any] = {
    "eps_abs": 1e-10,
    "eps_rel": 0.0,
    "eps_primal_inf": 1e-12,
    "eps_dual_inf": 1e-12,
}

_BIG = 1e20  # ProxQP's stand-in for an infinite bound


def solve_proxqp(
    qp: qpsolvers.Problem, initvals: np.ndarray | None = None, **settings: Any
) -> qpsolvers.Solution:
    """Solve ``qp`` with a dense ProxQP workspace.

    Args:
        qp: the problem (dense arrays).
        initvals: primal warm start (n,), or None.
        **settings: attributes of ``proxsuite.proxqp.Settings`` (eps_abs, max_iter, ...).

    Raises:
        AttributeError: an unknown setting name (turned into a SolverError by the caller).
    """
    P, q, G, h, A, b, lb, ub = qp.unpack()
    n = q.shape[0]
    blocks_C, blocks_l, blocks_u = [], [], []
    if G is not None:
        blocks_C.append(G)
        blocks_l.append(np.full(G.shape[0], -_BIG))
        blocks_u.append(h)
    has_box = lb is not None or ub is not None
    if has_box:
        blocks_C.append(np.eye(n))
        blocks_l.append(np.maximum(lb, -_BIG) if lb is not None else np.full(n, -_BIG))
        blocks_u.append(np.minimum(ub, _BIG) if ub is not None else np.full(n, _BIG))
    C = np.vstack(blocks_C) if blocks_C else None
    l = np.concatenate(blocks_l) if blocks_l else None  # noqa: E741
    u = np.concatenate(blocks_u) if blocks_u else None
    n_eq = 0 if A is None else A.shape[0]
    n_in = 0 if C is None else C.shape[0]
    t0 = time.perf_counter()
    solver = proxsuite.proxqp.dense.QP(n, n_eq, n_in)
    for key, value in {**PROXQP_SETTINGS, **settings}.items():
        if not hasattr(solver.settings, key):
            raise AttributeError(f"ProxQP has no setting {key!r}")
        setattr(solver.settings, key, value)
    if initvals is not None:
        solver.settings.initial_guess = proxsuite.proxqp.InitialGuess.WARM_START
    solver.init(P, q, A, b, C, l, u)
    t1 = time.perf_counter()
    if initvals is not None:
        solver.solve(np.asarray(initvals, float), None, None)
    else:
        solver.solve()
    t2 = time.perf_counter()
    result = solver.results
    solution = qpsolvers.Solution(qp)
    solution.extras = {"info": result.info}
    solution.found = result.info.status == proxsuite.proxqp.QPSolverOutput.PROXQP_SOLVED
    solution.x = result.x.copy()
    solution.y = result.y.copy()
    z = result.z.copy()
    if has_box:
        solution.z, solution.z_box = z[: n_in - n], z[n_in - n :]
    else:
        solution.z = z
    solution.build_time = t1 - t0
    solution.solve_time = t2 - t1
    return solution
