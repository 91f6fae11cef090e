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

import math
from collections.abc import Sequence
from typing import Protocol

import numpy as np
import pinocchio as pin

__all__ = [
    "SupportRegion",
    "actuator_wrench",
    "actuator_wrench_values",
    "correction_wrench",
    "limit_to_support",
    "limit_to_support_values",
]


class SupportRegion(Protocol):
    """Where a COP may be: a :class:`~wbc.balance.polygon.ConvexPolygon` or the realisable set
    :class:`~wbc.balance.geometry.RealisableCop`, queried on Python floats [m]."""

    def contains_xy(self, x: float, y: float) -> bool: ...

    def project_xy(self, x: float, y: float) -> tuple[float, float]: ...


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
    """Eq. (15): the wrench the stance legs must exert on the body at the COM (6,)
    (:func:`actuator_wrench_values` as an array).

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
    omega = np.asarray(omega_world, dtype=float).tolist()
    w_act = actuator_wrench_values(
        (0.0, 0.0), mass, com_z, comd_z, z_ref, rotation_world, omega, kz, dz, k_rot, d_rot, g
    )
    return np.asarray(w_corr, dtype=float) + np.array(w_act)


def actuator_wrench_values(
    force_xy: tuple[float, float],
    mass: float,
    com_z: float,
    comd_z: float,
    z_ref: float,
    rotation_world: np.ndarray,
    omega_world: Sequence[float],
    kz: float,
    dz: float,
    k_rot: float,
    d_rot: float,
    g: float = 9.81,
) -> list[float]:
    """Eq. (15) for the correction wrench of eq. (12) with the force ``force_xy`` [N]: six
    Python floats (force, moment) [N, N m]; the other arguments as in :func:`actuator_wrench`
    (``omega_world`` as three floats)."""
    f_z = mass * (g + kz * (z_ref - com_z) - dz * comd_z)
    # Upright trunk, yaw kept: reference = the yaw-only part of the current orientation.
    yaw = np.arctan2(rotation_world[1, 0], rotation_world[0, 0])
    c, s = math.cos(yaw), math.sin(yaw)
    R_ref = np.array(((c, -s, 0.0), (s, c, 0.0), (0.0, 0.0, 1.0)))
    lx, ly, lz = pin.log3(R_ref @ rotation_world.T).tolist()
    ox, oy, oz = omega_world
    return [
        force_xy[0],
        force_xy[1],
        f_z,
        k_rot * lx - d_rot * ox,
        k_rot * ly - d_rot * oy,
        k_rot * lz - d_rot * oz,
    ]


def limit_to_support(w_act: np.ndarray, com: np.ndarray, sp: SupportRegion) -> np.ndarray:
    """Keep the ground COP of :math:`W_{act}` inside the support polygon
    (:func:`limit_to_support_values` as an array (6,))."""
    return np.array(limit_to_support_values(np.asarray(w_act, float).tolist(), com, sp))


def limit_to_support_values(
    w_act: list[float], com: Sequence[float], sp: SupportRegion
) -> list[float]:
    """Keep the ground COP of :math:`W_{act}` (six Python floats) inside the support polygon.

    The COP of a wrench (F, M) about the COM c is
    :math:`p = (c_x - (c_z F_x + M_y)/F_z,\\; c_y + (M_x - c_z F_y)/F_z)`. When the trunk moment and
    the correction force together ask for a COP outside ``sp``, the COP is put at its projection
    :math:`p'` and the horizontal force is recomputed from it, keeping the moment:
    :math:`F_x = ((c_x - p'_x) F_z - M_y)/c_z`, :math:`F_y = ((c_y - p'_y) F_z + M_x)/c_z`. The
    trunk is then kept upright first and the ICP correction gets the rest of the polygon (without
    this the trunk pitched 0.44 rad and the robot fell after the paper's second push). Returns
    ``w_act`` itself when its COP is inside, else a new list.
    """
    fx, fy, fz, mx, my, _ = w_act
    if fz <= 0.0:
        return w_act
    cx, cy, cz = com[0], com[1], com[2]
    cop_x, cop_y = cx - (cz * fx + my) / fz, cy + (mx - cz * fy) / fz
    if sp.contains_xy(cop_x, cop_y):
        return w_act
    px, py = sp.project_xy(cop_x, cop_y)
    return [((cx - px) * fz - my) / cz, ((cy - py) * fz + mx) / cz, *w_act[2:]]
