"""Camera-buffer conversion cost: NV21 → grey (no copy) and NV21 → BGR against OpenCV.

Method: the bundled synthetic Hiro frame (640x480) is encoded to NV21 with OpenCV's BGR → I420
(chroma interleaved V, U). The NV21 → BGR benchmark times android_bridge and
``cv2.cvtColor(COLOR_YUV2BGR_NV21)`` on the *same* buffer, alternating the two call by call
(so drift on a shared machine hits both) and reports the ratio of their medians in
``extra_info``; the target is a ratio within 1.5. Outputs are checked, never a number of ms.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import cv2
import numpy as np
import pytest

from andar_py.bench.synth import default_frame
from android_bridge import frames

W, H = 640, 480
PAIRS = 400  # alternating calls per side for the ratio
TARGET_RATIO = 1.5  # android_bridge / cv2.cvtColor (issue target)


@pytest.fixture(scope="module")
def nv21() -> tuple[bytes, np.ndarray]:
    image = np.ascontiguousarray(default_frame().image)
    return frames.encode_bgr(image, "nv21").tobytes(), image


def _median_ratio(ours: Callable[[], object], theirs: Callable[[], object]) -> tuple[float, float]:
    """Medians (s) of ``ours`` and ``theirs``, timed alternately."""
    a, b = [], []
    for _ in range(PAIRS):
        t0 = time.perf_counter()
        theirs()
        t1 = time.perf_counter()
        ours()
        t2 = time.perf_counter()
        b.append(t1 - t0)
        a.append(t2 - t1)
    return float(np.median(a)), float(np.median(b))


def test_nv21_to_gray_costs_no_copy(benchmark, nv21) -> None:
    data, _ = nv21
    gray = benchmark(frames.nv21_to_gray, data, W, H)
    assert gray.shape == (H, W) and gray.dtype == np.uint8
    shared = np.shares_memory(gray, np.frombuffer(data, np.uint8))
    benchmark.extra_info["copied_bytes"] = 0 if shared else gray.nbytes
    assert shared
    np.testing.assert_array_equal(gray.reshape(-1), np.frombuffer(data, np.uint8)[: W * H])


def test_nv21_to_bgr_within_target_of_opencv_on_the_same_buffer(benchmark, nv21) -> None:
    data, image = nv21
    whole = np.frombuffer(data, np.uint8).reshape(H * 3 // 2, W)
    ref = cv2.cvtColor(whole, cv2.COLOR_YUV2BGR_NV21)
    out = benchmark(frames.nv21_to_bgr, data, W, H)
    np.testing.assert_array_equal(out, ref)
    # Back to (nearly) the frame it was encoded from: chroma is averaged over 2x2 blocks.
    assert float(np.abs(out.astype(int) - image).mean()) < 3.0
    ours, theirs = _median_ratio(
        lambda: frames.nv21_to_bgr(data, W, H),
        lambda: cv2.cvtColor(whole, cv2.COLOR_YUV2BGR_NV21),
    )
    ratio = ours / theirs
    benchmark.extra_info.update(
        {"ours_median_us": ours * 1e6, "cv2_median_us": theirs * 1e6, "ratio": ratio}
    )
    assert ratio < TARGET_RATIO


def test_strided_yuv_420_888_to_bgr_against_opencv_on_packed_nv21(benchmark, nv21) -> None:
    data, _ = nv21
    # The same frame as Android's camera2 exposes it: rows padded to 704 bytes, U and V two
    # views (pixel stride 2) of one interleaved block.
    rs = 704
    flat = np.frombuffer(data, np.uint8)
    ybuf = np.zeros(rs * H, np.uint8)
    ybuf.reshape(H, rs)[:, :W] = flat[: W * H].reshape(H, W)
    cbuf = np.zeros(rs * (H // 2), np.uint8)
    cbuf.reshape(H // 2, rs)[:, :W] = flat[W * H :].reshape(H // 2, W)
    planes = [
        frames.Plane(ybuf, rs, 1),
        frames.Plane(cbuf[1:], rs, 2),  # U
        frames.Plane(cbuf, rs, 2),  # V
    ]
    whole = flat.reshape(H * 3 // 2, W)
    ref = cv2.cvtColor(whole, cv2.COLOR_YUV2BGR_NV21)
    out = benchmark(lambda: frames.from_planes(planes, W, H).bgr())
    np.testing.assert_array_equal(out, ref)
    ours, theirs = _median_ratio(
        lambda: frames.from_planes(planes, W, H).bgr(),
        lambda: cv2.cvtColor(whole, cv2.COLOR_YUV2BGR_NV21),
    )
    benchmark.extra_info.update(
        {"ours_median_us": ours * 1e6, "cv2_median_us": theirs * 1e6, "ratio": ours / theirs}
    )
