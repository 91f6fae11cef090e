"""``wbc compare CAMPAIGN.yaml [--out DIR] [--workers N] [--dask | --scheduler ADDRESS]``.

Reads and checks the campaign (a mistake is one located line, exit 2), picks the output folder
— a fresh ``runs/<name>-<time>`` by default; an existing non-empty folder only if it holds this
campaign's own results (its ``campaign.json`` names the same campaign), which then resumes —
prints it, runs the campaign on a process pool (every core) or Dask, and writes the report.
"""

from __future__ import annotations

import json
import signal
import sys
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from datetime import datetime
from pathlib import Path

from wbc.campaign.compare import run_campaign, summary_rows
from wbc.campaign.engine import Progress, dask_executor, process_pool
from wbc.campaign.report import markdown_table, write_report
from wbc.campaign.store import RESULTS_FILE, ResultStore
from wbc.config.campaign import Campaign, load_campaign
from wbc.exceptions import ConfigError
from wbc.model.registry import robot_names
from wbc.qp.solve import installed_solvers

__all__ = ["MARKER_FILE", "compare", "output_folder"]

MARKER_FILE = "campaign.json"


def output_folder(campaign: Campaign, out: str | None, root: Path = Path("runs")) -> Path:
    """The campaign's output folder, checked (see the module docstring).

    Raises:
        ConfigError: ``out`` is a non-empty folder that is not this campaign's.
    """
    if out is None:
        stamp = datetime.now().strftime("%Y%m%d-%H%M%S")
        folder, k = root / f"{campaign.name}-{stamp}", 1
        while folder.exists():
            folder, k = root / f"{campaign.name}-{stamp}-{k}", k + 1
        return folder
    folder = Path(out)
    if folder.exists() and any(folder.iterdir()):
        marker = folder / MARKER_FILE
        name = None
        if marker.is_file():
            try:
                name = json.loads(marker.read_text(encoding="utf-8")).get("campaign")
            except json.JSONDecodeError:
                name = None
        if name != campaign.name:
            raise ConfigError(
                f"{folder}: not empty and not the results of campaign {campaign.name!r}; "
                "give a new or empty folder (a campaign's own folder resumes it)"
            )
    return folder


@contextmanager
def _terminate_as_interrupt() -> Iterator[None]:
    """SIGTERM (``kill PID``) ends the campaign as Ctrl-C does: queued runs dropped, workers
    stopped, finished runs kept (in the main thread only: signals are delivered there)."""

    def interrupted(signum: int, frame: object) -> None:
        raise KeyboardInterrupt

    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGTERM, interrupted)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def compare(
    path: str,
    out: str | None,
    *,
    workers: int | None = None,
    dask: bool = False,
    scheduler: str | None = None,
) -> int:
    """Run the campaign file ``path``; returns the exit status (0)."""
    campaign = load_campaign(path, robots=robot_names(), solvers=installed_solvers())
    folder = output_folder(campaign, out)
    folder.mkdir(parents=True, exist_ok=True)
    (folder / MARKER_FILE).write_text(
        json.dumps({"campaign": campaign.name, "file": str(path)}) + "\n", encoding="utf-8"
    )
    engine = "dask" if (dask or scheduler) else "process pool"
    print(f"wbc compare {path}: output folder {folder} ({engine})", flush=True)
    wall0 = time.monotonic()
    executor = dask_executor(scheduler, workers) if engine == "dask" else process_pool(workers)
    try:
        with _terminate_as_interrupt(), executor as pool:
            outcome = run_campaign(campaign, folder, pool, Progress(sys.stderr))
    except KeyboardInterrupt:
        kept = len(ResultStore(folder).results)
        raise KeyboardInterrupt(
            f"compare interrupted: {kept} finished runs kept in {folder / RESULTS_FILE}; the "
            f"same command with --out {folder} resumes"
        ) from None
    wall = time.monotonic() - wall0
    written = write_report(outcome, folder, wall)
    stats = outcome.stats
    print(f"runs          {stats.executed} run, {stats.reused} reused, {wall:.0f} s wall")
    print(markdown_table(summary_rows(outcome), "nominal"))
    for item in written:
        print(f"wrote         {item}")
    return 0
