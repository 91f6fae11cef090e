"""Other formats of a run's log: ``log.parquet`` from the streamed ``log.csv``.

The CSV is what the recorder writes and flushes row by row (an interrupted run keeps it); a
Parquet file is only valid once its footer is written, so it is made at the end of the run from
the CSV, with the same columns (documented in ``docs/log_columns.md``) and types: numbers as
float64, the text columns (``case``, ``phase``, ``fallback``) as strings. Needs pandas and
pyarrow (optional extra ``wbc[parquet]``).
"""

from __future__ import annotations

from pathlib import Path

from wbc.exceptions import WbcError

__all__ = ["LOG_FORMATS", "PARQUET_FILE", "write_parquet"]

#: Values of ``wbc run --log-format``.
LOG_FORMATS = ("csv", "parquet")
#: The Parquet log's name, beside ``log.csv``.
PARQUET_FILE = "log.parquet"


def write_parquet(csv_path: Path) -> Path:
    """Write ``log.parquet`` beside ``csv_path`` (same table) and return its path.

    Raises:
        WbcError: pandas or pyarrow is not installed.
    """
    try:
        import pandas as pd
        import pyarrow  # noqa: F401  (pandas' Parquet engine)
    except ImportError as exc:  # an optional dependency
        raise WbcError(
            "--log-format parquet needs pandas and pyarrow: pip install 'wbc[parquet]'"
        ) from exc
    table = pd.read_csv(csv_path, keep_default_na=False, na_values=["nan"])
    path = csv_path.parent / PARQUET_FILE
    table.to_parquet(path, engine="pyarrow", index=False)
    return path
