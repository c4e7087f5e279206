"""Renderer: a scene on a tracked camera frame, under a device profile."""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .. import limits
from .._io import brief
from ..camera import CameraParams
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
        w, h = size
    except (TypeError, ValueError):
        raise ConfigError(
            f"size must be (width, height), got {brief(size)}", key="size", value=size
        ) from None
    limit = limits.MAX_RENDER_SIZE_PX
    if not all(isinstance(v, (int, np.integer)) and not isinstance(v, bool) for v in (w, h)):
        raise ConfigError(f"size must be two integers, got {brief(size)}", key="size", value=size)
    if not (2 <= w <= limit and 2 <= h <= limit):
        raise ConfigError(
            f"size must be two integers in [2, {limit}] (andar_py.limits.MAX_RENDER_SIZE_PX), "
            f"got {brief(size)}",
            key="size",
            value=size,
        )
    return int(w), int(h)


def _check_device(device: Any) -> None:
    from ..profiles import DeviceProfile

    if not isinstance(device, (str, os.PathLike, DeviceProfile)):
        raise ConfigError(
            "device must be a profile name ('droid', 'harmony', 'xoom', 'es2-minimum', "
            f"'desktop'), a profile YAML path or a DeviceProfile, got {brief(device)}",
            key="device",
            value=device,
        )


def _check_scene(scene: Any) -> None:
    if not isinstance(scene, Scene):
        raise ConfigError(
            f"scene must be a Scene, got {type(scene).__name__}", key="scene", value=scene
        )


def _check_camera(camera: Any, name: str) -> None:
    if camera is not None and not isinstance(camera, CameraParams):
        raise ConfigError(
            f"{name} must be a CameraParams or None, got {brief(camera)}", key=name, value=camera
        )


def _check_tracking(tracking: Any) -> None:
    if tracking is not None and not callable(getattr(tracking, "get", None)):
        raise ConfigError(
            "tracking must be a TrackingResult (anything whose get(marker) returns a pose with "
            f".modelview) or None, got {brief(tracking)}",
            key="tracking",
            value=tracking,
        )
    _check_camera(getattr(tracking, "camera", None), "tracking.camera")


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

    Raises
    ------
    ConfigError
        A wrong argument (type or value), naming it; raised before any GL context exists.
    ProfileError
        ``device`` names no known profile.
    RenderError
        No EGL context could be created (the message holds what the driver said and how to
        fix it).

    A renderer holds GL objects until :meth:`close` (or the end of a ``with`` block);
    closing is idempotent, and :meth:`render` after it raises RenderError.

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

        self._closed = False
        self.size = _size(size)
        _check_device(device)
        self.profile = load_profile(device)
        # DeviceContext checks mode and ctx before it creates a GL context
        self.device = DeviceContext(self.profile, mode, size=self.size, ctx=ctx)
        self.gpu = RenderContext(self.device)

    @property
    def mode(self) -> str:
        return str(self.device.mode.value)

    @property
    def closed(self) -> bool:
        """True once :meth:`close` ran (the renderer can no longer render)."""
        return self._closed

    def close(self) -> None:
        """Release the GL objects (and the context, if this renderer created it).

        Closing twice, or inside a ``with`` block that closes again, does nothing.
        """
        if self._closed:
            return
        self._closed = True
        self.device.release()

    def __enter__(self) -> Renderer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _check_open(self, call: str) -> None:
        if self._closed:
            raise RenderError(
                f"{call}: this Renderer ({self.profile.name!r}) was closed; create a new "
                "Renderer to render again"
            )

    def _camera(self, camera: Any, tracking: Any, scene: Scene) -> Any:
        _check_camera(camera, "camera")
        _check_tracking(tracking)
        cam = camera if camera is not None else getattr(tracking, "camera", None)
        if cam is None:
            if scene.objects:
                raise RenderError(
                    "render: no camera (pass camera=CameraParams or a TrackingResult with .camera)"
                )
            return CameraParams.from_fov(self.size[0], self.size[1], 60.0)
        if (cam.width, cam.height) != self.size:
            cam = cam.resized(*self.size)
        return cam

    def plan(self, scene: Scene, tracking: Any, *, camera: Any = None) -> list[Any]:
        """The passes :meth:`render` would run (see :func:`andar_py.render.plan.plan`)."""
        _check_scene(scene)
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

        Raises
        ------
        ConfigError
            A wrong argument (``scene``, ``frame``, ``tracking``, ``camera``...), naming it.
        RenderError
            The renderer was closed, or the scene has objects and no camera is known.
        """
        from ..camera import FAR_MM, NEAR_MM

        self._check_open("render()")
        _check_scene(scene)
        if not isinstance(keep_intermediates, bool):
            raise ConfigError(
                f"keep_intermediates must be True or False, got {brief(keep_intermediates)}",
                key="keep_intermediates",
                value=keep_intermediates,
            )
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
