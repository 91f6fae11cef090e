"""``wbc view``'s loop without a display: a viewer stand-in with a real MuJoCo scene.

The real passive viewer needs a display (none here, and no Xvfb); its loop is the same code,
driven here through a stand-in that has the viewer's four members. Checked: the loop steps the
real plant and controller, pause holds the simulation, ``P`` applies the next push again (its
impulse measured from MuJoCo's applied body forces), the overlays land in the user scene.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator
from pathlib import Path

import mujoco
import numpy as np
import pytest
import yaml

from wbc.config.scenario import PushConfig, load_scenario
from wbc.plant.push import Push
from wbc.report.viewer import KEY_PAUSE, KEY_PUSH, ViewerKeys, view_loop
from wbc.sim.runner import prepare_run

ROOT = Path(__file__).resolve().parents[2]


class _Viewer:
    """The members of ``mujoco.viewer.Handle`` the loop uses."""

    def __init__(self, model: mujoco.MjModel) -> None:
        self.user_scn = mujoco.MjvScene(model, maxgeom=500)
        self.syncs = 0
        self.max_geoms = 0

    def is_running(self) -> bool:
        return True

    @contextlib.contextmanager
    def lock(self) -> Iterator[None]:
        yield

    def sync(self) -> None:
        self.syncs += 1
        self.max_geoms = max(self.max_geoms, self.user_scn.ngeom)


@pytest.fixture(scope="module")
def prepared(tmp_path_factory: pytest.TempPathFactory):  # type: ignore[no-untyped-def]
    data = yaml.safe_load((ROOT / "tasks" / "exo12_alpha_split.yaml").read_text(encoding="utf-8"))
    data["duration"], data["stance"]["settle_time"] = 3.0, 0.2
    data["pushes"] = [
        {"body": "phantom", "force": [60.0, 0.0, 0.0], "start": 2.9, "duration": 0.05}
    ]  # after the loop stops (1 s): only the key press applies it
    path = tmp_path_factory.mktemp("view") / "view.yaml"
    path.write_text(yaml.safe_dump(data), encoding="utf-8")
    scenario = load_scenario(path)
    return scenario, prepare_run(scenario)


def test_pause_push_key_and_overlays(prepared) -> None:  # type: ignore[no-untyped-def]
    scenario, run = prepared
    plant = run.plant
    viewer, keys = _Viewer(plant.model), ViewerKeys()
    phantom = mujoco.mj_name2id(plant.model, mujoco.mjtObj.mjOBJ_BODY, "phantom")
    applied: list[float] = []

    def apply(push: PushConfig, start: float) -> None:
        plant.add_push(Push(push.body, tuple(push.point), tuple(push.force), start, push.duration))

    def impulse_x(state) -> None:  # type: ignore[no-untyped-def]
        applied.append(float(plant.data.xfrc_applied[phantom, 0]) * plant.period)

    plant.observers.append(impulse_x)
    run_args = (viewer, plant, run.controller, scenario.pushes, apply, keys)
    t0 = plant.time
    assert view_loop(*run_args, duration=1.0, realtime=False, max_ticks=50) == 50
    keys(KEY_PAUSE)
    assert view_loop(*run_args, duration=1.0, realtime=False, max_ticks=20) == 0  # paused
    assert plant.time == pytest.approx(t0 + 0.05)
    keys(KEY_PAUSE)
    keys(KEY_PUSH)
    assert view_loop(*run_args, duration=1.0, realtime=False, max_ticks=100) == 100
    push = scenario.pushes[0]
    assert sum(applied) == pytest.approx(push.force[0] * push.duration, rel=1e-9)  # 3 N s
    assert viewer.syncs == 170
    assert viewer.max_geoms >= 2 * 4 + 3  # SP and SZ edges, ICP, desired and measured COP
    assert np.isfinite(plant.state().q).all()
