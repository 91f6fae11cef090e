"""The limits of the input side, checked at their edges: each bound accepts its value and refuses
the next one, so a test fails if a bound moves or its check is off by one.

The corpus (``tests/bad_inputs/``) checks each mistake's message far beyond the bounds; here the
values sit on them: the YAML reader's caps, the tick and physics-step budgets, K_ICP Δt, the
largest magnitude, the task stacks' objectives, and the robot checks of ``wbc validate``
(:mod:`wbc.model.checks`) against what ``wbc run`` computes and reports.
"""

from __future__ import annotations

import os
import textwrap
from pathlib import Path

import numpy as np
import pytest

from wbc.cli import main
from wbc.config.fields import MAX_MAGNITUDE
from wbc.config.scenario import (
    MAX_CONTROL_PERIOD,
    MAX_PHYSICS_STEPS,
    MAX_RUN_TICKS,
    MAX_SUBSTEPS,
    Scenario,
    load_scenario,
)
from wbc.config.tasks import FootContactTaskParams, WbcQpTasks, WrenchQpTasks
from wbc.config.yaml_source import (
    MAX_EXPANDED_VALUES,
    MAX_FILE_BYTES,
    MAX_NESTING_DEPTH,
    load_yaml,
)
from wbc.exceptions import ConfigError
from wbc.model.checks import check_scenario, root_frame_names
from wbc.model.robot import load_robot
from wbc.model.stance import compute_stance

ROBOTS = ("exo12", "talos_legs")


def write(tmp_path: Path, text: str, name: str = "bounds.yaml") -> Path:
    path = tmp_path / name
    path.write_text(textwrap.dedent(text), encoding="utf-8")
    return path


def error_of(path: Path) -> str:
    with pytest.raises(ConfigError) as info:
        load_scenario(path, robots=ROBOTS)
    return str(info.value)


# --- the YAML reader ------------------------------------------------------------------------------


def nested(levels: int) -> str:
    """A document of ``levels`` lists and mappings inside each other (the root mapping one)."""
    return "x: " + "[" * (levels - 1) + "1" + "]" * (levels - 1) + "\n"


def test_nesting_depth_bound(tmp_path: Path) -> None:
    data, _ = load_yaml(write(tmp_path, nested(MAX_NESTING_DEPTH)))
    depth, value = 1, data["x"]
    while isinstance(value, list):
        depth, value = depth + 1, value[0]
    assert depth == MAX_NESTING_DEPTH
    path = write(tmp_path, nested(MAX_NESTING_DEPTH + 1))
    with pytest.raises(ConfigError) as info:
        load_yaml(path)
    assert str(info.value) == (
        f"{path}:1: lists and mappings nested more than {MAX_NESTING_DEPTH} levels deep"
    )


def test_expanded_nesting_through_aliases(tmp_path: Path) -> None:
    half = MAX_NESTING_DEPTH // 2
    anchored = f"a: &a {'[' * half}1{']' * half}\n"  # a: half levels (the root: one more)
    around = MAX_NESTING_DEPTH - half - 1  # root + around + half == the bound
    load_yaml(write(tmp_path, f"{anchored}b: {'[' * around}*a{']' * around}\n"))
    around = MAX_NESTING_DEPTH - half + 1  # b's own list is one level too deep
    path = write(tmp_path, f"{anchored}b: {'[' * around}*a{']' * around}\n")
    with pytest.raises(ConfigError) as info:
        load_yaml(path)
    assert str(info.value) == (
        f"{path}:2: its aliases expand to lists and mappings nested more than "
        f"{MAX_NESTING_DEPTH} levels deep"
    )


def values_document(items: int) -> str:
    """A mapping of one list: 1 (root) + 1 (key) + 1 (list) + ``items`` values."""
    return "x: [" + ", ".join(["1"] * items) + "]\n"


def test_value_cap_without_aliases(tmp_path: Path) -> None:
    data, _ = load_yaml(write(tmp_path, values_document(MAX_EXPANDED_VALUES - 3)))
    assert len(data["x"]) == MAX_EXPANDED_VALUES - 3
    path = write(tmp_path, values_document(MAX_EXPANDED_VALUES - 2))
    with pytest.raises(ConfigError) as info:
        load_yaml(path)
    assert str(info.value) == f"{path}:1: holds more than {MAX_EXPANDED_VALUES} values"


def test_value_cap_counts_aliases_expanded(tmp_path: Path) -> None:
    # The root, a: 1 key + 1 list + n items, b: 1 key + its alias expanded (n + 1).
    n = (MAX_EXPANDED_VALUES - 5) // 2
    text = f"a: &a [{', '.join(['1'] * n)}]\nb: *a\n"
    data, _ = load_yaml(write(tmp_path, text))
    assert data["b"] == data["a"]
    path = write(tmp_path, f"a: &a [{', '.join(['1'] * (n + 1))}]\nb: *a\n")
    with pytest.raises(ConfigError) as info:
        load_yaml(path)
    assert str(info.value) == (
        f"{path}:1: holds more than {MAX_EXPANDED_VALUES} values once its aliases are expanded"
    )


def test_file_size_cap(tmp_path: Path) -> None:
    path = tmp_path / "big.yaml"
    path.write_text("# " + "x" * (MAX_FILE_BYTES - 3) + "\n")  # exactly the cap: read
    assert load_yaml(path)[0] is None
    path.write_text("# " + "x" * (MAX_FILE_BYTES - 2) + "\n")
    with pytest.raises(ConfigError) as info:
        load_yaml(path)
    assert str(info.value) == (
        f"{path}: larger than {MAX_FILE_BYTES} bytes; a scenario is a few kilobytes"
    )


@pytest.mark.skipif(not os.path.exists("/dev/zero"), reason="needs /dev/zero (POSIX)")
def test_an_endless_file_is_refused() -> None:
    with pytest.raises(ConfigError, match="larger than"):
        load_yaml("/dev/zero")


@pytest.mark.parametrize(
    ("text", "value"),
    [
        ("x: '1:00'\n", "1:00"),  # quoted: a text
        ("x: 10:61\n", "10:61"),  # not base 60 (61 > 59): PyYAML reads a text too
        ("x: 0\n", 0),  # zero is no octal
        ("x: 0.5\n", 0.5),
        ("x: 0x10\n", 16),  # hexadecimal says what it is
        ("x: 1_000\n", 1000),
        ('x: "tab\\there"\n', "tab\there"),  # tabs and line breaks are text, not control
    ],
)
def test_what_is_not_refused(tmp_path: Path, text: str, value: object) -> None:
    assert load_yaml(write(tmp_path, text))[0] == {"x": value}


# --- timing: ticks, periods, budgets ------------------------------------------------------------


def scenario_text(duration: float, period: float, substeps: int = 1, settle: float = 0.0) -> str:
    return (
        f"robot: exo12\nduration: {duration!r}\n"
        f"control: {{period: {period!r}, substeps: {substeps}}}\n"
        f"stance: {{settle_time: {settle!r}}}\n"
    )


def test_one_tick_is_a_run(tmp_path: Path) -> None:
    scenario = load_scenario(write(tmp_path, scenario_text(0.001, 0.001)), robots=ROBOTS)
    assert round(scenario.duration / scenario.control.period) == 1
    path = write(tmp_path, scenario_text(0.0009, 0.001))
    assert error_of(path) == (
        f"{path}:3: control.period: 0.001 s is longer than the scenario's duration 0.0009 s: "
        "no control tick would run"
    )


def test_longest_control_period(tmp_path: Path) -> None:
    load_scenario(write(tmp_path, scenario_text(1.0, MAX_CONTROL_PERIOD)), robots=ROBOTS)
    path = write(tmp_path, scenario_text(1.0, 0.0101))
    assert error_of(path) == (
        f"{path}:3: control.period: expected a number > 0 and <= {MAX_CONTROL_PERIOD:g}, got 0.0101"
    )


def test_most_substeps(tmp_path: Path) -> None:
    load_scenario(write(tmp_path, scenario_text(1.0, 0.001, MAX_SUBSTEPS)), robots=ROBOTS)
    path = write(tmp_path, scenario_text(1.0, 0.001, MAX_SUBSTEPS + 1))
    assert error_of(path).endswith(
        f"control.substeps: expected an integer >= 1 and <= {MAX_SUBSTEPS}, got {MAX_SUBSTEPS + 1}"
    )


def test_tick_budget_counts_settling(tmp_path: Path) -> None:
    period = 0.001
    load_scenario(
        write(tmp_path, scenario_text(MAX_RUN_TICKS * period - 0.5, period, settle=0.5)),
        robots=ROBOTS,
    )
    path = write(tmp_path, scenario_text(MAX_RUN_TICKS * period - 0.5, period, settle=0.502))
    assert error_of(path) == (
        f"{path}:2: duration: 0.502 s of settling and 999.5 s of scenario at a 0.001 s control "
        f"period are 1e+06 control ticks; a run takes at most {MAX_RUN_TICKS}"
    )


def test_physics_step_budget(tmp_path: Path) -> None:
    substeps = 50
    ticks = MAX_PHYSICS_STEPS // substeps  # 200,000 ticks of 1 ms
    load_scenario(write(tmp_path, scenario_text(ticks * 0.001, 0.001, substeps)), robots=ROBOTS)
    path = write(tmp_path, scenario_text(ticks * 0.001 + 0.01, 0.001, substeps))
    assert f"{path}:3: control.substeps: {substeps} physics steps in each of " in error_of(path)


def test_icp_gain_times_period(tmp_path: Path) -> None:
    balance = "controller:\n  type: balance\n  icp: {{k_icp: {gain}}}\n"
    text = scenario_text(1.0, 0.004)
    load_scenario(write(tmp_path, text + balance.format(gain=250.0)), robots=ROBOTS)  # 1.0
    path = write(tmp_path, text + balance.format(gain=260.0))
    assert error_of(path) == (
        f"{path}:3: control.period: 0.004 s times controller.icp.k_icp 260 1/s is 1.04 > 1: the "
        "sampled ICP feedback overshoots every tick; allowed: control.period <= 0.00384615 s "
        "for this gain"
    )


def test_largest_magnitude(tmp_path: Path) -> None:
    push = "pushes:\n  - {{body: pelvis, force: [{f}, 0, 0], start: 0.1, duration: 0.1}}\n"
    text = scenario_text(1.0, 0.001)
    scenario = load_scenario(write(tmp_path, text + push.format(f=MAX_MAGNITUDE)), robots=ROBOTS)
    assert scenario.pushes[0].force[0] == MAX_MAGNITUDE
    path = write(tmp_path, text + push.format(f=-1.01 * MAX_MAGNITUDE))
    assert error_of(path) == (
        f"{path}:6: pushes[0].force[0]: -1010000000.0 is out of range; numbers in a scenario "
        f"are at most {MAX_MAGNITUDE:g} in magnitude"
    )


# --- task stacks with an objective ----------------------------------------------------------------

_OFF = {"weight": 0.0}


def test_one_objective_is_enough() -> None:
    tracking = ("com", "cop", "angular_momentum", "base_orientation", "posture")
    for keep in tracking:
        WbcQpTasks.model_validate({name: _OFF for name in tracking if name != keep})
    soft_contact = FootContactTaskParams(hard=False, weight=1.0)
    WbcQpTasks.model_validate({**{name: _OFF for name in tracking}, "foot_contact": soft_contact})
    WrenchQpTasks.model_validate({"wrench": _OFF})
    WrenchQpTasks.model_validate({"alpha": _OFF})


@pytest.mark.parametrize(
    "extra",
    [
        {},
        {"foot_contact": {"hard": True, "weight": 1.0}},  # a hard contact is a constraint
        {"foot_contact": {"hard": False, "weight": 0.0}},
        {"swing_foot": {"weight": 100.0}, "torque_regularization": {"weight": 1.0}},
    ],
)
def test_no_objective_is_refused(extra: dict[str, object]) -> None:
    tracking = ("com", "cop", "angular_momentum", "base_orientation", "posture")
    with pytest.raises(ValueError, match="no active objective"):
        WbcQpTasks.model_validate({**{name: _OFF for name in tracking}, **extra})


# --- what needs the robot: wbc validate against wbc run ------------------------------------------


def test_check_scenario_returns_the_runners_stance(tmp_path: Path) -> None:
    """validate solves the stance exactly as the runner's ``compute_stance`` does."""
    for robot_name, width, stagger in (("exo12", 0.22, 0.0), ("talos_legs", 0.25, 0.05)):
        layout = "staggered" if stagger else "side_by_side"
        text = (
            f"robot: {robot_name}\nduration: 1.0\n"
            f"stance: {{layout: {layout}, width: {width}, stagger: {stagger}}}\n"
        )
        scenario = load_scenario(write(tmp_path, text), robots=ROBOTS)
        robot = load_robot(robot_name)
        stance = check_scenario(scenario, robot)
        expected = compute_stance(robot, width=width, stagger=stagger)
        np.testing.assert_array_equal(stance.q, expected.q)


def test_soles_just_apart_and_just_over_each_other(tmp_path: Path) -> None:
    robot = load_robot("exo12")
    half_length, half_width = robot.sole_half_size()
    text = "robot: exo12\nduration: 1.0\nstance: {{width: {w!r}}}\n"
    apart = load_scenario(write(tmp_path, text.format(w=2 * half_width + 1e-6)), robots=ROBOTS)
    check_scenario(apart, robot)
    over = write(tmp_path, text.format(w=2 * half_width))
    with pytest.raises(ConfigError) as info:
        check_scenario(load_scenario(over, robots=ROBOTS), robot)
    assert str(info.value).startswith(f"{over}:3: stance.width: 0.11 m puts the soles over ")
    staggered = "robot: exo12\nduration: 1.0\nstance: {layout: staggered, width: 0.05, stagger: "
    clear = load_scenario(write(tmp_path, f"{staggered}{2 * half_length!r}}}\n"), robots=ROBOTS)
    check_scenario(clear, robot)  # 5 cm sideways, one whole sole in front of the other


def test_f_min_up_to_half_the_weight(tmp_path: Path) -> None:
    robot = load_robot("talos_legs")
    half_weight = robot.mass * float(np.linalg.norm(robot.mj_model.opt.gravity)) / 2
    text = (
        "robot: talos_legs\nduration: 1.0\ncontroller:\n  type: balance\n  strategy: wrench_qp\n"
        "  constraints:\n    contact_wrench_cone: {{f_min: {f!r}}}\n"
    )
    check_scenario(load_scenario(write(tmp_path, text.format(f=half_weight)), robots=ROBOTS), robot)
    path = write(tmp_path, text.format(f=half_weight * 1.001))
    with pytest.raises(ConfigError) as info:
        check_scenario(load_scenario(path, robots=ROBOTS), robot)
    assert str(info.value).startswith(
        f"{path}:7: controller.constraints.contact_wrench_cone.f_min: "
    )


BAD_FOR_RUN = {
    "push on a missing body": (
        "robot: exo12\nduration: 0.3\nstance: {settle_time: 0.0}\n"
        "pushes:\n  - {body: backpack, force: [1, 0, 0], start: 0.1, duration: 0.1}\n"
    ),
    "frame not on the root": (
        "robot: exo12\nduration: 0.3\nstance: {settle_time: 0.0}\n"
        "controller:\n  type: balance\n  strategy: wbc_qp\n"
        "  tasks:\n    base_orientation: {frame: left_shank}\n"
    ),
}


@pytest.mark.parametrize("text", BAD_FOR_RUN.values(), ids=BAD_FOR_RUN.keys())
def test_validate_gives_the_line_run_gives(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], text: str
) -> None:
    """What ``run`` refuses after loading the robot, ``validate`` refuses with the same line."""
    path = write(tmp_path, text)
    assert main(["run", str(path), "--out", str(tmp_path / "out")]) == 2
    from_run = capsys.readouterr().err
    assert main(["validate", str(path)]) == 2
    from_validate = capsys.readouterr().err
    assert from_validate == from_run
    assert len(from_validate.splitlines()) == 1


def test_root_frames_are_those_run_allows() -> None:
    robot = load_robot("exo12")
    frames = root_frame_names(robot)
    assert "pelvis" in frames and "left_sole" not in frames
    model = robot.pin_model
    assert all(model.frames[model.getFrameId(f)].parentJoint == 1 for f in frames)


def test_scenario_built_in_code_is_checked_too() -> None:
    scenario = Scenario.model_validate(
        {"name": "coded", "robot": "exo12", "duration": 1.0, "stance": {"width": 0.01}}
    )
    with pytest.raises(ConfigError) as info:
        check_scenario(scenario, load_robot("exo12"))
    assert str(info.value).startswith("<scenario coded>: stance.width: 0.01 m puts the soles")
