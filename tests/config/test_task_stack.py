"""Strategy, solver, task stack and constraints of the ``balance`` controller section.

Defaults by strategy, the shipped presets, and every mistake as one located line (through the
``wbc validate`` command: exit status 2, one line on stderr naming the file, line, key path and
the alternatives). Line numbers are found independently in the text that was written.
"""

from __future__ import annotations

import subprocess
import sys
import textwrap
from pathlib import Path

import pytest
import qpsolvers
from pydantic import ValidationError

from wbc.cli import main
from wbc.config.balance import BalanceParams
from wbc.config.cone import ConeParams
from wbc.config.constraints import WbcQpConstraints, WrenchQpConstraints
from wbc.config.scenario import Scenario, check_frames, load_scenario
from wbc.config.stepping import SteppingParams
from wbc.config.strategies import (
    STRATEGIES,
    AlphaSplitConfig,
    WbcQpConfig,
    WrenchQpConfig,
    resolve_solver_name,
)
from wbc.config.tasks import ComTaskParams, PostureTaskParams, WbcQpTasks, WrenchQpTasks
from wbc.config.validation import validate
from wbc.config.yaml_source import ConfigSource, load_yaml
from wbc.exceptions import ConfigError
from wbc.model.robot import load_robot

ROOT = Path(__file__).resolve().parents[2]
PRESETS = [
    f"{robot}_{strategy}.yaml" for robot in ("exo12", "talos_legs") for strategy in STRATEGIES
]

WBC_QP_TASKS = {
    "com": {"weight": 100.0, "priority": 0},
    "cop": {"weight": 1.0, "priority": 1},
    "angular_momentum": {"weight": 1.0, "priority": 1, "kd": 10.0},
    "base_orientation": {"weight": 10.0, "priority": 1, "kp": 100.0, "kd": 20.0, "frame": None},
    "posture": {"weight": 0.1, "priority": 2, "kp": 50.0, "kd": 10.0},
    "foot_contact": {"weight": 1.0e4, "priority": 0, "kp": 0.0, "kd": 20.0, "hard": True},
    "swing_foot": {
        "weight": 100.0,
        "priority": 0,
        "kp": 400.0,
        "kd": 40.0,
        "kp_rot": 400.0,
        "kd_rot": 40.0,
    },
    "torque_regularization": {"weight": 1.0e-5, "priority": 2},
    "wrench_regularization": {"weight": 1.0e-5, "priority": 2},
    "acceleration_regularization": {"weight": 1.0e-5, "priority": 2},
}
CONE = {
    "mu": 0.7,
    "n_facets": 4,
    "f_min": 5.0,
    "yaw_moment": True,
    "cop_margin": 0.01,
    "min_share": 0.05,
    "shift_cap": True,
}
WBC_QP_CONSTRAINTS = {
    "contact_wrench_cone": CONE,
    "torque_limits": {"enabled": True, "scale": 1.0},
    "joint_acceleration_limits": {"enabled": False, "max": 500.0},
}
WRENCH_QP_TASKS = {
    "wrench": {"weight": 1.0, "moment_weight": 0.01, "yaw_weight": 0.01},
    "alpha": {"weight": 1.0e-5},
    "wrench_regularization": {"weight": 1.0e-6},
}

WBC = """\
robot: exo12
duration: 2.0
controller:
  type: balance
  strategy: wbc_qp
  solver: proxqp
  priority: strict
  tasks:
    com: {weight: 50.0}
    posture:
      kp: 30.0
      kd: 8.0
    base_orientation: {frame: pelvis}
  constraints:
    contact_wrench_cone: {mu: 0.5, n_facets: 8}
    torque_limits: {scale: 0.9}
"""

WRENCH = """\
robot: exo12
duration: 2.0
controller:
  type: balance
  strategy: wrench_qp
  solver: osqp
  tasks:
    alpha: {weight: 0.01}
  constraints:
    contact_wrench_cone: {f_min: 10.0}
"""

ALPHA = """\
robot: exo12
duration: 2.0
controller:
  type: balance
  strategy: alpha_split
  icp: {k_icp: 50.0}
"""


def write(tmp_path: Path, text: str, name: str = "scenario.yaml") -> Path:
    """Write ``text`` (dedented) to ``tmp_path/name`` and return the path."""
    path = tmp_path / name
    path.write_text(textwrap.dedent(text), encoding="utf-8")
    return path


def line_of(text: str, needle: str) -> int:
    """1-based line of the first line of ``text`` containing ``needle``."""
    for number, line in enumerate(text.splitlines(), start=1):
        if needle in line:
            return number
    raise AssertionError(f"{needle!r} not in the text")


def cli_error(path: Path, capsys: pytest.CaptureFixture[str]) -> str:
    """Run ``wbc validate PATH``, expect exit status 2 and one stderr line; return it."""
    assert main(["validate", str(path)]) == 2
    captured = capsys.readouterr()
    err = captured.err.strip()
    assert len(err.splitlines()) == 1, err
    assert "Traceback" not in captured.err
    prefix = "wbc: error: "
    assert err.startswith(prefix), err
    return err[len(prefix) :]


# --- defaults by strategy ------------------------------------------------------------------------


RECORDS = {"alpha_split": AlphaSplitConfig, "wrench_qp": WrenchQpConfig, "wbc_qp": WbcQpConfig}


def test_alpha_split_default_takes_no_qp_keys() -> None:
    config = AlphaSplitConfig()
    assert config.strategy == "alpha_split"
    assert set(AlphaSplitConfig.model_fields) == {
        "type",
        "strategy",
        "icp",
        "stepping",
        "failure",
    }


def test_wbc_qp_defaults() -> None:
    config = WbcQpConfig()
    assert config.solver == "daqp"
    assert config.priority == "weighted"
    assert isinstance(config.tasks, WbcQpTasks)
    assert isinstance(config.constraints, WbcQpConstraints)
    assert config.tasks.model_dump() == WBC_QP_TASKS
    assert config.constraints.model_dump() == WBC_QP_CONSTRAINTS


def test_wrench_qp_defaults() -> None:
    config = WrenchQpConfig()
    assert config.solver == "daqp"
    assert "priority" not in WrenchQpConfig.model_fields
    assert isinstance(config.tasks, WrenchQpTasks)
    assert isinstance(config.constraints, WrenchQpConstraints)
    assert config.tasks.model_dump() == WRENCH_QP_TASKS
    assert config.constraints.model_dump() == {"contact_wrench_cone": CONE}


def test_each_strategy_record_has_only_its_keys() -> None:
    assert tuple(RECORDS) == STRATEGIES
    qp_keys = {"solver", "tasks", "constraints"}
    assert not qp_keys & set(AlphaSplitConfig.model_fields)
    assert qp_keys <= set(WrenchQpConfig.model_fields)
    assert {"priority", *qp_keys} <= set(WbcQpConfig.model_fields)


def test_records_are_frozen_and_round_trip() -> None:
    config = WbcQpConfig()
    with pytest.raises(ValidationError):
        config.tasks.com.weight = 1.0  # type: ignore[misc]
    for record in RECORDS.values():
        original = record()
        assert record.model_validate(original.model_dump()) == original


def test_records_built_in_code() -> None:
    tasks = WbcQpTasks(com=ComTaskParams(weight=3.0), posture=PostureTaskParams(kp=1.0))
    config = WbcQpConfig(tasks=tasks)
    assert config.tasks is tasks
    assert config.constraints == WbcQpConstraints()
    assert WrenchQpConstraints(contact_wrench_cone=ConeParams(mu=1.0))
    with pytest.raises(ValidationError):  # the records of another strategy
        WrenchQpConfig(tasks=tasks)


# --- files ---------------------------------------------------------------------------------------


def test_wbc_qp_file_overrides_and_keeps_defaults(tmp_path: Path) -> None:
    controller = load_scenario(write(tmp_path, WBC)).controller
    assert isinstance(controller, RECORDS[controller.strategy])
    tasks, constraints = controller.tasks, controller.constraints
    assert isinstance(tasks, WbcQpTasks)
    assert isinstance(constraints, WbcQpConstraints)
    assert controller.priority == "strict"
    assert tasks.com == ComTaskParams(weight=50.0, priority=0)
    assert tasks.posture.model_dump() == {"weight": 0.1, "priority": 2, "kp": 30.0, "kd": 8.0}
    assert tasks.base_orientation.frame == "pelvis"
    assert tasks.swing_foot == WbcQpTasks().swing_foot
    assert constraints.contact_wrench_cone.model_dump() == {**CONE, "mu": 0.5, "n_facets": 8}
    assert constraints.torque_limits.scale == 0.9
    assert constraints.joint_acceleration_limits == WbcQpConstraints().joint_acceleration_limits


def test_wrench_qp_file(tmp_path: Path) -> None:
    controller = load_scenario(write(tmp_path, WRENCH)).controller
    assert isinstance(controller, RECORDS[controller.strategy])
    assert controller.solver == "osqp"
    assert isinstance(controller.tasks, WrenchQpTasks)
    assert controller.tasks.alpha.weight == 0.01
    assert controller.tasks.wrench.weight == 1.0
    assert isinstance(controller.constraints, WrenchQpConstraints)
    assert controller.constraints.contact_wrench_cone.f_min == 10.0


def test_empty_sections_get_the_defaults(tmp_path: Path) -> None:
    text = WRENCH.replace("  tasks:\n    alpha: {weight: 0.01}\n", "  tasks:\n")
    controller = load_scenario(write(tmp_path, text)).controller
    assert isinstance(controller, RECORDS[controller.strategy])
    assert controller.tasks == WrenchQpTasks()


def test_alpha_split_file(tmp_path: Path) -> None:
    controller = load_scenario(write(tmp_path, ALPHA)).controller
    assert isinstance(controller, RECORDS[controller.strategy])
    assert isinstance(controller, AlphaSplitConfig)
    assert controller.icp.k_icp == 50.0


@pytest.mark.parametrize("name", ["paper_scenarios.yaml", "exo12_alpha_split.yaml"])
def test_shipped_alpha_split_files_stay_valid(name: str) -> None:
    controller = load_scenario(ROOT / "tasks" / name).controller
    assert isinstance(controller, RECORDS[controller.strategy])
    assert isinstance(controller, AlphaSplitConfig)


@pytest.mark.parametrize("name", PRESETS)
def test_presets_exist_and_validate(name: str, capsys: pytest.CaptureFixture[str]) -> None:
    path = ROOT / "tasks" / name
    assert path.read_text(encoding="utf-8").startswith("# ")  # a header comment
    assert main(["validate", str(path)]) == 0
    assert f"{path}: ok" in capsys.readouterr().out
    scenario = load_scenario(path)
    strategy = next(s for s in STRATEGIES if path.stem.endswith(f"_{s}"))
    assert scenario.robot == path.stem.removesuffix(f"_{strategy}")
    assert isinstance(scenario.controller, RECORDS[scenario.controller.strategy])
    assert scenario.controller.strategy == strategy
    assert scenario.name == path.stem


@pytest.mark.parametrize("robot", ["exo12", "talos_legs"])
def test_qp_presets_spell_out_every_knob_at_its_default(robot: str) -> None:
    data, _ = load_yaml(ROOT / "tasks" / f"{robot}_wbc_qp.yaml")
    controller = data["controller"]
    # every task at its default but one weight per robot (each preset says why): talos_legs's
    # COP (its residual f_z (p - p_d) scales with the weight m g) and exo12's COM
    changed = {"talos_legs": ("cop", 30.0), "exo12": ("com", 1000.0)}[robot]
    task, weight = changed
    assert controller["tasks"] == {**WBC_QP_TASKS, task: {**WBC_QP_TASKS[task], "weight": weight}}
    assert controller["constraints"] == WBC_QP_CONSTRAINTS
    assert (controller["solver"], controller["priority"]) == ("daqp", "weighted")
    data, _ = load_yaml(ROOT / "tasks" / f"{robot}_wrench_qp.yaml")
    # every task at its default but the moment rows (README): exo12's yaw row (at 180°, 42 N s,
    # the base yawed 28° in the swing with the Caron yaw rows binding), talos_legs's moment rows
    # (at 135°, 17.8 N s, the ICP crept out of the SP, the desired COP on its edge)
    moments = {"exo12": (0.01, 0.3), "talos_legs": (0.03, 0.03)}[robot]
    wrench = {**WRENCH_QP_TASKS["wrench"], "moment_weight": moments[0], "yaw_weight": moments[1]}
    tasks = {**WRENCH_QP_TASKS, "wrench": wrench}
    assert data["controller"]["tasks"] == tasks
    # every knob at its default, the weight shift's cap too (README: its α row alone left the
    # lifting foot loaded past the time-out)
    assert data["controller"]["constraints"] == {"contact_wrench_cone": CONE}


# The layer (icp) and stepping keys each preset sets apart from the robot's shared ones, each
# measured in the README; every other key of the two sections is shared by a robot's presets.
PRESET_KEYS: dict[tuple[str, str], dict[str, dict[str, object]]] = {
    # alpha_split has no contact constraint to keep the support foot from tipping (2 cm), and
    # its exact map commanded up to 265,700 N m to a swing leg sent past its reach
    ("exo12", "alpha_split"): {"icp": {"step_cop_margin": 0.02, "swing_reach": True}},
    # wbc_qp's step re-planned from the measured ICP, its COP following the ICP, a shorter
    # weight shift, a touchdown on the sole's height; its ICP with the body's spin
    ("exo12", "wbc_qp"): {
        "icp": {"momentum": "centroidal", "step_cop": "follow"},
        "stepping": {
            "adaptation": "icp",
            "placement": "capture",
            "shift_time": 0.06,
            "touchdown": "height",
        },
    },
    # wrench_qp with wbc_qp's step but its adaptation (with its yaw weight: at 337.5° the
    # nearest foot is a tie, at 135° the held COP let the ICP run past the second step)
    ("exo12", "wrench_qp"): {
        "icp": {"step_cop": "follow"},
        "stepping": {"placement": "capture", "touchdown": "height"},
    },
    # measured on both robots: the spin lowered wrench_qp's region, mixed for alpha_split
    ("talos_legs", "wbc_qp"): {"icp": {"momentum": "centroidal"}},
}
# the keys that PRESET_KEYS may set: a preset that does not set one has the record's default
PER_PRESET = {
    "icp": {
        k: BalanceParams().model_dump()[k]
        for k in ("step_cop_margin", "swing_reach", "momentum", "step_cop")
    },
    "stepping": {
        k: SteppingParams().model_dump()[k] for k in ("adaptation", "placement", "touchdown")
    },
}


def test_presets_share_the_scenario_but_the_controller() -> None:
    for robot in ("exo12", "talos_legs"):
        loaded = [load_scenario(ROOT / "tasks" / f"{robot}_{s}.yaml") for s in STRATEGIES]
        first = loaded[0]
        # the robot's own shift time (talos_legs's: exo12's carried by similarity,
        # tests/test_leg_geometry.py), where a preset does not set its own
        shared_shift = {"shift_time": first.controller.stepping.shift_time}  # type: ignore[union-attr]
        for scenario in loaded:
            for key in ("robot", "duration", "control", "stance", "pushes", "fall"):
                assert getattr(scenario, key) == getattr(first, key), (robot, key)
            controller = scenario.controller
            assert isinstance(controller, (WbcQpConfig, WrenchQpConfig, AlphaSplitConfig))
            keys = PRESET_KEYS.get((robot, controller.strategy), {})
            for section, defaults in (
                ("icp", PER_PRESET["icp"]),
                ("stepping", PER_PRESET["stepping"] | shared_shift),
            ):
                got = getattr(controller, section).model_dump()
                shared = getattr(first.controller, section).model_dump()
                expected = shared | defaults | keys.get(section, {})
                assert got == expected, (robot, controller.strategy, section)


def test_talos_presets_push_at_exo12s_pushes_times_the_mass_ratio() -> None:
    """The three talos_legs presets: exo12's pushes (the paper's x 0.8) times the mass ratio of
    the two models, the paper's x 0.47, at exo12's times."""
    exo = load_scenario(ROOT / "tasks" / "exo12_alpha_split.yaml")
    ratio = load_robot("talos_legs").mass / load_robot("exo12").mass
    assert 0.8 * ratio == pytest.approx(0.47, abs=0.005)  # 0.469
    for strategy in ("alpha_split", "wrench_qp", "wbc_qp"):
        talos = load_scenario(ROOT / "tasks" / f"talos_legs_{strategy}.yaml")
        assert talos.stance.layout == "staggered"
        assert (talos.stance.width, talos.stance.stagger) == (0.2, 0.08)
        for push_exo, push_talos in zip(exo.pushes, talos.pushes, strict=True):
            for f_exo, f_talos in zip(push_exo.force, push_talos.force, strict=True):
                assert f_talos == pytest.approx(f_exo / 0.8 * 0.47, abs=1e-9)
            assert (push_talos.start, push_talos.duration) == (push_exo.start, push_exo.duration)


# --- solver --------------------------------------------------------------------------------------


def test_solver_alias_resolves_to_the_qpsolvers_name(tmp_path: Path) -> None:
    controller = load_scenario(write(tmp_path, WBC.replace("proxqp", "proxsuite"))).controller
    assert isinstance(controller, RECORDS[controller.strategy])
    assert controller.solver == "proxqp"
    assert resolve_solver_name("proxsuite", ("proxqp",)) == "proxqp"
    assert WrenchQpConfig(solver="proxsuite").solver == "proxqp"


def test_unknown_solver_lists_the_installed_ones(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    text = WBC.replace("solver: proxqp", "solver: gurobi_fast")
    path = write(tmp_path, text)
    err = cli_error(path, capsys)
    assert err.startswith(f"{path}:{line_of(text, 'solver:')}: controller.solver: ")
    assert "'gurobi_fast' is not an installed QP solver; installed solvers: " in err
    installed = err.split("installed solvers: ")[1].split(", ")
    for name in qpsolvers.available_solvers:
        assert name in installed
    assert "proxsuite (alias of proxqp)" in installed


def test_solvers_validation_context(tmp_path: Path) -> None:
    data, source = load_yaml(write(tmp_path, WBC))
    with pytest.raises(ConfigError) as info:
        validate(Scenario, data, source, context={"solvers": ("daqp",)})
    assert str(info.value).endswith(
        "'proxqp' is not an installed QP solver; installed solvers: daqp"
    )


# --- mistakes: one line, file:line, key path, alternatives ---------------------------------------

WBC_TASKS = (
    "com, cop, angular_momentum, base_orientation, posture, foot_contact, swing_foot, "
    "torque_regularization, wrench_regularization, acceleration_regularization"
)


@pytest.mark.parametrize(
    ("base", "old", "new", "needle", "key_path", "expected"),
    [
        (
            WBC,
            "    com: {weight: 50.0}",
            "    comm: {weight: 50.0}",
            "comm:",
            "controller.tasks.comm",
            f"'comm' is not a task of strategy wbc_qp; allowed tasks: {WBC_TASKS}",
        ),
        (
            WRENCH,
            "    alpha: {weight: 0.01}",
            "    alfa: {weight: 0.01}",
            "alfa:",
            "controller.tasks.alfa",
            "'alfa' is not a task of strategy wrench_qp; "
            "allowed tasks: wrench, alpha, wrench_regularization",
        ),
        (
            WRENCH,
            "    alpha: {weight: 0.01}",
            "    posture: {weight: 0.01}",
            "posture:",
            "controller.tasks.posture",
            "'posture' is a task of strategy wbc_qp, not of wrench_qp; allowed tasks: wrench, "
            "alpha, wrench_regularization",
        ),
        (
            WBC,
            "      kd: 8.0",
            "      kd: 8.0\n      kv: 1.0",
            "kv:",
            "controller.tasks.posture.kv",
            "unknown key; allowed keys: weight, priority, kp, kd",
        ),
        (
            WRENCH,
            "    alpha: {weight: 0.01}",
            "    alpha: {weight: 0.01, priority: 1}",
            "alpha:",
            "controller.tasks.alpha.priority",
            "unknown key; allowed keys: weight",
        ),
        (
            WBC,
            "    com: {weight: 50.0}",
            "    com: {weight: -1.0}",
            "com:",
            "controller.tasks.com.weight",
            "expected a number >= 0, got -1.0",
        ),
        (
            WBC,
            "    com: {weight: 50.0}",
            "    com: {weight: high}",
            "com:",
            "controller.tasks.com.weight",
            "expected a number >= 0, got 'high'",
        ),
        (
            WBC,
            "    com: {weight: 50.0}",
            "    com: {weight: 1.0, priority: 0.5}",
            "com:",
            "controller.tasks.com.priority",
            "expected an integer >= 0, got 0.5",
        ),
        (
            WBC,
            "    com: {weight: 50.0}",
            "    com: {weight: 1.0, priority: -1}",
            "com:",
            "controller.tasks.com.priority",
            "expected an integer >= 0, got -1",
        ),
        (
            WBC,
            "      kp: 30.0",
            "      kp: -30.0",
            "kp: -30.0",
            "controller.tasks.posture.kp",
            "expected a number >= 0, got -30.0",
        ),
        (
            WBC,
            "    com: {weight: 50.0}",
            "    com: 50.0",
            "com:",
            "controller.tasks.com",
            "expected a mapping, got 50.0",
        ),
        (
            WBC,
            "    com: {weight: 50.0}",
            "    foot_contact: {hard: yes please}",
            "foot_contact:",
            "controller.tasks.foot_contact.hard",
            "expected true or false, got 'yes please'",
        ),
        (
            WBC,
            "{frame: pelvis}",
            "{frame: 3}",
            "frame:",
            "controller.tasks.base_orientation.frame",
            "expected a non-empty string, got 3",
        ),
        (
            WBC,
            "{mu: 0.5, n_facets: 8}",
            "{mu: 0.0, n_facets: 8}",
            "mu:",
            "controller.constraints.contact_wrench_cone.mu",
            "expected a number > 0 and <= 2, got 0.0",
        ),
        (
            WRENCH,
            "{f_min: 10.0}",
            "{mu: -0.3}",
            "mu:",
            "controller.constraints.contact_wrench_cone.mu",
            "expected a number > 0 and <= 2, got -0.3",
        ),
        (
            WBC,
            "{mu: 0.5, n_facets: 8}",
            "{mu: 0.5, n_facets: 2}",
            "n_facets:",
            "controller.constraints.contact_wrench_cone.n_facets",
            "expected an integer >= 3 and <= 32, got 2",
        ),
        (
            WBC,
            "{mu: 0.5, n_facets: 8}",
            "{mu: 0.5, n_facets: 4.5}",
            "n_facets:",
            "controller.constraints.contact_wrench_cone.n_facets",
            "expected an integer >= 3 and <= 32, got 4.5",
        ),
        (
            WRENCH,
            "{f_min: 10.0}",
            "{f_min: -1.0}",
            "f_min:",
            "controller.constraints.contact_wrench_cone.f_min",
            "expected a number >= 0, got -1.0",
        ),
        (
            WBC,
            "{scale: 0.9}",
            "{scale: 1.5}",
            "scale:",
            "controller.constraints.torque_limits.scale",
            "expected a number > 0 and <= 1, got 1.5",
        ),
        (
            WBC,
            "{scale: 0.9}",
            "{scale: 0}",
            "scale:",
            "controller.constraints.torque_limits.scale",
            "expected a number > 0 and <= 1, got 0",
        ),
        (
            WBC,
            "    torque_limits: {scale: 0.9}",
            "    joint_acceleration_limits: {max: 0.0}",
            "joint_acceleration_limits:",
            "controller.constraints.joint_acceleration_limits.max",
            "expected a number > 0, got 0.0",
        ),
        (
            WBC,
            "    torque_limits: {scale: 0.9}",
            "    torque_limit: {scale: 0.9}",
            "torque_limit:",
            "controller.constraints.torque_limit",
            "'torque_limit' is not a constraint of strategy wbc_qp; allowed constraints: "
            "contact_wrench_cone, torque_limits, joint_acceleration_limits",
        ),
        (
            WRENCH,
            "    contact_wrench_cone: {f_min: 10.0}",
            "    torque_limits: {scale: 0.5}",
            "torque_limits:",
            "controller.constraints.torque_limits",
            "'torque_limits' is a constraint of strategy wbc_qp, not of wrench_qp; "
            "allowed constraints: contact_wrench_cone",
        ),
        (
            ALPHA,
            "  icp: {k_icp: 50.0}",
            "  tasks:\n    com: {weight: 1.0}",
            "tasks:",
            "controller.tasks",
            "not used by strategy alpha_split; used by strategy: wrench_qp, wbc_qp",
        ),
        (
            ALPHA,
            "  icp: {k_icp: 50.0}",
            "  constraints: {}",
            "constraints:",
            "controller.constraints",
            "not used by strategy alpha_split; used by strategy: wrench_qp, wbc_qp",
        ),
        (
            ALPHA,
            "  icp: {k_icp: 50.0}",
            "  solver: proxqp",
            "solver:",
            "controller.solver",
            "not used by strategy alpha_split; used by strategy: wrench_qp, wbc_qp",
        ),
        (
            ALPHA.replace("  strategy: alpha_split\n", ""),
            "  icp: {k_icp: 50.0}",
            "  priority: strict",
            "priority:",
            "controller.priority",
            "not used by strategy alpha_split; used by strategy: wbc_qp",
        ),
        (
            WRENCH,
            "  solver: osqp",
            "  solver: osqp\n  priority: strict",
            "priority:",
            "controller.priority",
            "not used by strategy wrench_qp; used by strategy: wbc_qp",
        ),
        (
            WBC,
            "  priority: strict",
            "  priority: lexicographic",
            "priority:",
            "controller.priority",
            "'lexicographic' is not a valid priority; allowed: weighted, strict",
        ),
        (
            WBC,
            "  strategy: wbc_qp",
            "  strategy: mpc",
            "strategy:",
            "controller.strategy",
            "'mpc' is not a valid strategy; allowed: alpha_split, wrench_qp, wbc_qp",
        ),
        (
            WBC,
            "  solver: proxqp",
            "  solver: 7",
            "solver:",
            "controller.solver",
            "expected a non-empty string, got 7",
        ),
    ],
    ids=[
        "unknown-task-wbc",
        "unknown-task-wrench",
        "task-of-other-strategy",
        "unknown-key-in-task",
        "no-priority-in-wrench-qp",
        "negative-weight",
        "weight-wrong-type",
        "priority-not-int",
        "priority-negative",
        "negative-gain",
        "task-not-mapping",
        "bool-wrong-type",
        "frame-wrong-type",
        "mu-zero",
        "mu-negative-wrench-qp",
        "facets-too-few",
        "facets-not-int",
        "f-min-negative",
        "scale-above-1",
        "scale-zero",
        "acc-limit-zero",
        "unknown-constraint",
        "constraint-of-other-strategy",
        "tasks-alpha-split",
        "constraints-alpha-split",
        "solver-alpha-split",
        "priority-default-strategy",
        "priority-wrench-qp",
        "unknown-priority",
        "unknown-strategy",
        "solver-wrong-type",
    ],
)
def test_mistake_is_one_located_line(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    base: str,
    old: str,
    new: str,
    needle: str,
    key_path: str,
    expected: str,
) -> None:
    assert old in base
    text = base.replace(old, new)
    path = write(tmp_path, text)
    err = cli_error(path, capsys)
    assert err == f"{path}:{line_of(text, needle)}: {key_path}: {expected}"


# --- frames (checked once the robot model is loaded) ---------------------------------------------

FRAMES = ("root", "pelvis", "phantom", "left_sole", "right_sole")


def test_check_frames_reports_the_frame_line(tmp_path: Path) -> None:
    text = WBC.replace("{frame: pelvis}", "{frame: torso}")
    path = write(tmp_path, text)
    scenario = load_scenario(path)
    with pytest.raises(ConfigError) as info:
        check_frames(scenario, FRAMES)
    message = str(info.value)
    assert len(message.splitlines()) == 1
    assert message == (
        f"{path}:{line_of(text, 'frame:')}: controller.tasks.base_orientation.frame: "
        f"'torso' is not a frame of exo12 fixed to its root body; allowed: {', '.join(FRAMES)}"
    )


@pytest.mark.parametrize(
    "text",
    [WBC, WBC.replace("    base_orientation: {frame: pelvis}\n", ""), WRENCH, ALPHA],
    ids=["known-frame", "root-frame", "wrench-qp", "alpha-split"],
)
def test_check_frames_accepts(tmp_path: Path, text: str) -> None:
    check_frames(load_scenario(write(tmp_path, text)), FRAMES)


def test_check_frames_on_a_scenario_built_in_code() -> None:
    tasks = WbcQpTasks.model_validate({"base_orientation": {"frame": "torso"}})
    controller = WbcQpConfig(tasks=tasks)
    scenario = Scenario(name="coded", robot="exo12", duration=1.0, controller=controller)
    with pytest.raises(ConfigError, match=r"^<scenario coded>: controller\.tasks\.base_"):
        check_frames(scenario, FRAMES)


# --- the config package stays free of numerics ---------------------------------------------------


def test_reading_an_alpha_split_file_imports_no_numerics() -> None:
    code = (
        "import sys\n"
        "from wbc.config import load_scenario\n"
        f"load_scenario({str(ROOT / 'tasks' / 'exo12_alpha_split.yaml')!r}, robots=['exo12'])\n"
        "import wbc.config\n"
        "bad = sorted(m for m in ('numpy', 'pinocchio', 'qpsolvers') if m in sys.modules)\n"
        "print(','.join(bad))\n"
    )
    proc = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT
    )
    assert proc.stdout.strip() == ""


def test_source_built_in_code_reports_without_lines() -> None:
    source = ConfigSource(Path("<code>"))
    with pytest.raises(ConfigError, match=r"^<code>: controller\.tasks\.com\.weight: expected"):
        validate(
            Scenario,
            {
                "name": "x",
                "robot": "exo12",
                "duration": 1.0,
                "controller": {
                    "type": "balance",
                    "strategy": "wbc_qp",
                    "tasks": {"com": {"weight": -2}},
                },
            },
            source,
            context={"robots": ("exo12",)},
        )
