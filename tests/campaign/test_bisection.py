"""The bisection chain against a known threshold (no simulation)."""

from __future__ import annotations

import pytest

from wbc.campaign.bisection import Chain


def _search(threshold: float, upper: float, tolerance: float = 0.05) -> Chain:
    chain = Chain(upper, tolerance, max_runs=30)
    while (impulse := chain.next_impulse()) is not None:
        chain.record(impulse, impulse <= threshold)
    return chain


@pytest.mark.parametrize("threshold", [8.0, 37.0, 61.0, 99.0])
def test_brackets_the_threshold_to_the_tolerance(threshold: float) -> None:
    chain = _search(threshold, upper=100.0)
    assert chain.lo <= threshold < chain.hi
    assert chain.hi - chain.lo <= 0.05 * chain.hi
    assert chain.result == chain.lo
    assert all((j <= threshold) == stood for j, stood in chain.probes)


def test_upper_end_that_survives_doubles_the_bracket() -> None:
    chain = _search(250.0, upper=100.0)
    assert chain.lo <= 250.0 < chain.hi and chain.hi - chain.lo <= 0.05 * chain.hi
    assert (100.0, True) in chain.probes and (200.0, True) in chain.probes


def test_nothing_measurable_survives_gives_a_bracket_below_the_floor() -> None:
    for threshold in (0.0, 3.0):
        chain = _search(threshold, upper=100.0)
        assert chain.lo <= threshold < chain.hi <= 0.05 * 100.0
        assert len(chain.probes) < 10


def test_max_runs_bounds_a_chain() -> None:
    chain = Chain(100.0, 1e-9, max_runs=4)
    while (impulse := chain.next_impulse()) is not None:
        chain.record(impulse, True)
    assert len(chain.probes) == 4


def test_probes_recorded_at_their_rounded_value_end_the_chain() -> None:
    """The engine records each probe at the impulse of its run (rounded to 1e-6 N s): the
    upper end must then count as checked, not be proposed again."""
    chain = Chain(100.0 / 3.0, 0.05, max_runs=30)
    while (impulse := chain.next_impulse()) is not None:
        assert impulse == round(impulse, 6)
        assert impulse not in [j for j, _ in chain.probes]  # never the same run twice
        chain.record(round(impulse, 6), impulse <= 40.0)
    assert chain.lo <= 40.0 < chain.hi and chain.hi - chain.lo <= 0.05 * chain.hi
