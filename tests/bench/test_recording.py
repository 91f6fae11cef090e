"""QP recording: a recorded file reloads to the same arrays, and re-solving a recorded problem
with the solver the controller used reproduces the controller's solution to 1e-6.

The runs use exact (active-set) solvers: DAQP on a weighted and a strict-priority ``wbc_qp``
(every level recorded) and quadprog on ``wrench_qp``. The presets' ProxQP is not used here: its
warm-started solutions at eps_abs = 1e-10 are reproduced by a cold re-solve only to ~1e-5 on x
(weakly penalised directions: cost weights 1e-5), which is what the benchmark's cost error
measures instead.
"""

from __future__ import annotations

import itertools
from pathlib import Path

import numpy as np
import pytest
import qpsolvers

from wbc.config.scenario import load_scenario
from wbc.qp.problem import QpProblem
from wbc.qp.recording import PHASES, PROBLEM_KEYS, QpRecorder, load_recording, to_qpsolvers_arrays
from wbc.sim.qp_recording import phase_of, record_scenario

ROOT = Path(__file__).resolve().parents[2]
TICKS = 0.2  # [s] recorded per run


def _record(tmp_path: Path, preset: str, every: int = 1, **controller: object):
    scenario = load_scenario(ROOT / "tasks" / f"{preset}.yaml")
    scenario = scenario.model_copy(update={"duration": TICKS, "pushes": ()})
    config = scenario.controller.model_copy(update=controller)
    path = tmp_path / f"{preset}.npz"
    run = record_scenario(scenario, tmp_path / "run", path, every=every, controller_config=config)
    return run, path


@pytest.mark.parametrize(
    ("preset", "controller"),
    [
        ("exo12_wbc_qp", {"solver": "daqp"}),
        ("exo12_wbc_qp", {"solver": "daqp", "priority": "strict"}),
        ("exo12_wrench_qp", {"solver": "quadprog"}),
    ],
)
def test_recording_reloads_and_resolves(tmp_path: Path, preset: str, controller: dict) -> None:
    recorder_seen: list[QpRecorder] = []
    run, path = _record(tmp_path, preset, **controller)
    assert not recorder_seen
    records = load_recording(path)
    ticks = round(TICKS / 0.001)
    assert run.problems == len(records)
    strict = controller.get("priority") == "strict"
    if strict:
        assert len(records) > ticks  # one QP per level
        assert {r.level for r in records} >= {0, 1}
    else:
        assert len(records) == ticks and {r.level for r in records} == {-1}
    assert [r.context.tick for r in records] == sorted(r.context.tick for r in records)
    assert all(r.robot == "exo12" and r.solver == controller["solver"] for r in records)
    assert all(r.context.phase in PHASES for r in records)
    # Reload: saving what was loaded and loading it again gives the same arrays, bit for bit.
    again = load_recording(QpRecorder.save(_holder(records), tmp_path / "again.npz"))
    for a, b in zip(records, again, strict=True):
        for key in PROBLEM_KEYS:
            np.testing.assert_array_equal(a.arrays[key], b.arrays[key])
        np.testing.assert_array_equal(a.x, b.x)
    # No infinity in the stored arrays (dropped sides, bounds as rows when some are free).
    for r in records:
        for key in PROBLEM_KEYS:
            assert np.isfinite(r.arrays[key]).all(), key
    # Re-solve with the controller's solver: its solution to 1e-6.
    found = [r for r in records if r.found]
    assert len(found) == len(records)
    for r in found[:: max(1, len(found) // 25)]:
        qp = qpsolvers.Problem(*(r.qpsolvers_arguments()[k] for k in PROBLEM_KEYS))
        x = qpsolvers.solve_problem(qp, r.solver).x
        assert x is not None
        np.testing.assert_allclose(x, r.x, rtol=0.0, atol=1e-6)
    # The warm start is the previous tick's accepted solution of the same workspace.
    single = [r for r in records if r.level == (0 if strict else -1)]
    for prev, r in itertools.pairwise(single):
        if prev.stream == r.stream:
            np.testing.assert_array_equal(r.x_prev, prev.x)


class _holder:
    def __init__(self, records) -> None:
        self.records = records


def test_every_keeps_multiples_and_previous_solutions(tmp_path: Path) -> None:
    _run, path = _record(tmp_path, "exo12_wbc_qp", every=50, solver="daqp")
    records = load_recording(path)
    assert [r.context.tick for r in records] == [0, 50, 100, 150]
    assert all(np.isfinite(r.x_prev).all() for r in records[1:])


def test_conversion_two_sided_rows_zero_rows_and_bounds() -> None:
    p = QpProblem.zeros(3, 2, 3)
    p.H[:] = np.eye(3)
    p.A[0] = [1.0, 0.0, 0.0]
    p.b[0] = 2.0  # row 1 of A stays zero with b = 0: a relaxed row, dropped
    p.C[0], p.l[0], p.u[0] = [0, 1, 0], -1.0, 1.0  # two-sided: two G rows
    p.C[1], p.u[1] = [0, 0, 1], 4.0  # upper side only
    p.ub[2] = 3.0  # one finite bound among free ones: a G row
    a = to_qpsolvers_arrays(p)
    assert a["A"].shape == (1, 3) and a["b"].tolist() == [2.0]
    np.testing.assert_array_equal(a["G"], [[0, 1, 0], [0, 0, 1], [0, -1, 0], [0, 0, 1]])
    np.testing.assert_array_equal(a["h"], [1.0, 4.0, 1.0, 3.0])
    assert a["lb"].shape == (0,) and a["ub"].shape == (0,)
    p.lb[:], p.ub[:] = -5.0, 5.0
    a = to_qpsolvers_arrays(p)
    np.testing.assert_array_equal(a["ub"], [5.0, 5.0, 5.0])
    assert a["G"].shape == (3, 3)
    p.b[1] = 1.0  # a zero row that cannot hold is kept: the infeasibility stays
    assert to_qpsolvers_arrays(p)["A"].shape == (2, 3)


@pytest.mark.parametrize(
    ("case", "contact", "push", "phase"),
    [
        ("inside_sz", "double_support", False, "quiet_stance"),
        ("inside_sz", "double_support", True, "push"),
        ("outside_sz", "double_support", False, "correction"),
        ("outside_sp", "double_support", False, "correction"),
        ("outside_sp", "weight_shift", True, "weight_shift"),
        ("inside_sz", "swing", False, "swing"),
        ("inside_sz", "landing", False, "landing"),
    ],
)
def test_phase_labels(case: str, contact: str, push: bool, phase: str) -> None:
    assert phase_of(case, contact, push) == phase


def test_record_qps_cli_bad_path_is_one_line(tmp_path: Path, capsys) -> None:
    from wbc.cli import main

    (tmp_path / "file").write_text("x")
    status = main(
        [
            "run",
            str(ROOT / "tasks" / "stand_push.yaml"),
            "--out",
            str(tmp_path / "o"),
            "--record-qps",
            str(tmp_path / "file" / "x.npz"),
        ]
    )
    err = capsys.readouterr().err
    assert status != 0 and err.startswith("wbc: error:") and len(err.strip().splitlines()) == 1
