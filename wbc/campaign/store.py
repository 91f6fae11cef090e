"""Results of a campaign, appended as each run ends and read back to resume.

One JSON line per finished run in ``results.jsonl``: ``{"key": sha256, "spec": {...},
"result": {...}}`` (:attr:`wbc.campaign.spec.RunSpec.key`), written and flushed as the run
ends, so a killed campaign loses at most the runs in flight. On restart every line is read
back; a run whose key is there is not run again, and a line whose key no run of the current
configuration has is never used (a changed configuration gets new keys). A last line cut short
by the kill is skipped.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from wbc.campaign.spec import RunSpec

__all__ = ["RESULTS_FILE", "ResultStore"]

RESULTS_FILE = "results.jsonl"


class ResultStore:
    """Finished runs by key, backed by an append-only JSON-lines file."""

    def __init__(self, folder: Path) -> None:
        self.path = folder / RESULTS_FILE
        self.results: dict[str, dict[str, Any]] = {}
        if self.path.exists():
            for line in self.path.read_text(encoding="utf-8").splitlines():
                try:
                    row = json.loads(line)
                except json.JSONDecodeError:
                    continue  # a line cut short by a kill
                self.results[row["key"]] = row["result"]
        self.loaded = len(self.results)

    def get(self, spec: RunSpec) -> dict[str, Any] | None:
        """The result of ``spec`` if it already ran."""
        return self.results.get(spec.key)

    def add(self, spec: RunSpec, result: dict[str, Any]) -> None:
        """Record ``result`` of ``spec``: appended to the file and flushed."""
        key = spec.key
        self.results[key] = result
        row = {
            "key": key,
            "spec": {
                "label": spec.label,
                "condition": spec.condition,
                "direction": spec.direction,
                "theta": spec.theta,
                "impulse": spec.impulse,
            },
            "result": result,
        }
        with self.path.open("a", encoding="utf-8") as out:
            out.write(json.dumps(row, sort_keys=True) + "\n")
            out.flush()
