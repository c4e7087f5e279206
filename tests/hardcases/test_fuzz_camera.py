"""Fuzzing the camera-file parsers: ``camera_para.dat`` v1–v5, OpenCV-style YAML and JSON.

Only :class:`~andar_py.errors.AndarError` subclasses may escape, their message names the file,
and no input may take longer than the guard's limit (see ``_guards.py``). A file that does
parse must give a camera whose every number is finite.
"""

from __future__ import annotations

import json
import math
import struct
import tempfile
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import given
from hypothesis import strategies as st

from andar_py.camera import DAT_SIZES, CameraParams
from andar_py.data import data_path
from andar_py.errors import AndarError, FormatError

from ._guards import only_andar_errors

SOURCE = "fuzzed_camera.dat"
_TMP = Path(tempfile.mkdtemp(prefix="andar-fuzz-camera-"))


def _assert_finite_camera(cam: CameraParams) -> None:
    assert np.all(np.isfinite(cam.K)) and np.all(np.isfinite(cam.dist))
    assert all(math.isfinite(v) for v in cam.factors)
    assert 2 <= cam.width and 2 <= cam.height


def _parse_dat(data: bytes) -> object:
    out = only_andar_errors(CameraParams.from_dat_bytes, data, source=SOURCE, names=(SOURCE,))
    if isinstance(out, CameraParams):
        _assert_finite_camera(out)
    else:
        assert isinstance(out, FormatError), f"expected FormatError, got {type(out).__name__}"
    return out


def _valid_dat(version: int) -> bytes:
    """A plausible 640x480 file of ``version`` (big-endian, as ARToolKit writes it)."""
    mat = [700.0, 0.0, 319.5, 0.0, 0.0, 700.0, 239.5, 0.0, 0.0, 0.0, 1.0, 0.0]
    factors = {
        1: [318.5, 263.5, 26.2, 1.0127],
        2: [318.5, 263.5, 1.0127, 26.2, 0.5],
        3: [318.5, 263.5, 1.0127, 1.001, 26.2, 0.5],
        4: [-0.1, 0.05, 0.001, -0.002, 700.0, 700.0, 319.5, 239.5, 1.0],
        # k1, k2, p1, p2, k3..k6, s1..s4, fx, fy, cx, cy, s
        5: [
            -0.1,
            0.05,
            0.001,
            -0.002,
            0.01,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            700.0,
            700.0,
            319.5,
            239.5,
            1.0,
        ],
    }[version]
    data = struct.pack(">ii12d", 640, 480, *mat) + struct.pack(f">{len(factors)}d", *factors)
    assert len(data) == DAT_SIZES[version][0]
    return data


@pytest.mark.parametrize("version", sorted(DAT_SIZES))
def test_valid_dat_of_every_version_parses_to_a_finite_camera(version):
    cam = CameraParams.from_dat_bytes(_valid_dat(version), source=SOURCE)
    _assert_finite_camera(cam)
    assert cam.model.artoolkit_version == version


@pytest.mark.parametrize("version", sorted(DAT_SIZES))
@given(data=st.data())
def test_random_bytes_of_each_dat_length_parse_or_raise_format_error(version, data):
    n = DAT_SIZES[version][0]
    _parse_dat(data.draw(st.binary(min_size=n, max_size=n)))


@given(st.binary(max_size=300))
def test_random_bytes_of_any_length_parse_or_raise_format_error(blob):
    out = _parse_dat(blob)
    if len(blob) not in {size for size, _ in DAT_SIZES.values()}:
        assert isinstance(out, FormatError)
        assert f"{len(blob)} bytes" in str(out)


@pytest.mark.parametrize("version", sorted(DAT_SIZES))
def test_every_truncation_of_a_dat_file_parses_or_names_the_file(version):
    full = _valid_dat(version)
    for cut in range(len(full)):
        out = _parse_dat(full[:cut])
        if cut not in {size for size, _ in DAT_SIZES.values()}:
            assert isinstance(out, FormatError)


@pytest.mark.parametrize(
    "name",
    ["andar/camera_para.dat", "nyartoolkit/camera_para4.dat", "nyartoolkit/camera_para5.dat"],
)
def test_every_truncation_of_the_real_dat_files_parses_or_names_the_file(fixtures_dir, name):
    full = (fixtures_dir / "artoolkit" / name).read_bytes()
    for cut in range(0, len(full), 3):
        _parse_dat(full[:cut])
    _parse_dat(full + b"\0")  # one byte too many


_SPECIAL = [math.nan, math.inf, -math.inf, 0.0, -0.0, 1e308, -1e308, 5e-324]


@pytest.mark.parametrize("version", sorted(DAT_SIZES))
@given(st.data())
def test_non_finite_or_extreme_doubles_in_any_dat_field_raise_format_error_or_stay_finite(
    version, data
):
    raw = bytearray(_valid_dat(version))
    n_doubles = (len(raw) - 8) // 8
    slot = data.draw(st.integers(0, n_doubles - 1), label="double slot")
    value = data.draw(st.sampled_from(_SPECIAL), label="value")
    struct.pack_into(">d", raw, 8 + 8 * slot, value)
    out = _parse_dat(bytes(raw))
    if not math.isfinite(value):
        assert isinstance(out, FormatError), f"accepted {value!r} in double slot {slot}"


@pytest.mark.parametrize("version", sorted(DAT_SIZES))
@pytest.mark.parametrize("value", [5e-324, -5e-324])
def test_a_subnormal_mat_scale_raises_format_error(version, value):
    # found by the thorough profile: mat[2][2] (double slot 10) divides the focal lengths
    raw = bytearray(_valid_dat(version))
    struct.pack_into(">d", raw, 8 + 8 * 10, value)
    with pytest.raises(FormatError, match=SOURCE):
        CameraParams.from_dat_bytes(bytes(raw), source=SOURCE)


@given(st.integers(-(2**31), 2**31 - 1), st.integers(-(2**31), 2**31 - 1))
def test_any_header_size_parses_or_raises_format_error(xsize, ysize):
    raw = bytearray(_valid_dat(1))
    struct.pack_into(">ii", raw, 0, xsize, ysize)
    out = _parse_dat(bytes(raw))
    if not (2 <= xsize <= 65536 and 2 <= ysize <= 65536):
        assert isinstance(out, FormatError)


def test_load_of_a_missing_or_directory_path_names_the_path(tmp_path):
    for p in (tmp_path / "nope.dat", tmp_path):
        with pytest.raises(FormatError, match=r"cannot read camera file"):
            CameraParams.load(p)


# --------------------------------------------------------------------------- YAML / JSON

_scalars = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-(2**70), 2**70),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=8),
)
_json_values = st.recursive(
    _scalars,
    lambda children: st.one_of(
        st.lists(children, max_size=5), st.dictionaries(st.text(max_size=8), children, max_size=5)
    ),
    max_leaves=25,
)
_number = st.one_of(
    st.integers(-(2**40), 2**40),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=3),
)
# near-valid camera dicts: the right keys with fuzzed values, plus stray keys sometimes
_camera_dicts = st.fixed_dictionaries(
    {
        "width": st.one_of(st.integers(-5, 70000), _number),
        "height": st.one_of(st.integers(-5, 70000), _number),
        "K": st.one_of(
            st.lists(st.lists(_number, min_size=3, max_size=3), min_size=3, max_size=3),
            st.lists(_number, max_size=10),
            _json_values,
        ),
    },
    optional={
        "dist": st.one_of(st.lists(_number, max_size=9), _json_values),
        "artoolkit": st.one_of(
            st.fixed_dictionaries(
                {"version": st.one_of(st.integers(-1, 7), _number), "factors": st.lists(_number)},
                optional={"frame": st.lists(_number, max_size=5)},
            ),
            _json_values,
        ),
        "extra": _json_values,
    },
)


def _load_text(text: str | bytes, suffix: str) -> object:
    path = _TMP / f"fuzzed_camera{suffix}"
    path.write_bytes(text if isinstance(text, bytes) else text.encode("utf-8", "surrogatepass"))
    out = only_andar_errors(CameraParams.load, path, names=(str(path),))
    if isinstance(out, CameraParams):
        _assert_finite_camera(out)
    elif isinstance(out, AndarError):
        assert isinstance(out, FormatError), f"expected FormatError, got {type(out).__name__}"
    return out


@given(_camera_dicts, st.sampled_from([".json", ".yaml"]))
def test_fuzzed_camera_dicts_load_or_raise_format_error_naming_the_file(d, suffix):
    if suffix == ".json":
        text = json.dumps(d)  # NaN / Infinity literals are what a hand-edited file may hold
    else:
        text = yaml.safe_dump(d)
    _load_text(text, suffix)


@given(_json_values, st.sampled_from([".json", ".yaml", ".yml"]))
def test_arbitrary_json_or_yaml_documents_load_or_raise_format_error(obj, suffix):
    text = json.dumps(obj) if suffix == ".json" else yaml.safe_dump(obj)
    _load_text(text, suffix)


@given(st.binary(max_size=200), st.sampled_from([".json", ".yaml"]))
def test_random_bytes_as_a_text_camera_file_raise_format_error(blob, suffix):
    _load_text(blob, suffix)


@given(st.text(alphabet="{}[]:,- \n\t'\"!&*%@|>#0123456789.eE+abcdefKxyz_", max_size=120))
def test_yaml_punctuation_soup_loads_or_raises_format_error(text):
    _load_text(text, ".yaml")


@pytest.mark.parametrize(
    "text",
    [
        "&a [*a]",  # a recursive alias
        "a: &a [*a, *a]\nwidth: *a",
        "!!python/object/apply:os.system ['true']",
        "%YAML:1.0",
        "%YAML:1.0\ncamera_matrix: !!opencv-matrix {rows: 3, cols: 3, dt: d, data: [1, 2]}",
        "%YAML:1.0\ncamera_matrix: !!opencv-matrix {rows: -1, cols: 3, dt: d, data: []}",
        "%YAML:1.0\ncamera_matrix: !!opencv-matrix 5\nimage_width: 640\nimage_height: 480",
        "width: 640\nheight: 480\nK: [[.nan, 0, 1], [0, 1, 1], [0, 0, 1]]",
        "width: 640\nheight: 480\nK: [[1e400, 0, 1], [0, 1, 1], [0, 0, 1]]",
        "width: 1e3\nheight: 480\nK: [[1, 0, 1], [0, 1, 1], [0, 0, 1]]",
        "width: 640\nheight: 480\nK: [[1, 0, 1], [0, 1, 1], [0, 0, 1]]\n"
        "artoolkit: {version: 9, factors: []}",
        "width: 640\nheight: 480\nK: [[1, 0, 1], [0, 1, 1], [0, 0, 1]]\n"
        "artoolkit: {version: 1, factors: [1, 2, 3, -1]}",
        "width: 640\nheight: 480\nK: [[1, 0, 1], [0, 1, 1], [0, 0, 1]]\n"
        "artoolkit: {version: 1, factors: [1, 2, 3, 1], frame: [0, 0, 1, 0]}",
        "width: 640\nheight: 480\nK: [[1, 0, 1], [0, 1, 1], [0, 0, 1]]\ndist: [[1, 2], [3]]",
    ],
)
def test_hand_edited_yaml_corner_cases_raise_format_error_naming_the_file(text):
    out = _load_text(text, ".yaml")
    assert isinstance(out, FormatError), f"accepted {text!r}: {out!r}"


def test_bundled_camera_survives_every_text_truncation():
    cam = CameraParams.load(data_path("camera_para.dat"))
    for suffix, text in (
        (".json", json.dumps(cam.to_dict())),
        (".yaml", yaml.safe_dump(cam.to_dict())),
    ):
        for cut in range(0, len(text), max(1, len(text) // 60)):
            _load_text(text[:cut], suffix)
