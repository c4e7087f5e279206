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


# ------------------------------------------------------------------ error fields and bounds


def test_scene_file_errors_fill_path_key_and_value(tmp_path: Path):
    p = tmp_path / "s.yaml"
    p.write_text(
        "objects:\n"
        "  - {name: a, mesh: {primitive: cube}, material: {type: diffuse}}\n"
        "  - {name: b, mesh: {primitive: cube}, material: {type: refraction, eta: glass}}\n"
    )
    with pytest.raises(SceneError, match=r"s\.yaml: objects\[1\]\.material\.eta: expected") as info:
        Scene.load(p)
    err = info.value
    assert (err.path, err.key, err.value) == (str(p), "objects[1].material.eta", "glass")
    assert err.fields() == {"path": str(p), "key": "objects[1].material.eta", "value": "'glass'"}


def test_scene_dict_errors_have_a_key_and_no_path():
    with pytest.raises(SceneError, match=r"objects\[0\]\.marker: unknown marker") as info:
        Scene.from_dict({"objects": [_obj(marker="kanji")]})
    assert (info.value.path, info.value.key, info.value.value) == (
        None,
        "objects[0].marker",
        "kanji",
    )


def test_scene_messages_quote_numpy_values_as_plain_numbers():
    d = {"objects": [_obj(material={"type": "refraction", "eta": np.float64(-700.0)})]}
    with pytest.raises(SceneError, match=r"eta: expected a number > 0\.0, got -700\.0$") as info:
        Scene.from_dict(d)
    assert "np." not in str(info.value)


def test_an_alias_graph_under_the_expansion_limit_gives_a_short_error_quickly(tmp_path: Path):
    # 7 levels of 4 aliases: ~29,000 values once expanded (under MAX_STRUCTURE_VALUES), 21,845 of
    # them where a mapping is expected: the message quotes a bounded prefix, not the expansion.
    lines = ["a0: &a0 [1, 2, 3, 4]"]
    lines += [f"a{i}: &a{i} [*a{i - 1}, *a{i - 1}, *a{i - 1}, *a{i - 1}]" for i in range(1, 7)]
    p = tmp_path / "bomb.yaml"
    p.write_text("x:\n" + "".join(f"  {line}\n" for line in lines) + "objects: [*a6]\n")
    with pytest.raises(SceneError, match=r"bomb\.yaml: objects\[0\]: expected a mapping") as info:
        Scene.load(p)
    assert len(str(info.value)) < 300 and len(info.value.fields()["value"]) <= 160


@pytest.mark.parametrize(
    ("transform", "key", "match"),
    [
        (
            {"scale": 1e308},
            "scale",
            r"\|scale\| in \[1e-06, 1e\+06\] .*got \[1e\+308, 1e\+308, 1e\+308\]",
        ),
        ({"scale": [1, 1, -1e-7]}, "scale", r"\|scale\| in \[1e-06, 1e\+06\]"),
        ({"scale": [1, 0, 1]}, "scale", r"scale must not be zero"),
        ({"translate": [0, 0, 1e308]}, "translate", r"<= 1e\+06 mm .*MAX_TRANSLATION_MM.*1e\+308"),
        ({"rotate": [0, -1e308, 0]}, "rotate", r"<= 360 degrees .*MAX_ROTATION_DEG"),
        (
            {"scale": 1e6, "translate": [0, 0, 30]},
            None,
            r"places the mesh 2e\+07 mm .*MAX_COORDINATE",
        ),
    ],
)
def test_absurd_transforms_are_refused_naming_the_key(transform, key, match):
    d = {"objects": [_obj(transform=transform)]}
    with pytest.raises(SceneError, match=match) as info:
        Scene.from_dict(d)
    expected = "objects[0].transform" + (f".{key}" if key else "")
    assert info.value.key == expected


def test_transforms_inside_the_ranges_are_accepted_without_warnings():
    import warnings

    d = {"objects": [_obj(transform={"scale": [1e-6, 2.0, -3.0], "rotate": [360, -360, 90]})]}
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        m = Scene.from_dict(d).objects[0].transform
    assert np.all(np.isfinite(m)) and m[3, 3] == 1.0


def test_a_refractive_mesh_past_its_limit_is_refused_when_the_scene_is_read(monkeypatch):
    from andar_py import limits
    from andar_py.scene import thickness

    monkeypatch.setattr(thickness.TriangleBvh, "build", None)  # no ray is cast to find out
    big = {"primitive": "sphere", "radius": 30, "segments": 1024, "rings": 512}
    d = {"objects": [_obj(mesh=big, material={"type": "refraction"})]}
    with pytest.raises(
        SceneError,
        match=r"objects\[0\]\.mesh: 1046528 triangles: a refraction mesh may have at "
        r"most 500000 \(andar_py\.limits\.MAX_REFRACTION_TRIANGLES\)",
    ) as info:
        Scene.from_dict(d)
    assert info.value.value == 1046528
    monkeypatch.setattr(limits, "MAX_DIFFUSE_TRIANGLES", 100)
    with pytest.raises(SceneError, match=r"a diffuse mesh may have at most 100 .*MAX_DIFFUSE"):
        Scene.from_dict({"objects": [_obj()]})


def test_identical_primitives_in_a_scene_share_one_mesh_and_one_thickness():
    objs = [
        _obj(name=f"ball{i}", material={"type": "refraction"}, transform={"translate": [i, 0, 0]})
        for i in range(500)
    ]
    objs.append(_obj(name="other", mesh={"primitive": "sphere", "radius": 21}))
    scene = Scene.from_dict({"objects": objs})
    meshes = {id(o.mesh) for o in scene.objects}
    assert len(meshes) == 2
    first = scene.objects[0].mesh.thickness_n()
    assert all(o.mesh.thickness_n() is first for o in scene.objects[:500])


@pytest.mark.parametrize("bad", [None, 5, ["s.yaml"]])
def test_scene_load_refuses_what_is_not_a_path(bad):
    from andar_py.errors import ConfigError

    with pytest.raises(ConfigError, match="scene file must be a path"):
        Scene.load(bad)


def test_a_400_byte_alias_bomb_scene_is_refused_at_once_in_one_short_line(tmp_path: Path):
    import time

    lines = ["l0: &l0 [x, x, x, x, x, x, x, x, x]"]
    lines += [f"l{i}: &l{i} [{', '.join([f'*l{i - 1}'] * 9)}]" for i in range(1, 9)]
    text = "defs:\n" + "".join(f"  {line}\n" for line in lines) + "objects: [*l8]\n"
    assert len(text) < 600  # 9**9 = 387 million values once expanded
    p = tmp_path / "bomb.yaml"
    p.write_text(text)
    start = time.perf_counter()
    with pytest.raises(SceneError, match=r"bomb\.yaml: holds more than 200000 values") as info:
        Scene.load(p)
    assert time.perf_counter() - start < 5.0
    assert "\n" not in str(info.value) and len(str(info.value)) < 400


@pytest.mark.parametrize(
    ("obj", "key"),
    [
        ({"mesh": {"primitive": "sphere", "radius": 10**400}}, "objects[0].mesh.radius"),
        ({"material": {"type": "refraction", "eta": 10**400}}, "objects[0].material.eta"),
        ({"transform": {"scale": 10**400}}, "objects[0].transform.scale"),
        ({"transform": {"translate": [0, -(10**400), 0]}}, "objects[0].transform.translate"),
    ],
    ids=["radius", "eta", "scale", "translate"],
)
def test_an_integer_too_large_for_a_float_is_a_scene_error_naming_the_key(obj, key):
    # YAML reads a long run of digits as a Python int that no float holds
    expected = r"expected a (finite number|list of 3 finite numbers)"
    with pytest.raises(SceneError, match=expected) as err:
        Scene.from_dict({"objects": [_obj(**obj)]})
    assert err.value.key == key


def test_a_scene_file_with_a_400_digit_size_is_refused_with_its_key(tmp_path: Path):
    p = tmp_path / "big.yaml"
    p.write_text(
        "objects:\n  - {mesh: {primitive: sphere, radius: 1" + "0" * 400 + "},"
        " material: {type: diffuse}}\n"
    )
    with pytest.raises(SceneError, match=r"big\.yaml: objects\[0\]\.mesh\.radius: expected a fin"):
        Scene.load(p)
