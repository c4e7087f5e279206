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
"""

from __future__ import annotations

import argparse
import importlib
import json
import os
import sys
from collections.abc import Sequence
from importlib.metadata import entry_points
from types import ModuleType
from typing import Any, NoReturn

from .errors import AndarError

__all__ = ["build_parser", "main"]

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
        _fail(f"{self.prog}: error: {message}", "UsageError", message, json_mode=self.json_mode)


def _fail(
    line: str,
    etype: str,
    message: str,
    *,
    json_mode: bool,
    fields: dict[str, Any] | None = None,
) -> NoReturn:
    if json_mode:
        error = {"type": etype, "message": message, **(fields or {})}
        print(json.dumps({"error": error}), flush=True)
    # One line whatever the message holds (str.splitlines also splits on \r, \x0b, \u2028...).
    print(" ".join(line.splitlines()), file=sys.stderr, flush=True)
    raise SystemExit(2)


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


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``andar`` console script; returns the exit status."""
    args_list = list(sys.argv[1:] if argv is None else argv)
    json_mode = "--json" in args_list
    _Parser.json_mode = json_mode
    parser = build_parser()
    try:
        args = parser.parse_args(args_list)
        return int(args._run(args) or 0)
    except SystemExit as exc:
        return int(exc.code) if isinstance(exc.code, int) else 2
    except AndarError as exc:
        cmd = args_list[0] if args_list else "andar"
        try:
            _fail(
                f"andar {cmd}: error: {exc}",
                type(exc).__name__,
                str(exc),
                json_mode=json_mode,
                fields=exc.fields(),
            )
        except SystemExit:
            return 2
    except BrokenPipeError:
        # The reader went away (``andar track --json ... | head``): stop quietly, as a
        # process killed by SIGPIPE would, without a traceback when Python flushes stdout.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 128 + 13
    except OSError as exc:
        # Last line of defence: the library turns file errors into AndarErrors, but a
        # reading or writing failure the OS reports must still be one line, not a traceback.
        cmd = args_list[0] if args_list else "andar"
        where = f"{exc.filename!r}: " if exc.filename else ""
        try:
            _fail(
                f"andar {cmd}: error: {where}{exc.strerror or exc}",
                "FileAccessError",
                f"{where}{exc.strerror or exc}",
                json_mode=json_mode,
            )
        except SystemExit:
            return 2
    except KeyboardInterrupt:
        print("andar: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
