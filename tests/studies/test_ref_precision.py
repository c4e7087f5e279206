"""Number-format and depth-storage emulators against numpy's own formats and closed forms."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from andar_py.studies.ref_precision import (
    FORMATS,
    PACK_MAX,
    Precision,
    linear_from_window_depth,
    pack_rgba8,
    round_to,
    unpack_rgba8,
    window_depth,
    window_depth_quantised,
)

F16, F20, F32 = FORMATS[Precision.MEDIUMP], FORMATS[Precision.TEGRA2], FORMATS[Precision.HIGHP]


def test_fp16_rounding_matches_ieee_half_in_the_normal_range() -> None:
    rng = np.random.default_rng(0)
    x = rng.uniform(-1, 1, 20000) * 10.0 ** rng.uniform(-4, 4.8, 20000)
    x = x[np.abs(x) >= 2.0**-14]
    np.testing.assert_array_equal(round_to(x, F16), x.astype(np.float16).astype(np.float64))


def test_fp32_rounding_matches_ieee_single() -> None:
    x = np.random.default_rng(1).normal(size=5000) * 1e3
    np.testing.assert_array_equal(round_to(x, F32), x.astype(np.float32).astype(np.float64))


@given(st.floats(min_value=1.0, max_value=2.0, exclude_max=True))
def test_fp20_keeps_thirteen_mantissa_bits(x: float) -> None:
    assert abs(float(round_to(x, F20)) - x) <= 2.0**-14 + 1e-18


def test_formats_flush_tiny_values_and_overflow_to_infinity() -> None:
    assert round_to(1e-6, F16) == 0.0
    assert np.isinf(round_to(70000.0, F16))
    assert round_to(65504.0, F16) == 65504.0
    assert np.isfinite(round_to(1e9, F20))


@pytest.mark.parametrize("bits", [16, 24])
def test_quantised_window_depth_is_within_half_a_step(bits: int) -> None:
    z = -np.linspace(60.0, 4000.0, 1000)
    d = window_depth(z, 50.0, 5000.0)
    q = window_depth_quantised(z, 50.0, 5000.0, bits)
    assert np.max(np.abs(q - d)) <= 0.5 / (2**bits - 1) + 1e-15
    np.testing.assert_allclose(linear_from_window_depth(d, 50.0, 5000.0), -z, rtol=1e-9)


def test_rgba8_packing_round_trips_to_the_fourth_byte() -> None:
    d = np.random.default_rng(2).uniform(0.0, PACK_MAX, 4000)
    back = unpack_rgba8(pack_rgba8(d))
    assert np.max(np.abs(back - d)) < 1.0 / 255.0**3


def test_rgba8_packing_in_fp16_stays_finite_but_keeps_only_fp16s_eleven_bits() -> None:
    d = np.random.default_rng(3).uniform(0.0, PACK_MAX, 4000)
    back = unpack_rgba8(pack_rgba8(d, F16), F16)
    err = np.abs(back - d)
    assert np.all(np.isfinite(back))
    # The decode's running sum is an fp16 number: spacing 2^-11 below 1, so not two bytes.
    assert 1.0 / 255.0**2 < np.max(err) <= 2.0**-10
