"""The frames the device cost model prices: real renders of the bench scenes, recorded.

One description of the frame: the passes and programs of every priced frame come from the
renderer's planner (:func:`andar_py.render.plan.plan`), run through the profile-guarded
:class:`~andar_py.device.DeviceContext`, whose trace records every bind, clear, upload and draw
with its measured fragment count and the shader validator's cycles per fragment. Nothing here
builds a trace by hand, and nothing substitutes other numbers when the validator, glslang or the
renderer fails: their error reaches the caller.

A recorded frame is the *second* render of a scene on a renderer (the first creates programs,
textures and framebuffers once; the paper's frame rates are steady-state rates), in emulate
mode, at the profile's display size, the camera frame stretched over it (``camera_size`` in the
trace's meta) and the camera resized to match. The renderer's final read of the screen stands in
for the display and is not in the trace.
"""

from __future__ import annotations

from typing import Any

from ..device import DeviceProfile, load_profile
from ..device.trace import FrameTrace
from ..errors import ConfigError
from ..render import PassOrder, Renderer
from ..render.plan import planned_order
from ..scene import Scene
from .scenes import EFFECTS, bench_frame, bench_scene

__all__ = ["EFFECTS", "Workbench", "bench_trace", "planned_order", "record_trace"]

_MODE = "emulate"  # what the device did, as users' renders default to


class Workbench:
    """Renderers kept alive across recordings: one per (profile, size), in emulate mode.

    Parameters
    ----------
    ctx : moderngl.Context, optional
        Share this context between the renderers (each rebinds its own state at every frame);
        default: each renderer makes (and releases) its own headless EGL context.

    Use as a context manager, or call :meth:`close`.
    """

    def __init__(self, *, ctx: Any = None) -> None:
        self._ctx = ctx
        self._renderers: dict[tuple[str, tuple[int, ...]], Renderer] = {}

    def renderer(
        self, profile: DeviceProfile | str, size: tuple[int, int] | None = None
    ) -> Renderer:
        """The renderer for ``profile`` at ``size`` (default: the profile's display size).

        Raises
        ------
        ConfigError
            ``size`` is not two integers in range (the :class:`~andar_py.render.Renderer`'s
            own check, ``andar_py.limits.MAX_RENDER_SIZE_PX``).
        """
        p = load_profile(profile)
        wanted = p.display.size if size is None else size
        try:
            r = self._renderers.get((p.name, tuple(wanted)))
        except TypeError:  # not a pair of numbers: the Renderer below says what is wrong
            r = None
        if r is None:
            r = Renderer(p, wanted, _MODE, ctx=self._ctx)
            self._renderers[(p.name, r.size)] = r
        return r

    def record(
        self,
        scene: Scene,
        profile: DeviceProfile | str,
        *,
        frame: Any = None,
        tracking: Any = None,
        camera: Any = None,
        order: PassOrder | str | None = None,
    ) -> FrameTrace:
        """The steady-state trace of ``scene`` rendered under ``profile`` at its display size.

        Parameters
        ----------
        scene : Scene
        profile : DeviceProfile or str
        frame : (H, W, 3) uint8 BGR, optional
            Camera frame; default :func:`bench_frame`'s (with its tracking).
        tracking : TrackingResult, optional
            Poses for ``frame`` (required with ``frame``).
        camera : CameraParams, optional
            Default ``tracking.camera``; resized to the display either way.
        order : {"fbo_first", "paper"}, optional
            Force the pass order; default the planner's for the profile (tiler: FBOs first).

        Returns
        -------
        FrameTrace
            The second of two renders; meta adds ``source="render"``, ``scene`` (its source)
            and ``order`` (the order that ran).
        """
        p = load_profile(profile)
        if (frame is None) != (tracking is None):
            raise ConfigError("record: give both frame and tracking, or neither")
        if frame is None:
            frame, tracking = bench_frame()
        ran = planned_order(p, order)
        r = self.renderer(p)
        r.render(scene, frame, tracking, camera=camera, order=ran.value)  # creates resources
        out = r.render(scene, frame, tracking, camera=camera, order=ran.value)
        return out.trace.with_meta(source="render", scene=scene.source, order=ran.value)

    def close(self) -> None:
        """Release every renderer (and its context)."""
        renderers, self._renderers = list(self._renderers.values()), {}
        for r in renderers:
            r.close()

    def __enter__(self) -> Workbench:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def record_trace(
    scene: Scene,
    profile: DeviceProfile | str,
    *,
    order: PassOrder | str | None = None,
    bench: Workbench | None = None,
    **frame: Any,
) -> FrameTrace:
    """:meth:`Workbench.record` on ``bench``, or on a workbench made (and closed) for it.

    ``frame`` passes ``frame=``, ``tracking=`` and ``camera=`` through.
    """
    if bench is not None:
        return bench.record(scene, profile, order=order, **frame)
    with Workbench() as own:
        return own.record(scene, profile, order=order, **frame)


def bench_trace(
    effect: str,
    profile: DeviceProfile | str,
    *,
    order: PassOrder | str | None = None,
    shadows: bool = False,
    bench: Workbench | None = None,
) -> FrameTrace:
    """The recorded frame of bench ``effect`` on ``profile`` (see the module docstring).

    Parameters
    ----------
    effect : str
        One of :data:`EFFECTS`.
    profile : DeviceProfile or str
    order : {"fbo_first", "paper"}, optional
        Force the pass order (default: the planner's for the profile).
    shadows : bool
        With the contact shadow pass.
    bench : Workbench, optional
        Reuse its renderers (default: a workbench for this one call).

    Returns
    -------
    FrameTrace
        Meta also holds ``effect`` and ``shadows``.
    """
    scene = bench_scene(effect, shadows=shadows)
    trace = record_trace(scene, profile, order=order, bench=bench)
    return trace.with_meta(effect=effect, shadows=bool(shadows))
