"""Configuration: every parameter record, defined once, and YAML files read into them.

The records (:mod:`~wbc.config.balance`, :mod:`~wbc.config.stepping`, :mod:`~wbc.config.cone`,
:mod:`~wbc.config.tasks`, :mod:`~wbc.config.constraints`, :mod:`~wbc.config.strategies`,
:mod:`~wbc.config.scenario`) are frozen pydantic models with their bounds on the fields; the
library's objects take them as they are. This package imports no NumPy, Pinocchio or solver.
Every mistake in a file is one :class:`~wbc.exceptions.ConfigError` line naming the file, the
line, the key path and, where it applies, the allowed values::

    tasks/stand.yaml:12: pushes[0].forse: unknown key; allowed keys: body, point, force, ...
"""

from wbc.config.balance import BalanceParams, StepLimits
from wbc.config.cone import ConeParams
from wbc.config.failure import FailurePolicyParams
from wbc.config.scenario import Scenario, check_frames, load_scenario
from wbc.config.stepping import SteppingParams
from wbc.config.strategies import AlphaSplitConfig, WbcQpConfig, WrenchQpConfig
from wbc.config.validation import validate
from wbc.config.yaml_source import ConfigSource, load_yaml

__all__ = [
    "AlphaSplitConfig",
    "BalanceParams",
    "ConeParams",
    "ConfigSource",
    "FailurePolicyParams",
    "Scenario",
    "StepLimits",
    "SteppingParams",
    "WbcQpConfig",
    "WrenchQpConfig",
    "check_frames",
    "load_scenario",
    "load_yaml",
    "validate",
]
