"""The cube-map fold's triangles change every frame: the renderer rewrites their vertex
buffers through DeviceContext.update_geometry, so every frame's trace holds that upload."""

from __future__ import annotations

from andar_py.device.trace import Draw, Upload
from andar_py.scene import Scene

from .helpers import facing_pose, gradient_image, sphere_scene, tracking


def _buffer_uploads(trace) -> list[Upload]:
    return [e for e in trace.of(Upload) if e.resource == "buffer"]


def test_each_frame_records_the_fold_vertex_uploads(renderer):
    r = renderer("droid")
    scene = Scene.from_dict(sphere_scene({"type": "reflection"}, render={"cube_face": 64}))
    first = r.render(scene, gradient_image(), tracking(("hiro", *facing_pose(260))))
    second = r.render(scene, gradient_image(), tracking(("hiro", *facing_pose(300, tilt=20))))
    for frame in (first, second):
        ups = _buffer_uploads(frame.trace)
        fold_draws = [d for d in frame.trace.of(Draw) if d.program.startswith("cube_map")]
        # one rewrite of positions (x, y) and one of projective texcoords (s q, t q, q) per face
        assert len(ups) == 2 * len(fold_draws) == 12
        for up, draw in zip(ups[::2], fold_draws):
            assert up.texture.endswith(".a_position") and up.fmt == "float32x2"
            assert up.bytes == draw.vertices * 2 * 4 and up.size == (draw.vertices, 1)
        for up, draw in zip(ups[1::2], fold_draws):
            assert up.texture.endswith(".a_texcoord") and up.fmt == "float32x3"
            assert up.bytes == draw.vertices * 3 * 4
    assert [u.bytes for u in _buffer_uploads(first.trace)] == [
        u.bytes for u in _buffer_uploads(second.trace)
    ]


def test_frames_without_a_cube_map_upload_no_vertices(renderer):
    scene = Scene.from_dict(sphere_scene({"type": "diffuse"}))
    out = renderer("droid").render(scene, gradient_image(), tracking(("hiro", *facing_pose(300))))
    assert _buffer_uploads(out.trace) == []
