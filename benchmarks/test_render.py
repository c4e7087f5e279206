"""Frame cost of each effect relative to the background alone, on llvmpipe, in one run.

Method: one Renderer ("xoom" profile, emulate) at 640x480 renders the bundled Hiro frame
(synth.default_frame, ground-truth pose, so no tracking is timed) with the bench scene of each
effect (andar_py.bench.scenes: no object, then one sphere per material kind of the planner --
diffuse, reflective, refractive; r = 30 mm, 48 x 24 segments, resting on the marker, the
library's default render options: 256-texel cube faces, no shadows). A timed call is one whole
``Renderer.render``: plan, camera upload, every pass, the screen read-back and
``ctx.finish()``. After a warm-up, the four scenes are timed interleaved (round-robin, 21
rounds); the ratio of an effect is the median over rounds of its time over that round's
background time (pairing calls made milliseconds apart cancels drifts in this shared machine's
load). pytest-benchmark then times each scene on its own for the tables. Targets (issue 5):
diffuse <= 1.2x, reflective <= 2.5x, refractive <= 4x the background-only frame. Each
benchmark also checks its picture is right, and records both ratios in extra_info.
"""

from __future__ import annotations

import time

import numpy as np
import pytest

from andar_py.bench.scenes import EFFECTS, bench_frame, bench_scene
from andar_py.render import PASSES_FOR_MATERIAL, Renderer

SIZE = (640, 480)
ROUNDS = 21
TARGETS = {"diffuse": 1.2, "reflection": 2.5, "refraction": 4.0}
#: The pass that draws each effect's object, from the planner's table.
DRAW_PASS = {kind.value: need.draw.kind for kind, need in PASSES_FOR_MATERIAL.items()}


@pytest.fixture(scope="module")
def rig():
    frame, tracking = bench_frame()
    renderer = Renderer("xoom", SIZE, "emulate")
    scenes = {e: bench_scene(e) for e in EFFECTS}

    def run(effect):
        out = renderer.render(scenes[effect], frame, tracking)
        renderer.device.ctx.finish()
        return out

    for e in EFFECTS:  # warm-up: programs, buffers, textures
        run(e)
        run(e)
    times: dict[str, list[float]] = {e: [] for e in EFFECTS}
    for _ in range(ROUNDS):
        for e in EFFECTS:
            t0 = time.perf_counter()
            run(e)
            times[e].append(time.perf_counter() - t0)
    medians = {e: float(np.median(v)) * 1e3 for e, v in times.items()}
    # Each round's ratio pairs calls made a few ms apart, so a drift in the shared machine's
    # load cancels; the median over rounds then drops the rounds a preemption hit.
    bg = np.asarray(times["background"])
    ratios = {e: float(np.median(np.asarray(v) / bg)) for e, v in times.items()}
    yield run, medians, ratios, frame
    renderer.close()


def _check(effect, out, frame):
    img = out.image.astype(int)
    diff = np.abs(img - frame.astype(int)).max(axis=2)
    if effect == "background":
        assert out.passes == ["background"] and diff.max() <= 2
        return
    assert out.passes[-1] == f"{DRAW_PASS[effect]}[{effect}]"
    changed = diff > 8
    assert 3000 < changed.sum() < 60000  # a sphere ~ 100 px across was drawn, nothing else
    if effect == "diffuse":
        ys, xs = np.nonzero(changed)
        assert out.image[ys, xs].max(axis=1).min() > 10  # lit or ambient, never black
    else:
        assert "cube_map[hiro]" in out.passes
        # Mirror and glass show the frame: their colours span its range (not one flat fill).
        assert np.ptp(out.image[changed].astype(int), axis=0).max() > 100


@pytest.mark.parametrize("effect", EFFECTS)
def test_frame_cost_relative_to_background(benchmark, rig, effect):
    run, medians, ratios, frame = rig
    out = benchmark(run, effect)
    _check(effect, out, frame)
    ratio = ratios[effect]
    benchmark.extra_info.update(
        effect=effect,
        median_ms_interleaved=round(medians[effect], 3),
        background_ms_interleaved=round(medians["background"], 3),
        ratio_to_background=round(ratio, 3),
        ratio_of_medians=round(medians[effect] / medians["background"], 3),
        target_ratio=TARGETS.get(effect, 1.0),
        passes=out.passes,
    )
    if effect in TARGETS:
        assert ratio <= TARGETS[effect], (
            f"{effect}: {ratio:.2f}x background (target {TARGETS[effect]}x)"
        )
