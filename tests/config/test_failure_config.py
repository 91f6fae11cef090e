"""The ``controller.failure`` section: defaults, every strategy takes it, one-line located errors.

Mistakes go through ``wbc validate`` (exit status 2, one stderr line naming the file, the line,
the key path and what was expected), as in ``test_task_stack.py``.
"""

from __future__ import annotations

import textwrap
from pathlib import Path

import pytest

from wbc.cli import main
from wbc.config.failure import FailurePolicyParams
from wbc.config.scenario import load_scenario
from wbc.config.strategies import STRATEGIES, AlphaSplitConfig, WbcQpConfig, WrenchQpConfig

SCENARIO = """\
robot: exo12
duration: 1.0
controller:
  type: balance
  strategy: {strategy}
  failure:
    retry_cold: false
    hold_ticks: 5
    safe_mode_ticks: null
    safe_damping: 8.0
    max_iter: 200
    time_limit: 0.0005
"""

DEFAULTS = {
    "retry_cold": True,
    "hold_ticks": 20,
    "safe_mode_ticks": 500,
    "safe_damping": 20.0,
    "max_iter": None,
    "time_limit": None,
}


def write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "scenario.yaml"
    path.write_text(textwrap.dedent(text), encoding="utf-8")
    return path


def line_of(text: str, needle: str) -> int:
    return next(i for i, line in enumerate(text.splitlines(), 1) if needle in line)


def test_defaults() -> None:
    assert FailurePolicyParams().model_dump() == DEFAULTS
    for record in (AlphaSplitConfig, WrenchQpConfig, WbcQpConfig):
        assert record().failure == FailurePolicyParams()


@pytest.mark.parametrize("strategy", STRATEGIES)
def test_every_strategy_reads_the_section(tmp_path: Path, strategy: str) -> None:
    controller = load_scenario(write(tmp_path, SCENARIO.format(strategy=strategy))).controller
    assert controller.strategy == strategy
    assert controller.failure.model_dump() == {  # type: ignore[union-attr]
        "retry_cold": False,
        "hold_ticks": 5,
        "safe_mode_ticks": None,
        "safe_damping": 8.0,
        "max_iter": 200,
        "time_limit": 0.0005,
    }


def test_empty_section_keeps_the_defaults(tmp_path: Path) -> None:
    text = SCENARIO.format(strategy="wbc_qp").split("  failure:")[0] + "  failure:\n"
    controller = load_scenario(write(tmp_path, text)).controller
    assert controller.failure == FailurePolicyParams()  # type: ignore[union-attr]


def test_record_is_frozen() -> None:
    params = FailurePolicyParams(hold_ticks=0, safe_mode_ticks=0)
    with pytest.raises(ValueError):
        params.hold_ticks = 3  # type: ignore[misc]


@pytest.mark.parametrize(
    ("old", "new", "key", "expected"),
    [
        ("hold_ticks: 5", "hold_ticks: -1", "hold_ticks", "expected an integer >= 0, got -1"),
        ("hold_ticks: 5", "hold_ticks: 2.5", "hold_ticks", "expected an integer >= 0, got 2.5"),
        (
            "safe_mode_ticks: null",
            "safe_mode_ticks: -3",
            "safe_mode_ticks",
            "expected an integer >= 0, got -3",
        ),
        (
            "safe_damping: 8.0",
            "safe_damping: -1.0",
            "safe_damping",
            "expected a number >= 0, got -1.0",
        ),
        ("max_iter: 200", "max_iter: 0", "max_iter", "expected an integer >= 1, got 0"),
        (
            "time_limit: 0.0005",
            "time_limit: 0",
            "time_limit",
            "expected a number > 0, got 0",
        ),
        (
            "time_limit: 0.0005",
            "time_limit: fast",
            "time_limit",
            "expected a number > 0, got 'fast'",
        ),
        (
            "retry_cold: false",
            "retry_cold: maybe",
            "retry_cold",
            "expected true or false, got 'maybe'",
        ),
        (
            "hold_ticks: 5",
            "hold: 5",
            "hold",
            "unknown key; allowed keys: retry_cold, hold_ticks, safe_mode_ticks, safe_damping, "
            "max_iter, time_limit",
        ),
    ],
    ids=[
        "hold-negative",
        "hold-not-int",
        "safe-negative",
        "damping-negative",
        "max-iter-zero",
        "time-limit-zero",
        "time-limit-wrong-type",
        "retry-not-bool",
        "unknown-key",
    ],
)
@pytest.mark.parametrize("strategy", ["alpha_split", "wbc_qp"])
def test_mistake_is_one_located_line(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    strategy: str,
    old: str,
    new: str,
    key: str,
    expected: str,
) -> None:
    base = SCENARIO.format(strategy=strategy)
    assert old in base
    text = base.replace(old, new)
    path = write(tmp_path, text)
    assert main(["validate", str(path)]) == 2
    captured = capsys.readouterr()
    err = captured.err.strip()
    assert len(err.splitlines()) == 1, err
    assert "Traceback" not in captured.err
    line = line_of(text, new.split(":")[0] + ":")
    assert err == f"wbc: error: {path}:{line}: controller.failure.{key}: {expected}"


def test_section_not_a_mapping(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    text = SCENARIO.format(strategy="wrench_qp").split("  failure:")[0] + "  failure: 5\n"
    path = write(tmp_path, text)
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert err == f"wbc: error: {path}:6: controller.failure: expected a mapping, got 5"
