"""Stopping ``wbc compare`` leaves no process behind and keeps every finished run.

* ``kill PID`` (SIGTERM) to the command: it stops as on Ctrl-C — exit status 130, one line
  saying how many finished runs it kept and how to resume — and its pool workers end with it;
* SIGKILL to the command alone (no handler can run): its workers notice their parent has gone
  and end by themselves.

The processes are read from Linux's ``/proc`` (the parent of each process).
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from wbc.campaign.store import RESULTS_FILE
from wbc.cli import EXIT_INTERRUPTED

ROOT = Path(__file__).resolve().parents[2]
CAMPAIGN = f"""\
name: stop
robot: exo12
presets: {ROOT / "tasks"}
strategies:
  - {{strategy: alpha_split}}
directions: 4
recovery: 1.0
bisection: {{tolerance: 0.1, upper: 0.6, max_runs: 6}}
"""


def _children(pid: int) -> set[int]:
    out = set()
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                stat = (entry / "stat").read_text()
            except OSError:  # ended meanwhile
                continue
            if int(stat.rsplit(")", 1)[1].split()[1]) == pid:
                out.add(int(entry.name))
    return out


def _alive(pids: set[int]) -> set[int]:
    alive = set()
    for pid in pids:
        try:
            state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
        except OSError:
            continue
        if state != "Z":
            alive.add(pid)
    return alive


def _start(tmp_path: Path) -> tuple[subprocess.Popen[str], Path, set[int]]:
    """The campaign under way with at least one run stored; its worker processes."""
    path = tmp_path / "stop.yaml"
    path.write_text(CAMPAIGN)
    folder = tmp_path / "out"
    process = subprocess.Popen(
        [sys.executable, "-m", "wbc", "compare", str(path), "--out", str(folder), "--workers", "2"],
        cwd=ROOT,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )
    deadline = time.monotonic() + 300
    store = folder / RESULTS_FILE
    while not (store.exists() and store.read_text().strip()):
        assert process.poll() is None, process.communicate()[1]
        assert time.monotonic() < deadline, "no run stored in 300 s"
        time.sleep(0.1)
    return process, folder, _children(process.pid)


def _gone_within(pids: set[int], seconds: float) -> set[int]:
    deadline = time.monotonic() + seconds
    while _alive(pids) and time.monotonic() < deadline:
        time.sleep(0.1)
    return _alive(pids)


def test_sigterm_stops_like_ctrl_c_keeps_the_runs_and_leaves_no_worker(tmp_path: Path) -> None:
    process, folder, children = _start(tmp_path)
    try:
        assert len(children) >= 2  # the pool's workers (and spawn's resource tracker)
        process.send_signal(signal.SIGTERM)
        _, err = process.communicate(timeout=60)
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
    assert process.returncode == EXIT_INTERRUPTED
    kept = [json.loads(line) for line in (folder / RESULTS_FILE).read_text().splitlines()]
    last = err.strip().splitlines()[-1]
    assert last.startswith(f"wbc: compare interrupted: {len(kept)} finished runs kept in ")
    assert f"--out {folder} resumes" in last
    assert not _gone_within(children, 10.0)


def test_sigkill_of_the_command_alone_ends_its_workers(tmp_path: Path) -> None:
    process, _, children = _start(tmp_path)
    try:
        workers = {p for p in children if "spawn_main" in Path(f"/proc/{p}/cmdline").read_text()}
        assert len(workers) == 2
        os.kill(process.pid, signal.SIGKILL)  # the command only, not its process group
        process.wait(timeout=30)
        assert not _gone_within(workers, 10.0)
    finally:
        os.killpg(process.pid, signal.SIGKILL)
        process.wait()
