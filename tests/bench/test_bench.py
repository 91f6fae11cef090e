"""The benchmark's engine on a tiny test set (20 recorded QPs, 2 base solvers): its success
rates against a hand count of independently computed residuals; a QP made infeasible on purpose
fails for every installed solver at every setting; the report and the qpbenchmark export (these
two need the optional qpbenchmark, ``wbc[solvers]``); the CLI's one-line errors."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import qpsolvers
from calibration import with_default_com_weight

from wbc.bench.checks import kkt_residuals
from wbc.bench.engine import BenchResult, run_benchmark, solve_one
from wbc.bench.problems import BenchProblem, load_problems
from wbc.bench.settings import BenchSetting
from wbc.bench.summary import best_costs, success_rates
from wbc.config.scenario import load_scenario
from wbc.config.strategies import WbcQpConfig
from wbc.sim.qp_recording import record_scenario

ROOT = Path(__file__).resolve().parents[2]
SOLVERS = ("daqp", "osqp")
# A tight check of OSQP's loose solve: some pass, some fail (a count that can be wrong).
SETTINGS = (
    BenchSetting(
        "tight", 1e-6, 1e-6, 1e-6, solver_kwargs={"osqp": {"eps_abs": 1e-5, "eps_rel": 0.0}}
    ),
    BenchSetting("loose", 1e-3, 1e-3, 1e-3, solver_kwargs={"osqp": {"eps_abs": 1e-3}}),
)


@pytest.fixture(scope="module")
def tiny(tmp_path_factory: pytest.TempPathFactory) -> list[BenchProblem]:
    """10 wbc_qp and 10 wrench_qp QPs from 0.2 s of exo12 (every 20th tick)."""
    tmp = tmp_path_factory.mktemp("tiny")
    paths = []
    for preset in ("exo12_wbc_qp", "exo12_wrench_qp"):
        scenario = load_scenario(ROOT / "tasks" / f"{preset}.yaml")
        scenario = scenario.model_copy(update={"duration": 0.2, "pushes": ()})
        config = scenario.controller.model_copy(update={"solver": "daqp"})
        if isinstance(config, WbcQpConfig):  # the default COM weight, as the set was sized:
            config = with_default_com_weight(config)  # with 1000 OSQP tight solved 0 of 20
        path = tmp / f"{preset}.npz"
        record_scenario(scenario, tmp / preset, path, every=20, controller_config=config)
        paths.append(path)
    problems = load_problems(paths)
    assert len(problems) == 20 and len({p.name for p in problems}) == 20
    return problems


def _hand_count(problem: BenchProblem, solver: str, setting: BenchSetting) -> bool:
    """Solve again and judge with qpsolvers' own residuals (an independent computation)."""
    qp = problem.qp()
    sol = qpsolvers.solve_problem(qp, solver, **setting.kwargs(solver))
    if not sol.found:
        return False
    r = (sol.primal_residual(), sol.dual_residual(), sol.duality_gap())
    return r[0] < setting.primal and r[1] < setting.dual and r[2] < setting.gap


def test_tiny_set_success_rates_match_a_hand_count(tiny: list[BenchProblem]) -> None:
    results = run_benchmark(tiny, SOLVERS, SETTINGS, starts=("cold",), jobs=1)
    assert len(results) == 20 * 2 * 2
    rates = success_rates(results)
    counted = {}
    for solver in SOLVERS:
        for setting in SETTINGS:
            ok = sum(_hand_count(p, solver, setting) for p in tiny)
            counted[(solver, setting.name, "cold")] = 100.0 * ok / len(tiny)
    assert rates == counted
    assert rates[("daqp", "tight", "cold")] == 100.0
    assert 0.0 < rates[("osqp", "tight", "cold")] < 100.0  # the count is not trivial
    # The residuals the engine re-checked are qpsolvers' to rounding.
    by_name = {p.name: p for p in tiny}
    for r in results[:8]:
        sol = qpsolvers.solve_problem(by_name[r.problem].qp(), r.solver, **_kw(r))
        assert math.isclose(r.primal_residual, sol.primal_residual(), rel_tol=1e-6, abs_tol=1e-9)
        assert math.isclose(r.dual_residual, sol.dual_residual(), rel_tol=1e-6, abs_tol=1e-9)
    # The best cost is the exact solver's, and its error against itself is 0.
    best = best_costs(results)
    for r in results:
        if r.solver == "daqp" and r.settings == "tight":
            assert r.objective == pytest.approx(best[r.problem], rel=1e-9, abs=1e-9)


def _kw(r: BenchResult) -> dict:
    return next(s for s in SETTINGS if s.name == r.settings).kwargs(r.solver)


def test_warm_start_is_the_previous_solution(tiny: list[BenchProblem]) -> None:
    warm = [p for p in tiny if p.x0 is not None]
    assert len(warm) >= 18  # all but each recording's first tick
    r = solve_one(warm[3], "daqp", SETTINGS[0], "warm")
    assert r.warm_started and r.success
    cold = solve_one(warm[3], "daqp", SETTINGS[0], "cold")
    assert not cold.warm_started


def _infeasible() -> BenchProblem:
    """x0 >= 10 and x0 <= -10 (every x violates a row by >= 10), plus 1 = x1 = -1 twice."""
    n = 3
    arrays = {
        "P": np.eye(n),
        "q": np.ones(n),
        "G": np.array([[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]]),
        "h": np.array([-10.0, -10.0]),
        "A": np.array([[0.0, 1.0, 0.0], [0.0, 1.0, 0.0]]),
        "b": np.array([12.0, -12.0]),
        "lb": np.full(n, -100.0),
        "ub": np.full(n, 100.0),
    }
    return BenchProblem(
        "infeasible",
        arrays,
        np.zeros(n),
        "test",
        "none",
        "none",
        "push",
        0,
        0.0,
        -1,
        "",
        np.zeros(n),
    )


@pytest.mark.parametrize("solver", qpsolvers.available_solvers)
def test_an_infeasible_problem_fails_for_every_solver(solver: str) -> None:
    problem = _infeasible()
    # qpbenchmark's three tolerances, the loosest 1.0, and one looser still.
    settings = [
        BenchSetting("default", 1.0, 1.0, 1.0),
        BenchSetting("low_accuracy", 1e-3, 1e-3, 1e-3),
        BenchSetting("high_accuracy", 1e-9, 1e-9, 1e-9),
        BenchSetting("lenient", 5.0, 1e6, 1e6),
    ]
    results = run_benchmark([problem], [solver], settings, jobs=1)
    assert len(results) == 8
    for r in results:
        assert not r.success, r
        assert r.primal_residual >= 10.0 or not r.found
    assert set(success_rates(results).values()) == {0.0}


def test_kkt_residuals_on_a_closed_form_qp() -> None:
    """min 1/2 |x|^2 - x0 s.t. x0 <= 0.5: x = (0.5, 0), z = 0.5, gap = |x'x - x0 + 0.5 z|."""
    arrays = {
        "P": np.eye(2), "q": np.array([-1.0, 0.0]), "G": np.array([[1.0, 0.0]]),
        "h": np.array([0.5]), "A": np.zeros((0, 2)), "b": np.zeros(0),
        "lb": np.zeros(0), "ub": np.zeros(0),
    }  # fmt: skip
    r = kkt_residuals(arrays, np.array([0.5, 0.0]), None, np.array([0.5]), None)
    assert (r.primal, r.dual, r.gap) == (0.0, 0.0, 0.0)
    r = kkt_residuals(arrays, np.array([0.6, 0.0]), None, np.array([0.5]), None)
    assert r.primal == pytest.approx(0.1) and r.dual == pytest.approx(0.1)
    assert kkt_residuals(arrays, np.array([0.5, 0.0])).dual == math.inf  # no multiplier


def test_report_and_qpbenchmark_export(tiny: list[BenchProblem], tmp_path: Path) -> None:
    pytest.importorskip("qpbenchmark", reason="needs the optional qpbenchmark (wbc[solvers])")
    from qpbenchmark.benchmark import load_test_set

    from wbc.bench.export import export_test_set
    from wbc.bench.report import write_report
    from wbc.bench.settings import qpbenchmark_settings

    settings = qpbenchmark_settings()
    assert [s.name for s in settings] == ["default", "low_accuracy", "high_accuracy"]
    assert settings[2].solver_kwargs["daqp"]["primal_tol"] == 1e-9
    results = run_benchmark(tiny[:6], SOLVERS, settings, jobs=1)
    md = write_report(
        results, tiny[:6], tmp_path, solvers=SOLVERS,
        time_limits={s.name: s.runtime for s in settings}, description="tiny", wall_time=1.0,
    )  # fmt: skip
    text = md.read_text()
    headings = ("## Solvers", "## Results by settings", "### Warm default settings")
    headings += ("## Results by metric", "## CPU info", "## wbc: failures by phase")
    for heading in headings:
        assert heading in text
    assert (tmp_path / "time_distribution.png").stat().st_size > 0
    assert (tmp_path / "time_per_tick.png").stat().st_size > 0
    rows = (tmp_path / "results.csv").read_text().splitlines()
    assert len(rows) == 1 + len(results)
    source = export_test_set(tiny, tmp_path / "export")
    test_set = load_test_set(str(source))
    loaded = {p.name: p for p in test_set}
    assert set(loaded) == {p.name for p in tiny}
    for p in tiny:
        q = loaded[p.name]
        np.testing.assert_array_equal(q.P, p.arrays["P"])
        np.testing.assert_array_equal(q.h, p.arrays["h"])
        if p.arrays["A"].shape[0] == 0:
            assert q.A is None


def test_bench_cli_refuses_a_non_empty_out(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    from wbc.cli import main

    (tmp_path / "old.txt").write_text("keep me")
    assert main(["bench", "--quick", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("wbc: error: --out") and len(err.strip().splitlines()) == 1
    assert (tmp_path / "old.txt").read_text() == "keep me"
    assert main(["bench", str(tmp_path / "missing.npz"), "--out", str(tmp_path / "n")]) == 2
    assert "no such recording" in capsys.readouterr().err
