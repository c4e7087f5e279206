"""The one ``NAME=PATT[:SIZE_MM]`` parser, the marker size range and the one default size."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

import andar_py.tracking as tracking
from andar_py import limits
from andar_py.bench import synth
from andar_py.data import data_path
from andar_py.errors import ConfigError
from andar_py.tracking import MarkerSpec, Pattern, parse_marker
from android_bridge import live
from android_bridge.bundle import parse_marker_arg

HIRO = Pattern.load(data_path("patt.hiro"))


@pytest.mark.parametrize(
    ("text", "name", "path", "size"),
    [
        ("hiro=patt.hiro", "hiro", "patt.hiro", 80.0),
        ("k=dir/patt.kanji:60", "k", "dir/patt.kanji", 60.0),
        ("k=dir/patt.kanji:.5e1", "k", "dir/patt.kanji", 5.0),
        ("c=C:/m/x.patt", "c", "C:/m/x.patt", 80.0),
        ("c=C:\\m\\x.patt:120", "c", "C:\\m\\x.patt", 120.0),
        ("x=dir:name.patt", "x", "dir:name.patt", 80.0),
        ("a.b-c_1=p", "a.b-c_1", "p", 80.0),
    ],
)
def test_marker_arguments_name_a_pattern_and_an_optional_size(text, name, path, size) -> None:
    m = parse_marker(text)
    assert (m.name, m.pattern, m.size_mm) == (name, Path(path), size)


@pytest.mark.parametrize(
    ("text", "pattern"),
    [
        ("hiro", r"--marker must be NAME=PATT\[:SIZE_MM\], got 'hiro'"),
        ("=p", r"must be NAME=PATT"),
        ("x=", r"must be NAME=PATT"),
        ("../x=p", r"marker name '\.\./x' must be letters, digits"),
        ("x=p:-3", r"size must be > 0 mm, got '-3'"),
        ("x=p:0", r"size must be > 0 mm, got '0'"),
        ("x=p:nan", r"size must be > 0 mm, got 'nan'"),
        ("x=p:80mm", r"size '80mm' is not a number of millimetres"),
        ("x=p:1e200", r"size '1e200' is outside 1\.\.100000 mm .*MAX_MARKER_SIZE_MM"),
        ("x=p:1e308", r"size '1e308' is outside .*MAX_MARKER_SIZE_MM"),
        ("x=p:1e400", r"size '1e400' is outside .*MAX_MARKER_SIZE_MM"),
        ("x=p:inf", r"size 'inf' is outside .*MAX_MARKER_SIZE_MM"),
        ("x=p:0.5", r"size '0\.5' is outside .*MIN_MARKER_SIZE_MM"),
    ],
)
def test_bad_marker_arguments_are_config_errors_naming_the_rule(text, pattern) -> None:
    with pytest.raises(ConfigError, match=pattern):
        parse_marker(text)


@pytest.mark.parametrize("text", ["k=p:1e308", "k=p:1e200", "k=p:-1", "k=p:inf"])
def test_the_bundle_parses_markers_with_the_same_rules(text) -> None:
    with pytest.raises(ConfigError, match=r"size") as ours:
        parse_marker(text)
    with pytest.raises(ConfigError, match=r"size") as bundle:
        parse_marker_arg(text)
    assert str(ours.value) == str(bundle.value)
    ok = parse_marker_arg("k=dir/p.patt:60")
    assert (ok.name, ok.pattern, ok.size_mm) == ("k", Path("dir/p.patt"), 60.0)


@pytest.mark.parametrize("size", [1e308, 1e-3, -3.0, math.inf, math.nan, "big", None, True])
def test_marker_specs_refuse_sizes_outside_the_physical_range(size) -> None:
    with pytest.raises(ConfigError, match=r"marker 'x': size_mm (must be > 0|.* is outside)"):
        MarkerSpec("x", HIRO, size)


def test_bridge_marker_mappings_refuse_out_of_range_sizes() -> None:
    with pytest.raises(ConfigError, match=r"marker 'hiro': size_mm .* MAX_MARKER_SIZE_MM"):
        live.marker_value("hiro", ("patt.hiro", 1e308))
    assert live.marker_value("hiro", ("patt.hiro", 60)) == ("patt.hiro", 60.0)


def test_the_80_mm_default_is_one_constant_everywhere() -> None:
    d = limits.DEFAULT_MARKER_SIZE_MM
    assert d == 80.0
    assert tracking.DEFAULT_MARKER_SIZE_MM is d
    assert MarkerSpec("x", HIRO).size_mm == d
    assert parse_marker("x=p").size_mm == d
    assert parse_marker_arg("x=p").size_mm == d
    assert synth.DEFAULT_SIZE_MM is d
    assert live.DEFAULT_MARKER_SIZE_MM is d
    assert live.marker_value("x", "p") == ("p", d)
