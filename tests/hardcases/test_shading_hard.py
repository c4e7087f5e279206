"""Shading maths hard cases, in numpy mirrors of the shader formulas (see ``_mirror.py``).

Covers reflect / refract with zero-length and grazing vectors, η = 1, η → 1, η < 1 and total
internal reflection, Schlick's Fresnel term, the refraction pass's thickness fallbacks, and
RGBA8 depth packing at 0, 1 and every byte boundary in float64, highp (fp32) and the two
mediump formats the device profiles name (Tegra 2's fp20, the Droid's fp16).
``test_shading_gl.py`` runs the same cases through the shaders themselves on llvmpipe.

Tolerances
----------
- Unit vectors: |v| = 1 within 8 ulp of the format (4e-15 fp64; 1e-6 fp32).
- Depth packing, float64: four ``floor`` steps truncate d to four base-255 digits, so
  |unpack(pack(d)) - d| ≤ 1/255⁴ ≈ 2.4e-10 — plus the documented clamp to PACK_MAX = 1 - 1/512.
- Depth packing at precision p (significand bits b): the input itself is only good to 2^-b,
  and each ``(x - floor x)·255`` step multiplies the rounding error of x by 255, so the bytes
  past the second carry little: TOL(p) = 4·2^-b + 2/65025 (fp20: 3e-4; fp16: 2e-3); fp32
  keeps all but the last byte: 4·2^-24 + 1/255⁴.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from andar_py.camera import FAR_MM, NEAR_MM
from andar_py.render.constants import FRAGMENT_UNITS_PER_MM
from glsl_es import SHADER_DIR

from . import _mirror as m
from ._mirror import FP16, FP20, FP32, FP64

UNIT_TOL = {FP64: 4e-15, FP32: 1e-6, FP20: 8 * 2.0**-14, FP16: 8 * 2.0**-11}


def pack_tol(p: m.Precision) -> float:
    if p is FP64:
        return 1.0 / 255.0**4 + 1e-12
    if p is FP32:
        return 4 * 2.0**-p.bits + 1.0 / 255.0**4
    return 4 * 2.0**-p.bits + 2.0 / 65025.0


def reals(lo: float, hi: float) -> st.SearchStrategy[float]:
    """Floats in [lo, hi] rounded to 1e-12: no subnormals (their squares would underflow)."""
    return st.floats(lo, hi).map(lambda v: round(v, 12))


def unit(theta: float, phi: float) -> np.ndarray:
    return np.array(
        [math.sin(theta) * math.cos(phi), math.sin(theta) * math.sin(phi), math.cos(theta)]
    )


# ---------------------------------------------------------------------------------------------
# the mirrors follow the shipped text


@pytest.mark.parametrize(
    "include, lines",
    [
        (
            "safe.glsl",
            [
                r"const float SAFE_EPS = 1\.0e-3;",
                r"float m = max\(max\(abs\(v\.x\), abs\(v\.y\)\), abs\(v\.z\)\);",
                r"if \(m < SAFE_EPS\) \{\s*return fallback;",
                r"vec3 u = v / m;\s*return u \* inversesqrt\(dot\(u, u\)\);",
                r"float m = clamp\(1\.0 - cos_theta, 0\.0, 1\.0\);",
                r"return f0 \+ \(1\.0 - f0\) \* m2 \* m2 \* m;",
            ],
        ),
        (
            "depth_pack.glsl",
            [
                r"const float PACK_MAX = 1\.0 - 1\.0 / 512\.0;",
                r"float x = clamp\(d, 0\.0, PACK_MAX\) \* 255\.0;",
                r"enc\.x = floor\(x\);\s*x = \(x - enc\.x\) \* 255\.0;",
                r"enc\.y = floor\(x\);\s*x = \(x - enc\.y\) \* 255\.0;",
                r"enc\.z = floor\(x\);\s*x = \(x - enc\.z\) \* 255\.0;",
                r"enc\.w = floor\(x\);\s*return enc / 255\.0;",
                r"return enc\.x \+ \(enc\.y \+ \(enc\.z \+ enc\.w / 255\.0\) / 255\.0\) / 255\.0;",
            ],
        ),
    ],
)
def test_numpy_mirrors_follow_the_shipped_include_text(include, lines):
    # When this fails the shader changed: update _mirror.py to the new formula, then re-check
    # the mediump tests below (they test the mirror, i.e. the formula as shipped).
    text = (SHADER_DIR / "include" / include).read_text()
    for pattern in lines:
        assert re.search(pattern, text), f"{include} no longer has {pattern!r}"


# ---------------------------------------------------------------------------------------------
# safe_normalize


@pytest.mark.parametrize("p", [FP64, FP32, FP20, FP16], ids=str)
def test_safe_normalize_of_a_zero_or_tiny_vector_is_the_fallback(p):
    fb = np.array([0.0, 0.0, -1.0])
    v = np.array([[0.0, 0.0, 0.0], [1e-30, 0.0, 0.0], [0.0, 0.000999, 0.0], [-5e-4, 5e-4, 9e-4]])
    np.testing.assert_array_equal(m.safe_normalize(v, fb, p), np.broadcast_to(fb, v.shape))


@given(reals(0.0, math.pi), reals(0.0, 2 * math.pi), st.floats(-1.95, 4.0))
def test_safe_normalize_just_above_the_threshold_is_unit_length(theta, phi, log_len):
    for p in (FP64, FP32):
        length = 10.0**log_len  # 0.011 .. 10 km
        v = length * unit(theta, phi)[None, :]
        out = m.safe_normalize(v, [0.0, 0.0, -1.0], p)
        assert np.all(np.isfinite(out))
        assert abs(float(np.linalg.norm(out)) - 1.0) <= UNIT_TOL[p] * 4


@pytest.mark.parametrize("p", [FP20, FP16], ids=str)
@pytest.mark.parametrize("units_per_mm", [FRAGMENT_UNITS_PER_MM, 1.0], ids=["dm", "mm"])
def test_safe_normalize_of_eye_positions_stays_unit_in_mediump(p, units_per_mm):
    # v_eye_position of a marker 50 mm .. 5 m away (the default clip range), in the renderer's
    # fragment units and in millimetres: dividing by the largest component first keeps
    # dot(u, u) in [1, 3], so neither overflows fp16 (65504)
    rng = np.random.default_rng(8)
    dirs = rng.normal(size=(200, 3))
    dirs[:, 2] = -np.abs(dirs[:, 2]) - 0.5
    dirs /= np.linalg.norm(dirs, axis=1, keepdims=True)
    v = dirs * np.geomspace(NEAR_MM, FAR_MM, 200)[:, None] * units_per_mm
    out = m.safe_normalize(v, [0.0, 0.0, -1.0], p)
    assert np.all(np.isfinite(out))
    np.testing.assert_allclose(np.linalg.norm(out, axis=1), 1.0, atol=UNIT_TOL[p] * 4)


@pytest.mark.parametrize("p", [FP32, FP16], ids=str)
@given(reals(0.0, math.pi), reals(0.0, 2 * math.pi), st.floats(-2.9, 4.8))
def test_safe_normalize_of_any_length_is_unit_or_the_fallback(p, theta, phi, log_len):
    v = 10.0**log_len * unit(theta, phi)[None]
    out = m.safe_normalize(v, [0.0, 0.0, -1.0], p)
    assert np.all(np.isfinite(out))
    if np.max(np.abs(m.rnd(v, p))) >= m.SAFE_EPS:
        assert abs(float(np.linalg.norm(out)) - 1.0) <= UNIT_TOL[p] * 4


# ---------------------------------------------------------------------------------------------
# reflect / refract


@given(reals(0.0, math.pi), reals(0.0, 2 * math.pi), reals(0.0, math.pi), reals(0.0, 2 * math.pi))
def test_reflect_of_unit_vectors_is_unit_and_mirrors_the_normal_component(t1, p1, t2, p2):
    i, n = unit(t1, p1)[None], unit(t2, p2)[None]
    for p in (FP64, FP32):
        r = m.reflect(i, n, p)
        assert np.all(np.isfinite(r))
        assert abs(float(np.linalg.norm(r)) - 1.0) <= 4 * UNIT_TOL[p]
        assert float(r[0] @ n[0]) == pytest.approx(-float(i[0] @ n[0]), abs=8 * UNIT_TOL[p])


@given(reals(0.0, 2 * math.pi), st.floats(-12.0, -1.0), reals(0.2, 5.0))
def test_refract_at_grazing_incidence_is_unit_or_exactly_zero(phi, log_cos, eta):
    # the incident ray skims the surface: dot(N, I) = -10^(-12..-1)
    cos_i = 10.0**log_cos
    n = np.array([[0.0, 0.0, 1.0]])
    s = math.sqrt(1.0 - cos_i * cos_i)
    i = np.array([[s * math.cos(phi), s * math.sin(phi), -cos_i]])
    for p in (FP64, FP32):
        t = m.refract(i, n, eta, p)
        assert np.all(np.isfinite(t))
        length = float(np.linalg.norm(t))
        tir = eta * eta * (1.0 - cos_i * cos_i) > 1.0
        if tir:
            assert length == 0.0
        else:
            assert abs(length - 1.0) <= 1e-5 if p is FP32 else 1e-12
            assert float(t[0] @ n[0]) <= 1e-6  # it goes through the surface, not back out


@given(reals(0.0, math.pi / 2 - 1e-6), reals(0.0, 2 * math.pi))
def test_refract_with_eta_one_leaves_the_ray_unchanged(theta, phi):
    # k = 1 - (1 - cos²) cancels: √k carries an absolute error of about eps / (2 cos θ), which
    # at grazing incidence is what GLSL's formula (not the test) costs
    n = np.array([[0.0, 0.0, 1.0]])
    i = -unit(theta, phi)[None]
    cos = max(math.cos(theta), 1e-300)
    for p in (FP64, FP32):
        eps = 2.0**-p.bits
        tol = 4 * eps + 2 * eps / cos
        np.testing.assert_allclose(m.refract(i, n, 1.0, p), i, atol=tol, rtol=0)


@given(reals(0.0, math.pi / 2 - 1e-3), reals(0.0, 2 * math.pi), st.floats(-9.0, -1.0))
def test_refract_is_continuous_as_eta_tends_to_one(theta, phi, log_d):
    # |t(1 ± δ) - I| ≤ δ · (1 + tan θ) · 2: the first-order change of Snell's law
    delta = 10.0**log_d
    n = np.array([[0.0, 0.0, 1.0]])
    i = -unit(theta, phi)[None]
    bound = 2.0 * delta * (1.0 + math.tan(theta)) + 1e-12
    for eta in (1.0 - delta, 1.0 + delta):
        t = m.refract(i, n, eta)
        if not np.any(t):
            assert eta > 1.0  # only a ratio above 1 can be totally reflected
            continue
        assert float(np.linalg.norm(t - i)) <= bound


@given(reals(1.0001, 3.0), reals(0.0, 2 * math.pi), reals(0.0, 1.0))
def test_refract_out_of_a_denser_medium_is_totally_reflected_exactly_past_the_critical_angle(
    ratio, phi, frac
):
    # shader convention: refract(view, n, 1/u_eta); u_eta < 1 gives a ratio > 1 (η < 1 inside)
    crit = math.asin(1.0 / ratio)
    n = np.array([[0.0, 0.0, 1.0]])
    for theta, tir in (
        (crit * (1 - 1e-6) * frac, False),
        (crit + (math.pi / 2 - crit) * frac, True),
    ):
        if tir and theta <= crit * (1 + 1e-9):
            continue
        i = -unit(theta, phi)[None]
        t = m.refract(i, n, ratio)
        if tir:
            np.testing.assert_array_equal(t, 0.0)
            # the shader's test for it, dot(t, t) < 0.5, separates 0 from unit length
            assert float(t[0] @ t[0]) < 0.5
        else:
            assert float(t[0] @ t[0]) > 0.5
            assert abs(float(np.linalg.norm(t)) - 1.0) <= 1e-9


def test_refract_with_a_zero_length_normal_uses_the_safe_fallback_and_passes_straight_through():
    # the shaders call safe_normalize(v_eye_normal, -view): a degenerate normal faces the eye
    view = m.safe_normalize(np.array([[3.0, -4.0, -12.0]]), [0.0, 0.0, -1.0])
    n = m.safe_normalize(np.zeros((1, 3)), -view)
    for eta in (1 / 1.5, 1.0, 1.5, 1 / 0.7):
        np.testing.assert_allclose(m.refract(view, n, eta), view, atol=1e-15)
    np.testing.assert_allclose(m.reflect(view, n), -view, atol=1e-15)


@given(st.floats(-1.0, 2.0), reals(0.0, 1.0))
def test_fresnel_term_stays_between_f0_and_one_for_any_cosine(cos_theta, f0):
    for p in (FP64, FP32, FP20, FP16):
        f = float(m.fresnel_schlick(np.array([cos_theta]), np.array([f0]), p)[0])
        assert math.isfinite(f)
        assert min(f0, 1.0) - 4 * UNIT_TOL[p] <= f <= 1.0 + 4 * UNIT_TOL[p]


# ---------------------------------------------------------------------------------------------
# the refraction pass's thickness fallbacks (refraction.frag's branch structure)


def refraction_exit(view, n1, eta, back_distance, eye_z, covered=True):
    """Mirror of refraction.frag up to the exit direction (no second interface)."""
    reflected = m.reflect(view, n1)
    t1 = m.refract(view, n1, 1.0 / eta)
    if float(t1[0] @ t1[0]) < 0.5:
        return "entry_tir", reflected
    thickness = back_distance + eye_z
    if not covered or thickness <= 1.0e-3:
        return "thin_shell", view
    return "inside", t1 * (thickness / max(-float(view[0, 2]), 0.05))


@given(reals(-50.0, 1e-3), reals(0.0, 1.2), reals(1.0, 2.5))
def test_zero_or_negative_thickness_falls_back_to_the_thin_shell(thickness, theta, eta):
    view = -unit(theta, 0.3)[None]
    n1 = np.array([[0.0, 0.0, 1.0]])
    eye_z = -500.0
    case, d = refraction_exit(view, n1, eta, 500.0 + thickness, eye_z)
    assert case == "thin_shell"
    np.testing.assert_array_equal(d, view)


@given(reals(0.01, 0.99), reals(0.0, 2 * math.pi), reals(0.0, 1.0))
def test_entry_total_internal_reflection_falls_back_to_the_reflected_ray(eta, phi, frac):
    # u_eta < 1: the "object" is the thinner medium; past asin(eta) nothing enters
    crit = math.asin(eta)
    theta = crit + (math.pi / 2 - crit) * (1e-6 + frac * (1 - 2e-6))
    view = -unit(theta, phi)[None]
    n1 = np.array([[0.0, 0.0, 1.0]])
    case, d = refraction_exit(view, n1, eta, 520.0, -500.0)
    assert case == "entry_tir"
    np.testing.assert_allclose(d, m.reflect(view, n1))
    assert abs(float(np.linalg.norm(d)) - 1.0) <= 1e-12


# ---------------------------------------------------------------------------------------------
# depth packing


def _byte_boundaries() -> np.ndarray:
    k = np.arange(256, dtype=np.float64)
    edges = np.concatenate([k / 255.0, k / 65025.0, (k * 255.0 + 254.0) / 65025.0])
    edges = edges[(edges >= 0.0) & (edges <= 1.0)]
    near = np.concatenate(
        [np.nextafter(edges, -np.inf), edges, np.nextafter(edges, np.inf), edges + 1e-9]
    )
    extra = [0.0, 1.0, 0.999999, 0.5, m.PACK_MAX, np.nextafter(m.PACK_MAX, 0.0)]
    return np.unique(np.clip(np.concatenate([near, extra]), 0.0, 1.0))


BOUNDARIES = _byte_boundaries()


def _round_trip(d: np.ndarray, p: m.Precision) -> np.ndarray:
    enc = m.pack_depth(d, p)
    assert np.all(np.isfinite(enc)), f"pack_depth is not finite in {p}"
    # a channel may round a hair below 0 or up to 1; the RGBA8 store clamps it (to_rgba8)
    assert np.all((enc > -1.0 / 255.0 - 1e-9) & (enc <= 1.0)), "packed channels leave [0, 1]"
    return m.unpack_depth(m.from_rgba8(m.to_rgba8(enc)))


@pytest.mark.parametrize("p", [FP64, FP32], ids=str)
def test_depth_pack_round_trips_at_0_1_and_every_byte_boundary(p):
    d = BOUNDARIES
    back = _round_trip(d, p)
    want = np.minimum(d, m.PACK_MAX)  # the documented clamp keeps 1.0 from wrapping to 0
    np.testing.assert_allclose(back, want, atol=pack_tol(p), rtol=0)
    assert back[d == 0.0][0] == 0.0


@pytest.mark.parametrize("p", [FP64, FP32, FP20, FP16], ids=str)
@given(st.floats(0.0, 0.998))
def test_depth_pack_round_trips_within_the_precision_of_the_format(p, d):
    back = _round_trip(np.array([d]), p)
    assert abs(float(back[0]) - d) <= pack_tol(p)


@pytest.mark.parametrize("p", [FP64, FP32, FP20, FP16], ids=str)
def test_depth_pack_bytes_are_whole_steps_of_one_255th_below_255(p):
    # the final enc / 255 rounds in the format itself; the RGBA8 store rounds back to the byte
    enc = m.pack_depth(BOUNDARIES, p)
    bytes_ = enc * 255.0
    np.testing.assert_allclose(bytes_, np.round(bytes_), atol=max(1e-9, 255.0 * 2.0**-p.bits))
    # floor of a value below 255: no channel can reach 1.0 and wrap
    assert np.all(m.to_rgba8(enc) <= 254)


@pytest.mark.parametrize("p", [FP32, FP20, FP16], ids=str)
def test_depth_pack_of_the_far_end_does_not_wrap_to_zero_in_mediump(p):
    d = np.array([0.999, 0.9999, 0.99995, 0.99999, 0.999999, 1.0])
    back = _round_trip(d, p)
    assert np.all(back >= 0.99 * d), f"far depths unpack as {back.tolist()!r}"


def test_depth_pack_stays_finite_in_fp16_mediump():
    enc = m.pack_depth(BOUNDARIES, FP16)
    assert np.all(np.isfinite(enc))
    back = m.unpack_depth(m.from_rgba8(m.to_rgba8(enc)), FP16)
    with np.errstate(under="ignore"):  # BOUNDARIES holds the subnormal next to 0
        np.testing.assert_allclose(back, np.minimum(BOUNDARIES, m.PACK_MAX), atol=pack_tol(FP16))


@pytest.mark.parametrize("p", [FP64, FP32, FP20, FP16], ids=str)
def test_depth_unpack_of_any_rgba8_value_is_finite_and_in_range(p):
    rng = np.random.default_rng(3)
    b = np.concatenate(
        [rng.integers(0, 256, (500, 4)), [[0, 0, 0, 0], [255, 255, 255, 255], [255, 0, 0, 0]]]
    )
    d = m.unpack_depth(m.from_rgba8(b), p)
    assert np.all(np.isfinite(d))
    # all-255 is the largest: 1 + 1/255 + 1/255² + 1/255³
    assert np.all((d >= 0.0) & (d <= 1.0 + 1.0 / 254.0 + 4 * 2.0**-p.bits))
