"""Accuracy-versus-time studies: what each approximation of the pipeline costs and saves.

One module per knob, each measuring every setting against a reference that does not share the
code under test (see each module's docstring):

=============  =======================================================================
``tracking``   pose estimator × subpixel corners × threshold × pattern resolution
``ssbb``       approximate (AABB) vs exact (vertex) screen-space bounding box
``fold``       affine vs projective side faces × front-face triangles n
``cube_size``  cube-face size 64 … 512
``thickness``  refraction thickness d_V only vs Wyman's d_V / d_N interpolation
``depth``      depth texture vs RGBA8-packed vs 16-bit depth
``precision``  fragment precision highp vs mediump vs Tegra 2 FP20
=============  =======================================================================

:func:`run_tradeoffs` runs them and writes the report folder of ``andar bench tradeoffs``
(Markdown, JSON, PNG and SVG, swapped in as one set); it prints nothing. The independent
references live in ``ref_optics`` (analytic sphere, exact two-interface refraction),
``ref_fold`` (exact per-texel Ropinski fold), ``ref_cubemap`` (GL cube-map addressing and
sampling) and ``ref_precision`` (fp16 / FP20 rounding, depth quantisation, RGBA8 packing).
The modelled device times price the same recorded frames as ``andar bench devices``
(:mod:`andar_py.bench.workloads`).
"""

from __future__ import annotations

from ._core import (
    DEVICES,
    Setting,
    StudyConfig,
    StudyResult,
    median_ms,
    pareto_front,
)
from ._runner import (
    OUTPUT_FILES,
    STUDY_NAMES,
    Tradeoffs,
    check_output_folder,
    run_studies,
    run_tradeoffs,
    study_steps,
    write_tradeoffs,
)

__all__ = [
    "DEVICES",
    "OUTPUT_FILES",
    "STUDY_NAMES",
    "Setting",
    "StudyConfig",
    "StudyResult",
    "Tradeoffs",
    "check_output_folder",
    "median_ms",
    "pareto_front",
    "run_studies",
    "run_tradeoffs",
    "study_steps",
    "write_tradeoffs",
]
