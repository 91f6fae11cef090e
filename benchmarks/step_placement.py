"""Microseconds per control tick spent by the step adaptation, ``stepping.placement`` clip
against capture, and the whole ``wbc_qp`` tick during a clipped step in the closed loop.

1. ``adapt_step`` alone, as one tick of the adaptation calls it (17 touchdown times), on a
   diagonal push whose ideal step the box clips (exo12's sole and step box).
2. ``BalanceController.compute`` of the exo12 ``wbc_qp`` preset, pushed 40 N s at 337.5° on the
   phantom (the default campaign's run, 1.2 s), per tick of the weight shift and the swing and
   per tick of the rest (the plant step is not timed), with ``placement: clip`` and
   ``capture``.

Run: ``python benchmarks/step_placement.py [--repeat N]``
"""

from __future__ import annotations

import argparse
import gc
import time
from pathlib import Path

import numpy as np

from wbc.balance.contact_plan import Phase
from wbc.balance.step_adaptation import adapt_step
from wbc.campaign.spec import build_spec
from wbc.config.balance import StepLimits
from wbc.config.campaign import load_campaign
from wbc.sim.runner import prepare_run

DEFAULT = Path(__file__).resolve().parents[1] / "tasks" / "campaigns" / "default.yaml"


def _stats(values_us: np.ndarray) -> str:
    return (
        f"median {np.median(values_us):7.1f}  p95 {np.percentile(values_us, 95):7.1f}"
        f"  max {values_us.max():7.1f} µs"
    )


def isolated(repeat: int) -> None:
    limits = StepLimits()
    support, yaw = np.array([0.05, 0.11]), 0.02
    half = np.array([[0.12, 0.055], [-0.12, 0.055], [-0.12, -0.055], [0.12, -0.055]])
    corners = support + half
    icp, cop = np.array([0.17, -0.03]), support + np.array([0.1, -0.05])
    for name, soles in (("clip", None), ("capture", corners)):
        times = np.empty(repeat)
        for k in range(repeat):
            t0 = time.perf_counter_ns()
            adapt_step(0.4, icp, cop, 3.43, 0.75, 0.65, support, yaw, 1, limits, soles)
            times[k] = (time.perf_counter_ns() - t0) / 1e3
        print(f"adapt_step, {name:8s}: {_stats(times)}")


def closed_loop(placement: str) -> None:
    campaign = load_campaign(DEFAULT)
    entry = next(e for e in campaign.strategies if e.strategy == "wbc_qp")
    scenario = build_spec(campaign, entry, campaign.condition, 15, 40.0).scenario_record()
    controller = scenario.controller
    stepping = controller.stepping.model_copy(update={"placement": placement})
    scenario = scenario.model_copy(
        update={"duration": 1.2, "controller": controller.model_copy(update={"stepping": stepping})}
    )
    prepared = prepare_run(scenario)
    plant, run = prepared.plant, prepared.controller
    gc.collect()
    gc.freeze()
    stepping_us, other_us = [], []
    for _ in range(round(scenario.duration / scenario.control.period)):
        measurement = plant.measure()
        t0 = time.perf_counter_ns()
        tau = run.compute(measurement)
        dt = (time.perf_counter_ns() - t0) / 1e3
        phase = run.controller.last_contacts.phase  # type: ignore[attr-defined]
        (stepping_us if phase in (Phase.WEIGHT_SHIFT, Phase.SWING) else other_us).append(dt)
        if plant.step(tau).fallen:
            break
    gc.unfreeze()
    for name, values in (("shift + swing", stepping_us), ("other ticks", other_us)):
        print(
            f"wbc_qp tick, {placement:8s} {name:14s} ({len(values):4d}): {_stats(np.array(values))}"
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=2000)
    args = parser.parse_args()
    isolated(args.repeat)
    for placement in ("clip", "capture"):
        closed_loop(placement)


if __name__ == "__main__":
    main()
