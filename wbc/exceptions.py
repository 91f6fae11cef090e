"""Exception hierarchy of wbc.

Every error the library raises on purpose derives from :class:`WbcError`, so a caller (the CLI
above all) can catch one root class and print a one-line message instead of a traceback.
"""

from __future__ import annotations

__all__ = [
    "ConfigError",
    "InfeasibleProblem",
    "ModelError",
    "SimulationDiverged",
    "SolverError",
    "WbcError",
]


class WbcError(Exception):
    """Root of every error raised on purpose by wbc."""


class ConfigError(WbcError):
    """A YAML file or a command-line value is invalid.

    The message names the file, the key path, the line and, where it applies, the allowed values.
    """


class ModelError(WbcError):
    """A robot model is unknown, missing or malformed."""


class InfeasibleProblem(WbcError):
    """A QP has no solution under its constraints."""


class SolverError(WbcError):
    """A QP solver is unknown, not installed, or failed."""


class SimulationDiverged(WbcError):
    """MuJoCo reported a divergence (NaN/Inf or a bad state) and would silently reset."""
