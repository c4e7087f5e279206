"""Every profile rule of DeviceContext, in strict mode (ProfileViolation) and emulate mode
(what the device did + a warning in the trace), on a real llvmpipe context."""

from __future__ import annotations

import numpy as np
import pytest

from andar_py.device.trace import Readback
from andar_py.errors import ProfileViolation
from andar_py.profiles.rules import Rule

from .conftest import draw_sample, program, quad

BLACK = [0, 0, 0, 255]


def _rules(dc) -> list[str]:
    return [w.rule for w in dc.trace.warnings]


def _gradient(w: int, h: int) -> np.ndarray:
    img = np.zeros((h, w, 3), np.uint8)
    img[..., 0] = 200
    img[..., 1] = np.linspace(0, 255, w, dtype=np.uint8)[None, :]
    img[..., 2] = 50
    return img


# --- sizes --------------------------------------------------------------------------------


def test_texture_size_limit_strict(make_dc):
    dc = make_dc("droid", "strict")
    with pytest.raises(ProfileViolation, match="rule 'texture_size'") as exc:
        dc.texture("huge", (4096, 16), 3)
    assert exc.value.rule == "texture_size" and exc.value.profile == "droid"
    assert "MAX_TEXTURE_SIZE 2048" in exc.value.detail


def test_texture_size_limit_emulate_samples_black(make_dc):
    dc = make_dc("droid")
    tex = dc.texture("huge", (4096, 16), 4)
    assert not tex.complete and not tex.allocated
    dc.upload(tex, np.full((16, 4096, 4), 255, np.uint8))  # ignored, but recorded
    assert dc.trace.of(type(dc.trace.events[-1]))  # an upload event exists
    assert list(draw_sample(dc, tex)) == BLACK
    assert "texture_size" in _rules(dc)


def test_cube_map_size_limit_both_modes(make_dc):
    with pytest.raises(ProfileViolation, match="rule 'cube_map_size'"):
        make_dc("es2-minimum", "strict", size=(32, 32)).cube_map("env", 32)
    dc = make_dc("es2-minimum", size=(32, 32))
    cube = dc.cube_map("env", 32)
    assert not cube.complete
    assert list(draw_sample(dc, cube, frag="sample_cube.frag", uniform="u_env")) == BLACK
    assert "cube_map_size" in _rules(dc)


def test_renderbuffer_size_limit_both_modes(make_dc):
    with pytest.raises(ProfileViolation, match="rule 'renderbuffer_size'"):
        make_dc("es2-minimum", "strict", size=(32, 32)).renderbuffer("rb", (8, 8), depth=True)
    dc = make_dc("es2-minimum", size=(32, 32))
    rb = dc.renderbuffer("rb", (8, 8), depth=True)
    fb = dc.framebuffer("fb", color=dc.texture("c", (8, 8), 4, fmt="rgba4"), depth=rb)
    assert not fb.complete
    dc.bind_framebuffer(fb)
    dc.clear()
    prog = program(dc, "quad.vert", "solid.frag")
    n = dc.draw(prog, quad(dc), uniforms={"u_color": (1, 0, 0, 1)}, mode="triangle_strip")
    assert n == 0  # dropped: GL_INVALID_FRAMEBUFFER_OPERATION
    assert _rules(dc).count("renderbuffer_size") >= 3


def test_viewport_limit_both_modes(make_dc):
    with pytest.raises(ProfileViolation, match="rule 'viewport_size'"):
        make_dc("droid", "strict", size=(4096, 8))
    dc = make_dc("droid", size=(4096, 8))
    assert "viewport_size" in _rules(dc)
    dc.begin_frame()
    prog = program(dc, "quad.vert", "solid.frag")
    dc.bind_framebuffer("screen")
    dc.clear((0, 0, 0, 1))
    n = dc.draw(
        prog, quad(dc), uniforms={"u_color": (1, 1, 1, 1)}, mode="triangle_strip", depth_test=False
    )
    assert n == 2048 * 8  # the viewport was clamped to MAX_VIEWPORT_DIMS


# --- NPOT and mipmaps ---------------------------------------------------------------------


def test_npot_repeat_strict(make_dc):
    dc = make_dc("droid", "strict")
    with pytest.raises(ProfileViolation, match="rule 'npot_wrap'") as exc:
        dc.texture("camera", (640, 480), 3, wrap="repeat")
    assert "CLAMP_TO_EDGE" in exc.value.detail


def test_npot_repeat_emulate_samples_black_and_clamp_samples_the_image(make_dc):
    dc = make_dc("droid")
    img = _gradient(40, 30)
    bad = dc.texture("cam_repeat", (40, 30), 3, wrap="repeat", data=img)
    good = dc.texture("cam_clamp", (40, 30), 3, data=img)
    assert not bad.complete and good.complete
    assert list(draw_sample(dc, bad)) == BLACK
    px = draw_sample(dc, good)
    assert px[0] == 200 and px[2] == 50
    assert "npot_wrap" in _rules(dc)


def test_npot_repeat_is_fine_on_the_desktop(make_dc):
    dc = make_dc("desktop")
    tex = dc.texture("cam", (40, 30), 3, wrap="repeat", data=_gradient(40, 30))
    assert tex.complete and draw_sample(dc, tex)[0] == 200
    assert _rules(dc) == []


def test_npot_mipmaps_without_the_extension_both_modes(make_dc):
    with pytest.raises(ProfileViolation, match="rule 'npot_generate_mipmap'"):
        make_dc("xoom", "strict").texture(
            "cam", (40, 30), 3, mipmap=True, min_filter="linear_mipmap_linear"
        )
    dc = make_dc("xoom")
    tex = dc.texture(
        "cam", (40, 30), 3, mipmap=True, min_filter="linear_mipmap_linear", data=_gradient(40, 30)
    )
    assert not tex.mipmap and not tex.complete
    assert list(draw_sample(dc, tex)) == BLACK
    assert {"npot_generate_mipmap", "npot_mipmap"} <= set(_rules(dc))


def test_npot_mipmaps_are_allowed_by_img_texture_npot_on_the_droid(make_dc):
    dc = make_dc("droid", "strict")
    tex = dc.texture(
        "cam", (40, 30), 3, mipmap=True, min_filter="linear_mipmap_linear", data=_gradient(40, 30)
    )
    assert tex.complete and tex.mipmap
    assert draw_sample(dc, tex)[0] == 200


def test_mipmap_filter_without_mipmaps_both_modes(make_dc):
    with pytest.raises(ProfileViolation, match="rule 'mipmap_incomplete'"):
        make_dc("xoom", "strict").texture("t", (32, 32), 4, min_filter="nearest_mipmap_nearest")
    dc = make_dc("xoom")
    tex = dc.texture(
        "t",
        (32, 32),
        4,
        min_filter="nearest_mipmap_nearest",
        data=np.full((32, 32, 4), 255, np.uint8),
    )
    assert list(draw_sample(dc, tex)) == BLACK
    assert "mipmap_incomplete" in _rules(dc)


# --- formats ------------------------------------------------------------------------------


def test_float_textures_without_the_extension_both_modes(make_dc):
    with pytest.raises(ProfileViolation, match="rule 'format_sample'"):
        make_dc("es2-minimum", "strict", size=(32, 32)).texture("f", (16, 16), 4, dtype="f4")
    dc = make_dc("es2-minimum", size=(32, 32))
    tex = dc.texture(
        "f",
        (16, 16),
        4,
        dtype="f4",
        min_filter="nearest",
        mag_filter="nearest",
        data=np.ones((16, 16, 4), np.float32),
    )
    assert list(draw_sample(dc, tex)) == BLACK
    assert "format_sample" in _rules(dc)


def test_linear_filtering_of_half_float_without_the_linear_extension_both_modes(make_dc):
    with pytest.raises(ProfileViolation, match="rule 'format_filter'"):
        make_dc("xoom", "strict").texture("h", (16, 16), 4, dtype="f2")
    dc = make_dc("xoom")
    data = np.full((16, 16, 4), 0.5, np.float16)
    linear = dc.texture("h_linear", (16, 16), 4, dtype="f2", data=data)
    nearest = dc.texture(
        "h_nearest", (16, 16), 4, dtype="f2", min_filter="nearest", mag_filter="nearest", data=data
    )
    assert list(draw_sample(dc, linear)) == BLACK
    assert abs(int(draw_sample(dc, nearest)[0]) - 128) <= 1
    assert "format_filter" in _rules(dc)


def test_tegra_stores_float_textures_as_half(make_dc):
    dc = make_dc("xoom")
    value = np.float32(1.0 + 2**-20)  # not representable in fp16
    tex = dc.texture(
        "f",
        (4, 4),
        4,
        dtype="f4",
        min_filter="nearest",
        mag_filter="nearest",
        data=np.full((4, 4, 4), value, np.float32),
    )
    assert dc.read_texture(tex)[0, 0, 0] == np.float32(np.float16(value))
    dc2 = make_dc("desktop")
    tex2 = dc2.texture("f", (4, 4), 4, dtype="f4", data=np.full((4, 4, 4), value, np.float32))
    assert dc2.read_texture(tex2)[0, 0, 0] == value


def test_rendering_into_a_half_float_texture_both_modes(make_dc):
    dc = make_dc("xoom", "strict")
    tex = dc.texture("h", (16, 16), 4, dtype="f2", min_filter="nearest", mag_filter="nearest")
    with pytest.raises(ProfileViolation, match="rule 'format_render'"):
        dc.framebuffer("fb", color=tex)
    dc = make_dc("xoom")
    tex = dc.texture("h", (16, 16), 4, dtype="f2", min_filter="nearest", mag_filter="nearest")
    fb = dc.framebuffer("fb", color=tex)
    assert not fb.complete
    dc.bind_framebuffer(fb)
    prog = program(dc, "quad.vert", "solid.frag")
    assert dc.draw(prog, quad(dc), uniforms={"u_color": (1, 0, 0, 1)}, mode="triangle_strip") == 0
    assert "format_render" in _rules(dc)
    desk = make_dc("desktop")
    t2 = desk.texture("h", (16, 16), 4, dtype="f2")
    assert desk.framebuffer("fb", color=t2).complete


def test_reading_an_incomplete_framebuffer_gives_zeros_and_a_warning_not_stray_memory(make_dc):
    dc = make_dc("xoom")
    tex = dc.texture("h", (16, 16), 4, dtype="f2", min_filter="nearest", mag_filter="nearest")
    fb = dc.framebuffer("fb", color=tex)
    dc.bind_framebuffer(fb)
    dc.clear((1, 0, 0, 1))
    img = dc.read(fb, components=4)
    assert img.shape == (16, 16, 4) and not img.any()
    last = dc.trace.warnings[-1]
    assert last.rule is Rule.FORMAT_RENDER and last.call == "read() from 'fb'"
    assert dc.trace.of(Readback)[-1].size == (16, 16)  # the device app still paid the call


# --- depth --------------------------------------------------------------------------------


def _render_depth(dc, tex) -> None:
    fb = dc.framebuffer("depth_fb", color=dc.texture("dummy", tex.size, 4), depth=tex)
    dc.bind_framebuffer(fb)
    dc.clear((0, 0, 0, 1), depth=True)
    prog = program(dc, "quad.vert", "solid.frag", label="depth_writer")
    dc.draw(prog, quad(dc), uniforms={"u_color": (1, 1, 1, 1)}, mode="triangle_strip")
    # a quad at z = 0 writes depth 0.5 everywhere


def test_depth_texture_on_tegra_strict_rejects(make_dc):
    dc = make_dc("xoom", "strict")
    with pytest.raises(ProfileViolation, match="rule 'depth_texture'") as exc:
        dc.depth_texture("front", (64, 48))
    assert "GL_OES_depth_texture" in exc.value.detail


@pytest.mark.parametrize("device", ["harmony", "xoom", "droid"])
def test_depth_texture_emulate_samples_solid_black_as_in_the_paper(make_dc, device):
    dc = make_dc(device)
    tex = dc.depth_texture("front", (64, 48))
    _render_depth(dc, tex)
    assert dc.read_texture(tex)[10, 10] == pytest.approx(0.5, abs=1e-3)  # depth was written
    assert list(draw_sample(dc, tex)) == BLACK  # ...but samples black
    assert "depth_texture" in _rules(dc)


def test_depth_texture_samples_depth_on_the_desktop(make_dc):
    dc = make_dc("desktop", "strict")
    tex = dc.depth_texture("front", (64, 48))
    _render_depth(dc, tex)
    px = draw_sample(dc, tex)
    assert abs(int(px[0]) - 128) <= 2


def test_24_bit_depth_renderbuffers_do_not_exist_on_tegra(make_dc):
    with pytest.raises(ProfileViolation, match="rule 'depth_renderbuffer_bits'"):
        make_dc("xoom", "strict").renderbuffer("z", (16, 16), depth=True, bits=24)
    dc = make_dc("xoom")
    rb = dc.renderbuffer("z", (16, 16), depth=True, bits=24)
    fb = dc.framebuffer("fb", color=dc.texture("c", (16, 16), 4), depth=rb)
    assert not fb.complete and "depth_renderbuffer_bits" in _rules(dc)
    ok = make_dc("xoom", "strict").renderbuffer("z", (16, 16), depth=True)
    assert ok.bits == 16
    droid = make_dc("droid", "strict")
    assert droid.renderbuffer("z16", (16, 16), depth=True, bits=16).allocated
    assert droid.renderbuffer("z24", (16, 16), depth=True, bits=24).allocated


# --- feedback loops -----------------------------------------------------------------------


def test_feedback_loop_strict_rejects(make_dc):
    dc = make_dc("droid", "strict")
    tex = dc.texture("target", (64, 48), 4)
    fb = dc.framebuffer("fb", color=tex)
    dc.bind_framebuffer(fb)
    prog = program(dc, "quad.vert", "sample.frag")
    with pytest.raises(ProfileViolation, match="rule 'feedback_loop'"):
        dc.draw(prog, quad(dc), textures={"u_tex": tex}, mode="triangle_strip")


def test_feedback_loop_emulate_samples_the_previous_contents(make_dc):
    dc = make_dc("droid")
    tex = dc.texture("target", (64, 48), 4)
    fb = dc.framebuffer("fb", color=tex)
    dc.bind_framebuffer(fb)
    dc.clear((1.0, 0.0, 0.0, 1.0))
    sample = program(dc, "quad.vert", "sample.frag")
    # sampling the texture being drawn into reads what it held before the draw (red)
    dc.draw(sample, quad(dc), textures={"u_tex": tex}, mode="triangle_strip", depth_test=False)
    img = dc.read(fb, components=4, bgr=False)
    assert list(img[20, 30]) == [255, 0, 0, 255]
    assert "feedback_loop" in _rules(dc)


def test_sampling_a_cube_face_while_rendering_another_is_a_feedback_loop(make_dc):
    dc = make_dc("droid", "strict", size=(16, 16))
    cube = dc.cube_map("env", 16)
    fb = dc.framebuffer("cube_fb", color=cube)
    dc.bind_framebuffer(fb)
    prog = program(dc, "quad.vert", "sample_cube.frag")
    with pytest.raises(ProfileViolation, match="rule 'feedback_loop'"):
        dc.draw(prog, quad(dc), textures={"u_env": cube}, mode="triangle_strip")


# --- programs -----------------------------------------------------------------------------


def test_fragment_highp_on_tegra_both_modes(make_dc):
    with pytest.raises(ProfileViolation, match="rule 'fragment_highp'"):
        program(make_dc("xoom", "strict"), "quad.vert", "highp.frag")
    dc = make_dc("xoom")
    prog = program(dc, "quad.vert", "highp.frag")
    assert "fragment_highp" in prog.violations and "fragment_highp" in _rules(dc)
    assert program(make_dc("droid", "strict"), "quad.vert", "highp.frag").violations == ()


def test_vertex_texture_fetch_with_zero_units_both_modes(make_dc):
    with pytest.raises(ProfileViolation, match="rule 'vertex_texture_fetch'"):
        program(make_dc("xoom", "strict"), "fetch.vert", "sample.frag")
    dc = make_dc("xoom")
    program(dc, "fetch.vert", "sample.frag")
    assert "vertex_texture_fetch" in _rules(dc)
    program(make_dc("droid", "strict"), "fetch.vert", "sample.frag")  # 8 vertex units


def test_fragment_uniform_vectors_over_the_limit_both_modes(make_dc):
    with pytest.raises(ProfileViolation, match="rule 'uniform"):
        program(make_dc("droid", "strict"), "quad.vert", "uniforms.frag")
    dc = make_dc("droid")
    program(dc, "quad.vert", "uniforms.frag")
    assert any(r.startswith("uniform") for r in _rules(dc))
    program(make_dc("xoom", "strict"), "quad.vert", "uniforms.frag")  # 1024 vectors


def test_too_many_texture_units_both_modes(make_dc):
    dc = make_dc("es2-minimum", "strict", size=(32, 32))
    prog = program(dc, "quad.vert", "sample.frag")
    texes = {f"u_extra{i}": dc.texture(f"t{i}", (4, 4), 4) for i in range(9)}
    with pytest.raises(ProfileViolation, match="rule 'texture_units'"):
        dc.draw(prog, quad(dc), textures=texes, mode="triangle_strip")
    dc = make_dc("es2-minimum", size=(32, 32))
    prog = program(dc, "quad.vert", "sample.frag")
    texes = {f"u_extra{i}": dc.texture(f"t{i}", (4, 4), 4) for i in range(9)}
    dc.draw(prog, quad(dc), textures=texes, mode="triangle_strip")
    assert "texture_units" in _rules(dc)


@pytest.mark.parametrize(
    ("device", "vert", "frag", "rule"),
    [
        ("droid", "varyings.vert", "varyings.frag", "varying_packing"),
        ("es2-minimum", "attributes.vert", "sample.frag", "attribute_count"),
        ("es2-minimum", "quad.vert", "samplers.frag", "sampler_count"),
    ],
)
def test_varying_attribute_and_sampler_limits_both_modes(make_dc, device, vert, frag, rule):
    with pytest.raises(ProfileViolation, match=f"rule '{rule}'"):
        program(make_dc(device, "strict", size=(32, 32)), vert, frag)
    dc = make_dc(device, size=(32, 32))
    prog = program(dc, vert, frag)
    assert rule in prog.violations and rule in _rules(dc)
    program(make_dc("desktop", "strict", size=(32, 32)), vert, frag)


def test_32_bit_indices_without_the_extension_both_modes(make_dc):
    n = 70000
    pos = np.zeros((n, 2), np.float32)
    pos[-3:] = [[-1, -1], [1, -1], [-1, 1]]
    idx = np.array([n - 3, n - 2, n - 1], np.int64)
    with pytest.raises(ProfileViolation, match="rule 'element_index_uint'"):
        make_dc("xoom", "strict").geometry("big", {"a_position": pos}, indices=idx)
    dc = make_dc("xoom")
    geom = dc.geometry("big", {"a_position": pos}, indices=idx)
    dc.bind_framebuffer("screen")
    prog = program(dc, "quad.vert", "solid.frag")
    assert dc.draw(prog, geom, uniforms={"u_color": (1, 1, 1, 1)}) == 0
    assert _rules(dc).count("element_index_uint") == 2
    droid = make_dc("droid", "strict")
    g = droid.geometry("big", {"a_position": pos}, indices=idx)
    droid.bind_framebuffer("screen")
    assert (
        droid.draw(
            program(droid, "quad.vert", "solid.frag"),
            g,
            uniforms={"u_color": (1, 1, 1, 1)},
            depth_test=False,
        )
        > 0
    )
