"""Exception hierarchy of wbc.

Every error the library raises on purpose derives from :class:`WbcError`, so a caller (the CLI
above all) can catch one root class and print a one-line message instead of a traceback.
"""

from __future__ import annotations

from collections.abc import Mapping
from functools import partial
from typing import Any

__all__ = [
    "ConfigError",
    "ControllerStopped",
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


class ControllerStopped(WbcError):
    """The balance controller's failure policy gave up: no valid torques for too long.

    Raised by :meth:`wbc.control.balance_controller.BalanceController.compute` when the
    strategy kept failing (or the measured state stayed non-finite) through the retries, the
    held ticks and the safe mode that ``controller.failure`` allows. The message reads
    ``stopped by the failure policy at t = 1.234 s: <reason>``.

    Attributes:
        reason: what failed, for how long, and the key likely at fault (the message's tail).
        tick: control ticks since the controller's reset, this one included [-].
        t: time of the measurement of the stopping tick [s].
        phase: stepping phase of the last tick the stepping logic ran (``double_support``,
            ...), or None.
        level: priority level that failed (strict hierarchy), or None when not known.
        status: the last failure: solver status or exception text.
        key: the YAML key likely at fault (``controller.constraints.torque_limits.scale``), or
            None when no configuration key is suspected (a non-finite measurement).
        counts: ticks per outcome since the reset (``accept``, ``retry``, ``hold``, ``safe``,
            ``stop``), this one included.
    """

    def __init__(
        self,
        reason: str,
        *,
        tick: int,
        t: float,
        phase: str | None = None,
        level: int | None = None,
        status: str = "",
        key: str | None = None,
        counts: Mapping[str, int] | None = None,
    ) -> None:
        super().__init__(f"stopped by the failure policy at t = {t:.3f} s: {reason}")
        self.reason = reason
        self.tick = tick
        self.t = t
        self.phase = phase
        self.level = level
        self.status = status
        self.key = key
        self.counts = dict(counts or {})

    _FIELDS = ("tick", "t", "phase", "level", "status", "key", "counts")

    def __reduce__(self) -> tuple[Any, ...]:
        """Picklable (a run in another process): the keyword arguments travel too."""
        fields = {name: getattr(self, name) for name in self._FIELDS}
        return (partial(type(self), **fields), (self.reason,))

    def with_reason(self, reason: str) -> ControllerStopped:
        """The same stop with another reason (e.g. prefixed by where it happened)."""
        return type(self)(reason, **{name: getattr(self, name) for name in self._FIELDS})
