"""Shading hard cases through the shaders themselves, on the ``gl`` fixture (llvmpipe here).

``shaders/probe.frag`` includes the shipped ``glsl_es/include/*.glsl`` (loaded with the
project's own :func:`andar_py.render.programs.load_source`) and evaluates one function per
``PROBE_*`` define, one GL point per test case, into a float render target; the results are
compared with the float64 mirrors of ``_mirror.py``. ``glsl_es/refraction.frag`` itself is
then driven with crafted back-face textures to check each documented fallback.

Precision: llvmpipe evaluates ``highp`` as IEEE single and ``mediump`` as IEEE half (fp16, as
the Droid profile's ``fragment_mediump_bits: 16``). The probe runs in highp by default, so its
results must match the float64 mirror within a few fp32 ulp (1e-5 on unit vectors; refraction
where GLSL's ``k = 1 - η²(1 - cos²)`` cancels within ~8·2^-24·η²/√k); ``PROBE_MEDIUMP`` runs
the same include code in fp16, where the tolerance is a few 2^-11.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from andar_py.camera import FAR_MM, NEAR_MM
from andar_py.render.constants import FRAGMENT_UNITS_PER_MM
from andar_py.render.programs import load_source

from . import _mirror as m

SHADERS = Path(__file__).resolve().parent / "shaders"
FP32_EPS = 2.0**-24


def _release(gl, previous, *objs) -> None:
    """Rebind the framebuffer that was current, then release: moderngl re-binds the last used
    framebuffer when it creates the next one, and a deleted one is GL_INVALID_OPERATION."""
    (previous or gl.detect_framebuffer(0)).use()
    for obj in objs:
        obj.release()


def _probe_vao(gl, prog, vbo):
    """(a_pixel, a_a, a_b) per vertex; an input the probe does not read is compiled away, so
    its bytes are skipped instead of bound."""
    fmt, names = ["2f"], ["a_pixel"]
    for name in ("a_a", "a_b"):
        if name in prog:
            fmt.append("4f")
            names.append(name)
        else:
            fmt.append("16x")
    return gl.vertex_array(prog, [(vbo, " ".join(fmt), *names)])


def run_probe(
    gl, op: str, a: np.ndarray, b: np.ndarray | None = None, *, mediump: bool = False
) -> np.ndarray:
    """Evaluate probe.frag's ``PROBE_<op>`` on rows of ``a``, ``b`` ((N, 4) each) → (N, 4)."""
    n = len(a)
    b = np.zeros((n, 4)) if b is None else b
    vert = load_source(SHADERS / "probe.vert")
    defines = {f"PROBE_{op}": 1, **({"PROBE_MEDIUMP": 1} if mediump else {})}
    frag = load_source(SHADERS / "probe.frag", defines)
    prog = gl.program(vertex_shader=vert.text, fragment_shader=frag.text)
    x = (np.arange(n) + 0.5) / n * 2.0 - 1.0
    data = np.concatenate([x[:, None], np.zeros((n, 1)), a, b], axis=1).astype("f4")
    vbo = gl.buffer(data.tobytes())
    vao = _probe_vao(gl, prog, vbo)
    tex = gl.texture((n, 1), 4, dtype="f4")
    previous = None
    fbo = gl.framebuffer(color_attachments=[tex])
    try:
        fbo.use()
        fbo.clear(-7.0, -7.0, -7.0, -7.0)
        vao.render(mode=gl.POINTS)
        out = np.frombuffer(fbo.read(components=4, dtype="f4"), dtype="f4").reshape(n, 4)
    finally:
        _release(gl, previous, fbo, tex, vao, vbo, prog)
    assert not np.any(out == -7.0), "a probe point was not rasterised"
    return out.astype(np.float64)


def run_pack_rgba8(gl, depths: np.ndarray, *, mediump: bool = False) -> np.ndarray:
    """pack_depth through an RGBA8 colour buffer, as the refraction back pass stores it."""
    n = len(depths)
    vert = load_source(SHADERS / "probe.vert")
    defines = {"PROBE_PACK": 1, **({"PROBE_MEDIUMP": 1} if mediump else {})}
    frag = load_source(SHADERS / "probe.frag", defines)
    prog = gl.program(vertex_shader=vert.text, fragment_shader=frag.text)
    x = (np.arange(n) + 0.5) / n * 2.0 - 1.0
    a = np.zeros((n, 4))
    a[:, 0] = depths
    data = np.concatenate([x[:, None], np.zeros((n, 1)), a, np.zeros((n, 4))], axis=1)
    vbo = gl.buffer(data.astype("f4").tobytes())
    vao = _probe_vao(gl, prog, vbo)
    tex = gl.texture((n, 1), 4)
    previous = None
    fbo = gl.framebuffer(color_attachments=[tex])
    try:
        fbo.use()
        fbo.clear(0.0, 0.0, 0.0, 0.0)
        vao.render(mode=gl.POINTS)
        return np.frombuffer(fbo.read(components=4), dtype=np.uint8).reshape(n, 4).copy()
    finally:
        _release(gl, previous, fbo, tex, vao, vbo, prog)


def _vec4(xyz: np.ndarray, w: np.ndarray | float = 0.0) -> np.ndarray:
    out = np.zeros((len(xyz), 4))
    out[:, :3] = xyz
    out[:, 3] = w
    return out


def _hard_directions(rng: np.random.Generator, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Incident / normal pairs: random, grazing (cos 1e-1..1e-7), head-on, zero-length."""
    i = rng.normal(size=(n, 3))
    nn = rng.normal(size=(n, 3))
    k = n // 4
    # grazing: incident nearly perpendicular to the normal
    cos = 10.0 ** rng.uniform(-7, -1, k)
    nn[:k] = [0.0, 0.0, 1.0]
    phi = rng.uniform(0, 2 * math.pi, k)
    s = np.sqrt(1 - cos**2)
    i[:k] = np.stack([s * np.cos(phi), s * np.sin(phi), -cos], axis=1)
    # head-on and exactly opposite
    i[k] = [0.0, 0.0, -1.0]
    nn[k] = [0.0, 0.0, 1.0]
    i[k + 1] = [0.0, 0.0, -1.0]
    nn[k + 1] = [0.0, 0.0, -1.0]
    # zero-length and below-threshold vectors (safe_normalize fallbacks)
    nn[k + 2] = 0.0
    i[k + 3] = 0.0
    nn[k + 4] = [0.0, 0.004, 0.0]
    i[k + 5] = [1e-3, -1e-3, 0.0]
    return i, nn


def _mirror_inputs(i: np.ndarray, nn: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """What the probe hands reflect/refract: the same safe_normalize fallbacks as the shaders."""
    iv = m.safe_normalize(i, [0.0, 0.0, -1.0])
    nv = np.array([m.safe_normalize(nn[j : j + 1], -iv[j])[0] for j in range(len(nn))])
    return iv, nv


def test_probe_safe_normalize_matches_the_mirror_at_zero_and_at_the_threshold(gl):
    rng = np.random.default_rng(1)
    lengths = np.concatenate(
        [
            [0.0, 1e-20, 1e-3, 0.00999, 0.0100001, 0.0101, 1.0, 1e3, 1e6],
            10 ** rng.uniform(-3, 6, 55),
        ]
    )
    dirs = rng.normal(size=(len(lengths), 3))
    v = dirs / np.linalg.norm(dirs, axis=1, keepdims=True) * lengths[:, None]
    fb = np.array([0.0, 0.0, -1.0])
    got = run_probe(gl, "SAFE_NORMALIZE", _vec4(v), _vec4(np.tile(fb, (len(v), 1))))[:, :3]
    want = m.safe_normalize(v, fb)
    assert np.all(np.isfinite(got))
    # with the largest component within fp32 rounding of SAFE_EPS either answer is right
    edge = np.abs(np.max(np.abs(v), axis=1) - m.SAFE_EPS) < 1e-9
    np.testing.assert_allclose(got[~edge], want[~edge], atol=1e-5)


@pytest.mark.parametrize("mm", [NEAR_MM, 500.0, FAR_MM])
def test_probe_safe_normalize_in_mediump_stays_unit_for_eye_positions_in_fragment_units(gl, mm):
    # llvmpipe runs mediump as fp16: this is why the renderer hands lengths over in decimetres
    rng = np.random.default_rng(5)
    dirs = rng.normal(size=(64, 3))
    v = dirs / np.linalg.norm(dirs, axis=1, keepdims=True) * mm * FRAGMENT_UNITS_PER_MM
    a, b = _vec4(v), _vec4(np.tile([0.0, 0.0, -1.0], (len(v), 1)))
    got = run_probe(gl, "SAFE_NORMALIZE", a, b, mediump=True)[:, :3]
    np.testing.assert_allclose(np.linalg.norm(got, axis=1), 1.0, atol=8 * 2.0**-11)


def test_probe_reflect_matches_the_mirror_for_grazing_and_zero_length_vectors(gl):
    i, nn = _hard_directions(np.random.default_rng(2), 256)
    got = run_probe(gl, "REFLECT", _vec4(i), _vec4(nn))[:, :3]
    iv, nv = _mirror_inputs(i, nn)
    want = m.reflect(iv, nv)
    assert np.all(np.isfinite(got))
    np.testing.assert_allclose(np.linalg.norm(got, axis=1), 1.0, atol=1e-5)
    np.testing.assert_allclose(got, want, atol=1e-5)


@pytest.mark.parametrize(
    "eta",
    [1.0, 1.0 - 1e-7, 1.0 + 1e-7, 1 / 1.5, 1.5, 1 / 2.42, 2.42, 0.05, 20.0],
    ids=lambda e: f"eta={e:.7g}",
)
def test_probe_refract_matches_the_mirror_including_total_internal_reflection(gl, eta):
    i, nn = _hard_directions(np.random.default_rng(3), 256)
    got = run_probe(gl, "REFRACT", _vec4(i, eta), _vec4(nn))
    iv, nv = _mirror_inputs(i, nn)
    want = m.refract(iv, nv, np.full(len(iv), eta))
    assert np.all(np.isfinite(got))
    # GLSL k = 1 - η²(1 - cos²): near k = 0 (the critical angle) fp32 may fall either side
    cos = np.abs(np.sum(iv * nv, axis=1))
    k = 1.0 - eta * eta * (1.0 - cos * cos)
    clear = np.abs(k) > 1e-5
    tir = k < 0
    np.testing.assert_array_equal(got[clear & tir, :3], 0.0)
    ok = clear & ~tir
    # k carries ~2η² eps, √k then η² eps / √k; η I - (η cos + √k) N cancels ~η eps more
    root = np.maximum(np.sqrt(np.maximum(k, 0)), 1e-300)
    tol = 1e-5 + 8 * FP32_EPS * (eta + eta * eta / root)
    assert np.all(np.abs(got[ok, :3] - want[ok]).max(axis=1) <= np.minimum(tol[ok], 0.5))
    # the shaders' TIR test: dot(t, t) < 0.5 ⇔ zero vector
    assert np.all((got[clear, 3] < 0.5) == tir[clear])


def test_probe_fresnel_matches_the_mirror_and_stays_in_range(gl):
    c = np.concatenate([np.linspace(-1.0, 2.0, 61), [0.0, 1.0, 1e-7, 1 - 1e-7]])
    f0 = np.linspace(0.0, 1.0, len(c))
    a = np.stack([c, f0, np.zeros_like(c), np.zeros_like(c)], axis=1)
    got = run_probe(gl, "FRESNEL", a)[:, 0]
    np.testing.assert_allclose(got, m.fresnel_schlick(c, f0), atol=1e-6)
    assert np.all((got >= f0 - 1e-6) & (got <= 1.0 + 1e-6))


def _byte_boundaries() -> np.ndarray:
    k = np.arange(256, dtype=np.float64)
    edges = np.concatenate([k / 255.0, k / 65025.0, (k * 255.0 + 254.0) / 65025.0])
    f32 = edges.astype(np.float32)
    with np.errstate(under="ignore"):  # the neighbour of 0 is subnormal
        around = np.concatenate(
            [np.nextafter(f32, np.float32(-1)), f32, np.nextafter(f32, np.float32(2))]
        ).astype(np.float64)
    return np.unique(np.clip(np.concatenate([around, [0.0, 1.0, 0.999999, 0.5]]), 0.0, 1.0))


def test_shader_depth_pack_round_trips_through_rgba8_at_0_1_and_every_byte_boundary(gl):
    d = _byte_boundaries()
    stored = run_pack_rgba8(gl, d)
    back = m.unpack_depth(m.from_rgba8(stored))
    want = np.minimum(d, m.PACK_MAX)
    # fp32: d itself is good to 2^-24, the last byte truncates (see test_shading_hard.pack_tol)
    np.testing.assert_allclose(back, want, atol=4 * FP32_EPS + 1 / 255.0**4, rtol=0)
    assert back[d == 0.0][0] == 0.0
    assert np.all(np.diff(back) >= -4 * FP32_EPS), "packing is not monotonic"


def test_shader_depth_pack_in_mediump_round_trips_through_rgba8(gl):
    # what refraction_back.frag (precision mediump) stores on this machine; fp16 keeps 11
    # significant bits, so about 2 bytes of depth: within 4·2^-11 + 2/65025
    d = np.concatenate([np.linspace(0.0, 0.999, 200), [0.9995, 0.9999, 0.999999, 1.0]])
    stored = run_pack_rgba8(gl, d, mediump=True)
    back = m.unpack_depth(m.from_rgba8(stored))
    np.testing.assert_allclose(
        back, np.minimum(d, m.PACK_MAX), atol=4 * 2.0**-11 + 2 / 65025, rtol=0
    )


def test_shader_depth_unpack_matches_the_mirror_for_any_rgba8_value(gl):
    rng = np.random.default_rng(4)
    b = np.concatenate(
        [rng.integers(0, 256, (250, 4)), [[0, 0, 0, 0], [255, 255, 255, 255], [254, 255, 0, 1]]]
    )
    enc = m.from_rgba8(b)
    got = run_probe(gl, "UNPACK", enc)[:, 0]
    assert np.all(np.isfinite(got))
    np.testing.assert_allclose(got, m.unpack_depth(enc), atol=4 * FP32_EPS)


# ---------------------------------------------------------------------------------------------
# glsl_es/refraction.frag (DEPTH_PACKED, as on every shipped device profile) on crafted input

W, H = 16, 4
# lengths in the fragment stage's decimetres (FRAGMENT_UNITS_PER_MM): the shader is mediump, and
# llvmpipe runs mediump as fp16, so millimetres would overflow dot(v, v)
EYE_Z = -500.0 * FRAGMENT_UNITS_PER_MM
DEPTH_NEAR = 400.0 * FRAGMENT_UNITS_PER_MM  # u_depth_range = (4, 1/4): back faces 4..8 dm
DEPTH_RANGE = 400.0 * FRAGMENT_UNITS_PER_MM


def _cube_directions(size: int) -> np.ndarray:
    """(6, size, size, 3) unit directions of every texel centre, GL face order and orientation."""
    s = (np.arange(size) + 0.5) / size * 2.0 - 1.0
    sc, tc = np.meshgrid(s, s)  # sc along a row (u), tc down the rows (v)
    one = np.ones_like(sc)
    faces = [
        (one, -tc, -sc),  # +X
        (-one, -tc, sc),  # -X
        (sc, one, tc),  # +Y
        (sc, -one, -tc),  # -Y
        (sc, -tc, one),  # +Z
        (-sc, -tc, -one),  # -Z
    ]
    d = np.stack([np.stack(f, axis=-1) for f in faces])
    return d / np.linalg.norm(d, axis=-1, keepdims=True)


def _pixel_ray(i: int, j: int) -> np.ndarray:
    """Eye position on the ray through pixel (i, j) (GL window coordinates) at z = EYE_Z, for
    the projection rows u_proj_x = (1, 0, 0), u_proj_y = (1, 0): ndc = (x, y) / -z."""
    ndc = np.array([(i + 0.5) / W * 2 - 1, (j + 0.5) / H * 2 - 1])
    return np.array([ndc[0] * -EYE_Z, ndc[1] * -EYE_Z, EYE_Z])


def _unit(v) -> np.ndarray:
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v)


def _tilted(view: np.ndarray, ang_deg: float) -> np.ndarray:
    """A back normal facing away from the eye, ``ang_deg`` off the eye ray."""
    a = math.radians(ang_deg)
    side = _unit(np.cross(view, [0.0, 1.0, 0.0]))
    return _unit(math.cos(a) * view + math.sin(a) * side)


def _cases():
    """(name, pixel, eye position, front normal, back normal, back covered, back distance, eta,
    expected exit direction (float64 mirror of the shader's branches))."""
    cases = []

    def add(name, pix, n1, n2, covered, back_dist, eta):
        e = _pixel_ray(*pix)
        view = _unit(e)
        n1 = _unit(n1)
        t1 = m.refract(view[None], n1[None], 1.0 / eta)[0]
        if t1 @ t1 < 0.5:
            want = m.reflect(view[None], n1[None])[0]
        elif not covered or back_dist + e[2] <= 1e-3:
            want = view
        else:
            d = (back_dist + e[2]) / max(-view[2], 0.05)
            p2 = e + d * t1
            uv2 = 0.5 * (p2[:2] / -p2[2]) + 0.5
            on = -p2[2] > 1e-3 and np.all((uv2 >= 0) & (uv2 <= 1))
            px = (int(uv2[0] * W), int(uv2[1] * H))
            if not on or px != pix:
                want = t1  # off screen (or, for this harness, onto another case's pixel)
            else:
                t2 = m.refract(t1[None], -n2[None], eta)[0]
                want = m.reflect(t1[None], -n2[None])[0] if t2 @ t2 < 0.5 else t2
        cases.append((name, pix, e, n1, _unit(n2), covered, back_dist, eta, _unit(want)))

    dm = FRAGMENT_UNITS_PER_MM
    # the eye ray enters head-on (n1 = -view: no bending), so p2 stays on this pixel's ray
    for k, (ang, eta) in enumerate([(0.0, 1.5), (20.0, 1.5), (35.0, 1.33), (55.0, 1.5)]):
        pix = (2 + 3 * k, 1)
        view = _unit(_pixel_ray(*pix))
        add(f"two_interfaces_{ang:g}deg", pix, -view, _tilted(view, ang), True, 520.0 * dm, eta)
    pix = (1, 2)
    view = _unit(_pixel_ray(*pix))
    add("no_back_face", pix, -view, _tilted(view, 20.0), False, 520.0 * dm, 1.5)
    # exactly zero thickness: rounding may pick either branch, which agree for n2 = view
    view = _unit(_pixel_ray(4, 2))
    add("zero_thickness", (4, 2), -view, view, True, 500.0 * dm, 1.5)
    # back face in front of the front face: the thin shell, not the 20° second interface
    view = _unit(_pixel_ray(7, 2))
    add("negative_thickness", (7, 2), -view, _tilted(view, 20.0), True, 450.0 * dm, 1.5)
    view = _unit(_pixel_ray(10, 2))
    add("eta_one", (10, 2), -view, _tilted(view, 35.0), True, 560.0 * dm, 1.0)
    # entry TIR: the object is the thinner medium (u_eta < 1) seen at 70° incidence
    pix = (13, 2)
    view = _unit(_pixel_ray(*pix))
    n1 = _unit(-math.cos(math.radians(70)) * view + math.sin(math.radians(70)) * _unit([0, 1, 0]))
    add("entry_tir", pix, n1, view, True, 520.0 * dm, 0.6)
    # exit off screen: a steep refraction travelling 300 mm sideways
    pix = (14, 3)
    view = _unit(_pixel_ray(*pix))
    n1 = _unit(-view + 1.2 * _unit(np.cross(view, [0.0, 1.0, 0.0])))
    add("exit_off_screen", pix, n1, view, True, 790.0 * dm, 1.5)
    return cases


CASES = _cases()


def test_refraction_shader_takes_each_documented_fallback(gl):
    import moderngl

    vert = load_source(SHADERS / "refraction_probe.vert")
    frag = load_source("refraction.frag", {"DEPTH_PACKED": 1})
    prog = gl.program(vertex_shader=vert.text, fragment_shader=frag.text)
    cube_px = 64
    dirs = _cube_directions(cube_px).astype("f4")
    env = gl.texture_cube((cube_px, cube_px), 4, dtype="f4")
    for face in range(6):
        # 0.5 d + 0.5, like a normal map: the shader's samplerCube is lowp by default, and
        # Mesa clamps what a lowp sampler returns to [0, 1]
        rgb = 0.5 * dirs[face] + 0.5
        rgba = np.concatenate([rgb, np.ones((cube_px, cube_px, 1), "f4")], axis=-1)
        env.write(face, rgba.tobytes())
    env.filter = (moderngl.NEAREST, moderngl.NEAREST)
    normal_px = np.zeros((H, W, 4), np.uint8)
    depth_px = np.zeros((H, W, 4), np.uint8)
    for _, (i, j), _e, _n1, n2, covered, back_dist, _eta, _w in CASES:
        normal_px[j, i, :3] = np.round((0.5 * n2 + 0.5) * 255).astype(np.uint8)
        normal_px[j, i, 3] = 255 if covered else 0
        d = (back_dist - DEPTH_NEAR) / DEPTH_RANGE
        depth_px[j, i] = m.to_rgba8(m.pack_depth(np.array([d]))[0])
    back_normal = gl.texture((W, H), 4, normal_px.tobytes())
    back_depth = gl.texture((W, H), 4, depth_px.tobytes())
    for t in (back_normal, back_depth):
        t.filter = (moderngl.NEAREST, moderngl.NEAREST)
    n = len(CASES)
    rows = []
    for _, (i, j), e, n1, *_rest in CASES:
        rows.append([(i + 0.5) / W * 2 - 1, (j + 0.5) / H * 2 - 1, *e, *n1])
    vbo = gl.buffer(np.array(rows, "f4").tobytes())
    vao = gl.vertex_array(prog, [(vbo, "2f 3f 3f", "a_pixel", "a_eye_position", "a_eye_normal")])
    out_tex = gl.texture((W, H), 4, dtype="f4")
    previous = None
    fbo = gl.framebuffer(color_attachments=[out_tex])
    results = {}
    try:
        env.use(0)
        back_normal.use(1)
        back_depth.use(2)
        prog["u_env"].value = 0
        prog["u_back_normal"].value = 1
        prog["u_back_depth"].value = 2
        prog["u_env_from_eye"].value = tuple(np.eye(3, dtype="f4").T.ravel())
        prog["u_proj_x"].value = (1.0, 0.0, 0.0)  # P00, P01, P02
        prog["u_proj_y"].value = (1.0, 0.0)  # P11, P12
        prog["u_viewport"].value = (float(W), float(H))
        prog["u_depth_range"].value = (DEPTH_NEAR, 1.0 / DEPTH_RANGE)
        prog["u_tint"].value = (1.0, 1.0, 1.0)
        fbo.use()
        fbo.viewport = (0, 0, W, H)
        fbo.clear(0.0, 0.0, 0.0, 0.0)
        for k, case in enumerate(CASES):
            prog["u_eta"].value = case[7]
            vao.render(mode=gl.POINTS, vertices=1, first=k)
        img = np.frombuffer(fbo.read(components=4, dtype="f4"), "f4").reshape(H, W, 4)
        for name, (i, j), *_rest, want in CASES:
            results[name] = (img[j, i, :3].astype(np.float64) * 2.0 - 1.0, want)
    finally:
        _release(gl, previous, fbo, out_tex, vao, vbo, back_depth, back_normal, env, prog)
    assert n == len(results)
    # the cube map answers with its texel-centre direction: within ~1.5 texels (64 per face)
    tol_deg = 3.0
    for name, (got, want) in results.items():
        assert np.all(np.isfinite(got)), name
        assert np.linalg.norm(got) > 0.9, f"{name}: no cube-map texel was hit ({got!r})"
        ang = math.degrees(math.acos(np.clip(_unit(got) @ want, -1.0, 1.0)))
        assert ang <= tol_deg, f"{name}: exit direction off by {ang:.2f} deg ({got!r} vs {want!r})"


def test_refraction_cases_exercise_distinct_directions():
    # the harness is only meaningful when the fallbacks point somewhere different
    by = {c[0]: c for c in CASES}
    view = _unit(by["no_back_face"][2])
    assert math.degrees(math.acos(by["no_back_face"][8] @ view)) < 1e-6
    t2 = by["two_interfaces_20deg"][8]
    v20 = _unit(by["two_interfaces_20deg"][2])
    assert math.degrees(math.acos(np.clip(t2 @ v20, -1, 1))) > 5.0
    tir = by["two_interfaces_55deg"][8]
    v55 = _unit(by["two_interfaces_55deg"][2])
    assert math.degrees(math.acos(np.clip(tir @ v55, -1, 1))) > 60.0  # exit TIR bounced back


# ------------------------------------------------------------------------- glsl_es/reflection.frag


def _reflect_cases():
    """(name, eye position, eye normal, expected reflected direction) — float64 mirror."""
    out = []
    rng = np.random.default_rng(6)
    for k in range(12):
        e = np.array([rng.uniform(-2, 2), rng.uniform(-2, 2), -5.0])
        n = rng.normal(size=3)
        out.append((f"random{k}", e, n))
    e = np.array([0.5, -0.3, -5.0])
    view = _unit(e)
    side = _unit(np.cross(view, [0.0, 1.0, 0.0]))
    out += [
        ("head_on", e, -view),
        ("zero_normal", e, np.zeros(3)),  # safe_normalize falls back to -view
        ("tiny_normal", e, np.array([1e-4, 0.0, 0.0])),
        ("grazing", e, side + 1e-6 * -view),  # the normal is perpendicular to the eye ray
        ("zero_eye_position", np.zeros(3), np.array([0.0, 0.0, 1.0])),  # view falls back to -z
        ("back_facing_normal", e, view),
    ]
    cases = []
    for name, e, n in out:
        v = m.safe_normalize(e[None], [0.0, 0.0, -1.0])
        nn = m.safe_normalize(n[None], -v)
        cases.append((name, e, n, _unit(m.reflect(v, nn)[0])))
    return cases


def test_reflect_shader_reflects_about_the_safe_normal_for_degenerate_inputs(gl):
    import moderngl

    cases = _reflect_cases()
    n = len(cases)
    vert = load_source(SHADERS / "refraction_probe.vert")
    frag = load_source("reflection.frag")
    prog = gl.program(vertex_shader=vert.text, fragment_shader=frag.text)
    cube_px = 64
    dirs = _cube_directions(cube_px).astype("f4")
    env = gl.texture_cube((cube_px, cube_px), 4, dtype="f4")
    for face in range(6):
        rgba = np.concatenate([0.5 * dirs[face] + 0.5, np.ones((cube_px, cube_px, 1), "f4")], -1)
        env.write(face, rgba.tobytes())
    env.filter = (moderngl.NEAREST, moderngl.NEAREST)
    x = (np.arange(n) + 0.5) / n * 2 - 1
    rows = [[x[k], 0.0, *c[1], *c[2]] for k, c in enumerate(cases)]
    vbo = gl.buffer(np.array(rows, "f4").tobytes())
    vao = gl.vertex_array(prog, [(vbo, "2f 3f 3f", "a_pixel", "a_eye_position", "a_eye_normal")])
    tex = gl.texture((n, 1), 4, dtype="f4")
    previous = None
    fbo = gl.framebuffer(color_attachments=[tex])
    try:
        env.use(0)
        prog["u_env"].value = 0
        prog["u_env_from_eye"].value = tuple(np.eye(3).ravel())
        prog["u_tint"].value = (1.0, 1.0, 1.0)
        for name, value in (("u_highlight", 0.0), ("u_light_dir", (0.0, 0.0, 1.0))):
            if name in prog:
                prog[name].value = value
        fbo.use()
        fbo.clear(0.0, 0.0, 0.0, 0.0)
        vao.render(mode=gl.POINTS)
        got = np.frombuffer(fbo.read(components=4, dtype="f4"), "f4").reshape(n, 4)[:, :3]
    finally:
        _release(gl, previous, fbo, tex, vao, vbo, env, prog)
    got = got.astype(np.float64) * 2 - 1
    for (name, *_rest, want), g in zip(cases, got):
        assert np.all(np.isfinite(g)) and np.linalg.norm(g) > 0.9, f"{name}: {g!r}"
        ang = math.degrees(math.acos(np.clip(_unit(g) @ want, -1.0, 1.0)))
        assert ang <= 3.0, f"{name}: reflected direction off by {ang:.2f} deg"
