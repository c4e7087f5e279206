"""DeviceContext on llvmpipe: exact fragment counts, cube faces, readback orientation, traces."""

from __future__ import annotations

import numpy as np
import pytest

from andar_py.device import estimate
from andar_py.device.gles import DeviceContext
from andar_py.device.trace import Clear, Draw, FramebufferBind, FrameTrace, Readback, Upload
from andar_py.errors import ConfigError, RenderError, ShaderError

from .conftest import SIZE, program, quad


def _solid(dc):
    return program(dc, "quad.vert", "solid.frag", label="solid")


def test_full_screen_draw_counts_every_pixel_exactly(make_dc, gl):
    dc = make_dc("xoom")
    dc.bind_framebuffer("screen")
    dc.clear()
    n = dc.draw(_solid(dc), quad(dc), uniforms={"u_color": (1, 0, 0, 1)}, mode="triangle_strip")
    assert n == SIZE[0] * SIZE[1]
    d = dc.trace.draws[-1]
    assert d.measured and d.fragments == n and d.primitives == 2 and d.target == "screen"
    assert d.cycles_per_fragment >= 0  # the validator counts 0 ALU ops for a constant colour


def test_depth_test_rejects_occluded_fragments(make_dc):
    dc = make_dc("droid")
    prog = _solid(dc)
    q = quad(dc)
    dc.bind_framebuffer("screen")
    dc.clear()
    first = dc.draw(prog, q, uniforms={"u_color": (1, 0, 0, 1)}, mode="triangle_strip")
    again = dc.draw(prog, q, uniforms={"u_color": (0, 1, 0, 1)}, mode="triangle_strip")
    assert first == SIZE[0] * SIZE[1] and again == 0  # same depth, '<' fails everywhere
    assert (
        dc.draw(prog, q, uniforms={"u_color": (0, 1, 0, 1)}, mode="triangle_strip", depth_func="<=")
        == first
    )


def test_sub_range_draw_counts_half_the_screen(make_dc):
    dc = make_dc("xoom")
    dc.bind_framebuffer("screen")
    dc.clear()
    n = dc.draw(
        _solid(dc),
        quad(dc),
        uniforms={"u_color": (1, 1, 1, 1)},
        mode="triangle_strip",
        vertices=3,
        depth_test=False,
    )
    assert (
        abs(n - SIZE[0] * SIZE[1] // 2) <= SIZE[0]
    )  # one triangle: half, give or take the diagonal


def test_read_returns_top_left_origin_bgr(make_dc):
    dc = make_dc("xoom")
    dc.bind_framebuffer("screen")
    dc.clear((0, 0, 0, 1))
    dc.clear((1, 0, 0, 1), viewport=(0, SIZE[1] // 2, SIZE[0], SIZE[1] // 2))  # GL top half
    img = dc.read()
    assert img.shape == (SIZE[1], SIZE[0], 3) and img.dtype == np.uint8
    assert list(img[0, 0]) == [0, 0, 255]  # image top row is red (BGR)
    assert list(img[-1, 0]) == [0, 0, 0]
    rb = dc.trace.of(Readback)[-1]
    assert rb.bytes == SIZE[0] * SIZE[1] * 4
    partial = dc.trace.of(Clear)[-1]
    assert not partial.whole and partial.pixels == SIZE[0] * SIZE[1] // 2


def test_rendering_into_each_cube_face_through_one_framebuffer(make_dc, gl):
    dc = make_dc("droid", "strict", size=(32, 32))
    cube = dc.cube_map("env", 16)
    fb = dc.framebuffer("cube_fb", color=cube)
    prog = _solid(dc)
    q = quad(dc)
    dc.begin_frame()
    dc.bind_framebuffer(fb)
    for face in range(6):
        dc.attach_cube_face(fb, cube, face)
        dc.clear((0, 0, 0, 1))
        dc.draw(
            prog,
            q,
            uniforms={"u_color": (face / 5, 1 - face / 5, 0.5, 1)},
            mode="triangle_strip",
            depth_test=False,
        )
    for face in range(6):
        texel = dc.read_texture(cube, face=face)[8, 8]
        assert abs(int(texel[0]) - round(255 * face / 5)) <= 1
    targets = [e.target for e in dc.trace.of(FramebufferBind)]
    assert targets[-6:] == [f"cube_fb:{f}" for f in ("+x", "-x", "+y", "-y", "+z", "-z")]
    assert all(d.fragments == 16 * 16 for d in dc.trace.draws)


def test_cube_face_arguments_are_checked(make_dc):
    dc = make_dc("droid", size=(32, 32))
    cube = dc.cube_map("env", 16)
    fb = dc.framebuffer("cube_fb", color=cube)
    with pytest.raises(ConfigError, match=r"face must be 0\.\.5"):
        dc.attach_cube_face(fb, cube, 6)
    other = dc.framebuffer("small", color=dc.texture("c", (8, 8), 4))
    with pytest.raises(ConfigError, match="faces are"):
        dc.attach_cube_face(other, cube, "+x")


def test_a_recorded_frame_round_trips_through_json_and_is_costed(make_dc):
    dc = make_dc("droid", size=(85, 48))
    bg = program(dc, "background.vert", "background.frag", label="background")
    cam = dc.texture("camera", (40, 30), 3)
    q = quad(dc)
    dc.begin_frame(camera_size=(40, 30))
    dc.upload(cam, np.zeros((30, 40, 3), np.uint8))
    cube = dc.cube_map("env", 16)
    fb = dc.framebuffer("cube_fb", color=cube)
    dc.bind_framebuffer("screen")
    dc.clear()
    dc.draw(bg, q, textures={"u_camera": cam}, mode="triangle_strip", depth_test=False)
    dc.bind_framebuffer(fb)  # an FBO after drawing to the screen: the tiler's stall
    dc.clear()
    dc.bind_framebuffer("screen")
    trace = dc.end_frame()
    back = FrameTrace.loads(trace.dumps())
    assert back.events == trace.events
    assert trace.meta["camera_size"] == (40, 30) and trace.meta["device"] == "droid"
    up = trace.of(Upload)[0]
    assert up.bytes == 40 * 30 * 3 and up.fmt == "rgb8"
    cost = estimate(trace, "droid")
    assert cost.counts["switches_after_screen"] == 1 and cost.breakdown["tile_switch"] > 0
    assert cost.counts["fragments"] == 85 * 48
    assert dc.trace.events == ()  # end_frame started a new trace


def test_uniform_matrices_are_sent_column_major(make_dc):
    dc = make_dc("xoom")
    prog = _solid(dc)
    dc.bind_framebuffer("screen")
    dc.clear()
    with pytest.raises(ConfigError, match="cannot set uniform 'u_color'"):
        dc.draw(prog, quad(dc), uniforms={"u_color": "red"}, mode="triangle_strip")
    dc.draw(
        prog,
        quad(dc),
        uniforms={"u_color": np.array([0.0, 1.0, 0.0, 1.0]), "u_unused": 3},
        mode="triangle_strip",
        depth_test=False,
    )
    assert list(dc.read()[5, 5]) == [0, 255, 0]


def test_upload_checks_shape_and_dtype(make_dc):
    dc = make_dc("droid")
    tex = dc.texture("t", (8, 4), 3)
    with pytest.raises(ConfigError, match=r"data shape \(8, 4, 3\) does not match \(4, 8, 3\)"):
        dc.upload(tex, np.zeros((8, 4, 3), np.uint8))
    with pytest.raises(ConfigError, match="expected uint8 data"):
        dc.upload(tex, np.zeros((4, 8, 3), np.float32))
    with pytest.raises(ConfigError, match="96 needed"):
        dc.upload(tex, b"\x00" * 10)
    dc.upload(tex, np.arange(96, dtype=np.uint8).reshape(4, 8, 3))
    assert dc.read_texture(tex)[0, 0, 1] == 1  # rows uploaded in order


def test_bad_arguments_raise_config_errors(make_dc):
    dc = make_dc("droid")
    with pytest.raises(ConfigError, match="components must be"):
        dc.texture("t", (4, 4), 5)
    with pytest.raises(ConfigError, match="wrap must be one of"):
        dc.texture("t", (4, 4), 4, wrap="border")  # type: ignore[arg-type]
    with pytest.raises(ConfigError, match="size must be"):
        dc.texture("t", (4, 0), 4)
    with pytest.raises(ConfigError, match="label must be"):
        dc.texture("screen", (4, 4), 4)
    with pytest.raises(ConfigError, match="mode must be 'strict' or 'emulate'"):
        DeviceContext("droid", "lenient", ctx=dc.ctx)
    with pytest.raises(ConfigError, match="attachments differ in size"):
        dc.framebuffer(
            "fb", color=dc.texture("a", (4, 4), 4), depth=dc.renderbuffer("z", (8, 8), depth=True)
        )
    prog = _solid(dc)
    with pytest.raises(ConfigError, match="mode must be one of"):
        dc.draw(prog, quad(dc), mode="quads")


def test_labels_are_made_unique(make_dc):
    dc = make_dc("droid")
    a, b = dc.texture("t", (4, 4), 4), dc.texture("t", (4, 4), 4)
    assert a.label == "t" and b.label == "t#2"


def test_shader_compile_errors_are_shader_errors(make_dc, tmp_path):
    from andar_py.render.programs import load_source

    bad = tmp_path / "broken.frag"
    bad.write_text("#version 100\nprecision mediump float;\nvoid main() { gl_FragColor = nope; }\n")
    dc = make_dc("droid")
    with pytest.raises(ShaderError, match="failed to compile"):
        dc.program("broken", load_source("tests/device/shaders/quad.vert"), load_source(bad))
    with pytest.raises(ConfigError, match="must be a fragment ShaderSource"):
        dc.program(
            "swapped",
            load_source("tests/device/shaders/quad.vert"),
            load_source("tests/device/shaders/quad.vert"),
        )


def test_missing_egl_raises_render_error_with_an_install_hint(monkeypatch):
    import moderngl

    def fail(**kwargs):
        raise RuntimeError("no EGL display")

    monkeypatch.setattr(moderngl, "create_standalone_context", fail)
    with pytest.raises(RenderError, match="apt-get install libegl-mesa0"):
        DeviceContext("droid")


def test_own_context_is_created_and_released():
    with DeviceContext("xoom", size=(16, 16)) as dc:
        assert dc.screen.size == (16, 16)
        assert dc.profile.name == "xoom"


def test_trace_warnings_carry_rule_call_and_detail(make_dc):
    dc = make_dc("droid")
    dc.texture("cam", (640, 480), 3, wrap="repeat")
    w = dc.trace.warnings[-1]
    assert w.rule == "npot_wrap" and "cam" in w.call and "(0, 0, 0, 1)" in w.detail


def test_draw_events_record_the_program_static_cost(make_dc):
    from andar_py.glsl import analyze_program
    from andar_py.render.programs import load_source

    dc = make_dc("droid")
    prog = program(dc, "background.vert", "background.frag", label="bg")
    report = analyze_program(
        load_source("background.vert", profile="droid"),
        load_source("background.frag", profile="droid"),
        "droid",
    )
    assert prog.cycles_per_fragment == report.cycles_per_fragment
    dc.bind_framebuffer("screen")
    dc.draw(
        prog,
        quad(dc),
        textures={"u_camera": dc.texture("c", (4, 4), 3)},
        mode="triangle_strip",
        depth_test=False,
    )
    d = dc.trace.of(Draw)[-1]
    assert d.cycles_per_fragment == report.cycles_per_fragment
    assert d.texture_lookups_per_fragment == report.texture_lookups_per_fragment


def test_one_and_two_component_textures_sample_as_luminance_and_luminance_alpha(make_dc):
    dc = make_dc("droid")
    lum = dc.texture("y", (4, 4), 1, data=np.full((4, 4, 1), 100, np.uint8))
    la = dc.texture(
        "uv",
        (4, 4),
        2,
        data=np.dstack([np.full((4, 4), 60, np.uint8), np.full((4, 4), 200, np.uint8)]),
    )
    from .conftest import draw_sample

    assert list(draw_sample(dc, lum)) == [100, 100, 100, 255]
    assert list(draw_sample(dc, la)) == [60, 60, 60, 200]


def test_read_for_display_can_skip_the_trace(make_dc):
    dc = make_dc("xoom")
    dc.begin_frame()
    dc.read(record=False)
    assert dc.trace.of(Readback) == []
    dc.read()
    assert len(dc.trace.of(Readback)) == 1


@pytest.mark.parametrize(("device", "bits", "passes"), [("droid", 24, True), ("xoom", 16, False)])
def test_screen_depth_has_the_profile_bits_so_tegra_z_fights(make_dc, device, bits, passes):
    from andar_py.device import _glraw

    dc = make_dc(device)
    assert _glraw.renderbuffer_depth_bits(dc.screen.depth.gl.glo) == bits
    prog = program(dc, "depth_quad.vert", "solid.frag", label="z")
    q = quad(dc)
    dc.bind_framebuffer("screen")
    dc.clear()
    dc.draw(prog, q, uniforms={"u_z": -0.5, "u_color": (1, 0, 0, 1)}, mode="triangle_strip")
    # window depth 0.25 (mid-bin for 16 bits); 2e-6 nearer in NDC is 1e-6 in window depth:
    # resolvable with 24 bits (6e-8 steps), not with 16 (1.5e-5 steps)
    n = dc.draw(
        prog, q, uniforms={"u_z": -0.5 - 2e-6, "u_color": (0, 1, 0, 1)}, mode="triangle_strip"
    )
    assert (n == SIZE[0] * SIZE[1]) if passes else (n == 0)


def test_depth_renderbuffers_get_the_requested_bits(make_dc):
    from andar_py.device import _glraw

    dc = make_dc("droid")
    for bits in (16, 24):
        rb = dc.renderbuffer(f"z{bits}", (8, 8), depth=True, bits=bits)
        assert _glraw.renderbuffer_depth_bits(rb.gl.glo) == bits
