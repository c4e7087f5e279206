"""Thresholds, quads, arGetLine-style line fits and subpixel corners."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from andar_py.errors import ConfigError, TrackingError
from andar_py.tracking import candidates as C


def _square(x0: float, y0: float, side: float, size=(320, 240)) -> np.ndarray:
    """A dark square with edges exactly at x0, x0 + side, y0, y0 + side (area coverage)."""

    def cover(n: int, lo: float, hi: float) -> np.ndarray:
        i = np.arange(n)
        return np.clip(np.minimum(i + 0.5, hi) - np.maximum(i - 0.5, lo), 0.0, 1.0)

    a = np.outer(cover(size[1], y0, y0 + side), cover(size[0], x0, x0 + side))
    return np.rint(230.0 - 210.0 * a).astype(np.uint8)


def test_binarize_marks_dark_pixels_and_clears_the_frame() -> None:
    g = np.full((10, 12), 100, np.uint8)
    g[5, 5] = 101
    m = C.binarize(g, 100)
    assert m[5, 5] == 0 and m[3, 3] == 255  # ARToolKit: dark is pix <= thresh
    assert not m[0].any() and not m[-1].any() and not m[:, 0].any() and not m[:, -1].any()


@pytest.mark.parametrize("bad", ["mean", 256, -1, 3.5, True])
def test_bad_thresholds_are_rejected(bad) -> None:
    with pytest.raises(ConfigError, match="threshold must be"):
        C.parse_threshold(bad)


@pytest.mark.parametrize("bad", ["\u00b2", "--5", "+-5", "9" * 5000])
def test_thresholds_that_only_look_like_numbers_are_config_errors_with_a_short_message(
    bad,
) -> None:
    # "²" passes str.isdigit(), "--5" passes lstrip("+-"), 5000 digits are past int()'s limit.
    with pytest.raises(ConfigError, match=r"threshold must be 0\.\.255") as err:
        C.parse_threshold(bad)
    assert len(str(err.value)) < 200


@given(
    x0=st.floats(40, 120),
    y0=st.floats(30, 90),
    side=st.floats(30, 110),
)
def test_subpixel_corners_of_an_axis_aligned_square(x0: float, y0: float, side: float) -> None:
    # Exact area coverage, so the edges are where they are said to be; 0.05 px allows for the
    # grey levels' rounding to integers.
    img = _square(x0, y0, side)
    cands = C.find_candidates(img)
    assert len(cands) == 1
    c = cands[0]
    exp = np.array([[x0, y0], [x0 + side, y0], [x0 + side, y0 + side], [x0, y0 + side]])
    d = np.linalg.norm(c.corners[:, None] - exp[None], axis=2).min(axis=1)
    assert np.all(d < 0.05)
    assert C.quad_area(c.corners) > 0  # screen-clockwise


def test_max_candidates_keeps_the_largest() -> None:
    img = np.full((240, 320), 230, np.uint8)
    for k, s in enumerate([20, 30, 40, 50]):
        img[40 : 40 + s, 10 + 75 * k : 10 + 75 * k + s] = 10
    cands = C.find_candidates(img, max_candidates=2)
    assert [round(c.area / 100) for c in cands] == [25, 16]


def test_regions_touching_the_frame_are_not_candidates() -> None:
    img = np.full((120, 160), 230, np.uint8)
    img[0:50, 20:70] = 10
    assert C.find_candidates(img) == []


@pytest.mark.parametrize(
    "bad", [[[1, 2], [3, 4]], np.zeros((40, 40), np.float32), np.zeros((0, 5), np.uint8)]
)
def test_find_candidates_refuses_what_is_not_a_grey_uint8_frame(bad) -> None:
    with pytest.raises(TrackingError, match=r"gray must be an \(H, W\) uint8 frame"):
        C.find_candidates(bad)
