"""The ``wbc`` command: listings, validation, runs, and one-line errors with exit status 2."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

from wbc.cli import main
from wbc.model.registry import robot_names

ROOT = Path(__file__).resolve().parents[1]
TASKS = sorted((ROOT / "tasks").glob("*.yaml"))


def _line_of(text: str, needle: str) -> int:
    return next(i for i, line in enumerate(text.splitlines(), 1) if needle in line)


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "scenario.yaml"
    path.write_text(text)
    return path


GOOD = """\
robot: exo12
duration: 0.3
stance:
  width: 0.22
  settle_time: 0.1
pushes:
  - body: phantom
    force: [50.0, 0.0, 0.0]
    start: 0.05
    duration: 0.1
"""


def test_models_lists_every_robot(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["models"]) == 0
    out = capsys.readouterr().out
    for name in robot_names():
        assert name in out
    assert "83.00" in out  # exo12 mass [kg]


def test_models_unknown_robot_lists_robots(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["models", "exo13"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    assert "exo13" in err and all(name in err for name in robot_names())


@pytest.mark.parametrize("path", TASKS, ids=[p.name for p in TASKS])
def test_shipped_scenarios_validate(path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["validate", str(path)]) == 0
    assert "ok" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("text", "needle", "expected"),
    [
        (GOOD.replace("    force:", "    forse:"), "forse", "pushes[0].forse: unknown key"),
        (GOOD.replace("robot: exo12", "robot: exo13"), "robot:", "exo12, talos_legs"),
        (GOOD.replace("duration: 0.3", "duration: fast"), "duration: fast", "duration"),
        (GOOD.replace("    start: 0.05\n", ""), "- body", "missing required key 'start'"),
    ],
    ids=["unknown-key", "unknown-robot", "wrong-type", "missing-field"],
)
def test_validate_errors_name_file_line_and_key(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], text: str, needle: str, expected: str
) -> None:
    path = _write(tmp_path, text)
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    assert f"{path}:{_line_of(text, needle)}:" in err
    assert expected in err


def test_run_push_on_missing_body_is_config_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    text = GOOD.replace("body: phantom", "body: backpack")
    path = _write(tmp_path, text)
    assert main(["run", str(path), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    assert f"{path}:{_line_of(text, 'backpack')}: pushes[0].body" in err
    assert "phantom" in err and "pelvis" in err  # the allowed bodies are listed


def test_run_writes_log_pandas_reads(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = _write(tmp_path, GOOD)
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out)]) == 0
    stdout = capsys.readouterr().out
    assert "standing" in stdout
    log = pd.read_csv(out / "log.csv")
    assert len(log) == 300
    # One row per tick, stamped with the state time at the tick's start.
    assert log["t"].iloc[0] == pytest.approx(0.0)
    assert log["t"].iloc[-1] == pytest.approx(0.299)
    for column in ("com_x", "cop_meas_x", "fz_left", "tau_left_knee", "tau_applied_right_knee"):
        assert column in log.columns
    # Weight carried by the feet: mean total normal force = m g within 1 %.
    assert (log["fz_left"] + log["fz_right"]).mean() == pytest.approx(83.0 * 9.81, rel=0.01)


WBC_QP = """\
robot: exo12
duration: 0.3
controller:
  type: balance
  strategy: wbc_qp
  tasks:
    base_orientation: {frame: pelvis}
  constraints:
    contact_wrench_cone: {mu: 0.7}
"""


@pytest.mark.parametrize(
    ("text", "needle", "expected"),
    [
        (
            WBC_QP.replace("base_orientation:", "base_orient:"),
            "base_orient:",
            "controller.tasks.base_orient: 'base_orient' is not a task of strategy wbc_qp; "
            "allowed tasks: com, cop, angular_momentum, base_orientation, posture,",
        ),
        (
            WBC_QP.replace("mu: 0.7", "mu: 0"),
            "mu:",
            "controller.constraints.contact_wrench_cone.mu: expected a number > 0 and <= 2, got 0",
        ),
        (
            WBC_QP.replace("strategy: wbc_qp", "strategy: alpha_split"),
            "tasks:",
            "controller.tasks: not used by strategy alpha_split; used by strategy: wrench_qp, "
            "wbc_qp",
        ),
        (
            WBC_QP.replace("  tasks:", "  solver: cplex\n  tasks:"),
            "solver:",
            "controller.solver: 'cplex' is not an installed QP solver; installed solvers: ",
        ),
    ],
    ids=["unknown-task", "friction-not-positive", "tasks-for-alpha-split", "unknown-solver"],
)
def test_validate_task_stack_errors(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], text: str, needle: str, expected: str
) -> None:
    path = _write(tmp_path, text)
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    assert err.startswith(f"wbc: error: {path}:{_line_of(text, needle)}: {expected}")


def test_run_unknown_frame_is_config_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    text = WBC_QP.replace("frame: pelvis", "frame: torso")
    path = _write(tmp_path, text)
    line = _line_of(text, "frame: torso")
    for command in (["validate", str(path)], ["run", str(path), "--out", str(tmp_path / "out")]):
        assert main(command) == 2  # validate loads the robot model for frames too
        err = capsys.readouterr().err.strip()
        assert len(err.splitlines()) == 1
        assert (
            f"{path}:{line}: controller.tasks.base_orientation.frame: 'torso' is not a frame"
        ) in err
        assert "fixed to its root body" in err
        assert "pelvis" in err  # the frames fixed to the root body are listed ...
        assert "left_sole" not in err  # ... not the others, which base_orientation cannot orient
    assert not (tmp_path / "out").exists()  # nothing ran


def test_validate_every_task_file_at_once() -> None:
    names = {path.name for path in TASKS}
    for robot in ("exo12", "talos_legs"):
        for strategy in ("alpha_split", "wrench_qp", "wbc_qp"):
            assert f"{robot}_{strategy}.yaml" in names
    proc = _wbc("validate", *(str(path) for path in TASKS))
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr == ""
    lines = proc.stdout.strip().splitlines()
    assert [line.split(": ok ")[0] for line in lines] == [str(path) for path in TASKS]


def _wbc(*args: str, models_dir: Path | None = None) -> subprocess.CompletedProcess[str]:
    """Run ``python -m wbc ARGS`` in a subprocess (optionally with another models folder)."""
    env = dict(os.environ)
    if models_dir is not None:
        env["WBC_MODELS_DIR"] = str(models_dir)
    return subprocess.run(
        [sys.executable, "-m", "wbc", *args], capture_output=True, text=True, env=env, check=False
    )


def test_missing_model_file_is_model_error(tmp_path: Path) -> None:
    proc = _wbc("models", "exo12", models_dir=tmp_path)
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    assert "exo12.xml" in proc.stderr and "not found" in proc.stderr


def test_malformed_model_file_is_model_error(tmp_path: Path) -> None:
    (tmp_path / "exo12").mkdir()
    (tmp_path / "exo12" / "exo12.xml").write_text("<mujoco><worldbody><body name='x'>")
    proc = _wbc("models", "exo12", models_dir=tmp_path)
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    assert proc.stderr.startswith("wbc: error: exo12:") and "exo12.xml" in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1


def test_bad_command_line_exits_2() -> None:
    proc = _wbc("run")
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr


INFEASIBLE_WBC_QP = """\
robot: exo12
duration: 0.3
stance: {width: 0.22, settle_time: 0.02}
controller:
  type: balance
  strategy: wbc_qp
  solver: daqp
  constraints:
    torque_limits: {scale: 0.01}                              # 1 % of the motors' limits
    joint_acceleration_limits: {enabled: true, max: 1.0}      # and no falling allowed: infeasible
  failure: {hold_ticks: 20, safe_mode_ticks: 40}
"""


def test_run_stopped_by_the_failure_policy_exits_cleanly(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """An infeasible wbc_qp: 40 ticks of safe mode, then the policy's status line, exit 0."""
    path = _write(tmp_path, INFEASIBLE_WBC_QP)
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out)]) == 0
    captured = capsys.readouterr()
    assert "Traceback" not in captured.err and "error" not in captured.err
    lines = captured.out.splitlines()
    outcome = next(line for line in lines if line.startswith("outcome"))
    assert outcome.startswith("outcome       stopped by the failure policy at t = 0.040 s: wbc_qp ")
    assert "not solved by daqp" in outcome
    assert "likely at fault: controller.constraints.torque_limits.scale" in outcome
    assert "fallback      accept 0, retry 0, hold 0, safe 40, stop 1 (ticks)" in lines
    log = pd.read_csv(out / "log.csv")
    assert log["fallback"].tolist() == ["safe"] * 40 + ["stop"]
    assert any(line.startswith("figure") for line in lines)  # Fig. 7 is drawn from that log
