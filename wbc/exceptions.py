"""Exception hierarchy of wbc.

Every error the library raises on purpose derives from :class:`WbcError`, so a caller (the CLI
above all) can catch one root class and print a one-line message instead of a traceback.
"""

from __future__ import annotations

__all__ = [
    "ConfigError",
    "InfeasibleProblem",
    "ModelError",
    "ReferenceNotSet",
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


class ReferenceNotSet(WbcError):
    """A task was updated before its reference was ever set.

    Every task of :mod:`wbc.tasks` follows one policy: :meth:`~wbc.tasks.base.Task.update` of an
    active task raises this until the task's ``set_reference(...)`` has been called once (with
    no arguments where each task documents a neutral reference: hold, zero or upright).
    """


class SolverError(WbcError):
    """A QP solver is unknown, not installed, or failed."""


class SimulationDiverged(WbcError):
    """MuJoCo reported a divergence (NaN/Inf or a bad state) and would silently reset."""
