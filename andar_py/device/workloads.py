"""Hand-built traces of the paper's effects, for calibration and ``andar bench devices``.

Each trace is what one frame of AndAR with the paper's shaders issues, built event by event with
:class:`~andar_py.device.TraceBuilder` at a device's screen size:

``background``  camera-frame upload + the camera image as a full-screen quad
``diffuse``     + one Lambert-shaded object
``reflection``  + the Ropinski cube map folded from the camera image into six faces (one FBO)
                  + the reflective object (the paper's measured effect)
``refraction``  + the cube map, a back-face pass into a screen-sized FBO (depth packed into
                  RGBA8, or a depth texture where the profile has one) + the refractive object

Fragment counts are computed from the workload's geometry (constants below); cycles per
fragment and texture lookups come from the shader validator's static count of the shipped
programs on each profile (``andar_py.glsl.analyze_program``), or :data:`FALLBACK_PROGRAM_COST`
where it cannot run.

``order="paper"`` draws the background to the screen before building the cube map (the order
the paper first used, which stalls a tiler); ``order="fbo_first"`` builds every FBO pass first
(the order the paper later corrected to, and the one the renderer plans on tilers).

When :mod:`andar_py.render` provides ``bench_trace(effect, profile, *, order)`` (a real render
of the bench scene under that profile), :func:`bench_trace` uses it instead; set
``prefer_render=False`` to force the hand-built traces.
"""

from __future__ import annotations

import importlib
import math
from collections.abc import Mapping
from types import MappingProxyType
from typing import Any, Literal

from ..profiles import DeviceProfile, load_profile
from .trace import SCREEN, FrameTrace, TraceBuilder

__all__ = [
    "CALIBRATION_DEVICES",
    "CAMERA_SIZE",
    "CUBE_FACE_PX",
    "EFFECTS",
    "FALLBACK_PROGRAM_COST",
    "FRONT_FAN_TRIANGLES",
    "OBJECT_COVERAGE",
    "OBJECT_TRIANGLES",
    "bench_trace",
    "effect_trace",
    "fit_calibration",
    "program_cost",
    "reflection_traces",
]

EFFECTS: tuple[str, ...] = ("background", "diffuse", "reflection", "refraction")
Order = Literal["paper", "fbo_first"]
#: Devices with a paper figure for the reflection effect.
CALIBRATION_DEVICES: tuple[str, ...] = ("droid", "harmony", "xoom")

CAMERA_SIZE = (640, 480)  # px, AndAR's preview / camera_para.dat size, uploaded as RGB8
CUBE_FACE_PX = 256  # texels per cube-face side
#: Fraction of the screen the object covers: the renderer's benchmark scene (a 30 mm sphere on
#: the 80 mm Hiro marker of the bundled frame, ``andar_py.bench.scenes_trace``) shades 53,132 of
#: the Xoom's 1,024,000 screen pixels with its reflection pass (5.2 %), measured with a
#: samples-passed query; the hand-built trace uses the same share on every screen.
OBJECT_COVERAGE = 0.052
OBJECT_TRIANGLES = 2000  # triangles of the object mesh
FRONT_FAN_TRIANGLES = 16  # the front face's border fan ("n" triangles, Ropinski)
#: (cycles per fragment, texture lookups per fragment) used when the validator cannot run.
FALLBACK_PROGRAM_COST: Mapping[str, tuple[float, float]] = MappingProxyType(
    {
        "background": (3.0, 1.0),
        "cube_map": (12.0, 1.0),
        "diffuse": (46.0, 0.0),
        "reflection": (30.0, 1.0),
        "refraction_back": (18.0, 0.0),
        "refraction": (145.0, 4.0),
    }
)
_PROGRAM_FILES: Mapping[str, tuple[str, str]] = MappingProxyType(
    {
        "background": ("background.vert", "background.frag"),
        "cube_map": ("cube_map.vert", "cube_map.frag"),
        "diffuse": ("object.vert", "diffuse.frag"),
        "reflection": ("object.vert", "reflection.frag"),
        "refraction_back": ("object.vert", "refraction_back.frag"),
        "refraction": ("object.vert", "refraction.frag"),
    }
)
_COST_CACHE: dict[tuple[str, str, tuple[tuple[str, Any], ...]], tuple[float, float]] = {}


def program_cost(
    program: str, profile: DeviceProfile, defines: Mapping[str, Any] | None = None
) -> tuple[float, float]:
    """(cycles per fragment, texture lookups per fragment) of a shipped program on ``profile``.

    From ``andar_py.glsl.analyze_program`` when the validator can run, else
    :data:`FALLBACK_PROGRAM_COST`.
    """
    key = (program, profile.name, tuple(sorted((defines or {}).items())))
    hit = _COST_CACHE.get(key)
    if hit is not None:
        return hit
    cost = FALLBACK_PROGRAM_COST[program]
    try:
        from ..glsl import analyze_program
        from ..render.programs import load_source

        vert, frag = _PROGRAM_FILES[program]
        report = analyze_program(
            load_source(vert, defines, profile=profile.name),
            load_source(frag, defines, profile=profile.name),
            profile,
        )
        c, t = float(report.cycles_per_fragment), float(report.texture_lookups_per_fragment)
        if math.isfinite(c) and math.isfinite(t) and c > 0:
            cost = (c, t)
    except Exception:  # validator or shaders missing: keep the documented fallback
        pass
    _COST_CACHE[key] = cost
    return cost


def effect_trace(
    effect: str,
    profile: DeviceProfile | str,
    *,
    order: Order = "fbo_first",
    size: tuple[int, int] | None = None,
    camera_size: tuple[int, int] = CAMERA_SIZE,
    cube_face: int = CUBE_FACE_PX,
    coverage: float = OBJECT_COVERAGE,
) -> FrameTrace:
    """A hand-built trace of one frame of ``effect`` on ``profile``.

    Parameters
    ----------
    effect : {"background", "diffuse", "reflection", "refraction"}
    profile : DeviceProfile or str
    order : {"fbo_first", "paper"}
        Where the FBO passes go relative to the screen's background draw.
    size : (int, int), optional
        Screen size; default the profile's display.
    camera_size : (int, int)
        Uploaded camera frame (RGB8) and tracked frame.
    cube_face : int
        Cube-map face side, texels.
    coverage : float
        Fraction of the screen the object covers.
    """
    from ..errors import ConfigError

    if effect not in EFFECTS:
        raise ConfigError(f"effect must be one of {list(EFFECTS)}, got {effect!r}")
    if order not in ("paper", "fbo_first"):
        raise ConfigError(f"order must be 'paper' or 'fbo_first', got {order!r}")
    if not 0.0 <= coverage <= 1.0:
        raise ConfigError(f"coverage must be in [0, 1], got {coverage!r}")
    p = load_profile(profile)
    w, h = size or p.display.size
    screen_px = w * h
    obj_px = round(coverage * screen_px)
    depth_bpp = p.depth_bits // 8
    b = TraceBuilder(
        meta={
            "device": p.name,
            "size": (w, h),
            "camera_size": tuple(camera_size),
            "effect": effect,
            "order": order,
            "source": "hand-built",
        }
    )
    cw, ch = camera_size
    b.upload("camera", cw * ch * 3, "rgb8", (cw, ch))

    def background() -> None:
        b.bind_framebuffer(SCREEN, (w, h), depth_bytes_per_pixel=depth_bpp)
        b.clear()
        c, t = program_cost("background", p)
        b.bind_texture("camera", 0)
        b.draw(
            "background",
            fragments=screen_px,
            cycles_per_fragment=c,
            lookups=t,
            vertices=4,
            primitives=2,
            mode="triangle_strip",
            textures=["camera"],
        )

    def cube_map() -> None:
        c, t = program_cost("cube_map", p)
        b.bind_texture("camera", 0)
        for face in ("+x", "-x", "+y", "-y", "+z", "-z"):
            b.bind_framebuffer(f"cube:{face}", (cube_face, cube_face))
            b.clear(depth=False)
            fan = face == "+z"  # the front face: the outer border in n triangles
            b.draw(
                "cube_map",
                fragments=cube_face * cube_face,
                cycles_per_fragment=c,
                lookups=t,
                vertices=3 * FRONT_FAN_TRIANGLES if fan else 6,
                textures=["camera"],
            )

    def back_pass() -> None:
        packed = not p.depth_texture
        defines = {"DEPTH_PACKED": 1} if packed else {}
        c, t = program_cost("refraction_back", p, defines)
        b.bind_framebuffer("refraction_back", (w, h), depth_bytes_per_pixel=depth_bpp)
        b.clear()
        b.draw(
            "refraction_back",
            fragments=obj_px,
            cycles_per_fragment=c,
            lookups=t,
            vertices=3 * OBJECT_TRIANGLES,
            depth_test=True,
        )

    def obj(program: str, textures: list[str], defines: Mapping[str, Any] | None = None) -> None:
        c, t = program_cost(program, p, defines)
        b.bind_framebuffer(SCREEN, (w, h), depth_bytes_per_pixel=depth_bpp)
        for unit, tex in enumerate(textures):
            b.bind_texture(tex, unit)
        b.draw(
            program,
            fragments=obj_px,
            cycles_per_fragment=c,
            lookups=t,
            vertices=3 * OBJECT_TRIANGLES,
            textures=textures,
            depth_test=True,
        )

    fbo_passes: list[Any] = []
    if effect in ("reflection", "refraction"):
        fbo_passes.append(cube_map)
    if effect == "refraction":
        fbo_passes.append(back_pass)
    if order == "fbo_first":
        for f in fbo_passes:
            f()
        background()
    else:
        background()
        for f in fbo_passes:
            f()
    if effect == "diffuse":
        obj("diffuse", [])
    elif effect == "reflection":
        obj("reflection", ["cube"])
    elif effect == "refraction":
        defines = {"DEPTH_PACKED": 1} if not p.depth_texture else {"DEPTH_TEXTURE": 1}
        obj("refraction", ["cube", "refraction_back"], defines)
    return b.build()


def bench_trace(
    effect: str,
    profile: DeviceProfile | str,
    *,
    order: Order = "fbo_first",
    prefer_render: bool = True,
) -> FrameTrace:
    """The trace ``andar bench devices`` costs: a real render when the renderer offers one.

    Uses ``andar_py.bench.scenes_trace(effect, profile, order=order)`` if that function exists
    (and returns a FrameTrace; a final screen readback, the headless display, is dropped),
    otherwise :func:`effect_trace`.
    """
    p = load_profile(profile)
    if prefer_render:
        hook = _render_hook()
        if hook is not None:
            trace = hook(effect, p, order=order)
            if isinstance(trace, FrameTrace):
                from .cost import without_display_readback

                return without_display_readback(trace)
    return effect_trace(effect, p, order=order)


def _render_hook() -> Any:
    try:
        render = importlib.import_module("andar_py.bench")
    except Exception:
        return None
    return getattr(render, "bench_trace", None)


def reflection_traces(
    order: Order = "fbo_first", *, prefer_render: bool = False
) -> dict[str, FrameTrace]:
    """The paper's reflection workload per calibration device (hand-built by default)."""
    return {
        d: bench_trace("reflection", d, order=order, prefer_render=prefer_render)
        for d in CALIBRATION_DEVICES
    }


def fit_calibration(order: Order = "fbo_first") -> dict[str, float]:
    """Re-derive the calibrated profile numbers from the hand-built reflection traces.

    ``tracking.cycles_per_pixel`` is fitted to the Droid's 3 FPS (its only core is shared by
    the tracking and render threads); ``driver.debug_factor`` to the Harmony's 12 FPS. The
    Xoom's 60 FPS (a vsync cap) is not fitted: it checks the Tegra 2 rates.

    Returns
    -------
    dict
        ``{"droid.tracking.cycles_per_pixel": ..., "harmony.driver.debug_factor": ...}``
    """
    from .cost import PAPER_FPS, fit_parameter

    traces = reflection_traces(order)
    return {
        "droid.tracking.cycles_per_pixel": fit_parameter(
            traces["droid"],
            "droid",
            "tracking.cycles_per_pixel",
            PAPER_FPS["droid"],
            lo=0.0,
            hi=1e5,
        ),
        "harmony.driver.debug_factor": fit_parameter(
            traces["harmony"],
            "harmony",
            "driver.debug_factor",
            PAPER_FPS["harmony"],
            lo=1.0,
            hi=1e4,
        ),
    }
