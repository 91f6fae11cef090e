"""Every distribution strategy on both robots, through the paper's three pushes, in MuJoCo.

Each shipped preset ``tasks/<robot>_<strategy>.yaml`` is run tick by tick; the checks use
MuJoCo's own measurements — the sole sites' poses and the contact forces — not the controller's
bookkeeping:

* no fall;
* in double support the measured per-foot COP, expressed in the sole frame, stays inside the
  sole rectangle (2 mm tolerance), and the measured tangential/normal force ratio of each foot
  is at most μ (the presets' contact-wrench-cone coefficient) in at least 99.9 % of the ticks;
* in the QP strategies the commanded torques never exceed the motors' limits;
* ``wbc_qp`` tracks the desired ICP: RMS and peak of ICP − desired ICP are printed.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pytest

from wbc.balance.cases import BalanceCase
from wbc.balance.contact_plan import Phase
from wbc.config.scenario import load_scenario
from wbc.sim.controllers import BalanceRun
from wbc.sim.runner import prepare_run

TASKS = Path(__file__).resolve().parents[2] / "tasks"
PRESETS = [
    f"{robot}_{strategy}"
    for robot in ("exo12", "talos_legs")
    for strategy in ("alpha_split", "wrench_qp", "wbc_qp")
]
MU_DEFAULT = 0.7  # alpha_split has no cone: the QP presets' contact_wrench_cone.mu


@dataclass
class Run:
    name: str
    strategy: str
    limits: np.ndarray
    half_size: tuple[float, float]
    fallen: bool = False
    t_end: float = 0.0
    duration: float = 0.0
    t_double: list[float] = field(default_factory=list)  # times of the DS ticks [s]
    cop_sole: list[np.ndarray] = field(default_factory=list)  # DS ticks, per foot (2, 2)
    ratio: list[np.ndarray] = field(default_factory=list)  # DS ticks, per foot (2,)
    tau: list[np.ndarray] = field(default_factory=list)
    icp_error: list[float] = field(default_factory=list)
    stepping: list[bool] = field(default_factory=list)  # a step plan is active
    saturated: list[bool] = field(default_factory=list)  # eq. (10)'s COP outside the SP
    inside_sz: list[bool] = field(default_factory=list)  # desired ICP = ICP by definition
    steps: int = 0
    mu: float = MU_DEFAULT
    clipped_ticks: int | None = None  # wrench_qp: ticks whose mapped torques were clipped


_RUNS: dict[str, Run] = {}


def _run(name: str) -> Run:
    if name in _RUNS:
        return _RUNS[name]
    scenario = load_scenario(TASKS / f"{name}.yaml")
    prepared = prepare_run(scenario)
    robot, plant, run, state = prepared.robot, prepared.plant, prepared.controller, prepared.state
    assert isinstance(run, BalanceRun)
    controller = run.controller
    sites = [plant.model.site(s).id for s in ("left_sole", "right_sole")]
    out = Run(
        name,
        scenario.controller.strategy,
        robot.torque_limits(),
        robot.sole_half_size(),
        duration=scenario.duration,
    )
    for _ in range(round(scenario.duration / scenario.control.period)):
        tau = run.compute(plant.measure())
        b, c = controller.last_balance, controller.last_contacts
        out.tau.append(tau.copy())
        out.icp_error.append(float(np.linalg.norm(b.icp - b.icp_d)))
        out.stepping.append(b.plan is not None)
        out.saturated.append(not b.sp.contains(b.cop_d_raw))
        out.inside_sz.append(b.case is BalanceCase.INSIDE_SZ)
        double = c.phase is Phase.DOUBLE_SUPPORT and all(c.stance)
        poses = [
            (plant.data.site_xpos[s].copy(), plant.data.site_xmat[s].reshape(3, 3).copy())
            for s in sites
        ]
        state = plant.step(tau)
        m = state.contacts
        if double and np.all(m.normal_force > 0.0):
            out.t_double.append(state.t)
            cops = []
            for i, (p, R) in enumerate(poses):
                cops.append((R.T @ (m.cop_feet_world[i] - p))[:2])
            out.cop_sole.append(np.array(cops))
            f = m.wrench_feet_world[:, :3]
            out.ratio.append(np.linalg.norm(f[:, :2], axis=1) / f[:, 2])
        if state.fallen:
            out.fallen = True
            break
    out.t_end = state.t
    out.steps = controller.stepping.steps_taken
    constraints = getattr(scenario.controller, "constraints", None)  # alpha_split has none
    if constraints is not None:
        out.mu = constraints.contact_wrench_cone.mu
    out.clipped_ticks = getattr(controller.strategy, "clipped_ticks", None)
    _RUNS[name] = out
    return out


@pytest.mark.parametrize("name", PRESETS)
def test_no_fall(name: str) -> None:
    run = _run(name)
    print(f"{name}: {run.steps} step(s), t = {run.t_end:.3f} s")
    assert not run.fallen, f"{name} fell at t = {run.t_end:.3f} s"
    assert run.t_end >= run.duration - 1e-6


@pytest.mark.parametrize("name", PRESETS)
def test_measured_cop_inside_each_sole_in_double_support(name: str) -> None:
    run = _run(name)
    cops = np.array(run.cop_sole)  # (ticks, 2 feet, 2)
    assert len(cops) > 1000
    hx, hy = run.half_size
    outside = np.maximum(np.abs(cops[..., 0]) - hx, np.abs(cops[..., 1]) - hy)  # > 0: outside
    print(f"{name}: worst COP {outside.max() * 1000:.2f} mm beyond the sole edge (< 0: inside)")
    assert outside.max() < 0.002


@pytest.mark.parametrize("name", PRESETS)
def test_measured_friction_ratio_within_mu(name: str) -> None:
    run = _run(name)
    ratio = np.array(run.ratio)
    share = float(np.mean(np.all(ratio <= run.mu, axis=1)))
    print(f"{name}: max |f_t|/f_n {ratio.max():.3f}, within μ = {run.mu} in {share * 100:.3f} %")
    assert share >= 0.999


@pytest.mark.parametrize("name", [p for p in PRESETS if not p.endswith("alpha_split")])
def test_qp_strategies_command_torques_within_limits(name: str) -> None:
    run = _run(name)
    worst = float(np.max(np.abs(np.array(run.tau)) / run.limits))
    clipped = ""
    if run.clipped_ticks is not None:
        clipped = f" ({run.clipped_ticks} ticks clipped by the map)"
    # wbc_qp bounds τ in its QP; wrench_qp maps wrenches to τ and clips, so for it this check
    # holds by construction and the number of clipped ticks is the information.
    print(f"{name}: largest commanded |τ|/limit {worst:.4f}{clipped}")
    assert worst <= 1.0 + 1e-6


@pytest.mark.parametrize("name", [p for p in PRESETS if p.endswith("wbc_qp")])
def test_wbc_qp_tracks_the_desired_icp(name: str) -> None:
    run = _run(name)
    error = np.array(run.icp_error)
    stepping = np.array(run.stepping)
    free = ~stepping & ~np.array(run.saturated)
    # Inside the SZ the desired ICP is the ICP itself: only the other free ticks test tracking.
    steered = free & ~np.array(run.inside_sz)
    balance, tracked = error[~stepping], error[free]

    def rms(e: np.ndarray) -> float:
        return float(np.sqrt(np.mean(e**2))) if e.size else 0.0

    print(
        f"{name}: |ICP - desired ICP| outside steps: RMS {rms(balance) * 1000:.2f} mm, peak "
        f"{balance.max() * 1000:.1f} mm; where eq. (10)'s COP is inside the SP "
        f"({free.mean() * 100:.1f} % of ticks): RMS {rms(tracked) * 1000:.2f} mm, peak "
        f"{tracked.max() * 1000:.1f} mm, of which steered back to the SZ "
        f"({steered.sum()} ticks): RMS {rms(error[steered]) * 1000:.2f} mm; whole run (during a "
        f"step the desired ICP is eq. 7's target ahead): RMS {rms(error) * 1000:.1f} mm, peak "
        f"{error.max() * 1000:.1f} mm"
    )
    # Where the support can give the COP eq. (10) asks for, eq. (8) closes the ICP error at
    # K_ICP = 100 /s: the error stays at millimetres. Where it cannot (after a step the ICP can
    # land 10 cm outside the new SZ, the COP pinned at the SP edge), the error is what the
    # support allows, not a tracking error.
    assert rms(tracked) < 0.005
    assert rms(error[steered]) < 0.005
    assert free.mean() > 0.5
