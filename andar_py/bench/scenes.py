"""Recorded traces of real renders for the device cost model (``andar bench devices``).

:func:`bench_trace` renders one effect on the bundled Hiro frame under a profile, with the
pass order forced, and returns the frame's :class:`~andar_py.device.FrameTrace`.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

from ..errors import ConfigError

__all__ = ["BENCH_EFFECTS", "bench_trace"]

_SPHERE = {"primitive": "sphere", "radius": 30, "segments": 48, "rings": 24}

#: Effect → the scene's one object (None: background only).
BENCH_EFFECTS: dict[str, dict[str, Any] | None] = {
    "background": None,
    "diffuse": {"type": "diffuse"},
    "reflection": {"type": "reflection"},
    "refraction": {"type": "refraction"},
}


def bench_scene(effect: str) -> Any:
    """The one-sphere scene of ``effect`` (cube faces 256, as the benchmarks use)."""
    from ..scene import Scene

    if effect not in BENCH_EFFECTS:
        raise ConfigError(f"effect must be one of {list(BENCH_EFFECTS)}, got {effect!r}")
    material = BENCH_EFFECTS[effect]
    objects = []
    if material is not None:
        objects.append(
            {
                "name": effect,
                "mesh": _SPHERE,
                "transform": {"translate": [0, 0, 30]},
                "material": material,
            }
        )
    return Scene.from_dict(
        {"render": {"cube_face": 256}, "objects": objects}, source=f"<bench:{effect}>"
    )


@lru_cache(maxsize=1)
def bench_frame() -> tuple[Any, Any]:
    """The bundled Hiro frame, (H, W, 3) uint8 BGR, and its ground-truth TrackingResult."""
    from ..geometry import modelview_from_pose
    from ..tracking import MarkerPose, TrackingResult
    from .synth import default_camera, default_frame

    synth = default_frame()
    cam = default_camera()
    mv = modelview_from_pose(synth.rotation, synth.translation)
    pose = MarkerPose("hiro", 1.0, synth.corners, synth.rotation, synth.translation, mv, 0.0)
    h, w = synth.image.shape[:2]
    return synth.image, TrackingResult((pose,), w, h, 0.0, cam)


def bench_trace(effect: str, profile: Any, *, order: str = "fbo_first", ctx: Any = None) -> Any:
    """The trace of one real frame of ``effect`` on ``profile``.

    Parameters
    ----------
    effect : {"background", "diffuse", "reflection", "refraction"}
        One sphere on the Hiro marker with that material (or none).
    profile : DeviceProfile or str
        Rendered at the profile's display size, the 640x480 camera frame stretched to it
        (``camera_size`` in the trace's meta).
    order : {"fbo_first", "paper"}
        Every FBO pass before the screen draw, or the background first (the paper's app).
    ctx : moderngl.Context, optional
        Share a context; default a new headless one (released afterwards).

    Returns
    -------
    FrameTrace
    """
    from ..device import load_profile
    from ..render import Renderer

    p = load_profile(profile)
    scene = bench_scene(effect)
    frame, tracking = bench_frame()
    with Renderer(p, p.display.size, "emulate", ctx=ctx) as r:
        return r.render(scene, frame, tracking, order=order).trace
