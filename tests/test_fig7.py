"""Tests of :mod:`wbc.report.fig7` on a synthetic run folder (a pushed, ICP-regulated LIP)."""

from __future__ import annotations

import json
from pathlib import Path

import matplotlib.image as mpimg
import numpy as np
import pandas as pd
import pytest

from wbc.report.fig7 import (
    FIG7_FILES,
    build_fig7_figures,
    plot_fig7,
    polygon_centroid,
    stability_zone_vertices,
)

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


def _write_run(folder: Path, balance: bool = True, rows: int | None = None) -> Path:
    """A run folder with log.csv (from the LIP) and two support polygons."""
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
        f.write(json.dumps({"t": 0.0, "sp": DOUBLE_SP}) + "\n")
        f.write(json.dumps({"t": SWITCH_T, "sp": LEFT_SP}) + "\n")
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


def test_stability_zone_of_a_rectangle() -> None:
    """SZ of the 0.4 x 0.2 rectangle at (1, 2): centroid (1.2, 2.1), half sizes 0.14 x 0.07."""
    sp = np.array([[1.0, 2.0], [1.4, 2.0], [1.4, 2.2], [1.0, 2.2]])
    expected = np.array([[1.06, 2.03], [1.34, 2.03], [1.34, 2.17], [1.06, 2.17]])
    np.testing.assert_allclose(polygon_centroid(sp), [1.2, 2.1], atol=1e-12)
    np.testing.assert_allclose(stability_zone_vertices(sp, 0.7), expected, atol=1e-12)
    # Clockwise order: same vertices, same order as given.
    np.testing.assert_allclose(stability_zone_vertices(sp[::-1], 0.7), expected[::-1], atol=1e-12)
    np.testing.assert_allclose(stability_zone_vertices(sp, 1.0), sp, atol=1e-12)


def test_centroid_is_the_area_centroid() -> None:
    """An extra vertex mid-edge moves the vertex mean but not the area centroid."""
    square = np.array([[0.0, 0.0], [0.5, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    assert square.mean(axis=0)[1] == pytest.approx(0.4)
    np.testing.assert_allclose(polygon_centroid(square), [0.5, 0.5], atol=1e-12)
    segment = np.array([[0.0, 0.0], [0.2, 0.1]])  # < 3 vertices: the mean
    np.testing.assert_allclose(polygon_centroid(segment), [0.1, 0.05])
    half = stability_zone_vertices(segment, 0.5)
    np.testing.assert_allclose(half, [[0.05, 0.025], [0.15, 0.075]])
    with pytest.raises(ValueError):
        stability_zone_vertices(square, 1.5)


def test_ground_figure_draws_the_scaled_rectangle(run_dir: Path) -> None:
    """Fig. 7 (c) draws each SP (solid) and its 0.7-scaled SZ (dashed), closed."""
    figures = build_fig7_figures(run_dir, pushes=WINDOWS)
    try:
        ground = figures["c"].axes[0]
        lines = {line.get_gid(): line for line in ground.get_lines() if line.get_gid()}
        assert set(lines) == {"sp:0", "sz:0", "sp:1", "sz:1"}
        for k, sp in enumerate((DOUBLE_SP, LEFT_SP)):
            hx = (sp[0][0] - sp[1][0]) / 2
            hy = (sp[0][1] - sp[2][1]) / 2
            cx, cy = (sp[0][0] + sp[1][0]) / 2, (sp[0][1] + sp[2][1]) / 2
            expected = np.array(_box(cx, cy, 0.7 * hx, 0.7 * hy))
            drawn = np.array(lines[f"sz:{k}"].get_xydata())
            np.testing.assert_allclose(drawn[:-1], expected, atol=1e-12)
            np.testing.assert_allclose(drawn[-1], drawn[0])
            assert lines[f"sz:{k}"].get_linestyle() == "--"
            assert lines[f"sp:{k}"].get_linestyle() == "-"
            np.testing.assert_allclose(np.array(lines[f"sp:{k}"].get_xydata())[:-1], sp)
    finally:
        for figure in figures.values():
            figure.clear()
