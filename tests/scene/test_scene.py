from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from andar_py.errors import SceneError
from andar_py.scene import (
    DepthMode,
    MaterialKind,
    RefractionMaterial,
    Scene,
    SsbbMode,
    ThicknessMode,
)
from andar_py.scene.bundled import BUNDLED_SCENES, bundled_scene

SPHERE = {"primitive": "sphere", "radius": 20}


def _obj(**kw):
    d = {"name": "a", "mesh": SPHERE, "material": {"type": "diffuse"}}
    d.update(kw)
    return d


def test_empty_scene_is_valid():
    s = Scene.from_dict({"objects": []})
    assert s.objects == () and "hiro" in s.markers
    assert Scene.from_dict({}).objects == ()


def test_full_scene_round_trip_of_every_key(tmp_path: Path):
    (tmp_path / "tri.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    (tmp_path / "k.patt").write_bytes(b"")
    yaml_text = """
markers:
  kanji: {pattern: k.patt, size_mm: 60}
render:
  cube_face: 128
  ssbb: exact
  ssbb_scale: 1.3
  projective: false
  front_triangles: 8
  depth: packed
  thickness: blend
objects:
  - name: glass
    marker: kanji
    mesh: tri.obj
    transform: {translate: [1, 2, 3], rotate: [0, 0, 90], scale: 2}
    material: {type: refraction, eta: 1.33, fresnel: true, tint: "#ff8000"}
  - name: mirror
    mesh: {primitive: plane, width: 10, height: 20}
    material: {type: reflection, fresnel: true, f0: 0.5}
"""
    p = tmp_path / "scene.yaml"
    p.write_text(yaml_text)
    s = Scene.load(p)
    o = s.options
    assert (o.cube_face, o.ssbb, o.ssbb_scale, o.projective, o.front_triangles) == (
        128,
        SsbbMode.EXACT,
        1.3,
        False,
        8,
    )
    assert o.depth is DepthMode.PACKED and o.thickness is ThicknessMode.BLEND
    glass, mirror = s.objects
    assert glass.marker == "kanji" and s.markers["kanji"].size_mm == 60.0
    assert isinstance(glass.material, RefractionMaterial) and glass.material.eta == 1.33
    assert glass.material.tint == pytest.approx((1.0, 128 / 255, 0.0))
    # rotate z by 90 then scale 2: x axis → 2 * y
    assert np.allclose(glass.transform[:3, 0], (0, 2, 0), atol=1e-12)
    assert np.allclose(glass.transform[:3, 3], (1, 2, 3))
    assert mirror.marker == "hiro" and mirror.kind is MaterialKind.REFLECTION


def test_refractive_defaults_follow_the_paper():
    s = Scene.from_dict({"objects": [_obj(material={"type": "refraction"})]})
    m = s.objects[0].material
    assert m.eta == 1.2 and m.reflectance == pytest.approx((0.2 / 2.2) ** 2)


@pytest.mark.parametrize(
    ("d", "match"),
    [
        ({"objects": [_obj(colour=1)]}, r"objects\[0\]\.colour: unknown key 'colour'"),
        ({"render": {"depth": "maybe"}}, r"render\.depth: expected one of"),
        ({"render": {"cube_face": 100}}, r"render\.cube_face: expected a power of two"),
        ({"render": {"front_triangles": 6}}, r"render\.front_triangles: expected a multiple of 4"),
        ({"render": {"projective": "yes"}}, r"render\.projective: expected true or false"),
        ({"objects": [_obj(material={"type": "glass"})]}, r"objects\[0\]\.material\.type"),
        (
            {"objects": [_obj(material={"type": "refraction", "eta": "x"})]},
            r"objects\[0\]\.material\.eta: expected a finite number, got str 'x'",
        ),
        (
            {"objects": [_obj(material={"type": "refraction", "eta": 0})]},
            r"objects\[0\]\.material\.eta: expected a number > 0",
        ),
        ({"objects": [_obj(material={})]}, r"objects\[0\]\.material\.type: missing required"),
        (
            {"objects": [_obj(material={"type": "reflective"})]},
            r"material\.type: material type 'reflective' is now called 'reflection'",
        ),
        (
            {"objects": [_obj(material={"type": "refractive"})]},
            r"material\.type: material type 'refractive' is now called 'refraction'",
        ),
        ({"objects": [_obj(marker="kanji")]}, r"objects\[0\]\.marker: unknown marker 'kanji'"),
        ({"objects": [_obj(mesh="nope.obj")]}, r"objects\[0\]\.mesh\.obj: OBJ file .* not found"),
        (
            {"objects": [_obj(mesh={"primitive": "cone"})]},
            r"objects\[0\]\.mesh\.primitive: unknown primitive 'cone'",
        ),
        (
            {"objects": [_obj(mesh={"primitive": "sphere", "radius": -1})]},
            r"objects\[0\]\.mesh\.radius: expected a number >= 0",
        ),
        ({"objects": [_obj(), _obj()]}, r"objects\[1\]\.name: duplicate object name 'a'"),
        ({"objects": [_obj(transform={"scale": 0})]}, r"objects\[0\]\.transform\.scale"),
        (
            {"objects": [_obj(transform={"translate": [1, 2]})]},
            r"objects\[0\]\.transform\.translate: expected a list of 3",
        ),
        ({"objects": {"a": 1}}, r"objects: expected a list"),
        ({"markers": {"k": {"pattern": "missing.patt"}}}, r"markers\.k\.pattern: pattern file"),
        (
            {
                "objects": [
                    _obj(
                        mesh={"primitive": "cube"}, material={"type": "diffuse", "color": [2, 0, 0]}
                    )
                ]
            },
            r"material\.color: expected \[r, g, b\]",
        ),
        ([1, 2], r"<top>: expected a mapping"),
    ],
)
def test_scene_errors_name_the_key_path(d, match):
    with pytest.raises(SceneError, match=match):
        Scene.from_dict(d)


def test_scene_file_errors_name_the_file(tmp_path: Path):
    p = tmp_path / "bad.yaml"
    p.write_text("objects: [\n")
    with pytest.raises(SceneError, match=r"bad\.yaml:\d+: invalid YAML"):
        Scene.load(p)
    with pytest.raises(SceneError, match="cannot read scene file"):
        Scene.load(tmp_path / "missing.yaml")
    p.write_text("objects:\n  - {mesh: {primitive: cube}, material: {type: diffuse}, x: 1}\n")
    with pytest.raises(SceneError, match=r"bad\.yaml: objects\[0\]\.x: unknown key"):
        Scene.load(p)


def test_obj_errors_surface_as_scene_errors_with_the_key(tmp_path: Path):
    (tmp_path / "broken.obj").write_text("v 0 0\n")
    with pytest.raises(SceneError, match=r"objects\[0\]\.mesh: .*broken\.obj:1"):
        Scene.from_dict({"objects": [_obj(mesh="broken.obj")]}, base_dir=tmp_path)


def test_with_options_replaces_only_what_is_named():
    s = Scene.from_dict({"render": {"cube_face": 64}}).with_options(depth=DepthMode.TEXTURE)
    assert s.options.cube_face == 64 and s.options.depth is DepthMode.TEXTURE
    with pytest.raises(SceneError, match=r"render\.bogus: unknown render option"):
        s.with_options(bogus=1)


def test_with_options_checks_values_as_the_scene_file_does():
    s = Scene.from_dict({})
    assert s.with_options(depth="packed").options.depth is DepthMode.PACKED
    with pytest.raises(SceneError, match=r"<dict>: render\.depth: expected one of .* got 'glass'"):
        s.with_options(depth="glass")
    with pytest.raises(SceneError, match=r"render\.cube_face: expected a power of two, got 100"):
        s.with_options(cube_face=100)
    with pytest.raises(SceneError, match=r"render\.ssbb: expected one of .* got 'exactly'"):
        s.with_options(ssbb="exactly")


@pytest.mark.parametrize("name", sorted(BUNDLED_SCENES))
def test_bundled_scenes_load(name):
    s = bundled_scene(name)
    assert s.objects and all(o.marker == "hiro" for o in s.objects)
