"""Atomic output: every file andar_py writes goes to a temporary name and is renamed.

A failure (an exception, a kill) midway leaves the previous file intact and no
half-written file under the final name. ``os.replace`` is atomic on POSIX and
Windows when source and destination are on the same file system, which is why
the temporary file is created in the destination's own folder.
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any, BinaryIO

from .errors import FileAccessError, FormatError

__all__ = [
    "atomic_dir",
    "atomic_open",
    "is_dir",
    "is_file",
    "write_bytes_atomic",
    "write_json_atomic",
    "write_png_atomic",
    "write_text_atomic",
]


def is_file(path: str | os.PathLike[str]) -> bool:
    """``Path(path).is_file()``, with unusable names (too long, NUL bytes) counting as absent.

    Python's own probe raises for ``ENAMETOOLONG`` and embedded NULs; a user-supplied name
    that cannot exist should end in the caller's "not found" error, not a traceback.
    """
    try:
        return Path(path).is_file()
    except (OSError, ValueError):
        return False


def is_dir(path: str | os.PathLike[str]) -> bool:
    """``Path(path).is_dir()``, with unusable names counting as absent (see :func:`is_file`)."""
    try:
        return Path(path).is_dir()
    except (OSError, ValueError):
        return False


def _cannot_write(dest: Path, exc: Exception) -> FileAccessError:
    return FileAccessError(f"cannot write {str(dest)!r}: {getattr(exc, 'strerror', None) or exc}")


def _umask() -> int:
    """The process umask (read without changing it for longer than the call)."""
    mask = os.umask(0)
    os.umask(mask)
    return mask


@contextlib.contextmanager
def atomic_open(path: str | os.PathLike[str]) -> Iterator[BinaryIO]:
    """Open a temporary file beside ``path`` for binary writing; rename it over ``path`` on success.

    On any exception the temporary file is removed and ``path`` is untouched. The file gets
    the permissions a plain ``open(path, "wb")`` would (0666 less the umask), not
    ``mkstemp``'s private 0600.
    """
    dest = Path(path)
    try:
        dest.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{dest.name}.", suffix=".tmp", dir=dest.parent)
    except (OSError, ValueError) as exc:
        raise _cannot_write(dest, exc) from None
    try:
        with os.fdopen(fd, "wb") as fh:
            yield fh
            fh.flush()
            os.fchmod(fh.fileno(), 0o666 & ~_umask())
            os.fsync(fh.fileno())
        os.replace(tmp, dest)
    except BaseException as exc:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        if isinstance(exc, OSError):
            raise _cannot_write(dest, exc) from exc
        raise


def write_bytes_atomic(path: str | os.PathLike[str], data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically and return the path."""
    with atomic_open(path) as fh:
        fh.write(data)
    return Path(path)


def write_text_atomic(path: str | os.PathLike[str], text: str) -> Path:
    """Write UTF-8 ``text`` to ``path`` atomically and return the path."""
    return write_bytes_atomic(path, text.encode("utf-8"))


def write_json_atomic(path: str | os.PathLike[str], obj: Any, *, indent: int = 2) -> Path:
    """Write ``obj`` as JSON to ``path`` atomically and return the path."""
    return write_text_atomic(path, json.dumps(obj, indent=indent, sort_keys=False) + "\n")


def write_png_atomic(path: str | os.PathLike[str], image: Any) -> Path:
    """Encode ``image`` ((H, W) or (H, W, 3|4) uint8, BGR(A)) as PNG and write it atomically."""
    import cv2
    import numpy as np

    arr = np.ascontiguousarray(image)
    if (
        arr.dtype != np.uint8
        or arr.ndim not in (2, 3)
        or (arr.ndim == 3 and arr.shape[2] not in (1, 3, 4))
    ):
        raise FormatError(
            f"cannot write {str(path)!r} as PNG: expected (H, W[, 3|4]) uint8, "
            f"got shape {arr.shape!r} dtype {arr.dtype!s}"
        )
    ok, buf = cv2.imencode(".png", arr)
    if not ok:
        raise FormatError(f"OpenCV could not encode {str(path)!r} as PNG")
    return write_bytes_atomic(path, buf.tobytes())


def _non_empty(folder: Path) -> bool:
    try:
        return any(folder.iterdir())
    except OSError as exc:
        raise _cannot_write(folder, exc) from None


@contextlib.contextmanager
def atomic_dir(path: str | os.PathLike[str], *, marker: str | None = None) -> Iterator[Path]:
    """Yield a temporary folder beside ``path``; on success it replaces ``path`` whole.

    An existing ``path`` is moved aside and deleted only after the new folder is in
    place, so a failure at any point leaves either the old folder or the new one, and no
    temporary folder. The folder gets a plain ``mkdir``'s permissions (0777 less the umask).

    Parameters
    ----------
    path : path-like
        The output folder.
    marker : str, optional
        A file every output of this kind holds (e.g. ``"manifest.json"``). An existing
        non-empty ``path`` without it is not a previous output and is refused, so that
        ``--out ~/Documents`` by mistake cannot replace a user's folder.

    Raises
    ------
    FileAccessError
        ``path`` exists and is not a folder, is a folder that is not a previous output,
        or cannot be written.
    """
    dest = Path(path)
    if os.path.lexists(dest) and not is_dir(dest):
        raise FileAccessError(f"cannot write {str(dest)!r}: exists and is not a folder")
    if marker is not None and is_dir(dest) and _non_empty(dest):
        if not is_file(dest / marker):
            raise FileAccessError(
                f"refusing to replace {str(dest)!r}: a non-empty folder that is not a previous "
                f"output (it has no {marker!r}); choose an empty or new folder"
            )
    try:
        dest.parent.mkdir(parents=True, exist_ok=True)
        tmp = Path(tempfile.mkdtemp(prefix=f".{dest.name}.", suffix=".tmp", dir=dest.parent))
    except (OSError, ValueError) as exc:
        raise _cannot_write(dest, exc) from None
    try:
        yield tmp
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    old: Path | None = None
    try:
        os.chmod(tmp, 0o777 & ~_umask())
        if dest.exists():
            old = dest.with_name(f".{dest.name}.old.{os.getpid()}")
            os.replace(dest, old)
        os.replace(tmp, dest)
    except BaseException as exc:
        if old is not None:
            os.replace(old, dest)
        shutil.rmtree(tmp, ignore_errors=True)
        if isinstance(exc, OSError):
            raise _cannot_write(dest, exc) from exc
        raise
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)
