"""wbc: QP-based whole-body balance control of legged machines.

Implements the capture-point balance control of Huynh, Bidard and Chevallereau on a MuJoCo plant
with a Pinocchio model of the robot.
"""

from wbc.exceptions import (
    ConfigError,
    InfeasibleProblem,
    ModelError,
    SimulationDiverged,
    SolverError,
    WbcError,
)

__version__ = "0.1.0"

__all__ = [
    "ConfigError",
    "InfeasibleProblem",
    "ModelError",
    "SimulationDiverged",
    "SolverError",
    "WbcError",
    "__version__",
]
