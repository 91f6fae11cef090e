"""Dependencies point down (DESIGN.md §3): the ``[tool.importlinter]`` contracts hold.

``lint-imports`` (import-linter, from the same interpreter's scripts folder) checks every
contract of ``pyproject.toml`` over the import graph of ``wbc``: direct, indirect and
function-level imports. A broken contract fails this test with the linter's report, which names
each offending import chain and its line. Every declared contract must be reported kept, so a
contract the linter skipped would not pass unnoticed.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import sysconfig
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PYPROJECT = ROOT / "pyproject.toml"


def _lint_imports() -> Path:
    """The ``lint-imports`` script installed beside this interpreter."""
    name = "lint-imports.exe" if os.name == "nt" else "lint-imports"
    for folder in (sysconfig.get_path("scripts"), str(Path(sys.executable).parent)):
        script = Path(folder) / name
        if script.is_file():
            return script
    raise FileNotFoundError(
        f"{name} not found beside {sys.executable}: install the test extra "
        "(python3 -m pip install -e '.[test]', which includes import-linter)"
    )


def test_import_contracts_are_kept() -> None:
    contracts = tomllib.loads(PYPROJECT.read_text(encoding="utf-8"))["tool"]["importlinter"][
        "contracts"
    ]
    env = {
        **os.environ,
        "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]),
    }
    done = subprocess.run(
        [str(_lint_imports()), "--no-cache", "--no-logo", str(PYPROJECT)],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    report = done.stdout + done.stderr
    assert done.returncode == 0, f"import contracts broken:\n{report}"
    summary = re.search(r"Contracts: (\d+) kept, (\d+) broken", report)
    assert summary is not None, report
    assert (int(summary[1]), int(summary[2])) == (len(contracts), 0), report
