"""The ``wbc`` command line: ``models``, ``validate``, ``run``.

Mistakes in files or arguments are printed as one line on stderr, ``wbc: error: ...``, with exit
status 2 and no traceback. A simulation that diverges exits with status 1. ``run`` prints the
run's summary, then draws the figures from the output folder (the paper's Fig. 7 for a
balance-controller run, :func:`wbc.report.fig7.plot_fig7`): the runner itself draws nothing.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

from wbc.exceptions import ConfigError, ModelError, WbcError

if TYPE_CHECKING:
    from wbc.config.scenario import Scenario
    from wbc.sim.outputs import OutputFolder

__all__ = ["main"]

EXIT_USAGE = 2
EXIT_FAILURE = 1
EXIT_INTERRUPTED = 130  # 128 + SIGINT, the shell's convention


def _cmd_models(args: argparse.Namespace) -> int:
    from wbc.model.registry import get_description, robot_names
    from wbc.model.robot import load_robot

    names = args.names or list(robot_names())
    for name in names:
        get_description(name)  # unknown names fail before any loading
    robots = [load_robot(name) for name in names]  # and broken files before any output
    header = (
        f"{'robot':<12} {'mass kg':>8} {'nq':>3} {'nv':>3} {'sole LxW m':>12} "
        f"{'torque limits N m':>18}"
    )
    print(header)
    for robot in robots:
        name = robot.name
        half = robot.sole_half_size()
        limits = robot.torque_limits()
        print(
            f"{name:<12} {robot.mass:8.2f} {robot.pin_model.nq:3d} {robot.pin_model.nv:3d} "
            f"{2 * half[0]:5.3f}x{2 * half[1]:5.3f}  {limits.min():7.1f} .. {limits.max():6.1f}"
        )
        print(f"{'':<12} {robot.description.summary}")
        joints = ", ".join(
            f"{j}:{t:g}" for j, t in zip(robot.description.joint_names, limits, strict=True)
        )
        print(f"{'':<12} actuators {joints}")
    return 0


def _load(path: str) -> Scenario:
    """A scenario file, its robot checked against the registry, its solver against qpsolvers."""
    from wbc.config.scenario import load_scenario
    from wbc.model.registry import robot_names
    from wbc.qp.solve import installed_solvers

    return load_scenario(path, robots=robot_names(), solvers=installed_solvers())


def _cmd_validate(args: argparse.Namespace) -> int:
    for path in args.files:
        scenario = _load(path)
        print(
            f"{path}: ok ({scenario.robot}, {scenario.duration:g} s, "
            f"{len(scenario.pushes)} push{'es' if len(scenario.pushes) != 1 else ''}, "
            f"controller {scenario.controller.type})"
        )
    return 0


def _cmd_run(args: argparse.Namespace) -> int:
    from wbc.report.fig7 import FIG7_FILES
    from wbc.sim.outputs import OutputFolder
    from wbc.sim.runner import LOG_FILE, RUN_FILES, default_out_dir
    from wbc.sim.supervisor import run_supervised

    if args.overwrite and args.out is None:
        raise ConfigError("--overwrite: only with --out DIR (a default folder is always new)")
    scenario = _load(args.file)
    # Every problem with the output folder is found here, before the robot is loaded.
    if args.out is not None:
        names = (*RUN_FILES, *FIG7_FILES.values())
        folder = OutputFolder.claim(args.out, overwrite=args.overwrite, names=names)
    else:
        folder = default_out_dir(scenario)
    print(f"wbc run {args.file}: output folder {folder.path}", flush=True)
    if not getattr(args, "supervise", False):
        return _run(scenario, folder)
    # The command line: the run in a watched child, so that Ctrl-C ends it within a second
    # even inside a C call (wbc.sim.supervisor).
    return run_supervised(lambda: _guarded(_run, scenario, folder), folder, LOG_FILE)


def _run(scenario: Scenario, folder: OutputFolder) -> int:
    """Run, print the summary, draw Fig. 7 for a balance-controller run; the exit status."""
    from wbc.report.fig7 import FIG7_FILES, plot_fig7
    from wbc.sim.runner import run_scenario

    summary = run_scenario(scenario, folder)
    for line in summary.lines():
        print(line)
    if summary.sz_ratio is not None and summary.ticks > 0:  # a balance run: Fig. 7 from its log
        try:
            for name in FIG7_FILES.values():
                folder.new_path(name)  # listed in the manifest before it is drawn
            for path in plot_fig7(folder.path, summary.push_windows, summary.sz_ratio):
                print(f"figure        {path}")
        except KeyboardInterrupt:
            raise KeyboardInterrupt(
                f"interrupted while drawing the figures: the run was complete and "
                f"{summary.log_path} keeps its {summary.log_rows} rows; a figure not drawn is "
                "an empty file"
            ) from None
    return 0


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="wbc", description="Whole-body balance control: robots, scenarios, runs."
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    models = sub.add_parser("models", help="list robots: mass, nv, sole size, actuator limits")
    models.add_argument("names", nargs="*", metavar="ROBOT", help="robots to show (default: all)")
    models.set_defaults(func=_cmd_models)
    validate = sub.add_parser("validate", help="check scenario files against their schema")
    validate.add_argument("files", nargs="+", metavar="FILE.yaml")
    validate.set_defaults(func=_cmd_validate)
    run = sub.add_parser("run", help="run a scenario in MuJoCo and print a summary")
    run.add_argument("file", metavar="FILE.yaml")
    run.add_argument(
        "--out",
        metavar="DIR",
        help="output folder, empty or new (default: a new runs/<name>-<time>[-k])",
    )
    run.add_argument(
        "--overwrite",
        action="store_true",
        help="with --out: replace the files an earlier wbc run wrote there (its wbc-run.json "
        "lists them); no other file is touched",
    )
    run.set_defaults(func=_cmd_run)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``wbc`` command; returns the exit status."""
    args = _parser().parse_args(argv)
    args.supervise = argv is None  # the real command line (tests call main(argv) in-process)
    return _guarded(args.func, args)


def _guarded(func: Callable[..., int], *args: Any) -> int:
    """``func(*args)``'s exit status; errors as one ``wbc: error:`` line and their status."""
    try:
        return int(func(*args))
    except (ConfigError, ModelError) as exc:
        print(f"wbc: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except WbcError as exc:
        print(f"wbc: error: {exc}", file=sys.stderr)
        return EXIT_FAILURE
    except KeyboardInterrupt as interrupt:
        # wbc run's RunInterrupted says what was kept; elsewhere nothing was being written.
        what = str(interrupt) or "interrupted; nothing was being written"
        print(f"wbc: {what}", file=sys.stderr)
        return EXIT_INTERRUPTED


if __name__ == "__main__":
    sys.exit(main())
