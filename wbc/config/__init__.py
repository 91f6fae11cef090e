"""Configuration: YAML files read into validated, frozen records.

Every mistake in a file is reported as one :class:`~wbc.exceptions.ConfigError` line naming the
file, the key path, the line and, where it applies, the allowed values::

    tasks/stand.yaml:12: pushes[0].forse: unknown key; allowed keys: body, point, force, ...
"""

from wbc.config.scenario import (
    BalanceControllerConfig,
    ControlConfig,
    ControllerConfig,
    FallConfig,
    JointPdConfig,
    LogConfig,
    PushConfig,
    Scenario,
    StanceConfig,
    known_robot_names,
    load_scenario,
)
from wbc.config.task_stack import (
    ContactWrenchConeConfig,
    WbcQpConstraintsConfig,
    WbcQpTasksConfig,
    WrenchQpConstraintsConfig,
    WrenchQpTasksConfig,
    check_frames,
)
from wbc.config.validation import config_value_error, validate
from wbc.config.yaml_source import (
    ConfigSource,
    KeyPath,
    format_key_path,
    load_yaml,
    load_yaml_mapping,
)

__all__ = [
    "BalanceControllerConfig",
    "ConfigSource",
    "ContactWrenchConeConfig",
    "ControlConfig",
    "ControllerConfig",
    "FallConfig",
    "JointPdConfig",
    "KeyPath",
    "LogConfig",
    "PushConfig",
    "Scenario",
    "StanceConfig",
    "WbcQpConstraintsConfig",
    "WbcQpTasksConfig",
    "WrenchQpConstraintsConfig",
    "WrenchQpTasksConfig",
    "check_frames",
    "config_value_error",
    "format_key_path",
    "known_robot_names",
    "load_scenario",
    "load_yaml",
    "load_yaml_mapping",
    "validate",
]
