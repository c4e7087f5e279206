"""``andar bench tradeoffs``: run every study, write tradeoffs.md / .json / .png atomically."""

from __future__ import annotations

import importlib
import os
import sys
from collections.abc import Sequence
from pathlib import Path
from types import ModuleType
from typing import Any

from .._io import is_dir, write_json_atomic, write_png_atomic, write_text_atomic
from ..errors import ConfigError
from ._core import Progress, StudyConfig, StudyResult, StudyUnavailable

__all__ = ["STUDY_NAMES", "run_studies", "run_tradeoffs"]

#: Study modules in report order.
STUDY_NAMES: tuple[str, ...] = (
    "tracking",
    "ssbb",
    "fold",
    "cube_size",
    "thickness",
    "depth",
    "precision",
)

COMMAND = "andar bench tradeoffs --out docs"  # the documented command that makes docs/


def _module(name: str) -> ModuleType:
    return importlib.import_module(f"{__package__}.{name}")


def run_studies(
    names: Sequence[str] = STUDY_NAMES, *, quick: bool = False, progress: bool = True
) -> tuple[list[StudyResult], list[str]]:
    """Run the named studies; return their results and one line per study that could not run.

    Raises
    ------
    ConfigError
        An unknown study name.
    """
    unknown = [n for n in names if n not in STUDY_NAMES]
    if unknown:
        raise ConfigError(f"unknown study {unknown[0]!r}; expected one of {list(STUDY_NAMES)!r}")
    cfg = StudyConfig(quick=quick)
    mods = [_module(n) for n in names]
    bar = Progress(sum(m.steps(cfg) for m in mods), enabled=progress)
    cfg.progress = bar
    results: list[StudyResult] = []
    skipped: list[str] = []
    try:
        for m in mods:
            try:
                results.append(m.run(cfg))
            except StudyUnavailable as exc:
                skipped.append(f"{m.NAME}: not run ({exc})")
    finally:
        bar.close()
    return results, skipped


def run_tradeoffs(args: Any) -> int:
    """Entry of ``andar bench tradeoffs [--out DIR] [--quick] [--json]``; returns the exit status.

    Writes ``tradeoffs.md``, ``tradeoffs.json`` and ``tradeoffs.png`` into ``--out`` (default:
    the current folder), each atomically. With ``--json`` prints exactly
    ``{"studies": [{"name", "knob", "settings": [{"value", "error", "error_unit", "ms",
    "ms_model"}]}]}`` on stdout; otherwise a short summary. The progress bar goes to stderr.
    """
    from .._output import emit_json
    from . import _report

    out = Path(getattr(args, "out", None) or ".")
    quick = bool(getattr(args, "quick", False))
    as_json = bool(getattr(args, "json", False))
    names = getattr(args, "studies", None) or STUDY_NAMES
    if os.path.lexists(out) and not is_dir(out):
        raise ConfigError(f"--out {str(out)!r} exists and is not a folder")
    results, skipped = run_studies(names, quick=quick, progress=True)
    command = "andar bench tradeoffs" + (" --quick" if quick else "") + f" --out {out}"
    md = _report.render_markdown(results, command=command, quick=quick, skipped=skipped)
    doc = _report.to_json(results, full=True)
    doc["skipped"] = skipped
    doc["quick"] = quick
    write_text_atomic(out / "tradeoffs.md", md)
    write_json_atomic(out / "tradeoffs.json", doc)
    write_png_atomic(out / "tradeoffs.png", _report.render_plot(results))
    if as_json:
        emit_json(_report.to_json(results, full=False))
    else:
        summ = _report.defaults_summary(results)
        for r in results:
            row = summ[r.name]
            flags = ", ".join(
                f"{k}: {'on' if v else 'OFF'}" for k, v in row.items() if v is not None
            )
            print(f"{r.name:10s} default on the Pareto front: {flags or 'n/a'}")
        for line in skipped:
            print(line)
        print(f"wrote {out / 'tradeoffs.md'}, {out / 'tradeoffs.json'}, {out / 'tradeoffs.png'}")
    sys.stdout.flush()
    return 0
