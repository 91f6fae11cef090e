"""``wbc run --video`` and ``report.html``: a real short run through the command line.

The video is checked by decoding it (frame count at 30 fps of simulated time, a frame during the
push differs from one at rest), the run's log with and without the video is the same file, and
the report page embeds decodable, non-blank Fig. 7 images and the push outcomes of the paper.
"""

from __future__ import annotations

import base64
import io
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
PRESET = ROOT / "tasks" / "exo12_alpha_split.yaml"
DURATION, PUSH_START, PUSH_DURATION = 1.5, 0.5, 0.15


def _scenario(tmp_path: Path) -> Path:
    """The alpha_split preset, shortened to 1.5 s with one forward push at 0.5 s."""
    data = yaml.safe_load(PRESET.read_text(encoding="utf-8"))
    data["name"] = "video_test"
    data["duration"] = DURATION
    data["stance"]["settle_time"] = 0.3
    data["pushes"] = [
        {
            "body": "phantom",
            "point": [0.0, 0.0, 0.0],
            "force": [80.0, 0.0, 0.0],
            "start": PUSH_START,
            "duration": PUSH_DURATION,
        }
    ]
    path = tmp_path / "short.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    return path


def _run(*args: str) -> subprocess.CompletedProcess[str]:
    env = {k: v for k, v in os.environ.items() if k != "MUJOCO_GL"}  # let wbc choose
    return subprocess.run(
        [sys.executable, "-m", "wbc", "run", *args],
        capture_output=True,
        text=True,
        cwd=ROOT,
        env=env,
        timeout=600,
    )


@pytest.fixture(scope="module")
def runs(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    pytest.importorskip("imageio_ffmpeg", reason="optional dependency imageio-ffmpeg missing")
    tmp = tmp_path_factory.mktemp("video")
    scenario = _scenario(tmp)
    with_video, without = tmp / "with", tmp / "without"
    first = _run(str(scenario), "--out", str(with_video), "--video")
    if first.returncode != 0 and "no headless OpenGL" in first.stderr:
        pytest.skip(f"optional dependency missing: {first.stderr.strip()}")
    assert first.returncode == 0, first.stderr
    second = _run(str(scenario), "--out", str(without))
    assert second.returncode == 0, second.stderr
    assert first.stdout.strip().splitlines()[-1] == f"report        {with_video / 'report.html'}"
    return with_video, without


def test_video_decodes_to_30_frames_per_simulated_second(runs: tuple[Path, Path]) -> None:
    import imageio.v2 as imageio

    frames = [np.asarray(f, float) for f in imageio.get_reader(str(runs[0] / "video.mp4"))]
    assert len(frames) == round(DURATION * 30)
    assert frames[0].shape == (480, 640, 3)
    rest = frames[int(0.3 * 30)]  # before the push
    push = frames[int((PUSH_START + 0.1) * 30)]  # the arrow is drawn, the robot moves
    rest_again = frames[int(0.3 * 30) + 1]
    moved = float(np.abs(push - rest).mean())
    still = float(np.abs(rest_again - rest).mean())
    print(f"mean |frame difference|: push vs rest {moved:.3f}, rest vs rest {still:.3f}")
    assert moved > 5.0 * still + 0.1


def test_video_does_not_change_the_run(runs: tuple[Path, Path]) -> None:
    with_video, without = runs
    a = (with_video / "log.csv").read_bytes()
    b = (without / "log.csv").read_bytes()
    assert len(a) > 1000 and a == b


def test_report_embeds_the_figures_and_push_outcomes(runs: tuple[Path, Path]) -> None:
    import matplotlib.image as mpimg

    page = (runs[1] / "report.html").read_text(encoding="utf-8")
    assert "video/mp4" not in page  # no video asked for: none embedded
    with_video = (runs[0] / "report.html").read_text(encoding="utf-8")
    assert "data:video/mp4;base64," in with_video
    images = re.findall(r'<img alt="([^"]+)" id="[^"]+" src="data:image/png;base64,([^"]+)"', page)
    assert sorted(name for name, _ in images) == [
        "fig7a_x.png",
        "fig7b_y.png",
        "fig7c_ground.png",
        "fig7d_alpha.png",
    ]
    for name, data in images:
        pixels = mpimg.imread(io.BytesIO(base64.b64decode(data)), format="png")
        assert pixels.shape[0] > 100 and pixels.shape[1] > 100, name
        assert float(pixels[..., :3].std()) > 0.05, f"{name} is blank"
    # The push's outcome in the paper's terms. A LIP oracle: 12 N s on 83 kg moves the ICP by
    # J / (m ω0) = 12 / (83 · 3.4) ≈ 4.2 cm forward, inside the stability zone's 0.7 · 12 cm =
    # 8.4 cm (exo12's sole half-length 0.12 m): "inside SZ".
    row = re.search(r"<tr><td>1</td><td>([^<]+)</td><td>([^<]+)</td></tr>", page)
    assert row is not None
    assert "phantom" in row.group(1) and "impulse 12, 0, 0 N s" in row.group(1)
    assert row.group(2) == "inside SZ"
    assert "name: video_test" in page  # the configuration that produced the run


def test_parquet_log_is_the_csv_table(tmp_path: Path) -> None:
    pd = pytest.importorskip("pandas", reason="optional dependency pandas missing")
    pytest.importorskip("pyarrow", reason="optional dependency pyarrow missing")
    out = tmp_path / "run"
    done = _run(str(_scenario(tmp_path)), "--out", str(out), "--log-format", "parquet")
    assert done.returncode == 0, done.stderr
    csv = pd.read_csv(out / "log.csv", keep_default_na=False, na_values=["nan"])
    parquet = pd.read_parquet(out / "log.parquet")
    assert list(parquet.columns) == list(csv.columns) and len(parquet) == len(csv) > 1000
    pd.testing.assert_frame_equal(parquet, csv)
    assert set(parquet["case"]) <= {"inside_sz", "outside_sz", "outside_sp"}


def test_report_screenshot_in_headless_chromium(runs: tuple[Path, Path]) -> None:
    """Where a headless Chromium is installed (playwright and its browser), the page renders
    and each figure's region of a screenshot is not blank."""
    import matplotlib.image as mpimg

    sync_api = pytest.importorskip(
        "playwright.sync_api", reason="optional dependency playwright missing"
    )
    with sync_api.sync_playwright() as playwright:
        try:
            browser = playwright.chromium.launch()
        except Exception as exc:  # playwright raises its own Error when the browser is absent
            pytest.skip(
                f"optional dependency missing: playwright's Chromium ({type(exc).__name__})"
            )
        page = browser.new_page(viewport={"width": 1200, "height": 900})
        page.goto((runs[1] / "report.html").as_uri())
        shots = [element.screenshot() for element in page.query_selector_all("img")]
        browser.close()
    assert len(shots) == 4
    for shot in shots:
        pixels = mpimg.imread(io.BytesIO(shot), format="png")
        assert pixels.shape[0] > 100 and float(pixels[..., :3].std()) > 0.05
