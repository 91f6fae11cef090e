"""The examples in examples/ run, and a user's own task does what it says in MuJoCo.

* each example runs as a script (``python3 examples/X.py --duration 0.3``) and exits cleanly;
* the custom task of ``examples/custom_task.py`` (the pelvis turned to a heading), added with
  ``add_task`` to the shipped ``exo12`` ``wbc_qp`` stack and run for 1 s in MuJoCo: its residual,
  the heading error read from MuJoCo's own pelvis body, falls to under 20 % of the 0.1 rad asked
  (and the controller's model agrees with MuJoCo on it), while without the task the heading
  stays where it was; the robot stays up.
"""

from __future__ import annotations

import importlib.util
import subprocess
import sys
from pathlib import Path
from types import ModuleType

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"


def _load(name: str) -> ModuleType:
    """An example as a module (examples/ is not a package)."""
    spec = importlib.util.spec_from_file_location(f"example_{name}", EXAMPLES / f"{name}.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize("name", ["python_api", "custom_task"])
def test_example_runs_as_a_script(name: str) -> None:
    done = subprocess.run(
        [sys.executable, str(EXAMPLES / f"{name}.py"), "--duration", "0.3"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
    )
    print(done.stdout)
    assert done.returncode == 0, done.stderr
    assert "FELL" not in done.stdout and done.stdout.strip()


def _heading_errors(with_task: bool, turn: float = 0.1, seconds: float = 1.0):
    example = _load("custom_task")
    prepared, strategy = example.prepare()
    plant, model = prepared.plant, prepared.model
    pelvis = prepared.robot.description.base_body

    def mujoco_yaw() -> float:
        return example.mujoco_heading(plant, pelvis)

    target = mujoco_yaw() + turn
    task = example.PelvisYawTask(strategy.layout, weight=10.0, priority=1, kp=100.0, kd=20.0)
    task.set_reference(target)
    if with_task:
        assert strategy.formulation.add_task(task) is task
    errors, model_errors = [], []
    for _ in range(round(seconds / plant.period)):
        tau = prepared.controller.compute(plant.measure())
        model_errors.append(example.wrap(target - example.yaw_of(model.base_rotation)))
        state = plant.step(tau)
        assert not state.fallen, state.fall_reason
        errors.append(example.wrap(target - mujoco_yaw()))
    return np.array(errors), np.array(model_errors), task


def test_custom_task_residual_falls_in_mujoco() -> None:
    errors, model_errors, task = _heading_errors(with_task=True)
    print(
        f"pelvis heading error in MuJoCo: {errors[0]:.4f} rad after the first tick, "
        f"{errors[-1]:.4f} rad after 1 s (controller's model {model_errors[-1]:.4f} rad)"
    )
    assert abs(errors[-1]) < 0.2 * 0.1
    assert np.all(np.abs(errors[-100:]) < np.abs(errors[:100]).min())  # it fell, it stays down
    # The controller sees the state MuJoCo has (one tick behind), and so does the task.
    np.testing.assert_allclose(model_errors[1:], errors[:-1], atol=1e-6)
    assert task.error == pytest.approx(model_errors[-1], abs=1e-9)


def test_without_the_task_the_heading_stays() -> None:
    errors, _, task = _heading_errors(with_task=False)
    print(f"without the task: heading error {errors[-1]:.4f} rad after 1 s")
    assert abs(errors[-1] - 0.1) < 0.01
    assert task.error == 0.0  # never updated: it is not in the QP
