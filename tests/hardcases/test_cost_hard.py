"""Cost-model hard cases: empty traces, zero fragments, enormous counts — on every profile.

The documented contract of :func:`andar_py.device.estimate`: always finite; an empty trace
costs the per-frame overhead; absurd counts saturate instead of overflowing. On top of that
the model must be monotonic: more work never makes a frame cheaper.
"""

from __future__ import annotations

import json
import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from andar_py.device import FrameTrace, TraceBuilder, estimate, profile_names
from andar_py.device.trace import SCREEN
from andar_py.errors import AndarError, FormatError

from ._guards import only_andar_errors

PROFILES = profile_names()
SIZE = (854, 480)


def assert_finite_cost(cost) -> None:
    for name in ("ms", "fps", "frame_ms", "gpu_ms", "cpu_ms", "tracking_ms", "tracking_fps"):
        v = getattr(cost, name)
        assert isinstance(v, float) and math.isfinite(v), f"{name} = {v!r}"
        assert v >= 0.0, f"{name} = {v!r}"
    assert cost.fps > 0.0
    for k, v in cost.breakdown.items():
        assert math.isfinite(v), f"breakdown[{k!r}] = {v!r}"
        # every term is a cost except the overlap credit, which takes back min(cpu, gpu)
        assert (v <= 0.0) if k == "cpu_gpu_overlap" else (v >= 0.0), f"breakdown[{k!r}] = {v!r}"
    json.dumps(cost.to_json(), allow_nan=False)  # machine output stays valid JSON


def frame(fragments: int, cycles: float = 8.0, lookups: float = 1.0, draws: int = 1) -> FrameTrace:
    b = TraceBuilder(meta={"size": SIZE})
    b.bind_framebuffer(SCREEN, SIZE, depth_bytes_per_pixel=3)
    b.clear()
    for _ in range(draws):
        b.draw("reflection", fragments=fragments, cycles_per_fragment=cycles, lookups=lookups)
    return b.build()


@pytest.mark.parametrize("device", PROFILES)
def test_empty_trace_costs_only_the_per_frame_overhead(device):
    cost = estimate(TraceBuilder().build(), device)
    assert_finite_cost(cost)
    assert cost.fps <= 1000.0 / max(cost.ms, 1e-300) + 1e-9
    assert cost.counts.get("draws", 0) == 0


@pytest.mark.parametrize("device", PROFILES)
def test_zero_fragment_draws_cost_no_more_than_their_draw_overhead(device):
    empty = estimate(frame(0, draws=0), device)
    zero = estimate(frame(0, draws=5), device)
    some = estimate(frame(1000, draws=5), device)
    for c in (empty, zero, some):
        assert_finite_cost(c)
    assert empty.ms <= zero.ms <= some.ms


@pytest.mark.parametrize("device", PROFILES)
@pytest.mark.parametrize("fragments", [2**31, 2**53 + 1, 2**63, 2**64, 10**30, 10**400])
def test_enormous_fragment_counts_saturate_to_a_finite_cost(device, fragments):
    out = only_andar_errors(estimate, frame(fragments), device, names=("fragments",))
    if isinstance(out, AndarError):
        return  # refusing an impossible count (naming it) is also documented behaviour
    assert_finite_cost(out)
    assert out.ms >= estimate(frame(10**6), device).ms


@pytest.mark.parametrize("device", PROFILES)
@pytest.mark.parametrize("cycles", [0.0, 1e-300, 1e6, 1e300, 1.7e308])
def test_extreme_cycles_per_fragment_stay_finite(device, cycles):
    out = only_andar_errors(estimate, frame(854 * 480, cycles=cycles), device, names=("cycles",))
    if not isinstance(out, AndarError):
        assert_finite_cost(out)


@pytest.mark.parametrize("bad", [math.nan, math.inf, -1.0])
def test_non_finite_or_negative_rates_in_a_trace_are_rejected_naming_the_field(bad):
    b = TraceBuilder(meta={"size": SIZE})
    with pytest.raises(AndarError, match=r"cycles_per_fragment|lookups"):
        b.draw("reflection", fragments=10, cycles_per_fragment=bad)


@given(
    st.sampled_from(PROFILES),
    st.lists(
        st.tuples(
            st.integers(0, 2**70),  # fragments
            st.floats(0.0, 1e6),  # cycles per fragment
            st.floats(0.0, 64.0),  # lookups
            st.integers(0, 2**40),  # upload bytes
            st.booleans(),  # switch framebuffer first
        ),
        max_size=12,
    ),
    st.integers(0, 2**40),
)
def test_cost_of_any_trace_is_finite_and_grows_with_the_work(device, draws, extra):
    b = TraceBuilder(meta={"size": SIZE})
    for k, (frags, cyc, look, up, switch) in enumerate(draws):
        if switch:
            b.bind_framebuffer(f"fbo{k % 3}" if k % 2 else SCREEN, (256, 256))
        b.upload("camera", up, "rgb8", (640, 480))
        b.draw("reflection", fragments=frags, cycles_per_fragment=cyc, lookups=look)
    base = estimate(b.build(), device)
    assert_finite_cost(base)
    b.draw("reflection", fragments=extra, cycles_per_fragment=10.0, lookups=1.0)
    more = estimate(b.build(), device)
    assert_finite_cost(more)
    assert more.ms >= base.ms


# --------------------------------------------------------------------------- trace JSON

_values = st.recursive(
    st.one_of(
        st.none(),
        st.booleans(),
        st.integers(-(2**70), 2**70),
        st.floats(),
        st.text(max_size=10),
    ),
    lambda c: st.one_of(
        st.lists(c, max_size=4), st.dictionaries(st.text(max_size=12), c, max_size=5)
    ),
    max_leaves=20,
)
_event_keys = st.sampled_from(
    [
        "kind",
        "program",
        "target",
        "mode",
        "vertices",
        "primitives",
        "fragments",
        "cycles_per_fragment",
        "texture_lookups_per_fragment",
        "bytes",
        "size",
        "texture",
    ]
)
_kinds = st.sampled_from(
    ["draw", "clear", "upload", "bind_framebuffer", "readback", "warning", "nope", ""]
)
_events = st.dictionaries(_event_keys, _values, max_size=8).flatmap(
    lambda d: _kinds.map(lambda k: {**d, "kind": k})
)


@given(st.one_of(_values, st.fixed_dictionaries({"meta": _values, "events": st.lists(_events)})))
def test_fuzzed_trace_json_loads_or_raises_format_error_naming_the_source(obj):
    out = only_andar_errors(
        FrameTrace.loads, json.dumps(obj), source="fuzzed_trace.json", names=("fuzzed_trace.json",)
    )
    if isinstance(out, AndarError):
        assert isinstance(out, FormatError), type(out).__name__
    else:
        for device in ("droid", "xoom"):
            assert_finite_cost(estimate(out, device))


@given(st.text(max_size=80))
def test_random_text_as_a_trace_raises_format_error(text):
    out = only_andar_errors(FrameTrace.loads, text, source="t.json", names=("t.json",))
    assert isinstance(out, (FrameTrace, FormatError))
