"""A run's video: a :class:`~wbc.report.video.VideoWriter` fed by the plant after every step.

:func:`attach_video` registers an observer on the plant (``plant.observers``) that renders a
frame whenever one is due (30 per simulated second) with the balance layer's last output
(support polygon, stability zone, ICP, desired COP), the measured COP and the pushes acting
during the step just taken. It reads the plant and the controller and changes neither.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, Protocol

from wbc.config.scenario import PushConfig
from wbc.report.video import VideoWriter, balance_overlay, push_arrow

__all__ = ["VIDEO_FILE", "attach_video"]

#: The video's name in a run's output folder (``wbc run --video`` without a path).
VIDEO_FILE = "video.mp4"


class _State(Protocol):
    t: float
    contacts: Any


class _Plant(Protocol):
    model: Any
    data: Any
    period: float
    observers: list[Callable[[Any], None]]


def attach_video(
    plant: _Plant,
    controller: Any,
    pushes: Sequence[PushConfig],
    path: Path,
    *,
    track_body: str,
    fps: int = 30,
    size: tuple[int, int] = (640, 480),
) -> VideoWriter:
    """Start a video of ``plant`` (its next steps) into ``path``; close the returned writer at
    the end of the run.

    Args:
        plant: the MuJoCo plant (``model``, ``data``, ``period``, ``observers``).
        controller: the scenario's controller; a balance controller (``.controller`` with
            ``last_balance``) gets the Fig. 7 (c) overlays, any other only the pushes and COP.
        pushes: the scenario's pushes (body, point in the body frame, world force, window).
        path: the MP4 file.
        track_body: the body the camera follows (the robot's base).
        fps, size: frame rate [1/s] and (width, height) [px].
    """
    import mujoco

    model, data = plant.model, plant.data
    body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, track_body)
    writer = VideoWriter(model, data, path, track_body=max(body, 0), fps=fps, size=size)
    push_bodies = [(mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, p.body), p) for p in pushes]
    half_tick = 0.5 * plant.period
    balance_of = getattr(controller, "controller", None)

    def observe(state: _State) -> None:
        if not writer.due(state.t):
            return
        mid = state.t - half_tick  # the step just taken
        arrows = [
            push_arrow(data, body_id, push.point, push.force)
            for body_id, push in push_bodies
            if body_id >= 0 and push.start <= mid < push.end
        ]
        balance = getattr(balance_of, "last_balance", None)
        overlay = balance_overlay(balance, state.contacts.cop_world, arrows)
        writer.add_frame(state.t, overlay)

    plant.observers.append(observe)
    return writer
