"""Push outcomes in the paper's terms (§2.1) from a hand-written log."""

from __future__ import annotations

from pathlib import Path

from wbc.report.html_report import push_outcomes

LOG = """t,case,steps
0.0,inside_sz,0
0.5,inside_sz,0
0.6,outside_sz,0
0.7,inside_sz,0
1.0,inside_sz,0
1.1,outside_sp,0
1.2,outside_sp,1
1.5,inside_sz,1
2.0,inside_sz,1
2.1,outside_sz,1
2.2,outside_sz,1
"""


def test_each_window_gets_its_case(tmp_path: Path) -> None:
    log = tmp_path / "log.csv"
    log.write_text(LOG, encoding="utf-8")
    windows = [(0.5, 0.55), (1.0, 1.05), (2.0, 2.05), (0.0, 0.05), (3.0, 3.1)]
    outcomes = push_outcomes(log, windows, fall_time=2.2)
    assert outcomes == [
        "back into SZ",  # 0.5 .. 1.0: outside_sz at 0.6, no step
        "step",  # 1.0 .. 2.0: the steps column grew
        "back into SZ, fell at t = 2.200 s",  # 2.0 .. end: left the SZ, then the fall
        "inside SZ",  # 0.0 .. 0.5: never left
        "not reached (the run ended before)",
    ]
