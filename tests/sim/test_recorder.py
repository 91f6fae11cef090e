"""``Recorder.rows_on_disk``: the row count an interrupted run reports is the file's.

A Ctrl-C can land inside ``Recorder.append`` after the row is written and before it is counted
(seen once in CI: the message said 247 rows, pandas read 248). The interruption is reproduced
here by undoing the count of the last append; the file is then read back with pandas, an
independent reader.
"""

from __future__ import annotations

import math
from pathlib import Path

import pandas as pd

from wbc.sim.recorder import Recorder


def _recorder(tmp_path: Path, rows: int) -> Recorder:
    recorder = Recorder(tmp_path / "log.csv", ("t", "x", "case"))
    for k in range(rows):
        recorder.append((0.001 * k, float(k) ** 0.5, "inside_sz"))
    return recorder


def test_counted_rows_are_the_files(tmp_path: Path) -> None:
    recorder = _recorder(tmp_path, 5)
    recorder.close()
    table = pd.read_csv(recorder.path)
    assert recorder.rows_on_disk() == (len(table), float(table["t"].iloc[-1])) == (5, 0.004)


def test_a_row_written_but_not_counted_is_counted(tmp_path: Path) -> None:
    recorder = _recorder(tmp_path, 5)
    recorder.rows, recorder.last_t = 4, 0.003  # the interrupt between the write and the count
    recorder.close()
    table = pd.read_csv(recorder.path)
    assert recorder.rows_on_disk() == (len(table), float(table["t"].iloc[-1])) == (5, 0.004)


def test_a_row_counted_but_its_time_not_yet_set(tmp_path: Path) -> None:
    recorder = _recorder(tmp_path, 5)
    recorder.last_t = 0.003  # the interrupt between the count and the time of the last append
    recorder.close()
    table = pd.read_csv(recorder.path)
    assert recorder.rows_on_disk() == (len(table), float(table["t"].iloc[-1])) == (5, 0.004)


def test_a_text_cell_with_a_line_break_is_one_row(tmp_path: Path) -> None:
    recorder = Recorder(tmp_path / "log.csv", ("t", "note"))
    recorder.append((0.0, "two\nlines"))
    recorder.append((0.001, "one, quoted"))
    recorder.close()
    table = pd.read_csv(recorder.path)
    assert recorder.rows_on_disk() == (len(table), float(table["t"].iloc[-1])) == (2, 0.001)


def test_the_header_alone_and_the_first_row(tmp_path: Path) -> None:
    empty = _recorder(tmp_path / "a", 0)
    empty.close()
    rows, last_t = empty.rows_on_disk()
    assert rows == 0 and math.isnan(last_t)
    first = _recorder(tmp_path / "b", 1)
    first.rows, first.last_t = 0, math.nan  # interrupted inside the very first append
    first.close()
    assert first.rows_on_disk() == (1, 0.0)
