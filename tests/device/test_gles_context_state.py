"""DeviceContext state: deferred fragment counts, the bound target and the current context."""

from __future__ import annotations

from .conftest import program, quad

HALF = (32, 48)  # px: the left half of the 64x48 test screen


def _three_draws(dc, *, count: bool) -> tuple[list[int], list[int]]:
    prog = program(dc, "quad.vert", "solid.frag", label="solid")
    dc.begin_frame()
    dc.bind_framebuffer("screen")
    dc.clear((0, 0, 0, 1))
    returned = [
        dc.draw(prog, quad(dc), mode="triangle_strip", depth_test=False, count=count),
        dc.draw(prog, quad(dc), mode="triangle_strip", depth_test=False, count=count, vertices=3),
        dc.draw(prog, quad(dc), mode="triangle_strip", depth_test=False, count=count),
    ]
    trace = dc.end_frame()
    return returned, [d.fragments for d in trace.draws]


def test_deferred_counts_fill_the_trace_with_the_same_fragments_as_eager_counts(make_dc):
    eager_returned, eager = _three_draws(make_dc("xoom"), count=True)
    lazy_returned, lazy = _three_draws(make_dc("xoom"), count=False)
    assert eager == [64 * 48, 64 * 48 // 2, 64 * 48]
    assert lazy == eager and eager_returned == eager
    assert lazy_returned == [0, 0, 0]


def test_reading_the_trace_midframe_resolves_the_pending_counts(make_dc):
    dc = make_dc("droid")
    prog = program(dc, "quad.vert", "solid.frag", label="solid")
    dc.begin_frame()
    dc.bind_framebuffer("screen")
    dc.draw(prog, quad(dc), mode="triangle_strip", depth_test=False, count=False)
    assert [d.fragments for d in dc.trace.draws] == [64 * 48]
    assert [d.fragments for d in dc.end_frame().draws] == [64 * 48]


def test_a_draw_before_any_bind_lands_on_the_screen_stand_in_without_gl_errors(gl):
    from andar_py.device.gles import DeviceContext

    dc = DeviceContext("xoom", size=(64, 48), ctx=gl)
    try:
        prog = program(dc, "quad.vert", "solid.frag", label="solid")
        n = dc.draw(prog, quad(dc), mode="triangle_strip", depth_test=False)
        assert n == 64 * 48
        assert gl.error == "GL_NO_ERROR"
    finally:
        dc.release()
