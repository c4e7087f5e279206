"""Fragment precision study: highp (fp32) vs mediump (fp16) vs the Tegra 2's FP20.

Reference: the exact reflection of the analytic sphere, ``reflect(ray, n)`` in float64 with
the exact normal (:mod:`.ref_optics`), turned into the cube frame by the reflection pass's
rotation. The reflection shader's arithmetic is evaluated in numpy with every operation rounded
to the format (:mod:`._shader_model` over :func:`.ref_precision.round_to`); its inputs are the
exact varyings (eye position in mm, normal) rounded to the same format, as a GPU interpolating
mediump varyings would hand them over. llvmpipe computes everything in fp32, so the emulation
is the only way to see the devices' precision here. Error: mean angle between the shader's
lookup direction and the exact one, degrees; a fragment whose direction came out zero or
not-a-number (e.g. ``dot(p, p)`` overflowing fp16's 65504 for eye distances past 256 mm) counts
as 180 degrees, and its share is in the table, with the image error of the lookups (8-bit) and
the refraction shader's exit direction against the exact two-interface trace.
Time: the reflective frame here (the same for every setting: the emulation changes no GL
work); modelled on the devices that offer that precision. The default on each device is the
precision the shipped shader gets there (highp behind ``GL_FRAGMENT_PRECISION_HIGH`` where the
profile has it, else the profile's mediump).
"""

from __future__ import annotations

import numpy as np

from . import _rig
from ._core import Setting, StudyConfig, StudyResult
from ._shader_model import Arith, reflect_model
from .ref_fold import fold_lookup
from .ref_optics import reflect, trace_sphere
from .ref_precision import FORMATS, Precision

__all__ = ["NAME", "run"]

NAME = "precision"
ETA = 1.2
BROKEN_DEG = 180.0  # angle charged for a zero / NaN lookup direction


def steps(cfg: StudyConfig) -> int:
    """Progress steps this study takes."""
    return 1 + len(Precision)


def _errors(dirs: np.ndarray, exact: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    ok = np.all(np.isfinite(dirs), axis=-1) & (np.linalg.norm(np.nan_to_num(dirs), axis=-1) > 0)
    ang = _rig.angle_deg(np.where(ok[:, None], dirs, 1.0), exact)
    return np.where(ok, ang, BROKEN_DEG), ~ok


def run(cfg: StudyConfig) -> StudyResult:
    """Run the precision study (see the module docstring)."""
    r = _rig.rig()
    fr = _rig.fragments()
    face = _rig.face_px(cfg)
    scene = _rig.sphere_scene({"type": "reflection"}, {"cube_face": face})
    frame = _rig.render_frame(scene)
    regions = _rig.fold_regions_of(frame, scene)
    rot = _rig.reflect_frame(r, regions.inner)
    exact = reflect(fr.ray, fr.normal) @ rot.T
    exact_colour = fold_lookup(r.image, regions, exact)
    ms = _rig.render_ms(cfg, scene)
    per_device = _rig.modelled_ms(cfg, scene)
    cfg.tick("precision: render")
    exact_t = trace_sphere(fr.ray[:, None, :], r.centre, r.radius, ETA).direction[:, 0]
    avail = _rig.PRECISION_OFFERED
    sources = ("here", *cfg.devices)
    runs_at = {src: _rig.shader_precision(src, "reflection.frag") for src in sources}
    default_for = {
        prec: tuple(src for src in sources if runs_at[src] is prec) for prec in Precision
    }
    from ..device import load_profile

    settings = []
    for prec in Precision:
        fmt = FORMATS[prec]
        arith = Arith(fmt)
        got = reflect_model(arith, fr.position, fr.normal, rot)
        err, broken = _errors(got, exact)
        colour = fold_lookup(r.image, regions, np.nan_to_num(got))
        refr, _ = _rig.model_refraction(
            arith, ETA, thickness_n=_rig.default_thickness_n(len(fr.pixels))
        )
        rerr, _ = _errors(refr, exact_t)
        ms_model = per_device.restricted({d: avail[prec](load_profile(d)) for d in per_device})
        settings.append(
            Setting(
                value=fmt.name,
                error=float(np.mean(err)),
                error_unit="deg",
                ms=ms,
                ms_model=ms_model,
                default=bool(default_for[prec]),
                default_for=default_for[prec],
                details={
                    "broken %": 100.0 * float(np.mean(broken)),
                    "image levels": float(np.mean(np.abs(colour - exact_colour))),
                    "refraction deg": float(np.mean(rerr)),
                },
            )
        )
        cfg.tick(f"precision: {fmt.name}")
    return StudyResult(
        name=NAME,
        knob="fragment precision",
        title="Fragment precision: highp (fp32) vs mediump (fp16) vs Tegra 2 FP20",
        error_unit="deg",
        reference="mean angle to the exact reflection direction of the analytic sphere, degrees",
        timed="whole reflective frame, 640x480, llvmpipe (identical for every precision)",
        settings=tuple(settings),
        detail_columns=("broken %", "image levels", "refraction deg"),
        notes=(
            "Shader arithmetic emulated in numpy, every operation rounded to the format; "
            "the refraction column includes Wyman's own approximation error (see thickness).",
        ),
    )
