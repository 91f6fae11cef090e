"""Ctrl-C ends ``wbc run`` within a second at any stage, and says truly what was kept.

Each test starts ``python -m wbc run`` (this checkout's) in a subprocess, sends it SIGINT at a
given stage and checks: exit status 130, one ``wbc: interrupted ...`` line on stderr, no
traceback, the time from the signal to the exit under a second (the issue's bound; the only
wall-clock assertion here, a hang detector), and the files on disk against the message.
"""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pandas as pd
import pytest

from wbc.sim.outputs import MANIFEST

ROOT = Path(__file__).resolve().parents[2]
ENV = {**os.environ, "PYTHONPATH": str(ROOT)}
#: The issue's bound from Ctrl-C to the end of the process [s].
BOUND = 1.0


def _start(tmp_path: Path, text: str, *args: str) -> tuple[subprocess.Popen[str], Path]:
    path = tmp_path / "scenario.yaml"
    path.write_text(textwrap.dedent(text))
    out = tmp_path / "out"
    proc = subprocess.Popen(
        [sys.executable, "-m", "wbc", "run", str(path), "--out", str(out), *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=ENV,
        cwd=tmp_path,
    )
    assert proc.stdout is not None
    first = proc.stdout.readline()
    assert first.startswith(f"wbc run {path}: output folder {out}"), first
    return proc, out


def _interrupt(
    proc: subprocess.Popen[str], signum: signal.Signals = signal.SIGINT
) -> tuple[str, float]:
    """SIGINT (or ``signum``); the stderr line and the seconds from the signal to the end."""
    t0 = time.monotonic()
    proc.send_signal(signum)
    try:
        _, err = proc.communicate(timeout=30)
    finally:
        proc.kill()
    elapsed = time.monotonic() - t0
    assert proc.returncode == 130, err
    assert "Traceback" not in err, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("wbc: interrupted"), err
    return lines[0], elapsed


def test_ctrl_c_while_settling(tmp_path: Path) -> None:
    proc, out = _start(
        tmp_path,
        """\
        robot: exo12
        duration: 1.0
        stance: {width: 0.22, settle_time: 900.0}
        """,
    )
    time.sleep(2.0)  # loading (about a second), then settling for a long time
    line, elapsed = _interrupt(proc)
    assert elapsed < BOUND, elapsed
    settle = out / "settle.csv"
    match = re.fullmatch(
        r"wbc: interrupted while settling \(before the run's t = 0\): no tick of the run was "
        rf"recorded; {re.escape(str(settle))} keeps the (\d+) settling rows recorded",
        line,
    )
    assert match is not None, line
    rows = settle.read_text().splitlines()
    assert rows[0].startswith("t,base_x,base_y,base_z,fz_left,fz_right")
    # The message counted the rows on disk (a row written after the count is possible only
    # until the child stops; it is not).
    assert int(match.group(1)) == len(rows) - 1 > 10
    assert json.loads((out / MANIFEST).read_text())["status"] in ("interrupted", "killed")
    assert not (out / "log.csv").exists()


def test_ctrl_c_inside_a_long_physics_tick_is_answered_between_chunks(tmp_path: Path) -> None:
    """A tick of 400 000 physics steps (about 10 s of MuJoCo) is run in chunks: Ctrl-C is
    answered within a chunk. (Scenario files refuse more than 100 substeps, so the plant is
    made through the API.)"""
    script = textwrap.dedent(
        """\
        import sys
        import numpy as np
        from wbc.model.robot import load_robot
        from wbc.plant.mujoco_plant import MujocoPlant
        plant = MujocoPlant(load_robot("exo12"), period=0.001, substeps=400000)
        print("ready", flush=True)
        try:
            plant.step(np.zeros(12))
        except KeyboardInterrupt:
            print("interrupted", flush=True)
            sys.exit(130)
        print("finished", flush=True)
        """
    )
    proc = subprocess.Popen(
        [sys.executable, "-c", script],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=ENV,
        cwd=tmp_path,
    )
    assert proc.stdout is not None
    assert proc.stdout.readline().strip() == "ready"
    time.sleep(1.0)  # inside the tick's physics
    t0 = time.monotonic()
    proc.send_signal(signal.SIGINT)
    try:
        out, err = proc.communicate(timeout=30)
    finally:
        proc.kill()
    elapsed = time.monotonic() - t0
    assert proc.returncode == 130 and out.strip() == "interrupted", err
    assert elapsed < BOUND, elapsed


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM], ids=["ctrl_c", "sigterm"])
def test_ctrl_c_during_the_run_keeps_the_rows_it_says(
    tmp_path: Path, signum: signal.Signals
) -> None:
    proc, out = _start(
        tmp_path,
        """\
        robot: exo12
        duration: 900.0
        stance: {width: 0.22, settle_time: 0.05}
        controller: {type: balance, strategy: wbc_qp}
        """,
    )
    log = out / "log.csv"
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        # more than 200 rows below the header line (the race this once lost: the signal
        # came with exactly 200 rows written)
        if log.exists() and log.read_bytes().count(b"\n") > 201:
            break
        time.sleep(0.05)
    line, elapsed = _interrupt(proc, signum)
    assert elapsed < BOUND, elapsed
    match = re.fullmatch(
        rf"wbc: interrupted at t = [0-9.]+ s, in tick (\d+) of 900000: {re.escape(str(log))} "
        r"keeps the (\d+) rows recorded \(up to t = ([0-9.]+) s\); the log is flushed row by "
        r"row",
        line,
    )
    assert match, line
    rows = int(match.group(2))
    table = pd.read_csv(log)
    assert len(table) == rows > 200
    assert abs(table["t"].iloc[-1] - float(match.group(3))) < 5e-4  # printed to 1 ms
    assert json.loads((out / MANIFEST).read_text())["status"] == "interrupted"


HANG = """\
import sys
from pathlib import Path
import numpy as np
import proxsuite
from wbc.sim.outputs import OutputFolder
from wbc.sim.supervisor import run_supervised

def work():
    # a QP whose inequality rows are bounded below by 1e308: ProxQP iterates in C for minutes
    n = 30
    rng = np.random.default_rng(0)
    M = rng.standard_normal((n, n))
    qp = proxsuite.proxqp.dense.QP(n, 0, 10)
    qp.settings.eps_abs = 1e-10
    qp.settings.max_iter = 10**9
    qp.init(M @ M.T + np.eye(n), rng.standard_normal(n), None, None,
            rng.standard_normal((10, n)), np.full(10, 1e308), np.full(10, np.inf))
    folder.begin()
    with folder.open("log.csv") as f:
        f.write("t,x\\n0.0,1\\n0.001,2\\n0.002,")  # two whole rows, a third being written
        f.flush()
        print("solving", flush=True)
        qp.solve()
    return 0

folder = OutputFolder.claim(sys.argv[1], names=["log.csv"])
sys.exit(run_supervised(work, folder, "log.csv"))
"""


def test_ctrl_c_inside_a_solver_call_that_never_returns(tmp_path: Path) -> None:
    """Python cannot answer inside the C call: the supervisor kills the run and reports the
    complete rows on disk (the partly written one is not counted)."""
    script = tmp_path / "hang.py"
    script.write_text(HANG)
    out = tmp_path / "out"
    proc = subprocess.Popen(
        [sys.executable, str(script), str(out)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=ENV,
    )
    assert proc.stdout is not None
    assert proc.stdout.readline() == "solving\n"
    time.sleep(0.5)
    line, elapsed = _interrupt(proc)
    assert elapsed < BOUND, elapsed
    assert "did not stop within 0.5 s" in line and "was killed" in line
    assert f"{out / 'log.csv'} keeps the 2 rows recorded (up to t = 0.001 s)" in line
    assert json.loads((out / MANIFEST).read_text())["status"] == "killed"
