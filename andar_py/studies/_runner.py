"""Run the studies and write their report (``andar bench tradeoffs``) as one set of files.

:func:`run_tradeoffs` is the library's entry: plain arguments in, a :class:`Tradeoffs` out,
nothing printed. The report is one folder holding ``tradeoffs.md``, ``tradeoffs.json``,
``tradeoffs.png`` and ``tradeoffs.svg``, written into a temporary folder beside it and swapped
in whole (:func:`andar_py._io.atomic_dir`), so a failure or a kill at any point leaves the
previous report or the new one, never a mix of two runs. Everything a user can get wrong (the
folder, a device, a study name) is checked before the minutes of work start.
"""

from __future__ import annotations

import importlib
import json
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType
from typing import Any

from .._io import brief, check_output_dir, write_folder
from ..errors import ConfigError, printable_path
from ..profiles import load_profile
from . import _report, _rig
from ._core import DEVICES, StudyConfig, StudyResult

__all__ = [
    "OUTPUT_FILES",
    "STUDY_NAMES",
    "Tradeoffs",
    "check_output_folder",
    "run_studies",
    "run_tradeoffs",
    "study_steps",
    "write_tradeoffs",
]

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
#: The files of a report folder; ``tradeoffs.json`` also marks a folder as a previous report.
OUTPUT_FILES: tuple[str, ...] = ("tradeoffs.md", "tradeoffs.json", "tradeoffs.png", "tradeoffs.svg")
OUTPUT_KIND = "tradeoffs"  # the kind of andar output folder --out holds


def _module(name: str) -> ModuleType:
    return importlib.import_module(f"{__package__}.{name}")


def _names(names: Sequence[str]) -> tuple[str, ...]:
    unknown = [n for n in names if n not in STUDY_NAMES]
    if unknown:
        raise ConfigError(
            f"unknown study {brief(unknown[0])}; expected one of {list(STUDY_NAMES)!r}",
            value=unknown[0],
        )
    if not names:
        raise ConfigError("no study to run; expected some of " + repr(list(STUDY_NAMES)))
    return tuple(names)


def _devices(devices: Sequence[str]) -> tuple[str, ...]:
    """Profile names, each loaded once so an unknown one fails before any work."""
    return tuple(dict.fromkeys(load_profile(d).name for d in devices))


def study_steps(names: Sequence[str] = STUDY_NAMES, *, quick: bool = False) -> int:
    """How many steps :func:`run_studies` reports through ``on_step`` (for a progress bar)."""
    cfg = StudyConfig(quick=quick)
    return sum(_module(n).steps(cfg) for n in _names(names))


def run_studies(
    names: Sequence[str] = STUDY_NAMES,
    *,
    quick: bool = False,
    devices: Sequence[str] = DEVICES,
    on_step: Callable[[str], None] | None = None,
) -> tuple[StudyResult, ...]:
    """Run the named studies in order and return their results.

    Parameters
    ----------
    names : sequence of str
        Studies of :data:`STUDY_NAMES`.
    quick : bool
        Fewer frames, sizes and repeats (a CI-sized run).
    devices : sequence of str
        Device profiles the GPU settings are modelled on.
    on_step : callable(label), optional
        Called after each of the :func:`study_steps` steps.

    Raises
    ------
    ConfigError
        An unknown study name (before anything runs).
    ProfileError
        An unknown device (before anything runs).
    AndarError
        Whatever a study's renderer, validator or model raised: no study is skipped.
    """
    cfg = StudyConfig(quick=quick, devices=_devices(devices), on_step=on_step)
    mods = [_module(n) for n in _names(names)]
    try:
        return tuple(m.run(cfg) for m in mods)
    finally:
        _rig.release()


def check_output_folder(out: str | os.PathLike[str]) -> Path:
    """Refuse a report folder that cannot or must not be replaced (before any work).

    It must be new, empty or a previous report (holding ``tradeoffs.json``); see
    :func:`andar_py._io.check_output_dir`.

    Raises
    ------
    FileAccessError
        Naming ``out`` and why.
    """
    return check_output_dir(out, kind=OUTPUT_KIND)


@dataclass(frozen=True)
class Tradeoffs:
    """What one ``andar bench tradeoffs`` run measured, and where it wrote the report.

    Attributes
    ----------
    results : tuple of StudyResult
    quick : bool
    devices : tuple of str
        The modelled device profiles.
    folder : Path or None
        The report folder (None: nothing written).
    """

    results: tuple[StudyResult, ...]
    quick: bool
    devices: tuple[str, ...]
    folder: Path | None = None

    @property
    def files(self) -> tuple[Path, ...]:
        """The report's files (empty when nothing was written)."""
        return () if self.folder is None else tuple(self.folder / n for n in OUTPUT_FILES)

    def to_json(self, *, full: bool = False) -> dict[str, Any]:
        """``{"studies": [...]}`` (see :func:`andar_py.studies._report.to_json`)."""
        doc = _report.to_json(self.results, full=full)
        if full:
            doc["quick"] = self.quick
            doc["devices"] = list(self.devices)
        return doc

    def defaults_on_front(self) -> dict[str, dict[str, bool | None]]:
        """Per study, whether its default is Pareto-optimal here and on each device."""
        return _report.defaults_summary(self.results)


def write_tradeoffs(run: Tradeoffs, out: str | os.PathLike[str], *, command: str) -> Tradeoffs:
    """Write ``run``'s report into folder ``out`` as one set, replacing a previous report.

    ``command`` is the command line the Markdown names as its source.

    Returns
    -------
    Tradeoffs
        ``run`` with ``folder`` set.

    Raises
    ------
    FileAccessError
        ``out`` is refused (:func:`check_output_folder`) or cannot be written; a previous
        report is then left as it was.
    """
    plots = _report.render_plots(run.results, ("png", "svg"))
    data = {
        "tradeoffs.md": _report.render_markdown(
            run.results, command=command, quick=run.quick
        ).encode("utf-8"),
        "tradeoffs.json": (json.dumps(run.to_json(full=True), indent=2) + "\n").encode("utf-8"),
        "tradeoffs.png": plots["png"],
        "tradeoffs.svg": plots["svg"],
    }
    dest = write_folder(out, {n: data[n] for n in OUTPUT_FILES}, kind=OUTPUT_KIND)
    return Tradeoffs(run.results, run.quick, run.devices, dest)


def run_tradeoffs(
    out: str | os.PathLike[str] | None = None,
    *,
    quick: bool = False,
    studies: Sequence[str] = STUDY_NAMES,
    devices: Sequence[str] = DEVICES,
    on_step: Callable[[str], None] | None = None,
    command: str | None = None,
) -> Tradeoffs:
    """Run the studies and, with ``out``, write their report folder (see the module docstring).

    Parameters
    ----------
    out : path-like, optional
        Report folder, replaced whole (checked first: :func:`check_output_folder`). None
        writes nothing.
    quick : bool
        A CI-sized run: fewer frames, sizes and repeats.
    studies : sequence of str
        Which of :data:`STUDY_NAMES`, in report order.
    devices : sequence of str
        Device profiles the GPU settings are modelled on.
    on_step : callable(label), optional
        Progress: called after each of :func:`study_steps` steps.
    command : str, optional
        The command line the report names (default the equivalent ``andar bench tradeoffs``).

    Returns
    -------
    Tradeoffs
    """
    if out is not None:
        check_output_folder(out)
    names, profiles = _names(studies), _devices(devices)
    results = run_studies(names, quick=quick, devices=profiles, on_step=on_step)
    run = Tradeoffs(results, quick, profiles)
    if out is None:
        return run
    if command is None:
        # printable: a name that is not UTF-8 would not encode into the Markdown
        command = (
            "andar bench tradeoffs"
            + (" --quick" if quick else "")
            + f" --out {printable_path(out)}"
        )
        if profiles != DEVICES:
            command += "".join(f" --device {d}" for d in profiles)
    return write_tradeoffs(run, out, command=command)
