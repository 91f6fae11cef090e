"""Outcomes that are true: falls by flight, tilt and joint range; standing needs a sole on the
ground; the summary's impulse is the one MuJoCo applied, pushes shorter than a tick included.

The applied impulse is measured independently of the plant's own bookkeeping: a MuJoCo control
callback (``mjcb_control``, called once in every physics step) integrates the force rows of
``xfrc_applied`` times the physics timestep, and in zero gravity the robot's linear momentum
change is compared with it.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import mujoco
import numpy as np
import pinocchio as pin
import pytest
from conftest import get_robot

from wbc.cli import main
from wbc.config.outcome import FallConfig
from wbc.config.scenario import load_scenario
from wbc.model.stance import compute_stance
from wbc.plant.falls import FallDetector
from wbc.plant.mujoco_plant import MujocoPlant
from wbc.plant.push import Push
from wbc.sim.runner import prepare_run, run_prepared

STAND = """\
robot: exo12
duration: {duration}
control: {{period: {period}, substeps: {substeps}}}
stance: {{width: 0.22, settle_time: 0.1}}
pushes:
{pushes}
"""


def _scenario(
    tmp_path: Path, pushes: str, duration: float = 0.3, period: float = 0.001, substeps: int = 1
) -> Path:
    path = tmp_path / "s.yaml"
    path.write_text(
        STAND.format(duration=duration, period=period, substeps=substeps, pushes=pushes)
    )
    return path


@contextmanager
def applied_impulse_meter() -> Iterator[np.ndarray]:
    """Σ over physics steps of Σ_bodies xfrc_applied[:, :3] × timestep [N s], as it happens."""
    total = np.zeros(3)

    def control(model: mujoco.MjModel, data: mujoco.MjData) -> None:
        total[:] += data.xfrc_applied[:, :3].sum(axis=0) * model.opt.timestep

    mujoco.set_mjcb_control(control)
    try:
        yield total
    finally:
        mujoco.set_mjcb_control(None)


# --- flight, the check ---------------------------------------------------------------


def test_upward_push_is_a_fall_by_flight(tmp_path: Path, capsys: pytest.CaptureFixture[str]):
    """Pushed upward off the ground: not "standing", a fall with the flight reason."""
    pushes = "  - {body: pelvis, force: [0.0, 0.0, 20000.0], start: 0.05, duration: 0.05}"
    path = _scenario(tmp_path, pushes, duration=1.0)
    assert main(["run", str(path), "--out", str(tmp_path / "out")]) == 0
    lines = capsys.readouterr().out.splitlines()
    outcome = next(line for line in lines if line.startswith("outcome"))
    assert "FELL" in outcome and "(flight: " in outcome, outcome
    assert "standing" not in outcome


def test_upward_push_fall_time_matches_the_ballistic_rise(tmp_path: Path) -> None:
    """The rise bound is crossed when the base, from the log, has risen by it."""
    pushes = "  - {body: pelvis, force: [0.0, 0.0, 20000.0], start: 0.05, duration: 0.05}"
    scenario = load_scenario(_scenario(tmp_path, pushes, duration=1.0))
    prepared = prepare_run(scenario)
    z0 = prepared.state.q[2]
    summary = run_prepared(scenario, prepared, tmp_path / "out")
    assert summary.fell and summary.fall_reason.startswith("flight: base rose")
    final_z = prepared.plant.state().q[2]
    assert final_z - z0 > scenario.fall.max_base_rise
    import pandas as pd

    log = pd.read_csv(summary.log_path)
    # the tick before the last starts below the bound (the log stamps a tick's start state)
    assert log["base_z"].iloc[-1] - z0 <= scenario.fall.max_base_rise + 0.05


def test_no_sole_contact_for_longer_than_the_bound_is_flight() -> None:
    """In zero gravity, 5 cm above the ground: the base never rises, the soles never touch."""
    robot = get_robot("exo12")
    plant = MujocoPlant(robot, fall=FallConfig(max_flight_time=0.05))
    plant.model.opt.gravity[:] = 0.0
    q = compute_stance(robot, 0.2).q
    q[2] += 0.05
    plant.reset(q)
    zero = np.zeros(len(plant.tau_max))
    ticks = 0
    state = plant.state()
    while not state.fallen and ticks < 200:
        state = plant.step(zero)
        ticks += 1
    assert state.fall_reason is not None and state.fall_reason.startswith(
        "flight: no sole contact for 0.051 s"
    )
    assert ticks == 51  # 0.05 s at 1 kHz, plus the tick that exceeds it


def test_standing_at_the_end_requires_sole_contact(tmp_path: Path) -> None:
    """Lifted 3 cm in zero gravity for the run's last 30 ms (shorter than the flight bound):
    the run ends with no sole on the ground, which is not "standing"."""
    scenario = load_scenario(_scenario(tmp_path, "  []", duration=0.03))
    prepared = prepare_run(scenario)
    plant = prepared.plant
    plant.model.opt.gravity[:] = 0.0
    plant.data.qpos[2] += 0.03
    plant.data.qvel[:] = 0.0
    mujoco.mj_forward(plant.model, plant.data)
    summary = run_prepared(scenario, prepared, tmp_path / "out")
    assert summary.fell
    assert summary.fall_reason == "flight: no sole contact at the end of the run"
    assert summary.ticks == 30


# --- the detector's criteria against independent computations --------------------------------


def _detector(**params: float) -> FallDetector:
    ranges = np.array([[-1.0, 1.0], [-0.5, 2.0]])
    detector = FallDetector(FallConfig(**params), 0.001, ("a", "b"), ranges)
    detector.reset(0.9)
    return detector


def _q(z: float = 0.9, rotation: np.ndarray | None = None) -> np.ndarray:
    quat = pin.Quaternion(np.eye(3) if rotation is None else rotation)
    return np.array([0.0, 0.0, z, quat.x, quat.y, quat.z, quat.w])


@pytest.mark.parametrize(
    "axis", [np.array([1.0, 0, 0]), np.array([0.6, 0.8, 0]), np.array([0.3, -0.4, 0.866])]
)
def test_tilt_is_the_angle_of_the_base_z_axis(axis: np.ndarray) -> None:
    """Tilt = angle between R e_z and e_z, computed from the rotation matrix."""
    axis = axis / np.linalg.norm(axis)
    for angle in (0.5, 0.99, 1.01, 2.0):
        R = pin.exp3(angle * axis)
        tilt = np.arccos(np.clip(R[2, 2], -1, 1))
        reason = _detector(max_tilt=1.0).check(_q(rotation=R), np.zeros(2), True, False)
        if tilt > 1.0 + 1e-9:
            assert reason is not None and reason.startswith(f"tilt: trunk tilted {tilt:.3f} rad")
        elif tilt < 1.0 - 1e-9:
            assert reason is None, (angle, tilt, reason)


def test_joint_range_margin_and_other_criteria() -> None:
    d = _detector(joint_range_margin=0.05)
    assert d.check(_q(), np.array([1.04, 0.0]), True, False) is None
    reason = d.check(_q(), np.array([1.06, 0.0]), True, False)
    assert reason is not None and reason.startswith("joint range: a at 1.060, outside")
    reason = d.check(_q(), np.array([0.0, -0.56]), True, False)
    assert reason is not None and reason.startswith("joint range: b at -0.560")
    assert _detector().check(_q(z=0.49), np.zeros(2), True, False).startswith("base low")
    assert _detector().check(_q(), np.zeros(2), True, True).startswith("other contact")
    assert _detector().check(_q(z=1.16), np.zeros(2), True, False).startswith("flight: base")
    assert _detector().check(_q(z=1.14), np.zeros(2), True, False) is None
    d = _detector(max_flight_time=0.01)
    reasons = [d.check(_q(), np.zeros(2), False, False) for _ in range(11)]
    assert reasons[:10] == [None] * 10 and reasons[10].startswith("flight: no sole contact")
    d = _detector(max_flight_time=0.01)
    for _ in range(10):
        assert d.check(_q(), np.zeros(2), False, False) is None
    assert d.check(_q(), np.zeros(2), True, False) is None  # touch-down resets the timer
    assert d.airborne_time == 0.0


def test_fall_thresholds_are_one_record_in_the_scenario(tmp_path: Path) -> None:
    text = STAND.format(duration=0.1, period=0.001, substeps=1, pushes="  []")
    path = tmp_path / "f.yaml"
    path.write_text(text + "fall: {max_tilt: 0.3, max_flight_time: 0.02}\n")
    scenario = load_scenario(path)
    assert scenario.fall == FallConfig(max_tilt=0.3, max_flight_time=0.02)
    prepared = prepare_run(scenario)
    assert prepared.plant.fall is scenario.fall
    path.write_text(text + "fall: {max_tilt: 4.0}\n")
    with pytest.raises(Exception, match=r"fall.max_tilt: expected a number > 0 and <= 3.14159"):
        load_scenario(path)


# --- impulses: requested = applied, sub-tick pushes included --------------------------------


@pytest.mark.parametrize(
    ("start", "duration", "period", "substeps"),
    [
        (0.0100, 0.0003, 0.001, 1),  # shorter than a tick, at its start
        (0.0104, 0.0003, 0.001, 4),  # shorter than a tick, inside it, 4 physics steps
        (0.0107, 0.0005, 0.001, 1),  # across a tick boundary
        (0.0104, 0.0123, 0.001, 2),  # neither end on a tick
        (0.0100, 0.0500, 0.001, 1),  # whole ticks
        (0.0100, 1e-7, 0.002, 3),  # far shorter than a physics step
    ],
)
def test_applied_impulse_equals_requested_in_free_fall(
    start: float, duration: float, period: float, substeps: int
) -> None:
    robot = get_robot("exo12")
    push = Push("phantom", (0.01, 0.0, 0.05), (300.0, -120.0, 80.0), start, duration)
    plant = MujocoPlant(robot, period=period, substeps=substeps, pushes=(push,))
    plant.model.opt.gravity[:] = 0.0
    q = compute_stance(robot, 0.2).q
    q[2] += 1.0
    plant.reset(q)
    zero = np.zeros(len(plant.tau_max))

    def momentum() -> np.ndarray:
        mujoco.mj_subtreeVel(plant.model, plant.data)
        return robot.mass * plant.data.subtree_linvel[1].copy()

    mujoco.mj_forward(plant.model, plant.data)
    p0 = momentum()
    with applied_impulse_meter() as measured:
        for _ in range(round((start + duration) / period) + 3):
            plant.step(zero)
    mujoco.mj_forward(plant.model, plant.data)
    J = push.impulse_world
    np.testing.assert_allclose(measured, J, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(plant.impulse_applied, measured, rtol=1e-9, atol=1e-12)
    # The robot's momentum: joint armature (rotor inertia, not a body) keeps it from being
    # conserved exactly while the joints move (2e-4 relative after 50 ms here); a push rounded
    # to whole ticks would be off by 2.4 % (0.0123 s -> 12 ticks) to 100 % in these cases.
    assert np.linalg.norm(momentum() - p0 - J) <= 1e-2 * np.linalg.norm(J)


def test_summary_impulse_is_the_applied_one(tmp_path: Path) -> None:
    """A 0.3 ms push in a 1 ms tick, and a push cut short by the end of a fall."""
    pushes = "  - {body: phantom, force: [2000.0, 0.0, 0.0], start: 0.0503, duration: 0.0003}"
    scenario = load_scenario(_scenario(tmp_path, pushes, duration=0.1))
    prepared = prepare_run(scenario)
    with applied_impulse_meter() as measured:
        summary = run_prepared(scenario, prepared, tmp_path / "a")
    np.testing.assert_allclose(summary.impulse_total, measured, rtol=1e-9)
    np.testing.assert_allclose(summary.impulse_total, [0.6, 0.0, 0.0], rtol=1e-9)
    assert summary.impulse_requested == pytest.approx((0.6, 0.0, 0.0))
    assert "impulse applied (0.60, 0.00, 0.00) N s" in "\n".join(summary.lines())

    # An upward push that ends the run by flight before it is over: less impulse applied.
    pushes = "  - {body: pelvis, force: [0.0, 0.0, 20000.0], start: 0.01, duration: 0.5}"
    scenario = load_scenario(_scenario(tmp_path, pushes, duration=0.6))
    prepared = prepare_run(scenario)
    with applied_impulse_meter() as measured:
        summary = run_prepared(scenario, prepared, tmp_path / "b")
    assert summary.fell and summary.fall_reason.startswith("flight")
    np.testing.assert_allclose(summary.impulse_total, measured, rtol=1e-9)
    assert summary.impulse_total[2] < 0.5 * summary.impulse_requested[2]
    text = "\n".join(summary.lines())
    assert "N s requested (run ended early)" in text
