"""``wbc view``: a scenario in MuJoCo's interactive viewer, paced to real time.

The loop is the runner's tick (measure → controller → step) with the video's overlays
(:func:`~wbc.report.video.draw_overlay`: support polygon, stability zone, ICP, desired and measured
COP, pushes) drawn into the viewer's user scene after every tick, and a sleep that keeps
simulated time on wall time (a slower-than-real-time tick just runs late; it never skips). Keys:

* ``space``: pause / resume;
* ``P``: apply the next of the scenario's pushes again, now (cycling through them).

:func:`view_loop` takes any viewer-like object (``is_running()``, ``lock()``, ``user_scn``,
``sync()``), so the loop is tested without a display; :func:`view` opens MuJoCo's passive viewer
(``mujoco.viewer.launch_passive``), which needs one.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

from wbc.config.scenario import PushConfig
from wbc.report.video import Overlay, balance_overlay, draw_overlay, push_arrow

__all__ = ["KEY_PAUSE", "KEY_PUSH", "ViewerKeys", "view", "view_loop"]

KEY_PAUSE = 32  # space (GLFW key code)
KEY_PUSH = ord("P")  # GLFW reports letters as upper-case codes


@dataclass
class ViewerKeys:
    """What the keys asked for since the last tick."""

    paused: bool = False
    pushes_requested: int = 0
    _next_push: int = field(default=0, repr=False)

    def __call__(self, keycode: int) -> None:
        """The viewer's key callback."""
        if keycode == KEY_PAUSE:
            self.paused = not self.paused
        elif keycode == KEY_PUSH:
            self.pushes_requested += 1

    def next_push(self, n_pushes: int) -> int:
        """Index of the push to apply again (cycling through ``n_pushes``)."""
        index = self._next_push % n_pushes
        self._next_push += 1
        return index


def _overlay(
    plant: Any, controller: Any, pushes: Sequence[tuple[int, PushConfig, float]]
) -> Overlay:
    """The overlay at the plant's current time: the pushes acting now (``(body id, push,
    start)``), the balance layer's last output, the measured COP."""
    t = plant.time
    arrows = [
        push_arrow(plant.data, body_id, push.point, push.force)
        for body_id, push, start in pushes
        if body_id >= 0 and start <= t < start + push.duration
    ]
    balance = getattr(getattr(controller, "controller", None), "last_balance", None)
    return balance_overlay(balance, plant.state().contacts.cop_world, arrows)


def view_loop(
    viewer: Any,
    plant: Any,
    controller: Any,
    pushes: Sequence[PushConfig],
    apply_push: Callable[[PushConfig, float], None],
    keys: ViewerKeys,
    *,
    duration: float,
    realtime: bool = True,
    max_ticks: int | None = None,
) -> int:
    """Tick the scenario until ``duration`` [s], a fall, the viewer closing or ``max_ticks``.

    Args:
        viewer: the passive viewer (or any object with its four members).
        plant, controller: a prepared run's plant and controller.
        pushes: the scenario's pushes (drawn while they act; ``P`` applies the next again).
        apply_push: adds a push to the plant, ``(push, start_time)``.
        keys: the key state the viewer's callback writes.
        duration: simulated time to run [s].
        realtime: sleep so that simulated time keeps to wall time.
        max_ticks: stop after this many ticks (paused ticks count; for tests).

    Returns:
        The number of control ticks stepped.
    """
    import mujoco

    model = plant.model
    ids = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, p.body) for p in pushes]
    drawn: list[tuple[int, PushConfig, float]] = [
        (i, p, p.start) for i, p in zip(ids, pushes, strict=True)
    ]
    period = plant.period
    stepped = loops = 0
    t0 = plant.time
    wall0 = time.perf_counter()
    while viewer.is_running() and plant.time - t0 < duration - 1e-9:
        if max_ticks is not None and loops >= max_ticks:
            break
        loops += 1
        if not keys.paused:
            while keys.pushes_requested and pushes:
                keys.pushes_requested -= 1
                k = keys.next_push(len(pushes))
                again = pushes[k].model_copy(update={"start": plant.time})
                apply_push(again, plant.time)
                drawn.append((ids[k], again, plant.time))
            tau = controller.compute(plant.measure())
            state = plant.step(tau)
            stepped += 1
            if state.fallen:
                break
        with viewer.lock():
            viewer.user_scn.ngeom = 0
            draw_overlay(viewer.user_scn, _overlay(plant, controller, drawn))
        viewer.sync()
        if realtime:
            ahead = (plant.time - t0) - (time.perf_counter() - wall0)
            if keys.paused:
                time.sleep(period)
                wall0 += period  # a pause does not make the run late
            elif ahead > 0.0:
                time.sleep(ahead)
    return stepped


def view(
    plant: Any,
    controller: Any,
    pushes: Sequence[PushConfig],
    apply_push: Callable[[PushConfig, float], None],
    *,
    duration: float,
) -> int:
    """Open MuJoCo's passive viewer on ``plant`` and run :func:`view_loop` in it (needs a
    display); returns the ticks stepped."""
    import mujoco.viewer

    keys = ViewerKeys()
    with mujoco.viewer.launch_passive(plant.model, plant.data, key_callback=keys) as viewer:
        return view_loop(viewer, plant, controller, pushes, apply_push, keys, duration=duration)
