"""RobotModel: the controller's view of the robot, and the one place that calls Pinocchio per tick.

:meth:`RobotModel.update` runs one ``computeAllTerms`` pass (mass matrix, nonlinear effects, COM
and its Jacobian, joint Jacobians, centroidal momentum matrix, and the joints' accelerations at zero
joint acceleration, as a ``forwardKinematics`` pass at :math:`\\dot v = 0` would give them) and the
soles' placements; from that one pass come the drift terms :math:`\\dot J v` (soles, base) and
:math:`\\dot A_G v` (centroidal momentum, hence the COM). It caches what the controller reads:

.. math:: M(q)\\dot v + h(q, v) = S^T\\tau + \\sum_i J_i^T(q)\\, w_i

with :math:`w_i` the contact wrench of foot i (force, moment about the sole origin, world axes) and
:math:`J_i` the sole-frame Jacobian in ``LOCAL_WORLD_ALIGNED`` form (6, nv).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from wbc.exceptions import ModelError
from wbc.model.description import SOLE_FRAMES
from wbc.model.robot import Robot

__all__ = ["RobotModel"]


class RobotModel:
    """Pinocchio model and data of a robot, updated once per control tick.

    Attributes (valid after :meth:`update`):
        M: joint-space inertia matrix (nv, nv) [kg, kg m, kg m²].
        h: nonlinear effects :math:`C(q, v)v + g(q)` (nv,) [N, N m].
        com: centre of mass, world (3,) [m].
        vcom: COM velocity, world (3,) [m/s].
        J_com: COM Jacobian (3, nv).
        sole_placements_world: sole frame placements (pin.SE3), foot order.
        sole_positions: their origins, world (n_feet, 3) [m].
        sole_rotations: their orientations, sole to world (n_feet, 3, 3).
        J_soles: sole Jacobians, LOCAL_WORLD_ALIGNED, shape (n_feet, 6, nv).
        sole_drifts: :math:`\\dot J v` of each sole (classical acceleration at
            :math:`\\dot v = 0`), LOCAL_WORLD_ALIGNED, shape (n_feet, 6).
        sole_twists: :math:`J v` of each sole (origin velocity, angular velocity), (n_feet, 6).
        base_rotation: base orientation, body to world (3, 3).
        base_omega_world: base angular velocity in world axes (3,) [rad/s].
        base_frame_id: Pinocchio frame of the base body (``description.base_body``).
        J_base: base frame Jacobian, LOCAL_WORLD_ALIGNED (6, nv).
        base_drift: :math:`\\dot J_{base} v`, classical, LOCAL_WORLD_ALIGNED (6,) [m/s², rad/s²]
            (its angular part is 0 for a free-flyer root: :math:`\\omega = R\\,v_{3:6}`).
        A_G: centroidal momentum matrix (6, nv): :math:`h_G = A_G v` = (linear momentum [kg m/s],
            angular momentum about the COM [kg m²/s]), world axes.
        A_G_drift: :math:`\\dot A_G v`, the momentum rate at :math:`\\dot v = 0` (6,) [N, N m].
        com_drift: COM acceleration at :math:`\\dot v = 0`,
            :math:`\\dot J_{com} v = (\\dot A_G v)_{0:3} / m` (3,) [m/s²].
        actuated_q: q indices of the actuated joints, controller order (nj,).
        leg_v: per foot, the v indices of its leg's joints.
        leg_joint_index: per foot, the same joints' positions in controller order.

    The arrays are written in place by each update (``base_rotation``, ``base_omega_world`` and
    ``sole_placements_world`` are new objects); M, h, vcom, J_com and A_G are Pinocchio's own
    (views of ``data``, which only :meth:`update` runs the dynamics in).
    """

    def __init__(self, robot: Robot) -> None:
        self.robot = robot
        self.model: pin.Model = robot.pin_model
        self.data: pin.Data = self.model.createData()
        self.mass = float(pin.computeTotalMass(self.model))
        self.nv = self.model.nv
        self.sole_frame_ids = tuple(self.model.getFrameId(f) for f in SOLE_FRAMES)
        self.actuated_v = np.array(
            [
                self.model.joints[self.model.getJointId(j)].idx_v
                for j in robot.description.joint_names
            ]
        )
        # Per foot: velocity indices of its leg's joints, and their positions in controller order.
        self.leg_v: list[np.ndarray] = []
        self.leg_joint_index: list[np.ndarray] = []
        for fid in self.sole_frame_ids:
            chain = [j for j in self.model.supports[self.model.frames[fid].parentJoint] if j > 1]
            idx_v = [self.model.joints[j].idx_v for j in chain]
            self.leg_v.append(np.array(idx_v))
            self.leg_joint_index.append(
                np.array([int(np.where(self.actuated_v == iv)[0][0]) for iv in idx_v])
            )
        self.actuated_q = np.array(
            [
                self.model.joints[self.model.getJointId(j)].idx_q
                for j in robot.description.joint_names
            ]
        )
        base_body = robot.description.base_body
        if not self.model.existFrame(base_body, pin.FrameType.BODY):
            raise ModelError(f"{robot.name}: Pinocchio model has no base body frame {base_body!r}")
        self.base_frame_id = self.model.getFrameId(base_body, pin.FrameType.BODY)
        n_feet = len(SOLE_FRAMES)
        self._J_base = np.zeros((6, self.nv))
        self._base_drift = np.zeros(6)
        self._A_G_drift = np.zeros(6)
        self._com_drift = np.zeros(3)
        self._base_terms_current = True  # J_base, base_drift, A_G_drift, com_drift
        self._inv_mass = 1.0 / self.mass
        #: viscous damping of the actuated joints [N m s/rad] (read by Pinocchio from the model)
        self.joint_damping = np.asarray(self.model.damping)[self.actuated_v].copy()
        self.J_soles = np.zeros((n_feet, 6, self.nv))
        self.sole_drifts = np.zeros((n_feet, 6))
        self.sole_twists = np.zeros((n_feet, 6))
        # Sole placements as homogeneous matrices (n_feet, 4, 4): one copy out of Pinocchio per
        # sole; the positions and rotations are views of it.
        self._sole_homogeneous = np.zeros((n_feet, 4, 4))
        self.sole_positions = self._sole_homogeneous[:, :3, 3]
        self.sole_rotations = self._sole_homogeneous[:, :3, :3]
        self.sole_placements_world: list[pin.SE3] = []
        self.q = pin.neutral(self.model)
        self.v = np.zeros(self.nv)
        self.base_rotation = np.eye(3)
        self.base_omega_world = np.zeros(3)
        self.com = np.zeros(3)
        #: g(q) is computed in a data of its own: ``data`` keeps the last update's state.
        self._gravity_data = self.model.createData()
        # Read in place from Pinocchio's data (views, written by computeAllTerms only; the
        # momentum rate of _base_terms leaves them as they are, but not data.com, hence copied).
        self.h: np.ndarray = self.data.nle
        self.vcom: np.ndarray = self.data.vcom[0]
        self.J_com: np.ndarray = self.data.Jcom
        self.A_G: np.ndarray = self.data.Ag  # ccrba: Ag about the COM, world axes
        # Pinocchio's own COM and placements (a view and references, read each update).
        self._data_com = self.data.com[0]
        self._oMi = self.data.oMi
        # Checked here at a random state: computeAllTerms gives the whole, bitwise symmetric M
        # in Pinocchio 4 (M is then data.M itself; otherwise a copy whose lower triangle is
        # copied from the upper one each tick), and leaves the joints' accelerations at v̇ = 0
        # in data.a, as forwardKinematics(q, v, 0) would (else that pass is run each tick).
        rng = np.random.default_rng(0)
        q_test = pin.randomConfiguration(
            self.model, -np.ones(self.model.nq), np.ones(self.model.nq)
        )
        v_test = rng.normal(size=self.nv)
        pin.computeAllTerms(self.model, self.data, q_test, v_test)
        symmetric = np.array_equal(self.data.M, self.data.M.T)
        accelerations = [a.vector.copy() for a in self.data.a]
        self._zero_a = np.zeros(self.nv)
        pin.forwardKinematics(self.model, self.data, q_test, v_test, self._zero_a)
        self._zero_a_pass = not all(
            np.array_equal(a.vector, before)
            for a, before in zip(self.data.a, accelerations, strict=True)
        )
        self._lower = None if symmetric else np.tril_indices(self.nv, -1)
        self.M: np.ndarray = self.data.M if symmetric else np.zeros((self.nv, self.nv))
        for read_in_place in (self.M, self.h, self.vcom, self.J_com, self.A_G):
            read_in_place[...] = 0.0  # valid after update(), as every attribute

    @property
    def J_base(self) -> np.ndarray:
        """Base frame Jacobian, LOCAL_WORLD_ALIGNED (6, nv)."""
        if not self._base_terms_current:
            self._base_terms()
        return self._J_base

    @property
    def base_drift(self) -> np.ndarray:
        """:math:`\\dot J_{base} v`, classical, LOCAL_WORLD_ALIGNED (6,) [m/s², rad/s²]."""
        if not self._base_terms_current:
            self._base_terms()
        return self._base_drift

    @property
    def A_G_drift(self) -> np.ndarray:
        """:math:`\\dot A_G v`, the momentum rate at :math:`\\dot v = 0` (6,) [N, N m]."""
        if not self._base_terms_current:
            self._base_terms()
        return self._A_G_drift

    @property
    def com_drift(self) -> np.ndarray:
        """COM acceleration at :math:`\\dot v = 0` (3,) [m/s²]."""
        if not self._base_terms_current:
            self._base_terms()
        return self._com_drift

    def update(self, q: np.ndarray, v: np.ndarray) -> None:
        """Recompute every cached quantity at (q, v) in one Pinocchio pass (the base and
        momentum terms ``J_base``, ``base_drift``, ``A_G_drift``, ``com_drift`` at their first
        use after it, from the same pass)."""
        model, data = self.model, self.data
        self.q[:] = q
        self.v[:] = v
        pin.computeAllTerms(model, data, q, v)
        if self._lower is not None:  # a Pinocchio that fills the upper triangle only
            self.M[:] = data.M
            self.M[self._lower] = self.M.T[self._lower]
        self.com[:] = self._data_com
        if self._zero_a_pass:  # a Pinocchio whose computeAllTerms leaves no data.a at v̇ = 0
            pin.forwardKinematics(model, data, q, v, self._zero_a)
        homogeneous = self._sole_homogeneous
        J_soles, sole_drifts = self.J_soles, self.sole_drifts
        frame_jacobian, world_aligned = pin.getFrameJacobian, pin.LOCAL_WORLD_ALIGNED
        classical, placement = pin.getFrameClassicalAcceleration, pin.updateFramePlacement
        placements = []
        for k, fid in enumerate(self.sole_frame_ids):
            sole = placement(model, data, fid)  # a copy of data.oMf[fid] (the soles' only)
            placements.append(sole)
            homogeneous[k] = sole.homogeneous
            J_soles[k] = frame_jacobian(model, data, fid, world_aligned)
            # Drift J̇v of each sole: its classical acceleration at zero joint acceleration.
            sole_drifts[k] = classical(model, data, fid, world_aligned).vector
        np.matmul(J_soles, v, out=self.sole_twists)
        self.sole_placements_world = placements
        self.base_rotation = self._oMi[1].rotation.copy()
        self.base_omega_world = self.base_rotation @ v[3:6]
        self._base_terms_current = False

    def _base_terms(self) -> None:
        """The base Jacobian and drift, and the momentum rate at v̇ = 0, from the last update's
        pass (Pinocchio's data is as the update left it: no other computation runs in it)."""
        model, data, base = self.model, self.data, self.base_frame_id
        world_aligned = pin.LOCAL_WORLD_ALIGNED
        self._J_base[:] = pin.getFrameJacobian(model, data, base, world_aligned)
        self._base_drift[:] = pin.getFrameClassicalAcceleration(
            model, data, base, world_aligned
        ).vector
        # Same zero-acceleration kinematics: momentum rate at v̇ = 0 (overwrites data.h, data.f,
        # data.hg, data.com[0] with the same values of hg and COM up to round-off; the COM is
        # copied in the update, M, nle, Jcom, Ag and vcom are not written).
        self._A_G_drift[:] = pin.computeCentroidalMomentumTimeVariation(model, data).vector
        np.multiply(self._A_G_drift[:3], self._inv_mass, out=self._com_drift)
        self._base_terms_current = True

    def gravity(self, q: np.ndarray) -> np.ndarray:
        """Generalized gravity :math:`g(q)` (nv,)."""
        return pin.computeGeneralizedGravity(self.model, self._gravity_data, q).copy()
