"""Renderer: a scene on a tracked camera frame, under a device profile."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import ConfigError, RenderError
from ..scene import Scene
from .constants import RENDER_SIZE
from .context import RenderContext
from .frames import YuvPlanes, check_frame
from .plan import pass_names, plan, resolve_depth_mode
from .state import FrameState

__all__ = ["Frame", "Renderer"]


@dataclass(frozen=True, eq=False)
class Frame:
    """One rendered frame.

    Attributes
    ----------
    image : (H, W, 3) uint8
        BGR, origin top-left (OpenCV order).
    trace : FrameTrace
        Every GL event of the frame (for :func:`andar_py.device.estimate`).
    stats : dict
        ``passes`` (names in order), ``fragments``, ``trace_events``, ``depth_mode``,
        ``ssbb`` (per marker, image px), ``visible`` (object names), ``warnings``.
    intermediates : mapping
        With ``keep_intermediates=True``: ``cube[<marker>]`` (6, N, N, 3) uint8 RGB faces in
        GL order (rows t = 0 first), ``back_normal[<obj>]`` (H, W, 4) uint8,
        ``back_depth[<obj>]`` (H, W, 4) uint8 packed or (H, W) float32 depth-texture values
        (rows t = 0 first, i.e. bottom-up).
    """

    image: np.ndarray
    trace: Any
    stats: dict[str, Any]
    intermediates: Mapping[str, np.ndarray] = field(default_factory=dict)

    @property
    def passes(self) -> list[str]:
        return list(self.stats.get("passes", []))


def _size(size: Any) -> tuple[int, int]:
    try:
        w, h = (int(v) for v in size)
    except (TypeError, ValueError):
        raise ConfigError(f"size must be (width, height), got {size!r}") from None
    if not (2 <= w <= 8192 and 2 <= h <= 8192) or tuple(size) != (w, h):
        raise ConfigError(f"size must be two integers in [2, 8192], got {size!r}")
    return w, h


class Renderer:
    """Renders scenes on camera frames through a profile-guarded DeviceContext.

    Parameters
    ----------
    device : str or DeviceProfile
        ``"droid"``, ``"harmony"``, ``"xoom"``, ``"es2-minimum"``, ``"desktop"`` or a profile.
    size : (width, height)
        Screen size, px (default 640x480, the paper's preview size).
    mode : {"emulate", "strict"}
        Emulate reproduces what the device did (e.g. black depth textures on Tegra 2);
        strict raises ProfileViolation instead.
    ctx : moderngl.Context, optional
        Share an existing context (tests); default a new headless EGL context.

    Examples
    --------
    >>> r = Renderer(device="xoom", size=(640, 480))                 # doctest: +SKIP
    >>> out = r.render(scene, frame_bgr, tracker.process(frame_bgr))  # doctest: +SKIP
    >>> out.image.shape, out.passes                                   # doctest: +SKIP
    ((480, 640, 3), ['background', 'ssbb[hiro]', 'cube_map[hiro]', 'reflection[ball]'])
    """

    def __init__(
        self,
        device: Any = "xoom",
        size: tuple[int, int] = RENDER_SIZE,
        mode: str = "emulate",
        *,
        ctx: Any = None,
    ) -> None:
        from ..device import DeviceContext, load_profile

        self.size = _size(size)
        self.profile = load_profile(device)
        self.device = DeviceContext(self.profile, mode, size=self.size, ctx=ctx)
        self.gpu = RenderContext(self.device)

    @property
    def mode(self) -> str:
        return str(self.device.mode.value)

    def close(self) -> None:
        """Release the GL objects (and the context, if this renderer created it)."""
        self.device.release()

    def __enter__(self) -> Renderer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _camera(self, camera: Any, tracking: Any, scene: Scene) -> Any:
        cam = camera if camera is not None else getattr(tracking, "camera", None)
        if cam is None:
            if scene.objects:
                raise RenderError(
                    "render: no camera (pass camera=CameraParams or a TrackingResult with .camera)"
                )
            from ..camera import CameraParams

            return CameraParams.from_fov(self.size[0], self.size[1], 60.0)
        if (cam.width, cam.height) != self.size:
            cam = cam.resized(*self.size)
        return cam

    def plan(self, scene: Scene, tracking: Any, *, camera: Any = None) -> list[Any]:
        """The passes :meth:`render` would run (see :func:`andar_py.render.plan.plan`)."""
        cam = self._camera(camera, tracking, scene)
        proj = cam.gl_projection(viewport_exact=True)
        return plan(scene, tracking, cam, self.profile, self.size, projection=proj)

    def render(
        self,
        scene: Scene,
        frame: Any,
        tracking: Any,
        *,
        camera: Any = None,
        keep_intermediates: bool = False,
        order: str | None = None,
    ) -> Frame:
        """Render ``scene`` over ``frame`` with the poses in ``tracking``.

        Parameters
        ----------
        scene : Scene
        frame : (H, W, 3) uint8 BGR, (H, W) uint8 gray, or YuvPlanes
            Drawn stretched to the render size.
        tracking : TrackingResult
            Marker poses (``get(name)`` → MarkerPose with ``modelview``); untracked
            markers' objects are not drawn.
        camera : CameraParams, optional
            Default ``tracking.camera``; resized to the render size either way.
        keep_intermediates : bool
            Read cube maps and back-face textures back into :attr:`Frame.intermediates`.
        order : {"fbo_first", "paper"}, optional
            Override the pass order the profile implies (see :func:`~andar_py.render.plan.plan`).

        Returns
        -------
        Frame
        """
        from ..camera import FAR_MM, NEAR_MM

        if not isinstance(scene, Scene):
            raise ConfigError(f"scene must be a Scene, got {type(scene).__name__}")
        frame = check_frame(frame)
        cam = self._camera(camera, tracking, scene)
        proj = cam.gl_projection(NEAR_MM, FAR_MM, viewport_exact=True)
        if not np.all(np.isfinite(proj)):
            raise RenderError("render: non-finite projection")
        passes = plan(scene, tracking, cam, self.profile, self.size, projection=proj, order=order)
        dev = self.device
        dev.begin_frame(
            camera_size=frame.size if isinstance(frame, YuvPlanes) else frame.shape[1::-1]
        )
        state = FrameState(
            gpu=self.gpu,
            projection=proj,
            size=self.size,
            clip=(float(NEAR_MM), float(FAR_MM)),
            options=scene.options,
            depth_mode=resolve_depth_mode(scene.options.depth, self.profile),
            camera_defines=frame.defines if isinstance(frame, YuvPlanes) else {},
            keep_intermediates=keep_intermediates,
        )
        state.resources["camera"] = self.gpu.upload_camera(frame)
        for p in passes:
            p.run(state)
        image = self.gpu.read_screen()
        trace = dev.end_frame()
        names = pass_names(passes)
        stats: dict[str, Any] = {
            "passes": names,
            "fragments": int(trace.fragments),
            "trace_events": len(trace),
            "depth_mode": state.depth_mode.value,
            "device": self.profile.name,
            "mode": self.mode,
            "visible": sorted(
                {getattr(p, "subject", "") for p in passes if hasattr(p, "draw")} - {""}
            ),
            "warnings": [f"{w.rule}: {w.call}" for w in trace.warnings],
            **state.stats,
        }
        return Frame(image, trace, stats, dict(state.intermediates))
