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

Inputs are ``log.csv`` (one row per recorded tick, read with :mod:`csv`) and
``support_polygons.jsonl`` (one ``{"t": ..., "sp": [[x, y], ...]}`` line whenever the SP changes).
The SZ is the SP scaled by ``sz_ratio`` about its area centroid, as in
:func:`wbc.balance.support.stability_zone`. Figures are built on :class:`matplotlib.figure.Figure`
with the Agg canvas: no pyplot, no global state, nothing left open.
"""

from __future__ import annotations

import csv
import json
import math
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

__all__ = [
    "FIG7_FILES",
    "build_fig7_figures",
    "plot_fig7",
    "polygon_centroid",
    "stability_zone_vertices",
]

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


# --- geometry ------------------------------------------------------------------------------------
def _as_vertices(sp: np.ndarray) -> np.ndarray:
    """Validate polygon vertices as a float array (n, 2), n ≥ 1.

    Args:
        sp: vertices, any order.

    Returns:
        The vertices as float.

    Raises:
        ValueError: wrong shape or no vertex.
    """
    v = np.asarray(sp, dtype=float)
    if v.ndim != 2 or v.shape[1] != 2 or v.shape[0] == 0:
        raise ValueError(f"polygon vertices must have shape (n >= 1, 2), got {v.shape}")
    return v


def polygon_centroid(sp: np.ndarray) -> np.ndarray:
    """Area centroid of a simple polygon (shoelace formula).

    A polygon with fewer than 3 vertices, or of (numerically) zero area, has no area centroid:
    the mean of its vertices is returned instead.

    Args:
        sp: vertices (n, 2) [m] in boundary order, clockwise or counter-clockwise.

    Returns:
        The centroid (2,) [m].

    Raises:
        ValueError: ``sp`` is not an (n ≥ 1, 2) array.
    """
    v = _as_vertices(sp)
    if len(v) < 3:
        return v.mean(axis=0)
    origin = v.mean(axis=0)  # shift for conditioning; the centroid is translation-equivariant
    x, y = (v - origin).T
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    cross = x * yn - xn * y
    twice_area = float(cross.sum())
    scale = float(np.ptp(v, axis=0).max())
    if abs(twice_area) <= 1e-12 * max(scale * scale, 1e-300):
        return origin
    return origin + np.array([((x + xn) * cross).sum(), ((y + yn) * cross).sum()]) / (
        3.0 * twice_area
    )


def stability_zone_vertices(sp: np.ndarray, ratio: float) -> np.ndarray:
    """Stability zone: the SP scaled by ``ratio`` about its area centroid, :math:`c + r (v - c)`.

    Args:
        sp: SP vertices (n, 2) [m] in boundary order.
        ratio: linear scale factor, 0 < ratio ≤ 1 (paper: 0.7).

    Returns:
        SZ vertices (n, 2) [m], in the order of ``sp``.

    Raises:
        ValueError: ``ratio`` outside (0, 1] or ``sp`` not an (n ≥ 1, 2) array.
    """
    if not 0.0 < ratio <= 1.0:
        raise ValueError(f"stability zone ratio must be in (0, 1], got {ratio}")
    v = _as_vertices(sp)
    c = polygon_centroid(v)
    return c + ratio * (v - c)


# --- inputs --------------------------------------------------------------------------------------
@dataclass(frozen=True)
class _Log:
    """The columns of ``log.csv`` that Fig. 7 uses.

    Attributes:
        numeric: float columns (NaN where the log is empty or ``nan``), each shape (n,).
        text: string columns present in the log (``phase``, ``case``).
    """

    numeric: dict[str, np.ndarray]
    text: dict[str, list[str]]

    @property
    def t(self) -> np.ndarray:
        """Time [s], shape (n,)."""
        return self.numeric["t"]


def _parse_float(value: str, column: str, line: int, path: Path) -> float:
    """One CSV cell as float; an empty cell is NaN.

    Args:
        value: the cell text.
        column: its column (for the error message).
        line: its line number in the file (for the error message).
        path: the file (for the error message).

    Returns:
        The value.

    Raises:
        ValueError: the cell is not a number.
    """
    value = value.strip()
    if not value:
        return math.nan
    try:
        return float(value)
    except ValueError:
        raise ValueError(f"{path}:{line}: column {column!r}: {value!r} is not a number") from None


def _read_log(path: Path) -> _Log:
    """Read the Fig. 7 columns of a run's ``log.csv``.

    Args:
        path: the CSV file.

    Returns:
        The columns.

    Raises:
        FileNotFoundError: no such file.
        ValueError: not a balance-controller log (no ``icp_x``), a required column is missing,
            the file has no data row, or a cell is malformed.
    """
    with path.open(newline="", encoding="utf-8") as f:
        reader = csv.reader(f)
        header = [name.strip() for name in next(reader, [])]
        index = {name: i for i, name in enumerate(header)}
        if "icp_x" not in index:
            raise ValueError(
                f"{path} is not a balance-controller run: the log has no 'icp_x' column "
                "(Fig. 7 needs the ICP, its desired value and the leg support fractions; "
                "joint-PD runs do not log them)"
            )
        missing = [name for name in REQUIRED_COLUMNS if name not in index]
        if missing:
            raise ValueError(f"{path}: missing column(s) {', '.join(missing)} for Fig. 7")
        numeric_names = [*REQUIRED_COLUMNS, *(c for c in _OPTIONAL_NUMERIC if c in index)]
        text_names = [c for c in _TEXT_COLUMNS if c in index]
        numeric: dict[str, list[float]] = {name: [] for name in numeric_names}
        text: dict[str, list[str]] = {name: [] for name in text_names}
        needed = max(index[name] for name in (*numeric_names, *text_names))
        for line, row in enumerate(reader, start=2):
            if not row:
                continue
            if len(row) <= needed:
                raise ValueError(
                    f"{path}:{line}: row has {len(row)} fields, header has {len(header)}"
                )
            for name in numeric_names:
                numeric[name].append(_parse_float(row[index[name]], name, line, path))
            for name in text_names:
                text[name].append(row[index[name]].strip())
    if not numeric["t"]:
        raise ValueError(f"{path} has no data row")
    return _Log({k: np.asarray(v, dtype=float) for k, v in numeric.items()}, text)


def _read_polygons(path: Path) -> list[tuple[float, np.ndarray]]:
    """Read ``support_polygons.jsonl``: the SP from each time on.

    Args:
        path: the JSON-lines file; a missing file gives no polygon.

    Returns:
        ``(t, vertices (n, 2))`` sorted by time; lines with no vertex are skipped.

    Raises:
        ValueError: a line is not valid JSON with ``t`` and ``sp``.
    """
    if not path.exists():
        return []
    polygons: list[tuple[float, np.ndarray]] = []
    with path.open(encoding="utf-8") as f:
        for line_number, line in enumerate(f, start=1):
            if not line.strip():
                continue
            try:
                record = json.loads(line)
                t = float(record["t"])
                sp = np.asarray(record["sp"], dtype=float)
            except (ValueError, KeyError, TypeError) as exc:
                raise ValueError(f"{path}:{line_number}: bad support polygon line: {exc}") from None
            if sp.size == 0:
                continue
            polygons.append((t, _as_vertices(sp)))
    polygons.sort(key=lambda item: item[0])
    return polygons


# --- phases --------------------------------------------------------------------------------------
@dataclass
class _PhaseGroup:
    """Consecutive phases drawn with one SP/SZ.

    Attributes:
        start: first time [s].
        end: last time [s].
        names: phase names in order of appearance (no repeats).
        polygon: SP vertices (n, 2) [m].
    """

    start: float
    end: float
    names: list[str]
    polygon: np.ndarray

    def label(self) -> str:
        """Legend text: time range and phase names."""
        names = ", ".join(name.replace("_", " ") for name in self.names)
        span = f"{self.start:.2f}–{self.end:.2f} s"
        return f"{span}: {names}" if names else span


def _segments(t: np.ndarray, labels: Sequence[str]) -> list[tuple[float, float, str]]:
    """Contiguous runs of equal labels.

    Args:
        t: time [s], shape (n,).
        labels: one label a row.

    Returns:
        ``(start, end, label)``; a run ends where the next begins (the last at ``t[-1]``).
    """
    starts = [i for i in range(len(labels)) if i == 0 or labels[i] != labels[i - 1]]
    ends = [*(float(t[i]) for i in starts[1:]), float(t[-1])]
    return [(float(t[i]), end, labels[i]) for i, end in zip(starts, ends, strict=True)]


def _polygon_for(start: float, end: float, polygons: Sequence[tuple[float, np.ndarray]]) -> int:
    """Index of the SP in effect longest during [start, end] (the one at ``start`` if empty).

    Args:
        start: interval start [s].
        end: interval end [s].
        polygons: ``(t, vertices)`` sorted by time, not empty.

    Returns:
        An index into ``polygons``.
    """
    times = [t for t, _ in polygons]
    at_start = max(0, int(np.searchsorted(times, start, side="right")) - 1)
    best, best_overlap = at_start, 0.0
    for k in range(at_start, len(polygons)):
        lo = max(times[k], start)
        hi = min(times[k + 1] if k + 1 < len(times) else math.inf, end)
        if lo > end:
            break
        if hi - lo > best_overlap:
            best, best_overlap = k, hi - lo
    return best


def _same_polygon(a: np.ndarray, b: np.ndarray, tol: float = _SAME_POLYGON_TOL) -> bool:
    """Same vertex count and every vertex within ``tol`` [m] of one of the other's (any order)."""
    if a.shape != b.shape:
        return False
    distances = np.linalg.norm(a[:, None, :] - b[None, :, :], axis=2)
    return bool(max(distances.min(axis=0).max(), distances.min(axis=1).max()) <= tol)


def _absorb_short(
    segments: Sequence[tuple[float, float, str]], min_duration: float
) -> list[tuple[float, float, list[str]]]:
    """Join each segment shorter than ``min_duration`` to the next one (the last to the previous).

    Args:
        segments: ``(start, end, name)`` in time order; an empty name is no name.
        min_duration: shortest segment kept on its own [s].

    Returns:
        ``(start, end, names)``, names in order of appearance without repeats.
    """
    merged: list[tuple[float, float, list[str]]] = []
    pending: tuple[float, list[str]] | None = None  # start and names of short segments so far
    for start, end, name in segments:
        first, names = pending if pending is not None else (start, [])
        if name and name not in names:
            names = [*names, name]
        if end - first < min_duration:
            pending = (first, names)
            continue
        merged.append((first, end, names))
        pending = None
    if pending is not None:
        first, names = pending
        end = segments[-1][1]
        if merged:
            lo, _, kept = merged[-1]
            merged[-1] = (lo, end, [*kept, *(n for n in names if n not in kept)])
        else:
            merged.append((first, end, names))
    return merged


def _phase_groups(log: _Log, polygons: Sequence[tuple[float, np.ndarray]]) -> list[_PhaseGroup]:
    """SP drawings of Fig. 7 (c): one per phase, merging consecutive phases with the same SP.

    Phases are the runs of the log's ``phase`` column or, without it, the intervals between SP
    changes.

    Args:
        log: the run log.
        polygons: ``(t, vertices)`` sorted by time.

    Returns:
        The groups, in time order (empty without polygons).
    """
    if not polygons:
        return []
    t = log.t
    if "phase" in log.text:
        segments = _segments(t, log.text["phase"])
    else:
        times = [pt for pt, _ in polygons]
        bounds = [float(t[0]), *(pt for pt in times[1:] if t[0] < pt < t[-1]), float(t[-1])]
        segments = [(lo, hi, "") for lo, hi in pairwise(bounds)]
    groups: list[_PhaseGroup] = []
    for start, end, names in _absorb_short(segments, _MIN_PHASE):
        polygon = polygons[_polygon_for(start, end, polygons)][1]
        if groups and _same_polygon(groups[-1].polygon, polygon):
            groups[-1].end = end
            groups[-1].names.extend(n for n in names if n not in groups[-1].names)
            continue
        groups.append(_PhaseGroup(start, end, names, polygon))
    return groups


# --- drawing -------------------------------------------------------------------------------------
def _new_figure(width: float, height: float) -> Figure:
    """A figure on an Agg canvas (no pyplot)."""
    figure = Figure(figsize=(width, height), dpi=_DPI, layout="constrained")
    FigureCanvasAgg(figure)
    return figure


def _mark_pushes(ax: Axes, pushes: Sequence[tuple[float, float]], label: bool) -> None:
    """Shade the push windows and draw a dotted line at the beginning of each.

    Args:
        ax: a time axis.
        pushes: ``(start, end)`` [s].
        label: give the shading a legend entry.
    """
    for k, (start, end) in enumerate(pushes):
        ax.axvspan(
            start,
            end,
            color=_PUSH_COLOR,
            alpha=0.25,
            lw=0,
            label="push window" if label and k == 0 else None,
        )
        ax.axvline(start, color="0.3", ls=":", lw=1.0)


def _number_pushes(ax: Axes, pushes: Sequence[tuple[float, float]]) -> None:
    """Write ``push k`` at the top of each push start line."""
    transform = ax.get_xaxis_transform()
    for k, (start, _) in enumerate(pushes, start=1):
        ax.text(start, 1.01, f"push {k}", transform=transform, ha="center", va="bottom", size=8)


def _axis_figure(
    log: _Log, axis: str, index: slice, pushes: Sequence[tuple[float, float]], panel: str
) -> Figure:
    """Fig. 7 (a) or (b): ICP (desired, current) and COM velocity along one axis vs time.

    Args:
        log: the run log.
        axis: ``"x"`` or ``"y"``.
        index: the rows to plot.
        pushes: push windows [s].
        panel: ``"a"`` or ``"b"``.

    Returns:
        The figure.
    """
    t = log.t[index]
    figure = _new_figure(8.0, 6.0)
    ax_icp, ax_vel = figure.subplots(2, 1, sharex=True)
    name = _AXIS_LABEL[axis]
    figure.suptitle(f"Fig. 7 ({panel}): ICP and COM velocity along {name}")
    ax_icp.plot(t, log.numeric[f"icp_{axis}"][index], color="tab:blue", lw=1.4, label="ICP")
    ax_icp.plot(
        t,
        log.numeric[f"icp_d_{axis}"][index],
        color="tab:red",
        ls="--",
        lw=1.2,
        label="desired ICP",
    )
    ax_vel.plot(t, log.numeric[f"comd_{axis}"][index], color="k", lw=1.2, label="COM velocity")
    for ax in (ax_icp, ax_vel):
        _mark_pushes(ax, pushes, label=ax is ax_icp)
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize=8)
    _number_pushes(ax_icp, pushes)
    ax_icp.set_ylabel(f"ICP {name} [m]")
    ax_vel.set_ylabel(f"COM velocity {name} [m/s]")
    ax_vel.set_xlabel("time [s]")
    ax_vel.set_xlim(float(log.t[0]), float(log.t[-1]))
    return figure


def _ground_figure(
    log: _Log,
    polygons: Sequence[tuple[float, np.ndarray]],
    index: slice,
    pushes: Sequence[tuple[float, float]],
    sz_ratio: float,
) -> Figure:
    """Fig. 7 (c): COM and ICP in the ground plane over the SP and SZ of each phase.

    The SP of group ``k`` is the line with gid ``"sp:k"``, its SZ the one with gid ``"sz:k"``.

    Args:
        log: the run log.
        polygons: ``(t, vertices)`` sorted by time.
        index: the rows to plot.
        pushes: push windows [s].
        sz_ratio: SZ scale factor.

    Returns:
        The figure.
    """
    figure = _new_figure(10.0, 7.0)
    ax = figure.subplots()
    ax.set_title("Fig. 7 (c): COM and ICP over the support polygon and stability zone (top view)")
    groups = _phase_groups(log, polygons)
    cmap = colormaps["tab10"] if len(groups) <= 10 else colormaps["turbo"]
    phase_handles: list[Line2D] = []
    for k, group in enumerate(groups):
        color = cmap(k) if len(groups) <= 10 else cmap(k / max(len(groups) - 1, 1))
        sp = group.polygon
        sz = stability_zone_vertices(sp, sz_ratio)
        (line,) = ax.plot(*_closed(sp).T, color=color, lw=1.5, ls="-", gid=f"sp:{k}")
        ax.plot(*_closed(sz).T, color=color, lw=1.2, ls="--", gid=f"sz:{k}")
        line.set_label(group.label())
        phase_handles.append(line)
    t = log.t[index]
    com = np.column_stack([log.numeric["com_x"][index], log.numeric["com_y"][index]])
    icp = np.column_stack([log.numeric["icp_x"][index], log.numeric["icp_y"][index]])
    traj_handles = [
        ax.plot(*com.T, color="k", lw=1.5, label="COM")[0],
        ax.plot(*icp.T, color="tab:blue", lw=1.2, label="ICP")[0],
    ]
    ax.plot(*com[0], "o", color="k", ms=5)
    ax.plot(*com[-1], "s", color="k", ms=5)
    for k, (start, end) in enumerate(pushes, start=1):
        during = (t >= start) & (t <= end)
        handle = None
        for points in (com, icp):
            if during.any():
                (handle,) = ax.plot(*points[during].T, color=_PUSH_COLOR, lw=5, alpha=0.6)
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
        if k == 1 and handle is not None:
            handle.set_label("during a push")
            traj_handles.append(handle)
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


def _alpha_figure(log: _Log, index: slice, pushes: Sequence[tuple[float, float]]) -> Figure:
    """Fig. 7 (d): leg support fractions α0 (left) and α1 (right) vs time.

    Args:
        log: the run log.
        index: the rows to plot.
        pushes: push windows [s].

    Returns:
        The figure.
    """
    t = log.t[index]
    figure = _new_figure(8.0, 4.0)
    ax = figure.subplots()
    ax.set_title("Fig. 7 (d): leg support fractions", pad=14)
    left, right = _ALPHA_COLORS
    ax.plot(t, log.numeric["alpha_0"][index], color=left, lw=1.5, label="α0 (left leg)")
    ax.plot(t, log.numeric["alpha_1"][index], color=right, lw=1.5, label="α1 (right leg)")
    if "alpha_law_0" in log.numeric:
        ax.plot(
            t,
            log.numeric["alpha_law_0"][index],
            color=left,
            lw=0.8,
            ls=":",
            label="α0 of the law (eq. 18)",
        )
    _mark_pushes(ax, pushes, label=True)
    _number_pushes(ax, pushes)
    ax.set_ylim(-0.05, 1.05)
    ax.set_xlim(float(log.t[0]), float(log.t[-1]))
    ax.grid(True, alpha=0.3)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("leg support fraction α [-]")
    ax.legend(loc="best", fontsize=8)
    return figure


def _closed(vertices: np.ndarray) -> np.ndarray:
    """The vertices with the first repeated at the end (a closed outline)."""
    return np.vstack([vertices, vertices[:1]])


def _validate_pushes(pushes: Sequence[tuple[float, float]]) -> list[tuple[float, float]]:
    """Push windows as float pairs.

    Args:
        pushes: ``(start, end)`` [s].

    Returns:
        The windows.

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
    log_path = run_dir / LOG_FILE
    if not log_path.is_file():
        raise FileNotFoundError(f"{run_dir} has no {LOG_FILE}: not a wbc run folder")
    log = _read_log(log_path)
    polygons = _read_polygons(run_dir / POLYGON_FILE)
    index = slice(None, None, max(1, math.ceil(len(log.t) / MAX_POINTS)))
    return {
        "a": _axis_figure(log, "x", index, windows, "a"),
        "b": _axis_figure(log, "y", index, windows, "b"),
        "c": _ground_figure(log, polygons, index, windows, sz_ratio),
        "d": _alpha_figure(log, index, windows),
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
            path = run_dir / FIG7_FILES[key]
            figure.savefig(path, dpi=_DPI)
            paths.append(path)
    finally:
        for figure in figures.values():
            figure.clear()
    return paths
