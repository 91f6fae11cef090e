"""The default test set: the shipped presets of both QP strategies on both robots, recorded.

``tasks/<robot>_<strategy>.yaml`` for robots exo12 and talos_legs and strategies ``wrench_qp``
and ``wbc_qp``: 8 s each at 1 kHz, quiet stance, the paper's three pushes (scaled by 0.8 on
exo12, 0.47 on talos_legs: their headers say why) and, on exo12, one step after the third.
Every :data:`EVERY`-th tick is recorded (each with the controller's previous solution of the
same workspace, for the warm start), ~2,650 problems in all. ``quick``: the first
:data:`QUICK_DURATION` s of each (quiet stance and the first push), every
:data:`QUICK_EVERY`-th tick. The runs go to ``jobs`` processes (fork: each builds its own
MuJoCo plant and Pinocchio model).
"""

from __future__ import annotations

import multiprocessing
from dataclasses import dataclass
from pathlib import Path

import wbc
from wbc.exceptions import ConfigError

__all__ = [
    "EVERY",
    "QUICK_DURATION",
    "QUICK_EVERY",
    "ROBOTS",
    "STRATEGIES",
    "PresetRun",
    "preset_paths",
    "record_default_set",
]

ROBOTS = ("exo12", "talos_legs")
STRATEGIES = ("wrench_qp", "wbc_qp")
#: Ticks between two recorded ones [-] (8000 ticks per preset → 667 problems).
EVERY = 12
#: Recorded ticks of ``--quick`` [s] and their spacing [-].
QUICK_DURATION = 1.5
QUICK_EVERY = 20


@dataclass(frozen=True)
class PresetRun:
    """One recorded preset: its recording, the number of problems and the run's outcome."""

    scenario: str
    path: Path
    problems: int
    outcome: str


def preset_paths() -> list[Path]:
    """The presets' files, from the repository's ``tasks/`` folder.

    Raises:
        ConfigError: a preset is missing (an installation without the repository's files).
    """
    tasks = Path(wbc.__file__).resolve().parents[1] / "tasks"
    paths = [tasks / f"{robot}_{strategy}.yaml" for robot in ROBOTS for strategy in STRATEGIES]
    missing = [str(p) for p in paths if not p.is_file()]
    if missing:
        raise ConfigError(
            f"the shipped presets are missing ({', '.join(missing)}); "
            "pass recorded files (wbc run FILE.yaml --record-qps PATH) instead"
        )
    return paths


def _record(job: tuple[str, str, bool]) -> PresetRun:
    from wbc.config.scenario import load_scenario
    from wbc.sim.qp_recording import record_scenario

    source, out, quick = job
    scenario = load_scenario(source)
    every = EVERY
    if quick:
        pushes = tuple(p for p in scenario.pushes if p.end <= QUICK_DURATION)
        scenario = scenario.model_copy(update={"duration": QUICK_DURATION, "pushes": pushes})
        every = QUICK_EVERY
    run_dir = Path(out) / "runs" / scenario.name
    path = Path(out) / "recordings" / f"{scenario.name}.npz"
    recorded = record_scenario(scenario, run_dir, path, every=every)
    return PresetRun(scenario.name, path, recorded.problems, recorded.summary.lines()[3])


def record_default_set(out: Path, *, quick: bool = False, jobs: int = 2) -> list[PresetRun]:
    """Run and record the presets; recordings in ``out/recordings``, run logs in ``out/runs``."""
    jobs_list = [(str(p), str(out), quick) for p in preset_paths()]
    if jobs <= 1:
        return [_record(job) for job in jobs_list]
    with multiprocessing.get_context("fork").Pool(min(jobs, len(jobs_list))) as pool:
        return pool.map(_record, jobs_list, chunksize=1)
