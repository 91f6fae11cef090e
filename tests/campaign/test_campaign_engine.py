"""Real MuJoCo campaigns on the engine: known outcomes, kill and resume, Dask = process pool.

* a tiny push (2 N s) stands and a push of three times the ideal LIP's limit falls, for every
  strategy of the default campaign, forward and to the left;
* a small campaign (alpha_split: deterministic, no solver) started as ``wbc compare`` in a
  subprocess is killed once half of its runs are stored, then resumed on a process pool: no
  finished run is run again, every stored one is reused;
* the same campaign from scratch on a Dask ``LocalCluster`` gives the same result table and
  the same runs (tick times and wall times aside: they measure the machine).
"""

from __future__ import annotations

import contextlib
import csv
import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from wbc.campaign.compare import TIMING_COLUMNS, run_campaign, summary_rows
from wbc.campaign.engine import dask_executor, process_pool
from wbc.campaign.lip_limit import capture_impulse, lip_problem
from wbc.campaign.report import write_report
from wbc.campaign.run import execute
from wbc.campaign.spec import build_spec, direction_angle
from wbc.campaign.store import RESULTS_FILE
from wbc.config.campaign import load_campaign
from wbc.config.scenario import load_scenario
from wbc.model.robot import load_robot

ROOT = Path(__file__).resolve().parents[2]
DEFAULT = ROOT / "tasks" / "campaigns" / "default.yaml"
SMALL = f"""\
name: small
robot: exo12
presets: {ROOT / "tasks"}
strategies:
  - {{strategy: alpha_split}}
directions: 2
recovery: 1.0
bisection: {{tolerance: 0.25, upper: 0.6, max_runs: 6}}
"""
RUN_TIMING = ("tick_median_us", "tick_max_us", "wall")


def test_tiny_push_stands_and_far_beyond_the_lip_limit_falls() -> None:
    """Forward and to the left, every strategy: 2 N s stands, 3 × J_LIP falls (12 runs on a
    process pool, through the campaign's own run function)."""
    campaign = load_campaign(DEFAULT)
    robot = load_robot(campaign.robot)
    specs, cases = [], []
    for direction in (0, 4):
        theta = direction_angle(direction, campaign.directions)
        for entry in campaign.strategies:
            scenario = load_scenario(campaign.preset_path(entry))
            limit = capture_impulse(lip_problem(robot, scenario, campaign.push.duration), theta)
            for impulse, expected in ((2.0, True), (3.0 * limit, False)):
                specs.append(build_spec(campaign, entry, campaign.condition, direction, impulse))
                cases.append((entry.label, direction, impulse, expected))
    with process_pool(2) as pool:
        results = list(pool.map(execute, specs))
    for (label, direction, impulse, expected), result in zip(cases, results, strict=True):
        assert result["stood"] == expected, (label, direction, impulse, result["reason"])
        if expected:
            assert result["reason"] == "at rest"


def _rows(path: Path, skip: tuple[str, ...]) -> list[dict[str, str]]:
    with path.open() as f:
        return [{k: v for k, v in row.items() if k not in skip} for row in csv.DictReader(f)]


def _stored_keys(folder: Path) -> list[str]:
    path = folder / RESULTS_FILE
    if not path.exists():
        return []
    keys = []
    for line in path.read_text().splitlines():
        with contextlib.suppress(json.JSONDecodeError):  # a line cut short by the kill
            keys.append(json.loads(line)["key"])
    return keys


def test_killed_campaign_resumes_without_rerun_and_dask_matches(tmp_path: Path) -> None:
    path = tmp_path / "small.yaml"
    path.write_text(SMALL)
    campaign = load_campaign(path)
    folder = tmp_path / "pool"
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    process = subprocess.Popen(
        [sys.executable, "-m", "wbc", "compare", str(path), "--out", str(folder), "--workers", "2"],
        cwd=ROOT,
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    deadline = time.monotonic() + 300
    try:
        while len(_stored_keys(folder)) < 3 and process.poll() is None:
            assert time.monotonic() < deadline, "the campaign stored no 3 runs in 300 s"
            time.sleep(0.1)
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
        process.wait()
    first = _stored_keys(folder)
    assert len(first) >= 3
    with process_pool(2) as pool:
        resumed = run_campaign(campaign, folder, pool)
    total = len(resumed.runs)
    assert not set(resumed.stats.executed_keys) & set(first)  # no finished run ran again
    assert resumed.stats.reused == len(set(first))
    assert resumed.stats.executed == total - len(set(first))
    assert total > len(first)  # it was killed half-way, not at the end
    write_report(resumed, folder)

    with dask_executor(workers=2) as executor:
        fresh = run_campaign(campaign, tmp_path / "dask", executor)
    write_report(fresh, tmp_path / "dask")
    assert fresh.stats.reused == 0
    assert _rows(folder / "table.csv", TIMING_COLUMNS) == _rows(
        tmp_path / "dask" / "table.csv", TIMING_COLUMNS
    )
    assert _rows(folder / "runs.csv", RUN_TIMING) == _rows(
        tmp_path / "dask" / "runs.csv", RUN_TIMING
    )
    # The search did find something between a stand and a fall in each direction.
    for row in summary_rows(fresh):
        assert row["J_min"] > 0.0 and math.isfinite(row["region_fraction"])
        assert 0.0 < row["region_fraction"] < 1.0


def test_scheduler_address_path_matches_the_process_pool(tmp_path: Path) -> None:
    """``--scheduler ADDRESS``: the executor of a Dask scheduler given by its address (here a
    LocalCluster's, started by the test as a user would start one) gives the pool's table."""
    distributed = pytest.importorskip("distributed", reason="optional dependency dask missing")
    path = tmp_path / "tiny.yaml"
    path.write_text(SMALL.replace("max_runs: 6", "max_runs: 2"))
    campaign = load_campaign(path)
    with process_pool(2) as pool:
        pooled = run_campaign(campaign, tmp_path / "pool", pool)
    write_report(pooled, tmp_path / "pool")
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
        ) as cluster,
        dask_executor(cluster.scheduler_address) as executor,
    ):
        remote = run_campaign(campaign, tmp_path / "remote", executor)
    write_report(remote, tmp_path / "remote")
    assert remote.stats.executed == len(remote.runs) == len(pooled.runs) >= 4
    assert _rows(tmp_path / "pool" / "runs.csv", RUN_TIMING) == _rows(
        tmp_path / "remote" / "runs.csv", RUN_TIMING
    )
