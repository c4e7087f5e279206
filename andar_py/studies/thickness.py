"""Refraction thickness study: d_V only (the paper) vs Wyman's d_V / d_N interpolation.

Reference: :func:`andar_py.studies.ref_optics.trace_sphere`, the exact analytic two-interface
trace of the sphere (Snell in, the true far surface, Snell out, TIR handled), at eta = 1.2 (the
paper's value), looked up in the exact fold (:func:`._rig.reference_refraction`). Error: mean
absolute difference of the renderer's refraction image and that reference over the sphere,
8-bit levels. The table adds the exit-direction error of the approximation itself, in degrees:
the same shader math evaluated on exact inputs in float64 (:mod:`._shader_model`) against the
exact trace, and how often its exit refraction hits TIR (the exact sphere never does: its
internal angle at exit equals the one at entry).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from . import _rig
from ._core import Setting, StudyConfig, StudyResult
from ._shader_model import Arith
from .ref_optics import Path, trace_sphere

__all__ = ["NAME", "run"]

NAME = "thickness"
ETA = 1.2  # the paper's index of refraction
MODES = ("view", "blend")


def steps(cfg: StudyConfig) -> int:
    """Progress steps this study takes."""
    return len(MODES)


def model_errors(mode: str, eta: float = ETA) -> dict[str, float]:
    """Exit-direction error (deg) and exit-TIR share (%) of the float64 shader model."""
    r = _rig.rig()
    fr = _rig.fragments()
    exact = trace_sphere(fr.ray[:, None, :], r.centre, r.radius, eta)
    out, tir = _rig.model_refraction(
        Arith(None), eta, thickness_n=_rig.thickness_n(mode, len(fr.pixels))
    )
    err = _rig.angle_deg(out, exact.direction[:, 0])
    paths = exact.path[:, 0]
    return {
        "direction deg": float(np.nanmean(err)),
        "exit TIR %": 100.0 * float(np.mean(tir)),
        "exact TIR %": 100.0
        * float(np.mean((paths == Path.ENTRY_TIR) | (paths == Path.INTERNAL_TIR))),
    }


def run(cfg: StudyConfig) -> StudyResult:
    """Run the thickness study (see the module docstring)."""
    default = _rig.defaults().thickness.value
    _, mask, _ = _rig.analytic()
    face = _rig.face_px(cfg)
    settings: list[Setting] = []
    scenes: list[Any] = []
    reference: Any = None
    for mode in MODES:
        scene = _rig.sphere_scene(
            {"type": "refraction", "eta": ETA, "fresnel": False},
            {"thickness": mode, "cube_face": face},
        )
        frame = _rig.render_frame(scene)
        if reference is None:
            reference, _ = _rig.reference_refraction(_rig.fold_regions_of(frame, scene), ETA)
        settings.append(
            Setting(
                value=mode,
                error=_rig.image_error(frame.image, reference, mask),
                error_unit="levels",
                ms=float("nan"),  # timed below, round-robin
                ms_model=_rig.modelled_ms(cfg, scene),
                default=mode == default,
                details=model_errors(mode),
            )
        )
        scenes.append(scene)
        cfg.tick(f"thickness: {mode}")
    settings = _rig.with_render_times(cfg, settings, scenes)
    return StudyResult(
        name=NAME,
        knob="thickness",
        title="Refraction thickness: d_V vs Wyman's d_V/d_N interpolation (eta 1.2)",
        error_unit="levels",
        reference=(
            "mean |render - exact two-interface trace of the analytic sphere| over the "
            "sphere, 8-bit levels"
        ),
        timed="whole refractive frame (back pass + front pass), 640x480, llvmpipe",
        settings=tuple(settings),
        detail_columns=("direction deg", "exit TIR %", "exact TIR %"),
        notes=(
            "direction deg / exit TIR %: the shader's math on exact inputs (float64) against "
            "the exact trace; this isolates the approximation from rasterisation and filtering.",
        ),
    )
