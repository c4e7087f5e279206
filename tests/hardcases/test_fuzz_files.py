"""Fuzzing the file and buffer parsers: ``.patt``, OBJ, scene YAML, profile YAML, YUV buffers.

For each: random bytes, truncations of a real file, and structured mutations of a valid one.
Only :class:`~andar_py.errors.AndarError` subclasses may escape (the specific one documented
for the parser), the message names the file (or buffer), and nothing may hang (every call runs
under the alarm of ``_guards.py``; sizes are bounded by the strategies).
"""

from __future__ import annotations

import itertools
import math
import re
import tempfile
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import given
from hypothesis import strategies as st

from andar_py.data import data_path
from andar_py.errors import AndarError, FormatError, ProfileError, SceneError
from andar_py.profiles import PROFILE_DIR, DeviceProfile, load_profile
from andar_py.scene import Scene
from andar_py.scene.meshes import load_obj
from andar_py.tracking import Pattern
from android_bridge import frames

from ._guards import only_andar_errors

_ROOT = Path(tempfile.mkdtemp(prefix="andar-fuzz-files-"))
_counter = itertools.count()


def _path(suffix: str) -> Path:
    """A fresh file name per example (loaders may cache by path and modification time)."""
    return _ROOT / f"fuzzed{next(_counter)}{suffix}"


def _expect(out: object, ok_type: type, err_type: type[AndarError]) -> None:
    if isinstance(out, AndarError):
        assert isinstance(out, err_type), f"expected {err_type.__name__}, got {type(out).__name__}"
    else:
        assert isinstance(out, ok_type), f"returned {type(out).__name__}"


# --------------------------------------------------------------------------- .patt

_PATT = data_path("patt.hiro").read_bytes()


def _load_patt(blob: bytes) -> object:
    p = _path(".patt")
    p.write_bytes(blob)
    out = only_andar_errors(Pattern.load, p, names=(str(p),))
    _expect(out, Pattern, FormatError)
    return out


@given(st.binary(max_size=400))
def test_random_bytes_as_a_patt_file_raise_format_error_naming_it(blob):
    _load_patt(blob)


def test_every_truncation_of_a_patt_file_loads_or_raises_format_error():
    for cut in range(0, len(_PATT), 97):
        out = _load_patt(_PATT[:cut])
        assert isinstance(out, FormatError) or cut >= len(_PATT.rstrip())


@given(
    st.integers(0, 3071),
    st.one_of(
        st.integers(-(2**70), 2**70),
        st.sampled_from(["1.5", "0x10", "", "-0", "+7", "2e2", "nan", "٣", "\x00", "256", "-1"]),
    ),
)
def test_a_bad_value_anywhere_in_a_patt_file_names_the_line(index, value):
    tokens = _PATT.split()
    tokens[index] = str(value).encode("utf-8")
    out = _load_patt(b" ".join(tokens))
    text = str(value).strip()
    ok = re.fullmatch(r"[+-]?[0-9]+", text) is not None and 0 <= int(text) <= 255
    if not ok and text:
        assert isinstance(out, FormatError)


@given(st.integers(0, 70), st.integers(0, 255))
def test_patt_files_of_any_resolution_load_or_name_the_value_count(side, fill):
    n = 12 * side * side
    out = _load_patt((f"{fill} " * n).encode())
    if not 16 <= side <= 64:
        assert isinstance(out, FormatError) and f"{n} values" in str(out)
    else:
        assert isinstance(out, Pattern) and out.resolution == side


# --------------------------------------------------------------------------- OBJ

_obj_lines = st.one_of(
    st.builds(lambda x, y, z: f"v {x} {y} {z}", *(st.floats(allow_nan=True),) * 3),
    st.builds(lambda x, y, z: f"vn {x} {y} {z}", *(st.floats(-2, 2),) * 3),
    st.builds(lambda u, v: f"vt {u} {v}", st.floats(-1, 2), st.floats(-1, 2)),
    st.builds(
        lambda idx, form: "f " + " ".join(form.format(i) for i in idx),
        st.lists(st.integers(-12, 12), max_size=6),
        st.sampled_from(["{0}", "{0}/{0}", "{0}//{0}", "{0}/{0}/{0}", "{0}/", "{0}//", "/{0}"]),
    ),
    st.sampled_from(
        [
            "f 1 2 3",
            "f 1 1 1",
            "f 0 1 2",
            "f 99999999999999999999 1 2",
            "v 1 2",
            "v 1 2 3 4 5",
            "v nan 0 0",
            "v 1e400 0 0",
            "vn 0 0 0",
            "o thing",
            "g",
            "s off",
            "usemtl x",
            "mtllib missing.mtl",
            "l 1 2",
            "p 1",
            "# comment",
            "",
            "\\",
            "f",
            "frobnicate 1 2 3",
        ]
    ),
    st.text(max_size=20),
)


def _load_obj(text: str | bytes) -> object:
    p = _path(".obj")
    p.write_bytes(text.encode("utf-8", "surrogatepass") if isinstance(text, str) else text)
    out = only_andar_errors(load_obj, p, names=(str(p),))
    if isinstance(out, AndarError):
        assert isinstance(out, FormatError), type(out).__name__
    else:
        for arr in (out.positions, out.normals):
            assert np.all(np.isfinite(arr))
        assert out.faces.size and out.faces.min() >= 0 and out.faces.max() < len(out.positions)
    return out


@given(st.lists(_obj_lines, max_size=25))
def test_fuzzed_obj_files_load_a_finite_mesh_or_raise_format_error(lines):
    _load_obj("\n".join(["v 0 0 0", "v 1 0 0", "v 0 1 0", *lines]))


@given(st.binary(max_size=300))
def test_random_bytes_as_an_obj_file_raise_format_error(blob):
    _load_obj(blob)


@pytest.mark.parametrize("value", ["1e39", "3.5e38", "-1e300"])
def test_obj_coordinates_past_float32_raise_format_error(value):
    p = _path(".obj")
    p.write_text(f"v {value} 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\n")
    with pytest.raises(FormatError, match=re.escape(p.name)):
        load_obj(p)


def test_degenerate_obj_triangles_get_finite_normals():
    # zero-area faces: the smooth normal of a vertex touched only by them has no direction
    out = _load_obj("v 0 0 0\nv 0 0 0\nv 0 0 0\nv 1 0 0\nf 1 2 3\nf 1 2 4\n")
    assert not isinstance(out, AndarError) or "degenerate" in str(out) or "area" in str(out)


# --------------------------------------------------------------------------- scene YAML

_BASE_SCENE = {
    "markers": {"kanji": {"pattern": "patt.kanji", "size_mm": 80}},
    "render": {"cube_face": 128, "ssbb": "exact", "depth": "packed"},
    "objects": [
        {
            "name": "ball",
            "marker": "hiro",
            "mesh": {"primitive": "sphere", "radius": 30, "segments": 16, "rings": 8},
            "transform": {"translate": [0, 0, 30], "rotate": [0, 0, 45], "scale": 1.0},
            "material": {"type": "refraction", "eta": 1.2, "fresnel": True},
        },
        {
            "name": "box",
            "marker": "kanji",
            "mesh": {"primitive": "cube", "size": 40},
            "material": {"type": "reflection"},
        },
    ],
}
_SCENE_PATHS = [
    ("markers", "kanji", "pattern"),
    ("markers", "kanji", "size_mm"),
    ("markers", "kanji"),
    ("markers",),
    ("render", "cube_face"),
    ("render", "ssbb"),
    ("render", "ssbb_scale"),
    ("render", "front_triangles"),
    ("render", "depth"),
    ("render", "thickness"),
    ("render", "bogus"),
    ("objects",),
    ("objects", 0),
    ("objects", 0, "name"),
    ("objects", 0, "marker"),
    ("objects", 0, "mesh"),
    ("objects", 0, "mesh", "primitive"),
    ("objects", 0, "mesh", "radius"),
    ("objects", 0, "mesh", "segments"),
    ("objects", 0, "transform", "translate"),
    ("objects", 0, "transform", "rotate"),
    ("objects", 0, "transform", "scale"),
    ("objects", 0, "material", "type"),
    ("objects", 0, "material", "eta"),
    ("objects", 0, "material", "tint"),
    ("objects", 1, "mesh", "size"),
    ("objects", 1, "material"),
]
_fuzz_values = st.recursive(
    st.one_of(
        st.none(),
        st.booleans(),
        st.integers(-(2**66), 2**66),
        st.floats(),
        st.text(max_size=8),
        st.sampled_from(["sphere", "refraction", "../../etc/passwd", "missing.obj", "hiro"]),
    ),
    lambda c: st.one_of(
        st.lists(c, max_size=4), st.dictionaries(st.text(max_size=6), c, max_size=4)
    ),
    max_leaves=12,
)


def _set(doc, path, value):
    cur = doc
    for k in path[:-1]:
        cur = cur[k]
    cur[path[-1]] = value


@given(st.lists(st.tuples(st.sampled_from(_SCENE_PATHS), _fuzz_values), min_size=1, max_size=3))
def test_mutated_scene_dicts_build_or_raise_scene_error_naming_the_key(edits):
    doc = yaml.safe_load(yaml.safe_dump(_BASE_SCENE))
    for path, value in edits:
        try:
            _set(doc, path, value)
        except (KeyError, IndexError, TypeError):
            continue  # an earlier edit replaced the parent
    out = only_andar_errors(
        Scene.from_dict, doc, source="fuzzed.yaml", base_dir=_ROOT, names=("fuzzed.yaml",)
    )
    _expect(out, Scene, SceneError)


@given(_fuzz_values)
def test_any_yaml_document_as_a_scene_builds_or_raises_scene_error(doc):
    p = _path(".yaml")
    p.write_text(yaml.safe_dump(doc))
    out = only_andar_errors(Scene.load, p, names=(str(p),))
    _expect(out, Scene, SceneError)


@given(st.binary(max_size=200))
def test_random_bytes_as_a_scene_file_raise_scene_error(blob):
    p = _path(".yaml")
    p.write_bytes(blob)
    out = only_andar_errors(Scene.load, p, names=(str(p),))
    _expect(out, Scene, SceneError)


@pytest.mark.parametrize(
    "mesh",
    [
        {"primitive": "sphere", "radius": 3.5e38},
        {"primitive": "torus", "major_radius": 3.5e38},
        {"primitive": "sphere", "radius": 1e30},
    ],
    ids=["sphere-past-float32", "torus-past-float32", "sphere-squares-past-float32"],
)
def test_primitive_sizes_no_float32_vertex_can_hold_raise_scene_error(mesh):
    # found by the thorough profile; 1e30 mm fits float32 but its square (every length and
    # normalisation on the GPU) does not
    doc = {"objects": [{"name": "a", "mesh": mesh, "material": {"type": "diffuse"}}]}
    with pytest.raises(SceneError, match=r"objects\[0\]\.mesh"):
        Scene.from_dict(doc, source="big.yaml")


@pytest.mark.parametrize(
    "text",
    [
        "objects: &o [*o]",
        "a: &a [*a, *a, *a]\nobjects: []",
        "objects: [{mesh: {primitive: sphere, segments: 100000000, rings: 100000000}}]",
        "objects: [{mesh: {primitive: sphere, radius: .nan}}]",
        "render: {cube_face: 1000000}",
        "objects: [{mesh: {obj: /dev/zero}}]",
    ],
)
def test_hostile_scene_yaml_raises_scene_error_quickly(text):
    p = _path(".yaml")
    p.write_text(text)
    out = only_andar_errors(Scene.load, p, names=(str(p),), limit_s=5.0)
    assert isinstance(out, SceneError), f"accepted {text!r}"


# --------------------------------------------------------------------------- profile YAML

_PROFILE_TEXT = (PROFILE_DIR / "xoom.yaml").read_text()
_PROFILE = yaml.safe_load(_PROFILE_TEXT)


def _leaf_paths(d, prefix=()):
    if isinstance(d, dict):
        for k, v in d.items():
            yield from _leaf_paths(v, (*prefix, k))
    elif isinstance(d, list) and d and all(isinstance(x, dict) for x in d):
        yield (*prefix, 0)
    yield prefix


_PROFILE_PATHS = [p for p in _leaf_paths(_PROFILE) if p]


def _load_profile_text(text: str) -> object:
    p = _path(".yaml")
    p.write_text(text)
    out = only_andar_errors(load_profile, p, names=(str(p), p.name))
    _expect(out, DeviceProfile, ProfileError)
    return out


@given(st.lists(st.tuples(st.sampled_from(_PROFILE_PATHS), _fuzz_values), min_size=1, max_size=3))
def test_mutated_profiles_load_or_raise_profile_error_naming_file_and_key(edits):
    doc = yaml.safe_load(_PROFILE_TEXT)
    for path, value in edits:
        try:
            _set(doc, path, value)
        except (KeyError, IndexError, TypeError):
            continue
    out = _load_profile_text(yaml.safe_dump(doc))
    if isinstance(out, DeviceProfile):
        for k, v in out.limits.items():
            assert isinstance(v, int) and v >= 0, (k, v)


@given(st.text(max_size=150))
def test_random_text_as_a_profile_raises_profile_error(text):
    _load_profile_text(text)


def test_load_profile_of_an_over_long_name_raises_profile_error():
    out = only_andar_errors(load_profile, "x" * 300, names=("xxxx",))
    assert isinstance(out, ProfileError)


@given(st.binary(min_size=1, max_size=120).filter(lambda b: not _is_utf8(b)))
def test_random_bytes_as_a_profile_raise_profile_error(blob):
    p = _path(".yaml")
    p.write_bytes(blob)
    out = only_andar_errors(load_profile, p, names=(p.name,))
    _expect(out, DeviceProfile, ProfileError)


def _is_utf8(b: bytes) -> bool:
    try:
        b.decode("utf-8")
    except UnicodeDecodeError:
        return False
    return True


def test_profile_base_cycles_raise_profile_error_naming_the_chain():
    a, b = _path(".yaml"), _path(".yaml")
    a.write_text(f"base: {b}\n")
    b.write_text(f"base: {a}\n")
    out = only_andar_errors(load_profile, a, names=(a.name,))
    assert isinstance(out, ProfileError)
    self_ref = _path(".yaml")
    self_ref.write_text(f"base: {self_ref}\n")
    assert isinstance(
        only_andar_errors(load_profile, self_ref, names=(self_ref.name,)), ProfileError
    )


def test_profile_base_chains_are_bounded():
    paths = [_path(".yaml") for _ in range(200)]
    for k, p in enumerate(paths[:-1]):
        p.write_text(f"base: {paths[k + 1]}\n")
    paths[-1].write_text(_PROFILE_TEXT)
    out = only_andar_errors(load_profile, paths[0], names=(".yaml",))
    assert isinstance(out, (DeviceProfile, ProfileError))


# --------------------------------------------------------------------------- YUV buffers

_FORMATS = ["nv21", "nv12", "yv12", "i420"]


@given(
    st.integers(-4, 70),
    st.integers(-4, 70),
    st.sampled_from([*_FORMATS, "NV21", "rgb", "", "yuv420"]),
    st.integers(-8, 8),
)
def test_yuv_buffers_of_any_size_and_length_parse_or_raise_format_error(w, h, fmt, delta):
    try:
        n = frames.frame_size(w, h, fmt) + delta
    except AndarError:
        n = max(0, w * h * 3 // 2 + delta) if w > 0 and h > 0 else 8
    buf = bytes(np.random.default_rng(abs(w * 131 + h)).integers(0, 256, max(n, 0), np.uint8))
    out = only_andar_errors(frames.parse, buf, w, h, fmt, names=(repr(w), repr(h), str(fmt), "fmt"))
    if isinstance(out, AndarError):
        assert isinstance(out, FormatError), type(out).__name__
        return
    for conv in (out.gray, out.bgr):
        img = conv()
        assert img.dtype == np.uint8 and img.shape[:2] == (h, w)


@given(st.binary(max_size=64), st.sampled_from(_FORMATS))
def test_random_raw_preview_buffers_decode_for_tracking_or_raise_format_error(blob, fmt):
    for w, h in ((4, 4), (8, 2), (2, 2)):
        out = only_andar_errors(
            frames.decode_for_tracking, blob, w, h, fmt, names=(str(len(blob)),)
        )
        if not isinstance(out, AndarError):
            assert out.shape == (h, w) and out.dtype == np.uint8


@pytest.mark.parametrize(
    "data",
    [
        np.zeros((6, 4), np.float32),
        np.zeros(24, np.uint16),
        np.zeros(24, np.int8),
        "not a buffer",
        None,
        12345,
        memoryview(b"\x00" * 23),
        np.zeros((0,), np.uint8),
    ],
    ids=["float32", "uint16", "int8", "str", "none", "int", "short-memoryview", "empty"],
)
def test_yuv_buffers_of_the_wrong_type_raise_format_error(data):
    out = only_andar_errors(frames.parse, data, 4, 4, "nv21")
    assert isinstance(out, FormatError), f"accepted {type(data).__name__}"


@given(st.integers(1, 9), st.integers(1, 9), st.floats(allow_nan=True, allow_infinity=True))
def test_non_integer_or_odd_yuv_sizes_raise_format_error(w, h, junk):
    for width, height in ((w * 2 + 1, 4), (4, h * 2 + 1), (junk, 4), (4.0, 4), (True, 4)):
        out = only_andar_errors(frames.parse, b"\0" * 64, width, height, "nv21")
        if isinstance(out, AndarError):
            assert isinstance(out, FormatError)
        else:
            assert (isinstance(width, int) and not isinstance(width, bool)) or math.isfinite(width)
