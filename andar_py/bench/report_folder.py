"""Report folders: a command's output files written as one set, replacing a previous report.

``andar bench devices --out DIR`` and ``andar bench tradeoffs --out DIR`` write their files into
a temporary folder beside ``DIR`` and swap it in whole (:func:`andar_py._io.atomic_dir`), so a
failure or a kill at any point leaves the previous report or the new one, never files of two
runs. Because the folder is replaced whole, it is checked before any work: it must be new,
empty, or a previous report of the same kind (it holds the report's marker file).
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path

from .._io import atomic_dir, write_bytes_atomic
from ..errors import FileAccessError

__all__ = ["check_report_folder", "write_report_folder"]


def _nearest_existing(path: Path) -> Path:
    p = path
    while not os.path.lexists(p) and p != p.parent:
        p = p.parent
    return p


def _writable(folder: Path) -> bool:
    """Whether we may write in ``folder``: the OS allows it, and its mode grants write to
    someone (a folder made read-only on purpose stays so, even for a superuser)."""
    return os.access(folder, os.W_OK | os.X_OK) and bool(folder.stat().st_mode & 0o222)


def check_report_folder(out: str | os.PathLike[str], *, marker: str) -> Path:
    """Refuse a report folder that cannot or must not be replaced, before any work.

    ``out`` must be a new folder, an empty one, or a previous report (it holds ``marker``);
    not a file, a symbolic link, the current folder or one above it, nor a folder that cannot
    be written.

    Parameters
    ----------
    out : path-like
        The report folder.
    marker : str
        The file every report of this kind holds (e.g. ``"tradeoffs.json"``).

    Returns
    -------
    Path
        ``out`` as given.

    Raises
    ------
    FileAccessError
        Naming ``out`` and why.
    """
    dest = Path(out)
    text = str(out)

    def refuse(why: str) -> FileAccessError:
        return FileAccessError(f"--out {text!r}: {why}", path=text)

    here = Path.cwd().resolve()
    target = dest.resolve()
    if dest.name in ("", ".", "..") or target == here or target in here.parents:
        raise refuse(
            "the report replaces its folder whole: name a folder of its own (e.g. report/), "
            "not the current folder or one above it"
        )
    if os.path.islink(dest):
        raise refuse("is a symbolic link; give the folder it points to, or a new name")
    if os.path.lexists(dest) and not dest.is_dir():
        raise refuse("exists and is not a folder")
    if dest.is_dir():
        if any(dest.iterdir()) and not (dest / marker).is_file():
            raise refuse(
                f"a non-empty folder that is not a previous report (it has no {marker!r}); "
                "choose a new or empty folder"
            )
        if not _writable(dest):
            raise refuse("is read-only")
    parent = _nearest_existing(dest.absolute().parent)
    if not parent.is_dir() or not _writable(parent):
        raise refuse(f"cannot create it: {str(parent)!r} is not a writable folder")
    return dest


def write_report_folder(
    out: str | os.PathLike[str], files: Mapping[str, bytes], *, marker: str
) -> Path:
    """Write ``files`` (name → bytes) as folder ``out``, replacing a previous report whole.

    Raises
    ------
    FileAccessError
        ``out`` is refused (:func:`check_report_folder`) or cannot be written; a previous
        report is then left as it was.
    """
    dest = check_report_folder(out, marker=marker)
    with atomic_dir(dest, marker=marker) as tmp:
        for name, data in files.items():
            write_bytes_atomic(tmp / name, data)
    return dest
