"""SSBB study: approximate (the projected AABB corners, the paper's) vs exact (the projected,
near-clipped triangles).

Reference: the analytic sphere's true screen extent -- the bounding box of the pixels whose eye
ray hits the sphere ``|p - c| = r`` (ray cast, no mesh) -- folded with the same scale and
clamping rule, and the CPU reflection of the analytic sphere looked up in that exact fold
(:func:`._rig.reference_reflection`). Error: mean absolute difference of the renderer's
reflection image and that reference over the sphere, 8-bit levels. The table adds the cube-map
texels wasted (the share of the back face's rectangle S lying outside the S of the true
extent, %) and the CPU time of the SSBB computation itself here (median, µs) -- the part the
paper's "massive performance enhancements" refers to, which the GPU cost model does not see.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from . import _rig
from ._core import Setting, StudyConfig, StudyResult

__all__ = ["NAME", "run"]

NAME = "ssbb"
MODES = ("approximate", "exact")


def steps(cfg: StudyConfig) -> int:
    """Progress steps this study takes."""
    return len(MODES)


def true_extent() -> tuple[float, float, float, float]:
    """Bounding box (x0, y0, x1, y1) of the analytic sphere's pixels (pixel edges), image px."""
    r = _rig.rig()
    dirs, _, _ = _rig.analytic()
    hit = _rig.sphere_mask(r, dirs, erode=0)
    ys, xs = np.nonzero(hit)
    return (xs.min() - 0.5, ys.min() - 0.5, xs.max() + 0.5, ys.max() + 0.5)


def _ssbb_call(mode: str, obj: Any, r: _rig.Rig) -> Callable[[], object]:
    from ..geometry import ssbb_approximate, ssbb_exact

    mv = r.modelview @ obj.transform
    mesh = obj.mesh
    if mode == "exact":
        return lambda: ssbb_exact(mesh.positions, mesh.faces, mv, r.projection, r.size)
    return lambda: ssbb_approximate(mesh.aabb, mv, r.projection, r.size)


def run(cfg: StudyConfig) -> StudyResult:
    """Run the SSBB study (see the module docstring)."""
    from ..render.fold import fold_layout, fold_rect
    from .ref_fold import FoldRegions

    r = _rig.rig()
    _, mask, _ = _rig.analytic()
    options = _rig.defaults()
    default = options.ssbb.value
    face = _rig.face_px(cfg)
    truth = true_extent()
    scale = options.ssbb_scale
    s_true = fold_rect(truth, r.size, scale)
    reference = _rig.reference_reflection(
        FoldRegions.from_layout(fold_layout(truth, r.size, scale=scale))
    )
    settings: list[Setting] = []
    scenes: list[Any] = []
    for mode in MODES:
        scene = _rig.sphere_scene({"type": "reflection"}, {"ssbb": mode, "cube_face": face})
        frame = _rig.render_frame(scene)
        box = frame.stats["ssbb"]["hiro"]
        s_mode = fold_rect(tuple(box), r.size, scale)
        area = 4.0 * s_mode.hw * s_mode.hh
        ix = max(
            0.0,
            min(s_mode.cx + s_mode.hw, s_true.cx + s_true.hw)
            - max(s_mode.cx - s_mode.hw, s_true.cx - s_true.hw),
        )
        iy = max(
            0.0,
            min(s_mode.cy + s_mode.hh, s_true.cy + s_true.hh)
            - max(s_mode.cy - s_mode.hh, s_true.cy - s_true.hh),
        )
        wasted = 100.0 * (1.0 - ix * iy / area) if area > 0 else float("nan")
        fn = _ssbb_call(mode, scene.objects[0], r)
        settings.append(
            Setting(
                value=mode,
                error=_rig.image_error(frame.image, reference, mask),
                error_unit="levels",
                ms=float("nan"),  # timed below, round-robin
                ms_model=_rig.modelled_ms(cfg, scene),
                default=mode == default,
                details={
                    "texels wasted %": wasted,
                    "ssbb cpu us": 1e3 * cfg.time(fn),
                    "box w x h px": f"{box[2] - box[0]:.0f} x {box[3] - box[1]:.0f}",
                },
            )
        )
        scenes.append(scene)
        cfg.tick(f"ssbb: {mode}")
    settings = _rig.with_render_times(cfg, settings, scenes)
    return StudyResult(
        name=NAME,
        knob="ssbb",
        title="Screen-space bounding box: approximate (AABB) vs exact (vertices)",
        error_unit="levels",
        reference=(
            "mean |render - CPU reflection folded around the analytic sphere's true extent| "
            "over the sphere, 8-bit levels"
        ),
        timed="whole reflective frame, 640x480, llvmpipe",
        settings=tuple(settings),
        detail_columns=("texels wasted %", "ssbb cpu us", "box w x h px"),
        notes=(
            f"true extent {truth[2] - truth[0]:.0f} x {truth[3] - truth[1]:.0f} px; sphere mesh "
            f"{_rig.SPHERE_SEGMENTS} x {_rig.SPHERE_RINGS} segments.",
        ),
    )
