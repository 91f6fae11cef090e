"""Test helpers: random states and central finite differences on the configuration manifold.

Everything here uses its own ``pin.Data`` and plain kinematics (no RobotModel), so that the
tasks' Jacobians and drift terms are checked against independent computations.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pinocchio as pin

ROBOTS = ("exo12", "talos_legs")


def random_state(model: pin.Model, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Random base pose, joint angles uniform inside their limits, random velocity."""
    q = pin.neutral(model)
    q[:3] = rng.uniform(-0.5, 0.5, 3) + np.array([0.0, 0.0, 0.9])
    quat = rng.standard_normal(4)
    q[3:7] = quat / np.linalg.norm(quat)  # x, y, z, w
    low, high = model.lowerPositionLimit[7:], model.upperPositionLimit[7:]
    q[7:] = rng.uniform(low, high)
    v = rng.standard_normal(model.nv)
    return q, v


def configuration_derivative(
    model: pin.Model,
    q: np.ndarray,
    direction: np.ndarray,
    value: Callable[[np.ndarray], np.ndarray],
    eps: float = 1e-6,
    rotation: bool = False,
) -> np.ndarray:
    """d/dt value(q ⊕ t·direction) at t = 0, central differences.

    For ``rotation=True`` value returns a rotation matrix R(q) and the result is the angular
    velocity in world axes, :math:`\\log(R(q^+) R(q^-)^T) / (2\\varepsilon)`.
    """
    plus = value(pin.integrate(model, q, eps * direction))
    minus = value(pin.integrate(model, q, -eps * direction))
    if rotation:
        return pin.log3(plus @ minus.T) / (2.0 * eps)
    return (plus - minus) / (2.0 * eps)


def fd_jacobian(
    model: pin.Model,
    q: np.ndarray,
    value: Callable[[np.ndarray], np.ndarray],
    rotation: bool = False,
    eps: float = 1e-6,
) -> np.ndarray:
    """Column k: derivative of value along q ⊕ t e_k, for every k (m, nv)."""
    columns = [
        configuration_derivative(model, q, e, value, eps, rotation) for e in np.eye(model.nv)
    ]
    return np.array(columns).T


def fd_drift(
    model: pin.Model,
    q: np.ndarray,
    v: np.ndarray,
    rate: Callable[[np.ndarray, np.ndarray], np.ndarray],
    eps: float = 1e-6,
) -> np.ndarray:
    """d/dt rate(q(t), v) along q(t) = q ⊕ t v (constant v): the drift :math:`\\dot J v`."""
    return (
        rate(pin.integrate(model, q, eps * v), v) - rate(pin.integrate(model, q, -eps * v), v)
    ) / (2.0 * eps)


def assert_close(actual: np.ndarray, expected: np.ndarray, rtol: float = 1e-5) -> None:
    """Relative agreement, scaled by the largest entry of ``expected`` (at least 1)."""
    scale = max(1.0, float(np.max(np.abs(expected))))
    error = float(np.max(np.abs(np.asarray(actual) - np.asarray(expected))))
    if error > rtol * scale:
        raise AssertionError(f"max error {error:.3e} > {rtol:.0e} x scale {scale:.3e}")


def brute_force_com(model: pin.Model, data: pin.Data, q: np.ndarray) -> np.ndarray:
    """COM (3,) as the mass-weighted mean of the bodies' COMs, from joint placements."""
    pin.forwardKinematics(model, data, q)
    total, weighted = 0.0, np.zeros(3)
    for i in range(1, model.njoints):
        inertia = model.inertias[i]
        weighted += inertia.mass * data.oMi[i].act(inertia.lever)
        total += inertia.mass
    return weighted / total


def brute_force_momentum(
    model: pin.Model, data: pin.Data, q: np.ndarray, v: np.ndarray
) -> np.ndarray:
    """(linear momentum, angular momentum about the COM) (6,), world axes, body by body."""
    pin.forwardKinematics(model, data, q, v)
    com = brute_force_com(model, data, q)
    pin.forwardKinematics(model, data, q, v)
    p, L = np.zeros(3), np.zeros(3)
    for i in range(1, model.njoints):
        inertia = model.inertias[i]
        placement = data.oMi[i]
        twist_world = placement.act(data.v[i])  # spatial velocity, world frame, at the origin
        c_i = placement.act(inertia.lever)
        omega = twist_world.angular
        velocity_c = twist_world.linear + np.cross(omega, c_i)
        R = placement.rotation
        p += inertia.mass * velocity_c
        L += R @ inertia.inertia @ R.T @ omega + inertia.mass * np.cross(c_i - com, velocity_c)
    return np.concatenate([p, L])
