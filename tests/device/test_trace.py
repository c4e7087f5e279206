"""FrameTrace: hand-built traces, JSON round trip, bad input."""

from __future__ import annotations

import pytest

from andar_py.device.trace import (
    Clear,
    Draw,
    FramebufferBind,
    FrameTrace,
    ProgramBind,
    TraceBuilder,
    TraceWarning,
    Upload,
)
from andar_py.errors import FormatError


def _trace() -> FrameTrace:
    b = TraceBuilder(meta={"device": "droid", "size": (854, 480), "camera_size": (640, 480)})
    b.upload("camera", 640 * 480 * 3, "rgb8", (640, 480))
    b.bind_framebuffer("screen", (854, 480), depth_bytes_per_pixel=3)
    b.clear()
    b.draw(
        "background",
        fragments=854 * 480,
        cycles_per_fragment=3,
        lookups=1,
        vertices=4,
        primitives=2,
        mode="triangle_strip",
        textures=["camera"],
    )
    b.bind_framebuffer("cube:+x", (256, 256))
    b.clear(depth=False, pixels=100)
    b.draw("cube_map", fragments=65536, cycles_per_fragment=12.5, lookups=1)
    b.bind_texture("cube", 0)
    b.readback("screen", 854 * 480 * 4, "rgba8", (854, 480))
    b.warn("npot_wrap", "texture('camera')", "samples black")
    return b.build()


def test_builder_records_events_in_order_with_targets():
    t = _trace()
    kinds = [e.kind.value for e in t]
    assert kinds[:4] == ["upload", "bind_framebuffer", "clear", "bind_program"]
    draws = t.draws
    assert [d.target for d in draws] == ["screen", "cube:+x"]
    assert draws[0].primitives == 2 and draws[1].primitives == 1
    clears = t.of(Clear)
    assert clears[0].whole and not clears[1].whole and clears[1].pixels == 100
    assert t.fragments == 854 * 480 + 65536
    assert t.warnings[0].rule == "npot_wrap"
    assert t.counts()["draw"] == 2


def test_program_and_texture_binds_are_recorded_only_on_change():
    b = TraceBuilder()
    b.draw("p", fragments=1, cycles_per_fragment=1)
    b.draw("p", fragments=1, cycles_per_fragment=1)
    b.bind_texture("t", 0)
    b.bind_texture("t", 0)
    b.bind_texture("t", 1)
    t = b.build()
    assert len(t.of(ProgramBind)) == 1
    assert t.counts()["bind_texture"] == 2


def test_json_round_trip_is_exact():
    t = _trace()
    back = FrameTrace.loads(t.dumps())
    assert back.events == t.events
    assert dict(back.meta) == dict(t.meta)
    assert back.to_json() == t.to_json()


def test_save_and_load(tmp_path):
    t = _trace()
    path = tmp_path / "trace.json"
    t.save(path)
    assert FrameTrace.load(path).events == t.events


def test_every_event_kind_survives_json():
    t = _trace()
    types = {type(e) for e in FrameTrace.from_json(t.to_json()).events}
    assert {Upload, FramebufferBind, Clear, Draw, ProgramBind, TraceWarning} <= types


def test_a_malformed_trace_file_is_quoted_briefly_in_the_error(tmp_path):
    path = tmp_path / "trace.json"
    path.write_text("[" + ", ".join(["1"] * 100_000) + "]")
    with pytest.raises(
        FormatError, match=r"expected \{'meta': \.\.\., 'events'.*got \[1, 1"
    ) as exc:
        FrameTrace.load(path)
    assert len(str(exc.value)) < 400
    missing_fields = {"events": [{"kind": "draw", "program": "x" * 100_000}]}
    with pytest.raises(
        FormatError, match=r"bad 'draw' event \{'kind': 'draw', 'program': 'xx"
    ) as exc:
        FrameTrace.from_json(missing_fields)
    assert len(str(exc.value)) < 400


def test_bad_json_names_the_event():
    with pytest.raises(FormatError, match=r"events\[0\]: unknown event kind 'teleport'"):
        FrameTrace.from_json({"events": [{"kind": "teleport"}]})
    with pytest.raises(FormatError, match="invalid JSON"):
        FrameTrace.loads("{")
    with pytest.raises(FormatError, match="expected"):
        FrameTrace.from_json([1, 2])
    with pytest.raises(FormatError, match=r"events\[0\]: bad 'draw' event"):
        FrameTrace.from_json({"events": [{"kind": "draw", "program": "p"}]})


@pytest.mark.parametrize(
    ("field", "value", "message"),
    [
        ("fragments", "x", "'fragments' must be a finite count, got 'x'"),
        ("vertices", -3, "'vertices' must be >= 0, got -3"),
        ("cycles_per_fragment", None, "'cycles_per_fragment' must be a finite number"),
        ("target", 3, "'target' must be a string, got 3"),
        ("depth_test", 1, "'depth_test' must be true or false, got 1"),
        ("textures", [1], "'textures' must be a list of strings"),
    ],
)
def test_bad_event_field_is_a_format_error_naming_event_and_field(field, value, message):
    event = _trace().to_json()["events"][4]  # the background draw
    assert event["kind"] == "draw"
    event[field] = value
    with pytest.raises(FormatError, match=r"t\.json: events\[0\]: 'draw': .*" + message):
        FrameTrace.from_json({"events": [event]}, source="t.json")


def test_bad_size_and_undecodable_file_are_format_errors(tmp_path):
    bind = {"kind": "bind_framebuffer", "target": "screen", "size": 5}
    with pytest.raises(FormatError, match=r"'size' must be \[w, h\], got 5"):
        FrameTrace.from_json({"events": [bind]})
    path = tmp_path / "trace.json"
    path.write_bytes(b"\xff\xfe")
    with pytest.raises(FormatError, match=r"trace\.json': not UTF-8 text"):
        FrameTrace.load(path)


def test_builder_rejects_negative_and_non_finite_counts():
    b = TraceBuilder()
    with pytest.raises(FormatError, match="'fragments' must be >= 0, got -1"):
        b.draw("p", fragments=-1, cycles_per_fragment=1)
    with pytest.raises(FormatError, match="'cycles_per_fragment' must be a finite number"):
        b.draw("p", fragments=1, cycles_per_fragment=float("nan"))
    with pytest.raises(FormatError, match="'bytes' must be >= 0"):
        b.upload("t", -5, "rgb8", (1, 1))


def test_concat_and_with_meta():
    t = _trace()
    both = t.concat(t).with_meta(order="paper")
    assert len(both) == 2 * len(t)
    assert both.meta["order"] == "paper" and both.meta["device"] == "droid"


def test_empty_trace_round_trips():
    t = FrameTrace()
    assert FrameTrace.loads(t.dumps()).events == ()
