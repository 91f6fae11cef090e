"""The run's progress bar: its text and that it redraws one line."""

from __future__ import annotations

import io
from types import SimpleNamespace

from wbc.sim.progress import Progress


def test_line_reports_time_ratio_and_eta() -> None:
    bar = Progress(duration=8.0, t0=0.0, stream=io.StringIO())
    line = bar.line(simulated=2.0, wall=1.0)  # 2x real time, 6 s left -> 3 s
    assert "2.00 / 8.00 s" in line and "2.0x real time" in line and "ETA 3 s" in line


def test_redraws_in_place_and_ends_the_line() -> None:
    stream = io.StringIO()
    bar = Progress(duration=1.0, t0=0.5, stream=stream, interval=0.0)
    for k in range(1, 4):
        bar(SimpleNamespace(t=0.5 + 0.1 * k))
    bar.close()
    text = stream.getvalue()
    assert text.count("\r") == 3 and text.endswith("\n") and text.count("\n") == 1
    assert "0.30 / 1.00 s" in text.rsplit("\r", 1)[-1]


def test_silent_when_nothing_was_drawn() -> None:
    stream = io.StringIO()
    Progress(duration=1.0, t0=0.0, stream=stream).close()
    assert stream.getvalue() == ""
