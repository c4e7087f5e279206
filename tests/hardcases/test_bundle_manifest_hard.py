"""verify_bundle reads only the bundle: hostile manifests cannot make it open files elsewhere.

A manifest is data from wherever the bundle came from. Its ``files[].path`` entries may only
name regular files inside the bundle: ``../``, absolute paths, links leading out and special
files are refused by name. Every "outside" target here is a named pipe: opening it would block,
so a verifier that followed the entry hangs and :func:`time_limit` fails the test.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
from pathlib import Path

import pytest

from andar_py._io import OUTPUT_MARKER
from andar_py.errors import ConfigError, FormatError
from android_bridge.bundle import build_bundle, verify_bundle

from ._guards import time_limit


@pytest.fixture(scope="module")
def clean_bundle(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("bundle") / "xoom"
    build_bundle(out, "xoom")
    return out


@pytest.fixture
def bundle(clean_bundle, tmp_path) -> Path:
    out = tmp_path / "inside" / "bundle"
    shutil.copytree(clean_bundle, out, symlinks=True)
    return out


def _add_entry(bundle: Path, rel: str, data: bytes = b"secret\n") -> None:
    manifest = bundle / "manifest.json"
    doc = json.loads(manifest.read_text())
    doc["files"].append(
        {"path": rel, "sha256": hashlib.sha256(data).hexdigest(), "size": len(data)}
    )
    manifest.write_text(json.dumps(doc))


def _pipe(path: Path) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    os.mkfifo(path)
    return path


def test_a_fresh_bundle_verifies_with_its_output_marker_beside_the_manifest(clean_bundle):
    assert (clean_bundle / OUTPUT_MARKER).is_file()
    manifest = verify_bundle(clean_bundle)
    assert OUTPUT_MARKER not in {f["path"] for f in manifest["files"]}


@pytest.mark.parametrize(
    "rel",
    ["../outside.pipe", "../../inside/outside.pipe", "shaders/../../outside.pipe", "./device.json"],
)
def test_a_manifest_entry_with_dot_segments_is_refused_unread(rel, bundle):
    _pipe(bundle.parent / "outside.pipe")
    _add_entry(bundle, rel)
    with time_limit(10.0, what="verify_bundle"):
        with pytest.raises(FormatError, match=r"files\[\d+\]\.path .* is not a relative") as err:
            verify_bundle(bundle)
    assert err.value.key.startswith("files[") and err.value.value == rel


def test_an_absolute_manifest_entry_is_refused_unread(bundle, tmp_path):
    target = _pipe(tmp_path / "elsewhere" / "passwd")
    for rel in (str(target), "/etc/passwd", "C:\\Windows\\win.ini", ""):
        doc = json.loads((bundle / "manifest.json").read_text())
        _add_entry(bundle, rel)
        with time_limit(10.0, what="verify_bundle"):
            with pytest.raises(FormatError, match=r"is not a relative '/'-separated path"):
                verify_bundle(bundle)
        (bundle / "manifest.json").write_text(json.dumps(doc))


def test_a_link_leading_out_of_the_bundle_is_refused_unread(bundle, tmp_path):
    target = _pipe(tmp_path / "elsewhere" / "secret.pipe")
    (bundle / "patterns" / "evil.patt").symlink_to(target)
    _add_entry(bundle, "patterns/evil.patt")
    with time_limit(10.0, what="verify_bundle"):
        with pytest.raises(FormatError, match=r"'patterns/evil\.patt' leads outside the bundle"):
            verify_bundle(bundle)


def test_a_linked_folder_leading_out_is_refused_unread(bundle, tmp_path):
    outside = tmp_path / "elsewhere"
    _pipe(outside / "secret.pipe")
    (bundle / "camera" / "more").symlink_to(outside)
    _add_entry(bundle, "camera/more/secret.pipe")
    with time_limit(10.0, what="verify_bundle"):
        with pytest.raises(FormatError, match=r"'camera/more/secret\.pipe' leads outside"):
            verify_bundle(bundle)


def test_special_files_and_links_inside_the_bundle_are_not_read(bundle):
    _pipe(bundle / "shaders" / "stream.pipe")
    _add_entry(bundle, "shaders/stream.pipe")
    (bundle / "device-copy.json").symlink_to(bundle / "device.json")
    _add_entry(bundle, "device-copy.json", (bundle / "device.json").read_bytes())
    with time_limit(10.0, what="verify_bundle"):
        with pytest.raises(FormatError, match=r"'shaders/stream\.pipe' is not a regular file") as e:
            verify_bundle(bundle)
    assert "'device-copy.json' is not a regular file" in str(e.value)


def test_an_unlisted_link_is_named(bundle):
    (bundle / "extra").symlink_to("/etc")
    with pytest.raises(FormatError, match=r"'extra' is not in the manifest"):
        verify_bundle(bundle)


@pytest.mark.parametrize(
    "size, needle",
    [(-1, r"manifest size -1 is not a byte count"), ("12", r"manifest size '12' is not")],
)
def test_a_manifest_size_that_is_no_byte_count_is_named(bundle, size, needle):
    doc = json.loads((bundle / "manifest.json").read_text())
    doc["files"][0]["size"] = size
    (bundle / "manifest.json").write_text(json.dumps(doc))
    with pytest.raises(FormatError, match=needle):
        verify_bundle(bundle)


def test_a_bundle_path_that_is_no_path_is_a_config_error():
    with pytest.raises(ConfigError, match=r"bundle folder must be a path .*NoneType"):
        verify_bundle(None)
