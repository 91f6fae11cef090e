"""Initial stances: a standing configuration with both soles flat on the ground at given places.

The feet configuration (side by side, staggered) is a property of the stance, not of the model.
:func:`compute_stance` solves the inverse kinematics by damped Gauss-Newton on the configuration
manifold (``pin.integrate``), stacking

* both sole frames at their targets (6 + 6 rows, exact at convergence),
* the base upright (3 rows),
* the COM's ground projection at the centre of the two soles (2 rows),
* a pull of the joints toward the robot's standing posture, in the null space of the rows above.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from wbc.exceptions import ModelError
from wbc.model.description import SOLE_FRAMES
from wbc.model.robot import Robot

__all__ = ["Stance", "compute_stance", "sole_targets"]


@dataclass(frozen=True)
class Stance:
    """A solved stance.

    Attributes:
        q: Pinocchio configuration (nq,).
        sole_positions_world: sole frame origins (n_feet, 3) [m], foot order.
    """

    q: np.ndarray
    sole_positions_world: np.ndarray


def sole_targets(width: float, stagger: float) -> np.ndarray:
    """Sole centres (2, 3): left at :math:`(s/2, w/2, 0)`, right at :math:`(-s/2, -w/2, 0)` [m].

    Args:
        width: lateral distance between sole centres [m].
        stagger: forward offset of the left sole relative to the right [m].
    """
    return np.array([[stagger / 2, width / 2, 0.0], [-stagger / 2, -width / 2, 0.0]])


def compute_stance(
    robot: Robot,
    width: float,
    stagger: float = 0.0,
    tolerance: float = 1e-10,
    max_iterations: int = 200,
) -> Stance:
    """Standing configuration: flat soles at :func:`sole_targets`, the COM above their centre.

    Raises:
        ModelError: the IK does not converge (feet out of reach).
    """
    model = robot.pin_model
    data = model.createData()
    q = robot.standing_configuration()
    q_posture = q.copy()
    targets = [pin.SE3(np.eye(3), p) for p in sole_targets(width, stagger)]
    centre = sole_targets(width, stagger).mean(axis=0)
    frame_ids = [model.getFrameId(f) for f in SOLE_FRAMES]
    # Start with the soles on the ground under the base.
    pin.framesForwardKinematics(model, data, q)
    q[2] -= min(data.oMf[f].translation[2] for f in frame_ids)
    joints = np.arange(6, model.nv)
    posture_gain = 0.2
    for _ in range(max_iterations):
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        com = pin.centerOfMass(model, data, q)
        rows, errors = [], []
        for fid, target in zip(frame_ids, targets, strict=True):
            err = pin.log6(data.oMf[fid].actInv(target)).vector  # local error
            J = pin.getFrameJacobian(model, data, fid, pin.LOCAL)
            rows.append(J)
            errors.append(err)
        R_base = data.oMi[1].rotation
        errors.append(pin.log3(R_base.T))
        rows.append(np.hstack([np.zeros((3, 3)), np.eye(3), np.zeros((3, model.nv - 6))]))
        J_com = pin.jacobianCenterOfMass(model, data, q)
        errors.append(centre[:2] - com[:2])
        rows.append(J_com[:2])
        hard_error = np.concatenate(errors)
        A = np.vstack(rows)
        A_pinv = np.linalg.pinv(A)
        posture_step = np.zeros(model.nv)
        posture_step[joints] = posture_gain * pin.difference(model, q, q_posture)[joints]
        # Hard rows by Gauss-Newton; the posture pull only in their null space.
        dq = A_pinv @ hard_error + (np.eye(model.nv) - A_pinv @ A) @ posture_step
        q = pin.integrate(model, q, dq)
        if np.linalg.norm(hard_error) < tolerance:
            break
    else:
        raise ModelError(
            f"{robot.name}: no stance with width {width} m and stagger {stagger} m "
            f"(IK residual {np.linalg.norm(hard_error):.2e})"
        )
    pin.framesForwardKinematics(model, data, q)
    positions = np.array([data.oMf[f].translation.copy() for f in frame_ids])
    return Stance(q=q, sole_positions_world=positions)
