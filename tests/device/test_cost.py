"""The cost model is pure arithmetic: no GL context anywhere in this file."""

from __future__ import annotations

import dataclasses
import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from andar_py.device import load_profile
from andar_py.device.cost import BREAKDOWN_KEYS, estimate, tracking_cost
from andar_py.device.trace import FrameTrace, TraceBuilder
from andar_py.errors import ConfigError, ProfileError

DEVICES = ["droid", "harmony", "xoom", "es2-minimum", "desktop"]


def _finite(cost) -> None:
    assert math.isfinite(cost.ms) and cost.ms >= 0
    assert math.isfinite(cost.fps) and cost.fps > 0
    assert math.isfinite(cost.tracking_fps) and cost.tracking_fps > 0
    assert all(math.isfinite(v) for v in cost.breakdown.values())
    assert math.isclose(math.fsum(cost.breakdown.values()), cost.ms, rel_tol=1e-9, abs_tol=1e-9)


def _frame(w=854, h=480, *, fbo_first: bool, switches: int = 1, cycles=30.0) -> FrameTrace:
    b = TraceBuilder(meta={"size": (w, h)})
    b.upload("camera", 640 * 480 * 3, "rgb8", (640, 480))

    def screen():
        b.bind_framebuffer("screen", (w, h), depth_bytes_per_pixel=3)

    def fbo(i):
        b.bind_framebuffer(f"cube:{i}", (256, 256))
        b.clear(depth=False)
        b.draw("fold", fragments=65536, cycles_per_fragment=10, lookups=1)

    if fbo_first:
        for i in range(switches):
            fbo(i)
        screen()
        b.clear()
        b.draw("bg", fragments=w * h, cycles_per_fragment=3, lookups=1)
    else:
        screen()
        b.clear()
        b.draw("bg", fragments=w * h, cycles_per_fragment=3, lookups=1)
        for i in range(switches):
            fbo(i)
            screen()
            b.draw("obj", fragments=1000, cycles_per_fragment=cycles, lookups=1)
    screen()
    b.draw("obj", fragments=40000, cycles_per_fragment=cycles, lookups=1)
    return b.build()


@pytest.mark.parametrize("device", DEVICES)
def test_empty_trace_costs_only_the_frame_overhead(device):
    cost = estimate(FrameTrace(), device)
    _finite(cost)
    assert cost.counts["draws"] == 0
    assert cost.breakdown["gpu_alu"] == 0


@pytest.mark.parametrize("device", DEVICES)
def test_zero_fragment_draws_are_finite(device):
    b = TraceBuilder()
    b.bind_framebuffer("screen", (854, 480))
    for _ in range(10):
        b.draw("p", fragments=0, cycles_per_fragment=0, lookups=0, vertices=0)
    cost = estimate(b.build(), device)
    _finite(cost)
    assert cost.counts["draws"] == 10


def test_breakdown_has_every_term():
    cost = estimate(_frame(fbo_first=False), "droid")
    assert tuple(cost.breakdown) == BREAKDOWN_KEYS


def test_thousands_of_fbo_switches_stay_finite_and_grow_linearly():
    c1 = estimate(_frame(fbo_first=False, switches=1000), "droid")
    c2 = estimate(_frame(fbo_first=False, switches=2000), "droid")
    _finite(c1)
    _finite(c2)
    assert c1.counts["switches_after_screen"] == 1000
    per_switch_1 = c1.breakdown["tile_switch"] / 1000
    per_switch_2 = c2.breakdown["tile_switch"] / 2000
    assert per_switch_1 == pytest.approx(per_switch_2, rel=1e-6)


def test_enormous_counts_saturate_instead_of_overflowing():
    b = TraceBuilder()
    b.bind_framebuffer("screen", (10**9, 10**9))
    b.draw("p", fragments=10**400, cycles_per_fragment=1e300, lookups=1e300, vertices=3)
    b.upload("t", 10**500, "rgba8", (1, 1))
    cost = estimate(b.build(), "droid")
    _finite(cost)


def test_tiler_pays_store_and_reload_for_switching_after_the_screen():
    paper = estimate(_frame(fbo_first=False), "droid")
    first = estimate(_frame(fbo_first=True), "droid")
    assert paper.breakdown["tile_switch"] > 0
    assert first.breakdown["tile_switch"] == 0
    assert paper.counts["switches_after_screen"] >= 1
    assert first.counts["switches_after_screen"] == 0
    assert paper.gpu_ms > first.gpu_ms


def test_store_and_reload_bytes_match_the_screen_size():
    p = load_profile("droid")
    b = TraceBuilder()
    b.bind_framebuffer("screen", (854, 480), depth_bytes_per_pixel=3)
    b.clear()
    b.draw("bg", fragments=1, cycles_per_fragment=1)
    b.bind_framebuffer("fbo", (16, 16))
    b.clear()
    b.bind_framebuffer("screen", (854, 480), depth_bytes_per_pixel=3)
    b.draw("obj", fragments=1, cycles_per_fragment=1)
    cost = estimate(b.build(), p)
    expected = 2 * 854 * 480 * (4 + 3) / (p.gpu.bandwidth_gb_s * 1e9) * 1e3
    assert cost.breakdown["tile_switch"] == pytest.approx(expected)


def test_a_whole_clear_after_returning_skips_the_reload():
    b = TraceBuilder()
    b.bind_framebuffer("screen", (854, 480), depth_bytes_per_pixel=3)
    b.draw("bg", fragments=1, cycles_per_fragment=1)
    b.bind_framebuffer("fbo", (16, 16))
    b.clear()
    b.bind_framebuffer("screen", (854, 480), depth_bytes_per_pixel=3)
    b.clear()
    cost = estimate(b.build(), "droid")
    p = load_profile("droid")
    store_only = 854 * 480 * 7 / (p.gpu.bandwidth_gb_s * 1e9) * 1e3
    assert cost.breakdown["tile_switch"] == pytest.approx(store_only)


def test_immediate_mode_gpu_pays_no_tile_store():
    cost = estimate(_frame(fbo_first=False, switches=5), "xoom")
    assert cost.breakdown["tile_switch"] == 0 and cost.breakdown["resolve"] == 0
    assert cost.breakdown["flush"] > 0


def test_debug_factor_scales_the_cpu_side_only():
    trace = _frame(fbo_first=True)
    x = load_profile("xoom")
    slow = dataclasses.replace(x, driver=dataclasses.replace(x.driver, debug_factor=10.0))
    a, b = estimate(trace, x), estimate(trace, slow)
    assert b.breakdown["driver_draw"] == pytest.approx(10 * a.breakdown["driver_draw"])
    assert b.breakdown["upload"] == pytest.approx(10 * a.breakdown["upload"])
    assert b.gpu_ms == pytest.approx(a.gpu_ms)


def test_vsync_caps_the_frame_rate():
    cost = estimate(FrameTrace(), "desktop")
    assert cost.fps == 60.0 and cost.vsync_capped
    assert cost.frame_ms == pytest.approx(1000 / 60)


def test_frame_time_is_the_slower_of_cpu_and_gpu_unless_read_back():
    trace = _frame(fbo_first=True)
    cost = estimate(trace, "xoom")
    assert cost.ms == pytest.approx(max(cost.cpu_ms, cost.gpu_ms))
    b = TraceBuilder()
    b.readback("screen", 100, "rgba8", (5, 5))
    read = estimate(trace.concat(b.build()), "xoom")
    assert read.breakdown["cpu_gpu_overlap"] == 0
    assert read.ms == pytest.approx(read.cpu_ms + read.gpu_ms)


def test_per_draw_bottleneck_is_attributed_to_its_limit():
    b = TraceBuilder()
    b.bind_framebuffer("screen", (1280, 800))
    b.draw("tex_heavy", fragments=10**6, cycles_per_fragment=1, lookups=4)
    b.draw("alu_heavy", fragments=10**6, cycles_per_fragment=200, lookups=0)
    cost = estimate(b.build(), "xoom")
    p = load_profile("xoom")
    assert cost.breakdown["gpu_texel"] == pytest.approx(4e6 / (p.gpu.texel_rate_mtex_s * 1e6) * 1e3)
    assert cost.breakdown["gpu_alu"] == pytest.approx(
        200e6 / (p.gpu.pipes * p.gpu.clock_mhz * 1e6) * 1e3
    )


def test_tracking_is_reported_separately_and_shares_the_core_only_on_one_core():
    droid, xoom = estimate(FrameTrace(), "droid"), estimate(FrameTrace(), "xoom")
    assert droid.breakdown["tracking_shared_core"] == pytest.approx(droid.tracking_ms)
    assert xoom.breakdown["tracking_shared_core"] == 0
    assert xoom.tracking_fps == pytest.approx(min(30.0, 1000 / xoom.tracking_ms))
    assert xoom.fps == 60.0
    assert tracking_cost("xoom", (640, 480)) == pytest.approx(xoom.tracking_ms)


def test_the_camera_size_in_the_trace_meta_sets_the_tracking_cost():
    small = FrameTrace.from_json({"events": [], "meta": {"camera_size": [320, 240]}})
    default = estimate(FrameTrace(), "droid").tracking_ms
    assert estimate(small, "droid").tracking_ms == pytest.approx(default / 4)


@pytest.mark.parametrize("key", ["size", "camera_size"])
@pytest.mark.parametrize("bad", ["640x480", [640], ["a", "b"], [640, -1], {"w": 1}])
def test_a_malformed_size_in_the_trace_meta_is_a_config_error_naming_it(key, bad):
    trace = FrameTrace.from_json({"events": [], "meta": {key: bad}})
    with pytest.raises(ConfigError, match=f"the trace's meta '{key}' must be") as exc:
        estimate(trace, "droid")
    assert exc.value.key == f"trace.meta.{key}"


def test_tracking_scales_with_pixels_clock_and_neon():
    d = load_profile("droid")
    base = tracking_cost(d, (320, 240))
    assert tracking_cost(d, (640, 480)) == pytest.approx(4 * base)
    fast = dataclasses.replace(d, tracking=dataclasses.replace(d.tracking, neon_speedup=2.0))
    assert tracking_cost(fast, (320, 240)) == pytest.approx(base / 2)
    no_neon = dataclasses.replace(fast, cpu=dataclasses.replace(d.cpu, neon=False))
    assert tracking_cost(no_neon, (320, 240)) == pytest.approx(base)


@pytest.mark.parametrize(
    ("section", "field"),
    [
        ("gpu", "clock_mhz"),
        ("gpu", "texel_rate_mtex_s"),
        ("gpu", "bandwidth_gb_s"),
        ("driver", "upload_mb_s"),
        ("cpu", "mhz"),
        ("display", "refresh_hz"),
    ],
)
@pytest.mark.parametrize("bad", [0.0, -1.0, float("nan")])
def test_bad_rate_raises_profile_error_naming_the_key(section, field, bad):
    p = load_profile("xoom")
    broken = dataclasses.replace(
        p, **{section: dataclasses.replace(getattr(p, section), **{field: bad})}
    )
    with pytest.raises(ProfileError, match=rf"key '{section}\.{field}' must be > 0"):
        estimate(FrameTrace(), broken)


def test_negative_overhead_raises_profile_error():
    p = load_profile("droid")
    broken = dataclasses.replace(p, driver=dataclasses.replace(p.driver, draw_overhead_us=-5.0))
    with pytest.raises(ProfileError, match=r"'driver\.draw_overhead_us' must be >= 0, got -5\.0"):
        estimate(FrameTrace(), broken)


@st.composite
def traces(draw):
    b = TraceBuilder()
    for _ in range(draw(st.integers(0, 30))):
        kind = draw(st.sampled_from(["bind", "clear", "draw", "upload", "read"]))
        if kind == "bind":
            b.bind_framebuffer(
                draw(st.sampled_from(["screen", "a", "b"])),
                (draw(st.integers(0, 4096)), draw(st.integers(0, 4096))),
                depth_bytes_per_pixel=draw(st.sampled_from([0, 2, 3])),
            )
        elif kind == "clear":
            b.clear(color=draw(st.booleans()), pixels=draw(st.integers(0, 10**8)))
        elif kind == "draw":
            b.draw(
                "p",
                fragments=draw(st.integers(0, 10**12)),
                cycles_per_fragment=draw(st.floats(0, 1e6)),
                lookups=draw(st.floats(0, 64)),
                vertices=draw(st.integers(0, 10**7)),
            )
        elif kind == "upload":
            b.upload("t", draw(st.integers(0, 10**12)), "rgb8", (1, 1))
        else:
            b.readback("screen", draw(st.integers(0, 10**10)), "rgba8", (1, 1))
    return b.build()


@given(trace=traces(), device=st.sampled_from(DEVICES))
def test_any_trace_gives_finite_costs_whose_breakdown_sums_to_ms(trace, device):
    _finite(estimate(trace, device))


@given(trace=traces())
def test_adding_a_draw_never_makes_a_frame_cheaper(trace):
    b = TraceBuilder()
    b.bind_framebuffer("screen", (854, 480))
    b.draw("extra", fragments=10**5, cycles_per_fragment=20, lookups=1)
    more = trace.concat(b.build())
    for device in ("droid", "xoom"):
        assert estimate(more, device).ms >= estimate(trace, device).ms - 1e-9
