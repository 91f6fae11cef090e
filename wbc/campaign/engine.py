"""The campaign engine: every bisection chain scheduled concurrently on one executor.

The executor is any :class:`concurrent.futures.Executor`: a process pool with one worker per
core by default (:func:`process_pool`), or Dask distributed's (``Client(...).get_executor()``,
:func:`dask_executor`: a scheduler at an address, or a local cluster), so one code path serves
both. Each chain (strategy, condition, direction) has at most one run in flight; when a run
ends its result is appended to the :class:`~wbc.campaign.store.ResultStore` and the chain's next
probe is submitted. A run already in the store is not submitted again. A one-line progress bar
(runs done / expected total, ETA) is written to stderr.
"""

from __future__ import annotations

import math
import multiprocessing
import os
import sys
import threading
import time
from collections.abc import Callable, Iterator, Mapping
from concurrent.futures import FIRST_COMPLETED, Executor, Future, ProcessPoolExecutor, wait
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any, Protocol, TextIO

from wbc.campaign.run import execute
from wbc.campaign.spec import RunSpec
from wbc.campaign.store import ResultStore
from wbc.exceptions import WbcError

__all__ = [
    "ChainKey",
    "EngineStats",
    "Progress",
    "Search",
    "dask_executor",
    "process_pool",
    "run_chains",
]

ChainKey = tuple[str, str, int]
"""(strategy label, condition label, direction index)."""


class Search(Protocol):
    """The search of one direction, probe by probe (:class:`~wbc.campaign.bisection.Chain`,
    :class:`~wbc.campaign.sweep.Sweep`)."""

    probes: list[tuple[float, bool]]

    def next_impulse(self) -> float | None:
        """The next impulse to run [N s], or None when done."""
        ...

    def record(self, impulse: float, stood: bool) -> None:
        """The outcome of the probe at ``impulse``."""
        ...

    @property
    def result(self) -> float:
        """The largest impulse survived below the first fall [N s]."""
        ...

    def remaining_estimate(self) -> int:
        """Probes still expected."""
        ...


PARENT_POLL = 0.5
"""How often a pool worker checks that the process that started it is alive [s]."""


def _exit_with_parent(parent: int) -> None:
    """Pool worker initializer: end this worker once ``parent`` has gone (killed with
    SIGKILL, say): a worker of a dead pool waits for work forever otherwise."""

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(PARENT_POLL)
        os._exit(1)

    threading.Thread(target=watch, name="wbc-parent-watch", daemon=True).start()


@contextmanager
def process_pool(workers: int | None = None) -> Iterator[Executor]:
    """A process pool of ``workers`` processes (default: every core), started with ``spawn``
    (no MuJoCo state forked); each worker ends by itself when this process is gone."""
    count = workers or os.cpu_count() or 1
    pool = ProcessPoolExecutor(
        count,
        mp_context=multiprocessing.get_context("spawn"),
        initializer=_exit_with_parent,
        initargs=(os.getpid(),),
    )
    try:
        yield pool
    except BaseException:  # interrupted: drop the queued runs (the store keeps the finished)
        pool.shutdown(wait=False, cancel_futures=True)
        raise
    pool.shutdown(wait=True)


@contextmanager
def dask_executor(address: str | None = None, workers: int | None = None) -> Iterator[Executor]:
    """Dask distributed's executor: on the scheduler at ``address``, or on a local cluster of
    ``workers`` single-threaded worker processes (default: every core).

    Raises:
        WbcError: Dask distributed is not installed (``pip install 'wbc[campaign]'``).
    """
    try:
        from distributed import Client, LocalCluster
    except ImportError as error:  # pragma: no cover - depends on the installation
        raise WbcError("Dask distributed is not installed: pip install 'wbc[campaign]'") from error
    if address is not None:
        with Client(address) as client:
            yield client.get_executor(pure=False)
        return
    count = workers or os.cpu_count() or 1
    with (
        LocalCluster(
            n_workers=count, threads_per_worker=1, processes=True, dashboard_address=None
        ) as cluster,
        Client(cluster) as client,
    ):
        yield client.get_executor(pure=False)


@dataclass
class Progress:
    """``compare: 37/120 runs (12 reused), ETA 1m23s`` on one stderr line, rewritten."""

    stream: TextIO | None = sys.stderr
    started: float = field(default_factory=time.monotonic)
    last: float = 0.0
    open_line: bool = False

    def end_line(self) -> None:
        """End the bar's line if one is being rewritten (before an error or a stop)."""
        if self.stream is not None and self.open_line:
            self.stream.write("\n")
            self.stream.flush()
            self.open_line = False

    def update(self, done: int, reused: int, total: int, *, final: bool = False) -> None:
        """Show ``done`` of ``total`` runs (``reused`` of them from the store)."""
        if self.stream is None:
            return
        now = time.monotonic()
        if not final and now - self.last < 0.5:
            return
        self.last = now
        ran = done - reused
        elapsed = now - self.started
        remaining = max(0, total - done)
        eta = "?" if ran == 0 else _duration(elapsed / ran * remaining)
        end = "\n" if final else ""
        self.open_line = not final
        self.stream.write(
            f"\rcompare: {done}/{total} runs ({reused} reused), "
            f"{_duration(elapsed)} elapsed, ETA {eta}   {end}"
        )
        self.stream.flush()


def _duration(seconds: float) -> str:
    minutes, secs = divmod(math.ceil(seconds), 60)
    return f"{minutes}m{secs:02d}s" if minutes else f"{secs}s"


@dataclass
class EngineStats:
    """What the engine did: runs executed now, runs reused from the store."""

    executed: int = 0
    reused: int = 0
    executed_keys: list[str] = field(default_factory=list)


def run_chains(
    chains: Mapping[ChainKey, Search],
    make_spec: Callable[[ChainKey, float], RunSpec],
    executor: Executor,
    store: ResultStore,
    progress: Progress | None = None,
    task: Callable[[RunSpec], dict[str, Any]] = execute,
) -> EngineStats:
    """Drive every chain to its end, its probes run on ``executor``.

    Args:
        chains: the searches, by key (modified in place).
        make_spec: the run of a chain's probe at an impulse [N s].
        executor: where runs execute.
        store: finished runs (read to skip, appended to as runs end).
        progress: the progress bar, if any.
        task: the function a worker runs on a spec (plain data in and out).
    """
    stats = EngineStats()
    pending: dict[Future[dict[str, Any]], tuple[ChainKey, RunSpec]] = {}

    def total() -> int:
        done = stats.executed + stats.reused
        return done + len(pending) + sum(c.remaining_estimate() for c in chains.values())

    def advance(key: ChainKey) -> None:
        """Feed stored results to the chain until it needs a new run, then submit it."""
        chain = chains[key]
        while (impulse := chain.next_impulse()) is not None:
            spec = make_spec(key, impulse)
            known = store.get(spec)
            if known is None:
                pending[executor.submit(task, spec)] = (key, spec)
                return
            chain.record(spec.impulse, bool(known["stood"]))
            stats.reused += 1

    for key in chains:
        advance(key)
    try:
        while pending:
            finished, _ = wait(list(pending), return_when=FIRST_COMPLETED)
            for future in finished:
                key, spec = pending.pop(future)
                result = future.result()
                store.add(spec, result)
                stats.executed += 1
                stats.executed_keys.append(spec.key)
                chains[key].record(spec.impulse, bool(result["stood"]))
                advance(key)
            if progress is not None:
                progress.update(stats.executed + stats.reused, stats.reused, total())
    except BaseException:  # interrupted, a run failed: what follows starts on a line of its own
        if progress is not None:
            progress.end_line()
        raise
    if progress is not None:
        progress.update(stats.executed + stats.reused, stats.reused, total(), final=True)
    return stats
