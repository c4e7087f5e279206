"""The analytic optics reference on cases with known answers."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from andar_py.studies.ref_optics import Path, normalize, reflect, refract, trace_sphere

ANGLES = st.one_of(st.just(0.0), st.floats(min_value=1e-6, max_value=89.0))


def _incident(theta_deg: float) -> tuple[np.ndarray, np.ndarray]:
    """Unit incident ray at theta from the normal (0, 0, 1), travelling toward -z."""
    t = np.radians(theta_deg)
    return np.array([np.sin(t), 0.0, -np.cos(t)]), np.array([0.0, 0.0, 1.0])


@given(ANGLES)
def test_refract_with_eta_one_goes_straight_through(theta: float) -> None:
    i, n = _incident(theta)
    np.testing.assert_allclose(refract(i, n, 1.0), i, atol=1e-12)


@pytest.mark.parametrize("eta", [0.5, 1.0 / 1.2, 1.2, 1.5, 2.4])
def test_normal_incidence_is_not_bent(eta: float) -> None:
    i, n = _incident(0.0)
    np.testing.assert_allclose(refract(i, n, eta), i, atol=1e-12)
    np.testing.assert_allclose(reflect(i, n), -i, atol=1e-12)


@given(ANGLES, st.floats(min_value=0.3, max_value=1.0))
def test_refraction_obeys_snells_law(theta: float, eta: float) -> None:
    i, n = _incident(theta)
    t = refract(i, n, eta)
    assert np.isclose(np.linalg.norm(t), 1.0)
    sin_t = np.linalg.norm(np.cross(t, -n))
    assert np.isclose(eta * np.sin(np.radians(theta)), sin_t, atol=1e-9)


@pytest.mark.parametrize("ratio", [1.2, 1.5, 2.0])
def test_total_internal_reflection_starts_at_the_critical_angle(ratio: float) -> None:
    critical = np.degrees(np.arcsin(1.0 / ratio))
    below, n = _incident(critical - 1e-6)
    above, _ = _incident(critical + 1e-6)
    assert np.linalg.norm(refract(below, n, ratio)) > 0.99
    assert np.all(refract(above, n, ratio) == 0.0)


def _rays(n: int = 41) -> np.ndarray:
    xs = np.linspace(-0.06, 0.06, n)
    x, y = np.meshgrid(xs, xs)
    return normalize(np.stack([x, y, -np.ones_like(x)], -1))


CENTRE = np.array([0.0, 0.0, -400.0])
RADIUS = 20.0


def test_sphere_of_eta_one_is_invisible() -> None:
    d = _rays()
    tr = trace_sphere(d, CENTRE, RADIUS, 1.0)
    assert tr.hit.any() and (~tr.hit).any()
    np.testing.assert_allclose(tr.direction[tr.hit], d[tr.hit], atol=1e-9)
    assert np.all(tr.path[tr.hit] == Path.REFRACTED)


@pytest.mark.parametrize("eta", [1.2, 1.5])
def test_sphere_deviates_by_twice_the_entry_bend_and_never_traps_light(eta: float) -> None:
    d = _rays()
    tr = trace_sphere(d, CENTRE, RADIUS, eta)
    hit = tr.hit
    assert not np.any(tr.path == Path.INTERNAL_TIR)
    cos_i = np.sum(-d[hit] * tr.n_entry[hit], axis=-1)
    theta_i = np.arccos(np.clip(cos_i, -1, 1))
    theta_t = np.arcsin(np.sin(theta_i) / eta)
    deviation = np.arccos(np.clip(np.sum(d[hit] * tr.direction[hit], axis=-1), -1, 1))
    np.testing.assert_allclose(deviation, 2.0 * (theta_i - theta_t), atol=1e-7)


def test_central_ray_passes_the_sphere_undeviated() -> None:
    d = np.array([[[0.0, 0.0, -1.0]]])
    tr = trace_sphere(d, CENTRE, RADIUS, 1.5)
    np.testing.assert_allclose(tr.direction[0, 0], [0.0, 0.0, -1.0], atol=1e-12)
    assert np.isclose(tr.depth_back[0, 0] - tr.depth_front[0, 0], 2 * RADIUS)


def test_bubble_reflects_beyond_its_critical_angle() -> None:
    eta = 0.75  # e.g. an air bubble in a denser medium
    d = _rays(81)
    tr = trace_sphere(d, CENTRE, RADIUS, eta)
    cos_i = np.sum(-d * np.nan_to_num(tr.n_entry), axis=-1)
    sin_i = np.sqrt(np.clip(1 - cos_i**2, 0, 1))
    expect_tir = tr.hit & (sin_i > eta)
    assert expect_tir.any()
    np.testing.assert_array_equal(tr.path == Path.ENTRY_TIR, expect_tir)
    np.testing.assert_allclose(
        tr.direction[expect_tir], reflect(d[expect_tir], tr.n_entry[expect_tir]), atol=1e-12
    )
