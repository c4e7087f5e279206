"""Creating the headless EGL context, with what the native libraries print folded into errors.

libEGL and Mesa write their own diagnostics straight to file descriptor 2 (``libEGL warning:
egl: failed to create dri2 screen`` with ``GALLIUM_DRIVER=bogus``, for instance), before
andar's own error. While the context is created that descriptor points at a temporary file:
on failure what the libraries said becomes part of the one :class:`~andar_py.errors.RenderError`
message (the CLI prints one line); on success it is written to the real stderr unchanged, so
nothing is hidden.

The redirection is process-wide for its duration (a few milliseconds): anything another thread
writes to stderr meanwhile is held and written out with it.
"""

from __future__ import annotations

import contextlib
import os
import sys
import tempfile
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

import moderngl

from ...errors import RenderError

__all__ = ["EGL_INSTALL", "create_context", "native_stderr"]

#: How to get a working EGL driver on Debian/Ubuntu (Mesa's EGL and its llvmpipe driver).
EGL_INSTALL = "apt-get install libegl-mesa0 libgl1-mesa-dri"
#: Environment variables that make Mesa's loader pick a driver other than the default one.
DRIVER_VARIABLES = ("GALLIUM_DRIVER", "MESA_LOADER_DRIVER_OVERRIDE", "EGL_PLATFORM")
NATIVE_OUTPUT_BYTES = 64 * 1024  # bytes of native output kept (a failing EGL prints ~100)
NATIVE_MESSAGE_CHARS = 400  # characters of it quoted in the error message


@dataclass
class NativeOutput:
    """What file descriptor 2 received inside :func:`native_stderr` (filled when it exits)."""

    raw: bytes = b""

    @property
    def lines(self) -> list[str]:
        """Its distinct non-empty lines, in order."""
        seen: list[str] = []
        for line in self.raw.decode("utf-8", "replace").splitlines():
            line = line.strip()
            if line and line not in seen:
                seen.append(line)
        return seen

    def summary(self) -> str:
        """The lines joined with ``"; "``, at most NATIVE_MESSAGE_CHARS characters."""
        text = "; ".join(self.lines)
        if len(text) > NATIVE_MESSAGE_CHARS:
            text = text[: NATIVE_MESSAGE_CHARS - 3] + "..."
        return text


@contextlib.contextmanager
def native_stderr(out: NativeOutput | None = None) -> Iterator[NativeOutput]:
    """Send file descriptor 2 to a temporary file for the block; yield what it received.

    ``out`` (a new :class:`NativeOutput` by default) is filled when the block exits. Where
    descriptor 2 cannot be duplicated (closed) or no temporary file can be made, the block
    runs with nothing captured.
    """
    out = NativeOutput() if out is None else out
    with contextlib.suppress(Exception):  # a replaced sys.stderr may not flush
        sys.stderr.flush()
    saved, sink = -1, None
    try:
        saved = os.dup(2)
        sink = tempfile.TemporaryFile()
    except OSError:
        if saved >= 0:
            os.close(saved)
        saved = -1
    if sink is None or saved < 0:
        yield out
        return
    try:
        os.dup2(sink.fileno(), 2)
        try:
            yield out
        finally:
            os.dup2(saved, 2)
            sink.seek(0)
            out.raw = sink.read(NATIVE_OUTPUT_BYTES)
    finally:
        os.close(saved)
        sink.close()


def _fix_hint() -> str:
    hint = f"install Mesa's EGL and software driver (Debian/Ubuntu: '{EGL_INSTALL}')"
    chosen = [f"{n} (now {os.environ[n]!r})" for n in DRIVER_VARIABLES if n in os.environ]
    if chosen:
        hint += f" and unset {', '.join(chosen)}"
    return hint


def create_context() -> Any:
    """A new standalone moderngl context over EGL (Mesa llvmpipe when there is no GPU).

    Raises
    ------
    RenderError
        No context could be created: the message holds moderngl's reason, what libEGL /
        Mesa printed, and how to fix it.
    """
    native = NativeOutput()
    try:
        with native_stderr(native):
            ctx = moderngl.create_standalone_context(backend="egl")  # type: ignore[arg-type]
    except Exception as exc:  # moderngl and glcontext raise plain Exceptions
        said = native.summary()
        reason = " ".join(str(exc).split()) or type(exc).__name__
        raise RenderError(
            f"no EGL OpenGL context could be created ({reason}"
            + (f"; the EGL driver said: {said}" if said else "")
            + f"); {_fix_hint()}"
        ) from exc
    if native.raw:
        with contextlib.suppress(OSError):
            os.write(2, native.raw)
    return ctx
