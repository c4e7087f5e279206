"""Refuse test reads of files beside the repository.

Everything a test reads must live in this repository (or be something it wrote in a temporary
folder): a user, a packager or a downstream CI has the clone and nothing beside it. The audit
hook refuses any file or folder opened *beside* the repository — under the repository's parent
but outside the repository and outside the running Python's own installation — with a
``PermissionError`` naming the path, and records it so that the test that did it fails even if
the error was caught.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

REFUSED: list[str] = []
_EVENTS = {"open": 0, "os.listdir": 0, "os.scandir": 0}


def audit_hook(repo: Path) -> Callable[[str, tuple[Any, ...]], None]:
    """An audit hook for :func:`sys.addaudithook` guarding the folders beside ``repo``."""
    parent = str(repo.parent)
    beside = parent.rstrip(os.sep) + os.sep
    allowed = tuple(
        {str(repo) + os.sep}
        | {str(Path(p).resolve()) + os.sep for p in (sys.prefix, sys.base_prefix, sys.exec_prefix)}
    )

    def hook(event: str, args: tuple[Any, ...]) -> None:
        index = _EVENTS.get(event)
        if index is None or len(args) <= index:
            return
        target = args[index]
        if target is None or isinstance(target, int):
            return
        try:
            path = os.path.abspath(os.fsdecode(target))
        except (TypeError, ValueError):
            return
        if (path == parent or path.startswith(beside)) and not (path + os.sep).startswith(allowed):
            REFUSED.append(path)
            raise PermissionError(
                f"a test opened {path!r}, outside the repository {str(repo)!r}: vendor the file "
                "under tests/fixtures/ with its origin and licence in SOURCES.md"
            )

    return hook
