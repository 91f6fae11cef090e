"""Tests of :mod:`wbc.report.fig7` on a synthetic run folder (a pushed, ICP-regulated LIP).

The SP and SZ drawn in Fig. 7 (c) are the balance layer's (:class:`ConvexPolygon`,
:func:`stability_zone`); they are checked against rectangles and a trapezoid computed by hand.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import matplotlib.image as mpimg
import numpy as np
import pandas as pd
import pytest

from wbc.balance.polygon import ConvexPolygon
from wbc.balance.support import stability_zone
from wbc.cli import main
from wbc.report.fig7 import FIG7_FILES, build_fig7_figures, plot_fig7

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
G = 9.81
Z0 = 0.8
OMEGA = np.sqrt(G / Z0)
K = 4.0  # ICP convergence rate [1/s]: xi' = -K xi with COP = (1 + K / omega) xi
DT = 0.001
DURATION = 8.0
#: (start, end, velocity kick (vx, vy) [m/s]) of the pushes, treated as impulses at the start.
PUSHES = ((1.0, 1.15, (0.15, 0.0)), (3.0, 3.15, (0.3, -0.3)), (5.0, 5.075, (0.5, 0.0)))
WINDOWS = [(start, end) for start, end, _ in PUSHES]
FOOT_HALF = (0.10, 0.05)  # sole half length (x) and half width (y) [m]
FEET_Y = 0.11  # lateral offset of each sole centre [m]
SWITCH_T = 5.5  # double support -> single support on the left foot


def _box(cx: float, cy: float, hx: float, hy: float) -> list[list[float]]:
    """Counter-clockwise rectangle centred at (cx, cy) with half sizes (hx, hy)."""
    return [[cx + hx, cy + hy], [cx - hx, cy + hy], [cx - hx, cy - hy], [cx + hx, cy - hy]]


DOUBLE_SP = _box(0.0, 0.0, FOOT_HALF[0], FEET_Y + FOOT_HALF[1])
LEFT_SP = _box(0.0, FEET_Y, *FOOT_HALF)


def _propagate(
    x0: np.ndarray, xi0: np.ndarray, tau: float | np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """COM and ICP a time ``tau`` after (x0, xi0), no push in between."""
    decay = np.exp(-K * tau)
    com = x0 * np.exp(-OMEGA * tau) + OMEGA * xi0 * (decay - np.exp(-OMEGA * tau)) / (OMEGA - K)
    return com, xi0 * decay


def _lip(t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """COM, COM velocity and ICP (n, 2) of the regulated LIP, in closed form.

    Between pushes :math:`\\xi(t) = \\xi_0 e^{-K t}` and
    :math:`x(t) = x_0 e^{-\\omega t} + \\omega \\xi_0 (e^{-K t} - e^{-\\omega t}) / (\\omega - K)`;
    a push adds its velocity kick to :math:`\\dot x`, hence kick/ω to the ICP.
    """
    x0, xi0 = np.zeros(2), np.zeros(2)
    starts = [0.0, *(start for start, _, _ in PUSHES), np.inf]
    kicks = [np.zeros(2), *(np.array(kick) for _, _, kick in PUSHES)]
    com, icp = np.zeros((len(t), 2)), np.zeros((len(t), 2))
    for j, kick in enumerate(kicks):
        if j > 0:  # propagate the previous interval to this push, then kick
            x0, xi0 = _propagate(x0, xi0, starts[j] - starts[j - 1])
        xi0 = xi0 + kick / OMEGA
        m = (t >= starts[j]) & (t < starts[j + 1])
        com[m], icp[m] = _propagate(x0, xi0, (t[m] - starts[j])[:, None])
    return com, OMEGA * (icp - com), icp


def _write_run(
    folder: Path,
    balance: bool = True,
    rows: int | None = None,
    polygons: tuple[tuple[float, list[list[float]]], ...] = ((0.0, DOUBLE_SP), (SWITCH_T, LEFT_SP)),
) -> Path:
    """A run folder with log.csv (from the LIP) and support polygons (default: two)."""
    folder.mkdir(parents=True, exist_ok=True)
    n = rows if rows is not None else round(DURATION / DT)
    t = np.arange(n) * DT
    com, comd, icp = _lip(t)
    hx, hy = FOOT_HALF[0], FEET_Y + FOOT_HALF[1]
    sz = 0.7 * np.array([hx, hy])
    icp_d = np.clip(icp, -sz, sz)
    outside_sp = (np.abs(icp) > [hx, hy]).any(axis=1)
    outside_sz = (np.abs(icp) > sz).any(axis=1)
    alpha_0 = np.clip(0.5 + icp[:, 1] / (2 * FEET_Y), 0.0, 1.0)
    alpha_0[t >= SWITCH_T] = 1.0
    cop = icp + (K / OMEGA) * icp
    cop_x = cop[:, 0].copy()
    cop_x[(t > 6.0) & (t < 6.05)] = np.nan  # "no foot loaded": written as empty cells
    columns: dict[str, object] = {
        "t": t,
        "base_x": com[:, 0],
        "base_y": com[:, 1],
        "base_z": np.full(n, 1.0),
        "com_x": com[:, 0],
        "com_y": com[:, 1],
        "com_z": np.full(n, Z0),
        "comd_x": comd[:, 0],
        "comd_y": comd[:, 1],
        "comd_z": np.zeros(n),
        "cop_meas_x": cop_x,
        "cop_meas_y": cop[:, 1],
    }
    if balance:
        columns |= {
            "icp_x": icp[:, 0],
            "icp_y": icp[:, 1],
            "icp_d_x": icp_d[:, 0],
            "icp_d_y": icp_d[:, 1],
            "cop_d_x": cop[:, 0],
            "cop_d_y": cop[:, 1],
            "case": np.select([outside_sp, outside_sz], ["outside_sp", "outside_sz"], "inside_sz"),
            "alpha_0": alpha_0,
            "alpha_1": 1.0 - alpha_0,
            "alpha_law_0": alpha_0,
            "phase": np.where(t < SWITCH_T, "double_support", "swing"),
            "steps": np.zeros(n),
        }
    pd.DataFrame(columns).to_csv(folder / "log.csv", index=False)
    with (folder / "support_polygons.jsonl").open("w", encoding="utf-8") as f:
        f.writelines(json.dumps({"t": t0, "sp": sp}) + "\n" for t0, sp in polygons)
    return folder


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A balance-controller run folder, 8000 rows."""
    return _write_run(tmp_path_factory.mktemp("fig7") / "run")


def test_synthetic_log_is_a_pushed_lip(run_dir: Path) -> None:
    """The fixture: ICP = COM + COM velocity / ω; push 3 takes the ICP out of the SP."""
    log = pd.read_csv(run_dir / "log.csv")
    assert len(log) == 8000
    np.testing.assert_allclose(log.icp_x, log.com_x + log.comd_x / OMEGA, atol=1e-12)
    assert log.cop_meas_x.isna().sum() > 0
    assert set(log.case) == {"inside_sz", "outside_sz", "outside_sp"}


def test_plot_fig7_writes_four_pngs(run_dir: Path) -> None:
    """Four valid PNG files, in order, of sensible size and aspect, not blank."""
    paths = plot_fig7(run_dir, pushes=WINDOWS)
    assert [p.name for p in paths] == list(FIG7_FILES.values())
    assert [p.name for p in paths] == [
        "fig7a_x.png",
        "fig7b_y.png",
        "fig7c_ground.png",
        "fig7d_alpha.png",
    ]
    for path in paths:
        assert path.parent == run_dir
        assert path.read_bytes()[:8] == PNG_SIGNATURE
        image = mpimg.imread(path)
        height, width = image.shape[:2]
        assert image.ndim == 3 and image.shape[2] in (3, 4)
        assert height >= 300 and width >= 600, (path.name, image.shape)
        assert 1.0 <= width / height <= 2.5, (path.name, image.shape)
        assert float(image[..., :3].std()) > 0.05, f"{path.name} looks blank"


def test_plot_fig7_without_pushes_or_polygons(tmp_path: Path) -> None:
    """No pushes and no polygon file still give the four figures."""
    folder = _write_run(tmp_path / "run", rows=500)
    (folder / "support_polygons.jsonl").unlink()
    paths = plot_fig7(folder)
    assert all(p.is_file() and p.read_bytes()[:8] == PNG_SIGNATURE for p in paths)


def test_joint_pd_log_raises(tmp_path: Path) -> None:
    """A log without ICP columns is refused, and nothing is written."""
    folder = _write_run(tmp_path / "pd", balance=False, rows=200)
    with pytest.raises(ValueError, match="not a balance-controller run"):
        plot_fig7(folder, pushes=WINDOWS)
    assert not list(folder.glob("*.png"))


def test_bad_arguments(tmp_path: Path, run_dir: Path) -> None:
    """Missing log, reversed push window and bad SZ ratio are refused."""
    with pytest.raises(FileNotFoundError):
        plot_fig7(tmp_path)
    with pytest.raises(ValueError, match="start <= end"):
        plot_fig7(run_dir, pushes=[(2.0, 1.0)])
    with pytest.raises(ValueError, match="sz_ratio"):
        plot_fig7(run_dir, sz_ratio=0.0)


def _assert_same_vertices(actual: np.ndarray, expected: np.ndarray, atol: float = 1e-12) -> None:
    """The same vertices (n, 2), in any order: each one's nearest in the other is within atol."""
    actual, expected = np.asarray(actual, dtype=float), np.asarray(expected, dtype=float)
    assert actual.shape == expected.shape, (actual, expected)
    distances = np.linalg.norm(actual[:, None, :] - expected[None, :, :], axis=2)
    assert max(distances.min(axis=0).max(), distances.min(axis=1).max()) <= atol, (actual, expected)


def _drawn_outlines(figure_c: object) -> dict[str, np.ndarray]:
    """The closed SP/SZ outlines of Fig. 7 (c) by gid, without the repeated first vertex."""
    ground = figure_c.axes[0]  # type: ignore[attr-defined]
    outlines = {}
    for line in ground.get_lines():
        if line.get_gid():
            xy = np.asarray(line.get_xydata())
            np.testing.assert_allclose(xy[-1], xy[0])  # closed
            outlines[line.get_gid()] = xy[:-1]
    return outlines


def _malformed(lines: list[str]) -> list[str]:
    """Row 3's ``icp_y`` cell is not a number."""
    j = lines[0].split(",").index("icp_y")
    row = lines[3].split(",")
    row[j] = "abc"
    return [*lines[:3], ",".join(row), *lines[4:]]


def _short_row(lines: list[str]) -> list[str]:
    """Row 5 stops before the ``icp_y`` column."""
    j = lines[0].split(",").index("icp_y")
    return [*lines[:5], ",".join(lines[5].split(",")[:j]), *lines[6:]]


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (_malformed, r"log\.csv: malformed log: .*'abc'"),
        (_short_row, r"log\.csv: malformed log"),
        (lambda lines: [lines[0].replace("alpha_1", "alpha_one"), *lines[1:]], "alpha_1"),
        (lambda lines: lines[:1], "has no data row"),
    ],
    ids=["not-a-number", "short-row", "missing-column", "no-data-row"],
)
def test_malformed_log_is_refused(tmp_path: Path, edit: object, message: str) -> None:
    """A malformed log is one clear error naming the file, and nothing is written."""
    folder = _write_run(tmp_path / "run", rows=50)
    log_path = folder / "log.csv"
    lines = log_path.read_text(encoding="utf-8").splitlines()
    log_path.write_text("\n".join(edit(lines)) + "\n", encoding="utf-8")  # type: ignore[operator]
    with pytest.raises(ValueError, match=message):
        plot_fig7(folder, pushes=WINDOWS)
    assert not list(folder.glob("*.png"))


def test_empty_cell_is_nan_and_bad_polygon_line_is_refused(tmp_path: Path) -> None:
    """An empty numeric cell is NaN (a gap in the line); a bad SP line names its line number."""
    folder = _write_run(tmp_path / "run", rows=50)
    log = pd.read_csv(folder / "log.csv")
    log.loc[7, "alpha_0"] = np.nan  # pandas writes NaN as an empty cell
    log.to_csv(folder / "log.csv", index=False)
    assert ",," in (folder / "log.csv").read_text()
    figures = build_fig7_figures(folder)
    alpha_0 = next(
        line for line in figures["d"].axes[0].get_lines() if "α0 (left" in line.get_label()
    )
    assert np.flatnonzero(np.isnan(alpha_0.get_ydata())).tolist() == [7]
    with (folder / "support_polygons.jsonl").open("a", encoding="utf-8") as f:
        f.write('{"t": 0.5, "sp": [[0.0, 0.0, 0.0]]}\n')
    with pytest.raises(ValueError, match=r"support_polygons\.jsonl:3: bad support polygon line"):
        plot_fig7(folder)


def test_stability_zone_of_a_rectangle() -> None:
    """SZ of the 0.4 x 0.2 rectangle at (1, 2): centroid (1.2, 2.1), half sizes 0.14 x 0.07."""
    sp = np.array([[1.0, 2.0], [1.4, 2.0], [1.4, 2.2], [1.0, 2.2]])
    expected = np.array([[1.06, 2.03], [1.34, 2.03], [1.34, 2.17], [1.06, 2.17]])
    for points in (sp, sp[::-1]):  # counter-clockwise and clockwise: the same polygon
        polygon = ConvexPolygon.hull(points)
        np.testing.assert_allclose(polygon.centroid, [1.2, 2.1], atol=1e-12)
        _assert_same_vertices(stability_zone(polygon, 0.7).vertices, expected)
        _assert_same_vertices(stability_zone(polygon, 1.0).vertices, sp)


def test_centroid_is_the_area_centroid() -> None:
    """An extra vertex mid-edge moves the vertex mean but not the area centroid."""
    square = np.array([[0.0, 0.0], [0.5, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    assert square.mean(axis=0)[1] == pytest.approx(0.4)
    np.testing.assert_allclose(ConvexPolygon(square).centroid, [0.5, 0.5], atol=1e-12)
    np.testing.assert_allclose(ConvexPolygon.hull(square).centroid, [0.5, 0.5], atol=1e-12)
    segment = ConvexPolygon.hull(np.array([[0.0, 0.0], [0.2, 0.1]]))  # degenerate: its midpoint
    np.testing.assert_allclose(segment.centroid, [0.1, 0.05])
    _assert_same_vertices(stability_zone(segment, 0.5).vertices, [[0.05, 0.025], [0.15, 0.075]])
    with pytest.raises(ValueError, match="ratio"):
        stability_zone(ConvexPolygon(square), 1.5)


#: A trapezoid given clockwise, bases 0.4 (y = 0) and 0.2 (y = 0.1): its area centroid
#: (0.2, h (b1 + 2 b2) / (3 (b1 + b2))) = (0.2, 0.0444) is not its vertex mean (0.2, 0.05).
TRAPEZOID = [[0.0, 0.0], [0.1, 0.1], [0.3, 0.1], [0.4, 0.0]]
TRAPEZOID_CENTROID = np.array([0.2, 0.1 * (0.4 + 2 * 0.2) / (3 * (0.4 + 0.2))])


@pytest.mark.parametrize(
    ("sp", "ratio", "expected_sp", "expected_sz"),
    [
        (
            TRAPEZOID,
            0.6,
            TRAPEZOID,
            TRAPEZOID_CENTROID + 0.6 * (np.array(TRAPEZOID) - TRAPEZOID_CENTROID),
        ),
        # A line contact (two points, or three collinear): a segment scaled about its midpoint.
        ([[0.0, 0.0], [0.2, 0.1]], 0.5, [[0.0, 0.0], [0.2, 0.1]], [[0.05, 0.025], [0.15, 0.075]]),
        (
            [[0.0, 0.0], [0.1, 0.05], [0.2, 0.1]],
            0.5,
            [[0.0, 0.0], [0.2, 0.1]],
            [[0.05, 0.025], [0.15, 0.075]],
        ),
    ],
    ids=["trapezoid-clockwise", "segment", "collinear"],
)
def test_drawn_sz_is_the_balance_layers_stability_zone(
    tmp_path: Path,
    sp: list[list[float]],
    ratio: float,
    expected_sp: list[list[float]],
    expected_sz: np.ndarray,
) -> None:
    """Fig. 7 (c) draws ``stability_zone(ConvexPolygon.hull(SP), ratio)``, about the centroid."""
    folder = _write_run(tmp_path / "run", rows=500, polygons=((0.0, sp),))
    figures = build_fig7_figures(folder, sz_ratio=ratio)
    try:
        outlines = _drawn_outlines(figures["c"])
    finally:
        for figure in figures.values():
            figure.clear()
    assert set(outlines) == {"sp:0", "sz:0"}
    _assert_same_vertices(outlines["sp:0"], expected_sp)
    _assert_same_vertices(outlines["sz:0"], expected_sz)
    polygon = ConvexPolygon.hull(np.array(sp))  # the balance layer's code path, in its order
    np.testing.assert_allclose(outlines["sp:0"], polygon.vertices, atol=1e-15)
    np.testing.assert_allclose(
        outlines["sz:0"], stability_zone(polygon, ratio).vertices, atol=1e-15
    )


def test_ground_figure_draws_the_scaled_rectangle(run_dir: Path) -> None:
    """Fig. 7 (c) draws each SP (solid) and its 0.7-scaled SZ (dashed), closed."""
    figures = build_fig7_figures(run_dir, pushes=WINDOWS)
    try:
        ground = figures["c"].axes[0]
        lines = {line.get_gid(): line for line in ground.get_lines() if line.get_gid()}
        outlines = _drawn_outlines(figures["c"])
    finally:
        for figure in figures.values():
            figure.clear()
    assert set(lines) == {"sp:0", "sz:0", "sp:1", "sz:1"}
    for k, sp in enumerate((DOUBLE_SP, LEFT_SP)):
        hx = (sp[0][0] - sp[1][0]) / 2
        hy = (sp[0][1] - sp[2][1]) / 2
        cx, cy = (sp[0][0] + sp[1][0]) / 2, (sp[0][1] + sp[2][1]) / 2
        _assert_same_vertices(outlines[f"sz:{k}"], _box(cx, cy, 0.7 * hx, 0.7 * hy))
        _assert_same_vertices(outlines[f"sp:{k}"], sp)
        assert lines[f"sz:{k}"].get_linestyle() == "--"
        assert lines[f"sp:{k}"].get_linestyle() == "-"


@pytest.mark.parametrize("with_phase", [True, False], ids=["phase-column", "no-phase-column"])
def test_one_drawing_per_support_phase(tmp_path: Path, with_phase: bool) -> None:
    """Phases label the SPs; a 10 ms phase joins the next; a 2 mm SP change is the same drawing.

    The 10 ms "touchdown" phase still has the double-support SP: joined to the next phase, it is
    drawn with the single-support SP in effect for most of that phase. Without a ``phase`` column
    the phases are the intervals between SP changes.
    """
    touchdown_end = SWITCH_T + 0.01
    shifted = (np.array(LEFT_SP) + np.array([0.002, 0.0])).tolist()
    polygons = ((0.0, DOUBLE_SP), (touchdown_end, LEFT_SP), (6.0, shifted))
    folder = _write_run(tmp_path / "run", polygons=polygons)
    log = pd.read_csv(folder / "log.csv")
    if with_phase:
        log.loc[(log.t >= SWITCH_T - 1e-9) & (log.t < touchdown_end - 1e-9), "phase"] = "touchdown"
        assert (log.phase == "touchdown").sum() == 10
    else:
        log = log.drop(columns="phase")
    log.to_csv(folder / "log.csv", index=False)
    figures = build_fig7_figures(folder)
    try:
        ground = figures["c"].axes[0]
        labels = {line.get_gid(): line.get_label() for line in ground.get_lines() if line.get_gid()}
        outlines = _drawn_outlines(figures["c"])
    finally:
        for figure in figures.values():
            figure.clear()
    assert set(outlines) == {"sp:0", "sz:0", "sp:1", "sz:1"}
    if with_phase:
        assert labels["sp:0"] == "0.00–5.50 s: double support"
        assert labels["sp:1"] == "5.50–8.00 s: touchdown, swing"
    else:
        assert labels["sp:0"] == "0.00–5.51 s"
        assert labels["sp:1"] == "5.51–8.00 s"
    _assert_same_vertices(outlines["sp:0"], DOUBLE_SP)
    _assert_same_vertices(outlines["sp:1"], LEFT_SP, atol=0.002 + 1e-12)


BALANCE_SCENARIO = """\
robot: exo12
duration: 0.3
stance: {width: 0.22, settle_time: 0.1}
controller: {type: balance, strategy: alpha_split}
pushes:
  - {body: phantom, force: [50.0, 0.0, 0.0], start: 0.05, duration: 0.1}
"""


@pytest.mark.parametrize("balance", [True, False], ids=["balance", "joint-pd"])
def test_wbc_run_draws_fig7(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], balance: bool
) -> None:
    """``wbc run`` draws Fig. 7 of a balance run after the summary (none for a joint-PD run)."""
    text = BALANCE_SCENARIO if balance else BALANCE_SCENARIO.replace("controller:", "# controller:")
    scenario, out = tmp_path / "scenario.yaml", tmp_path / "out"
    scenario.write_text(text, encoding="utf-8")
    assert main(["run", str(scenario), "--out", str(out)]) == 0
    lines = capsys.readouterr().out.splitlines()
    figures = [line for line in lines if line.startswith("figure")]
    assert lines[-1] == f"report        {out / 'report.html'}"  # the report's path comes last
    if not balance:
        assert figures == [] and not list(out.glob("*.png"))
        return
    expected = [out / name for name in FIG7_FILES.values()]
    assert lines[-5:-1] == figures == [f"figure        {path}" for path in expected]
    assert all(path.read_bytes()[:8] == PNG_SIGNATURE for path in expected)


def test_runner_does_not_import_report() -> None:
    """Layering: ``wbc.sim.runner`` imports no ``wbc.report`` module (the CLI draws figures)."""
    code = (
        "import sys, wbc.sim.runner; print([m for m in sys.modules if m.startswith('wbc.report')])"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=False)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == "[]"
