"""Recorder: one CSV row per recorded tick, written and flushed as the run goes.

The file is line-buffered, so an interrupted run keeps every row recorded before the interruption
(pandas reads it with ``pandas.read_csv``). Values are written with ``repr`` precision for floats
(``nan`` for a value that does not exist at that tick, e.g. the torques of the tick where the
failure policy stopped); text cells (the case, the phase, the ``fallback`` outcome) as they are,
quoted as CSV quotes them if they hold a comma, a quote or a line break.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from types import TracebackType

__all__ = ["Recorder"]

_NEEDS_QUOTES = frozenset(',"\n\r')


def _text(value: str) -> str:
    """A text cell: as it is, or in double quotes (inner quotes doubled) when it must be."""
    if _NEEDS_QUOTES.isdisjoint(value):
        return value
    return '"' + value.replace('"', '""') + '"'


class Recorder:
    """Append rows of named columns to a CSV file.

    Args:
        path: output file (parent folders are created).
        columns: column names, in order.
    """

    def __init__(self, path: Path, columns: Sequence[str]) -> None:
        self.path = path
        self.columns = tuple(columns)
        path.parent.mkdir(parents=True, exist_ok=True)
        self._file = path.open("w", buffering=1, encoding="utf-8", newline="\n")
        self._file.write(",".join(self.columns) + "\n")
        self.rows = 0
        #: first value (the time ``t``) of the last row written, NaN before any
        self.last_t = float("nan")

    def append(self, values: Sequence[float | str]) -> None:
        """Write one row; ``values`` in column order."""
        if len(values) != len(self.columns):
            raise ValueError(f"row has {len(values)} values for {len(self.columns)} columns")
        # one write per row (line and newline together): an interruption leaves whole rows
        self._file.write(
            ",".join(_text(v) if isinstance(v, str) else repr(float(v)) for v in values) + "\n"
        )
        self.rows += 1
        first = values[0] if values else float("nan")
        self.last_t = float(first) if not isinstance(first, str) else float("nan")

    def rows_on_disk(self) -> tuple[int, float]:
        """(rows, first value of the last row) as the file holds them, once it is closed.

        A Ctrl-C (or SIGTERM) that lands inside :meth:`append`, after its write and before its
        count, leaves one row on disk that :attr:`rows` does not count; this reads the file's
        last row and counts it then. The file is only read from its end (its last 64 KiB).
        """
        rows, last_t = self.rows, self.last_t
        with self.path.open("rb") as f:
            f.seek(0, 2)
            size = f.tell()
            f.seek(max(0, size - 65536))
            tail = f.read().decode("utf-8", errors="replace")
        last = tail.rstrip("\n").rsplit("\n", 1)[-1]
        if size == 0 or last == ",".join(self.columns):
            return rows, last_t  # the header alone
        try:
            t = float(last.split(",", 1)[0])
        except ValueError:  # not a row this recorder wrote
            return rows, last_t
        same = t == last_t or (math.isnan(t) and math.isnan(last_t))
        if rows == 0 or not same:
            return rows + 1, t
        return rows, last_t

    def close(self) -> None:
        """Flush and close the file."""
        if not self._file.closed:
            self._file.close()

    def __enter__(self) -> Recorder:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()
