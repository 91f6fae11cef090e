"""Video of a run: MuJoCo's offscreen renderer, the balance layer drawn on the floor, H.264 MP4.

Frames are rendered headless (MuJoCo's ``Renderer`` on an EGL or OSMesa context, chosen by
:func:`select_headless_gl` before MuJoCo is imported) at a fixed rate of *simulated* time, so the
file plays at real-time speed. Every frame adds, on the ground plane, the geometry of Fig. 7 (c)
in its colours: the support polygon (white) and the stability zone (white, thinner), the
ICP (blue), the desired COP (red), the measured COP (black), and each acting push as an arrow
along its force ending at its point of application (orange). A tracking camera follows the base.

Rendering only reads ``MjData`` (``mjv_updateScene``): the run's results are the same with and
without a video (checked by ``tests/report/test_video.py``). Encoding uses ``imageio`` with the
ffmpeg binary of ``imageio-ffmpeg`` (optional extra ``wbc[video]``).
"""

from __future__ import annotations

import os
import subprocess
import sys
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import TracebackType
from typing import TYPE_CHECKING, Any

import numpy as np

from wbc.exceptions import WbcError

if TYPE_CHECKING:
    import mujoco

__all__ = [
    "Arrow",
    "Overlay",
    "VideoWriter",
    "balance_overlay",
    "draw_overlay",
    "push_arrow",
    "select_headless_gl",
]

#: Colours (RGBA) of Fig. 7 (c) where the floor allows: ICP blue (tab:blue), desired COP red
#: (tab:red), measured COP black, pushes orange (Fig. 7's push colour); SP and SZ white (Fig. 7
#: colours them by phase, which a grey floor would hide).
SP_RGBA = (1.0, 1.0, 1.0, 1.0)
ICP_RGBA = (0.12, 0.47, 0.71, 1.0)
COP_D_RGBA = (0.84, 0.15, 0.16, 1.0)
COP_RGBA = (0.0, 0.0, 0.0, 1.0)
PUSH_RGBA = (1.0, 0.5, 0.05, 1.0)
#: Height of the floor drawings above the ground [m]: above the soles (2 cm thick), which would
#: hide the support polygon's edges.
FLOOR_Z = 0.025
#: Newtons per metre of a push arrow.
ARROW_SCALE = 250.0

_PROBE = (
    "import mujoco\n"
    'm = mujoco.MjModel.from_xml_string(\'<mujoco><worldbody><geom size=".1"/></worldbody>'
    "</mujoco>')\n"
    "mujoco.Renderer(m, 16, 16).render()\n"
)


def select_headless_gl() -> str:
    """Choose MuJoCo's headless OpenGL backend for this process: ``MUJOCO_GL`` if set, else the
    first of EGL and OSMesa that renders in a probe subprocess. Must run before ``mujoco`` is
    imported (MuJoCo reads ``MUJOCO_GL`` once, at import).

    Returns:
        The backend name.

    Raises:
        WbcError: neither works (one line naming what each probe reported).
    """
    chosen = os.environ.get("MUJOCO_GL")
    if chosen:
        return chosen
    if "mujoco" in sys.modules:
        raise WbcError("video: MuJoCo was imported before the OpenGL backend was chosen")
    failures = []
    for backend in ("egl", "osmesa"):
        env = {**os.environ, "MUJOCO_GL": backend}
        probe = subprocess.run(
            [sys.executable, "-c", _PROBE], env=env, capture_output=True, text=True, timeout=60
        )
        if probe.returncode == 0:
            os.environ["MUJOCO_GL"] = backend
            return backend
        last = (probe.stderr.strip().splitlines() or ["exit status " + str(probe.returncode)])[-1]
        failures.append(f"{backend}: {last}")
    raise WbcError(
        "video: no headless OpenGL (" + "; ".join(failures) + "); install the EGL (libegl1) or "
        "OSMesa (libosmesa6) library, or set MUJOCO_GL"
    )


@dataclass(frozen=True)
class Arrow:
    """A push drawn as an arrow: its point of application (3,) [m] and force (3,) [N], world."""

    origin: np.ndarray
    force: np.ndarray


@dataclass(frozen=True)
class Overlay:
    """What one frame draws on the floor (world x, y [m]); None: not drawn.

    Attributes:
        sp, sz: support polygon and stability zone vertices (n, 2).
        icp, cop_d, cop: ICP, desired COP, measured COP (2,).
        arrows: the pushes acting at this frame.
    """

    sp: np.ndarray | None = None
    sz: np.ndarray | None = None
    icp: np.ndarray | None = None
    cop_d: np.ndarray | None = None
    cop: np.ndarray | None = None
    arrows: Sequence[Arrow] = field(default_factory=tuple)


def push_arrow(
    data: mujoco.MjData, body_id: int, point: Sequence[float], force: Sequence[float]
) -> Arrow:
    """The arrow of a push on body ``body_id`` at ``point`` (body frame [m]) with world ``force``
    [N], at the body's current pose in ``data``."""
    rotation = data.xmat[body_id].reshape(3, 3)
    origin = data.xpos[body_id] + rotation @ np.asarray(point, float)
    return Arrow(origin=origin.copy(), force=np.asarray(force, float))


def balance_overlay(balance: Any | None, cop_xy: np.ndarray, arrows: Sequence[Arrow]) -> Overlay:
    """A frame's overlay from the balance layer's last output (``sp``, ``sz``, ``icp``,
    ``cop_d``; None for a controller without one), the measured COP and the pushes' arrows."""
    cop = np.asarray(cop_xy, float)[:2]
    if balance is None:
        return Overlay(cop=cop, arrows=tuple(arrows))
    return Overlay(
        sp=balance.sp.vertices,
        sz=balance.sz.vertices,
        icp=balance.icp,
        cop_d=balance.cop_d,
        cop=cop,
        arrows=tuple(arrows),
    )


class VideoWriter:
    """Renders frames of a MuJoCo model at ``fps`` of simulated time into an MP4.

    Args:
        model, data: the plant's MuJoCo model and data (read only).
        path: the MP4 file to write.
        track_body: body id the camera tracks.
        fps: frames per second of simulated time (and of the file: real-time speed).
        size: (width, height) [px].

    Raises:
        WbcError: imageio/imageio-ffmpeg missing, or MuJoCo cannot render here.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        path: Path,
        *,
        track_body: int,
        fps: int = 30,
        size: tuple[int, int] = (640, 480),
    ) -> None:
        import mujoco

        try:
            import imageio.v2 as imageio
        except ImportError as exc:  # an optional dependency
            raise WbcError(
                "video: needs imageio and imageio-ffmpeg: pip install 'wbc[video]'"
            ) from exc
        self.model, self.data, self.path, self.fps = model, data, path, fps
        width, height = size
        model.vis.global_.offwidth = max(model.vis.global_.offwidth, width)
        model.vis.global_.offheight = max(model.vis.global_.offheight, height)
        try:
            self._renderer = mujoco.Renderer(model, height, width)
        except Exception as exc:  # MuJoCo raises its own FatalError/RuntimeError types
            raise WbcError(f"video: MuJoCo cannot render here: {exc}") from exc
        camera = mujoco.MjvCamera()
        camera.type = mujoco.mjtCamera.mjCAMERA_TRACKING
        camera.trackbodyid = track_body
        camera.distance, camera.azimuth, camera.elevation = 3.0, 60.0, -25.0  # behind-left
        self._camera = camera
        path.parent.mkdir(parents=True, exist_ok=True)
        self._writer: Any = imageio.get_writer(
            str(path), fps=fps, codec="libx264", pixelformat="yuv420p", macro_block_size=16
        )
        self.frames = 0
        self._next_t = 0.0

    def due(self, t: float) -> bool:
        """Whether the frame for simulated time ``t`` [s] is due (one per 1/fps, from the first
        call's time)."""
        if self.frames == 0:
            self._next_t = t
        return t + 1e-9 >= self._next_t

    def add_frame(self, t: float, overlay: Overlay) -> np.ndarray:
        """Render the current ``data`` with ``overlay`` as the frame of time ``t``; returns the
        image (height, width, 3) uint8."""
        renderer = self._renderer
        renderer.update_scene(self.data, camera=self._camera)
        draw_overlay(renderer.scene, overlay)
        image = renderer.render()
        self._writer.append_data(image)
        self.frames += 1
        self._next_t = t + 1.0 / self.fps
        return image

    def close(self) -> None:
        """Finish the MP4 and free the renderer."""
        if self._writer is not None:
            self._writer.close()
            self._writer = None
        self._renderer.close()

    def __enter__(self) -> VideoWriter:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()


def draw_overlay(scene: mujoco.MjvScene, overlay: Overlay) -> None:
    """Add ``overlay``'s geoms to ``scene`` (after ``mjv_updateScene``; a viewer's
    ``user_scn`` too): polygons as capsules just above the soles, points as spheres, pushes as
    arrows ending at their point of application. Geoms beyond the scene's capacity are dropped."""
    import mujoco

    if overlay.sp is not None:
        _polygon(scene, overlay.sp, 0.008, SP_RGBA)
    if overlay.sz is not None:
        _polygon(scene, overlay.sz, 0.004, SP_RGBA)
    for point, radius, rgba in (
        (overlay.icp, 0.02, ICP_RGBA),
        (overlay.cop_d, 0.02, COP_D_RGBA),
        (overlay.cop, 0.014, COP_RGBA),
    ):
        if point is not None and bool(np.all(np.isfinite(point))):
            _sphere(scene, point, radius, rgba)
    for arrow in overlay.arrows:
        tip = arrow.origin - arrow.force / ARROW_SCALE  # the arrow points at the body
        _connector(scene, mujoco.mjtGeom.mjGEOM_ARROW, 0.04, tip, arrow.origin, PUSH_RGBA)


def _new_geom(scene: mujoco.MjvScene) -> Any | None:
    if scene.ngeom >= scene.maxgeom:
        return None
    geom = scene.geoms[scene.ngeom]
    scene.ngeom += 1
    return geom


def _sphere(scene: mujoco.MjvScene, xy: np.ndarray, radius: float, rgba: tuple[float, ...]) -> None:
    import mujoco

    geom = _new_geom(scene)
    if geom is None:
        return
    position = np.array([xy[0], xy[1], FLOOR_Z])
    size = np.array([radius, 0.0, 0.0])
    identity = np.eye(3).reshape(-1)
    mujoco.mjv_initGeom(
        geom, mujoco.mjtGeom.mjGEOM_SPHERE, size, position, identity, np.asarray(rgba, np.float32)
    )


def _polygon(
    scene: mujoco.MjvScene, vertices: np.ndarray, width: float, rgba: tuple[float, ...]
) -> None:
    import mujoco

    points = np.asarray(vertices, float).reshape(-1, 2)
    for a, b in zip(points, np.roll(points, -1, axis=0), strict=True):
        start, end = np.append(a, FLOOR_Z), np.append(b, FLOOR_Z)
        _connector(scene, mujoco.mjtGeom.mjGEOM_CAPSULE, width, start, end, rgba)


def _connector(
    scene: mujoco.MjvScene,
    kind: int,
    width: float,
    start: np.ndarray,
    end: np.ndarray,
    rgba: tuple[float, ...],
) -> None:
    import mujoco

    if float(np.linalg.norm(end - start)) < 1e-9:
        return
    geom = _new_geom(scene)
    if geom is None:
        return
    identity = np.eye(3).reshape(-1)
    rgba32 = np.asarray(rgba, np.float32)
    mujoco.mjv_initGeom(geom, kind, np.zeros(3), np.zeros(3), identity, rgba32)
    mujoco.mjv_connector(geom, kind, width, np.asarray(start, float), np.asarray(end, float))
