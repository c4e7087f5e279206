"""Cube-map addressing and sampling against GL's face table."""

from __future__ import annotations

import numpy as np
import pytest

from andar_py.studies.ref_cubemap import direction_to_face, face_directions, sample_cube


@pytest.mark.parametrize("size", [1, 4, 16])
def test_texel_directions_look_up_their_own_texel(size: int) -> None:
    d = face_directions(size)
    for f in range(6):
        face, s, t = direction_to_face(d[f])
        assert np.all(face == f)
        cols, rows = np.meshgrid(np.arange(size), np.arange(size))
        np.testing.assert_allclose(s * size - 0.5, cols, atol=1e-12)
        np.testing.assert_allclose(t * size - 0.5, rows, atol=1e-12)


def test_major_axes_pick_gl_faces() -> None:
    axes = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1.0]])
    face, s, t = direction_to_face(axes)
    np.testing.assert_array_equal(face, np.arange(6))
    np.testing.assert_allclose(s, 0.5)
    np.testing.assert_allclose(t, 0.5)


def test_agrees_with_the_renderers_face_table() -> None:
    from andar_py.render.fold import direction_from_face

    rng = np.random.default_rng(3)
    s, t = rng.uniform(0.01, 0.99, (2, 200))
    for f in range(6):
        face, s2, t2 = direction_to_face(direction_from_face(f, s, t))
        assert np.all(face == f)
        np.testing.assert_allclose(s2, s, atol=1e-12)
        np.testing.assert_allclose(t2, t, atol=1e-12)


def test_sampling_a_face_coloured_cube_returns_the_face_colour() -> None:
    cube = np.zeros((6, 8, 8, 1))
    for f in range(6):
        cube[f] = f * 10.0
    d = np.random.default_rng(4).normal(size=(500, 3))
    face, _, _ = direction_to_face(d)
    np.testing.assert_allclose(sample_cube(cube, d)[:, 0], face * 10.0)
