"""The bad-input corpus: every file in ``tests/bad_inputs/`` through the real ``wbc validate``.

Each file's first line, ``# expect: LINE``, is the exact line ``wbc validate FILE`` must print
on stderr (``{file}`` stands for the path given, ``{installed_solvers}`` for the solvers
qpsolvers finds here): exit status 2, that one line, nothing on stdout, no traceback. The files
cover the YAML reader (alias and merge bombs, deep nesting, control characters, YAML 1.1
base-60 and octal numbers, unsafe tags, duplicate keys), the schema (unknown keys, wrong types,
NaN and inf), the bounds that keep every loop finite (zero ticks, long periods, substeps,
durations, n_facets, f_min, μ) and what needs the robot model (bodies, frames, overlapping
feet, unreachable stances).
"""

from __future__ import annotations

import time
from pathlib import Path

import pytest

from wbc.cli import main
from wbc.qp.solve import installed_solvers

CORPUS = Path(__file__).resolve().parent / "bad_inputs"
FILES = sorted(CORPUS.glob("*.yaml"))
GOOD = Path(__file__).resolve().parents[1] / "tasks" / "stand_push.yaml"
_HEADER = b"# expect: "


def expected_line(path: Path) -> str:
    """The line ``path`` declares in its header, placeholders filled in."""
    first = path.read_bytes().split(b"\n", 1)[0]
    assert first.startswith(_HEADER), f"{path.name}: no '# expect: ' header on line 1"
    text = first[len(_HEADER) :].decode("utf-8")
    return text.replace("{installed_solvers}", ", ".join(installed_solvers())).replace(
        "{file}", str(path)
    )


def test_corpus_is_large_enough() -> None:
    assert len(FILES) >= 60
    assert sorted(CORPUS.iterdir()) == FILES  # nothing else in the folder: every file is run


@pytest.mark.parametrize("path", FILES, ids=[path.stem for path in FILES])
def test_bad_input_gives_its_one_line(path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    expected = expected_line(path)
    status = main(["validate", str(path)])
    captured = capsys.readouterr()
    assert status == 2
    assert captured.out == ""
    assert "Traceback" not in captured.err
    assert captured.err == expected + "\n"


def test_validate_reports_every_file_given(capsys: pytest.CaptureFixture[str]) -> None:
    """``wbc validate a b c`` checks them all, in order, each on its own line; exit 2."""
    chosen = [FILES[0], GOOD, FILES[len(FILES) // 2], FILES[-1], GOOD]
    assert main(["validate", *map(str, chosen)]) == 2
    captured = capsys.readouterr()
    assert captured.err.splitlines() == [expected_line(p) for p in chosen if p != GOOD]
    assert [line.split(": ok ")[0] for line in captured.out.splitlines()] == [str(GOOD)] * 2


def test_validate_of_good_files_only_exits_0(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["validate", str(GOOD), str(GOOD)]) == 0
    assert capsys.readouterr().err == ""


@pytest.mark.parametrize("name", ["alias_bomb", "merge_key_bomb", "nesting_1000_flow"])
def test_hostile_yaml_fails_fast(name: str, capsys: pytest.CaptureFixture[str]) -> None:
    """The issue's check: an alias bomb and 1,000 nested brackets give their one-line error in
    under a second (plain PyYAML never finishes the merge-key bomb; the line-tracking loader
    used to hang on the alias bomb and overflow Python's stack on the nesting)."""
    path = CORPUS / f"{name}.yaml"
    start = time.perf_counter()
    status = main(["validate", str(path)])
    elapsed = time.perf_counter() - start
    assert status == 2
    assert capsys.readouterr().err == expected_line(path) + "\n"
    assert elapsed < 1.0
