"""Leg geometry from the models, and stepping parameters carried between robots by similarity.

The geometry is checked against MuJoCo (joint anchors, the sole box, the COM of the standing
posture), not Pinocchio's own numbers; the similarity rule against what it must preserve: the
ICP's growth over a step, e^{ω₀ t_s}, and the step box in leg lengths.
"""

from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np
import pytest
import yaml

from wbc.cli import main
from wbc.config.scenario import load_scenario
from wbc.model.description import SOLE_FRAMES
from wbc.model.leg_geometry import LegGeometry, leg_geometry, similar_stepping
from wbc.model.registry import robot_names
from wbc.model.robot import Robot, load_robot
from wbc.plant.conventions import JointMap

TASKS = Path(__file__).resolve().parents[1] / "tasks"
G = 9.81


@pytest.fixture(scope="module", params=robot_names())
def robot(request: pytest.FixtureRequest) -> Robot:
    return load_robot(request.param)


def _mujoco_at_standing(robot: Robot) -> mujoco.MjData:
    model = robot.mj_model
    data = mujoco.MjData(model)
    jmap = JointMap.build(model, robot.pin_model, robot.description.joint_names)
    data.qpos[:] = jmap.qpos_mj(robot.standing_configuration())
    mujoco.mj_forward(model, data)
    return data


def test_geometry_matches_mujoco(robot: Robot) -> None:
    """Leg length: MuJoCo's hip and ankle joint anchors with every joint at zero (the straight
    leg); sole width: the sole box geom; COM height: MuJoCo's whole-body COM over the lowest
    sole site, in the standing posture."""
    geometry = leg_geometry(robot)
    model = robot.mj_model
    straight = mujoco.MjData(model)
    mujoco.mj_forward(model, straight)
    hip, ankle = robot.description.joint_names[0], robot.description.joint_names[4]
    length = np.linalg.norm(straight.joint(hip).xanchor - straight.joint(ankle).xanchor)
    assert geometry.leg_length == pytest.approx(length, abs=1e-9)
    geom = model.geom(SOLE_FRAMES[0])
    assert geometry.sole_width == pytest.approx(2 * geom.size[1], abs=1e-12)
    data = _mujoco_at_standing(robot)
    ground = min(data.site(s).xpos[2] for s in SOLE_FRAMES)
    assert geometry.com_height == pytest.approx(data.subtree_com[0][2] - ground, abs=1e-9)


def test_exo12_leg_is_its_design_length() -> None:
    """exo12's thigh and shank are 0.42 m each (models/exo12): a straight leg of 0.84 m."""
    assert leg_geometry(load_robot("exo12")).leg_length == pytest.approx(0.84, abs=1e-9)


def _exo12_preset() -> tuple[object, object]:
    """exo12's shared step box and timing: the alpha_split preset's (its wbc_qp preset has a
    shorter weight shift of its own, README)."""
    scenario = load_scenario(TASKS / "exo12_alpha_split.yaml")
    return scenario.controller.icp, scenario.controller.stepping


def test_similarity_to_itself_changes_nothing() -> None:
    icp, stepping = _exo12_preset()
    exo = leg_geometry(load_robot("exo12"))
    new_icp, new_stepping = similar_stepping(icp, stepping, exo, exo)
    assert new_icp == icp and new_stepping == stepping


def test_similarity_keeps_the_icp_growth_and_the_box_in_leg_lengths() -> None:
    """A robot twice as long and four times as high (its ω₀ halved): the box doubles, times
    double, so e^{ω₀ t_s} — how far eq. (7) extrapolates the ICP — is the same; the narrowest
    step keeps the reference's clearance between the soles, doubled."""
    icp, stepping = _exo12_preset()
    ref = LegGeometry("ref", leg_length=0.8, sole_width=0.1, com_height=0.8)
    big = LegGeometry("big", leg_length=1.6, sole_width=0.15, com_height=3.2)
    new_icp, new_stepping = similar_stepping(icp, stepping, ref, big)
    growth = math.exp(math.sqrt(G / ref.com_height) * icp.t_s)
    assert math.exp(math.sqrt(G / big.com_height) * new_icp.t_s) == pytest.approx(growth, 1e-3)
    box, new_box = icp.step_limits, new_icp.step_limits
    for key in ("max_forward", "max_backward", "max_width"):
        assert getattr(new_box, key) / big.leg_length == pytest.approx(
            getattr(box, key) / ref.leg_length, abs=1e-3
        )
    assert new_box.min_width - big.sole_width == pytest.approx(
        2 * (box.min_width - ref.sole_width), abs=1e-3
    )
    assert new_stepping.swing_duration == pytest.approx(2 * stepping.swing_duration, abs=1e-3)
    assert new_stepping.swing_height == pytest.approx(2 * stepping.swing_height, abs=1e-3)
    untouched = {"swing_duration", "shift_time", "swing_height"}
    assert {k: v for k, v in new_stepping.model_dump().items() if k not in untouched} == {
        k: v for k, v in stepping.model_dump().items() if k not in untouched
    }


def _similar_keys(text: str) -> dict[str, object]:
    document = yaml.safe_load(text)["controller"]
    return {
        "t_s": document["icp"]["t_s"],
        **{f"step_limits.{k}": v for k, v in document["icp"]["step_limits"].items()},
        **document["stepping"],
    }


def test_models_prints_the_similar_stepping_of_a_robot(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """``wbc models talos_legs --stepping-from tasks/exo12_alpha_split.yaml`` prints YAML whose
    values are :func:`similar_stepping`'s."""
    path = str(TASKS / "exo12_alpha_split.yaml")
    assert main(["models", "talos_legs", "--stepping-from", path]) == 0
    printed = _similar_keys(capsys.readouterr().out)
    icp, stepping = _exo12_preset()
    talos_icp, talos_stepping = similar_stepping(
        icp, stepping, leg_geometry(load_robot("exo12")), leg_geometry(load_robot("talos_legs"))
    )
    assert printed == {
        "t_s": talos_icp.t_s,
        **{f"step_limits.{k}": v for k, v in talos_icp.step_limits.model_dump().items()},
        "swing_duration": talos_stepping.swing_duration,
        "shift_time": talos_stepping.shift_time,
        "swing_height": talos_stepping.swing_height,
    }


def test_stepping_from_a_scenario_without_balance_control_is_one_located_line(
    capsys: pytest.CaptureFixture[str],
) -> None:
    path = TASKS / "stand_push.yaml"
    assert main(["models", "talos_legs", "--stepping-from", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    assert str(path) in err and "controller.type" in err and "balance" in err


@pytest.mark.parametrize("strategy", ["alpha_split", "wrench_qp", "wbc_qp"])
def test_talos_presets_step_as_exo12_carried_by_similarity(strategy: str) -> None:
    """Issue 13: talos_legs steps from its own geometry. Its presets' step box, step time and
    swing are exo12's carried by :func:`similar_stepping` (exo12's box 0.45 m forward is 0.54
    of its leg; talos_legs's 0.378 m is the same fraction of its 0.705 m leg)."""
    icp, stepping = _exo12_preset()
    expected_icp, expected_stepping = similar_stepping(
        icp, stepping, leg_geometry(load_robot("exo12")), leg_geometry(load_robot("talos_legs"))
    )
    talos = load_scenario(TASKS / f"talos_legs_{strategy}.yaml").controller
    assert talos.icp.t_s == expected_icp.t_s
    assert talos.icp.step_limits == expected_icp.step_limits
    for key in ("swing_duration", "shift_time", "swing_height"):
        assert getattr(talos.stepping, key) == getattr(expected_stepping, key), key
