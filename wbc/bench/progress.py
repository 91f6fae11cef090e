"""A progress bar on stderr: tqdm when it is installed (qpbenchmark depends on it), else one
line rewritten in place."""

from __future__ import annotations

import sys
import time
from types import TracebackType
from typing import Any

__all__ = ["Progress"]


class Progress:
    """Counts work done out of ``total``; ``with Progress(total, "solving") as bar: bar.update(k)``.

    Args:
        total: units of work.
        desc: what is being done.
        enabled: False: silent.
    """

    def __init__(self, total: int, desc: str, *, enabled: bool = True) -> None:
        self.total, self.desc, self.enabled = total, desc, enabled
        self.done = 0
        self._bar: Any = None
        self._t0 = time.perf_counter()
        self._last = 0.0
        if enabled:
            try:
                from tqdm import tqdm
            except ImportError:
                self._bar = None
            else:
                self._bar = tqdm(total=total, desc=desc, file=sys.stderr, unit="solve")

    def update(self, k: int = 1) -> None:
        """``k`` more units done."""
        self.done += k
        if not self.enabled:
            return
        if self._bar is not None:
            self._bar.update(k)
            return
        now = time.perf_counter()
        if now - self._last >= 0.5 or self.done >= self.total:
            self._last = now
            pct = 100.0 * self.done / max(self.total, 1)
            sys.stderr.write(
                f"\r{self.desc}: {self.done}/{self.total} ({pct:3.0f} %) {now - self._t0:5.0f} s"
            )
            sys.stderr.flush()

    def close(self) -> None:
        """End the line."""
        if not self.enabled:
            return
        if self._bar is not None:
            self._bar.close()
        else:
            sys.stderr.write("\n")
            sys.stderr.flush()

    def __enter__(self) -> Progress:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()
