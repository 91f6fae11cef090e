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
from scipy.linalg import lapack

from wbc.model.robot_model import RobotModel

__all__ = ["ContactTorqueMap"]


class ContactTorqueMap:
    """The system above for one robot model, its arrays allocated once.

    The constant block :math:`-S^T` is written at construction; each call refills M, h, the sole
    Jacobians and drifts in place and solves the Tikhonov-damped normal equations
    :math:`(A^T A + W)\\,x = A^T b` by a Cholesky factorisation (LAPACK ``dposv``, in place; the
    matrix is symmetric positive definite for W > 0 on the torques and a full-column-rank A, and
    a general solve is used should the factorisation fail).

    Args:
        model: the robot model whose current state (M, h, sole Jacobians and drifts, v) each
            call reads.
        n_feet: number of feet constrained.
        regularization: weight of :math:`\\lVert\\tau\\rVert^2` in the damped solve [-].
    """

    def __init__(self, model: RobotModel, n_feet: int, regularization: float = 1e-8) -> None:
        self.model = model
        nv = model.nv
        joints = np.asarray(model.actuated_v)
        nj = len(joints)
        self.nv, self.nj, self.n_feet = nv, nj, n_feet
        n = nv + nj
        self._A = np.zeros((nv + 6 * n_feet, n))
        self._A[joints, nv + np.arange(nj)] = -1.0  # -S^T
        self._b = np.zeros(nv + 6 * n_feet)
        self._N = np.zeros((n, n))
        # Views of the blocks refilled each call: M, the feet's Jacobian rows (n_feet, 6, nv),
        # the dynamics and the feet's rows of b, and the torques' diagonal of N.
        self._A_dynamics = self._A[:nv, :nv]
        self._A_feet = self._A[nv:, :nv].reshape(n_feet, 6, nv, copy=False)
        self._b_dynamics = self._b[:nv]
        self._b_feet = self._b[nv:].reshape(n_feet, 6, copy=False)
        self._N_torque_diagonal = self._N.reshape(-1, copy=False)[nv * (n + 1) :: n + 1]
        # Minus the plant's viscous joint damping D over all of v (0 on the base) (nv,)
        # [N m s/rad].
        self._minus_damping_v = np.zeros(nv)
        self._minus_damping_v[joints] = -model.joint_damping
        self.regularization = regularization

    def solve(
        self,
        stance: tuple[bool, ...],
        wrenches: np.ndarray,
        foot_accelerations: np.ndarray,
    ) -> tuple[np.ndarray, np.ndarray]:
        """Torques (nj,) and accelerations (nv,) of the system above.

        Args:
            stance: which feet carry a contact wrench.
            wrenches: per-foot contact wrench (force, moment about the sole origin), world
                (n, 6).
            foot_accelerations: desired sole accelerations (n, 6), classical,
                LOCAL_WORLD_ALIGNED; every foot is constrained (stance feet usually to ~0).
        """
        model, A, b = self.model, self._A, self._b
        np.copyto(self._A_dynamics, model.M)
        np.copyto(self._A_feet, model.J_soles)
        # b_dyn = -D v - h (viscous joint friction of the plant) + Σ_stance J_iᵀ w_i
        b_dynamics = self._b_dynamics
        np.multiply(self._minus_damping_v, model.v, out=b_dynamics)
        b_dynamics -= model.h
        jacobians = model.J_soles
        if all(stance):  # every foot: one product with the stacked Jacobians (6 n, nv)
            b_dynamics += jacobians.reshape(-1, self.nv).T @ np.ravel(wrenches)
        else:
            for i, on in enumerate(stance):
                if on:
                    b_dynamics += jacobians[i].T @ wrenches[i]
        np.subtract(foot_accelerations, model.sole_drifts, out=self._b_feet)
        # Tikhonov-damped solve: near a singular leg (straight knee) the exact solution asks for
        # unbounded torques; a small weight on the torques keeps them finite there and changes
        # nothing measurable elsewhere. Nᵀ, N's Fortran layout (the same matrix: NumPy forms
        # AᵀA by a symmetric rank-k update), is factorised in place.
        N = np.matmul(A.T, A, out=self._N)
        self._N_torque_diagonal += self.regularization
        rhs = A.T @ b
        _, solution, info = lapack.dposv(N.T, rhs, overwrite_a=1, overwrite_b=1)
        if info != 0:  # not positive definite (a rank-deficient A): a general solve
            N = A.T @ A
            N[self.nv :, self.nv :] += self.regularization * np.eye(self.nj)
            solution = np.linalg.solve(N, A.T @ b)
        nv = self.nv
        return solution[nv:], solution[:nv]
