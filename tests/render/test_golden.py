"""Golden images: the bundled scenes on the bundled Hiro frame, compared per channel.

Compared only on Mesa llvmpipe (other drivers round differently); elsewhere the renders
still run and are checked for sanity. On a mismatch the render and an amplified diff
are written to ``tests/golden/_failures/``. Regenerate with
``pytest tests/render --regen-golden``.
"""

from __future__ import annotations

import json
from pathlib import Path

import cv2
import numpy as np
import pytest

from andar_py.bench.synth import default_camera, default_frame
from andar_py.geometry import modelview_from_pose
from andar_py.scene.bundled import bundled_scene

from .helpers import Pose, Tracking

# Per-channel tolerance: 99.5 % of channel values within TOL_P995 of the golden, and the
# mean absolute difference below TOL_MEAN (grey levels). Loose enough for llvmpipe
# versions' rounding, tight enough that a moved face, a flipped fold or black glass fails.
TOL_P995 = 12
TOL_MEAN = 1.0

CASES = [
    ("reflective_sphere", "xoom"),
    ("refractive_sphere", "xoom"),
    ("mixed", "xoom"),
]


FRAME = "hiro_frame.png"  # the input frame, kept beside the goldens so they do not drift
POSE = "hiro_frame.json"  # its ground-truth marker pose (rotation, translation mm)


def _write_frame(golden_dir: Path) -> None:
    synth = default_frame()
    golden_dir.mkdir(parents=True, exist_ok=True)
    cv2.imwrite(str(golden_dir / FRAME), synth.image)
    pose = {"rotation": synth.rotation.tolist(), "translation": synth.translation.tolist()}
    (golden_dir / POSE).write_text(json.dumps(pose, indent=1) + "\n")


def _truth_tracking(golden_dir: Path):
    """The stored Hiro frame and a tracking result holding its true pose (no tracker)."""
    if not (golden_dir / FRAME).is_file():
        _write_frame(golden_dir)
    frame = cv2.imread(str(golden_dir / FRAME), cv2.IMREAD_COLOR)
    pose = json.loads((golden_dir / POSE).read_text())
    mv = modelview_from_pose(np.array(pose["rotation"]), np.array(pose["translation"]))
    return frame, Tracking((Pose("hiro", mv),), default_camera())


def _compare(image: np.ndarray, golden_path: Path, failures: Path) -> None:
    golden = cv2.imread(str(golden_path), cv2.IMREAD_COLOR)
    assert golden is not None, (
        f"missing golden {golden_path}: run pytest tests/render --regen-golden"
    )
    assert golden.shape == image.shape
    diff = np.abs(image.astype(np.int16) - golden.astype(np.int16))
    p995, mean = float(np.percentile(diff, 99.5)), float(diff.mean())
    if p995 > TOL_P995 or mean > TOL_MEAN:
        failures.mkdir(parents=True, exist_ok=True)
        cv2.imwrite(str(failures / golden_path.name), image)
        cv2.imwrite(
            str(failures / golden_path.name.replace(".png", ".diff.png")),
            np.clip(diff * 4, 0, 255).astype(np.uint8),
        )
        pytest.fail(
            f"{golden_path.name}: 99.5th percentile diff {p995:.1f} (max {TOL_P995}), "
            f"mean {mean:.2f} (max {TOL_MEAN}); render and diff in {failures}"
        )


@pytest.mark.parametrize(("scene_name", "device"), CASES, ids=[f"{s}-{d}" for s, d in CASES])
def test_golden_images(renderer, gl, golden_dir, regen_golden, scene_name, device):
    if regen_golden:
        _write_frame(golden_dir)
    frame, trk = _truth_tracking(golden_dir)
    out = renderer(device, size=(640, 480)).render(bundled_scene(scene_name), frame, trk)
    assert out.image.shape == (480, 640, 3)
    assert np.abs(out.image.astype(int) - frame.astype(int)).mean() > 2.0  # something drawn
    path = golden_dir / f"{scene_name}-{device}.png"
    if regen_golden:
        golden_dir.mkdir(parents=True, exist_ok=True)
        cv2.imwrite(str(path), out.image)
        return
    if "llvmpipe" not in str(gl.info.get("GL_RENDERER", "")).lower():
        return  # goldens are llvmpipe's; the render itself ran and was checked above
    _compare(out.image, path, golden_dir / "_failures")


def test_the_tiler_order_draws_the_same_picture(renderer, golden_dir):
    frame, trk = _truth_tracking(golden_dir)
    scene = bundled_scene("mixed")
    droid = renderer("droid", size=(640, 480)).render(scene, frame, trk)
    xoom = renderer("xoom", size=(640, 480)).render(scene, frame, trk)
    assert droid.passes != xoom.passes and sorted(droid.passes) == sorted(xoom.passes)
    assert np.abs(droid.image.astype(int) - xoom.image.astype(int)).max() <= 1
