"""Frame-cost benchmarks per device: the model on the paper's workloads, and a recorded frame.

Each benchmark asserts its output is right. Timings compare variants within one run (ratios),
never against a fixed number of milliseconds. Run: ``pytest benchmarks/test_devices.py``.
"""

from __future__ import annotations

import numpy as np
import pytest

from andar_py.device import estimate, load_profile
from andar_py.device.cost import PAPER_FPS, PAPER_TOLERANCE
from andar_py.device.trace import FrameTrace
from andar_py.device.workloads import EFFECTS, effect_trace

DEVICES = ("droid", "harmony", "xoom")


@pytest.mark.parametrize("device", DEVICES)
def test_bench_reflection_frame_cost(benchmark, device):
    trace = effect_trace("reflection", device)
    profile = load_profile(device)
    cost = benchmark(estimate, trace, profile)
    assert abs(cost.fps / PAPER_FPS[device] - 1) <= PAPER_TOLERANCE
    benchmark.extra_info.update(
        {"fps_model": cost.fps, "ms": cost.ms, "fps_paper": PAPER_FPS[device]}
    )


@pytest.mark.parametrize("device", DEVICES)
def test_bench_every_effect_per_device(benchmark, device):
    traces = [effect_trace(e, device) for e in EFFECTS]
    profile = load_profile(device)

    def run():
        return [estimate(t, profile) for t in traces]

    costs = benchmark(run)
    gpu = [c.gpu_ms for c in costs]
    assert gpu == sorted(gpu)  # each effect adds passes
    benchmark.extra_info.update({e: c.fps for e, c in zip(EFFECTS, costs)})


def test_bench_cost_scales_linearly_with_trace_length(benchmark):
    one = effect_trace("reflection", "droid", order="paper")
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
