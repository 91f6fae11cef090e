"""The one place where MuJoCo and Pinocchio conventions meet.

Differences handled here:

* joint order: mapped by joint name (Pinocchio's MJCF parser may merge or reorder joints, so indices
  are never assumed equal);
* free-joint quaternion: MuJoCo ``qpos[3:7] = (w, x, y, z)``, Pinocchio ``q[3:7] = (x, y, z, w)``;
* free-joint velocity: MuJoCo's linear part is the base-origin velocity in the **world** frame and
  the angular part is in the **body** frame; Pinocchio has both in the body (local) frame:

  .. math:: v_{mj} = T\\,v_{pin}, \\qquad T = \\mathrm{blockdiag}(R, I_3, I_{n_j})

  with :math:`R` the base orientation (body to world). Hence, for the joint-space dynamics
  :math:`M_{mj}\\dot v_{mj} + h_{mj} = \\tau_{mj}` and :math:`\\dot v_{mj} = T\\dot v_{pin} +
  \\dot T v_{pin}`,

  .. math::
     M_{pin} = T^T M_{mj} T, \\qquad
     h_{pin} = T^T\\,(h_{mj} + M_{mj}\\,\\dot T v_{pin}), \\qquad
     \\tau_{pin} = T^T \\tau_{mj},

  where :math:`\\dot T v_{pin} = [R\\,(\\omega \\times v_{lin}); 0]` (body-frame
  :math:`\\omega, v_{lin}`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import mujoco
import numpy as np
import pinocchio as pin

from wbc.exceptions import ModelError

__all__ = ["JointMap"]


@dataclass(frozen=True)
class JointMap:
    """Index maps between MuJoCo ``qpos/qvel/ctrl`` and Pinocchio ``q/v``.

    Attributes:
        joint_names: actuated joints in controller order.
        mj_qpos: MuJoCo qpos address of each actuated joint, shape (nj,).
        mj_dof: MuJoCo dof address of each actuated joint, shape (nj,).
        pin_q: Pinocchio q index of each actuated joint, shape (nj,).
        pin_v: Pinocchio v index of each actuated joint, shape (nj,).
        mj_actuator: MuJoCo actuator id driving each joint, shape (nj,).
        mj_free_qpos: qpos address of the MuJoCo free joint.
        mj_free_dof: dof address of the MuJoCo free joint.
        nq, nv: sizes (equal on both sides).
    """

    joint_names: tuple[str, ...]
    mj_qpos: np.ndarray
    mj_dof: np.ndarray
    pin_q: np.ndarray
    pin_v: np.ndarray
    mj_actuator: np.ndarray
    mj_free_qpos: int
    mj_free_dof: int
    nq: int
    nv: int
    q_gather: np.ndarray
    v_gather: np.ndarray
    _vlin: np.ndarray = field(default_factory=lambda: np.zeros(3), repr=False, compare=False)

    @classmethod
    def build(
        cls, mj_model: mujoco.MjModel, pin_model: pin.Model, joint_names: tuple[str, ...]
    ) -> JointMap:
        """Map the joints by name.

        Raises:
            ModelError: sizes differ, no free joint, or a joint/actuator is missing on one side.
        """
        if mj_model.nv != pin_model.nv or mj_model.nq != pin_model.nq:
            raise ModelError(
                f"MuJoCo (nq={mj_model.nq}, nv={mj_model.nv}) and Pinocchio "
                f"(nq={pin_model.nq}, nv={pin_model.nv}) sizes differ"
            )
        free = [
            j for j in range(mj_model.njnt) if mj_model.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE
        ]
        if len(free) != 1:
            raise ModelError(f"expected one MuJoCo free joint, found {len(free)}")
        if pin_model.joints[1].shortname() != "JointModelFreeFlyer":
            raise ModelError("Pinocchio model's first joint is not a free flyer")
        mj_qpos, mj_dof, pin_q, pin_v, act = [], [], [], [], []
        for name in joint_names:
            jid = mujoco.mj_name2id(mj_model, mujoco.mjtObj.mjOBJ_JOINT, name)
            aid = mujoco.mj_name2id(mj_model, mujoco.mjtObj.mjOBJ_ACTUATOR, name)
            if jid < 0 or aid < 0:
                raise ModelError(f"MuJoCo model lacks joint or actuator {name!r}")
            if not pin_model.existJointName(name):
                raise ModelError(f"Pinocchio model lacks joint {name!r}")
            pj = pin_model.joints[pin_model.getJointId(name)]
            if pj.nv != 1:
                raise ModelError(f"joint {name!r} has nv={pj.nv} in Pinocchio (expected 1)")
            mj_qpos.append(mj_model.jnt_qposadr[jid])
            mj_dof.append(mj_model.jnt_dofadr[jid])
            pin_q.append(pj.idx_q)
            pin_v.append(pj.idx_v)
            act.append(aid)
        as_int = lambda x: np.asarray(x, dtype=np.intp)  # noqa: E731
        a, d = int(mj_model.jnt_qposadr[free[0]]), int(mj_model.jnt_dofadr[free[0]])
        # q_pin = qpos[q_gather]: position, quaternion (x, y, z) then w, joints.
        q_gather = np.zeros(pin_model.nq, dtype=np.intp)
        q_gather[:7] = [a, a + 1, a + 2, a + 4, a + 5, a + 6, a + 3]
        q_gather[pin_q] = mj_qpos
        # v_pin = qvel[v_gather], then the linear part rotated into the base frame.
        v_gather = np.zeros(pin_model.nv, dtype=np.intp)
        v_gather[:6] = np.arange(d, d + 6)
        v_gather[pin_v] = mj_dof
        return cls(
            joint_names=tuple(joint_names),
            mj_qpos=as_int(mj_qpos),
            mj_dof=as_int(mj_dof),
            pin_q=as_int(pin_q),
            pin_v=as_int(pin_v),
            mj_actuator=as_int(act),
            mj_free_qpos=int(mj_model.jnt_qposadr[free[0]]),
            mj_free_dof=int(mj_model.jnt_dofadr[free[0]]),
            nq=int(pin_model.nq),
            nv=int(pin_model.nv),
            q_gather=q_gather,
            v_gather=v_gather,
        )

    # --- configuration -------------------------------------------------------------------------
    def q_pin(self, qpos: np.ndarray) -> np.ndarray:
        """Pinocchio configuration (nq,) from MuJoCo ``qpos``."""
        return qpos[self.q_gather]

    def qpos_mj(self, q: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """MuJoCo ``qpos`` (nq,) from a Pinocchio configuration (quaternion normalised)."""
        qpos = np.zeros(self.nq) if out is None else out
        a = self.mj_free_qpos
        quat_xyzw = q[3:7] / np.linalg.norm(q[3:7])
        qpos[a : a + 3] = q[0:3]
        qpos[a + 3] = quat_xyzw[3]
        qpos[a + 4 : a + 7] = quat_xyzw[0:3]
        qpos[self.mj_qpos] = q[self.pin_q]
        return qpos

    # --- velocity ------------------------------------------------------------------------------
    @staticmethod
    def base_rotation(q: np.ndarray) -> np.ndarray:
        """Base orientation R (3, 3), body to world, from a Pinocchio configuration."""
        R = np.empty(9)
        mujoco.mju_quat2Mat(R, q[[6, 3, 4, 5]])  # MuJoCo's (w, x, y, z); normalises
        return R.reshape(3, 3)

    def v_pin(self, q: np.ndarray, qvel: np.ndarray) -> np.ndarray:
        """Pinocchio velocity (nv,) from MuJoCo ``qvel``: :math:`v_{pin} = T^{-1} v_{mj}`."""
        v = qvel[self.v_gather]
        # R^T v_lin: rotate by the conjugate quaternion (MuJoCo's w, x, y, z order).
        mujoco.mju_rotVecQuat(self._vlin, v[0:3], self._conjugate_wxyz(q))
        v[0:3] = self._vlin
        return v

    @staticmethod
    def _conjugate_wxyz(q: np.ndarray) -> np.ndarray:
        w, x, y, z = q[6], q[3], q[4], q[5]
        norm = (w * w + x * x + y * y + z * z) ** 0.5
        return np.array([w / norm, -x / norm, -y / norm, -z / norm])

    def qvel_mj(self, q: np.ndarray, v: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """MuJoCo ``qvel`` (nv,) from a Pinocchio velocity: :math:`v_{mj} = T v_{pin}`."""
        qvel = np.zeros(self.nv) if out is None else out
        d = self.mj_free_dof
        qvel[d : d + 3] = self.base_rotation(q) @ v[0:3]
        qvel[d + 3 : d + 6] = v[3:6]
        qvel[self.mj_dof] = v[self.pin_v]
        return qvel

    # --- dynamics ------------------------------------------------------------------------------
    def velocity_transform(self, q: np.ndarray) -> np.ndarray:
        """T (nv, nv), :math:`v_{mj} = T v_{pin}`: rows in MuJoCo order, columns in Pinocchio's."""
        T = np.zeros((self.nv, self.nv))
        d = self.mj_free_dof
        T[d : d + 3, 0:3] = self.base_rotation(q)
        T[d + 3 : d + 6, 3:6] = np.eye(3)
        T[self.mj_dof, self.pin_v] = 1.0
        return T

    def mass_matrix_pin(self, q: np.ndarray, M_mj: np.ndarray) -> np.ndarray:
        """:math:`M_{pin} = T^T M_{mj} T` (nv, nv)."""
        T = self.velocity_transform(q)
        return T.T @ M_mj @ T

    def bias_pin(
        self, q: np.ndarray, v: np.ndarray, M_mj: np.ndarray, h_mj: np.ndarray
    ) -> np.ndarray:
        """:math:`h_{pin} = T^T (h_{mj} + M_{mj} \\dot T v_{pin})` (nv,)."""
        T = self.velocity_transform(q)
        Tdot_v = np.zeros(self.nv)
        d = self.mj_free_dof
        Tdot_v[d : d + 3] = self.base_rotation(q) @ np.cross(v[3:6], v[0:3])
        return T.T @ (h_mj + M_mj @ Tdot_v)
