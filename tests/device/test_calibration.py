"""The model reproduces the paper's reflection rates on the recorded bench frames: Droid 3,
Harmony 12, Xoom 60 (±15 %); the profiles hold the values a fresh fit finds."""

from __future__ import annotations

import pytest

from andar_py.bench import EFFECTS, Workbench, bench_trace, check_calibration, fit_calibration
from andar_py.device import load_profile
from andar_py.device.cost import PAPER_FPS, PAPER_TOLERANCE, calibration_report, estimate
from andar_py.device.trace import FrameTrace
from andar_py.errors import ConfigError, ProfileError


@pytest.fixture(scope="module")
def bench(gl_context):
    with Workbench(ctx=gl_context) as wb:
        yield wb


@pytest.mark.parametrize("order", ["fbo_first", "paper"])
def test_reflection_workload_matches_the_paper_within_tolerance(bench, order):
    traces = {d: bench_trace("reflection", d, order=order, bench=bench) for d in PAPER_FPS}
    report = calibration_report(traces)
    print(report.to_text())  # the residuals, visible with -s
    assert {r.device for r in report.rows} == set(PAPER_FPS)
    for row in report.rows:
        assert abs(row.residual) <= PAPER_TOLERANCE, report.to_text()
    assert report.ok


def test_xoom_is_gpu_bound_near_the_vsync_cap(bench):
    cost = estimate(bench_trace("reflection", "xoom", bench=bench), "xoom")
    assert cost.gpu_ms > cost.cpu_ms
    assert cost.fps >= 60.0 * (1 - PAPER_TOLERANCE)
    assert estimate(bench_trace("background", "xoom", bench=bench), "xoom").vsync_capped


def test_harmony_is_slow_because_of_its_debug_driver_not_its_gpu(bench):
    trace = bench_trace("reflection", "harmony", bench=bench)
    cost = estimate(trace, "harmony")
    assert cost.cpu_ms > 4 * cost.gpu_ms
    assert cost.breakdown["driver_draw"] + cost.breakdown["upload"] > cost.gpu_ms


def test_fitted_parameters_in_the_profiles_match_a_fresh_fit(bench):
    fitted = fit_calibration(bench=bench)
    droid, harmony = load_profile("droid"), load_profile("harmony")
    assert list(fitted) == ["droid.tracking.cycles_per_pixel", "harmony.driver.debug_factor"]
    assert fitted["droid.tracking.cycles_per_pixel"].fitted == pytest.approx(
        droid.tracking.cycles_per_pixel, rel=0.02
    )
    assert fitted["harmony.driver.debug_factor"].fitted == pytest.approx(
        harmony.driver.debug_factor, rel=0.02
    )
    for row in fitted.values():
        assert row.profile == pytest.approx(row.fitted, rel=0.02) and "paper" in row.fitted_to
    # the tracking cost is an algorithm property: every profile carries the same value
    for name in ("harmony", "xoom", "es2-minimum", "desktop"):
        assert load_profile(name).tracking.cycles_per_pixel == droid.tracking.cycles_per_pixel


def test_a_fit_on_the_given_frames_records_only_the_missing_ones(bench):
    droid = bench_trace("reflection", "droid", bench=bench)
    slower = FrameTrace(droid.events * 2, droid.meta)  # twice the draws: less tracking fits
    fitted = fit_calibration({"droid": slower}, bench=bench)
    fresh = fit_calibration(bench=bench)
    key = "droid.tracking.cycles_per_pixel"
    assert fitted[key].fitted < fresh[key].fitted
    assert fitted["harmony.driver.debug_factor"] == fresh["harmony.driver.debug_factor"]


def test_report_names_the_fitted_parameters_and_flags_misses(bench):
    report = check_calibration(bench=bench)
    rows = {r.device: r for r in report.rows}
    assert any("debug_factor" in c for c in rows["harmony"].calibrated)
    assert rows["xoom"].calibrated == ()
    empty = calibration_report({"xoom": FrameTrace()}, tolerance=0.0)
    assert empty.rows[0].within  # an empty frame on the Xoom is vsync-capped at 60
    # an empty frame on the Harmony pays only the per-frame overhead: far above 12 FPS
    miss = calibration_report({"harmony": FrameTrace()}, tolerance=0.01)
    assert not miss.ok and not miss.rows[0].within and miss.rows[0].residual > 0.01
    assert "OUTSIDE ±1%" in miss.to_text()


def test_calibration_report_rejects_devices_without_a_paper_figure(bench):
    with pytest.raises(ProfileError, match="no paper figure for device 'desktop'"):
        calibration_report({"desktop": FrameTrace()})
    with pytest.raises(ProfileError, match="no paper figure for device 'desktop'"):
        check_calibration(["desktop"], bench=bench)


def test_a_device_that_is_not_a_name_is_a_profile_error_not_a_type_error():
    with pytest.raises(ProfileError, match=r"no paper figure for device \['droid'\]"):
        check_calibration([["droid"]])


@pytest.mark.parametrize("device", ["droid", "harmony", "xoom"])
def test_effects_cost_more_as_they_add_passes(bench, device):
    ms = [estimate(bench_trace(e, device, bench=bench), device).gpu_ms for e in EFFECTS]
    assert ms == sorted(ms)


def test_bench_trace_rejects_bad_arguments(bench):
    with pytest.raises(ConfigError, match="effect must be one of"):
        bench_trace("bloom", "droid", bench=bench)
    with pytest.raises(ConfigError, match="order must be"):
        bench_trace("reflection", "droid", order="random", bench=bench)
    with pytest.raises(ProfileError, match="unknown device profile 'nexus'"):
        bench_trace("reflection", "nexus", bench=bench)


def test_reordering_fbo_passes_saves_gpu_time_on_the_tiler(bench):
    paper = estimate(bench_trace("reflection", "droid", order="paper", bench=bench), "droid")
    first = estimate(bench_trace("reflection", "droid", order="fbo_first", bench=bench), "droid")
    assert paper.counts["switches_after_screen"] == 1
    assert paper.gpu_ms - first.gpu_ms > 1.0
    xp = estimate(bench_trace("reflection", "xoom", order="paper", bench=bench), "xoom")
    xf = estimate(bench_trace("reflection", "xoom", order="fbo_first", bench=bench), "xoom")
    assert 0 <= xp.gpu_ms - xf.gpu_ms < paper.gpu_ms - first.gpu_ms


def test_contact_shadows_add_a_draw_and_lower_the_harmony_fit(bench):
    plain = bench_trace("reflection", "harmony", bench=bench)
    shadowed = bench_trace("reflection", "harmony", shadows=True, bench=bench)
    assert shadowed.meta["shadows"] and not plain.meta["shadows"]
    assert len(shadowed.draws) == len(plain.draws) + 1
    assert "shadow" in {d.program for d in shadowed.draws}
    p = load_profile("harmony")
    assert estimate(shadowed, p).cpu_ms > estimate(plain, p).cpu_ms
    with_shadow = fit_calibration({"harmony": shadowed}, bench=bench)
    without = fit_calibration({"harmony": plain}, bench=bench)
    key = "harmony.driver.debug_factor"
    # the paper's frame had no shadow: fitting one would charge its draw to the debug driver
    assert with_shadow[key].fitted < without[key].fitted
