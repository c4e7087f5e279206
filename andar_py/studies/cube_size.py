"""Cube-face size study: 64 … 512 texels per face edge.

References: (1) the CPU reflection of the analytic sphere -- the exact reflected eye ray about
the exact normal, transformed into the fold frame from the fold's definition and looked up in
the exact fold at infinite resolution (:func:`andar_py.studies._rig.reference_reflection`);
(2) the renderer's own image at the largest size. Error: mean absolute difference over the
sphere's pixels (silhouette eroded 2 px), 8-bit levels, against (1); (2) is in the table.
The error against (1) keeps a floor that no face size removes: the mesh's interpolated normals
versus the analytic ones, and the bilinear filtering of the frame twice (fold, then lookup).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from . import _rig
from ._core import Setting, StudyConfig, StudyResult

__all__ = ["NAME", "run"]

NAME = "cube_size"
SIZES = (64, 128, 256, 512)  # texels per face edge
QUICK_SIZES = (64, 128, 256)


def steps(cfg: StudyConfig) -> int:
    """Progress steps this study takes."""
    return len({*(QUICK_SIZES if cfg.quick else SIZES), int(_rig.defaults().cube_face)})


def _fits(face: int) -> Any:
    def ok(profile: Any) -> bool:
        return int(profile.limits["MAX_CUBE_MAP_TEXTURE_SIZE"]) >= face

    return ok


def run(cfg: StudyConfig) -> StudyResult:
    """Run the cube-face size study (see the module docstring)."""
    default_face = int(_rig.defaults().cube_face)
    sizes = tuple(sorted({*(QUICK_SIZES if cfg.quick else SIZES), default_face}))
    _, mask, _ = _rig.analytic()
    images: dict[int, np.ndarray] = {}
    timing: dict[int, tuple[float, dict[str, float | None]]] = {}
    scenes: list[Any] = []
    reference = None
    for face in sizes:
        scene = _rig.sphere_scene({"type": "reflection"}, {"cube_face": face})
        frame = _rig.render_frame(scene)
        images[face] = np.asarray(frame.image, dtype=np.float64)
        if reference is None:
            reference = _rig.reference_reflection(_rig.fold_regions_of(frame, scene))
        timing[face] = (float("nan"), _rig.modelled_ms(cfg, scene, _fits(face)))  # timed below
        scenes.append(scene)
        cfg.tick(f"cube_size: {face}")
    assert reference is not None  # sizes is never empty
    largest = images[max(sizes)]
    settings = [
        Setting(
            value=str(face),
            error=_rig.image_error(images[face], reference, mask),
            error_unit="levels",
            ms=timing[face][0],
            ms_model=timing[face][1],
            default=face == default_face,
            details={f"vs {max(sizes)}": _rig.image_error(images[face], largest, mask)},
        )
        for face in sizes
    ]
    settings = _rig.with_render_times(cfg, settings, scenes)
    return StudyResult(
        name=NAME,
        knob="cube_face",
        title="Cube-face size (texels per edge)",
        error_unit="levels",
        reference="mean |render - CPU reflection of the analytic sphere| over the sphere, 8-bit",
        timed="whole reflective frame, 640x480, llvmpipe",
        settings=tuple(settings),
        detail_columns=(f"vs {max(sizes)}",),
    )
