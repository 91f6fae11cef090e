"""The YAML records and the library's parameter records they feed stay in step.

The config layer does not import the numerical library (reading a scenario must stay cheap), so
``IcpLayerConfig`` / ``SteppingConfig`` repeat the fields of ``BalanceParams`` / ``SteppingParams``
and ``wbc.config.task_stack.SOLVER_ALIASES`` repeats ``wbc.qp.solve.SOLVER_ALIASES``.
These tests fail when a field, a default or an alias drifts between the two.
"""

from __future__ import annotations

import dataclasses

import pytest

from wbc.balance.layer import BalanceParams
from wbc.balance.step_planner import StepLimits
from wbc.config.scenario import IcpLayerConfig, StepLimitsConfig, SteppingConfig
from wbc.config.task_stack import DEFAULT_SOLVER, SOLVER_ALIASES
from wbc.control.stepping import SteppingParams
from wbc.qp.solve import SOLVER_ALIASES as LIBRARY_ALIASES


@pytest.mark.parametrize(
    ("record", "params"),
    [
        (IcpLayerConfig, BalanceParams),
        (SteppingConfig, SteppingParams),
        (StepLimitsConfig, StepLimits),
    ],
)
def test_yaml_record_mirrors_params(record: type, params: type) -> None:
    library = {f.name: f for f in dataclasses.fields(params)}
    yaml_fields = record.model_fields
    # every YAML field exists in the library record (gravity stays a library constant)
    assert set(yaml_fields) <= set(library)
    assert set(library) - set(yaml_fields) <= {"g"}
    defaults = params()
    yaml_defaults = record()
    for name in yaml_fields:
        value = getattr(yaml_defaults, name)
        expected = getattr(defaults, name)
        if dataclasses.is_dataclass(expected):
            assert value.model_dump() == dataclasses.asdict(expected), name
        else:
            assert value == expected, name


def test_solver_aliases_mirror_the_solver_layer() -> None:
    assert dict(SOLVER_ALIASES) == dict(LIBRARY_ALIASES)
    assert DEFAULT_SOLVER not in SOLVER_ALIASES  # a qpsolvers name, not an alias
