"""Constraints of the whole-body QP: dynamics (equality), contact wrench cones (inequalities),
torque and joint-acceleration limits (variable bounds). Shapes never change across phases."""

from wbc.constraints.contact_wrench_cone import ContactWrenchCone
from wbc.constraints.dynamics import DynamicsConstraint
from wbc.constraints.joint_acceleration_limits import JointAccelerationLimits
from wbc.constraints.torque_limits import TorqueLimits

__all__ = ["ContactWrenchCone", "DynamicsConstraint", "JointAccelerationLimits", "TorqueLimits"]
