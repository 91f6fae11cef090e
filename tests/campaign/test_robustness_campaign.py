"""Every robustness axis through the engine on a reduced campaign (slow: ~60 runs)."""

from __future__ import annotations

from pathlib import Path

import pytest

from wbc.campaign.compare import run_campaign, summary_rows
from wbc.campaign.engine import process_pool
from wbc.campaign.report import write_report
from wbc.config.campaign import load_campaign

ROOT = Path(__file__).resolve().parents[2]
REDUCED = f"""\
name: robustness_reduced
robot: exo12
presets: {ROOT / "tasks"}
strategies:
  - {{strategy: alpha_split}}
directions: 2
recovery: 1.5
bisection: {{tolerance: 0.25, upper: 0.6, max_runs: 6}}
axes:
  push_body: [pelvis]
  push_start: [0.05]
  push_timing: [correction, step]
  operator_mass: [1.3]
  friction: [0.3]
  noise_q: [0.002]
  delay: [1]
  torque_scale: [0.5]
"""


@pytest.mark.slow
def test_every_axis_runs_and_gets_its_plot(tmp_path: Path) -> None:
    path = tmp_path / "reduced.yaml"
    path.write_text(REDUCED)
    campaign = load_campaign(path)
    with process_pool() as pool:
        outcome = run_campaign(campaign, tmp_path / "out", pool)
    written = write_report(outcome, tmp_path / "out")
    plots = [p for p in written if p.suffix == ".png"]
    assert len(plots) == len(campaign.conditions()) == 10
    rows = summary_rows(outcome)
    nominal = next(r for r in rows if r["condition"] == "nominal")
    assert nominal["J_min"] > 0.0
    for row in rows:
        assert row["runs"] > 0
