"""The exact CPU fold on a synthetic image whose fold regions are painted in known colours."""

from __future__ import annotations

import numpy as np
import pytest

from andar_py.render.fold import fold_layout
from andar_py.studies.ref_fold import FoldRegions, fold_cube, fold_points, square_to_quad

SIZE = (320, 240)
SSBB = (120.0, 70.0, 200.0, 150.0)


def _regions() -> FoldRegions:
    return FoldRegions.from_layout(fold_layout(SSBB, SIZE, scale=1.15))


def _painted(regions: FoldRegions) -> np.ndarray:
    """Grey image with each fold region at level 40 * face (GL face index)."""
    w, h = SIZE
    xs, ys = np.meshgrid(np.arange(w, dtype=float), np.arange(h, dtype=float))
    label = np.full((h, w), 4.0)  # outside M: the front face's ring
    (scx, scy, shw, shh), (mcx, mcy, mhw, mhh) = regions.inner, regions.side
    # A ring point lies on the boundary of the rectangle lerp(S, M, t) for one t in [0, 1];
    # the side it lies on names the face.
    for face, axis, sign in ((0, 0, 1), (1, 0, -1), (2, 1, -1), (3, 1, 1)):
        c0, c1 = (scx, mcx) if axis == 0 else (scy, mcy)
        e0, e1 = (shw, mhw) if axis == 0 else (shh, mhh)
        p = xs if axis == 0 else ys
        t = (p - c0 - sign * e0) / ((c1 - c0) + sign * (e1 - e0))
        oc0, oc1 = (scy, mcy) if axis == 0 else (scx, mcx)
        oe0, oe1 = (shh, mhh) if axis == 0 else (shw, mhw)
        q = ys if axis == 0 else xs
        within = np.abs(q - (oc0 + t * (oc1 - oc0))) <= oe0 + t * (oe1 - oe0)
        label[(t >= 0) & (t <= 1) & within] = face
    inside = (np.abs(xs - scx) <= shw) & (np.abs(ys - scy) <= shh)
    label[inside] = 5
    return 40.0 * label


def test_every_face_shows_its_own_region() -> None:
    regions = _regions()
    cube = fold_cube(_painted(regions), regions, 32)[..., 0]
    inner = cube[:, 3:-3, 3:-3]
    for f in range(6):
        share = np.mean(inner[f] == 40.0 * f)
        assert share > 0.97, (f, share)


@pytest.mark.parametrize("along", [-0.7, 0.0, 0.4])
def test_fold_is_seamless_across_the_back_and_front_face_edges(along: float) -> None:
    # Not across the diagonal edges between two side faces: each trapezoid's homography
    # parametrises the shared diagonal differently (the projective fold's inherent seam).
    regions = _regions()
    eps = 1e-7
    pairs = [
        ([1.0, along, -1.0 + eps], [1.0 - eps, along, -1.0]),  # +X | -Z
        ([along, 1.0, -1.0 + eps], [along, 1.0 - eps, -1.0]),  # +Y | -Z
        ([1.0, along, 1.0 - eps], [1.0 - eps, along, 1.0]),  # +X | +Z
        ([along, -1.0, 1.0 - eps], [along, -1.0 + eps, 1.0]),  # -Y | +Z
    ]
    for a, b in pairs:
        pa, fa = fold_points(regions, np.array([a]))
        pb, fb = fold_points(regions, np.array([b]))
        assert fa[0] != fb[0]
        np.testing.assert_allclose(pa, pb, atol=1e-3)


def test_front_face_centre_shows_the_image_border_and_its_rim_continues_the_sides() -> None:
    regions = _regions()
    w, h = SIZE
    centre_right, _ = fold_points(regions, np.array([[1e-9, 0.0, 1.0]]))
    np.testing.assert_allclose(centre_right[0], [w - 0.5, (h - 1) / 2], atol=1e-3)
    rim, face = fold_points(regions, np.array([[1.0 - 1e-9, 0.3, 1.0]]))
    assert face[0] == 4
    mcx, mcy, mhw, mhh = regions.side
    np.testing.assert_allclose(rim[0], [mcx + mhw, mcy - 0.3 * mhh], atol=1e-3)


def test_square_to_quad_hits_the_corners_and_keeps_lines_straight() -> None:
    quad = np.array([[10.0, 20.0], [90.0, 5.0], [70.0, 80.0], [15.0, 60.0]])
    corners = square_to_quad(quad, np.array([0.0, 1.0, 1.0, 0.0]), np.array([0.0, 0.0, 1.0, 1.0]))
    np.testing.assert_allclose(corners, quad, atol=1e-9)
    u = np.linspace(0, 1, 11)
    line = square_to_quad(quad, u, np.full_like(u, 0.37))
    d = line - line[0]
    cross = d[:, 0] * d[-1, 1] - d[:, 1] * d[-1, 0]
    np.testing.assert_allclose(cross, 0.0, atol=1e-8)
