"""Correction wrench (eq. 12) and actuator wrench (eq. 15), about the COM, world axes.

A wrench here is ``(force, moment about the COM)`` [N, N m], shape (6,).

.. math::
   W_{corr,G} = \\begin{bmatrix} m\\ddot x_{GCOM} \\\\ 0 \\end{bmatrix}     \\quad (12)\\qquad
   W_{act} = W_{corr} - (W_{weight,G} + W_{dyn,G})                      \\quad (15)

The paper names :math:`W_{dyn,G}` "the dynamic wrench at the COM" without a formula. We take it
as what the legs must add so that the robot keeps the LIP's assumptions: the COM height held
(a PD on :math:`z_{COM}`) and the trunk kept upright with its angular velocity damped (a PD on
the base orientation). With :math:`W_{weight,G} = (m\\,g, 0)`, :math:`g = (0, 0, -9.81)`:

.. math::
   W_{act} = \\begin{bmatrix} F_{corr} + m\\,(9.81 + k_z (z^{ref} - z) - d_z \\dot z)\\,e_z \\\\
             k_R \\log(R^{ref} R^T) - d_R\\,\\omega \\end{bmatrix}
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from wbc.balance.polygon import ConvexPolygon

__all__ = ["actuator_wrench", "correction_wrench", "limit_to_support"]


def correction_wrench(force_xy: np.ndarray) -> np.ndarray:
    """Eq. (12): horizontal correction force at the COM, zero moment about it (6,)."""
    w = np.zeros(6)
    w[:2] = force_xy
    return w


def actuator_wrench(
    w_corr: np.ndarray,
    mass: float,
    com_z: float,
    comd_z: float,
    z_ref: float,
    rotation_world: np.ndarray,
    omega_world: np.ndarray,
    kz: float,
    dz: float,
    k_rot: float,
    d_rot: float,
    g: float = 9.81,
) -> np.ndarray:
    """Eq. (15): the wrench the stance legs must exert on the body at the COM (6,).

    Args:
        w_corr: correction wrench (6,).
        mass: total mass [kg].
        com_z, comd_z: COM height [m] and vertical velocity [m/s].
        z_ref: COM height to hold [m].
        rotation_world: trunk (base) orientation, body to world (3, 3).
        omega_world: trunk angular velocity, world axes [rad/s] (3,).
        kz, dz: height PD gains [1/s², 1/s].
        k_rot, d_rot: trunk orientation PD gains [N m/rad, N m s/rad].
        g: gravity [m/s²].
    """
    w = np.array(w_corr, dtype=float)
    w[2] += mass * (g + kz * (z_ref - com_z) - dz * comd_z)
    # Upright trunk, yaw kept: reference = the yaw-only part of the current orientation.
    yaw = np.arctan2(rotation_world[1, 0], rotation_world[0, 0])
    c, s = np.cos(yaw), np.sin(yaw)
    R_ref = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    w[3:] += k_rot * pin.log3(R_ref @ rotation_world.T) - d_rot * np.asarray(omega_world)
    return w


def limit_to_support(w_act: np.ndarray, com: np.ndarray, sp: ConvexPolygon) -> np.ndarray:
    """Keep the ground COP of :math:`W_{act}` inside the support polygon.

    The COP of a wrench (F, M) about the COM c is
    :math:`p = (c_x - (c_z F_x + M_y)/F_z,\\; c_y + (M_x - c_z F_y)/F_z)`. When the trunk moment and
    the correction force together ask for a COP outside ``sp``, the COP is put at its projection
    :math:`p'` and the horizontal force is recomputed from it, keeping the moment:
    :math:`F_x = ((c_x - p'_x) F_z - M_y)/c_z`, :math:`F_y = ((c_y - p'_y) F_z + M_x)/c_z`. The
    trunk is then kept upright first and the ICP correction gets the rest of the polygon (without
    this the trunk pitched 0.44 rad and the robot fell after the paper's second push).
    """
    fz = float(w_act[2])
    if fz <= 0.0:
        return w_act
    mx, my = float(w_act[3]), float(w_act[4])
    cz = float(com[2])
    cop = np.array([com[0] - (cz * w_act[0] + my) / fz, com[1] + (mx - cz * w_act[1]) / fz])
    if sp.contains(cop):
        return w_act
    p = sp.project(cop)
    out = np.array(w_act, dtype=float)
    out[0] = ((com[0] - p[0]) * fz - my) / cz
    out[1] = ((com[1] - p[1]) * fz + mx) / cz
    return out
