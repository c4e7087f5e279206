"""Property tests of the vectorised side fits: they agree with plain references everywhere."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from andar_py.errors import ConfigError
from andar_py.tracking import edges as E
from andar_py.tracking import parse_marker


@given(
    v=hnp.arrays(np.float64, (4, 17), elements=st.floats(-1e6, 1e6, allow_subnormal=False)),
    valid=hnp.arrays(np.bool_, (4, 17)),
)
def test_masked_medians_equal_numpys_median_of_the_valid_entries(v, valid) -> None:
    got = E._masked_median(v, valid)
    for row, ok, m in zip(v, valid, got):
        if ok.any():
            assert m == np.median(row[ok])
        else:
            assert np.isnan(m)


def _reference_line(pts: np.ndarray) -> np.ndarray:
    """Total least squares by SVD: the normal is the smallest singular vector."""
    mean = pts.mean(axis=0)
    _, _, vt = np.linalg.svd(pts - mean)
    n = vt[1]
    return np.array([n[0], n[1], -n @ mean])


@given(
    angle=st.floats(0.0, np.pi, allow_subnormal=False),
    offset=st.floats(-5e3, 5e3, allow_subnormal=False),
    origin=st.tuples(
        st.floats(-1e4, 1e4, allow_subnormal=False), st.floats(-1e4, 1e4, allow_subnormal=False)
    ),
    length=st.floats(8.0, 400.0, allow_subnormal=False),
    seed=st.integers(0, 2**16),
)
@settings(max_examples=60)
def test_batched_principal_axes_match_an_svd_fit_far_from_the_origin(
    angle, offset, origin, length, seed
) -> None:
    # Edge points a few hundredths of a pixel off a line thousands of pixels from the origin:
    # the moments are taken about each set's first point, so nothing is lost to cancellation.
    rng = np.random.default_rng(seed)
    t = np.linspace(-length / 2, length / 2, 40)
    d = np.array([np.cos(angle), np.sin(angle)])
    nrm = np.array([-d[1], d[0]])
    base = np.array(origin) + offset * nrm
    pts = base + t[:, None] * d + rng.normal(0, 0.03, (40, 1)) * nrm
    got = E._pca_lines(pts[None], np.ones((1, 40)))[0]
    ref = _reference_line(pts)
    if got[:2] @ ref[:2] < 0:
        ref = -ref
    np.testing.assert_allclose(got[:2], ref[:2], atol=1e-9)
    residual = np.abs(pts @ got[:2] + got[2]).max()
    assert residual < 0.2  # 0.03 px noise: a few sigma at most


@given(lines=hnp.arrays(np.float64, (4, 3), elements=st.floats(-1e3, 1e3, allow_subnormal=False)))
def test_corner_intersections_are_finite_or_refused(lines) -> None:
    corners = E.intersect_lines(lines)
    if corners is not None:
        assert corners.shape == (4, 2) and np.all(np.isfinite(corners))


@given(text=st.text(max_size=60))
def test_marker_arguments_either_parse_or_raise_config_error(text) -> None:
    try:
        m = parse_marker(text)
    except ConfigError:
        return
    assert m.name and str(m.pattern) and 1.0 <= m.size_mm <= 100_000.0
