"""Microseconds per QpAssembler.assemble() and per solve_qp() call, per installed solver.

The problem is random but shaped like the whole-body inverse-dynamics QP: 42 variables
(18 dv + 12 tau + 2 × 6 wrench), 30 equality rows (18 dynamics + 12 contact), 40 inequality rows
(friction, CoP and yaw-torque pyramids and normal-force limits, 20 per foot), torque bounds and
seven objectives (47 rows). Each tick the objective targets move a little, in place, before
``assemble()``; solves are cold (qpsolvers builds a fresh workspace at every call).

Run: ``python benchmarks/qp_assembly.py [--ticks N] [--seed S]``
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import qpsolvers

from wbc.qp.layout import VariableLayout
from wbc.qp.problem import QpAssembler
from wbc.qp.records import Equality, Inequality, Objective
from wbc.qp.solve import solve_qp

MU = 0.7  # friction coefficient [-]
HALF_LENGTH, HALF_WIDTH = 0.10, 0.05  # sole half-dimensions [m]


def _foot_rows(n: int, s: slice, mass_g: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """20 rows ``l <= C w <= u`` on one foot's wrench (f, m): pyramids and normal-force limits."""
    C = np.zeros((20, n))
    l = np.full(20, -np.inf)  # noqa: E741
    u = np.zeros(20)
    w = C[:, s]  # (20, 6) view
    fx, fy, fz, mx, my, mz = range(6)
    row = 0
    for axis in (fx, fy):  # friction pyramid |f_t| <= mu f_z
        for sign in (1.0, -1.0):
            w[row, axis], w[row, fz] = sign, -MU
            row += 1
    for m_axis, half in ((mx, HALF_WIDTH), (my, HALF_LENGTH)):  # CoP inside the sole
        for sign in (1.0, -1.0):
            w[row, m_axis], w[row, fz] = sign, -half
            row += 1
    for sign_x in (1.0, -1.0):  # yaw torque pyramid (Caron et al. 2015), 8 rows
        for sign_y in (1.0, -1.0):
            for sign_m in (1.0, -1.0):
                w[row, fx], w[row, fy] = -HALF_WIDTH * sign_y, -HALF_LENGTH * sign_x
                w[row, mx], w[row, my] = sign_x * MU, sign_y * MU
                w[row, mz] = sign_m
                w[row, fz] = -MU * (HALF_LENGTH + HALF_WIDTH)
                row += 1
    w[row, fz] = 1.0  # 0 <= f_z <= 2 m g
    l[row], u[row] = 0.0, 2.0 * mass_g
    row += 1
    for k in range(row, 20):  # one-sided limits on the tangential moments' combination
        w[k, mx + (k - row) % 2] = 1.0 if k % 2 else -1.0
        w[k, fz] = -0.5 * HALF_WIDTH
    return C, l, u


def build(rng: np.random.Generator) -> tuple[QpAssembler, list[Objective]]:
    """A feasible whole-body-shaped QP as records, and its objectives (to move the targets)."""
    layout = VariableLayout.inverse_dynamics(nv=18, nj=12, n_feet=2)
    n, dv, tau = layout.size, layout.slice("dv"), layout.slice("tau")
    mass_g = 60.0 * 9.81
    # A feasible point: upright wrenches, modest accelerations and torques.
    x0 = np.zeros(n)
    x0[dv] = rng.uniform(-0.5, 0.5, 18)
    x0[tau] = rng.uniform(-20, 20, 12)
    for foot in (0, 1):
        x0[layout.wrench(foot)] = [5.0, -3.0, mass_g / 2, 1.0, -2.0, 0.5]

    R = rng.standard_normal((18, 18))
    M = R @ R.T / 18 + np.eye(18)  # (18, 18) mass matrix
    S = np.zeros((18, 12))
    S[6:] = np.eye(12)  # (18, 12) actuation
    J = rng.standard_normal((12, 18))  # (12, 18) both feet's contact Jacobians
    dynamics = Equality.zeros("dynamics", 18, n)
    dynamics.A[:, dv], dynamics.A[:, tau] = M, -S
    dynamics.A[:, layout.wrench(0).start :] = -J.T
    dynamics.b[:] = dynamics.A @ x0
    contact = Equality.zeros("contact", 12, n)
    contact.A[:, dv] = J
    contact.b[:] = contact.A @ x0

    inequalities = []
    for foot in (0, 1):
        inequalities.append(
            Inequality(f"contact_{foot}", *_foot_rows(n, layout.wrench(foot), mass_g))
        )

    def task(name: str, rows: int, cols: slice, weight: float) -> Objective:
        obj = Objective.zeros(name, rows, n, weight)
        obj.A[:, cols] = rng.standard_normal((rows, cols.stop - cols.start))
        obj.b[:] = obj.A @ x0 + rng.normal(0.0, 1.0, rows)
        return obj

    objectives = [
        task("com", 3, dv, 100.0),
        task("angular_momentum", 3, dv, 10.0),
        task("trunk", 3, dv, 10.0),
        task("posture", 12, slice(6, 18), 1.0),
        Objective("torque_reg", np.eye(n)[tau], np.zeros(12), np.full(12, 1e-4)),
        Objective("wrench_reg", np.eye(n)[30:], np.zeros(12), np.full(12, 1e-5)),
        Objective("wrench_reg_z", np.eye(n)[[32, 38]], np.full(2, mass_g / 2), np.full(2, 1e-3)),
    ]
    asm = QpAssembler(layout, objectives, [dynamics, contact], inequalities, regularization=1e-9)
    asm.set_bounds("tau", -150.0, 150.0)
    return asm, objectives


def _stats(label: str, samples_us: np.ndarray) -> str:
    return (
        f"{label:<30} median {np.median(samples_us):8.1f} us   "
        f"p95 {np.percentile(samples_us, 95):8.1f} us   max {samples_us.max():8.1f} us"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ticks", type=int, default=2000)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    asm, objectives = build(rng)
    targets = [o.b.copy() for o in objectives]
    p = asm.problem
    print(
        f"QP: n={p.n}, equality rows={p.n_eq}, inequality rows={p.n_ineq}, "
        f"objective rows={sum(o.rows for o in objectives)}, ticks={args.ticks}"
    )
    clock = time.perf_counter_ns

    def move_targets(k: int) -> None:
        for obj, b0 in zip(objectives, targets, strict=True):
            np.multiply(b0, 1.0 + 0.01 * np.sin(1e-2 * k), out=obj.b)

    times = np.empty(args.ticks)
    for k in range(args.ticks):
        move_targets(k)
        t0 = clock()
        asm.assemble()
        times[k] = (clock() - t0) * 1e-3
    print(_stats("assemble()", times))

    for solver in qpsolvers.available_solvers:
        total = np.empty(args.ticks)
        inside = np.empty(args.ticks)
        worst = 0.0
        for k in range(args.ticks):
            move_targets(k)
            asm.assemble()
            t0 = clock()
            sol = solve_qp(p, solver)
            total[k] = (clock() - t0) * 1e-3
            inside[k] = sol.solve_time * 1e6
            worst = max(worst, asm.check(sol.x).max_violation)
        print(_stats(f"solve_qp({solver!r})", total))
        print(_stats(f"  of which in {solver}", inside) + f"   worst violation {worst:.1e}")


if __name__ == "__main__":
    main()
