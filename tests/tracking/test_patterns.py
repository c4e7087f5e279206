"""``.patt`` reading, writing, training and matching."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import pytest

from andar_py.data import data_path
from andar_py.errors import ConfigError, FormatError
from andar_py.tracking import MatchMode, Pattern

FIXTURE_PATTERNS = [
    "andar/patt.hiro",
    "andar/android.patt",
    "andar/barcode.patt",
    "andar/bat.patt",
    "andar/center.patt",
    "artoolkitx/hiro.patt",
    "artoolkitx/kanji.patt",
    "nyartoolkit/patt.hiro",
    "nyartoolkit/patt.kanji",
]


@pytest.mark.parametrize("name", FIXTURE_PATTERNS)
def test_every_fixture_pattern_loads_as_16x16(fixtures_dir: Path, name: str) -> None:
    p = Pattern.load(fixtures_dir / "artoolkit" / name)
    assert p.resolution == 16
    assert p.data.shape == (4, 3, 16, 16)
    assert p.data.dtype == np.uint8


def test_fixture_blocks_are_rotations_of_block_zero(fixtures_dir: Path) -> None:
    p = Pattern.load(fixtures_dir / "artoolkit/andar/patt.hiro")
    for j in range(4):
        np.testing.assert_array_equal(p.data[j], np.rot90(p.data[0], j, axes=(1, 2)))


def test_crlf_fixture_reads_like_lf(fixtures_dir: Path, tmp_path: Path) -> None:
    src = fixtures_dir / "artoolkit/andar/android.patt"
    assert b"\r\n" in src.read_bytes()
    lf = tmp_path / "android_lf.patt"
    lf.write_bytes(src.read_bytes().replace(b"\r\n", b"\n"))
    np.testing.assert_array_equal(Pattern.load(src).data, Pattern.load(lf).data)


def test_save_reproduces_artoolkit_bytes_exactly(tmp_path: Path) -> None:
    src = data_path("patt.hiro")
    out = Pattern.load(src).save(tmp_path / "copy.patt")
    assert out.read_bytes() == src.read_bytes()


@pytest.mark.parametrize("n", [16, 32, 64])
@pytest.mark.parametrize("eol", ["\n", "\r\n"])
def test_round_trip_any_resolution_and_line_ending(tmp_path: Path, n: int, eol: str) -> None:
    rng = np.random.default_rng(n)
    block = rng.integers(0, 256, (3, n, n), dtype=np.uint8)
    data = np.stack([np.rot90(block, j, axes=(1, 2)) for j in range(4)])
    path = Pattern(data).save(tmp_path / f"p{n}.patt", line_ending=eol)
    raw = path.read_bytes()
    assert (b"\r\n" in raw) == (eol == "\r\n")
    back = Pattern.load(path)
    assert back.resolution == n
    np.testing.assert_array_equal(back.data, data)


def test_save_is_atomic_and_leaves_no_temporary(tmp_path: Path) -> None:
    p = Pattern.load(data_path("patt.hiro"))
    p.save(tmp_path / "a.patt")
    assert sorted(x.name for x in tmp_path.iterdir()) == ["a.patt"]


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("", r"0 values"),
        ("1 2 3\n", r"3 values"),
        (" 12" * 3071 + " x\n", r"line 1: value 'x' is not an integer"),
        (" 12\n" * 100 + " 1.5\n" + " 3\n" * 2971, r"line 101: value '1.5' is not an integer"),
        (" 12\n" * 10 + " 256\n" + " 3\n" * 3061, r"line 11: value 256 is outside 0\.\.255"),
        (" -1\n" + " 3\n" * 3071, r"line 1: value -1 is outside"),
        (" 3\n" * 5 + " 99999999999999999999\n", r"line 6: value 99999999999999999999 is outside"),
        (" 3\n" * 5 + " \u0661\n", r"line 6: value '\u0661' is not an integer"),
        (" 3" * 3071 + "\n", r"3071 values .*truncated"),
        (" 3" * (12 * 65 * 65) + "\n", r"N from 16 to 64"),
    ],
)
def test_malformed_pattern_file_names_file_and_problem(
    tmp_path: Path, text: str, match: str
) -> None:
    path = tmp_path / "bad.patt"
    path.write_text(text)
    with pytest.raises(FormatError, match=match) as err:
        Pattern.load(path)
    assert "bad.patt" in str(err.value)


def test_missing_pattern_file_is_a_format_error(tmp_path: Path) -> None:
    with pytest.raises(FormatError, match=r"cannot read pattern file .*nope\.patt"):
        Pattern.load(tmp_path / "nope.patt")


def test_trained_from_bundled_image_matches_shipped_template() -> None:
    img = cv2.imread(str(data_path("hiro.png")), cv2.IMREAD_UNCHANGED)
    trained = Pattern.from_image(img)
    hiro = Pattern.load(data_path("patt.hiro"))
    kanji = Pattern.load(data_path("patt.kanji"))
    for j in range(4):
        conf, orient = hiro.match(trained.image(j))
        assert conf > 0.85 and orient == j
        assert kanji.match(trained.image(j))[0] < 0.4


@pytest.mark.parametrize("res", [16, 32, 64])
def test_trained_pattern_matches_itself_perfectly(res: int) -> None:
    img = cv2.imread(str(data_path("hiro.png")), cv2.IMREAD_UNCHANGED)
    p = Pattern.from_image(img, resolution=res)
    assert p.resolution == res
    for mode in MatchMode:
        conf, orient = p.match(p.image(2), mode)
        assert conf == pytest.approx(1.0) and orient == 2


def test_grey_sample_against_colour_template_is_deflated_not_reordered() -> None:
    hiro = Pattern.load(data_path("patt.hiro"))
    grey = hiro.image(1).mean(axis=2)
    c_gray, o_gray = hiro.match(grey, "gray")
    c_col, o_col = hiro.match(grey, "color")
    assert o_gray == o_col == 1
    assert c_col <= c_gray + 1e-12


def test_flat_sample_has_confidence_minus_one() -> None:
    hiro = Pattern.load(data_path("patt.hiro"))
    assert hiro.match(np.full((16, 16), 200, np.uint8)) == (-1.0, 0)


def test_bad_arguments_raise_config_errors() -> None:
    hiro = Pattern.load(data_path("patt.hiro"))
    with pytest.raises(ConfigError, match="unknown match mode 'rgb'"):
        hiro.match(np.zeros((16, 16)), "rgb")
    with pytest.raises(ConfigError, match=r"must be \(16, 16\)"):
        hiro.match(np.zeros((8, 8)))
    with pytest.raises(ConfigError, match=r"resolution must be an integer 16\.\.64, got 8"):
        Pattern.from_image(np.zeros((40, 40), np.uint8), resolution=8)
    with pytest.raises(ConfigError, match="border_fraction"):
        Pattern.from_image(np.zeros((40, 40), np.uint8), border_fraction=0.5)
    with pytest.raises(ConfigError, match=r"border_fraction must be in \(0, 0\.5\), got 'x'"):
        Pattern.from_image(np.zeros((40, 40), np.uint8), border_fraction="x")  # type: ignore[arg-type]
