"""The renderer on the GL context: the fold lands on the right faces, mirrors, eta = 1,
depth on every device, YUV frames, and no NaN in the hard cases."""

from __future__ import annotations

import dataclasses

import cv2
import numpy as np
import pytest

from andar_py.errors import ConfigError, ProfileViolation
from andar_py.render import YuvPlanes
from andar_py.render.fold import fold_layout
from andar_py.scene import Scene, SceneObject, ThicknessMode, plane, sphere

from .helpers import SIZE, facing_pose, gradient_image, sphere_scene, tracking

# One colour per fold region (BGR), none of them black.
REGION_COLOURS = {
    0: (60, 200, 60),  # +X: right trapezoid
    1: (60, 60, 220),  # -X: left trapezoid
    2: (220, 80, 60),  # +Y: top trapezoid
    3: (60, 220, 220),  # -Y: bottom trapezoid
    4: (240, 240, 240),  # +Z: the image border (front)
    5: (128, 128, 128),  # -Z: the scaled SSBB (back)
}
BACK_MARK = (200, 60, 200)  # the back face's top-left quadrant


def _region_image(scene, trk, r):
    """Paint each fold region of the frame's SSBB in its own colour."""
    ssbb = next(p for p in r.plan(scene, trk) if p.kind == "ssbb").box
    opts = scene.options
    lay = fold_layout(
        (ssbb.x0, ssbb.y0, ssbb.x1, ssbb.y1),
        SIZE,
        scale=opts.ssbb_scale,
        front_triangles=opts.front_triangles,
    )
    w, h = SIZE
    img = np.empty((h, w, 3), np.uint8)
    img[:] = REGION_COLOURS[4]
    scale = 16  # subpixel polygon edges
    for face in (0, 1, 2, 3):
        quad = np.round((lay.face_regions[face] + 0.5) * scale - 0.5).astype(np.int32)
        cv2.fillPoly(img, [quad], REGION_COLOURS[face], lineType=cv2.LINE_8, shift=4)
    x0, y0, x1, y1 = lay.inner.bounds
    img[int(np.ceil(y0)) : int(np.floor(y1)) + 1, int(np.ceil(x0)) : int(np.floor(x1)) + 1] = (
        REGION_COLOURS[5]
    )
    cy, cx = round(lay.inner.cy), round(lay.inner.cx)
    img[int(np.ceil(y0)) : cy, int(np.ceil(x0)) : cx] = BACK_MARK
    return img, lay


def _majority(pixels_rgb, colour_bgr, tol=12):
    want = np.asarray(colour_bgr[::-1], dtype=int)
    close = np.all(np.abs(pixels_rgb.reshape(-1, 3).astype(int) - want) <= tol, axis=1)
    return close.mean()


HIRO = ("hiro", *facing_pose(420, tilt=25))
CLOSE = ("hiro", *facing_pose(220, tilt=25))  # the sphere fills ~1/3 of the small frame


def test_cube_map_puts_each_image_region_on_the_face_the_paper_says(renderer):
    r = renderer()
    scene = Scene.from_dict(sphere_scene({"type": "reflection"}, render={"cube_face": 64}))
    trk = tracking(HIRO)
    img, _lay = _region_image(scene, trk, r)
    out = r.render(scene, img, trk, keep_intermediates=True)
    faces = out.intermediates["cube[hiro]"]
    assert faces.shape == (6, 64, 64, 3)
    palette = np.array([REGION_COLOURS[k][::-1] for k in range(6)] + [BACK_MARK[::-1]], int)
    for face in range(6):
        px = faces[face].reshape(-1, 1, 3).astype(int)
        nearest = np.argmin(np.abs(px - palette[None]).sum(axis=2), axis=1)
        counts = np.bincount(nearest, minlength=7)
        if face == 5:
            counts[5] += counts[6]  # the back face carries the top-left mark
        # Linear filtering blends the few-pixel-wide borders between regions.
        assert counts.argmax() == face and counts[face] > 0.75 * px.shape[0], (face, counts)
    # -Z: texel (s, t) looks along (1 - 2s, 1 - 2t, -1): the image's top-left quadrant
    # (x < 0, y > 0) is s > 1/2, t < 1/2, i.e. rows (t) 0..31 and columns (s) 32..63.
    back = faces[5]
    assert _majority(back[2:30, 34:62], BACK_MARK) > 0.95
    assert _majority(back[34:62, 2:30], REGION_COLOURS[5]) > 0.95


def _mirror_scene(size=60.0):
    return Scene.from_dict(
        {
            "render": {"cube_face": 64},
            "objects": [
                {
                    "name": "mirror",
                    "mesh": {"primitive": "plane", "width": size, "height": size},
                    "material": {"type": "reflection", "highlight": 0},
                }
            ],
        }
    )


@pytest.mark.parametrize(
    ("yaw", "tilt", "face"),
    [(0, 0, 4), (45, 0, 0), (-45, 0, 1), (0, 45, 3), (0, -45, 2)],
    ids=["facing:+Z", "yaw45:+X", "yaw-45:-X", "tilt45:-Y", "tilt-45:+Y"],
)
def test_a_flat_mirror_reflects_the_face_its_normal_points_to(renderer, yaw, tilt, face):
    r = renderer()
    scene = _mirror_scene()
    trk = tracking(("hiro", *facing_pose(400, yaw=yaw, tilt=tilt)))
    img, _ = _region_image(scene, trk, r)
    out = r.render(scene, img, trk)
    w, h = SIZE
    centre = out.image[h // 2 - 3 : h // 2 + 3, w // 2 - 3 : w // 2 + 3]
    assert _majority(centre[..., ::-1], REGION_COLOURS[face], tol=16) > 0.9


def test_refraction_with_eta_one_sees_straight_through(renderer):
    r = renderer()
    scene = Scene.from_dict(
        sphere_scene({"type": "refraction", "eta": 1.0, "highlight": 0}, render={"cube_face": 256})
    )
    trk = tracking(CLOSE)
    img = gradient_image()
    out = r.render(scene, img, trk, keep_intermediates=True)
    cover = out.intermediates["back_normal[ball]"][::-1, :, 3] > 0  # rows t = 0 first
    inner = cv2.erode(cover.astype(np.uint8), np.ones((5, 5), np.uint8)).astype(bool)
    assert inner.sum() > 200
    diff = np.abs(out.image.astype(int) - img.astype(int))[inner]
    assert diff.mean() < 4.0 and np.percentile(diff, 99) < 20


def test_refraction_with_eta_above_one_bends_the_view(renderer):
    r = renderer()
    trk = tracking(CLOSE)
    img = gradient_image()
    straight = r.render(Scene.from_dict(sphere_scene({"type": "refraction", "eta": 1.0})), img, trk)
    bent = r.render(Scene.from_dict(sphere_scene({"type": "refraction", "eta": 1.5})), img, trk)
    assert np.abs(straight.image.astype(int) - bent.image.astype(int)).mean() > 1.0


def _object_pixels(out, name):
    return out.intermediates[f"back_normal[{name}]"][::-1, :, 3] > 0


@pytest.mark.parametrize("device", ["droid", "harmony", "xoom"])
def test_refraction_is_not_black_on_the_papers_devices(renderer, device):
    r = renderer(device)
    scene = Scene.from_dict(sphere_scene({"type": "refraction"}))
    out = r.render(scene, gradient_image(), tracking(HIRO), keep_intermediates=True)
    assert out.stats["depth_mode"] == "packed"
    assert "refraction_depth[ball]" in out.passes
    assert out.stats["warnings"] == []  # NPOT camera frame, targets, programs: all legal there
    inside = _object_pixels(out, "ball")
    assert inside.sum() > 200
    assert out.image[inside].max(axis=1).min() > 30  # no black pixel on the glass
    depth = out.intermediates["back_depth[ball]"][::-1]
    assert depth[inside].any()


def test_packed_depth_refracts_like_a_depth_texture(renderer):
    scene = Scene.from_dict(sphere_scene({"type": "refraction"}))
    trk, img = tracking(HIRO), gradient_image()
    packed = renderer("xoom").render(scene, img, trk)
    texture = renderer("desktop").render(scene, img, trk)
    assert (
        texture.stats["depth_mode"] == "texture" and "refraction_depth[ball]" not in texture.passes
    )
    diff = np.abs(packed.image.astype(int) - texture.image.astype(int))
    assert diff.mean() < 1.0 and np.percentile(diff, 99.5) < 40


@pytest.mark.parametrize("device", ["harmony", "xoom"])
def test_a_depth_texture_on_tegra_2_is_the_papers_solid_black(renderer, device):
    scene = Scene.from_dict(sphere_scene({"type": "refraction"}, render={"depth": "texture"}))
    trk, img = tracking(HIRO), gradient_image()
    out = renderer(device).render(scene, img, trk, keep_intermediates=True)
    assert out.stats["depth_mode"] == "texture"
    depth = out.intermediates["back_depth[ball]"]
    assert depth.shape == (SIZE[1], SIZE[0]) and np.all(depth == 0.0)  # solid black
    assert any(w.startswith("depth_texture") for w in out.stats["warnings"])
    good = renderer(device).render(Scene.from_dict(sphere_scene({"type": "refraction"})), img, trk)
    assert np.abs(out.image.astype(int) - good.image.astype(int)).mean() > 0.5


def test_a_depth_texture_on_tegra_2_in_strict_mode_raises(renderer):
    scene = Scene.from_dict(sphere_scene({"type": "refraction"}, render={"depth": "texture"}))
    with pytest.raises(ProfileViolation, match="depth_texture") as info:
        renderer("harmony", "strict").render(scene, gradient_image(), tracking(HIRO))
    assert info.value.rule == "depth_texture" and info.value.profile == "harmony"


def _nv21(bgr, order):
    h, w = bgr.shape[:2]
    i420 = cv2.cvtColor(bgr, cv2.COLOR_BGR2YUV_I420).reshape(-1)
    y = i420[: w * h].reshape(h, w)
    u = i420[w * h : w * h + w * h // 4].reshape(h // 2, w // 2)
    v = i420[w * h + w * h // 4 :].reshape(h // 2, w // 2)
    uv = np.stack([v, u] if order == "vu" else [u, v], axis=-1)
    return YuvPlanes(y, np.ascontiguousarray(uv), order)


@pytest.mark.parametrize("order", ["vu", "uv"])
def test_a_yuv_frame_draws_the_same_background_as_bgr(renderer, order):
    r = renderer()
    img = cv2.GaussianBlur(gradient_image(), (7, 7), 2.0)  # chroma is half resolution
    scene = Scene.from_dict({})
    bgr = r.render(scene, img, tracking())
    yuv = r.render(scene, _nv21(img, order), tracking())
    assert yuv.passes == ["background"]
    diff = np.abs(bgr.image.astype(int) - yuv.image.astype(int))
    assert diff.mean() < 3.0 and diff.max() < 24


def test_yuv_planes_are_validated():
    with pytest.raises(ConfigError, match=r"YuvPlanes.uv must be \(2, 2, 2\) uint8"):
        YuvPlanes(np.zeros((4, 4), np.uint8), np.zeros((2, 2), np.uint8))
    with pytest.raises(ConfigError, match="order must be 'vu' or 'uv'"):
        YuvPlanes(np.zeros((4, 4), np.uint8), np.zeros((2, 2, 2), np.uint8), "yuv")


def test_bad_frames_are_rejected(renderer):
    with pytest.raises(ConfigError, match="frame must be an"):
        renderer().render(Scene.from_dict({}), np.zeros((10, 10, 3), np.float32), tracking())


def test_a_gray_frame_is_drawn_as_gray(renderer):
    gray = gradient_image()[..., 1].copy()
    out = renderer().render(Scene.from_dict({}), gray, tracking())
    assert np.abs(out.image[..., 0].astype(int) - gray).max() <= 2


def test_frames_reuse_their_gl_objects(renderer):
    r = renderer()
    scene = Scene.from_dict(sphere_scene({"type": "refraction"}))
    trk, img = tracking(HIRO), gradient_image()
    r.render(scene, img, trk)
    second = r.render(scene, img, trk)
    assert not [e for e in second.trace if e.kind == "create"]


# ----------------------------------------------------------------- no NaN anywhere


def _with_mesh(scene: Scene, mesh) -> Scene:
    objs = tuple(dataclasses.replace(o, mesh=mesh) for o in scene.objects)
    return Scene(objs, scene.markers, scene.options, scene.source)


def _zero_normals(mesh):
    return dataclasses.replace(mesh, normals=np.zeros_like(mesh.normals), _cache={})


HARD_CASES = {
    # name: (pose, radius mm, z mm, mesh override)
    "crossing_near_plane": (facing_pose(70.0), 30.0, 30.0, None),
    "ssbb_covers_the_image": (facing_pose(160.0), 120.0, 0.0, None),
    "ssbb_collapses_to_a_point": (facing_pose(4000.0), 0.6, 0.6, None),
    "flat_plane": (facing_pose(400.0, tilt=30), 30.0, 0.0, plane(70, 70)),
    "plane_at_grazing_angle": (facing_pose(400.0, tilt=88), 30.0, 0.0, plane(70, 70)),
    "sphere_at_grazing_angle": (facing_pose(400.0, tilt=89.5), 30.0, 30.0, None),
    "zero_length_normals": (facing_pose(400.0), 30.0, 30.0, _zero_normals(sphere(30, 24, 12))),
}
MATERIALS = {
    "reflection": {"type": "reflection", "fresnel": True, "base": [0.5, 0.5, 0.5]},
    "refraction": {"type": "refraction", "fresnel": True},
    "eta_below_one": {"type": "refraction", "eta": 0.7},
    "eta_to_one": {"type": "refraction", "eta": 1.0001},
    "eta_high_exit_tir": {"type": "refraction", "eta": 2.4},
}


@pytest.mark.parametrize("material", sorted(MATERIALS))
@pytest.mark.parametrize("case", sorted(HARD_CASES))
def test_hard_cases_render_without_nan(renderer, case, material):
    (rot, t), radius, z, mesh = HARD_CASES[case]
    scene = Scene.from_dict(
        sphere_scene(MATERIALS[material], radius=radius, z=z, render={"cube_face": 32})
    )
    if mesh is not None:
        scene = _with_mesh(scene, mesh)
    out = renderer().render(
        scene, gradient_image(), tracking(("hiro", rot, t)), keep_intermediates=True
    )
    # Every colour comes from the frame (no channel below 40) or a tint of it: a black
    # pixel would be a NaN or a zero vector handed to textureCube.
    assert out.image.max(axis=2).min() >= 25, out.passes
    for name, arr in out.intermediates.items():
        assert np.all(np.isfinite(arr.astype(np.float64))), name
        if name.startswith("cube["):
            assert arr.max(axis=3).min() >= 25, name
    for box in out.stats.get("ssbb", {}).values():
        assert np.all(np.isfinite(box))


def test_an_object_behind_the_camera_leaves_only_the_background(renderer):
    rot, _t = facing_pose(400.0)
    scene = Scene.from_dict(sphere_scene({"type": "refraction"}))
    img = gradient_image()
    out = renderer().render(scene, img, tracking(("hiro", rot, np.array([0.0, 0.0, -300.0]))))
    assert out.passes == ["background"]
    assert np.abs(out.image.astype(int) - img.astype(int)).max() <= 2


def test_scene_object_with_an_empty_mesh_draws_nothing(renderer):
    empty = dataclasses.replace(sphere(10, 8, 4), faces=np.zeros((0, 3), np.int32), _cache={})
    scene = Scene.from_dict(sphere_scene({"type": "diffuse"}))
    obj = scene.objects[0]
    scene = Scene((SceneObject(obj.name, obj.marker, empty, obj.material, obj.transform),))
    img = gradient_image()
    out = renderer().render(scene, img, tracking(HIRO))
    assert out.image.shape == (SIZE[1], SIZE[0], 3)
    assert np.abs(out.image.astype(int) - img.astype(int)).max() <= 2  # the frame alone


@pytest.mark.parametrize(
    "render",
    [{"thickness": "view"}, {"projective": False}, {"ssbb": "exact"}, {"front_triangles": 4}],
    ids=["thickness_view", "affine_fold", "exact_ssbb", "four_front_sectors"],
)
def test_every_render_option_renders_and_changes_the_picture(renderer, render):
    r = renderer()
    trk, img = tracking(CLOSE), gradient_image()
    # A mirror ball shows the front face (the fan); glass shows the sides and back.
    mat = {"type": "reflection"} if "front_triangles" in render else {"type": "refraction"}
    base = Scene.from_dict(sphere_scene(mat, render={"cube_face": 64}))
    varied = Scene.from_dict(sphere_scene(mat, render={"cube_face": 64, **render}))
    a = r.render(base, img, trk).image.astype(int)
    out = r.render(varied, img, trk, keep_intermediates=True)
    assert out.image.max(axis=2).min() >= 25
    assert np.abs(out.image.astype(int) - a).mean() > 0.05


def test_rendering_objects_without_a_camera_is_an_error(renderer):
    from andar_py.errors import RenderError

    scene = Scene.from_dict(sphere_scene({"type": "diffuse"}))
    trk = dataclasses.replace(tracking(HIRO), camera=None)
    with pytest.raises(RenderError, match="no camera"):
        renderer().render(scene, gradient_image(), trk)


def test_a_camera_of_another_size_is_resized_to_the_render(renderer):
    from .helpers import camera

    scene = Scene.from_dict(sphere_scene({"type": "diffuse"}))
    small = renderer().render(scene, gradient_image(), tracking(HIRO))
    big_cam = camera((640, 480))
    resized = renderer().render(scene, gradient_image(), tracking(HIRO), camera=big_cam)
    assert np.abs(small.image.astype(int) - resized.image.astype(int)).max() <= 2


# es2-minimum is left out: its MAX_TEXTURE_SIZE (64) cannot hold a camera frame at all.
@pytest.mark.parametrize("device", ["droid", "harmony", "xoom", "desktop"])
def test_the_default_paths_are_legal_on_the_papers_devices_in_strict_mode(renderer, device):
    scene = Scene.from_dict(
        {
            "render": {"cube_face": 64},
            "objects": [
                {
                    "name": "m",
                    "mesh": {"primitive": "sphere", "radius": 15},
                    "transform": {"translate": [-20, 0, 15]},
                    "material": {"type": "reflection", "fresnel": True},
                },
                {
                    "name": "g",
                    "mesh": {"primitive": "sphere", "radius": 15},
                    "transform": {"translate": [20, 0, 15]},
                    "material": {"type": "refraction", "fresnel": True},
                },
                {
                    "name": "d",
                    "mesh": {"primitive": "cube", "size": 15},
                    "transform": {"translate": [0, -20, 8]},
                    "material": {"type": "diffuse"},
                },
            ],
        }
    )
    for thickness in ("view", "blend"):
        out = renderer(device, "strict").render(
            scene.with_options(thickness=ThicknessMode(thickness)),
            gradient_image(),
            tracking(HIRO),
        )
        assert out.stats["warnings"] == []
        assert len(out.passes) == (7 if device == "desktop" else 8)  # desktop: depth texture


def test_a_contact_shadow_darkens_the_plane_under_the_object(renderer):
    r = renderer()
    trk, img = tracking(("hiro", *facing_pose(300, tilt=50))), gradient_image()
    mat = {"type": "diffuse"}
    plain = r.render(Scene.from_dict(sphere_scene(mat)), img, trk).image.astype(int)
    shaded = r.render(Scene.from_dict(sphere_scene(mat, render={"shadows": True})), img, trk)
    assert "shadow[ball]" in shaded.passes
    delta = shaded.image.astype(int) - plain
    assert delta.max() <= 1  # only ever darker
    assert (delta.sum(axis=2) < -30).sum() > 30  # and visibly so, somewhere around the ball
