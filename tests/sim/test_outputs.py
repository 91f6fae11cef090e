"""Output folders that lose nothing: ``wbc run --out``, ``--overwrite``, default folders, names.

Every check compares the files on disk (bytes and modification times) before and after; the
errors must be one line, exit status 2, and come before the robot is loaded (the tests that
check this make loading fail loudly, so a late check would show as another error).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from wbc.cli import main
from wbc.config.scenario import load_scenario
from wbc.sim.outputs import MANIFEST, OutputFolder, OutputFolderError, safe_name

ROOT = Path(__file__).resolve().parents[2]

SCENARIO = """\
robot: exo12
duration: 0.05
stance: {width: 0.22, settle_time: 0.02}
pushes:
  - {body: phantom, force: [50.0, 0.0, 0.0], start: 0.01, duration: 0.02}
"""

BALANCE = """\
robot: exo12
duration: 0.05
stance: {width: 0.22, settle_time: 0.02}
controller: {type: balance, strategy: alpha_split}
"""


def _scenario(tmp_path: Path, text: str = SCENARIO, name: str = "scenario.yaml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def _snapshot(folder: Path) -> dict[str, tuple[bytes, int]]:
    """Every file below ``folder``: its bytes and its modification time [ns]."""
    return {
        str(p.relative_to(folder)): (p.read_bytes(), p.stat().st_mtime_ns)
        for p in sorted(folder.rglob("*"))
        if p.is_file()
    }


def _one_line_error(capsys: pytest.CaptureFixture[str]) -> str:
    captured = capsys.readouterr()
    err = captured.err.strip()
    assert len(err.splitlines()) == 1, err
    assert err.startswith("wbc: error: ")
    assert "Traceback" not in err
    return err


@pytest.fixture
def no_robot_loading(monkeypatch: pytest.MonkeyPatch) -> None:
    """Loading a robot raises: an --out problem must be reported before it."""

    def refuse(*args: object, **kwargs: object) -> None:
        raise AssertionError("the robot was loaded before the output folder was checked")

    monkeypatch.setattr("wbc.sim.runner.load_robot", refuse)


def test_second_run_into_the_same_out_is_refused_and_the_first_run_is_intact(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The issue's check: run twice into one --out; the first run's files are untouched."""
    path = _scenario(tmp_path)
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out)]) == 0
    capsys.readouterr()
    first = _snapshot(out)
    assert {"log.csv", "support_polygons.jsonl", "report.html", MANIFEST} <= set(first)
    assert main(["run", str(path), "--out", str(out)]) == 2
    err = _one_line_error(capsys)
    assert f"--out {out}: the folder holds {len(first)} file(s)" in err and "--overwrite" in err
    assert _snapshot(out) == first


def test_user_files_are_refused_even_with_overwrite(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], no_robot_loading: None
) -> None:
    out = tmp_path / "data"
    out.mkdir()
    (out / "log.csv").write_text("precious,data\n1,2\n")
    (out / "notes.txt").write_text("mine")
    before = _snapshot(out)
    path = _scenario(tmp_path)
    assert main(["run", str(path), "--out", str(out)]) == 2
    assert "a run never replaces files" in _one_line_error(capsys)
    assert main(["run", str(path), "--out", str(out), "--overwrite"]) == 2
    err = _one_line_error(capsys)
    assert f"not the folder of a wbc run (no {MANIFEST})" in err
    assert _snapshot(out) == before


def test_overwrite_replaces_only_the_listed_files_and_removes_stale_ones(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A balance run draws Fig. 7; a joint-PD run into the same folder with --overwrite removes
    the old figures (listed in the old manifest), keeps the user's file and lists its own."""
    out = tmp_path / "out"
    assert main(["run", str(_scenario(tmp_path, BALANCE, "b.yaml")), "--out", str(out)]) == 0
    capsys.readouterr()
    old_manifest = json.loads((out / MANIFEST).read_text())
    assert old_manifest["status"] == "finished"  # figures drawn after the run, listed too
    old = old_manifest["files"]
    assert "fig7a_x.png" in old and "log.csv" in old
    (out / "my_notes.txt").write_text("keep me")
    os.utime(out / "my_notes.txt", ns=(1, 1))
    notes = _snapshot(out)["my_notes.txt"]
    old_log = (out / "log.csv").read_bytes()
    assert main(["run", str(_scenario(tmp_path)), "--out", str(out), "--overwrite"]) == 0
    capsys.readouterr()
    after = _snapshot(out)
    assert after["my_notes.txt"] == notes
    assert not any(name.startswith("fig7") for name in after)  # stale figures removed
    assert after["log.csv"][0] != old_log  # the new run's log (joint PD: no icp column)
    assert b"icp_x" not in after["log.csv"][0]
    manifest = json.loads((out / MANIFEST).read_text())
    assert manifest["files"] == ["settle.csv", "log.csv", "support_polygons.jsonl", "report.html"]
    assert manifest["status"] == "finished"
    assert set(after) == {
        "settle.csv",
        "log.csv",
        "support_polygons.jsonl",
        "report.html",
        MANIFEST,
        "my_notes.txt",
    }


def test_overwrite_refuses_a_file_the_manifest_does_not_list(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], no_robot_loading: None
) -> None:
    out = tmp_path / "out"
    out.mkdir()
    (out / MANIFEST).write_text(json.dumps({"kind": "wbc run manifest", "files": ["log.csv"]}))
    (out / "log.csv").write_text("old run\n")
    (out / "fig7a_x.png").write_text("not from that run")
    before = _snapshot(out)
    assert main(["run", str(_scenario(tmp_path)), "--out", str(out), "--overwrite"]) == 2
    err = _one_line_error(capsys)
    assert "fig7a_x.png was not written by the wbc run there" in err
    assert _snapshot(out) == before


@pytest.mark.parametrize(
    "manifest",
    [
        "not json",
        json.dumps({"files": ["log.csv"]}),  # not our kind
        json.dumps({"kind": "wbc run manifest", "files": ["../../etc/passwd"]}),
        json.dumps({"kind": "wbc run manifest", "files": "log.csv"}),
    ],
    ids=["not-json", "no-kind", "path-outside", "files-not-a-list"],
)
def test_overwrite_refuses_a_forged_manifest(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], no_robot_loading: None, manifest: str
) -> None:
    out = tmp_path / "out"
    out.mkdir()
    (out / MANIFEST).write_text(manifest)
    (out / "log.csv").write_text("x\n")
    before = _snapshot(out)
    assert main(["run", str(_scenario(tmp_path)), "--out", str(out), "--overwrite"]) == 2
    assert f"{MANIFEST} is not a wbc run manifest" in _one_line_error(capsys)
    assert _snapshot(out) == before


def test_out_problems_are_one_line_before_the_robot_is_loaded(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], no_robot_loading: None
) -> None:
    path = _scenario(tmp_path)
    a_file = tmp_path / "a_file"
    a_file.write_text("x")
    cases = {
        str(a_file): "is a file",
        str(a_file / "sub" / "dir"): f"is inside a file ({a_file} is a file)",
        "/proc/wbc-cannot-create-here": "cannot be created",
        str(tmp_path / ("n" * 300)): "cannot be created",
    }
    for out, expected in cases.items():
        assert main(["run", str(path), "--out", out]) == 2, out
        err = _one_line_error(capsys)
        assert err.startswith(f"wbc: error: --out {out}: "), err
        assert expected in err, err
    assert a_file.read_text() == "x"


def test_not_writable_folder_is_reported(tmp_path: Path) -> None:
    """/proc/self is a folder nobody may create files in (even root)."""
    with pytest.raises(OutputFolderError, match=r"--out /proc/self: the folder holds"):
        OutputFolder.claim("/proc/self")
    empty = Path("/sys/kernel/mm")  # sysfs folders take no new files either
    if empty.is_dir():
        with pytest.raises(OutputFolderError, match=r"holds|not writable"):
            OutputFolder.claim(empty)
    with pytest.raises(OutputFolderError, match="cannot be used: embedded null byte"):
        OutputFolder.claim(tmp_path / "a\0b")


def test_a_failed_run_removes_only_the_folders_it_created(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A config error found while loading (a push on a body the robot lacks) leaves no folder."""
    path = _scenario(tmp_path, SCENARIO.replace("body: phantom", "body: backpack"))
    out = tmp_path / "new" / "deeper" / "out"
    assert main(["run", str(path), "--out", str(out)]) == 2
    assert "pushes[0].body" in _one_line_error(capsys)
    assert not (tmp_path / "new").exists()
    existing = tmp_path / "empty"
    existing.mkdir()
    assert main(["run", str(path), "--out", str(existing)]) == 2
    capsys.readouterr()
    assert existing.is_dir() and not any(existing.iterdir())


@pytest.mark.parametrize(
    ("name", "expected"),
    [
        ("../../x", "x"),
        ("/etc/passwd", "etc_passwd"),
        ("a b\tc\x1b[31m", "a_b_c_31m"),
        ("..", "scenario"),
        ("-rf", "rf"),
        ("Ωmega", "mega"),
        ("n" * 300, "n" * 64),
    ],
)
def test_safe_name(name: str, expected: str) -> None:
    assert safe_name(name) == expected


def test_default_folders_never_collide_and_stay_under_runs(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    folders = [OutputFolder.fresh("../../x") for _ in range(3)]
    paths = [f.path for f in folders]
    assert len(set(paths)) == 3
    for p in paths:
        assert p.resolve().parent == (tmp_path / "runs").resolve()
        assert p.name.startswith("x-")
    long = OutputFolder.fresh("y" * 300).path
    assert len(long.name) < 100
    (tmp_path / "file_root").write_text("")
    with pytest.raises(OutputFolderError, match="output folder file_root: is a file"):
        OutputFolder.fresh("z", root="file_root")


def test_scenario_name_with_path_and_300_chars_runs_under_runs(tmp_path: Path) -> None:
    """The issue's names: ``../../x`` and a 300-character name, through ``wbc run``."""
    for name in ("../../x", "/tmp/abs", "q" * 300):
        text = f"name: {json.dumps(name)}\n" + SCENARIO
        path = _scenario(tmp_path, text)
        proc = subprocess.run(
            [sys.executable, "-m", "wbc", "run", str(path)],
            cwd=tmp_path,
            env={**os.environ, "PYTHONPATH": str(ROOT)},  # this checkout's wbc, from any cwd
            capture_output=True,
            text=True,
            check=False,
        )
        assert proc.returncode == 0, proc.stderr
        assert "Traceback" not in proc.stderr
    runs = tmp_path / "runs"
    made = sorted(p.name for p in runs.iterdir())
    assert len(made) == 3
    assert all((runs / name / "log.csv").is_file() for name in made)
    assert not (tmp_path.parent / "x").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["runs", "scenario.yaml"]
    assert load_scenario(path).name == "q" * 300  # the name itself is kept in the summary


def test_overwrite_without_out_is_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], no_robot_loading: None
) -> None:
    assert main(["run", str(_scenario(tmp_path)), "--overwrite"]) == 2
    assert "--overwrite: only with --out DIR" in _one_line_error(capsys)
