"""The ``andar`` command: a thin dispatcher over subcommand modules.

Each subcommand is a module exposing ``HELP: str``, ``add_arguments(parser)``
and ``run(args) -> int``. They are discovered through the ``andar.commands``
entry-point group, so ``android_bridge`` adds ``andar bundle`` without
``andar_py`` importing it. Every subcommand accepts ``--json``.

Exit status: 0 success, 1 a check failed (e.g. ``andar validate`` found an
invalid shader), 2 a usage error or any :class:`~andar_py.errors.AndarError`,
printed as one line on stderr (and, with ``--json``, as
``{"error": {"type": ..., "message": ..., "path"?, "key"?, "value"?}}`` on stdout, with the
error's fields that are set; a ``ProfileViolation`` has ``rule``, ``call`` and ``profile``).
130 after SIGINT, 143 after SIGTERM and 129 after SIGHUP: each unwinds the command like a
``KeyboardInterrupt`` — every ``finally`` and context manager runs, so no temporary file,
output folder or glslang scratch folder is left — and prints one line.

What :func:`main` sets for the whole process, so that the one-line promise holds:

- stdout and stderr never fail on encoding (``PYTHONIOENCODING=ascii``, ``LC_ALL=C``): what
  the stream's encoding cannot hold is written as backslash escapes;
- the native libraries' own logging is turned down unless the user set it
  (:data:`NATIVE_LOG_LEVELS`: OpenCV, OpenCV's FFmpeg backend, Mesa's EGL), so that they do
  not print their lines before andar's error.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import json
import os
import signal
import sys
import threading
from collections.abc import Iterator, Sequence
from importlib.metadata import entry_points
from types import FrameType, ModuleType
from typing import Any, NoReturn

from ._atomic import raise_after_commit
from .errors import AndarError, printable_path

__all__ = ["NATIVE_LOG_LEVELS", "build_parser", "main"]

#: Environment settings applied (unless already set) before any native library loads:
#: OpenCV's log (``utils/logger.cpp``: SILENT ... VERBOSE), OpenCV's FFmpeg backend
#: (``cap_ffmpeg_impl.hpp``, an ``av_log`` level: 8 = AV_LOG_FATAL) and Mesa's libEGL
#: (``egllog.c``: fatal, warning, info, debug). Their messages repeat what andar's error says.
NATIVE_LOG_LEVELS = {
    "OPENCV_LOG_LEVEL": "FATAL",
    "OPENCV_FFMPEG_LOGLEVEL": "8",
    "EGL_LOG_LEVEL": "fatal",
}

#: Exit status after each stop signal: 128 + the signal's number, as a shell reports it.
_STOP_SIGNALS = {"SIGINT": 130, "SIGTERM": 143, "SIGHUP": 129}

# Used when the package is imported from a source tree that was never installed
# (no entry-point metadata); android_bridge's commands need the installed metadata.
_BUILTIN = {
    name: f"andar_py.commands.{name}"
    for name in ("demo", "track", "render", "validate", "bench", "devices")
}


class _Parser(argparse.ArgumentParser):
    """ArgumentParser whose errors are one line (and JSON with --json), exit 2.

    ``json_mode`` is set by :func:`main` from the argv it was given (not ``sys.argv``,
    which differs when ``main`` is called from Python) and shared with the subparsers.
    """

    json_mode = False

    def error(self, message: str) -> NoReturn:
        raise SystemExit(
            _report(f"{self.prog}: error: {message}", "UsageError", message, self.json_mode, {})
        )


def _report(line: str, etype: str, message: str, json_mode: bool, fields: dict[str, Any]) -> int:
    """Print an error as one stderr line (and the JSON object with ``json_mode``); return 2."""
    if json_mode:
        error = {"type": etype, "message": message, **fields}
        print(json.dumps({"error": error}), flush=True)
    # One line whatever the message holds (str.splitlines also splits on \r, \x0b, \u2028...).
    print(" ".join(line.splitlines()), file=sys.stderr, flush=True)
    return 2


def _commands() -> dict[str, str]:
    found = {ep.name: ep.value for ep in entry_points(group="andar.commands")}
    return found or dict(_BUILTIN)


def _load(name: str, target: str) -> ModuleType | None:
    try:
        return importlib.import_module(target)
    except ModuleNotFoundError as exc:
        # A command whose module is absent (e.g. a trimmed install) is left out, not fatal.
        if exc.name and target.startswith(exc.name):
            return None
        raise


def build_parser() -> argparse.ArgumentParser:
    """Build the full ``andar`` parser from the discovered subcommands."""
    parser = _Parser(prog="andar", description=__doc__.splitlines()[0] if __doc__ else None)
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for name, target in sorted(_commands().items()):
        mod = _load(name, target)
        if mod is None:
            continue
        p = sub.add_parser(
            name, help=getattr(mod, "HELP", ""), description=getattr(mod, "HELP", "")
        )
        p.add_argument("--json", action="store_true", help="machine-readable JSON output")
        mod.add_arguments(p)
        p.set_defaults(_run=mod.run)
    return parser


class _Stopped(KeyboardInterrupt):
    """Raised in the main thread by a stop signal (SIGTERM, SIGHUP, SIGINT), to unwind."""

    def __init__(self, signame: str) -> None:
        super().__init__(signame)
        self.signame = signame


class _Signals:
    """The stop signals' state during one :func:`main` call."""

    def __init__(self) -> None:
        self.fired: str | None = None
        self.done = False

    def handler(self, signum: int, frame: FrameType | None) -> None:
        if self.fired is not None or self.done:
            return  # one unwind at a time; after the command, nothing is left to stop
        self.fired = signal.Signals(signum).name
        raise_after_commit(_Stopped(self.fired))


@contextlib.contextmanager
def _stop_signals_unwind(state: _Signals, *, owns_process: bool) -> Iterator[None]:
    """Turn SIGINT, SIGTERM and SIGHUP into :class:`_Stopped` while the command runs.

    Python's default SIGTERM and SIGHUP handling kills the process on the spot, skipping every
    ``finally``; raising instead unwinds it as Ctrl-C does. The first signal is raised through
    :func:`andar_py._io.raise_after_commit` (so a folder being swapped into place is finished,
    not cut in half); later ones are ignored while that unwinding cleans up. Afterwards the
    previous handlers are restored — unless ``main`` owns the process (the ``andar`` script),
    which then ignores stop signals for the few milliseconds left until it exits, so that the
    interpreter's own clean-up (the validator's scratch folder) is not cut short either.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous: dict[signal.Signals, Any] = {}
    for name in _STOP_SIGNALS:
        sig = getattr(signal, name, None)
        if sig is not None:
            previous[sig] = signal.signal(sig, state.handler)
    try:
        yield
    finally:
        for sig, old in previous.items():
            signal.signal(sig, signal.SIG_IGN if owns_process else old)


@contextlib.contextmanager
def _safe_streams() -> Iterator[None]:
    """stdout / stderr that escape what their encoding cannot hold, instead of raising."""
    changed = []
    for stream in (sys.stdout, sys.stderr):
        reconfigure = getattr(stream, "reconfigure", None)
        errors = getattr(stream, "errors", None)
        if reconfigure is None or errors in ("backslashreplace", "replace", "namereplace"):
            continue
        with contextlib.suppress(Exception):  # a stream that cannot be reconfigured is kept
            reconfigure(errors="backslashreplace")
            changed.append((reconfigure, errors))
    try:
        yield
    finally:
        for reconfigure, errors in changed:
            with contextlib.suppress(Exception):
                reconfigure(errors=errors)


def _quiet_native_logging() -> None:
    """Apply :data:`NATIVE_LOG_LEVELS` (a value the user set is kept)."""
    for name, value in NATIVE_LOG_LEVELS.items():
        os.environ.setdefault(name, value)
    cv2 = sys.modules.get("cv2")
    if cv2 is not None and os.environ["OPENCV_LOG_LEVEL"] == NATIVE_LOG_LEVELS["OPENCV_LOG_LEVEL"]:
        # Imported before main ran (main called from Python): the variable was read already.
        with contextlib.suppress(Exception):
            cv2.utils.logging.setLogLevel(cv2.utils.logging.LOG_LEVEL_FATAL)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``andar`` console script; returns the exit status.

    Called without ``argv`` (as the script calls it) ``main`` owns the process: after the
    command it ignores stop signals until the process exits. Called with ``argv`` (from
    Python), it restores the caller's signal handlers and stream settings before returning.
    """
    args_list = list(sys.argv[1:] if argv is None else argv)
    _quiet_native_logging()
    state = _Signals()
    with _stop_signals_unwind(state, owns_process=argv is None), _safe_streams():
        try:
            code = _main(args_list)
        except _Stopped as exc:
            print(f"andar: stopped by {exc.signame}", file=sys.stderr, flush=True)
            code = _STOP_SIGNALS[exc.signame]
        except KeyboardInterrupt:  # raised without our handler (main called from a thread)
            print("andar: interrupted", file=sys.stderr, flush=True)
            code = 130
        finally:
            state.done = True
    return code


def _main(args_list: list[str]) -> int:
    json_mode = "--json" in args_list
    _Parser.json_mode = json_mode
    cmd = args_list[0] if args_list else "andar"
    try:
        parser = build_parser()
        args = parser.parse_args(args_list)
        return int(args._run(args) or 0)
    except SystemExit as exc:
        return int(exc.code) if isinstance(exc.code, int) else 2
    except AndarError as exc:
        return _report(
            f"andar {cmd}: error: {exc}", type(exc).__name__, str(exc), json_mode, exc.fields()
        )
    except BrokenPipeError:
        # The reader went away (``andar track --json ... | head``): stop quietly, as a
        # process killed by SIGPIPE would, without a traceback when Python flushes stdout.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 128 + 13
    except OSError as exc:
        # Last line of defence: the library turns file errors into AndarErrors, but a
        # reading or writing failure the OS reports must still be one line, not a traceback.
        name = None if exc.filename is None else printable_path(exc.filename)
        where = f"{name!r}: " if name else ""
        message = f"{where}{exc.strerror or exc}"
        fields = {"path": name} if name else {}
        return _report(
            f"andar {cmd}: error: {message}", "FileAccessError", message, json_mode, fields
        )
    except MemoryError as exc:
        # Out of memory (e.g. under ``ulimit -v``) is one line too; the limits in
        # andar_py.limits are meant to refuse hostile inputs long before this.
        message = f"out of memory{f' ({exc})' if str(exc) else ''}"
        return _report(f"andar {cmd}: error: {message}", "MemoryError", message, json_mode, {})


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
