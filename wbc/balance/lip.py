"""Linear inverted pendulum (LIP) and instantaneous capture point (ICP), eqs. (2)–(13) of the paper.

All points are ground-plane vectors (2,) [m] in world x, y; :math:`\\omega_0 = \\sqrt{g/z_{COM}}`
[1/s]. Under the LIP (constant COM height, torque-free COP):

.. math::
   \\ddot x = \\omega_0^2 (x - p)                 \\quad (3)\\qquad
   \\xi = x + \\dot x / \\omega_0                  \\quad (2)\\qquad
   \\dot x = -\\omega_0 (x - \\xi)                 \\quad (4)\\qquad
   \\dot \\xi = \\omega_0 (\\xi - p)               \\quad (5)

with :math:`x` the ground projection of the COM, :math:`p` the COP, :math:`\\xi` the ICP.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = [
    "GRAVITY",
    "com_acceleration",
    "com_extrapolate_xy",
    "cop_for_icp_rate",
    "cop_for_icp_rate_xy",
    "correction_force",
    "correction_force_xy",
    "icp",
    "icp_extrapolate",
    "icp_with_angular_momentum",
    "omega0",
    "touchdown_gain",
]

#: Gravitational acceleration [m/s²] (magnitude).
GRAVITY = 9.81


def omega0(z_com: float, g: float = GRAVITY) -> float:
    """Natural frequency of the LIP, :math:`\\omega_0 = \\sqrt{g / z_{COM}}` [1/s].

    Args:
        z_com: COM height above the ground [m], > 0.
        g: gravity [m/s²].
    """
    if z_com <= 0.0:
        raise ValueError(f"COM height must be > 0, got {z_com}")
    return math.sqrt(g / z_com)


def icp(com_xy: np.ndarray, comd_xy: np.ndarray, w0: float) -> np.ndarray:
    """ICP, eq. (2)/(6): :math:`\\xi = x + \\dot x / \\omega_0` [m]."""
    return np.asarray(com_xy) + np.asarray(comd_xy) / w0


def icp_with_angular_momentum(
    com_xy: tuple[float, float],
    comd_xy: tuple[float, float],
    angular_momentum: tuple[float, float],
    mass: float,
    z_com: float,
    w0: float,
) -> tuple[float, float]:
    """ICP with the centroidal angular momentum folded in [m] (``icp.momentum: centroidal``).

    With a centroidal angular momentum L [kg m²/s] (about the COM, world axes) the moment
    balance about the COM at constant height gives, per ground axis,

    .. math::
       m\\ddot x = m\\omega_0^2 (x - p) - \\dot L_y / z, \\qquad
       m\\ddot y = m\\omega_0^2 (y - p_y) + \\dot L_x / z

    so :math:`m\\dot x + L_y / z` (and :math:`m\\dot y - L_x / z`) changes only through the COP,
    as the LIP's momentum does: bringing the body's spin to rest through the ground adds
    :math:`(L_y, -L_x)/(m z)` to the COM velocity. The ICP of that velocity,

    .. math:: \\xi = x + \\bigl(\\dot x + (L_y, -L_x)/(m z)\\bigr)/\\omega_0,

    is where the COP must go to stop the robot once L is removed (exactly so for a quick
    removal; L left for a time T moves it by :math:`-\\int L/(m z)` dt, toward eq. (2)'s).
    With L = 0 it is eq. (2).
    """
    scale = 1.0 / (mass * z_com)
    return (
        com_xy[0] + (comd_xy[0] + scale * angular_momentum[1]) / w0,
        com_xy[1] + (comd_xy[1] - scale * angular_momentum[0]) / w0,
    )


def icp_extrapolate(icp_t0: np.ndarray, cop: np.ndarray, w0: float, t: float) -> np.ndarray:
    """ICP after time t under a constant COP, eq. (7) (closed form of eq. 5) [m].

    .. math:: \\xi(t_0 + t) = (\\xi(t_0) - p)\\, e^{\\omega_0 t} + p
    """
    cop = np.asarray(cop)
    return (np.asarray(icp_t0) - cop) * math.exp(w0 * t) + cop


def com_extrapolate_xy(
    x: float, y: float, vx: float, vy: float, cop_x: float, cop_y: float, w0: float, t: float
) -> tuple[float, float]:
    """Horizontal COM (x, y) [m] after time t [s] of the LIP, eq. (3), with the COP held at
    (cop_x, cop_y) [m], from the COM (x, y) [m] and its velocity (vx, vy) [m/s]:

    .. math:: c(t) = p + (c_0 - p)\\cosh(\\omega_0 t) + \\frac{\\dot c_0}{\\omega_0}
        \\sinh(\\omega_0 t)
    """
    ch, sh = math.cosh(w0 * t), math.sinh(w0 * t)
    return (
        cop_x + (x - cop_x) * ch + vx / w0 * sh,
        cop_y + (y - cop_y) * ch + vy / w0 * sh,
    )


def cop_for_icp_rate(
    icp_xy: np.ndarray, icp_desired: np.ndarray, w0: float, k_icp: float
) -> np.ndarray:
    """COP that makes the ICP follow :math:`\\dot\\xi = K(\\xi^d - \\xi)` (eq. 8), eq. (10) [m].

    .. math:: p = \\xi - \\frac{K_{ICP}}{\\omega_0}(\\xi^d - \\xi)

    Not yet projected onto the support polygon (the caller does that).
    """
    (x, y), (x_d, y_d) = np.asarray(icp_xy, float).tolist(), np.asarray(icp_desired, float).tolist()
    return np.array(cop_for_icp_rate_xy(x, y, x_d, y_d, w0, k_icp))


def cop_for_icp_rate_xy(
    x: float, y: float, x_d: float, y_d: float, w0: float, k_icp: float
) -> tuple[float, float]:
    """:func:`cop_for_icp_rate` on Python floats: the COP for the ICP (x, y) and the desired
    ICP (x_d, y_d) [m], :math:`p = \\xi - (K_{ICP}/\\omega_0)(\\xi^d - \\xi)`."""
    if k_icp <= 0.0:
        raise ValueError(f"K_ICP must be > 0 (eq. 10), got {k_icp}")
    gain = k_icp / w0
    return x - gain * (x_d - x), y - gain * (y_d - y)


def com_acceleration(com_xy: np.ndarray, cop: np.ndarray, w0: float) -> np.ndarray:
    """Horizontal COM acceleration the COP creates, eq. (3)/(11) [m/s²].

    .. math:: \\ddot x = \\omega_0^2 (x - p)
    """
    return w0 * w0 * (np.asarray(com_xy) - np.asarray(cop))


def correction_force(
    mass: float, com_xy: np.ndarray, cop: np.ndarray, z_com: float, g: float = GRAVITY
) -> np.ndarray:
    """Horizontal correction force at the COM, eq. (13) [N], shape (2,).

    .. math:: F_{corr} = m\\ddot x = \\frac{m g}{z_{COM}} (x - p)
    """
    (x, y), (cop_x, cop_y) = np.asarray(com_xy, float).tolist(), np.asarray(cop, float).tolist()
    return np.array(correction_force_xy(mass, x, y, cop_x, cop_y, z_com, g))


def correction_force_xy(
    mass: float, x: float, y: float, cop_x: float, cop_y: float, z_com: float, g: float = GRAVITY
) -> tuple[float, float]:
    """:func:`correction_force` on Python floats, for the COM ground point (x, y) and the COP
    [m]: :math:`F_{corr} = (m g / z_{COM}) (x - p)` [N]."""
    if z_com <= 0.0:
        raise ValueError(f"COM height must be > 0, got {z_com}")
    stiffness = mass * g / z_com
    return stiffness * (x - cop_x), stiffness * (y - cop_y)


def touchdown_gain(w0: float, time_left: float, k_max: float) -> float:
    """Gain :math:`K_{ICP}` of eq. (10) that brings the ICP to the target at touchdown [1/s].

    With the COP held at :math:`p` for the time :math:`T` left before touchdown, eq. (7) gives
    :math:`\\xi(T) = (\\xi - p) e^{\\omega_0 T} + p`; asking :math:`\\xi(T) = \\xi^{(d)}` gives
    :math:`p = \\xi - (\\xi^{(d)} - \\xi)/(e^{\\omega_0 T} - 1)`, which is eq. (10) with

    .. math:: K_{ICP} = \\frac{\\omega_0}{e^{\\omega_0 T} - 1}

    Recomputed every tick from the measured ICP, this closes eq. (7)'s open-loop hold. The gain
    grows without bound as :math:`T \\to 0`; it is capped at ``k_max`` (the layer's
    :math:`K_{ICP}`), which it also is once the touchdown time has passed.

    Args:
        w0: LIP frequency [1/s].
        time_left: time to the planned touchdown T [s].
        k_max: largest gain [1/s].
    """
    if time_left <= 0.0:
        return k_max
    x = w0 * time_left
    if x > 700.0:  # e^x overflows: the gain is 0 to double precision
        return 0.0
    return min(k_max, w0 / math.expm1(x))
