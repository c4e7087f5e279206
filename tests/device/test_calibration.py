"""The model reproduces the paper's reflection rates: Droid 3, Harmony 12, Xoom 60 (±15 %)."""

from __future__ import annotations

import pytest

from andar_py.device import load_profile
from andar_py.device.cost import PAPER_FPS, PAPER_TOLERANCE, calibration_report, estimate
from andar_py.device.trace import FrameTrace
from andar_py.device.workloads import (
    EFFECTS,
    effect_trace,
    fit_calibration,
    reflection_traces,
)
from andar_py.errors import ConfigError, ProfileError


@pytest.mark.parametrize("order", ["fbo_first", "paper"])
def test_reflection_workload_matches_the_paper_within_tolerance(order):
    report = calibration_report(reflection_traces(order))
    print(report.to_text())  # the residuals, visible with -s
    assert {r.device for r in report.rows} == set(PAPER_FPS)
    for row in report.rows:
        assert abs(row.residual) <= PAPER_TOLERANCE, report.to_text()
    assert report.ok


def test_xoom_is_gpu_bound_near_the_vsync_cap():
    cost = estimate(effect_trace("reflection", "xoom"), "xoom")
    assert cost.gpu_ms > cost.cpu_ms
    assert cost.fps >= 60.0 * (1 - PAPER_TOLERANCE)
    assert estimate(effect_trace("background", "xoom"), "xoom").vsync_capped


def test_harmony_is_slow_because_of_its_debug_driver_not_its_gpu():
    trace = effect_trace("reflection", "harmony")
    cost = estimate(trace, "harmony")
    assert cost.cpu_ms > 4 * cost.gpu_ms
    assert cost.breakdown["driver_draw"] + cost.breakdown["upload"] > cost.gpu_ms


def test_fitted_parameters_in_the_profiles_match_a_fresh_fit():
    fitted = fit_calibration()
    droid, harmony = load_profile("droid"), load_profile("harmony")
    assert fitted["droid.tracking.cycles_per_pixel"] == pytest.approx(
        droid.tracking.cycles_per_pixel, rel=0.02
    )
    assert fitted["harmony.driver.debug_factor"] == pytest.approx(
        harmony.driver.debug_factor, rel=0.02
    )
    # the tracking cost is an algorithm property: every profile carries the same value
    for name in ("harmony", "xoom", "es2-minimum", "desktop"):
        assert load_profile(name).tracking.cycles_per_pixel == droid.tracking.cycles_per_pixel


def test_report_names_the_fitted_parameters_and_flags_misses():
    report = calibration_report(reflection_traces())
    rows = {r.device: r for r in report.rows}
    assert any("debug_factor" in c for c in rows["harmony"].calibrated)
    assert rows["xoom"].calibrated == ()
    empty = calibration_report({"xoom": FrameTrace()}, tolerance=0.0)
    assert empty.rows[0].within  # an empty frame on the Xoom is vsync-capped at 60
    # an empty frame on the Harmony pays only the per-frame overhead: far above 12 FPS
    miss = calibration_report({"harmony": FrameTrace()}, tolerance=0.01)
    assert not miss.ok and not miss.rows[0].within and miss.rows[0].residual > 0.01
    assert "OUTSIDE ±1%" in miss.to_text()


def test_calibration_report_rejects_devices_without_a_paper_figure():
    with pytest.raises(ProfileError, match="no paper figure for device 'desktop'"):
        calibration_report({"desktop": FrameTrace()})


@pytest.mark.parametrize("device", ["droid", "harmony", "xoom"])
def test_effects_cost_more_as_they_add_passes(device):
    ms = [estimate(effect_trace(e, device), device).gpu_ms for e in EFFECTS]
    assert ms == sorted(ms)


def test_effect_trace_rejects_bad_arguments():
    with pytest.raises(ConfigError, match="effect must be one of"):
        effect_trace("bloom", "droid")
    with pytest.raises(ConfigError, match="order must be"):
        effect_trace("reflection", "droid", order="random")  # type: ignore[arg-type]
    with pytest.raises(ConfigError, match="coverage must be in"):
        effect_trace("reflection", "droid", coverage=1.5)


def test_reordering_fbo_passes_saves_gpu_time_on_the_tiler():
    paper = estimate(effect_trace("reflection", "droid", order="paper"), "droid")
    first = estimate(effect_trace("reflection", "droid", order="fbo_first"), "droid")
    assert paper.counts["switches_after_screen"] == 1
    assert paper.gpu_ms - first.gpu_ms > 1.0
    xp = estimate(effect_trace("reflection", "xoom", order="paper"), "xoom")
    xf = estimate(effect_trace("reflection", "xoom", order="fbo_first"), "xoom")
    assert 0 <= xp.gpu_ms - xf.gpu_ms < paper.gpu_ms - first.gpu_ms


def test_bench_trace_uses_the_renderer_hook_when_present(monkeypatch):
    import andar_py.device.workloads as workloads
    from andar_py.device.trace import TraceBuilder

    def hook(effect, profile, *, order):
        b = TraceBuilder(meta={"source": "render", "effect": effect, "order": order})
        b.bind_framebuffer("screen", profile.display.size)
        b.draw("bg", fragments=10, cycles_per_fragment=1)
        b.readback("screen", 40, "rgba8", (5, 2))
        return b.build()

    monkeypatch.setattr(workloads, "_render_hook", lambda: hook)
    t = workloads.bench_trace("diffuse", "xoom", order="paper")
    assert t.meta["source"] == "render" and t.meta["order"] == "paper"
    assert t.counts().get("readback", 0) == 0  # the display stand-in is dropped
    hand = workloads.bench_trace("diffuse", "xoom", prefer_render=False)
    assert hand.meta["source"] == "hand-built"
