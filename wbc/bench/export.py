"""The test set as a qpbenchmark test set: a folder another user runs with qpbenchmark alone.

Layout::

    DIR/wbc_balance.py      the TestSet (class WbcBalance: qpbenchmark's naming rule)
    DIR/data/<name>.npz     one problem each, in qpsolvers' Problem.save format (compressed)
    DIR/README.md           how to run it

Run it with ``qpbenchmark DIR/wbc_balance.py --results-path results.csv run --author NAME``
(or ``python3 DIR/wbc_balance.py run --author NAME``): no wbc needed. The warm starts and the
phase labels are wbc's own (qpbenchmark has no warm start); the problems are the same.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from wbc.bench.problems import BenchProblem
from wbc.qp.recording import PROBLEM_KEYS

__all__ = ["TEST_SET_FILE", "export_test_set"]

TEST_SET_FILE = "wbc_balance.py"

_TEST_SET_SOURCE = '''"""wbc balance-control QPs as a qpbenchmark test set (from `wbc bench`).

{count} QPs recorded from closed-loop MuJoCo runs of the wbc framework's balance controllers
(strategies {strategies}; robots {robots}). Run: qpbenchmark wbc_balance.py --results-path
results/wbc_balance.csv run --author NAME   (or: python3 wbc_balance.py run --author NAME)
"""

import os

from qpbenchmark import Problem, TestSet
from qpbenchmark.benchmark import main

DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data")


class WbcBalance(TestSet):
    """QPs of whole-body balance control: wrench distribution and inverse dynamics."""

    @property
    def description(self) -> str:
        return (
            "QPs solved by the wbc framework's balance controllers in closed loop (quiet "
            "stance, pushes, corrections, steps): {strategies} on {robots}."
        )

    @property
    def title(self) -> str:
        return "wbc balance-control test set"

    @property
    def sparse_only(self) -> bool:
        return False

    def __iter__(self):
        for name in sorted(os.listdir(DATA)):
            if name.endswith(".npz"):
                yield Problem.load(os.path.join(DATA, name))


if __name__ == "__main__":
    results = os.path.join(os.path.dirname(os.path.abspath(__file__)), "results")
    os.makedirs(results, exist_ok=True)
    main(
        test_set_path=os.path.abspath(__file__),
        results_path=os.path.join(results, "wbc_balance.csv"),
    )
'''

_README = """# wbc balance-control QPs for qpbenchmark

{count} problems (`data/*.npz`, qpsolvers' `Problem.save` format), written by `wbc bench`.
Needs only `pip install qpbenchmark` and the solvers to compare:

    qpbenchmark wbc_balance.py --results-path results/wbc_balance.csv run --author NAME

or `python3 wbc_balance.py run --author NAME` (results and report in `results/`).
"""


def export_test_set(problems: Sequence[BenchProblem], out: Path) -> Path:
    """Write ``problems`` as a qpbenchmark test set folder ``out``; returns the TestSet file.

    A part a problem lacks is stored as qpsolvers stores None (``np.array(None)``: read back
    as None by ``Problem.load``).
    """
    data = out / "data"
    data.mkdir(parents=True, exist_ok=True)
    for p in problems:
        arrays = {k: (v if v.shape[0] else np.array(None)) for k, v in p.arrays.items()}
        with (data / f"{p.name}.npz").open("wb") as fh:
            np.savez_compressed(fh, **{k: arrays[k] for k in PROBLEM_KEYS})
    strategies = ", ".join(sorted({p.strategy for p in problems}))
    robots = ", ".join(sorted({p.robot for p in problems}))
    fields = {"count": len(problems), "strategies": strategies, "robots": robots}
    source = out / TEST_SET_FILE
    source.write_text(_TEST_SET_SOURCE.format(**fields), encoding="utf-8")
    (out / "README.md").write_text(_README.format(**fields), encoding="utf-8")
    return source
