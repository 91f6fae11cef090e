"""``report.html``: the page a person opens first after ``wbc run``.

One self-contained file (images and video embedded as base64 ``data:`` URIs, no network, no
script): the run's summary, the outcome of each push in the paper's terms, the Fig. 7 plots,
the video when there is one, and the configuration that produced the run (the scenario file as
written and every value after defaults, as validated).

The outcome of a push (§2.1's three cases), read from the log between the push's start and the
next push (or the end of the run):

* ``step``: a step was taken (the ``steps`` column grew);
* ``back into SZ``: the ICP left the stability zone (case ``outside_sz`` or ``outside_sp``) and
  the layer brought it back without a step;
* ``inside SZ``: the ICP never left the stability zone;

followed by ``fell at t = … s`` when the run ended in a fall inside that window.
"""

from __future__ import annotations

import base64
import html
import io
from collections.abc import Sequence
from pathlib import Path

import numpy as np

__all__ = ["REPORT_FILE", "push_outcomes", "write_report"]

REPORT_FILE = "report.html"


def _read_log(log_path: Path) -> dict[str, np.ndarray]:
    """The log's columns (numbers as floats, text as str)."""
    text = log_path.read_text(encoding="utf-8")
    table = np.genfromtxt(
        io.StringIO(text), delimiter=",", names=True, dtype=None, encoding="utf-8"
    )
    table = np.atleast_1d(table)
    names = table.dtype.names or ()
    return {name: np.asarray(table[name]) for name in names}


def push_outcomes(
    log_path: Path,
    windows: Sequence[tuple[float, float]],
    fall_time: float | None,
) -> list[str]:
    """The outcome of each push (module docstring), in push order.

    Args:
        log_path: the run's ``log.csv`` (columns ``t``, ``case``, ``steps``).
        windows: ``(start, end)`` of each push [s].
        fall_time: when the run fell [s], or None.
    """
    log = _read_log(log_path)
    if "case" not in log or "t" not in log:
        return ["no balance layer" for _ in windows]
    t = log["t"].astype(float)
    case = log["case"].astype(str)
    steps = log["steps"].astype(float) if "steps" in log else np.zeros_like(t)
    starts = sorted(start for start, _ in windows)
    outcomes = []
    for start, _ in windows:
        later = [s for s in starts if s > start]
        stop = later[0] if later else np.inf
        rows = (t >= start) & (t < stop)
        if not rows.any():
            outcomes.append("not reached (the run ended before)")
            continue
        before = steps[t < start]
        base = float(before[-1]) if len(before) else 0.0
        if float(np.nanmax(steps[rows])) > base:
            outcome = "step"
        elif np.any(case[rows] != "inside_sz"):
            outcome = "back into SZ"
        else:
            outcome = "inside SZ"
        if fall_time is not None and start <= fall_time < stop:
            outcome += f", fell at t = {fall_time:.3f} s"
        outcomes.append(outcome)
    return outcomes


def _data_uri(path: Path, mime: str) -> str:
    return f"data:{mime};base64," + base64.b64encode(path.read_bytes()).decode("ascii")


def write_report(
    out_dir: Path,
    *,
    title: str,
    summary_lines: Sequence[str],
    pushes: Sequence[str],
    outcomes: Sequence[str],
    figures: Sequence[Path],
    video: Path | None,
    scenario_text: str,
    resolved_config: str,
) -> Path:
    """Write ``out_dir/report.html`` and return its path.

    Args:
        out_dir: the run's output folder.
        title: page title (the scenario's name).
        summary_lines: the run summary as ``wbc run`` prints it.
        pushes: one line per push (what it is), same order as ``outcomes``.
        outcomes: :func:`push_outcomes`.
        figures: PNG files to embed (Fig. 7).
        video: the run's MP4, or None.
        scenario_text: the scenario file as written.
        resolved_config: every value of the validated scenario (YAML).
    """
    esc = html.escape
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        f"<title>wbc run: {esc(title)}</title>",
        "<style>body{font-family:sans-serif;max-width:1100px;margin:2em auto;color:#222}"
        "pre{background:#f4f4f4;padding:1em;overflow:auto}"
        "table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:4px 10px}"
        "img,video{max-width:100%;display:block;margin:1em 0}</style>",
        "</head><body>",
        f"<h1>wbc run: {esc(title)}</h1>",
        "<h2>Summary</h2>",
        "<pre>" + esc("\n".join(summary_lines)) + "</pre>",
        "<h2>Pushes</h2>",
        "<table><tr><th>#</th><th>push</th><th>outcome (§2.1)</th></tr>",
    ]
    for k, (push, outcome) in enumerate(zip(pushes, outcomes, strict=True), start=1):
        parts.append(f"<tr><td>{k}</td><td>{esc(push)}</td><td>{esc(outcome)}</td></tr>")
    parts.append("</table>")
    if video is not None and video.exists():
        parts += [
            "<h2>Video</h2>",
            f'<video controls muted src="{_data_uri(video, "video/mp4")}"></video>',
        ]
    if figures:
        parts.append("<h2>Figures (the paper's Fig. 7)</h2>")
        for figure in figures:
            parts.append(
                f'<img alt="{esc(figure.name)}" id="{esc(figure.stem)}" '
                f'src="{_data_uri(figure, "image/png")}">'
            )
    parts += [
        "<h2>Configuration</h2>",
        "<h3>Scenario file</h3>",
        "<pre>" + esc(scenario_text) + "</pre>",
        "<h3>Every value (defaults filled in, as validated)</h3>",
        "<pre>" + esc(resolved_config) + "</pre>",
        "</body></html>",
    ]
    path = out_dir / REPORT_FILE
    path.write_text("\n".join(parts) + "\n", encoding="utf-8")
    return path
