"""The ``wbc`` command line: ``models``, ``validate``, ``run``, ``view``, ``bench``, ``compare``.

Mistakes in files or arguments are printed as one line on stderr, ``wbc: error: ...``, with exit
status 2 and no traceback. A simulation that diverges exits with status 1. ``run`` prints the
run's summary, then draws the figures from the output folder (the paper's Fig. 7 for a
balance-controller run, :func:`wbc.report.fig7.plot_fig7`): the runner itself draws nothing.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from wbc.exceptions import ConfigError, ModelError, WbcError

if TYPE_CHECKING:
    from wbc.config.balance import BalanceParams
    from wbc.config.scenario import Scenario
    from wbc.config.stepping import SteppingParams
    from wbc.model.leg_geometry import LegGeometry
    from wbc.sim.outputs import OutputFolder

__all__ = ["main"]

EXIT_USAGE = 2
EXIT_FAILURE = 1
EXIT_INTERRUPTED = 130  # 128 + SIGINT, the shell's convention


def _cmd_models(args: argparse.Namespace) -> int:
    from wbc.model.leg_geometry import leg_geometry
    from wbc.model.registry import get_description, robot_names
    from wbc.model.robot import load_robot

    names = args.names or list(robot_names())
    for name in names:
        get_description(name)  # unknown names fail before any loading
    reference = _stepping_reference(args.stepping_from) if args.stepping_from else None
    robots = [load_robot(name) for name in names]  # and broken files before any output
    if reference is not None:
        for robot in robots:
            _print_similar_stepping(*reference, leg_geometry(robot))
        return 0
    header = (
        f"{'robot':<12} {'mass kg':>8} {'nq':>3} {'nv':>3} {'sole LxW m':>12} "
        f"{'torque limits N m':>18} {'leg m':>6} {'COM z m':>8}"
    )
    print(header)
    for robot in robots:
        name = robot.name
        half = robot.sole_half_size()
        limits = robot.torque_limits()
        legs = leg_geometry(robot)
        print(
            f"{name:<12} {robot.mass:8.2f} {robot.pin_model.nq:3d} {robot.pin_model.nv:3d} "
            f"{2 * half[0]:5.3f}x{2 * half[1]:5.3f}  {limits.min():7.1f} .. {limits.max():6.1f} "
            f"{legs.leg_length:6.3f} {legs.com_height:8.3f}"
        )
        print(f"{'':<12} {robot.description.summary}")
        joints = ", ".join(
            f"{j}:{t:g}" for j, t in zip(robot.description.joint_names, limits, strict=True)
        )
        print(f"{'':<12} actuators {joints}")
    return 0


def _stepping_reference(path: str) -> tuple[str, BalanceParams, SteppingParams, LegGeometry]:
    """The preset ``path``'s stepping parameters and its robot's leg geometry."""
    from wbc.config.balance import BalanceParams
    from wbc.config.stepping import SteppingParams
    from wbc.model.leg_geometry import leg_geometry
    from wbc.model.robot import load_robot

    scenario = _load(path)
    icp = getattr(scenario.controller, "icp", None)
    if not isinstance(icp, BalanceParams):
        raise scenario.source.error(
            ("controller", "type"),
            "--stepping-from needs a balance controller (its icp and stepping keys)",
            allowed=["balance"],
        )
    stepping = getattr(scenario.controller, "stepping", None) or SteppingParams()
    return path, icp, stepping, leg_geometry(load_robot(scenario.robot))


def _print_similar_stepping(
    path: str,
    icp: BalanceParams,
    stepping: SteppingParams,
    reference: LegGeometry,
    target: LegGeometry,
) -> None:
    """The YAML keys of :func:`wbc.model.leg_geometry.similar_stepping` for ``target``."""
    from wbc.model.leg_geometry import similar_stepping

    new_icp, new_stepping = similar_stepping(icp, stepping, reference, target)
    box = new_icp.step_limits
    print(
        f"# {target.name}: stepping carried from {reference.name} ({path}) by dynamic "
        f"similarity\n# (wbc/model/leg_geometry.py): leg length {target.leg_length:.3f} / "
        f"{reference.leg_length:.3f} m, standing COM height {target.com_height:.3f} / "
        f"{reference.com_height:.3f} m\n"
        "controller:\n  icp:\n"
        f"    t_s: {new_icp.t_s:g}\n"
        f"    step_limits: {{max_forward: {box.max_forward:g}, max_backward: "
        f"{box.max_backward:g}, min_width: {box.min_width:g}, max_width: {box.max_width:g}}}\n"
        "  stepping:\n"
        f"    swing_duration: {new_stepping.swing_duration:g}\n"
        f"    shift_time: {new_stepping.shift_time:g}\n"
        f"    swing_height: {new_stepping.swing_height:g}"
    )


def _load(path: str) -> Scenario:
    """A scenario file, its robot checked against the registry, its solver against qpsolvers."""
    from wbc.config.scenario import load_scenario
    from wbc.model.registry import robot_names
    from wbc.qp.solve import installed_solvers

    return load_scenario(path, robots=robot_names(), solvers=installed_solvers())


def _cmd_validate(args: argparse.Namespace) -> int:
    """Check each file as ``run`` would, short of simulating: the schema, then what needs the
    robot (:func:`wbc.model.checks.check_scenario`: bodies, frames, soles, the stance IK).
    Every file is reported, ``ok`` on stdout or its one-line error on stderr; exit 2 if any
    is bad."""
    from wbc.model.checks import check_scenario
    from wbc.model.robot import Robot, load_robot

    robots: dict[str, Robot] = {}
    bad = 0
    for path in args.files:
        try:
            scenario = _load(path)
            if scenario.robot not in robots:
                robots[scenario.robot] = load_robot(scenario.robot)
            check_scenario(scenario, robots[scenario.robot])
        except (ConfigError, ModelError) as exc:
            print(f"wbc: error: {exc}", file=sys.stderr, flush=True)
            bad += 1
            continue
        print(
            f"{path}: ok ({scenario.robot}, {scenario.duration:g} s, "
            f"{len(scenario.pushes)} push{'es' if len(scenario.pushes) != 1 else ''}, "
            f"controller {scenario.controller.type})",
            flush=True,
        )
    return EXIT_USAGE if bad else 0


def _cmd_run(args: argparse.Namespace) -> int:
    if args.video is not None:  # before MuJoCo is imported: it reads MUJOCO_GL once
        from wbc.report.video import select_headless_gl

        select_headless_gl()
    from wbc.report.fig7 import FIG7_FILES
    from wbc.report.html_report import REPORT_FILE
    from wbc.report.log_formats import PARQUET_FILE
    from wbc.report.run_video import VIDEO_FILE
    from wbc.sim.outputs import OutputFolder
    from wbc.sim.runner import LOG_FILE, RUN_FILES, default_out_dir
    from wbc.sim.supervisor import run_supervised

    if args.overwrite and args.out is None:
        raise ConfigError("--overwrite: only with --out DIR (a default folder is always new)")
    scenario = _load(args.file)
    # Every problem with the output folder is found here, before the robot is loaded.
    if args.out is not None:
        names = (*RUN_FILES, *FIG7_FILES.values(), REPORT_FILE, VIDEO_FILE, PARQUET_FILE)
        folder = OutputFolder.claim(args.out, overwrite=args.overwrite, names=names)
    else:
        folder = default_out_dir(scenario)
    print(f"wbc run {args.file}: output folder {folder.path}", flush=True)
    if not getattr(args, "supervise", False):
        return _run(args, scenario, folder)
    # The command line: the run in a watched child, so that Ctrl-C ends it within a second
    # even inside a C call (wbc.sim.supervisor).
    return run_supervised(lambda: _guarded(_run, args, scenario, folder), folder, LOG_FILE)


def _run(args: argparse.Namespace, scenario: Scenario, folder: OutputFolder) -> int:
    """Run (recording its QPs with ``--record-qps``, watched by the video and the progress
    bar), print the summary, draw Fig. 7 for a balance-controller run, write the report."""
    from wbc.report.fig7 import FIG7_FILES, plot_fig7
    from wbc.report.html_report import REPORT_FILE
    from wbc.sim.runner import prepare_in, run_prepared

    prepared = prepare_in(scenario, folder)
    observers = _attach_observers(args, scenario, prepared, folder)
    try:
        if args.record_qps:  # every QP the controller solves, to one .npz (wbc bench reads it)
            from wbc.sim.qp_recording import record_prepared

            recorded = record_prepared(scenario, prepared, folder, Path(args.record_qps))
            summary = recorded.summary
        else:
            summary = run_prepared(scenario, prepared, folder)
    finally:
        for observer in observers:
            observer.close()
    if args.record_qps:
        print(f"qp recording  {recorded.path} ({recorded.problems} QPs)")
    for line in summary.lines():
        print(line)
    figures: list[Path] = []
    try:
        if summary.sz_ratio is not None and summary.ticks > 0:  # a balance run: Fig. 7
            for name in FIG7_FILES.values():
                folder.new_path(name)  # listed in the manifest before it is drawn
            figures = list(plot_fig7(folder.path, summary.push_windows, summary.sz_ratio))
            for path in figures:
                print(f"figure        {path}")
        if args.log_format == "parquet":
            from wbc.report.log_formats import PARQUET_FILE, write_parquet

            folder.new_path(PARQUET_FILE)
            print(f"log           {write_parquet(summary.log_path)}")
        video = next((o.path for o in observers if hasattr(o, "frames")), None)
        if video is not None:
            print(f"video         {video}")
        folder.new_path(REPORT_FILE)
        print(f"report        {_write_report(args.file, scenario, summary, figures, video)}")
    except KeyboardInterrupt:
        raise KeyboardInterrupt(
            f"interrupted while writing the figures and the report: the run was complete and "
            f"{summary.log_path} keeps its {summary.log_rows} rows; a file not finished is "
            "empty or partial"
        ) from None
    return 0


def _attach_observers(
    args: argparse.Namespace, scenario: Scenario, prepared: Any, folder: OutputFolder
) -> list[Any]:
    """The run's plant observers: the video (``--video``) and, on a terminal, a progress bar."""
    observers: list[Any] = []
    plant = prepared.plant
    if args.video is not None:
        from wbc.report.run_video import VIDEO_FILE, attach_video

        path = Path(args.video) if args.video else folder.new_path(VIDEO_FILE)
        base = prepared.robot.description.base_body
        observers.append(
            attach_video(plant, prepared.controller, scenario.pushes, path, track_body=base)
        )
    if sys.stderr.isatty():
        from wbc.sim.progress import Progress

        progress = Progress(scenario.duration, prepared.state.t, sys.stderr)
        plant.observers.append(progress)
        observers.append(progress)
    return observers


def _write_report(
    file: str, scenario: Scenario, summary: Any, figures: list[Path], video: Path | None
) -> Path:
    import yaml

    from wbc.report.html_report import push_outcomes, write_report

    pushes = [
        f"{p.body}: force ({', '.join(f'{f:g}' for f in p.force)}) N from t = {p.start:g} s "
        f"for {p.duration:g} s (impulse {', '.join(f'{f * p.duration:g}' for f in p.force)} N s)"
        for p in scenario.pushes
    ]
    resolved = yaml.safe_dump(scenario.model_dump(mode="json"), sort_keys=False)
    return write_report(
        summary.log_path.parent,
        title=scenario.name,
        summary_lines=summary.lines(),
        pushes=pushes,
        outcomes=push_outcomes(summary.log_path, summary.push_windows, summary.fall_time),
        figures=figures,
        video=video,
        scenario_text=Path(file).read_text(encoding="utf-8"),
        resolved_config=resolved,
    )


def _cmd_view(args: argparse.Namespace) -> int:
    from wbc.config.scenario import PushConfig
    from wbc.plant.push import Push
    from wbc.report.viewer import view
    from wbc.sim.runner import prepare_run

    scenario = _load(args.file)
    if sys.platform.startswith("linux") and not (
        os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")
    ):  # MuJoCo's viewer would print a GLFW error and exit the process
        raise WbcError(
            "view: no display (DISPLAY is not set); for a headless run use "
            "wbc run FILE.yaml --video"
        )
    prepared = prepare_run(scenario)
    plant = prepared.plant

    def apply_push(push: PushConfig, start: float) -> None:
        point, force = tuple(push.point), tuple(push.force)
        plant.add_push(Push(push.body, point, force, start, push.duration))  # type: ignore[arg-type]

    print(f"wbc view {args.file}: space pauses, P applies the next push again", flush=True)
    duration = scenario.duration if args.seconds is None else args.seconds
    ticks = view(plant, prepared.controller, scenario.pushes, apply_push, duration=duration)
    print(f"viewed {ticks} ticks ({ticks * plant.period:.2f} s simulated)")
    return 0


def _cmd_bench(args: argparse.Namespace) -> int:
    from wbc.bench.command import run_command

    return run_command(args)


def _cmd_compare(args: argparse.Namespace) -> int:
    """``wbc compare CAMPAIGN.yaml``: see :mod:`wbc.campaign.cli_compare`."""
    from wbc.campaign.cli_compare import compare

    return compare(
        args.file, args.out, workers=args.workers, dask=args.dask, scheduler=args.scheduler
    )


def _parser() -> argparse.ArgumentParser:
    from wbc.report.log_formats import LOG_FORMATS  # light: no NumPy, no MuJoCo

    parser = argparse.ArgumentParser(
        prog="wbc", description="Whole-body balance control: robots, scenarios, runs."
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    models = sub.add_parser("models", help="list robots: mass, nv, sole size, actuator limits")
    models.add_argument("names", nargs="*", metavar="ROBOT", help="robots to show (default: all)")
    models.add_argument(
        "--stepping-from",
        metavar="PRESET.yaml",
        help="print the stepping keys of PRESET.yaml carried to each ROBOT by leg length and "
        "COM height (wbc/model/leg_geometry.py)",
    )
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
    run.add_argument(
        "--video",
        nargs="?",
        const="",
        metavar="PATH",
        help="also render an MP4 (headless; default PATH: <output folder>/video.mp4)",
    )
    run.add_argument(
        "--log-format",
        choices=LOG_FORMATS,
        default="csv",
        help="log.csv (always, streamed) and also log.parquet at the end (docs/log_columns.md)",
    )
    run.add_argument("--record-qps", metavar="PATH", help="record every QP solved to PATH (.npz)")
    run.set_defaults(func=_cmd_run)
    view = sub.add_parser("view", help="a scenario in MuJoCo's interactive viewer, real time")
    view.add_argument("file", metavar="FILE.yaml")
    view.add_argument(
        "--seconds", type=float, help="simulated time to run [s] (default: the scenario's)"
    )
    view.set_defaults(func=_cmd_view)
    from wbc.bench.command import add_arguments as add_bench_arguments  # issue 11

    bench = sub.add_parser("bench", help="benchmark QP solvers on the controller's own QPs")
    add_bench_arguments(bench)
    bench.set_defaults(func=_cmd_bench)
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
