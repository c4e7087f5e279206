"""Depth storage study: depth texture (24 / 16 bit) vs RGBA8-packed depth (fp32, fp16, FP20).

Reference: the analytic sphere's back surface -- the exact eye distance of the far intersection
of every pixel's eye ray (:func:`._shader_model.back_maps`), and the exact two-interface trace
for the refraction. Storage is emulated from the formats' definitions
(:mod:`.ref_precision`): a fixed-point window depth of 24 or 16 bits, linearised with the
projection's near/far; or the object-range linear depth packed into four bytes by the shader's
encoding evaluated at the given precision. Error: RMS of the decoded back-surface distance over
the sphere, mm. The table adds the refraction's exit-direction error with that stored depth
(the shader's math on exact inputs, with the library's default thickness estimate) and, where
llvmpipe runs the mode (24-bit depth texture, packed at fp32), the render's image error
against the exact trace (8-bit).
Time: the refractive frame with that depth mode here; modelled only on the devices that have
the mode (no device in the set has GL_OES_depth_texture; FP20 is the Tegra 2's only fragment
precision, fp16 the Droid's mediump).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Any

import numpy as np

from . import _rig
from ._core import DEVICES, ModelledMs, Setting, StudyConfig, StudyResult, StudyUnavailable
from ._shader_model import Arith
from .ref_optics import trace_sphere
from .ref_precision import (
    FORMATS,
    FloatFormat,
    Precision,
    linear_from_window_depth,
    pack_rgba8,
    unpack_rgba8,
    window_depth_quantised,
)

__all__ = ["NAME", "run"]

NAME = "depth"
ETA = 1.2
PAD_MM = 1.0  # the renderer's padding of the object depth range (render.constants.NEAR_PAD_MM)


def _range(r: _rig.Rig, near: float) -> tuple[float, float]:
    """(nearest, farthest) eye distance of the sphere's AABB corners, padded (packed range)."""
    s = r.radius
    corners = np.array([[x, y, z] for x in (-s, s) for y in (-s, s) for z in (-s, s)])
    mv = r.modelview[:3, :3]
    eye = (corners + np.array([0.0, 0.0, _rig.SPHERE_HEIGHT_MM])) @ mv.T + r.modelview[:3, 3]
    dist = -eye[:, 2]
    lo = max(float(dist.min()) - PAD_MM, near)
    hi = max(float(dist.max()) + PAD_MM, lo + 2.0 * PAD_MM)
    return lo, hi


def _texture(bits: int, near: float, far: float) -> Callable[[np.ndarray], np.ndarray]:
    def decode(dist: np.ndarray) -> np.ndarray:
        d = window_depth_quantised(-dist, near, far, bits)
        return linear_from_window_depth(d, near, far)

    return decode


def _packed(fmt: FloatFormat, lo: float, hi: float) -> Callable[[np.ndarray], np.ndarray]:
    def decode(dist: np.ndarray) -> np.ndarray:
        d = (dist - lo) / (hi - lo)
        return lo + unpack_rgba8(pack_rgba8(d, fmt), fmt) * (hi - lo)

    return decode


def steps(cfg: StudyConfig) -> int:
    """Progress steps this study takes."""
    return 5


def run(cfg: StudyConfig) -> StudyResult:
    """Run the depth study (see the module docstring)."""
    try:
        from ..camera import FAR_MM, NEAR_MM
    except ImportError as exc:
        raise StudyUnavailable(f"depth: {exc}") from exc
    # What the library's depth option picks on each source (RenderOptions().depth).
    default_mode = _rig.defaults().depth.value  # "auto" | "texture" | "packed"
    r = _rig.rig()
    fr = _rig.fragments()
    _, mask, _ = _rig.analytic()
    back = _rig.back()
    lo, hi = _range(r, NEAR_MM)
    exact = trace_sphere(fr.ray[:, None, :], r.centre, r.radius, ETA).direction[:, 0]
    true_dist = back.distance[fr.pixels[:, 1], fr.pixels[:, 0]]
    from ..device import load_profile

    f32, f16, f20 = FORMATS[Precision.HIGHP], FORMATS[Precision.MEDIUMP], FORMATS[Precision.TEGRA2]
    highp = _rig.PRECISION_OFFERED[Precision.HIGHP]
    mediump16 = _rig.PRECISION_OFFERED[Precision.MEDIUMP]
    fp20 = _rig.PRECISION_OFFERED[Precision.TEGRA2]
    nowhere = lambda p: bool(p.has_extension("GL_OES_depth_texture"))  # noqa: E731
    # value, decode, GPU depth mode timed, availability, emulated on llvmpipe, default on
    sources = ("here", *DEVICES)
    profiles = {
        src: load_profile(_rig.REFERENCE_DEVICE if src == "here" else src) for src in sources
    }
    has_tex = {src: p.has_extension("GL_OES_depth_texture") for src, p in profiles.items()}
    packs_at = {src: _rig.shader_precision(src, "refraction_back.frag") for src in sources}
    uses_tex = {
        src: default_mode == "texture" or (default_mode == "auto" and has_tex[src])
        for src in sources
    }
    depth_bits = {src: int(p.depth_bits) for src, p in profiles.items()}

    def packed_default(prec: Precision) -> tuple[str, ...]:
        return tuple(s for s in sources if not uses_tex[s] and packs_at[s] is prec)

    def texture_default(bits: int) -> tuple[str, ...]:
        return tuple(s for s in sources if uses_tex[s] and (depth_bits[s] <= 16) == (bits == 16))

    table: list[tuple[str, Callable[[np.ndarray], np.ndarray], str, Any, bool, tuple[str, ...]]] = [
        (
            "texture-24",
            _texture(24, NEAR_MM, FAR_MM),
            "texture",
            nowhere,
            True,
            texture_default(24),
        ),
        (
            "texture-16",
            _texture(16, NEAR_MM, FAR_MM),
            "texture",
            nowhere,
            False,
            texture_default(16),
        ),
        (
            "packed-fp32",
            _packed(f32, lo, hi),
            "packed",
            highp,
            True,
            packed_default(Precision.HIGHP),
        ),
        (
            "packed-fp16",
            _packed(f16, lo, hi),
            "packed",
            mediump16,
            False,
            packed_default(Precision.MEDIUMP),
        ),
        (
            "packed-fp20",
            _packed(f20, lo, hi),
            "packed",
            fp20,
            False,
            packed_default(Precision.TEGRA2),
        ),
    ]
    face = _rig.face_px(cfg)
    material = {"type": "refraction", "eta": ETA, "fresnel": False}
    timing: dict[str, tuple[float, ModelledMs, Any]] = {}
    mode_scenes: dict[str, Any] = {}
    reference: Any = None
    settings = []
    for value, decode, mode, avail, on_gpu, default_for in table:
        scene = _rig.sphere_scene(material, {"depth": mode, "cube_face": face})
        if mode not in timing:
            frame = _rig.render_frame(scene)
            timing[mode] = (float("nan"), _rig.modelled_ms(scene), frame)
            mode_scenes[mode] = scene
        ms, model, frame = timing[mode]
        if reference is None:
            reference, _ = _rig.reference_refraction(_rig.fold_regions_of(frame, scene), ETA)
        stored = decode(true_dist)
        err_mm = float(np.sqrt(np.mean((stored - true_dist) ** 2)))
        out, _ = _rig.model_refraction(
            Arith(None),
            ETA,
            thickness_n=_rig.default_thickness_n(len(fr.pixels)),
            decode_distance=decode,
        )
        details: dict[str, float | str] = {
            "direction deg": float(np.nanmean(_rig.angle_deg(out, exact))),
            "image (GPU) levels": _rig.image_error(frame.image, reference, mask) if on_gpu else "–",
        }
        settings.append(
            Setting(
                value=value,
                error=err_mm,
                error_unit="mm",
                ms=ms,
                ms_model=model.restricted({d: avail(load_profile(d)) for d in model}),
                default=bool(default_for),
                default_for=default_for,
                details=details,
            )
        )
        cfg.tick(f"depth: {value}")
    modes = list(mode_scenes)
    timed = _rig.with_render_times(cfg, [settings[0]] * len(modes), [mode_scenes[m] for m in modes])
    times = {m: t.ms for m, t in zip(modes, timed, strict=True)}
    by_value = {row[0]: row[2] for row in table}
    settings = [dataclasses.replace(s, ms=times[by_value[s.value]]) for s in settings]
    return StudyResult(
        name=NAME,
        knob="depth",
        title="Back-face depth storage: depth texture vs RGBA8-packed, at each precision",
        error_unit="mm",
        reference="RMS |stored - exact back-surface distance| over the sphere, mm",
        timed="whole refractive frame with that depth mode, 640x480, llvmpipe",
        settings=tuple(settings),
        detail_columns=("direction deg", "image (GPU) levels"),
        notes=(
            f"near/far {NEAR_MM:g}/{FAR_MM:g} mm for window depth; packed depth spans the "
            f"object's own range {lo:.1f}-{hi:.1f} mm.",
            "texture-16 and the fp16/FP20 packings are emulated in numpy (llvmpipe stores 24-bit "
            "depth and computes in fp32); their time is that of the same passes.",
        ),
    )
