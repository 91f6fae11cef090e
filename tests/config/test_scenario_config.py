"""Scenario files: valid files load with their defaults; every mistake is one located line.

Each test writes a YAML file, provokes one mistake and checks the whole message, with the line
number found independently in the text that was written.
"""

from __future__ import annotations

import textwrap
from pathlib import Path
from typing import Literal

import pytest
from pydantic import Field, ValidationError, field_validator

from wbc.cli import main
from wbc.config.fields import Name, PositiveFloat, Record, integer, tagged_union
from wbc.config.scenario import (
    ControlConfig,
    FallConfig,
    JointPdConfig,
    LogConfig,
    PushConfig,
    Scenario,
    StanceConfig,
    load_scenario,
)
from wbc.config.validation import validate
from wbc.config.yaml_source import ConfigSource, format_key_path, load_yaml
from wbc.exceptions import ConfigError
from wbc.model.registry import robot_names

ROBOTS = ("exo12", "talos_legs")

VALID = """\
# A push from behind while standing.
name: stand_push
robot: exo12
duration: 3.0
control:
  period: 0.002
  substeps: 4
stance:
  layout: staggered
  width: 0.25
  stagger: 0.05
  settle_time: 1.0
controller:
  type: joint_pd
  kp: 600
  kd: 30.0
  gravity_compensation: false
pushes:
  - body: pelvis
    point: [0.0, 0.0, 0.1]
    force: [100.0, 0.0, 0.0]
    start: 1.0
    duration: 0.15
  - body: left_shin
    force: [0.0, -50.0, 0.0]
    start: 2.0
    duration: 0.5
fall:
  min_base_height: 0.4
log:
  every: 10
"""

MINIMAL = """\
robot: talos_legs
duration: 2.0
"""


def write(tmp_path: Path, text: str, name: str = "stand.yaml") -> Path:
    """Write ``text`` (dedented) to ``tmp_path/name`` and return the path."""
    path = tmp_path / name
    path.write_text(textwrap.dedent(text), encoding="utf-8")
    return path


def line_of(path: Path, needle: str, occurrence: int = 1) -> int:
    """1-based line of the ``occurrence``-th line of the file containing ``needle``."""
    seen = 0
    for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), start=1):
        if needle in line:
            seen += 1
            if seen == occurrence:
                return number
    raise AssertionError(f"{needle!r} not found {occurrence} time(s) in {path}")


def load_error(path: Path | str, robots: tuple[str, ...] | None = ROBOTS) -> str:
    """Load a scenario that must fail; return the message."""
    with pytest.raises(ConfigError) as info:
        load_scenario(path, robots=robots)
    return str(info.value)


# --- valid files ---------------------------------------------------------------------------------


def test_valid_file_loads_every_value(tmp_path: Path) -> None:
    scenario = load_scenario(write(tmp_path, VALID), robots=ROBOTS)
    assert scenario.name == "stand_push"
    assert scenario.robot == "exo12"
    assert scenario.duration == 3.0
    assert scenario.control == ControlConfig(period=0.002, substeps=4)
    assert scenario.control.physics_timestep == pytest.approx(0.0005)
    assert scenario.stance == StanceConfig(
        layout="staggered", width=0.25, stagger=0.05, settle_time=1.0
    )
    assert scenario.controller == JointPdConfig(kp=600.0, kd=30.0, gravity_compensation=False)
    assert isinstance(scenario.controller.kp, float)
    assert scenario.pushes == (
        PushConfig(
            body="pelvis", point=(0.0, 0.0, 0.1), force=(100.0, 0.0, 0.0), start=1.0, duration=0.15
        ),
        PushConfig(body="left_shin", force=(0.0, -50.0, 0.0), start=2.0, duration=0.5),
    )
    assert scenario.pushes[1].point == (0.0, 0.0, 0.0)
    assert scenario.pushes[0].end == pytest.approx(1.15)
    assert scenario.fall == FallConfig(min_base_height=0.4)
    assert scenario.log == LogConfig(every=10)


def test_minimal_file_gets_the_defaults(tmp_path: Path) -> None:
    scenario = load_scenario(write(tmp_path, MINIMAL, name="quiet_stance.yaml"), robots=ROBOTS)
    assert scenario.name == "quiet_stance"  # the file stem
    assert scenario.robot == "talos_legs"
    assert scenario.control == ControlConfig(period=0.001, substeps=1)
    assert scenario.stance == StanceConfig(
        layout="side_by_side", width=0.20, stagger=0.0, settle_time=0.5
    )
    assert scenario.controller == JointPdConfig(
        type="joint_pd", kp=800.0, kd=40.0, gravity_compensation=True
    )
    assert scenario.pushes == ()
    assert scenario.fall.min_base_height == 0.5
    assert scenario.log.every == 1


def test_records_are_frozen(tmp_path: Path) -> None:
    scenario = load_scenario(write(tmp_path, VALID), robots=ROBOTS)
    with pytest.raises(ValidationError):
        scenario.duration = 5.0  # type: ignore[misc]
    with pytest.raises(ValidationError):
        scenario.pushes[0].start = 0.0  # type: ignore[misc]


def test_yaml12_exponent_floats_are_numbers(tmp_path: Path) -> None:
    path = write(tmp_path, MINIMAL + "control: {period: 1e-3}\n")
    assert load_scenario(path, robots=ROBOTS).control.period == 0.001


def test_registry_robots_are_accepted_by_the_cli(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    names = robot_names()
    assert "exo12" in names
    path = write(tmp_path, f"robot: {names[0]}\nduration: 1.0\n")
    assert main(["validate", str(path)]) == 0
    assert f"{path}: ok ({names[0]}," in capsys.readouterr().out


def test_end_of_push_may_coincide_with_end_of_scenario(tmp_path: Path) -> None:
    text = MINIMAL.replace("2.0", "3.0") + (
        "pushes:\n  - {body: pelvis, force: [1, 0, 0], start: 2.85, duration: 0.15}\n"
    )
    assert load_scenario(write(tmp_path, text), robots=ROBOTS).pushes[0].end == pytest.approx(3.0)


# --- unknown keys --------------------------------------------------------------------------------


def test_unknown_top_level_key(tmp_path: Path) -> None:
    path = write(tmp_path, VALID.replace("duration: 3.0", "durration: 3.0"))
    assert load_error(path) == (
        f"{path}:{line_of(path, 'durration')}: durration: unknown key; allowed keys: "
        "name, robot, duration, control, stance, controller, pushes, fall, log"
    )


def test_unknown_key_in_a_list_item(tmp_path: Path) -> None:
    path = write(tmp_path, VALID.replace("force: [0.0, -50.0, 0.0]", "forse: [0.0, -50.0, 0.0]"))
    assert load_error(path) == (
        f"{path}:{line_of(path, 'forse:')}: pushes[1].forse: unknown key; "
        "allowed keys: body, point, force, start, duration"
    )


def test_unknown_key_in_the_controller(tmp_path: Path) -> None:
    path = write(tmp_path, VALID.replace("kd: 30.0", "kv: 30.0"))
    assert load_error(path) == (
        f"{path}:{line_of(path, 'kv:')}: controller.kv: unknown key; "
        "allowed keys: type, kp, kd, gravity_compensation"
    )


def test_relative_path_is_shown_as_given(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    (tmp_path / "tasks").mkdir()
    path = write(tmp_path, VALID.replace("body: pelvis", "bdy: pelvis"), name="tasks/stand.yaml")
    monkeypatch.chdir(tmp_path)
    assert load_error("tasks/stand.yaml") == (
        f"tasks/stand.yaml:{line_of(path, 'bdy:')}: pushes[0].bdy: unknown key; "
        "allowed keys: body, point, force, start, duration"
    )


# --- wrong types and values ----------------------------------------------------------------------


def test_wrong_type_states_what_was_expected(tmp_path: Path) -> None:
    path = write(tmp_path, VALID.replace("period: 0.002", "period: fast"))
    assert load_error(path) == (
        f"{path}:{line_of(path, 'period:')}: control.period: expected a number > 0 and <= 0.01, "
        "got 'fast'"
    )


@pytest.mark.parametrize(
    ("old", "new", "needle", "expected"),
    [
        (
            "substeps: 4",
            "substeps: 1.5",
            "substeps:",
            "control.substeps: expected an integer >= 1 and <= 100, got 1.5",
        ),
        ("every: 10", "every: 0", "every:", "log.every: expected an integer >= 1, got 0"),
        ("kp: 600", 'kp: "600"', "kp:", "controller.kp: expected a number >= 0, got '600'"),
        (
            "gravity_compensation: false",
            "gravity_compensation: 1",
            "gravity_compensation:",
            "controller.gravity_compensation: expected true or false, got 1",
        ),
        (
            "force: [100.0, 0.0, 0.0]",
            "force: [100.0, 0.0]",
            "force: [100.0",
            "pushes[0].force: expected a list of 3 numbers, got [100.0, 0.0]",
        ),
        (
            "force: [100.0, 0.0, 0.0]",
            "force: [100.0, x, 0.0]",
            "force: [100.0",
            "pushes[0].force[1]: expected a number, got 'x'",
        ),
        ("robot: exo12", "robot: no", "robot:", "robot: expected a non-empty string, got false"),
        (
            "period: 0.002",
            "period:",
            "period:",
            "control.period: expected a number > 0 and <= 0.01, got an empty value",
        ),
    ],
)
def test_wrong_types(tmp_path: Path, old: str, new: str, needle: str, expected: str) -> None:
    assert old in VALID
    path = write(tmp_path, VALID.replace(old, new, 1))
    assert load_error(path) == f"{path}:{line_of(path, needle)}: {expected}"


@pytest.mark.parametrize(
    ("extra", "expected"),
    [
        ("stance: 5\n", "stance: expected a mapping, got 5"),
        ("stance:\n", "stance: expected a mapping, got an empty value"),
        ("pushes: 7\n", "pushes: expected a list of mappings, got 7"),
        ("pushes: [[1, 2]]\n", "pushes[0]: expected a mapping, got [1, 2]"),
        ("controller: 3\n", "controller: expected a mapping, got 3"),
    ],
)
def test_wrong_section_types(tmp_path: Path, extra: str, expected: str) -> None:
    path = write(tmp_path, MINIMAL + extra)
    assert load_error(path) == f"{path}:{line_of(path, extra.split(':')[0])}: {expected}"


def test_negative_duration(tmp_path: Path) -> None:
    path = write(tmp_path, VALID.replace("duration: 3.0", "duration: -3.0"))
    assert load_error(path) == (
        f"{path}:{line_of(path, 'duration: -3.0')}: duration: expected a number > 0, got -3.0"
    )


def test_zero_push_duration(tmp_path: Path) -> None:
    path = write(tmp_path, VALID.replace("duration: 0.5", "duration: 0"))
    assert load_error(path) == (
        f"{path}:{line_of(path, 'duration: 0', 2)}: pushes[1].duration: "
        "expected a number > 0, got 0"
    )


def test_literal_error_lists_allowed_values(tmp_path: Path) -> None:
    path = write(tmp_path, VALID.replace("layout: staggered", "layout: diagonal"))
    assert load_error(path) == (
        f"{path}:{line_of(path, 'layout:')}: stance.layout: 'diagonal' is not a valid layout; "
        "allowed: side_by_side, staggered"
    )


def test_unknown_controller_type_lists_types(tmp_path: Path) -> None:
    path = write(tmp_path, VALID.replace("type: joint_pd", "type: mpc"))
    assert load_error(path) == (
        f"{path}:{line_of(path, 'type: mpc')}: controller.type: 'mpc' is not a valid type; "
        "allowed: joint_pd, balance"
    )


def test_unknown_robot_lists_robots(tmp_path: Path) -> None:
    path = write(tmp_path, VALID.replace("robot: exo12", "robot: exo13"))
    assert load_error(path) == (
        f"{path}:{line_of(path, 'robot:')}: robot: 'exo13' is not a robot; "
        "allowed: exo12, talos_legs"
    )


def test_unknown_robot_lists_the_registry_in_the_cli(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = write(tmp_path, VALID.replace("robot: exo12", "robot: exo13"))
    assert main(["validate", str(path)]) == 2
    assert capsys.readouterr().err.strip() == (
        f"wbc: error: {path}:{line_of(path, 'robot:')}: robot: 'exo13' is not a robot; "
        f"allowed: {', '.join(robot_names())}"
    )


def test_stagger_must_be_zero_side_by_side(tmp_path: Path) -> None:
    path = write(tmp_path, VALID.replace("layout: staggered", "layout: side_by_side"))
    message = load_error(path)
    assert message.startswith(f"{path}:{line_of(path, 'stagger:')}: stance.stagger: must be 0")


def test_push_window_outside_duration(tmp_path: Path) -> None:
    path = write(tmp_path, VALID.replace("start: 2.0", "start: 2.8"))
    assert load_error(path) == (
        f"{path}:{line_of(path, 'start: 2.8')}: pushes[1].start: push window [2.8, 3.3] s "
        "ends after the scenario duration 3 s"
    )


# --- missing keys --------------------------------------------------------------------------------


def test_missing_key_in_a_list_item(tmp_path: Path) -> None:
    path = write(tmp_path, VALID.replace("    force: [0.0, -50.0, 0.0]\n", ""))
    assert load_error(path) == (
        f"{path}:{line_of(path, 'body: left_shin')}: pushes[1]: missing required key 'force'"
    )


def test_missing_top_level_key(tmp_path: Path) -> None:
    path = write(tmp_path, VALID.replace("robot: exo12\n", ""))
    assert load_error(path) == (
        f"{path}:{line_of(path, 'name: stand_push')}: missing required key 'robot'"
    )


# --- malformed files -----------------------------------------------------------------------------


def test_duplicate_key_names_both_lines(tmp_path: Path) -> None:
    path = write(tmp_path, VALID.replace("  substeps: 4\n", "  substeps: 4\n  period: 0.01\n"))
    first = line_of(path, "period: 0.002")
    second = line_of(path, "period: 0.01")
    assert load_error(path) == (
        f"{path}:{second}: control.period: duplicate key; first defined on line {first}"
    )


def test_yaml_syntax_error_has_its_line(tmp_path: Path) -> None:
    path = write(tmp_path, VALID.replace("  kd: 30.0\n", "  kd: [30.0\n"))
    message = load_error(path)
    assert message.startswith(f"{path}:")
    assert ": YAML syntax error: " in message
    line = int(message[len(f"{path}:") :].split(":", 1)[0])
    # the unclosed flow sequence is reported where the parser gives up: after the kd line
    assert line_of(path, "kd: [30.0") <= line <= line_of(path, "kd: [30.0") + 2


def test_yaml_syntax_error_exact_line(tmp_path: Path) -> None:
    path = write(tmp_path, MINIMAL + "control:\n  period: 0.001\n   substeps: 2\n")
    assert load_error(path) == (
        f"{path}:{line_of(path, 'substeps')}: YAML syntax error: "
        "mapping values are not allowed here"
    )


def test_missing_file(tmp_path: Path) -> None:
    path = tmp_path / "nope.yaml"
    assert load_error(path) == f"{path}: no such file"


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("- robot: exo12\n- duration: 1.0\n", ":1: expected a mapping of keys at top level"),
        ("just a sentence\n", ":1: expected a mapping of keys at top level"),
        ("# only a comment\n", ": the file is empty; expected a mapping of keys at top level"),
    ],
)
def test_top_level_must_be_a_mapping(tmp_path: Path, text: str, expected: str) -> None:
    path = write(tmp_path, text)
    assert load_error(path).startswith(f"{path}{expected}")


# --- every message is one line starting with the file --------------------------------------------

BROKEN = [
    VALID.replace("duration: 3.0", "durration: 3.0"),
    VALID.replace("period: 0.002", "period: |\n    fast\n    slow"),
    VALID.replace("layout: staggered", 'layout: "stag\\n\\ngered"'),
    VALID.replace("robot: exo12", "robot: exo13"),
    VALID.replace("start: 2.0", "start: 2.9"),
    VALID.replace("  kd: 30.0\n", "  kd: [30.0\n"),
    VALID.replace("  substeps: 4\n", "  substeps: 4\n  substeps: 5\n"),
    VALID.replace("layout: staggered", "layout: side_by_side"),
    VALID.replace("type: joint_pd", "type: [1, 2]"),
    "[1, 2, 3]\n",
    "",
]


@pytest.mark.parametrize("text", BROKEN)
def test_every_message_is_one_line_starting_with_the_file(tmp_path: Path, text: str) -> None:
    path = write(tmp_path, text)
    message = load_error(path)
    assert "\n" not in message and "\r" not in message
    assert message.startswith(f"{path}:")
    assert "pydantic" not in message and "errors.pydantic.dev" not in message


# --- the source, for checks made later -----------------------------------------------------------


def test_source_error_on_a_nested_path(tmp_path: Path) -> None:
    path = write(tmp_path, VALID)
    scenario = load_scenario(path, robots=ROBOTS)
    error = scenario.source.error(
        ("pushes", 1, "body"), "body 'left_shin' not found", allowed=["pelvis", "left_thigh"]
    )
    assert isinstance(error, ConfigError)
    assert str(error) == (
        f"{path}:{line_of(path, 'body: left_shin')}: pushes[1].body: body 'left_shin' not found; "
        "allowed: pelvis, left_thigh"
    )


def test_source_lines_and_fallback_to_parent(tmp_path: Path) -> None:
    path = write(tmp_path, VALID)
    source = load_scenario(path, robots=ROBOTS).source
    assert source.path == path
    assert source.line_of(("pushes", 0, "force")) == line_of(path, "force: [100.0")
    assert source.line_of(("pushes", 0, "force", 2)) == line_of(path, "force: [100.0")
    assert source.line_of(("pushes", 1)) == line_of(path, "- body: left_shin")
    assert source.line_of(("controller", "kd")) == line_of(path, "kd:")
    # not in the file (defaulted): the nearest parent that is
    assert source.line_of(("pushes", 1, "point")) == line_of(path, "- body: left_shin")
    assert source.line_of(("fall", "missing", 3)) == line_of(path, "fall:")
    assert source.line_of(()) == line_of(path, "name:")
    assert str(source.error(("pushes", 1, "point"), "bad")) == (
        f"{path}:{line_of(path, '- body: left_shin')}: pushes[1].point: bad"
    )


def test_scenario_built_in_code_has_a_usable_source() -> None:
    scenario = Scenario(name="demo", robot="exo12", duration=1.0)
    assert str(scenario.source.error(("pushes", 0), "no such push")) == (
        "<scenario demo>: pushes[0]: no such push"
    )


def test_format_key_path() -> None:
    assert format_key_path(()) == ""
    assert format_key_path(("pushes", 0, "body")) == "pushes[0].body"
    assert format_key_path(("stack", 2, 1)) == "stack[2][1]"
    assert format_key_path(("tasks", "my task")) == "tasks['my task']"


def test_source_is_immutable(tmp_path: Path) -> None:
    _, source = load_yaml(write(tmp_path, MINIMAL))
    with pytest.raises(AttributeError):
        source.path = Path("other.yaml")  # type: ignore[misc]
    with pytest.raises(TypeError):
        source.lines[("x",)] = 3  # type: ignore[index]
    assert ConfigSource(Path("a.yaml"), {(): 1}).line_of(("b", 0)) == 1


def test_keys_stay_as_written(tmp_path: Path) -> None:
    data, source = load_yaml(write(tmp_path, "on: 1\nyes: 2\n3: x\nlist:\n  - a\n  - b: 2\n"))
    assert data == {"on": 1, "yes": 2, "3": "x", "list": ["a", {"b": 2}]}
    assert source.line_of(("list", 1, "b")) == 6


def test_merge_keys_are_not_duplicates(tmp_path: Path) -> None:
    text = "base: &b {x: 1, y: 2}\nover:\n  <<: *b\n  x: 3\nagain: *b\n"
    data, source = load_yaml(write(tmp_path, text))
    assert data["over"] == {"x": 3, "y": 2}
    assert data["again"] == {"x": 1, "y": 2}
    assert source.line_of(("over", "x")) == 4


# --- validate() on other schemas: optional, list and union sub-models ----------------------------


class _Leaf(Record):
    kind: Literal["leaf"] = "leaf"
    gain: PositiveFloat = 1.0

    @field_validator("gain")
    @classmethod
    def _not_13(cls, value: float) -> float:
        if value == 13:
            raise ValueError("13 is an unlucky\ngain")
        return value


class _Branch(Record):
    kind: Literal["branch"]
    depth: integer() = 1


class _Tree(Record):
    optional: _Leaf | None = None
    items: list[tagged_union("kind", {"leaf": _Leaf, "branch": _Branch}, default=None)] = Field(
        default_factory=list
    )
    table: dict[Name, _Leaf] = Field(default_factory=dict)


@pytest.mark.parametrize(
    ("text", "needle", "expected"),
    [
        ("optional:\n  gian: 2\n", "gian", "optional.gian: unknown key; allowed keys: kind, gain"),
        (
            "items:\n  - kind: leaf\n  - kind: branch\n    dpth: 2\n",
            "dpth",
            "items[1].dpth: unknown key; allowed keys: kind, depth",
        ),
        (
            "items:\n  - kind: twig\n",
            "twig",
            "items[0].kind: 'twig' is not a valid kind; allowed: leaf, branch",
        ),
        (
            "items:\n  - depth: 2\n",
            "depth",
            "items[0]: missing required key 'kind'; allowed: leaf, branch",
        ),
        ("table:\n  a: {gain: -1}\n", "a:", "table.a.gain: expected a number > 0, got -1"),
        ("optional: {gain: 13}\n", "optional", "optional.gain: 13 is an unlucky gain"),
    ],
)
def test_validate_walks_optional_list_union_and_dict(
    tmp_path: Path, text: str, needle: str, expected: str
) -> None:
    path = write(tmp_path, text, name="tree.yaml")
    data, source = load_yaml(path)
    with pytest.raises(ConfigError) as info:
        validate(_Tree, data, source)
    assert str(info.value) == f"{path}:{line_of(path, needle)}: {expected}"
