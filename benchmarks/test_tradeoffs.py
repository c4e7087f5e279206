"""Accuracy-versus-time benchmarks of every approximation knob (see benchmarks/README.md).

Each benchmark times one setting of one knob with pytest-benchmark, asserts that its output is
right against the knob's independent reference (:mod:`andar_py.studies`), and records in
``extra_info`` the error and the time ratio to the library's default setting, both measured in
this same run (median of repeats after warm-up), never against a fixed number of milliseconds.
Frames, poses and noise are seeded; the render rig is the bundled demo frame with a sphere on
its ground-truth pose.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from andar_py.studies import _rig, median_ms
from andar_py.studies._shader_model import Arith, reflect_model
from andar_py.studies.precision import _errors as errors_deg
from andar_py.studies.ref_fold import fold_cube
from andar_py.studies.ref_optics import reflect, trace_sphere
from andar_py.studies.ref_precision import FORMATS, Precision

REPEATS = 5  # median_ms repeats for the in-run ratios


def _ratio(benchmark: Any, fn: Any, default_fn: Any) -> float:
    """Time ``fn`` and ``default_fn`` back to back in this run; store and return the ratio."""
    ms = median_ms(fn, repeats=REPEATS)
    ms_default = median_ms(default_fn, repeats=REPEATS)
    ratio = ms / ms_default if ms_default > 0 else float("nan")
    benchmark.extra_info.update({"ms": ms, "ms_default": ms_default, "ratio_to_default": ratio})
    return ratio


# ------------------------------------------------------------------------------ tracking


@pytest.fixture(scope="module")
def tracking_frames() -> Any:
    from andar_py.studies.tracking import _frames

    return _frames(6, 2011)


@pytest.mark.parametrize("estimator", ["artoolkit", "ippe", "ippe+lm"])
@pytest.mark.parametrize("subpixel", [True, False])
def test_tracking_estimator_and_subpixel(
    benchmark: Any, tracking_frames: Any, estimator: str, subpixel: bool
) -> None:
    from andar_py.bench.synth import hiro_image
    from andar_py.studies.tracking import rotation_error_deg
    from andar_py.tracking import MarkerSpec, Pattern, Tracker

    benchmark.group = "tracking"
    camera, frames = tracking_frames
    spec = [MarkerSpec("hiro", Pattern.from_image(hiro_image(), resolution=16), size_mm=80.0)]
    tracker = Tracker(camera, spec, estimator=estimator, subpixel=subpixel)
    default = Tracker(camera, spec)

    def run(t: Any = tracker) -> list[Any]:
        return [t.process(f.image) for f in frames]

    results = benchmark(run)
    errors = [
        rotation_error_deg(np.asarray(res.get("hiro").rotation), f.rotation)
        for res, f in zip(results, frames, strict=True)
        if res.get("hiro") is not None
    ]
    assert len(errors) >= len(frames) - 1  # identified in (almost) every frame
    assert np.median(errors) < 3.0  # degrees; pixel corners stay well under this here
    benchmark.extra_info["median_rotation_error_deg"] = float(np.median(errors))
    _ratio(benchmark, run, lambda: run(default))


# ------------------------------------------------------------------------------ SSBB


@pytest.mark.parametrize("mode", ["approximate", "exact"])
def test_ssbb_mode(benchmark: Any, mode: str) -> None:
    from andar_py.studies.ssbb import _ssbb_call, true_extent

    benchmark.group = "ssbb"
    r = _rig.rig()
    scene = _rig.sphere_scene({"type": "reflection"}, {"ssbb": mode})
    fn = _ssbb_call(mode, scene.objects[0], r)
    box = benchmark(fn)
    x0, y0, x1, y1 = true_extent()
    # Both bound the object; the exact box hugs it to the pixel (mesh chords sit inside).
    assert box.x0 <= x0 + 1.5 and box.y0 <= y0 + 1.5 and box.x1 >= x1 - 1.5 and box.y1 >= y1 - 1.5
    if mode == "exact":
        assert max(abs(box.x0 - x0), abs(box.y0 - y0), abs(box.x1 - x1), abs(box.y1 - y1)) < 2.0
    benchmark.extra_info["box_area_over_true"] = box.area / ((x1 - x0) * (y1 - y0))
    _ratio(benchmark, fn, _ssbb_call("approximate", scene.objects[0], r))


# ------------------------------------------------------------------------------ cube-map fold


@pytest.fixture(scope="module")
def fold_reference() -> Any:
    scene = _rig.sphere_scene({"type": "reflection"}, {"cube_face": 128})
    frame = _rig.render_frame(scene)
    return fold_cube(_rig.rig().image, _rig.fold_regions_of(frame, scene), 128)


@pytest.mark.parametrize("projective", [True, False])
@pytest.mark.parametrize("triangles", [4, 16, 32])
def test_cube_fold(benchmark: Any, fold_reference: Any, projective: bool, triangles: int) -> None:
    benchmark.group = "fold"
    opts = {"cube_face": 128, "projective": projective, "front_triangles": triangles}
    scene = _rig.sphere_scene({"type": "reflection"}, opts)
    frame = benchmark(lambda: _rig.render_frame(scene, keep=True))
    cube = np.asarray(frame.intermediates["cube[hiro]"], dtype=np.float64)[..., ::-1]
    side = float(np.abs(cube[:4] - fold_reference[:4]).mean())
    front = float(np.abs(cube[4] - fold_reference[4]).mean())
    back = float(np.abs(cube[5] - fold_reference[5]).mean())
    assert back < 1.5  # levels: the back face is a plain rectangle either way
    assert side < 1.5 if projective else side > 2.0  # the affine seam shows on the sides
    benchmark.extra_info.update({"side_levels": side, "front_levels": front, "back_levels": back})
    default = _rig.sphere_scene({"type": "reflection"}, {"cube_face": 128})
    _ratio(
        benchmark,
        lambda: _rig.render_frame(scene, keep=True),
        lambda: _rig.render_frame(default, keep=True),
    )


# ------------------------------------------------------------------------------ cube-face size


@pytest.mark.parametrize("face", [64, 128, 256, 512])
def test_cube_face_size(benchmark: Any, face: int) -> None:
    benchmark.group = "cube_size"
    _, mask, _ = _rig.analytic()
    scene = _rig.sphere_scene({"type": "reflection"}, {"cube_face": face})
    frame = benchmark(lambda: _rig.render_frame(scene))
    ref = _rig.reference_reflection(_rig.fold_regions_of(frame, scene))
    err = _rig.image_error(frame.image, ref, mask)
    assert err < 10.0  # levels against the analytic reflection at infinite resolution
    benchmark.extra_info["error_levels"] = err
    default = _rig.sphere_scene({"type": "reflection"}, {})
    _ratio(benchmark, lambda: _rig.render_frame(scene), lambda: _rig.render_frame(default))


# ------------------------------------------------------------------------------ refraction


@pytest.mark.parametrize("thickness", ["view", "blend"])
def test_refraction_thickness(benchmark: Any, thickness: str) -> None:
    from andar_py.studies.thickness import model_errors

    benchmark.group = "thickness"
    _, mask, _ = _rig.analytic()
    mat = {"type": "refraction", "eta": 1.2, "fresnel": False}
    scene = _rig.sphere_scene(mat, {"thickness": thickness})
    frame = benchmark(lambda: _rig.render_frame(scene))
    ref, _ = _rig.reference_refraction(_rig.fold_regions_of(frame, scene), 1.2)
    err = _rig.image_error(frame.image, ref, mask)
    model = model_errors(thickness)
    assert err < 20.0  # levels against the exact two-interface trace
    assert model["direction deg"] < (3.5 if thickness == "blend" else 8.0)
    benchmark.extra_info.update({"error_levels": err, **model})
    default = _rig.sphere_scene(mat, {})
    _ratio(benchmark, lambda: _rig.render_frame(scene), lambda: _rig.render_frame(default))


@pytest.mark.parametrize("depth", ["texture", "packed"])
def test_refraction_depth_storage(benchmark: Any, depth: str) -> None:
    benchmark.group = "depth"
    _, mask, _ = _rig.analytic()
    mat = {"type": "refraction", "eta": 1.2, "fresnel": False}
    scene = _rig.sphere_scene(mat, {"depth": depth})
    frame = benchmark(lambda: _rig.render_frame(scene))
    ref, _ = _rig.reference_refraction(_rig.fold_regions_of(frame, scene), 1.2)
    err = _rig.image_error(frame.image, ref, mask)
    assert err < 20.0
    benchmark.extra_info["error_levels"] = err
    default = _rig.sphere_scene(mat, {"depth": "texture"})
    _ratio(benchmark, lambda: _rig.render_frame(scene), lambda: _rig.render_frame(default))


# ------------------------------------------------------------------------------ precision


@pytest.mark.parametrize("precision", list(Precision))
def test_fragment_precision_emulation(benchmark: Any, precision: Precision) -> None:
    benchmark.group = "precision"
    r = _rig.rig()
    fr = _rig.fragments()
    rot = np.eye(3)
    arith = Arith(FORMATS[precision])
    got = benchmark(lambda: reflect_model(arith, fr.position, fr.normal, rot))
    exact = reflect(fr.ray, fr.normal)
    err = _rig.angle_deg(got, exact)
    # fp16 keeps ~11 bits: a few hundredths of a degree here; fp32 and FP20 far less.
    bound = {Precision.HIGHP: 1e-3, Precision.TEGRA2: 0.05, Precision.MEDIUMP: 0.5}[precision]
    assert np.all(np.isfinite(err)) and float(np.max(err)) < bound  # degrees
    benchmark.extra_info["max_error_deg"] = float(np.max(err))
    refr, _ = _rig.model_refraction(arith, 1.2, thickness_n=None)
    exact_t = trace_sphere(fr.ray[:, None, :], r.centre, r.radius, 1.2).direction[:, 0]
    # A zero / NaN exit direction (fp16 overflow) counts as 180 degrees, as in the study.
    benchmark.extra_info["refraction_mean_deg"] = float(np.mean(errors_deg(refr, exact_t)[0]))
    fp32 = Arith(FORMATS[Precision.HIGHP])
    _ratio(
        benchmark,
        lambda: reflect_model(arith, fr.position, fr.normal, rot),
        lambda: reflect_model(fp32, fr.position, fr.normal, rot),
    )
