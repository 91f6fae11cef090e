"""Fig. 7 of the paper (§5) from a ``wbc run`` folder of a balance-controller run.

Four PNG files are written into the run folder:

* ``fig7a_x.png``: desired and current ICP along x and the COM velocity along x, vs time;
* ``fig7b_y.png``: the same along y;
* ``fig7c_ground.png``: COM and ICP in the ground plane over the support polygon (SP, solid) and
  stability zone (SZ, dashed) of each phase;
* ``fig7d_alpha.png``: the leg support fractions α0 (left, magenta) and α1 (right, gold).

Push windows are shaded, and a dotted line marks the beginning of each (the paper's "dotted lines
represent the beginning of each phase"). The axes are **ours** (world frame: x forward, y left),
not the paper's (x right, y forward); every axis label says which way it points.

Inputs are ``log.csv`` (one row per recorded tick; the Fig. 7 columns are read with
:func:`numpy.loadtxt`) and ``support_polygons.jsonl`` (one ``{"t": ..., "sp": [[x, y], ...]}``
line whenever the SP changes). The geometry is the balance layer's own: each SP is a
:class:`~wbc.balance.polygon.ConvexPolygon` and its SZ is
:func:`~wbc.balance.support.stability_zone`, the SP scaled by ``sz_ratio`` about its area
centroid, :math:`v' = c + r (v - c)`. Figures are built on :class:`matplotlib.figure.Figure` with
the Agg canvas: no pyplot, no global state, nothing left open.
"""

from __future__ import annotations

import json
import math
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from itertools import pairwise
from pathlib import Path

import numpy as np
from matplotlib import colormaps
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from wbc.balance.polygon import ConvexPolygon
from wbc.balance.support import stability_zone

__all__ = ["FIG7_FILES", "build_fig7_figures", "plot_fig7"]

LOG_FILE = "log.csv"
POLYGON_FILE = "support_polygons.jsonl"
#: Output file of each panel, in the order returned by :func:`plot_fig7`.
FIG7_FILES: dict[str, str] = {
    "a": "fig7a_x.png",
    "b": "fig7b_y.png",
    "c": "fig7c_ground.png",
    "d": "fig7d_alpha.png",
}
#: Columns a balance-controller log must have (``icp_x`` decides the kind of run).
REQUIRED_COLUMNS: tuple[str, ...] = (
    "t",
    "com_x",
    "com_y",
    "comd_x",
    "comd_y",
    "icp_x",
    "icp_y",
    "icp_d_x",
    "icp_d_y",
    "alpha_0",
    "alpha_1",
)
_OPTIONAL_NUMERIC: tuple[str, ...] = ("alpha_law_0",)
_TEXT_COLUMNS: tuple[str, ...] = ("phase",)
#: At most this many points per plotted line (longer logs are decimated by a constant stride).
MAX_POINTS = 5000
_DPI = 120
_AXIS_LABEL = {"x": "x (forward)", "y": "y (left)"}
_ALPHA_COLORS = ("magenta", "goldenrod")  # paper: magenta = left leg, yellow = right leg
_PUSH_COLOR = "tab:orange"
#: Consecutive phases whose SPs differ by less than this [m] (per vertex) share one drawing.
_SAME_POLYGON_TOL = 0.01
#: Offsets [points] of the push labels of Fig. 7 (c), in turn (pushes often start near each other).
_LABEL_OFFSETS: tuple[tuple[float, float], ...] = ((20, 30), (20, -40), (-90, 30), (-90, -40))
#: Phases shorter than this [s] (e.g. a one-tick double support at touchdown) join the next one.
_MIN_PHASE = 0.02

_Windows = Sequence[tuple[float, float]]


# --- inputs --------------------------------------------------------------------------------------
def _float_cell(cell: str) -> float:
    """One numeric CSV cell; an empty cell is NaN (as ``nan`` is)."""
    return float(cell.strip() or "nan")


def _read_log(path: Path) -> np.ndarray:
    """Read the Fig. 7 columns of a run's ``log.csv``.

    Args:
        path: the CSV file.

    Returns:
        A structured array (n,), one field per column: the :data:`REQUIRED_COLUMNS` and the
        optional ``alpha_law_0`` as float, ``phase`` (when logged) as text.

    Raises:
        ValueError: not a balance-controller log (no ``icp_x``), a required column is missing,
            the file has no data row, or a row or cell is malformed.
    """
    with path.open(encoding="utf-8") as f:
        index = {name.strip(): i for i, name in enumerate(f.readline().split(","))}
    if "icp_x" not in index:
        raise ValueError(
            f"{path} is not a balance-controller run: the log has no 'icp_x' column "
            "(Fig. 7 needs the ICP, its desired value and the leg support fractions; "
            "joint-PD runs do not log them)"
        )
    missing = [name for name in REQUIRED_COLUMNS if name not in index]
    if missing:
        raise ValueError(f"{path}: missing column(s) {', '.join(missing)} for Fig. 7")
    numeric = [*REQUIRED_COLUMNS, *(c for c in _OPTIONAL_NUMERIC if c in index)]
    text = [c for c in _TEXT_COLUMNS if c in index]
    try:
        with warnings.catch_warnings(action="ignore", category=UserWarning):  # "no data"
            log = np.loadtxt(
                path,
                delimiter=",",
                skiprows=1,
                usecols=[index[name] for name in (*numeric, *text)],
                dtype=[*((name, float) for name in numeric), *((name, "U64") for name in text)],
                converters={index[name]: _float_cell for name in numeric},
                encoding="utf-8",
                ndmin=1,
            )
    except ValueError as exc:
        raise ValueError(f"{path}: malformed log: {exc}") from None
    if log.size == 0:
        raise ValueError(f"{path} has no data row")
    for name in text:
        log[name] = np.char.strip(log[name])
    return log


def _read_polygons(path: Path) -> list[tuple[float, ConvexPolygon]]:
    """Read ``support_polygons.jsonl``: the SP from each time on.

    Args:
        path: the JSON-lines file; a missing file gives no polygon.

    Returns:
        ``(t [s], SP)`` sorted by time; lines with no vertex are skipped.

    Raises:
        ValueError: a line is not valid JSON with ``t`` and ``sp`` (an (n, 2) list of vertices).
    """
    if not path.exists():
        return []
    polygons: list[tuple[float, ConvexPolygon]] = []
    with path.open(encoding="utf-8") as f:
        for line_number, line in enumerate(f, start=1):
            if not line.strip():
                continue
            try:
                record = json.loads(line)
                t, sp = float(record["t"]), np.asarray(record["sp"], dtype=float)
                if sp.size and (sp.ndim != 2 or sp.shape[1] != 2):
                    raise ValueError(f"vertices must have shape (n, 2), got {sp.shape}")
            except (ValueError, KeyError, TypeError) as exc:
                raise ValueError(f"{path}:{line_number}: bad support polygon line: {exc}") from None
            if sp.size:
                polygons.append((t, ConvexPolygon.hull(sp)))
    return sorted(polygons, key=lambda item: item[0])


def _validate_pushes(pushes: _Windows) -> list[tuple[float, float]]:
    """Push windows as float pairs ``(start, end)`` [s].

    Raises:
        ValueError: a window is not a pair of finite numbers with start ≤ end.
    """
    windows: list[tuple[float, float]] = []
    for window in pushes:
        try:
            start, end = (float(v) for v in window)
        except (TypeError, ValueError):
            raise ValueError(f"push window must be (start, end) in s, got {window!r}") from None
        if not (math.isfinite(start) and math.isfinite(end)) or end < start:
            raise ValueError(f"push window must have finite start <= end, got {window!r}")
        windows.append((start, end))
    return windows


# --- phases --------------------------------------------------------------------------------------
@dataclass
class _PhaseGroup:
    """Consecutive phases drawn with one SP/SZ.

    Attributes:
        start: first time [s].
        end: last time [s].
        names: phase names in order of appearance (no repeats).
        polygon: the SP.
    """

    start: float
    end: float
    names: list[str]
    polygon: ConvexPolygon

    def label(self) -> str:
        """Legend text: time range and phase names."""
        names = ", ".join(name.replace("_", " ") for name in self.names)
        span = f"{self.start:.2f}–{self.end:.2f} s"
        return f"{span}: {names}" if names else span


def _same_polygon(a: ConvexPolygon, b: ConvexPolygon, tol: float = _SAME_POLYGON_TOL) -> bool:
    """Same vertex count and every vertex within ``tol`` [m] of one of the other's (any order)."""
    if a.vertices.shape != b.vertices.shape:
        return False
    distances = np.linalg.norm(a.vertices[:, None, :] - b.vertices[None, :, :], axis=2)
    return bool(max(distances.min(axis=0).max(), distances.min(axis=1).max()) <= tol)


def _phase_groups(
    log: np.ndarray, polygons: Sequence[tuple[float, ConvexPolygon]]
) -> list[_PhaseGroup]:
    """SP drawings of Fig. 7 (c): one per phase, merging consecutive phases with the same SP.

    Phases are the runs of the log's ``phase`` column or, without it, the intervals between SP
    changes; a phase ends where the next begins. A phase shorter than ``_MIN_PHASE`` joins the
    next one (the last joins the previous). Each phase is drawn with the SP in effect at most of
    its rows.

    Args:
        log: the run log.
        polygons: ``(t, SP)`` sorted by time.

    Returns:
        The groups, in time order (empty without polygons).
    """
    if not polygons:
        return []
    t, n = log["t"], len(log)
    times = [pt for pt, _ in polygons]
    active = np.maximum(np.searchsorted(times, t, side="right") - 1, 0)  # (n,) SP of each row
    phase = log["phase"] if "phase" in (log.dtype.names or ()) else None
    key = active if phase is None else phase
    bounds = [0]  # first row of each phase, then n
    for i in [*np.flatnonzero(key[1:] != key[:-1]) + 1, n]:
        if t[min(i, n - 1)] - t[bounds[-1]] >= _MIN_PHASE:
            bounds.append(int(i))
    if bounds[-1] < n:  # a short last phase joins the previous one
        if len(bounds) > 1:
            bounds.pop()
        bounds.append(n)
    groups: list[_PhaseGroup] = []
    for lo, hi in pairwise(bounds):
        start, end = float(t[lo]), float(t[min(hi, n - 1)])
        names = [] if phase is None else [str(p) for p in dict.fromkeys(phase[lo:hi]) if p]
        polygon = polygons[int(np.bincount(active[lo:hi]).argmax())][1]
        if groups and _same_polygon(groups[-1].polygon, polygon):
            groups[-1].end = end
            groups[-1].names.extend(name for name in names if name not in groups[-1].names)
        else:
            groups.append(_PhaseGroup(start, end, names, polygon))
    return groups


# --- drawing -------------------------------------------------------------------------------------
def _new_figure(width: float, height: float) -> Figure:
    """A figure of ``width`` x ``height`` [in] on an Agg canvas (no pyplot)."""
    figure = Figure(figsize=(width, height), dpi=_DPI, layout="constrained")
    FigureCanvasAgg(figure)
    return figure


def _mark_pushes(ax: Axes, pushes: _Windows, label: bool = False, number: bool = False) -> None:
    """Shade the push windows and draw a dotted line at the beginning of each.

    Args:
        ax: a time axis.
        pushes: ``(start, end)`` [s].
        label: give the shading a legend entry.
        number: write ``push k`` above each start line.
    """
    transform = ax.get_xaxis_transform()
    for k, (start, end) in enumerate(pushes, start=1):
        legend = "push window" if label and k == 1 else None
        ax.axvspan(start, end, color=_PUSH_COLOR, alpha=0.25, lw=0, label=legend)
        ax.axvline(start, color="0.3", ls=":", lw=1.0)
        if number:
            ax.text(start, 1.01, f"push {k}", transform=transform, ha="center", va="bottom", size=8)


def _axis_figure(log: np.ndarray, axis: str, rows: slice, pushes: _Windows, panel: str) -> Figure:
    """Fig. 7 (a) or (b): ICP (desired, current) [m] and COM velocity [m/s] along one axis vs time.

    Args:
        log: the run log.
        axis: ``"x"`` or ``"y"``.
        rows: the rows to plot.
        pushes: push windows [s].
        panel: ``"a"`` or ``"b"``.
    """
    t, name = log["t"][rows], _AXIS_LABEL[axis]
    figure = _new_figure(8.0, 6.0)
    ax_icp, ax_vel = figure.subplots(2, 1, sharex=True)
    figure.suptitle(f"Fig. 7 ({panel}): ICP and COM velocity along {name}")
    ax_icp.plot(t, log[f"icp_{axis}"][rows], color="tab:blue", lw=1.4, label="ICP")
    ax_icp.plot(t, log[f"icp_d_{axis}"][rows], "--", color="tab:red", lw=1.2, label="desired ICP")
    ax_vel.plot(t, log[f"comd_{axis}"][rows], color="k", lw=1.2, label="COM velocity")
    for ax in (ax_icp, ax_vel):
        _mark_pushes(ax, pushes, label=ax is ax_icp, number=ax is ax_icp)
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize=8)
    ax_icp.set_ylabel(f"ICP {name} [m]")
    ax_vel.set_ylabel(f"COM velocity {name} [m/s]")
    ax_vel.set_xlabel("time [s]")
    ax_vel.set_xlim(float(log["t"][0]), float(log["t"][-1]))
    return figure


def _ground_figure(
    log: np.ndarray,
    polygons: Sequence[tuple[float, ConvexPolygon]],
    rows: slice,
    pushes: _Windows,
    sz_ratio: float,
) -> Figure:
    """Fig. 7 (c): COM and ICP [m] in the ground plane over the SP and SZ of each phase.

    The SP of group ``k`` is the closed line with gid ``"sp:k"``, its SZ
    (``stability_zone(SP, sz_ratio)``) the one with gid ``"sz:k"``.

    Args:
        log: the run log.
        polygons: ``(t, SP)`` sorted by time.
        rows: the rows to plot.
        pushes: push windows [s].
        sz_ratio: SZ scale factor, 0 < sz_ratio ≤ 1.
    """
    figure = _new_figure(10.0, 7.0)
    ax = figure.subplots()
    ax.set_title("Fig. 7 (c): COM and ICP over the support polygon and stability zone (top view)")
    groups = _phase_groups(log, polygons)
    if len(groups) <= 10:
        colors = colormaps["tab10"](np.arange(len(groups)))
    else:
        colors = colormaps["turbo"](np.linspace(0.0, 1.0, len(groups)))
    phase_handles: list[Line2D] = []
    for k, (group, color) in enumerate(zip(groups, colors, strict=True)):
        sp, sz = group.polygon, stability_zone(group.polygon, sz_ratio)
        (line,) = ax.plot(*_closed(sp.vertices).T, "-", color=color, lw=1.5, gid=f"sp:{k}")
        ax.plot(*_closed(sz.vertices).T, "--", color=color, lw=1.2, gid=f"sz:{k}")
        line.set_label(group.label())
        phase_handles.append(line)
    t = log["t"][rows]
    com = np.column_stack([log["com_x"][rows], log["com_y"][rows]])  # (n, 2)
    icp = np.column_stack([log["icp_x"][rows], log["icp_y"][rows]])  # (n, 2)
    traj_handles = [
        ax.plot(*com.T, color="k", lw=1.5, label="COM")[0],
        ax.plot(*icp.T, color="tab:blue", lw=1.2, label="ICP")[0],
    ]
    ax.plot(*com[0], "o", color="k", ms=5)
    ax.plot(*com[-1], "s", color="k", ms=5)
    for k, (start, end) in enumerate(pushes, start=1):
        during = (t >= start) & (t <= end)
        if during.any():
            for points in (com, icp):
                (handle,) = ax.plot(*points[during].T, color=_PUSH_COLOR, lw=5, alpha=0.6)
            if k == 1:
                handle.set_label("during a push")
                traj_handles.append(handle)
        i = int(np.searchsorted(t, start))
        if i < len(t):
            ax.plot(*com[i], "v", color=_PUSH_COLOR, mec="0.2", ms=6)
            ax.annotate(
                f"push {k} ({start:g} s)",
                com[i],
                xytext=_LABEL_OFFSETS[(k - 1) % len(_LABEL_OFFSETS)],
                textcoords="offset points",
                size=8,
                color="0.2",
                arrowprops={"arrowstyle": "-", "color": "0.5", "lw": 0.6},
            )
    style_handles = [
        Line2D([], [], color="0.4", ls="-", label="support polygon (SP)"),
        Line2D([], [], color="0.4", ls="--", label=f"stability zone (SZ, ×{sz_ratio:g})"),
        Line2D([], [], color="k", marker="o", ls="", label=f"start ({t[0]:.2f} s)"),
        Line2D([], [], color="k", marker="s", ls="", label=f"end ({t[-1]:.2f} s)"),
    ]
    legend = ax.legend(
        handles=traj_handles + style_handles,
        loc="upper left",
        bbox_to_anchor=(1.02, 1.0),
        fontsize=8,
        title="trajectories",
    )
    ax.add_artist(legend)
    if phase_handles:
        ax.legend(
            handles=phase_handles,
            loc="lower left",
            bbox_to_anchor=(1.02, 0.0),
            fontsize=7,
            title="phase (colour)",
            title_fontsize=8,
        )
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    ax.set_xlabel(f"{_AXIS_LABEL['x']} [m]")
    ax.set_ylabel(f"{_AXIS_LABEL['y']} [m]")
    return figure


def _alpha_figure(log: np.ndarray, rows: slice, pushes: _Windows) -> Figure:
    """Fig. 7 (d): leg support fractions α0 (left) and α1 (right) [-] vs time.

    Args:
        log: the run log.
        rows: the rows to plot.
        pushes: push windows [s].
    """
    t, (left, right) = log["t"][rows], _ALPHA_COLORS
    figure = _new_figure(8.0, 4.0)
    ax = figure.subplots()
    ax.set_title("Fig. 7 (d): leg support fractions", pad=14)
    ax.plot(t, log["alpha_0"][rows], color=left, lw=1.5, label="α0 (left leg)")
    ax.plot(t, log["alpha_1"][rows], color=right, lw=1.5, label="α1 (right leg)")
    if "alpha_law_0" in (log.dtype.names or ()):
        ax.plot(
            t, log["alpha_law_0"][rows], ":", color=left, lw=0.8, label="α0 of the law (eq. 18)"
        )
    _mark_pushes(ax, pushes, label=True, number=True)
    ax.set_ylim(-0.05, 1.05)
    ax.set_xlim(float(log["t"][0]), float(log["t"][-1]))
    ax.grid(True, alpha=0.3)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("leg support fraction α [-]")
    ax.legend(loc="best", fontsize=8)
    return figure


def _closed(vertices: np.ndarray) -> np.ndarray:
    """The vertices (n, 2) with the first repeated at the end (n + 1, 2): a closed outline."""
    return np.vstack([vertices, vertices[:1]])


# --- entry points --------------------------------------------------------------------------------
def build_fig7_figures(
    run_dir: Path, pushes: Sequence[tuple[float, float]] = (), sz_ratio: float = 0.7
) -> dict[str, Figure]:
    """Build the four Fig. 7 panels of a run, without saving them.

    Args:
        run_dir: a ``wbc run`` output folder (``log.csv``, ``support_polygons.jsonl``).
        pushes: push windows ``(start, end)`` [s], shaded on every panel.
        sz_ratio: SZ = SP scaled by this about its centroid (paper: 0.7).

    Returns:
        Figures keyed ``"a"``, ``"b"``, ``"c"``, ``"d"`` (see :data:`FIG7_FILES`).

    Raises:
        FileNotFoundError: ``run_dir`` has no ``log.csv``.
        ValueError: not a balance-controller run, a malformed input, a bad push window or
            ``sz_ratio`` outside (0, 1].
    """
    if not 0.0 < sz_ratio <= 1.0:
        raise ValueError(f"sz_ratio must be in (0, 1], got {sz_ratio}")
    windows = _validate_pushes(pushes)
    run_dir = Path(run_dir)
    if not (run_dir / LOG_FILE).is_file():
        raise FileNotFoundError(f"{run_dir} has no {LOG_FILE}: not a wbc run folder")
    log = _read_log(run_dir / LOG_FILE)
    polygons = _read_polygons(run_dir / POLYGON_FILE)
    rows = slice(None, None, max(1, math.ceil(len(log) / MAX_POINTS)))
    return {
        "a": _axis_figure(log, "x", rows, windows, "a"),
        "b": _axis_figure(log, "y", rows, windows, "b"),
        "c": _ground_figure(log, polygons, rows, windows, sz_ratio),
        "d": _alpha_figure(log, rows, windows),
    }


def plot_fig7(
    run_dir: Path, pushes: Sequence[tuple[float, float]] = (), sz_ratio: float = 0.7
) -> list[Path]:
    """Write the paper's Fig. 7 (a)-(d) of a balance-controller run into its folder.

    Args:
        run_dir: a ``wbc run`` output folder (``log.csv``, ``support_polygons.jsonl``); a missing
            polygon file only leaves Fig. 7 (c) without polygons.
        pushes: push windows ``(start, end)`` [s], in the log's time; shaded, with a dotted line
            at each start.
        sz_ratio: SZ = SP scaled by this about its centroid (paper: 0.7).

    Returns:
        Paths of ``fig7a_x.png``, ``fig7b_y.png``, ``fig7c_ground.png``, ``fig7d_alpha.png``.

    Raises:
        FileNotFoundError: ``run_dir`` has no ``log.csv``.
        ValueError: not a balance-controller run (no ``icp_x`` column; nothing is written), a
            malformed input, a bad push window or ``sz_ratio`` outside (0, 1].
    """
    run_dir = Path(run_dir)
    figures = build_fig7_figures(run_dir, pushes, sz_ratio)
    paths: list[Path] = []
    try:
        for key, figure in figures.items():
            paths.append(run_dir / FIG7_FILES[key])
            figure.savefig(paths[-1], dpi=_DPI)
    finally:
        for figure in figures.values():
            figure.clear()
    return paths
