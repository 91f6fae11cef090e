"""Joint torques that make given contact wrenches act while the stance feet stay put.

With the floating-base dynamics and the contact kinematics,

.. math::
   M\\dot v + h = S^T\\tau + \\sum_{i \\in stance} J_i^T w_i, \\qquad
   J_i \\dot v + \\dot J_i v = a_i \\;(i \\in stance \\cup swing)

the unknowns :math:`(\\dot v, \\tau)` (nv + nj) meet nv + 6·(number of feet) equations: for two
feet (both in stance, or one stance and one swing) the square system has one solution,

.. math::
   \\begin{bmatrix} M & -S^T \\\\ J & 0 \\end{bmatrix}
   \\begin{bmatrix} \\dot v \\\\ \\tau \\end{bmatrix} =
   \\begin{bmatrix} \\sum_i J_i^T w_i - h \\\\ a - \\dot J v \\end{bmatrix}

(:math:`h` here includes the joints' viscous damping :math:`D\\dot q`, which the plant applies)
with :math:`a_i` a small feedback (drift correction) for a stance foot and the tracking
acceleration for a swing foot. The base then moves as the commanded wrenches make it move: this
is the Jacobian mapping :math:`-J_{i,j}^T w_i` plus everything the legs need to carry and
accelerate themselves.
"""

from __future__ import annotations

import numpy as np

from wbc.model.robot_model import RobotModel

__all__ = ["torques_for_contact_wrenches"]


def torques_for_contact_wrenches(
    model: RobotModel,
    stance: tuple[bool, ...],
    wrenches: np.ndarray,
    foot_accelerations: np.ndarray,
    regularization: float = 1e-8,
) -> tuple[np.ndarray, np.ndarray]:
    """Torques (nj,) and accelerations (nv,) of the system above.

    Args:
        model: updated robot model (M, h, sole Jacobians and drifts).
        stance: which feet carry a contact wrench.
        wrenches: per-foot contact wrench (force, moment about the sole origin), world (n, 6).
        foot_accelerations: desired sole accelerations (n, 6), classical, LOCAL_WORLD_ALIGNED;
            every foot is constrained (stance feet usually to ~0).
        regularization: weight of :math:`\\lVert\\tau\\rVert^2` in the damped solve [-].
    """
    nv = model.nv
    joints = model.actuated_v
    nj = len(joints)
    n_feet = len(stance)
    A = np.zeros((nv + 6 * n_feet, nv + nj))
    b = np.zeros(nv + 6 * n_feet)
    A[:nv, :nv] = model.M
    A[joints, nv + np.arange(nj)] = -1.0  # -S^T
    b[:nv] = -model.h
    b[joints] -= model.joint_damping * model.v[joints]  # viscous joint friction of the plant
    for i in range(n_feet):
        if stance[i]:
            b[:nv] += model.J_soles[i].T @ wrenches[i]
        rows = slice(nv + 6 * i, nv + 6 * i + 6)
        A[rows, :nv] = model.J_soles[i]
        b[rows] = foot_accelerations[i] - model.sole_drifts[i]
    # Tikhonov-damped solve: near a singular leg (straight knee) the exact solution asks for
    # unbounded torques; a small weight on the torques keeps them finite there and changes
    # nothing measurable elsewhere.
    W = np.zeros(nv + nj)
    W[nv:] = regularization
    solution = np.linalg.solve(A.T @ A + np.diag(W), A.T @ b)
    return solution[nv:], solution[:nv]
