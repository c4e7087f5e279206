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
import functools
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..camera import FAR_MM, NEAR_MM
from ..profiles import DeviceProfile, load_profile
from . import _rig
from ._core import ModelledMs, Setting, StudyConfig, StudyResult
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
Decode = Callable[[np.ndarray], np.ndarray]  # true eye distance (mm) → stored and decoded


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


def _texture(bits: int, near: float, far: float) -> Decode:
    def decode(dist: np.ndarray) -> np.ndarray:
        d = window_depth_quantised(-dist, near, far, bits)
        return linear_from_window_depth(d, near, far)

    return decode


def _packed(fmt: FloatFormat, lo: float, hi: float) -> Decode:
    def decode(dist: np.ndarray) -> np.ndarray:
        d = (dist - lo) / (hi - lo)
        return lo + unpack_rgba8(pack_rgba8(d, fmt), fmt) * (hi - lo)

    return decode


def _has_depth_texture(p: DeviceProfile) -> bool:
    return bool(p.has_extension("GL_OES_depth_texture"))


@dataclass(frozen=True)
class _Mode:
    """One depth storage: its name, the scene's ``depth`` option that runs it, how a distance
    comes back from it, which profiles offer it, and whether llvmpipe runs it as such."""

    value: str
    storage: str  # "texture" | "packed"
    decode: Decode
    offered: Callable[[DeviceProfile], bool]
    on_gpu: bool
    bits: int = 24  # depth-texture bits (texture modes)
    precision: Precision = Precision.HIGHP  # packing arithmetic (packed modes)


def _modes(lo: float, hi: float) -> tuple[_Mode, ...]:
    """Every storage the study measures, in table order."""
    offered = _rig.PRECISION_OFFERED
    packed = [
        ("packed-fp32", Precision.HIGHP, True),
        ("packed-fp16", Precision.MEDIUMP, False),
        ("packed-fp20", Precision.TEGRA2, False),
    ]
    return (
        _Mode("texture-24", "texture", _texture(24, NEAR_MM, FAR_MM), _has_depth_texture, True),
        _Mode(
            "texture-16", "texture", _texture(16, NEAR_MM, FAR_MM), _has_depth_texture, False, 16
        ),
        *(
            _Mode(v, "packed", _packed(FORMATS[prec], lo, hi), offered[prec], gpu, 24, prec)
            for v, prec, gpu in packed
        ),
    )


def _default_for(mode: _Mode, sources: tuple[str, ...]) -> tuple[str, ...]:
    """The sources ("here" or a device) where the library's depth option picks ``mode``.

    ``auto`` takes a depth texture where the profile has GL_OES_depth_texture (at the
    profile's depth bits), else packs at the precision ``refraction_back.frag`` runs at.
    """
    option = _rig.defaults().depth.value  # "auto" | "texture" | "packed"
    picked = []
    for src in sources:
        p = load_profile(_rig.REFERENCE_DEVICE if src == "here" else src)
        texture = option == "texture" or (option == "auto" and _has_depth_texture(p))
        if mode.storage == "texture":
            hit = texture and (int(p.depth_bits) <= 16) == (mode.bits == 16)
        else:
            hit = (
                not texture and _rig.shader_precision(src, "refraction_back.frag") is mode.precision
            )
        if hit:
            picked.append(src)
    return tuple(picked)


def steps(cfg: StudyConfig) -> int:
    """Progress steps this study takes."""
    return 5


def run(cfg: StudyConfig) -> StudyResult:
    """Run the depth study (see the module docstring)."""
    r = _rig.rig()
    fr = _rig.fragments()
    _, mask, _ = _rig.analytic()
    lo, hi = _range(r, NEAR_MM)
    exact = trace_sphere(fr.ray[:, None, :], r.centre, r.radius, ETA).direction[:, 0]
    true_dist = _rig.back().distance[fr.pixels[:, 1], fr.pixels[:, 0]]
    sources = ("here", *cfg.devices)
    material = {"type": "refraction", "eta": ETA, "fresnel": False}
    # One render (and one modelled frame per device) per storage option the renderer has.
    scenes: dict[str, Any] = {}
    frames: dict[str, Any] = {}
    models: dict[str, ModelledMs] = {}
    for storage in ("texture", "packed"):
        scenes[storage] = _rig.sphere_scene(
            material, {"depth": storage, "cube_face": _rig.face_px(cfg)}
        )
        frames[storage] = _rig.render_frame(scenes[storage])
        models[storage] = _rig.modelled_ms(cfg, scenes[storage])
    first = frames["texture"]
    reference, _ = _rig.reference_refraction(_rig.fold_regions_of(first, scenes["texture"]), ETA)
    modes = _modes(lo, hi)
    settings = []
    for mode in modes:
        stored = mode.decode(true_dist)
        out, _ = _rig.model_refraction(
            Arith(None),
            ETA,
            thickness_n=_rig.default_thickness_n(len(fr.pixels)),
            decode_distance=mode.decode,
        )
        image = frames[mode.storage].image
        default_for = _default_for(mode, sources)
        model = models[mode.storage]
        settings.append(
            Setting(
                value=mode.value,
                error=float(np.sqrt(np.mean((stored - true_dist) ** 2))),
                error_unit="mm",
                ms=float("nan"),  # timed below, round-robin
                ms_model=model.restricted({d: mode.offered(load_profile(d)) for d in model}),
                default=bool(default_for),
                default_for=default_for,
                details={
                    "direction deg": float(np.nanmean(_rig.angle_deg(out, exact))),
                    "image (GPU) levels": (
                        _rig.image_error(image, reference, mask) if mode.on_gpu else "–"
                    ),
                },
            )
        )
        cfg.tick(f"depth: {mode.value}")
    # The two storages' scenes timed round-robin; each mode takes its storage's time.
    timed = cfg.time_many([functools.partial(_rig.render_frame, sc) for sc in scenes.values()])
    times: Mapping[str, float] = dict(zip(scenes, timed, strict=True))
    settings = [
        dataclasses.replace(s, ms=times[m.storage]) for s, m in zip(settings, modes, strict=True)
    ]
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
