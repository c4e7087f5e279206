"""Atomic outputs: files renamed into place, and output folders that replace only andar's own.

Files: :func:`atomic_open` (and the ``write_*_atomic`` helpers in :mod:`andar_py._io`) write a
temporary file beside the destination and rename it over it, so a failure — an exception, a
kill — leaves the previous file or the new one, never half of one. ``os.replace`` is atomic on
POSIX when source and destination share a file system, which is why the temporary name lives in
the destination's own folder.

Folders: :func:`atomic_dir` builds a new output folder beside the destination and swaps it in
whole. Before it writes anything, :func:`check_output_dir` decides whether the destination may
be replaced: a new or empty folder may; a non-empty one only when it is provably a previous
output of andar — it holds :data:`OUTPUT_MARKER`, a small JSON file that lists every file
andar wrote there with its sha256 and size, signed by the sha256 of that list, and the folder
still matches it (nothing added, removed or changed since). Anything else — a user's folder
that merely holds a ``manifest.json``, a previous output the user edited, a read-only one, the
current folder or one holding it, a mount point — is refused with a
:class:`~andar_py.errors.FileAccessError` that says why, before any work starts. The marker's
name starts with a dot so that Android's asset packager leaves it out of an APK.

Interruptions: the few renames that publish an output run inside :func:`commit_section`; a
signal handler that calls :func:`raise_after_commit` (``andar``'s SIGINT / SIGTERM handlers
do) lets the commit finish — no temporary or moved-aside folder is left — and raises after it.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import secrets
import shutil
import stat
import tempfile
import threading
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any, BinaryIO

from .errors import AndarError, FileAccessError, printable_path

__all__ = [
    "OUTPUT_MARKER",
    "atomic_dir",
    "atomic_open",
    "check_output_dir",
    "check_output_file",
    "commit_section",
    "raise_after_commit",
    "write_folder",
]

#: The file :func:`atomic_dir` writes into every output folder (a signed list of its files).
OUTPUT_MARKER = ".andar-output.json"
OUTPUT_FORMAT = "andar-output"
OUTPUT_FORMAT_VERSION = 1
_CHUNK = 1 << 20  # bytes hashed per read


# --------------------------------------------------------------------------- interruptions


class _Commit:
    depth = 0
    pending: BaseException | None = None


@contextlib.contextmanager
def commit_section() -> Iterator[None]:
    """Run the body to its end even if a signal handler asks to stop meanwhile.

    A handler that calls :func:`raise_after_commit` while the body runs has its exception
    raised when the (outermost) section ends, so the renames that publish an output (and the
    steps that make a temporary name and hand it to its clean-up) are never cut in half.
    Exceptions the body raises itself propagate as usual, unless a stop request is pending:
    it is raised instead.

    Python runs signal handlers in the main thread only, so only the main thread's sections
    count; on another thread (e.g. a batch of glslang runs on a pool) the body just runs.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    _Commit.depth += 1
    try:
        yield
    finally:
        _Commit.depth -= 1
        if _Commit.depth == 0 and _Commit.pending is not None:
            # the stop request wins over an error the body raised (kept as its __context__)
            exc, _Commit.pending = _Commit.pending, None
            raise exc


def raise_after_commit(exc: BaseException) -> None:
    """Raise ``exc`` now, or at the end of the running :func:`commit_section` if there is one.

    For signal handlers: ``andar``'s SIGINT / SIGTERM handlers raise through this so that a
    stop request unwinds every ``finally`` and context manager (temporary files and folders
    are removed) without interrupting a commit.
    """
    if _Commit.depth > 0:
        if _Commit.pending is None:
            _Commit.pending = exc
        return
    raise exc


# --------------------------------------------------------------------------- shared helpers


_text = printable_path


def _reason(exc: BaseException) -> str:
    return str(getattr(exc, "strerror", None) or exc)


def _cannot_write(dest: Any, exc: BaseException) -> FileAccessError:
    name = _text(dest)
    return FileAccessError(f"cannot write {name!r}: {_reason(exc)}", path=name)


def _umask() -> int:
    """The process umask (read without changing it for longer than the call)."""
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _writable_ancestor(folder: Path, given: str, what: str) -> None:
    """Refuse when the folder that would hold ``folder``'s new entries cannot be written.

    Walks up to the nearest existing ancestor: it must be a folder this process may create
    entries in (missing folders below it are created by the writer).
    """
    probe = folder
    while not os.path.lexists(probe):
        if probe.parent == probe:
            break
        probe = probe.parent
    if not os.path.isdir(probe):
        raise FileAccessError(
            f"cannot write {what} {given!r}: {_text(probe)!r} is not a folder", path=given
        )
    if not os.access(probe, os.W_OK | os.X_OK):
        raise FileAccessError(
            f"cannot write {what} {given!r}: no permission to create files in {_text(probe)!r}",
            path=given,
        )


def _make_parents(folder: Path) -> list[Path]:
    """Create ``folder`` and its missing parents; return those created, deepest last."""
    missing: list[Path] = []
    probe = folder
    while not os.path.lexists(probe) and probe.parent != probe:
        missing.append(probe)
        probe = probe.parent
    created: list[Path] = []
    try:
        for p in reversed(missing):
            os.mkdir(p)
            created.append(p)
    except BaseException:
        _remove_made(created)
        raise
    return created


def _remove_made(created: list[Path]) -> None:
    """Remove the (still empty) folders :func:`_make_parents` created, deepest first."""
    for p in reversed(created):
        with contextlib.suppress(OSError):
            os.rmdir(p)


def _resolve_link(p: Path, given: str, what: str, kind_of: str) -> Path:
    """``p`` with a final symbolic link followed; a link to nothing is refused."""
    if not os.path.islink(p):
        return p
    target = Path(os.path.realpath(p))
    if not os.path.exists(target):
        raise FileAccessError(
            f"cannot write {what} {given!r}: it is a link to {_text(target)!r}, which does not "
            f"exist (not a {kind_of})",
            path=given,
        )
    return target


# --------------------------------------------------------------------------- files


def check_output_file(path: str | os.PathLike[str]) -> Path:
    """Check that a file may be written at ``path``; return the file that will be replaced.

    Call it before the work that produces the file, so that a bad destination fails at once.
    A link is followed (its target is rewritten, the link kept).

    Raises
    ------
    ConfigError
        ``path`` is not a path (None, a number, ...), is empty or holds a NUL byte.
    FileAccessError
        ``path`` is a folder, a device or pipe, a link to nothing, or its folder cannot be
        created or written.
    """
    from ._io import as_path

    p = as_path(path, what="output file")
    given = _text(p)
    dest = _resolve_link(p, given, "output file", "file")
    if os.path.lexists(dest):
        mode = os.stat(dest).st_mode
        if stat.S_ISDIR(mode):
            raise FileAccessError(
                f"cannot write {given!r}: it is a folder; give a file name", path=given
            )
        if not stat.S_ISREG(mode):
            raise FileAccessError(
                f"cannot write {given!r}: it is not a regular file (a device, pipe or socket), "
                "and andar replaces files by renaming a new one over them",
                path=given,
            )
    _writable_ancestor(Path(os.path.abspath(dest)).parent, given, "file")
    return dest


@contextlib.contextmanager
def atomic_open(path: str | os.PathLike[str]) -> Iterator[BinaryIO]:
    """Open a temporary file beside ``path`` for binary writing; rename it over ``path`` on success.

    On any exception (an interrupt included) the temporary file is removed and ``path`` is
    untouched. The file gets the permissions a plain ``open(path, "wb")`` would (0666 less the
    umask), not ``mkstemp``'s private 0600. Missing folders are created (and removed again if
    the write fails). See :func:`check_output_file` for what is refused.
    """
    dest = check_output_file(path)
    given = _text(path)
    created: list[Path] = []
    tmp: str | None = None
    try:
        try:
            # An interrupt while the file is being made waits until ``tmp`` is known and its
            # descriptor owned, and then lands inside this ``try``, whose handler removes it.
            with commit_section():
                created = _make_parents(dest.parent)
                fd, tmp = tempfile.mkstemp(prefix=f".{dest.name}.", suffix=".tmp", dir=dest.parent)
                fh = os.fdopen(fd, "wb")
        except (OSError, ValueError) as exc:
            raise _cannot_write(given, exc) from None
        with fh:
            yield fh
            fh.flush()
            os.fchmod(fh.fileno(), 0o666 & ~_umask())
            os.fsync(fh.fileno())
        os.replace(tmp, dest)
    except BaseException as exc:
        if tmp is not None:
            with contextlib.suppress(FileNotFoundError):
                os.unlink(tmp)
        _remove_made(created)
        if isinstance(exc, OSError):
            raise _cannot_write(given, exc) from exc
        raise


# --------------------------------------------------------------------------- signed folders


def _sha256_file(path: Path, size: int | None = None) -> str:
    """sha256 of ``path``'s bytes (at most ``size + 1`` of them when ``size`` is given)."""
    h = hashlib.sha256()
    left = None if size is None else size + 1
    with open(path, "rb") as fh:
        while left is None or left > 0:
            chunk = fh.read(_CHUNK if left is None else min(_CHUNK, left))
            if not chunk:
                break
            h.update(chunk)
            if left is not None:
                left -= len(chunk)
    return h.hexdigest()


def _signature(kind: str | None, files: list[dict[str, Any]]) -> str:
    canonical = json.dumps({"kind": kind, "files": files}, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(canonical.encode("utf-8")).hexdigest()


def _walk(root: Path) -> Iterator[tuple[str, os.stat_result, bool]]:
    """``(relative posix path, lstat, is_folder)`` for everything under ``root`` (not ``root``),
    links not followed; the top-level marker is left out."""
    stack = [root]
    while stack:
        folder = stack.pop()
        with os.scandir(folder) as it:
            entries = sorted(it, key=lambda e: e.name)
        for entry in entries:
            p = Path(entry.path)
            rel = p.relative_to(root).as_posix()
            if rel == OUTPUT_MARKER:
                continue
            st = entry.stat(follow_symlinks=False)
            is_folder = stat.S_ISDIR(st.st_mode)
            yield rel, st, is_folder
            if is_folder:
                stack.append(p)


def _write_marker(folder: Path, kind: str | None) -> None:
    """Sign the finished output in ``folder``: list every file with its sha256 and size."""
    files: list[dict[str, Any]] = []
    for rel, st, is_folder in _walk(folder):
        if is_folder:
            continue
        if not stat.S_ISREG(st.st_mode):
            raise FileAccessError(
                f"cannot sign the output in {_text(folder)!r}: {rel!r} is not a regular file",
                path=_text(folder),
            )
        files.append({"path": rel, "sha256": _sha256_file(folder / rel), "size": st.st_size})
    files.sort(key=lambda f: f["path"])
    doc = {
        "format": OUTPUT_FORMAT,
        "format_version": OUTPUT_FORMAT_VERSION,
        "kind": kind,
        "files": files,
        "signature": _signature(kind, files),
    }
    # A plain write: the folder is private until it is renamed into place.
    with open(folder / OUTPUT_MARKER, "w", encoding="utf-8") as fh:
        fh.write(json.dumps(doc, indent=1, sort_keys=True) + "\n")


def _read_marker(folder: Path) -> tuple[dict[str, Any] | None, str]:
    """The marker's document, or None and why it is not a usable marker."""
    from ._io import load_json

    marker = folder / OUTPUT_MARKER
    if not os.path.lexists(marker):
        return (
            None,
            f"it holds files but no {OUTPUT_MARKER!r}, which andar writes into every output",
        )
    if not stat.S_ISREG(os.lstat(marker).st_mode):
        return None, f"its {OUTPUT_MARKER!r} is not a plain file"
    try:
        doc = load_json(marker, what="output marker")  # at most MAX_CONFIG_FILE_BYTES
    except AndarError as exc:
        return None, f"its {OUTPUT_MARKER!r} is unreadable ({exc})"
    files = doc.get("files") if isinstance(doc, dict) else None
    ok = (
        isinstance(doc, dict)
        and doc.get("format") == OUTPUT_FORMAT
        and isinstance(files, list)
        and all(
            isinstance(f, dict)
            and isinstance(f.get("path"), str)
            and isinstance(f.get("sha256"), str)
            and isinstance(f.get("size"), int)
            for f in files
        )
    )
    if not ok or not isinstance(doc, dict) or not isinstance(files, list):
        return None, f"its {OUTPUT_MARKER!r} is not an andar output marker"
    if doc.get("signature") != _signature(doc.get("kind"), files):
        return None, f"its {OUTPUT_MARKER!r} does not match its own signature (edited?)"
    return doc, ""


def _read_only(st: os.stat_result) -> bool:
    # The owner's write bit, not os.access: root may write anywhere, but a folder whose owner
    # took the write bit away is one its owner asked to keep.
    return not st.st_mode & stat.S_IWUSR


_NOT_OURS = (
    "a non-empty folder that is not an unchanged previous andar output ({}); delete it "
    "yourself or choose an empty or new folder"
)
_READ_ONLY = "{} read-only; make it writable (chmod -R u+w) or choose another folder"


def _output_problem(folder: Path, kind: str | None) -> str | None:
    """Why the existing, non-empty ``folder`` may not be replaced, as the end of a refusal
    (None: it is an unchanged previous output of this ``kind``)."""
    doc, why = _read_marker(folder)
    if doc is None:
        return _NOT_OURS.format(why)
    if kind is not None and doc.get("kind") != kind:
        return _NOT_OURS.format(f"it holds andar's {doc.get('kind')!r} output, not a {kind!r} one")
    listed = {f["path"]: f for f in doc["files"]}
    seen: set[str] = set()
    changed = None
    for rel, st, is_folder in _walk(folder):
        if _read_only(st):
            return _READ_ONLY.format(f"{rel!r} in it is")
        if changed is not None or is_folder:
            continue
        entry = listed.get(rel)
        if not stat.S_ISREG(st.st_mode):
            changed = f"{rel!r} in it is a link or special file that andar did not write"
        elif entry is None:
            changed = f"{rel!r} was added to it after andar wrote it"
        elif st.st_size != entry["size"]:
            changed = f"{rel!r} in it was changed after andar wrote it"
        seen.add(rel)
    missing = sorted(set(listed) - seen)
    if changed is None and missing:
        changed = f"{missing[0]!r} was removed from it after andar wrote it"
    for rel, entry in sorted(listed.items()):
        if changed is not None:
            break
        if _sha256_file(folder / rel, entry["size"]) != entry["sha256"]:
            changed = f"{rel!r} in it was changed after andar wrote it"
    return None if changed is None else _NOT_OURS.format(changed)


def _non_empty(folder: Path) -> bool:
    with os.scandir(folder) as it:
        return any(True for _ in it)


def _under(inner: str, outer: str) -> bool:
    return inner == outer or inner.startswith(outer.rstrip(os.sep) + os.sep)


def check_output_dir(path: str | os.PathLike[str], *, kind: str | None = None) -> Path:
    """Check that ``path`` may become (or be replaced by) an output folder; return the folder.

    Commands call it before their work starts; :func:`atomic_dir` calls it again when it opens
    and once more just before it swaps the new folder in (the folder may have changed while the
    work ran). A link is followed: its target is replaced and the link kept.

    Parameters
    ----------
    path : path-like
        The output folder as the user gave it.
    kind : str, optional
        What the output is (``"demo"``, ``"bundle"``); a previous output of another kind is
        not replaced.

    Returns
    -------
    Path
        The absolute folder that will be written, links resolved.

    Raises
    ------
    ConfigError
        ``path`` is not a path, is empty or holds a NUL byte.
    FileAccessError
        ``path`` is a file, device or link to nothing; is the current folder or holds it; is a
        mount point; is a non-empty folder that is not a previous andar output of this kind,
        or one changed since andar wrote it; is (or holds) something read-only; or its parent
        cannot be written. The message says which.
    """
    from ._io import as_path

    p = as_path(path, what="output folder")
    given = _text(p)
    link = _resolve_link(Path(os.path.abspath(p)), given, "output folder", "folder")
    dest = Path(os.path.realpath(link))
    with contextlib.suppress(OSError):
        cwd = os.path.realpath(os.getcwd())
        if _under(cwd, str(dest)):
            where = "is the current folder" if cwd == str(dest) else "holds the current folder"
            raise FileAccessError(
                f"refusing to write output folder {given!r}: it {where}, and an output folder "
                "is replaced whole; give a new folder (e.g. --out andar_out)",
                path=given,
            )
    if os.path.lexists(dest):
        st = os.stat(dest)
        if not stat.S_ISDIR(st.st_mode):
            raise FileAccessError(f"cannot write {given!r}: exists and is not a folder", path=given)
        if os.path.ismount(dest):
            raise FileAccessError(
                f"refusing to replace {given!r}: it is a mount point, which cannot be replaced "
                "by a rename; give a folder inside it",
                path=given,
            )
        if _read_only(st) or not os.access(dest, os.W_OK | os.X_OK):
            raise FileAccessError(
                f"refusing to replace {given!r}: {_READ_ONLY.format('it is')}", path=given
            )
        try:
            problem = _output_problem(dest, kind) if _non_empty(dest) else None
        except OSError as exc:
            raise _cannot_write(given, exc) from None
        if problem is not None:
            raise FileAccessError(f"refusing to replace {given!r}: {problem}", path=given)
    _writable_ancestor(dest.parent, given, "output folder")
    return dest


def _swap(tmp: Path, dest: Path, given: str) -> None:
    """Rename ``tmp`` to ``dest``, moving a previous ``dest`` aside and deleting it after."""
    old: Path | None = None
    try:
        os.chmod(tmp, 0o777 & ~_umask())
        if os.path.lexists(dest):
            old = dest.with_name(f".{dest.name}.old.{os.getpid()}.{secrets.token_hex(4)}")
            os.replace(dest, old)
        try:
            os.replace(tmp, dest)
        except BaseException:
            if old is not None:
                os.replace(old, dest)
                old = None
            raise
    except OSError as exc:
        raise _cannot_write(given, exc) from exc
    if old is not None:
        try:
            shutil.rmtree(old)
        except OSError as exc:
            raise FileAccessError(
                f"wrote {given!r}, but could not delete the previous output moved to "
                f"{_text(old)!r}: {_reason(exc)}",
                path=_text(old),
            ) from None


@contextlib.contextmanager
def atomic_dir(path: str | os.PathLike[str], *, kind: str | None = None) -> Iterator[Path]:
    """Yield a temporary folder beside ``path``; on success it replaces ``path`` whole.

    The destination is checked first (:func:`check_output_dir`: only a new or empty folder, or
    an unchanged previous andar output of the same ``kind``, is replaced). The new folder is
    signed (:data:`OUTPUT_MARKER`), checked again, and swapped in: the old folder is moved
    aside and deleted only after the new one is in place, inside :func:`commit_section`. A
    failure at any point — an exception or an interrupt — leaves either the old folder or the
    new one, and no temporary folder (nor the parents created for it). The folder gets a plain
    ``mkdir``'s permissions (0777 less the umask).

    Raises
    ------
    FileAccessError
        See :func:`check_output_dir`; also when the folder cannot be written.
    """
    dest = check_output_dir(path, kind=kind)
    given = _text(path)
    created: list[Path] = []
    tmp: Path | None = None
    try:
        try:
            # An interrupt while the folder is being made waits until ``tmp`` is known, and
            # then lands inside this ``try``, whose handler removes it.
            with commit_section():
                created = _make_parents(dest.parent)
                tmp = Path(
                    tempfile.mkdtemp(prefix=f".{dest.name}.", suffix=".tmp", dir=dest.parent)
                )
        except (OSError, ValueError) as exc:
            raise _cannot_write(given, exc) from None
        yield tmp
        try:
            _write_marker(tmp, kind)
        except OSError as exc:
            raise _cannot_write(given, exc) from None
        if check_output_dir(path, kind=kind) != dest:
            raise FileAccessError(f"{given!r} now points elsewhere; nothing written", path=given)
        with commit_section():
            _swap(tmp, dest, given)
    except BaseException:
        if tmp is not None:
            shutil.rmtree(tmp, ignore_errors=True)
        _remove_made(created)
        raise


def write_folder(
    path: str | os.PathLike[str], files: Mapping[str, bytes], *, kind: str | None = None
) -> Path:
    """Write ``files`` (name → bytes) as the folder ``path``, one set replacing the old whole.

    A kill or a failure between two files leaves the previous folder, never files of two runs
    (:func:`atomic_dir`, with the same checks and ``kind``).
    """
    with atomic_dir(path, kind=kind) as tmp:
        for name, data in files.items():
            _write_file(tmp / name, data)
    return Path(path)


def _write_file(path: Path, data: bytes) -> None:
    with atomic_open(path) as fh:
        fh.write(data)
