"""andar_py._io: output folders replace only previous outputs, checked before the work starts."""

from __future__ import annotations

import json
import os
import stat
from pathlib import Path

import pytest

from andar_py import ConfigError, FileAccessError
from andar_py._io import (
    OUTPUT_MARKER,
    as_path,
    atomic_dir,
    atomic_open,
    check_output_dir,
    check_output_file,
    commit_section,
    raise_after_commit,
    write_bytes_atomic,
    write_text_atomic,
)


def _make_output(path, files=("manifest.json", "data.txt"), kind="bundle"):
    with atomic_dir(path, kind=kind) as tmp:
        for name in files:
            write_text_atomic(tmp / name, f"{name}: new\n")


def _names(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir())


def _unchanged_state(folder: Path) -> dict[str, tuple[int, int, int, int]]:
    """Each entry's (inode, mode, size, mtime): what a write, a rename or a delete changes.

    Not the access time: the check reads the marker (and hashes files), which under relatime
    may move st_atime once a clock tick has passed since the write.
    """
    return {
        p.name: (st.st_ino, st.st_mode, st.st_size, st.st_mtime_ns)
        for p in folder.iterdir()
        for st in [p.lstat()]
    }


def test_a_previous_output_is_replaced_whole(tmp_path):
    out = tmp_path / "bundle"
    _make_output(out, files=("manifest.json", "data.txt", "stale.txt"))  # the last run's files
    _make_output(out)
    assert _names(out) == [OUTPUT_MARKER, "data.txt", "manifest.json"]
    assert _names(tmp_path) == ["bundle"]


def test_an_empty_folder_may_become_an_output(tmp_path):
    out = tmp_path / "empty"
    out.mkdir()
    _make_output(out)
    assert (out / "manifest.json").is_file()


def test_a_user_folder_that_is_not_an_output_is_refused_and_kept(tmp_path):
    docs = tmp_path / "Documents"
    docs.mkdir()
    (docs / "thesis.tex").write_text("precious\n")
    with pytest.raises(
        FileAccessError, match=r"refusing to replace .*Documents.*\.andar-output\.json"
    ):
        _make_output(docs)
    assert (docs / "thesis.tex").read_text() == "precious\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["Documents"]


def test_a_folder_that_merely_holds_a_file_of_the_outputs_name_is_refused(tmp_path):
    # a web app's folder: its manifest.json is no proof that andar wrote the folder
    app = tmp_path / "webapp"
    app.mkdir()
    (app / "manifest.json").write_text('{"name": "my app"}\n')
    (app / "index.html").write_text("<html></html>\n")
    with pytest.raises(FileAccessError, match=r"'.*webapp'.*no '\.andar-output\.json'") as err:
        check_output_dir(app, kind="bundle")
    assert err.value.path == str(app)
    with pytest.raises(FileAccessError, match=r"webapp"):
        _make_output(app)
    assert _names(app) == ["index.html", "manifest.json"]


@pytest.mark.parametrize(
    "edit, needle",
    [
        (lambda out: (out / "notes.txt").write_text("mine\n"), r"'notes\.txt' was added"),
        (lambda out: (out / "data.txt").write_text("data.txt: NEW\n"), r"'data\.txt' .*changed"),
        (lambda out: (out / "data.txt").write_text("longer than before\n"), r"'data\.txt' .*chan"),
        (lambda out: (out / "data.txt").unlink(), r"'data\.txt' was removed"),
        (lambda out: (out / "sub").mkdir() or (out / "sub" / "x").write_text("x"), r"'sub/x'"),
        (lambda out: (out / "link").symlink_to("/etc/hostname"), r"'link' .*link or special"),
    ],
    ids=["added", "changed", "resized", "removed", "added-in-subfolder", "link"],
)
def test_a_previous_output_changed_since_is_refused_and_kept(edit, needle, tmp_path):
    out = tmp_path / "bundle"
    _make_output(out)
    edit(out)
    before = _unchanged_state(out)
    with pytest.raises(FileAccessError, match=f"refusing to replace .*{needle}"):
        _make_output(out)
    assert _unchanged_state(out) == before
    assert _names(tmp_path) == ["bundle"]


def test_an_edited_or_forged_marker_is_no_proof(tmp_path):
    out = tmp_path / "bundle"
    _make_output(out)
    marker = out / OUTPUT_MARKER
    doc = json.loads(marker.read_text())
    doc["files"] = doc["files"][:1]  # drop an entry without re-signing
    marker.write_text(json.dumps(doc))
    with pytest.raises(FileAccessError, match=r"does not match its own signature"):
        check_output_dir(out)
    # a valid marker copied from another output does not describe this folder
    other = tmp_path / "other"
    _make_output(other, files=("a.txt",))
    user = tmp_path / "user"
    user.mkdir()
    (user / "thesis.tex").write_text("precious\n")
    (user / OUTPUT_MARKER).write_bytes((other / OUTPUT_MARKER).read_bytes())
    with pytest.raises(FileAccessError, match=r"'thesis\.tex' was added"):
        check_output_dir(user)
    marker.write_text("{not json")
    with pytest.raises(FileAccessError, match=r"is unreadable"):
        check_output_dir(out)


def test_an_output_of_another_kind_is_not_replaced(tmp_path):
    out = tmp_path / "out"
    _make_output(out, kind="demo")
    with pytest.raises(FileAccessError, match=r"holds andar's 'demo' output, not a 'bundle' one"):
        _make_output(out, kind="bundle")
    assert check_output_dir(out, kind="demo") == out.resolve()


def test_a_read_only_previous_output_is_refused_and_nothing_is_left_over(tmp_path):
    out = tmp_path / "bundle"
    _make_output(out, files=("manifest.json", "sub/data.txt"))
    sub = out / "sub"
    for target, needle in ((out, r"'.*bundle': it is read-only"), (sub, r"'sub' in it is read")):
        mode = target.stat().st_mode
        target.chmod(mode & ~(stat.S_IWUSR | stat.S_IWGRP | stat.S_IWOTH))
        try:
            with pytest.raises(FileAccessError, match=needle + r".*chmod -R u\+w"):
                _make_output(out, files=("manifest.json",))
        finally:
            target.chmod(mode)
        assert (sub / "data.txt").is_file()
        assert _names(tmp_path) == ["bundle"]


@pytest.mark.parametrize("given", [".", "..", "", "sub/..", "/"])
def test_the_current_folder_and_its_parents_are_refused(given, tmp_path, monkeypatch):
    work = tmp_path / "work"
    work.mkdir()
    monkeypatch.chdir(work)
    if given == "":
        with pytest.raises(ConfigError, match=r"output folder is an empty name"):
            check_output_dir(given)
        return
    with pytest.raises(FileAccessError, match=r"(is|holds) the current folder.*--out andar_out"):
        with atomic_dir(given, kind="demo"):
            pytest.fail("the body must not run")
    assert _names(tmp_path) == ["work"] and _names(work) == []


def test_a_link_to_a_previous_output_replaces_its_target_and_keeps_the_link(tmp_path):
    real = tmp_path / "real"
    _make_output(real, files=("manifest.json", "old.txt"))
    link = tmp_path / "link"
    link.symlink_to(real)
    _make_output(link)
    assert link.is_symlink() and link.resolve() == real.resolve()
    assert _names(real) == [OUTPUT_MARKER, "data.txt", "manifest.json"]
    assert _names(tmp_path) == ["link", "real"]


def test_a_link_to_a_user_folder_is_refused(tmp_path):
    docs = tmp_path / "Documents"
    docs.mkdir()
    (docs / "thesis.tex").write_text("precious\n")
    link = tmp_path / "out"
    link.symlink_to(docs)
    with pytest.raises(FileAccessError, match=r"refusing to replace '.*out'.*thesis|no '\.andar"):
        _make_output(link)
    assert _names(docs) == ["thesis.tex"] and link.is_symlink()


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
        with atomic_dir(link, kind="bundle"):
            pytest.fail("the body must not run")
    assert link.is_symlink()


def test_a_mount_point_is_refused(tmp_path, monkeypatch):
    out = tmp_path / "mnt"
    out.mkdir()
    real_ismount = os.path.ismount
    monkeypatch.setattr(os.path, "ismount", lambda p: str(p) == str(out) or real_ismount(p))
    with pytest.raises(FileAccessError, match=r"'.*mnt': it is a mount point"):
        check_output_dir(out)


def test_a_folder_changed_while_the_work_ran_is_refused_at_the_end(tmp_path):
    out = tmp_path / "bundle"
    _make_output(out)
    with pytest.raises(FileAccessError, match=r"'late\.txt' was added"):
        with atomic_dir(out, kind="bundle") as tmp:
            write_text_atomic(tmp / "data.txt", "newer\n")
            (out / "late.txt").write_text("the user saved this meanwhile\n")
    assert (out / "late.txt").is_file() and (out / "data.txt").read_text() == "data.txt: new\n"
    assert _names(tmp_path) == ["bundle"]


def test_missing_parents_are_created_and_removed_again_when_the_work_fails(tmp_path):
    out = tmp_path / "a" / "b" / "out"
    with pytest.raises(RuntimeError, match="work failed"):
        with atomic_dir(out, kind="bundle") as tmp:
            assert tmp.parent == out.parent and tmp.parent.is_dir()
            raise RuntimeError("work failed")
    assert list(tmp_path.iterdir()) == []
    _make_output(out)
    assert (out / "data.txt").is_file()


def test_an_interrupt_during_the_commit_waits_for_the_commit_to_finish():
    done = []
    with pytest.raises(KeyboardInterrupt, match="stop"):
        with commit_section():
            raise_after_commit(KeyboardInterrupt("stop"))
            done.append("renamed")  # still runs: the interrupt is held until the end
    assert done == ["renamed"]
    with pytest.raises(KeyboardInterrupt, match="now"):
        raise_after_commit(KeyboardInterrupt("now"))


def test_an_interrupt_while_the_old_folder_is_deleted_leaves_nothing_behind(tmp_path, monkeypatch):
    import andar_py._atomic as atomic

    out = tmp_path / "bundle"
    _make_output(out, files=("manifest.json", "old.txt"))
    real_rmtree = atomic.shutil.rmtree

    def rmtree_interrupted(path, *args, **kwargs):
        raise_after_commit(KeyboardInterrupt("SIGTERM"))  # what andar's handler does
        return real_rmtree(path, *args, **kwargs)

    monkeypatch.setattr(atomic.shutil, "rmtree", rmtree_interrupted)
    with pytest.raises(KeyboardInterrupt, match="SIGTERM"):
        _make_output(out)
    assert _names(out) == [OUTPUT_MARKER, "data.txt", "manifest.json"]
    assert _names(tmp_path) == ["bundle"]


# --------------------------------------------------------------------------- single files


def test_a_file_output_refuses_folders_pipes_and_links_to_nothing(tmp_path):
    folder = tmp_path / "out.png"
    folder.mkdir()
    with pytest.raises(FileAccessError, match=r"'.*out\.png': it is a folder; give a file name"):
        write_bytes_atomic(folder, b"x")
    fifo = tmp_path / "pipe.png"
    os.mkfifo(fifo)
    with pytest.raises(FileAccessError, match=r"pipe\.png': it is not a regular file"):
        check_output_file(fifo)
    assert stat.S_ISFIFO(fifo.lstat().st_mode), "the pipe was replaced"
    dangling = tmp_path / "dangling.png"
    dangling.symlink_to(tmp_path / "nowhere.png")
    with pytest.raises(FileAccessError, match=r"dangling\.png'.*does not exist"):
        write_bytes_atomic(dangling, b"x")
    assert _names(tmp_path) == ["dangling.png", "out.png", "pipe.png"]


def test_a_file_output_through_a_link_rewrites_the_target_and_keeps_the_link(tmp_path):
    target = tmp_path / "real.txt"
    target.write_text("old\n")
    link = tmp_path / "link.txt"
    link.symlink_to(target)
    write_text_atomic(link, "new\n")
    assert link.is_symlink() and target.read_text() == "new\n"
    assert _names(tmp_path) == ["link.txt", "real.txt"]


def test_a_failed_file_write_removes_the_folders_it_created(tmp_path):
    with pytest.raises(RuntimeError, match="encoder"):
        with atomic_open(tmp_path / "x" / "y" / "f.bin") as fh:
            fh.write(b"partial")
            raise RuntimeError("encoder failed")
    assert list(tmp_path.iterdir()) == []


# --------------------------------------------------------------------------- paths


class _BadFsPath:
    def __fspath__(self):
        return 5


@pytest.mark.parametrize(
    "value, needle",
    [
        (None, r"must be a path .*got NoneType None"),
        (0, r"must be a path .*got int 0"),  # open(0) would read stdin and close it
        (3.5, r"got float 3\.5"),
        (["a.yaml"], r"got list \['a\.yaml'\]"),
        (_BadFsPath(), r"got _BadFsPath"),
        ("a\0b.yaml", r"holds a NUL byte"),
        (b"a\0b.yaml", r"holds a NUL byte"),
        ("", r"is an empty name"),
    ],
    ids=["None", "int", "float", "list", "bad-fspath", "NUL", "NUL-bytes", "empty"],
)
def test_what_is_not_a_path_is_a_config_error_with_fields(value, needle):
    with pytest.raises(ConfigError, match=r"camera file .*" + needle) as err:
        as_path(value, what="camera file", key="path")
    assert err.value.key == "path" and err.value.fields()["key"] == "path"
    if value is not None:  # None is an unset field
        assert err.value.fields()["value"]


def test_bytes_and_path_like_names_are_paths(tmp_path):
    assert as_path(b"caf\xe9.yaml", what="x") == Path(os.fsdecode(b"caf\xe9.yaml"))
    assert as_path(tmp_path, what="x") == tmp_path


@pytest.mark.parametrize("maker", ["mkdtemp", "mkstemp"])
def test_an_interrupt_just_after_the_temporary_name_is_made_leaves_nothing(
    maker, tmp_path, monkeypatch
):
    # a signal landing between creating the temporary name and guarding it must not leak it
    import andar_py._atomic as atomic

    real = getattr(atomic.tempfile, maker)

    def make_then_interrupt(*args, **kwargs):
        made = real(*args, **kwargs)
        raise_after_commit(KeyboardInterrupt("SIGTERM"))  # what andar's handler does
        return made

    monkeypatch.setattr(atomic.tempfile, maker, make_then_interrupt)
    with pytest.raises(KeyboardInterrupt, match="SIGTERM"):
        if maker == "mkdtemp":
            with atomic_dir(tmp_path / "sub" / "out", kind="bundle"):
                pytest.fail("the body must not run")
        else:
            write_bytes_atomic(tmp_path / "sub" / "f.bin", b"x")
    assert list(tmp_path.iterdir()) == []
