"""Cube-map fold study: affine vs projective side faces × front-face triangles n ∈ {4, 8, 16, 32}.

Reference: :func:`andar_py.studies.ref_fold.fold_cube`, the exact per-texel CPU evaluation of
the same fold (projective map of each trapezoid, the continuous limit of the front-face fan),
at the same face size, sampling the same camera frame bilinearly. It shares only the region
definition (S and M) with the renderer, not its triangles, q-coordinates or rasteriser.
Error: mean absolute difference of the GPU cube map read back from the renderer and the
reference, 8-bit levels, over all texels of the six faces (the table splits side and front
faces). Time: the whole reflective frame's render here (median) and the cost model per device.
"""

from __future__ import annotations

import itertools
from typing import Any

import numpy as np

from . import _rig
from ._core import Setting, StudyConfig, StudyResult

__all__ = ["NAME", "run"]

NAME = "fold"
TRIANGLES = (4, 8, 16, 32)  # front-face fan triangles
SIDE_FACES = (0, 1, 2, 3)
FRONT_FACE = 4
BACK_FACE = 5


def _grid(quick: bool) -> list[tuple[bool, int]]:
    opts = _rig.defaults()
    proj, n = bool(opts.projective), int(opts.front_triangles)
    if quick:
        return [(not proj, n), (proj, 4 if n != 4 else 8), (proj, n)]
    grid = list(itertools.product((False, True), TRIANGLES))
    return grid if (proj, n) in grid else [*grid, (proj, n)]


def steps(cfg: StudyConfig) -> int:
    """Progress steps this study takes."""
    return len(_grid(cfg.quick))


def run(cfg: StudyConfig) -> StudyResult:
    """Run the fold study (see the module docstring)."""
    from .ref_fold import fold_cube

    opts = _rig.defaults()
    face_px = _rig.face_px(cfg)
    material = {"type": "reflection"}
    reference: np.ndarray | None = None
    settings: list[Setting] = []
    scenes: list[Any] = []
    r = _rig.rig()
    for projective, n in _grid(cfg.quick):
        scene = _rig.sphere_scene(
            material, {"cube_face": face_px, "projective": projective, "front_triangles": n}
        )
        frame = _rig.render_frame(scene, keep=True)
        cube_rgb = frame.intermediates["cube[hiro]"]
        cube = np.asarray(cube_rgb, dtype=np.float64)[..., ::-1]  # RGB → BGR like the frame
        if reference is None:
            regions = _rig.fold_regions_of(frame, scene)
            reference = fold_cube(r.image, regions, face_px)
        diff = np.abs(cube - reference)
        err = float(diff.mean())
        settings.append(
            Setting(
                value=f"{'projective' if projective else 'affine'}/n={n}",
                error=err,
                error_unit="levels",
                ms=float("nan"),  # timed below, round-robin
                ms_model=_rig.modelled_ms(cfg, scene),
                default=projective == opts.projective and n == opts.front_triangles,
                details={
                    "side faces": float(diff[list(SIDE_FACES)].mean()),
                    "front face": float(diff[FRONT_FACE].mean()),
                    "back face": float(diff[BACK_FACE].mean()),
                },
            )
        )
        scenes.append(scene)
        cfg.tick(f"fold: {settings[-1].value}")
    settings = _rig.with_render_times(cfg, settings, scenes)
    return StudyResult(
        name=NAME,
        knob="projective × front_triangles",
        title="Cube-map fold: affine vs projective trapezoids, front-face triangles n",
        error_unit="levels",
        reference=(
            f"mean |GPU cube map - exact CPU fold| over all texels, 8-bit levels ({face_px}² faces)"
        ),
        timed="whole reflective frame, 640x480, llvmpipe",
        settings=tuple(settings),
        detail_columns=("side faces", "front face", "back face"),
        notes=(
            "The exact fold maps side faces by the square → trapezoid homography and the "
            "front face by the continuous limit of the fan; both sample the frame bilinearly.",
        ),
    )
