"""The pass planner: exactly the passes a frame's visible materials need.

"Simulate only the effects a scene calls for":

* an object whose marker is not tracked, or whose SSBB is None (behind the camera or off
  screen), gets no pass at all;
* a cube map (with its SSBB) is built only for a marker that has a visible reflective or
  refractive object, and once per marker however many of its objects use it;
* back-face passes exist only for visible refractive objects; the packed-depth pass only
  where depth is packed (``depth: packed``, or ``auto`` on a profile without
  ``GL_OES_depth_texture``);
* with ``shadows: true`` a contact shadow per visible object follows the background and
  precedes every object;
* on a tile-based profile every FBO pass comes before the first draw to the screen
  (binding an FBO after drawing to the screen costs a tile store and reload: the paper's
  "very slow"); on an immediate-mode profile each marker's FBO passes run just before its
  objects are drawn, as the paper's AndAR port did.

Materials map to passes through :data:`PASSES_FOR_MATERIAL` and :data:`DEPTH_PASSES`.
"""

from __future__ import annotations

import enum
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._io import brief
from ..errors import ConfigError
from ..scene import DepthMode, MaterialKind, Scene
from .passes import (
    BackgroundPass,
    CubeMapPass,
    DiffusePass,
    Pass,
    PassTarget,
    ReflectionPass,
    RefractionBackPass,
    RefractionDepthPass,
    RefractionPass,
    ShadowPass,
    SsbbPass,
)
from .passes._object import ObjectDraw
from .passes.ssbb import object_ssbb, union

__all__ = [
    "DEPTH_PASSES",
    "PASSES_FOR_MATERIAL",
    "MaterialPasses",
    "PassOrder",
    "pass_names",
    "plan",
    "planned_order",
    "resolve_depth_mode",
]


@dataclass(frozen=True)
class MaterialPasses:
    """What a material needs: a cube map of its marker? back-face passes? which draw?"""

    cube_map: bool
    back_faces: bool
    draw: type[Pass]


PASSES_FOR_MATERIAL: dict[MaterialKind, MaterialPasses] = {
    MaterialKind.DIFFUSE: MaterialPasses(cube_map=False, back_faces=False, draw=DiffusePass),
    MaterialKind.REFLECTION: MaterialPasses(cube_map=True, back_faces=False, draw=ReflectionPass),
    MaterialKind.REFRACTION: MaterialPasses(cube_map=True, back_faces=True, draw=RefractionPass),
}

#: Back-face passes per resolved depth mode.
DEPTH_PASSES: dict[DepthMode, tuple[type[Pass], ...]] = {
    DepthMode.TEXTURE: (RefractionBackPass,),
    DepthMode.PACKED: (RefractionBackPass, RefractionDepthPass),
}

_AUTO_DEPTH = {True: DepthMode.TEXTURE, False: DepthMode.PACKED}


class PassOrder(enum.Enum):
    """Where the FBO passes go relative to the screen draws."""

    FBO_FIRST = "fbo_first"  # every FBO pass before the first screen draw (tilers)
    PAPER = "paper"  # background first, then each marker's FBO passes before its objects


def planned_order(profile: Any, order: PassOrder | str | None = None) -> PassOrder:
    """``order``, or when None the order the planner picks for ``profile``: every FBO pass
    first on a tiler, the paper's order on an immediate-mode GPU
    (what :func:`plan` does).

    Raises
    ------
    ConfigError
        ``order`` is not a :class:`~andar_py.render.PassOrder` or its value (key ``order``).
    """
    if order is None:
        return PassOrder.FBO_FIRST if profile.tiler else PassOrder.PAPER
    if isinstance(order, PassOrder):
        return order
    try:
        return PassOrder(order)
    except ValueError:
        raise ConfigError(
            f"order must be one of {[o.value for o in PassOrder]}, got {brief(order)}",
            key="order",
            value=order,
        ) from None


def resolve_depth_mode(requested: DepthMode, profile: Any) -> DepthMode:
    """``auto`` → TEXTURE where the profile has GL_OES_depth_texture, else PACKED."""
    if requested is not DepthMode.AUTO:
        return requested
    return _AUTO_DEPTH[bool(profile.has_extension("GL_OES_depth_texture"))]


def _modelview(tracking: Any, marker: str) -> np.ndarray | None:
    """The (4, 4) float64 modelview ``tracking`` gives ``marker``, None when it is not tracked."""
    pose = tracking.get(marker) if tracking is not None else None
    if pose is None:
        return None
    try:
        mv = np.asarray(getattr(pose, "modelview", None), dtype=np.float64)
    except (TypeError, ValueError):
        mv = np.empty(0)
    if mv.shape != (4, 4) or not np.all(np.isfinite(mv)):
        raise ConfigError(
            f"tracking.get({marker!r}) must give a pose whose modelview is a finite (4, 4) "
            f"matrix (a MarkerPose), got {brief(pose)}",
            key="tracking",
            value=pose,
        )
    return mv


def _pass_kwargs(cls: type[Pass], draw: ObjectDraw, depth: DepthMode) -> dict[str, Any]:
    kw: dict[str, Any] = {"subject": draw.name, "draw": draw}
    if cls in (RefractionBackPass, RefractionPass):
        kw["depth"] = depth
    return kw


def plan(
    scene: Scene,
    tracking: Any,
    camera: Any,
    profile: Any,
    size: tuple[int, int],
    *,
    projection: np.ndarray | None = None,
    order: PassOrder | str | None = None,
) -> list[Pass]:
    """The ordered passes of one frame.

    Parameters
    ----------
    scene : Scene
    tracking : TrackingResult
        Anything with ``get(marker_name) -> MarkerPose | None`` (``.modelview`` (4, 4)).
    camera : CameraParams
        Intrinsics at the render size (for the projection), unless ``projection`` is given.
    profile : DeviceProfile
        Decides ``depth: auto`` and whether FBO passes must all come first (tiler).
    size : (width, height)
        Render size, px.
    projection : (4, 4) float64, optional
        GL projection; default ``camera.gl_projection(viewport_exact=True)``.
    order : {"fbo_first", "paper"}, optional
        Override the order the profile implies (tiler → fbo_first, else paper); for
        measuring what the order costs.

    Returns
    -------
    list of Pass
        Starts with the background on an immediate-mode profile, after all FBO passes on
        a tiler.
    """
    proj = projection if projection is not None else camera.gl_projection(viewport_exact=True)
    depth = resolve_depth_mode(scene.options.depth, profile)
    # Visible objects per marker, in scene order.
    groups: dict[str, list[tuple[ObjectDraw, Any]]] = {}
    marker_mv: dict[str, np.ndarray] = {}
    for obj in scene.objects:
        mv = _modelview(tracking, obj.marker)
        if mv is None:
            continue
        draw = ObjectDraw(obj, mv @ obj.transform)
        box = object_ssbb(obj, draw.modelview, proj, size, scene.options.ssbb)
        if box is None:
            continue
        groups.setdefault(obj.marker, []).append((draw, box))
        marker_mv[obj.marker] = mv

    shadows: list[Pass] = []
    if scene.options.shadows:
        for marker, items in groups.items():
            shadows += [ShadowPass(d.name, d, marker_mv[marker]) for d, _box in items]
    per_marker: list[list[Pass]] = []
    for marker, items in groups.items():
        passes: list[Pass] = []
        env = [(d, b) for d, b in items if PASSES_FOR_MATERIAL[d.obj.kind].cube_map]
        if env:
            passes.append(
                SsbbPass(marker, union([b for _, b in env]), tuple((d.name, b) for d, b in env))
            )
            passes.append(CubeMapPass(marker, tuple(d.name for d, _ in env)))
        for draw, _box in items:
            need = PASSES_FOR_MATERIAL[draw.obj.kind]
            if need.back_faces:
                passes += [cls(**_pass_kwargs(cls, draw, depth)) for cls in DEPTH_PASSES[depth]]
            passes.append(need.draw(**_pass_kwargs(need.draw, draw, depth)))
        per_marker.append(passes)

    flat = [p for group in per_marker for p in group]
    if planned_order(profile, order) is PassOrder.FBO_FIRST:
        offscreen = [p for p in flat if p.target is not PassTarget.SCREEN]
        onscreen = [p for p in flat if p.target is PassTarget.SCREEN]
        return [*offscreen, BackgroundPass(), *shadows, *onscreen]
    if not shadows:
        return [BackgroundPass(), *flat]
    # Shadows must precede every object on the screen (they do not write depth): keep each
    # marker's FBO passes where they were, move its screen draws after the shadows.
    offscreen = [p for p in flat if p.target is not PassTarget.SCREEN]
    onscreen = [p for p in flat if p.target is PassTarget.SCREEN]
    return [BackgroundPass(), *offscreen, *shadows, *onscreen]


def pass_names(passes: Sequence[Pass]) -> list[str]:
    """The labels of ``passes`` in order, e.g. ``["background", "ssbb[hiro]", ...]``."""
    return [p.name for p in passes]
