"""Recorder: one CSV row per recorded tick, written and flushed as the run goes.

The file is line-buffered, so an interrupted run keeps every row recorded before the interruption
(pandas reads it with ``pandas.read_csv``). Values are written with ``repr`` precision for floats
(``nan`` for a value that does not exist at that tick, e.g. the torques of the tick where the
failure policy stopped); text cells (the case, the phase, the ``fallback`` outcome) as they are,
quoted as CSV quotes them if they hold a comma, a quote or a line break.
"""

from __future__ import annotations

import csv
import io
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

        Counted from the file itself (its complete CSV records after the header), not from
        :attr:`rows` and :attr:`last_t`: a Ctrl-C (or SIGTERM) can land inside :meth:`append`
        after its write and before either counter is updated. Reads the whole file, once, at
        the end of an interrupted run.
        """
        data = self.path.read_bytes()
        complete = data[: data.rfind(b"\n") + 1].decode("utf-8", errors="replace")
        records = list(csv.reader(io.StringIO(complete, newline="")))[1:]  # after the header
        if not records:
            return 0, float("nan")
        try:
            return len(records), float(records[-1][0])
        except (IndexError, ValueError):  # an empty or text first column
            return len(records), float("nan")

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
