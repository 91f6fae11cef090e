"""Ctrl-C that always ends a run within a second: the run in a child process, watched.

Python answers SIGINT only between bytecodes, so a C call that does not return (a solver
iterating on an absurd QP, a huge MuJoCo step) would ignore Ctrl-C. ``wbc run`` therefore does
its work in a forked child (:func:`run_supervised`); the parent only waits:

1. On SIGINT (the terminal sends it to both processes; a signal to the parent alone is passed
   on) the child raises :class:`KeyboardInterrupt` at its next bytecode, which the runner turns
   into its own truthful message (:class:`wbc.sim.runner.RunInterrupted`) and exit status 130.
2. If the child has not ended :data:`GRACE` seconds after the signal, it is inside a C call:
   the parent kills it and reports what is on disk: the rows of ``log.csv`` (written and
   flushed row by row; a partly written last line is not counted) and marks the output
   folder's manifest ``killed``.
3. SIGTERM (``kill PID``) is answered as SIGINT, by the parent (passed on to the child) and by
   the child if it receives one itself.

Where ``os.fork`` does not exist (Windows) the work runs in-process.
"""

from __future__ import annotations

import contextlib
import os
import signal
import sys
import time
from collections.abc import Callable
from pathlib import Path
from types import FrameType

from wbc.sim.outputs import OutputFolder

__all__ = ["EXIT_INTERRUPTED", "GRACE", "count_log_rows", "run_supervised"]

#: Time the child has to end by itself after Ctrl-C before it is killed [s].
GRACE = 0.5
#: Exit status of an interrupted run (128 + SIGINT, the shell's convention).
EXIT_INTERRUPTED = 130
_POLL = 0.02  # [s]
_STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)


class _Interrupted(Exception):
    """The parent received SIGINT."""


def count_log_rows(path: Path) -> tuple[int, float | None]:
    """Complete rows of a CSV log (header excluded) and the first cell of the last one."""
    try:
        data = path.read_bytes()
    except OSError:
        return 0, None
    lines = data.split(b"\n")[:-1]  # the text after the last newline is not a whole row
    rows = lines[1:]
    if not rows:
        return 0, None
    try:
        last_t = float(rows[-1].split(b",", 1)[0])
    except ValueError:
        last_t = None
    return len(rows), last_t


def _child(work: Callable[[], int]) -> None:
    """Run ``work`` in the child; never return."""
    code = 1
    try:

        def once(signum: int, frame: FrameType | None) -> None:
            for sig in _STOP_SIGNALS:  # the terminal's and the parent's
                signal.signal(sig, signal.SIG_IGN)
            raise KeyboardInterrupt

        for sig in _STOP_SIGNALS:
            signal.signal(sig, once)
        code = work()
    except BaseException:  # work() maps every error to a status; anything left is a bug
        import traceback

        traceback.print_exc()
        code = 1
    finally:
        for stream in (sys.stdout, sys.stderr):
            with contextlib.suppress(Exception):  # a closed stream: nothing more to say
                stream.flush()
        os._exit(code)


def run_supervised(work: Callable[[], int], folder: OutputFolder, log_name: str) -> int:
    """``work()`` (returns an exit status) in a child process; its status, or 130 on Ctrl-C.

    Args:
        work: the run, printing its own output and mapping its errors to an exit status.
        folder: the run's output folder (claimed by the caller).
        log_name: the log's file name in ``folder``, for the report after a kill.
    """
    if not hasattr(os, "fork"):
        return work()
    sys.stdout.flush()
    sys.stderr.flush()
    pid = os.fork()
    if pid == 0:
        _child(work)

    def interrupted(signum: int, frame: FrameType | None) -> None:
        raise _Interrupted

    previous = {sig: signal.signal(sig, interrupted) for sig in _STOP_SIGNALS}
    try:
        try:
            _, status = os.waitpid(pid, 0)
            return os.waitstatus_to_exitcode(status)
        except _Interrupted:
            pass
        for sig in _STOP_SIGNALS:
            signal.signal(sig, signal.SIG_IGN)
        with contextlib.suppress(ProcessLookupError):
            os.kill(pid, signal.SIGINT)  # ignored by the child when the terminal sent it too
        deadline = time.monotonic() + GRACE
        while time.monotonic() < deadline:
            done, status = os.waitpid(pid, os.WNOHANG)
            if done:
                code = os.waitstatus_to_exitcode(status)
                return code if code > 0 else EXIT_INTERRUPTED
            time.sleep(_POLL)
        os.kill(pid, signal.SIGKILL)
        os.waitpid(pid, 0)
        _report_kill(folder, log_name)
        return EXIT_INTERRUPTED
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


def _report_kill(folder: OutputFolder, log_name: str) -> None:
    log = folder.path / log_name
    rows, last_t = count_log_rows(log)
    if log.exists():
        upto = f" (up to t = {last_t:.3f} s)" if last_t is not None else ""
        kept = f"{log} keeps the {rows} rows recorded{upto}, flushed row by row"
        OutputFolder.mark(folder.path, "killed")
    else:
        made = folder.made_here
        folder.abandon()  # the folders the claim created, if the child wrote nothing there
        where = (
            f"the output folder {folder.path} it had created was removed (it was empty)"
            if made and not folder.path.exists()
            else f"nothing was written into {folder.path}"
        )
        kept = f"no tick was recorded (the robot was loading or settling); {where}"
    print(
        f"wbc: interrupted: the run did not stop within {GRACE:g} s (it was inside a solver or "
        f"physics call) and was killed; {kept}",
        file=sys.stderr,
        flush=True,
    )
