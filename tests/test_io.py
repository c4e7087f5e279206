"""andar_py._io: output folders replace only previous outputs."""

from __future__ import annotations

import pytest

from andar_py import FileAccessError
from andar_py._io import atomic_dir, write_text_atomic


def _make_output(path, marker="manifest.json"):
    with atomic_dir(path, marker=marker) as tmp:
        write_text_atomic(tmp / marker, "{}\n")
        write_text_atomic(tmp / "data.txt", "new\n")


def test_a_previous_output_is_replaced_whole(tmp_path):
    out = tmp_path / "bundle"
    _make_output(out)
    (out / "stale.txt").write_text("from the last run\n")
    _make_output(out)
    assert sorted(p.name for p in out.iterdir()) == ["data.txt", "manifest.json"]


def test_an_empty_folder_may_become_an_output(tmp_path):
    out = tmp_path / "empty"
    out.mkdir()
    _make_output(out)
    assert (out / "manifest.json").is_file()


def test_a_user_folder_that_is_not_an_output_is_refused_and_kept(tmp_path):
    docs = tmp_path / "Documents"
    docs.mkdir()
    (docs / "thesis.tex").write_text("precious\n")
    with pytest.raises(FileAccessError, match=r"refusing to replace .*Documents.*manifest\.json"):
        _make_output(docs)
    assert (docs / "thesis.tex").read_text() == "precious\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["Documents"]


def test_a_regular_file_is_never_replaced_by_a_folder(tmp_path):
    notes = tmp_path / "notes.txt"
    notes.write_text("mine\n")
    with pytest.raises(FileAccessError, match=r"notes\.txt.*not a folder"):
        _make_output(notes)
    assert notes.read_text() == "mine\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["notes.txt"]


def test_an_unusable_output_name_is_a_file_access_error(tmp_path):
    with pytest.raises(FileAccessError, match=r"cannot write .*File name too long"):
        _make_output(tmp_path / ("a" * 300))
    assert list(tmp_path.iterdir()) == []


def test_a_dangling_link_is_refused_before_anything_is_built(tmp_path):
    link = tmp_path / "out"
    link.symlink_to(tmp_path / "nowhere")
    with pytest.raises(FileAccessError, match=r"'.*out'.*not a folder"):
        with atomic_dir(link, marker="manifest.json"):
            pytest.fail("the body must not run")
    assert link.is_symlink()
