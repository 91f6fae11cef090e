"""Test helper: drive the robot kinematically with the accelerations that satisfy a task stack.

No dynamics: each tick solves the weighted least squares of the tasks' rows over v̇ only and
integrates :math:`v \\leftarrow v + \\dot v\\,dt`, :math:`q \\leftarrow q \\oplus v\\,dt`. A task
whose law has the right signs then brings its quantity to the reference.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
import pinocchio as pin

from wbc.model.robot_model import RobotModel
from wbc.tasks.base import Task


def solve_accelerations(model: RobotModel, tasks: Sequence[Task], damping: float = 1e-8):
    """v̇ (nv,) minimising Σ w ||A x - b||² over the dv block (other blocks at 0)."""
    rows, rhs = [], []
    for task in tasks:
        objective = task.update(model)
        sqrt_w = np.sqrt(objective.weight)[:, None]
        rows.append(sqrt_w * objective.A[:, task.layout.slice("dv")])
        rhs.append(sqrt_w[:, 0] * objective.b)
    A = np.vstack([*rows, np.sqrt(damping) * np.eye(model.nv)])
    b = np.concatenate([*rhs, np.zeros(model.nv)])
    return np.linalg.lstsq(A, b, rcond=None)[0]


def rollout(
    model: RobotModel,
    q: np.ndarray,
    v: np.ndarray,
    tasks: Sequence[Task],
    seconds: float,
    dt: float = 0.002,
    on_tick: Callable[[RobotModel], None] | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Integrate for ``seconds``; returns the final (q, v) (model updated there)."""
    q, v = q.copy(), v.copy()
    for _ in range(round(seconds / dt)):
        model.update(q, v)
        if on_tick is not None:
            on_tick(model)
        dv = solve_accelerations(model, tasks)
        v = v + dt * dv
        q = pin.integrate(model.model, q, dt * v)
    model.update(q, v)
    return q, v
