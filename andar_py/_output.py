"""Machine output shared by the command-line commands (kept out of ``cli`` so that library
modules and commands never import the dispatcher)."""

from __future__ import annotations

import json
from typing import Any

__all__ = ["emit_json"]


def emit_json(obj: Any) -> None:
    """Print one JSON object on its own line (the machine output of every subcommand)."""
    print(json.dumps(obj), flush=True)
