"""Frame-cost benchmarks per device: the model on the recorded bench frames, and a frame's
recording itself.

The priced frames are the ones ``andar bench devices`` prices (:mod:`andar_py.bench.workloads`:
the bench scene of each effect rendered under the device's profile at its screen size, the
steady-state trace). Each benchmark asserts its output is right. Timings compare variants
within one run (ratios), never against a fixed number of milliseconds. Run:
``pytest benchmarks/test_devices.py``.
"""

from __future__ import annotations

import numpy as np
import pytest

from andar_py.bench import EFFECTS, Workbench, bench_trace
from andar_py.device import estimate, load_profile
from andar_py.device.cost import PAPER_FPS, PAPER_TOLERANCE
from andar_py.device.trace import FrameTrace

DEVICES = ("droid", "harmony", "xoom")


@pytest.fixture(scope="module")
def traces():
    """Every bench effect's recorded frame on every device, in both pass orders."""
    with Workbench() as bench:
        yield {
            (d, e, o): bench_trace(e, d, order=o, bench=bench)
            for d in DEVICES
            for e in EFFECTS
            for o in (None, "paper")
        }


@pytest.mark.parametrize("device", DEVICES)
def test_bench_reflection_frame_cost(benchmark, traces, device):
    trace = traces[device, "reflection", None]
    profile = load_profile(device)
    cost = benchmark(estimate, trace, profile)
    assert abs(cost.fps / PAPER_FPS[device] - 1) <= PAPER_TOLERANCE
    benchmark.extra_info.update(
        {"fps_model": cost.fps, "ms": cost.ms, "fps_paper": PAPER_FPS[device]}
    )


@pytest.mark.parametrize("device", DEVICES)
def test_bench_every_effect_per_device(benchmark, traces, device):
    frames = [traces[device, e, None] for e in EFFECTS]
    profile = load_profile(device)

    def run():
        return [estimate(t, profile) for t in frames]

    costs = benchmark(run)
    gpu = [c.gpu_ms for c in costs]
    assert gpu == sorted(gpu)  # each effect adds passes
    benchmark.extra_info.update({e: c.fps for e, c in zip(EFFECTS, costs)})


@pytest.mark.parametrize("device", DEVICES)
def test_bench_recording_a_bench_frame(benchmark, device):
    # What pricing one frame costs here: two renders (resources, then the steady state) on a
    # renderer kept by the workbench, at the device's screen size on llvmpipe.
    with Workbench() as bench:
        bench_trace("reflection", device, bench=bench)  # warm-up: the renderer, its programs
        trace = benchmark(bench_trace, "reflection", device, bench=bench)
    cost = estimate(trace, device)
    assert abs(cost.fps / PAPER_FPS[device] - 1) <= PAPER_TOLERANCE
    assert trace.meta["source"] == "render" and all(d.measured for d in trace.draws)
    benchmark.extra_info.update({"draws": len(trace.draws), "fragments": trace.fragments})


def test_bench_cost_scales_linearly_with_trace_length(benchmark, traces):
    one = traces["droid", "reflection", "paper"]
    many = FrameTrace(one.events * 200, one.meta)
    profile = load_profile("droid")
    cost = benchmark(estimate, many, profile)
    assert (
        cost.counts["switches_after_screen"]
        == 200 * estimate(one, profile).counts["switches_after_screen"]
    )


def test_bench_recorded_background_frame_on_llvmpipe(benchmark):
    from andar_py.device.gles import DeviceContext
    from andar_py.render.programs import load_source

    dc = DeviceContext("xoom", size=(320, 200))  # its own EGL context, released below
    try:
        prog = dc.program(
            "background",
            load_source("background.vert", profile="xoom"),
            load_source("background.frag", profile="xoom"),
        )
        quad = dc.geometry(
            "quad", {"a_position": np.array([[-1, -1], [1, -1], [-1, 1], [1, 1]], np.float32)}
        )
        cam = dc.texture("camera", (160, 120), 3)
        frame = np.random.default_rng(0).integers(0, 255, (120, 160, 3), dtype=np.uint8)

        def render() -> FrameTrace:
            dc.begin_frame(camera_size=(160, 120))
            dc.upload(cam, frame)
            dc.bind_framebuffer("screen")
            dc.clear()
            dc.draw(prog, quad, textures={"u_camera": cam}, mode="triangle_strip", depth_test=False)
            return dc.end_frame()  # ends with ctx.finish()

        trace = benchmark(render)
        assert trace.draws[0].fragments == 320 * 200
        assert estimate(trace, "xoom").fps == 60.0
    finally:
        dc.release()
