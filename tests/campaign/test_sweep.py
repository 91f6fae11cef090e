"""The sweep search: its grid, its stop rule, its answer, and the stand–fall–stand it reveals;
on MuJoCo, its answer against bisection's on the same pushes."""

from __future__ import annotations

from pathlib import Path

import pytest

from wbc.campaign.bisection import Chain
from wbc.campaign.compare import run_campaign
from wbc.campaign.engine import process_pool
from wbc.campaign.sweep import Sweep, stood_after_a_fall
from wbc.config.campaign import load_campaign


def _drive(search: Sweep | Chain, stands: object) -> list[float]:
    """Run ``search`` against the outcome function ``stands(J)``; the impulses probed."""
    seen = []
    while (impulse := search.next_impulse()) is not None:
        seen.append(impulse)
        search.record(impulse, bool(stands(impulse)))  # type: ignore[operator]
    return seen


def test_grid_runs_in_order_and_stops_after_the_falls_in_a_row() -> None:
    sweep = Sweep(step=2.0, upper=20.0, falls=2)
    assert sweep.grid == [2.0 * i for i in range(1, 11)]
    seen = _drive(sweep, lambda j: j < 9.0)
    assert seen == [2.0, 4.0, 6.0, 8.0, 10.0, 12.0]  # two falls in a row end it
    assert sweep.result == 8.0
    assert stood_after_a_fall(sweep.probes) == []


def test_stand_fall_stand_is_reported_and_the_result_is_below_the_first_fall() -> None:
    sweep = Sweep(step=1.0, upper=8.0, falls=3)
    fell = {4.0, 6.0}  # 5 stands between two falls; from 7 on everything falls
    seen = _drive(sweep, lambda j: j not in fell and j < 7.0)
    assert seen == [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0]
    assert sweep.result == 3.0
    assert stood_after_a_fall(sweep.probes) == [5.0]


def test_remaining_estimate_counts_down_to_zero() -> None:
    sweep = Sweep(step=1.0, upper=5.0, falls=1)
    assert sweep.remaining_estimate() == 5
    sweep.record(1.0, True)
    assert sweep.remaining_estimate() == 4
    sweep.record(2.0, False)
    assert sweep.remaining_estimate() == 0 and sweep.next_impulse() is None


@pytest.mark.parametrize(("step", "upper", "falls"), [(0.0, 1.0, 1), (2.0, 1.0, 1), (1, 2, 0)])
def test_a_sweep_without_an_impulse_is_refused(step: float, upper: float, falls: int) -> None:
    with pytest.raises(ValueError, match="a sweep needs"):
        Sweep(step, upper, falls)


def test_bisection_never_sees_stand_fall_stand_on_a_monotonic_outcome() -> None:
    chain = Chain(upper=30.0, tolerance=0.05, max_runs=12)
    _drive(chain, lambda j: j < 13.7)
    assert stood_after_a_fall(chain.probes) == []
    assert 13.7 * 0.95 <= chain.result < 13.7


def test_mujoco_sweep_agrees_with_bisection_within_one_step(tmp_path: Path) -> None:
    """alpha_split (deterministic), forward and backward: the sweep's answer J_s and the
    bisection's J_b on the same physics satisfy J_s <= J_b < J_s + step where survival is
    monotonic (the sweep's next impulse fell; bisection found the threshold between)."""
    root = Path(__file__).resolve().parents[2]
    text = f"""\
name: sweep_check
robot: exo12
presets: {root / "tasks"}
strategies:
  - {{strategy: alpha_split}}
directions: 2
recovery: 1.0
search: SEARCH
sweep: {{step: 0.1, upper: 1.0, falls: 2}}
bisection: {{tolerance: 0.1, upper: 0.6, max_runs: 8}}
"""
    found = {}
    for search in ("sweep", "bisection"):
        path = tmp_path / f"{search}.yaml"
        path.write_text(text.replace("SEARCH", search))
        campaign = load_campaign(path)
        with process_pool(2) as pool:
            found[search] = run_campaign(campaign, tmp_path / search, pool)
    sweep, bisection = found["sweep"], found["bisection"]
    key = ("alpha_split", "nominal")
    lip = sweep.lip[key]
    checked = 0
    for k in range(2):
        probes = [(s.impulse, bool(r["stood"])) for s, r in sweep.runs if s.direction == k]
        step = 0.1 * lip[k]
        j_s, j_b = sweep.regions[key][k], bisection.regions[key][k]
        assert j_s > 0.0 and j_b > 0.0
        if not stood_after_a_fall(probes):
            assert j_s - 1e-6 <= j_b < j_s + step + 1e-6, (k, j_s, j_b, step)
            checked += 1
    assert checked  # at least one direction was monotonic, and compared
