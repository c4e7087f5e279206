"""The calibration re-checked on real renders: the renderer's reflection frame of the bundled
chrome ball at each device's screen size, costed by the model (±15 % of 3 / 12 / 60 FPS)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

from andar_py.camera import CameraParams
from andar_py.device import estimate, load_profile
from andar_py.device.cost import PAPER_TOLERANCE, calibration_report, without_display_readback
from andar_py.device.trace import Readback
from andar_py.geometry import modelview_from_pose

CAMERA = (640, 480)  # px, the uploaded camera frame


@dataclass(frozen=True)
class _Pose:
    name: str
    modelview: np.ndarray


@dataclass(frozen=True)
class _Tracking:
    """The part of a TrackingResult the renderer reads."""

    markers: tuple[_Pose, ...]
    camera: CameraParams

    def get(self, name: str) -> _Pose | None:
        return next((m for m in self.markers if m.name == name), None)


def _tracking() -> _Tracking:
    a = np.radians(30.0)
    tilt = np.array([[1, 0, 0], [0, np.cos(a), -np.sin(a)], [0, np.sin(a), np.cos(a)]])
    rotation = np.diag([1.0, -1.0, -1.0]) @ tilt  # marker facing the camera, tilted 30°
    pose = _Pose("hiro", modelview_from_pose(rotation, np.array([0.0, 0.0, 300.0])))
    return _Tracking((pose,), CameraParams.from_fov(*CAMERA, 60.0))


def _frame() -> np.ndarray:
    rng = np.random.default_rng(7)
    return rng.integers(40, 255, (CAMERA[1], CAMERA[0], 3), dtype=np.uint8)


@pytest.fixture(scope="module")
def real_traces(gl_context):
    from andar_py.render import Renderer
    from andar_py.scene.bundled import bundled_scene

    scene = bundled_scene("reflective_sphere")
    traces = {}
    for device in ("droid", "harmony", "xoom"):
        size = load_profile(device).display.size
        with Renderer(device=device, size=size, ctx=gl_context) as r:
            traces[device] = r.render(scene, _frame(), _tracking()).trace
    return traces


def test_real_reflection_renders_match_the_paper(real_traces):
    report = calibration_report(real_traces)
    print(report.to_text())
    for row in report.rows:
        assert abs(row.residual) <= PAPER_TOLERANCE, report.to_text()


def test_real_renders_draw_the_cube_map_into_six_faces(real_traces):
    for device, trace in real_traces.items():
        targets = {d.target for d in trace.draws}
        assert sum(1 for t in targets if ":" in t) == 6, (device, targets)
        assert all(d.measured for d in trace.draws)
        assert trace.meta["camera_size"] == CAMERA


def test_the_display_readback_is_not_part_of_the_workload(real_traces):
    trace = without_display_readback(real_traces["xoom"])
    assert not [e for e in trace.events if isinstance(e, Readback) and e.source == "screen"]
    assert estimate(trace, "xoom").breakdown["readback"] == 0
