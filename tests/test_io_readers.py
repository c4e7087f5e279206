"""andar_py._io readers: the one YAML and JSON reader, bounded reads, bounded messages."""

from __future__ import annotations

import os
import time
from re import escape as re_escape

import numpy as np
import pytest

from andar_py import limits
from andar_py._io import brief, load_json, load_yaml, parse_json, parse_yaml, read_limited
from andar_py.errors import ConfigError, FormatError, SceneError

_BOMB = "".join(
    f"{k}: &{k} [{', '.join([f'*{p}'] * 9) if p else ', '.join(['x'] * 9)}]\n"
    for p, k in zip(["", "a", "b", "c", "d", "e", "f", "g"], "abcdefgh")
)


def test_an_alias_bomb_is_refused_quickly_and_the_message_stays_short():
    start = time.perf_counter()
    with pytest.raises(FormatError, match=r"MAX_STRUCTURE_VALUES.*alias bomb") as err:
        parse_yaml(_BOMB + "K: *h\n", "cam.yaml")
    assert time.perf_counter() - start < 2.0
    assert len(str(err.value)) < 300


def test_a_recursive_alias_is_refused():
    with pytest.raises(FormatError, match=r"cam\.yaml: an alias refers to the node"):
        parse_yaml("a: &a [1, *a]\n", "cam.yaml")


def test_aliases_that_expand_to_a_small_document_are_fine():
    data = parse_yaml("base: &b {x: 1, y: 2}\nthis: *b\nmerged: {<<: *b, y: 3}\n", "s.yaml")
    assert data == {"base": {"x": 1, "y": 2}, "this": {"x": 1, "y": 2}, "merged": {"x": 1, "y": 3}}


@pytest.mark.parametrize(
    "text",
    ["a: " + "[" * 1000 + "]" * 1000, "".join(" " * i + "-\n" for i in range(1000))],
    ids=["flow", "block"],
)
def test_yaml_nested_past_the_limit_is_refused_naming_the_limit(text):
    with pytest.raises(SceneError, match=r"deep\.yaml:\d+: nested deeper than 64 levels"):
        parse_yaml(text, "deep.yaml", error=SceneError)


def test_json_nested_past_the_limit_is_refused_naming_the_limit():
    for depth in (limits.MAX_NESTING_DEPTH + 1, 100_000):
        with pytest.raises(FormatError, match=r"t\.json: nested deeper than 64 levels"):
            parse_json("[" * depth + "]" * depth, "t.json")
    assert parse_json("[" * 10 + "]" * 10, "t.json") == [[[[[[[[[[]]]]]]]]]]


def test_duplicate_keys_are_an_error_with_both_lines():
    with pytest.raises(
        FormatError, match=r"c\.yaml:3: duplicate key 'K' \(first given on line 1\)"
    ):
        parse_yaml("K: [1]\nwidth: 640\nK: [2]\n", "c.yaml")
    with pytest.raises(FormatError, match=r"c\.json: duplicate key 'K'"):
        parse_json('{"K": 1, "K": 2}', "c.json")


def test_invalid_text_names_the_file_and_line():
    with pytest.raises(FormatError, match=r"s\.yaml:2: invalid YAML"):
        parse_yaml("a: [1,\n", "s.yaml")
    with pytest.raises(FormatError, match=r"t\.json:2: invalid JSON"):
        parse_json('{"a": 1,\n}', "t.json")
    with pytest.raises(FormatError, match=r"t\.json: NaN is not JSON"):
        parse_json('{"a": NaN}', "t.json")
    with pytest.raises(FormatError, match=r"s\.yaml: invalid YAML"):
        parse_yaml("\x1f", "s.yaml")


def test_reading_a_device_stops_at_the_limit_instead_of_running_out_of_memory():
    if not os.path.exists("/dev/zero"):
        pytest.fail("this test reads /dev/zero, which every POSIX system has")
    with pytest.raises(FormatError, match=r"camera file is larger than 1024 bytes \(andar_py"):
        read_limited("/dev/zero", what="camera file", limit=1024, limit_name="X")


def test_load_names_a_missing_file_a_folder_and_a_non_utf8_name(tmp_path):
    with pytest.raises(SceneError, match=r"cannot read scene file .*missing\.yaml"):
        load_yaml(tmp_path / "missing.yaml", what="scene file", error=SceneError)
    with pytest.raises(FormatError, match=r"is a folder"):
        load_json(tmp_path, what="trace")
    latin1 = os.fsencode(tmp_path) + b"/caf\xe9.yaml"
    with open(latin1, "wb") as fh:
        fh.write(b"\xff\xfe")
    with pytest.raises(FormatError, match=r"caf\\+xe9\.yaml': not UTF-8 text"):
        load_yaml(latin1, what="camera file")


def test_brief_is_bounded_and_prints_numpy_scalars_as_numbers():
    assert brief(np.float64(-700.0)) == "-700.0"
    assert brief(np.eye(3)) == "[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]"
    assert brief(np.zeros((100, 100))) == "<array of shape (100, 100) float64>"
    nested: list = []
    for _ in range(50):
        nested = [nested] * 9
    assert len(brief(nested)) <= 160
    assert len(brief("x" * 10_000)) <= 160


@pytest.mark.parametrize(
    "name, text, key",
    [
        ("dup.yaml", "K: [1]\nK: [2]\n", "K"),
        ("bomb.yaml", _BOMB + "K: *h\n", "MAX_STRUCTURE_VALUES"),
        ("deep.yaml", "a: " + "[" * 100 + "]" * 100, "MAX_NESTING_DEPTH"),
        ("dup.json", '{"K": 1, "K": 2}', "K"),
        ("deep.json", "[" * 100 + "]" * 100, "MAX_NESTING_DEPTH"),
    ],
)
def test_reader_errors_carry_the_file_and_the_key_as_fields(name, text, key, tmp_path):
    path = tmp_path / name
    path.write_text(text)
    load = load_json if name.endswith(".json") else load_yaml
    with pytest.raises(SceneError, match=re_escape(name)) as err:
        load(path, what="scene file", error=SceneError)
    assert err.value.path == str(path) and err.value.key == key
    assert err.value.fields()["path"] == str(path)


def test_a_file_past_its_size_limit_names_the_limit_as_the_key(tmp_path):
    path = tmp_path / "big.yaml"
    path.write_bytes(b"#" * 2000)
    with pytest.raises(FormatError, match=r"larger than 1000 bytes \(andar_py\.limits\.X\)") as err:
        load_yaml(path, what="camera file", limit=1000, limit_name="X")
    assert (err.value.path, err.value.key) == (str(path), "X")


@pytest.mark.parametrize("text", [None, 5, ["a: 1"]], ids=["None", "int", "list"])
def test_parsers_refuse_what_is_not_text(text):
    with pytest.raises(ConfigError, match=r"<x>: the YAML file text must be str or bytes, got"):
        parse_yaml(text, "<x>")
    with pytest.raises(ConfigError, match=r"<x>: the JSON file text must be str or bytes, got"):
        parse_json(text, "<x>")
    assert parse_json(b'{"a": 1}', "<x>") == {"a": 1}


@pytest.mark.parametrize(
    ("text", "line", "reason"),
    [
        ("a: 1\nday: 2020-13-45\n", 2, r"'2020-13-45' \(month must be in 1\.\.12\)"),
        ("a:\n  - !!int x\n", 2, r"'x' \(invalid literal for int"),
        ("a: 1" + "0" * 5000 + "\n", 1, r"\(an integer of more than \d+ digits\)"),
    ],
    ids=["date", "int-tag", "5000-digits"],
)
def test_a_yaml_value_no_safe_type_can_hold_is_an_error_naming_its_line(text, line, reason):
    with pytest.raises(SceneError, match=rf"s\.yaml:{line}: cannot read the value .*{reason}"):
        parse_yaml(text, "s.yaml", error=SceneError)


def test_a_json_integer_of_5000_digits_is_an_error_naming_the_file():
    with pytest.raises(FormatError, match=r"t\.json: cannot read a value .*more than \d+ digits"):
        parse_json('{"a": 1' + "0" * 5000 + "}", "t.json")


def test_brief_of_an_integer_too_long_to_print_says_its_size():
    assert brief(10**5000) == "<int of about 5001 digits>"
    assert brief(12345) == "12345"


def test_a_pipe_is_refused_at_once_instead_of_waiting_for_a_writer(tmp_path):
    fifo = tmp_path / "camera.yaml"
    os.mkfifo(fifo)
    start = time.perf_counter()
    with pytest.raises(FormatError, match=r"camera\.yaml': it is a pipe, not a file"):
        load_yaml(fifo, what="camera file")
    assert time.perf_counter() - start < 5.0
