"""The planner: exactly the passes the visible materials need, in a tiler-friendly order."""

from __future__ import annotations

import numpy as np
import pytest

from andar_py.device import load_profile
from andar_py.render import DEPTH_PASSES, PASSES_FOR_MATERIAL, pass_names, plan
from andar_py.render.passes import PassTarget
from andar_py.scene import DepthMode, MaterialKind, Scene

from .helpers import SIZE, camera, facing_pose, tracking

CAM = camera()


def _objects(*specs):
    objs = []
    for name, kind, marker, x in specs:
        objs.append(
            {
                "name": name,
                "marker": marker,
                "mesh": {"primitive": "sphere", "radius": 15},
                "transform": {"translate": [x, 0, 15]},
                "material": {"type": kind},
            }
        )
    return objs


def _scene(*specs, render=None):
    markers = {"kanji": {"pattern": "patt.kanji"}}
    return Scene.from_dict(
        {"markers": markers, "objects": _objects(*specs), "render": render or {}}
    )


HIRO = ("hiro", *facing_pose(400, tilt=30))
KANJI = ("kanji", *facing_pose(500, tilt=20, offset=(60, 0)))


def _names(scene, trk, device="xoom"):
    return pass_names(plan(scene, trk, CAM, load_profile(device), SIZE))


def test_no_objects_runs_only_the_background():
    assert _names(_scene(), tracking(HIRO)) == ["background"]


def test_diffuse_needs_no_cube_map_and_no_depth():
    assert _names(_scene(("box", "diffuse", "hiro", 0)), tracking(HIRO)) == [
        "background",
        "diffuse[box]",
    ]


def test_reflective_needs_ssbb_and_one_cube_map():
    assert _names(_scene(("ball", "reflection", "hiro", 0)), tracking(HIRO)) == [
        "background",
        "ssbb[hiro]",
        "cube_map[hiro]",
        "reflection[ball]",
    ]


def test_refractive_on_tegra_packs_depth():
    assert _names(_scene(("glass", "refraction", "hiro", 0)), tracking(HIRO), "xoom") == [
        "background",
        "ssbb[hiro]",
        "cube_map[hiro]",
        "refraction_back[glass]",
        "refraction_depth[glass]",
        "refraction[glass]",
    ]


def test_refractive_with_depth_textures_needs_one_back_pass():
    names = _names(_scene(("glass", "refraction", "hiro", 0)), tracking(HIRO), "desktop")
    assert "refraction_depth[glass]" not in names and "refraction_back[glass]" in names


def test_forced_depth_texture_is_planned_even_where_it_cannot_work():
    s = _scene(("glass", "refraction", "hiro", 0), render={"depth": "texture"})
    assert "refraction_depth[glass]" not in _names(s, tracking(HIRO), "harmony")


def test_objects_sharing_a_marker_share_one_cube_map():
    s = _scene(
        ("a", "reflection", "hiro", -20),
        ("b", "refraction", "hiro", 20),
        ("c", "diffuse", "hiro", 0),
    )
    names = _names(s, tracking(HIRO))
    assert names.count("cube_map[hiro]") == 1 and names.count("ssbb[hiro]") == 1
    assert names[-1] == "diffuse[c]" and "reflection[a]" in names and "refraction[b]" in names


def test_the_shared_ssbb_is_the_union_of_the_objects_boxes():
    s = _scene(("a", "reflection", "hiro", -40), ("b", "reflection", "hiro", 40))
    passes = plan(s, tracking(HIRO), CAM, load_profile("xoom"), SIZE)
    ssbb = next(p for p in passes if p.kind == "ssbb")
    boxes = dict(ssbb.per_object)
    for b in boxes.values():
        assert ssbb.box.contains(b)
    assert ssbb.box.x0 == pytest.approx(boxes["a"].x0) and ssbb.box.x1 == pytest.approx(
        boxes["b"].x1
    )


def test_each_marker_gets_its_own_cube_map():
    s = _scene(("a", "reflection", "hiro", 0), ("b", "reflection", "kanji", 0))
    names = _names(s, tracking(HIRO, KANJI))
    assert "cube_map[hiro]" in names and "cube_map[kanji]" in names


def test_an_untracked_marker_gets_nothing():
    s = _scene(("a", "reflection", "hiro", 0), ("b", "refraction", "kanji", 0))
    assert _names(s, tracking(HIRO)) == [
        "background",
        "ssbb[hiro]",
        "cube_map[hiro]",
        "reflection[a]",
    ]
    assert _names(s, tracking()) == ["background"]


def test_an_object_behind_the_camera_gets_nothing():
    r, _t = facing_pose(400)
    behind = ("hiro", r, np.array([0.0, 0.0, -400.0]))
    assert _names(_scene(("a", "refraction", "hiro", 0)), tracking(behind)) == ["background"]


def test_an_object_off_screen_gets_nothing():
    off = ("hiro", *facing_pose(400, offset=(2000.0, 0.0)))
    assert _names(_scene(("a", "reflection", "hiro", 0)), tracking(off)) == ["background"]


def test_only_visible_objects_count_for_the_cube_map():
    # The reflective object is far off to the side; only the diffuse one is on screen.
    s = _scene(("a", "reflection", "hiro", 5000), ("b", "diffuse", "hiro", 0))
    assert _names(s, tracking(HIRO)) == ["background", "diffuse[b]"]


def test_on_a_tiler_every_fbo_pass_precedes_the_first_screen_draw():
    s = _scene(
        ("a", "reflection", "hiro", -20),
        ("b", "refraction", "kanji", 0),
        ("c", "diffuse", "hiro", 20),
    )
    passes = plan(s, tracking(HIRO, KANJI), CAM, load_profile("droid"), SIZE)
    targets = [p.target for p in passes]
    first_screen = targets.index(PassTarget.SCREEN)
    assert PassTarget.FBO not in targets[first_screen:]
    assert pass_names(passes)[first_screen] == "background"
    assert pass_names(passes) == [
        "ssbb[hiro]",
        "cube_map[hiro]",
        "ssbb[kanji]",
        "cube_map[kanji]",
        "refraction_back[b]",
        "refraction_depth[b]",
        "background",
        "reflection[a]",
        "diffuse[c]",
        "refraction[b]",
    ]


def test_on_an_immediate_mode_gpu_fbo_passes_follow_the_background():
    s = _scene(("a", "reflection", "hiro", 0))
    assert load_profile("xoom").tiler is False
    assert _names(s, tracking(HIRO), "xoom")[0] == "background"


def test_every_pass_input_is_produced_before_it_is_read():
    s = _scene(("a", "reflection", "hiro", -20), ("b", "refraction", "hiro", 20))
    for device in ("droid", "xoom", "desktop"):
        made = {"camera", "tracking"}
        for p in plan(s, tracking(HIRO), CAM, load_profile(device), SIZE):
            missing = set(p.inputs) - made - {"screen"}
            assert not missing, (device, p.name, missing)
            made |= set(p.outputs)


def test_material_table_covers_every_material_kind():
    assert set(PASSES_FOR_MATERIAL) == set(MaterialKind)
    assert set(DEPTH_PASSES) == {DepthMode.TEXTURE, DepthMode.PACKED}


def test_shadows_follow_the_background_and_precede_every_object():
    s = _scene(
        ("a", "reflection", "hiro", -20), ("b", "diffuse", "hiro", 20), render={"shadows": True}
    )
    for device in ("xoom", "droid"):
        names = _names(s, tracking(HIRO), device)
        bg, sa, sb = (names.index(n) for n in ("background", "shadow[a]", "shadow[b]"))
        first_object = min(names.index("reflection[a]"), names.index("diffuse[b]"))
        assert bg < sa < sb < first_object, (device, names)


def test_no_shadows_unless_asked():
    names = _names(_scene(("a", "diffuse", "hiro", 0)), tracking(HIRO))
    assert not [n for n in names if n.startswith("shadow")]


def test_an_object_beyond_the_far_plane_gets_nothing():
    far = ("hiro", *facing_pose(20000.0))  # 20 m away; the far plane is at 5 m
    assert _names(_scene(("a", "reflection", "hiro", 0)), tracking(far)) == ["background"]
