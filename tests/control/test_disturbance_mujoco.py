"""The ICP disturbance observer in MuJoCo, read from the run's log (``icp_disturbance_x/y``).

exo12, ``wbc_qp`` preset (``icp.disturbance: observed``), pushed sideways with 150 N for 0.2 s
at the phantom's point at the COM's height, so that the push carries no moment about the COM.
The independent value is the applied force: δ = F/(m ω₀) [m/s], with ω₀ = √(g/z) from the
logged COM height. The observer also sees what the distribution does not realise (the COP
tracking, the centroidal moment), so it is compared to within 15 % (measured: +10 %).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from wbc.config.scenario import load_scenario
from wbc.sim.runner import run_scenario

ROOT = Path(__file__).resolve().parents[2]
FORCE, START, DURATION = 150.0, 0.3, 0.2  # [N], [s], [s]
COM_BELOW_PHANTOM = 0.345  # [m]: the phantom's centre is this far above the COM


def _log(tmp_path: Path, disturbance: str) -> tuple[pd.DataFrame, float]:
    scenario = load_scenario(ROOT / "tasks" / "exo12_wbc_qp.yaml")
    push = scenario.pushes[0].model_copy(
        update={
            "body": "phantom",
            "point": (0.0, 0.0, -COM_BELOW_PHANTOM),
            "force": (0.0, FORCE, 0.0),
            "start": START,
            "duration": DURATION,
        }
    )
    controller = scenario.controller
    icp = controller.icp.model_copy(update={"disturbance": disturbance})
    scenario = scenario.model_copy(
        update={
            "pushes": (push,),
            "duration": 0.8,
            "controller": controller.model_copy(update={"icp": icp}),
        }
    )
    summary = run_scenario(scenario, tmp_path / disturbance)
    assert not summary.fell
    return pd.read_csv(tmp_path / disturbance / "log.csv"), summary.mass


def test_observer_reads_the_push_from_the_measured_icp(tmp_path: Path) -> None:
    log, mass = _log(tmp_path, "observed")
    during = log[(log.t > START + 0.06) & (log.t < START + DURATION)]
    w0 = np.sqrt(9.81 / during.com_z.to_numpy())
    expected = float(np.median(FORCE / (mass * w0)))
    delta_y = float(during.icp_disturbance_y.median())
    assert delta_y == pytest.approx(expected, rel=0.15)
    assert abs(float(during.icp_disturbance_x.median())) < 0.1 * expected
    before = log[log.t < START - 0.01]
    assert np.abs(before[["icp_disturbance_x", "icp_disturbance_y"]].to_numpy()).max() < 0.02
    after = log[log.t > START + DURATION + 0.25]
    assert abs(float(after.icp_disturbance_y.median())) < 0.2 * expected  # the push is gone
