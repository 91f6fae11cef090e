"""The ``wbc`` command line: ``models``, ``validate``, ``run``, ``compare``.

Mistakes in files or arguments are printed as one line on stderr, ``wbc: error: ...``, with exit
status 2 and no traceback. A simulation that diverges exits with status 1. ``run`` prints the
run's summary, then draws the figures from the output folder (the paper's Fig. 7 for a
balance-controller run, :func:`wbc.report.fig7.plot_fig7`): the runner itself draws nothing.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from wbc.exceptions import ConfigError, ModelError, WbcError

if TYPE_CHECKING:
    from wbc.config.scenario import Scenario

__all__ = ["main"]

EXIT_USAGE = 2
EXIT_FAILURE = 1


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
    from wbc.report.fig7 import plot_fig7
    from wbc.sim.runner import default_out_dir, run_scenario

    scenario = _load(args.file)
    out = Path(args.out) if args.out else default_out_dir(scenario)
    print(f"wbc run {args.file}: output folder {out}", flush=True)
    summary = run_scenario(scenario, out)
    for line in summary.lines():
        print(line)
    if summary.sz_ratio is not None:  # a balance-controller run: the paper's Fig. 7 from its log
        out_dir = summary.log_path.parent
        for path in plot_fig7(out_dir, summary.push_windows, summary.sz_ratio):
            print(f"figure        {path}")
    return 0


def _cmd_compare(args: argparse.Namespace) -> int:
    """``wbc compare CAMPAIGN.yaml``: see :mod:`wbc.campaign.cli_compare`."""
    from wbc.campaign.cli_compare import compare

    return compare(
        args.file, args.out, workers=args.workers, dask=args.dask, scheduler=args.scheduler
    )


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
        "--out", metavar="DIR", help="output folder (default: a fresh runs/<name>-<time>)"
    )
    run.set_defaults(func=_cmd_run)
    compare = sub.add_parser(
        "compare", help="capture regions of the strategies against the ideal LIP (a campaign)"
    )
    compare.add_argument("file", metavar="CAMPAIGN.yaml")
    compare.add_argument(
        "--out", metavar="DIR", help="output folder (default: a fresh runs/<name>-<time>)"
    )
    compare.add_argument("--workers", type=int, help="worker processes (default: every core)")
    compare.add_argument("--dask", action="store_true", help="run on a local Dask cluster")
    compare.add_argument("--scheduler", metavar="ADDRESS", help="run on this Dask scheduler")
    compare.set_defaults(func=_cmd_compare)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``wbc`` command; returns the exit status."""
    args = _parser().parse_args(argv)
    try:
        return int(args.func(args))
    except (ConfigError, ModelError) as exc:
        print(f"wbc: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except WbcError as exc:
        print(f"wbc: error: {exc}", file=sys.stderr)
        return EXIT_FAILURE
    except KeyboardInterrupt:
        print("wbc: interrupted (the log keeps every row recorded so far)", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
