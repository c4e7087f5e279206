"""The study framework: measured settings, timing and Pareto fronts.

A study sweeps one knob of the library, measures for every setting an error against a reference
that does not share the code under test, the time the setting takes here (median of repeats
after warm-up) and, for GPU knobs, the frame cost the device model predicts on each profile.
"""

from __future__ import annotations

import math
import statistics
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

__all__ = [
    "DEVICES",
    "ModelledMs",
    "Setting",
    "StudyConfig",
    "StudyResult",
    "median_ms",
    "pareto_front",
]

#: Device profiles the GPU studies model by default (the paper's three), in report order.
DEVICES: tuple[str, ...] = ("droid", "harmony", "xoom")

WARMUP = 3  # untimed calls before timing (caches, shader compilation, first-touch allocations)
REPEATS = 15  # timed calls; the median is reported
QUICK_REPEATS = 3  # timed calls under --quick


class ModelledMs(dict):  # type: ignore[type-arg]
    """Modelled frame ms per device (a plain mapping), carrying the GPU part in ``gpu``.

    The cost model's frame time is ``max(cpu, gpu)``: a CPU-bound device (the Droid, whose
    tracking alone fills its frame) shows no change from a GPU knob, so the GPU milliseconds are
    kept beside it for the tables.
    """

    def __init__(self, ms: Mapping[str, float | None], gpu: Mapping[str, float | None]) -> None:
        super().__init__(ms)
        self.gpu = dict(gpu)

    def restricted(self, keep: Mapping[str, bool]) -> ModelledMs:
        """A copy with None for every device where ``keep[device]`` is False."""
        return ModelledMs(
            {d: (v if keep.get(d, True) else None) for d, v in self.items()},
            {d: (v if keep.get(d, True) else None) for d, v in self.gpu.items()},
        )


@dataclass(frozen=True)
class Setting:
    """One measured setting of a knob.

    ``error`` is in ``error_unit``; ``ms`` is the median wall time here; ``ms_model`` maps each
    device profile name to its modelled frame milliseconds (None inside the mapping: the setting
    is not available on that device), or is None for CPU-only knobs. ``details`` holds secondary
    measures shown in the tables (e.g. an identification rate).
    """

    value: str
    error: float
    error_unit: str
    ms: float
    ms_model: Mapping[str, float | None] | None = None
    default: bool = False
    details: Mapping[str, float | str] = field(default_factory=dict)
    default_for: tuple[str, ...] | None = None

    def is_default(self, source: str | None) -> bool:
        """Whether this is the library's default here (``source`` None) or on a device.

        ``default_for`` names the sources ("here" or a device) where the setting is what the
        library picks; None means ``default`` holds everywhere.
        """
        if self.default_for is None:
            return self.default
        return (source or "here") in self.default_for

    def to_json(self) -> dict[str, Any]:
        """The public JSON form: exactly value, error, error_unit, ms, ms_model."""
        return {
            "value": self.value,
            "error": _finite(self.error),
            "error_unit": self.error_unit,
            "ms": _finite(self.ms),
            "ms_model": None
            if self.ms_model is None
            else {d: _finite(v) for d, v in self.ms_model.items()},
        }


def _finite(x: float | None) -> float | None:
    """``x`` rounded to 6 decimals for JSON, or None when it is None, NaN or infinite."""
    if x is None or not math.isfinite(x):
        return None
    return round(float(x), 6)


@dataclass(frozen=True)
class StudyResult:
    """Every setting of one knob, with what the error and the time mean."""

    name: str
    knob: str
    title: str
    error_unit: str
    reference: str
    timed: str
    settings: tuple[Setting, ...]
    notes: tuple[str, ...] = ()
    detail_columns: tuple[str, ...] = ()

    def to_json(self) -> dict[str, Any]:
        """The public JSON form: name, knob, settings."""
        return {
            "name": self.name,
            "knob": self.knob,
            "settings": [s.to_json() for s in self.settings],
        }

    @property
    def devices(self) -> tuple[str, ...]:
        """The devices the settings' times are modelled on (empty for a CPU-only knob)."""
        return tuple(dict.fromkeys(d for s in self.settings if s.ms_model for d in s.ms_model))

    def times(self, device: str | None) -> list[float | None]:
        """The time of every setting here (``device`` None) or modelled on ``device``."""
        if device is None:
            return [s.ms for s in self.settings]
        return [None if s.ms_model is None else s.ms_model.get(device) for s in self.settings]

    def pareto(self, device: str | None = None) -> list[bool]:
        """Which settings are Pareto-optimal in (time, error) here or on ``device``."""
        return pareto_front(self.times(device), [s.error for s in self.settings])

    def default_on_front(self, device: str | None = None) -> bool | None:
        """Whether the library's default setting is Pareto-optimal (None: no default measured)."""
        front = self.pareto(device)
        flags = [s.is_default(device) for s in self.settings]
        if not any(flags):
            return None
        times = self.times(device)
        return any(f and p for f, p, t in zip(flags, front, times, strict=True) if t is not None)


def pareto_front(times: Sequence[float | None], errors: Sequence[float]) -> list[bool]:
    """Flags of the non-dominated points: none other is at most as slow and at most as wrong
    while strictly better in one of the two. Points without a time are never on the front.
    """
    out = []
    for i, (ti, ei) in enumerate(zip(times, errors, strict=True)):
        if ti is None or ei != ei:
            out.append(False)
            continue
        dominated = False
        for j, (tj, ej) in enumerate(zip(times, errors, strict=True)):
            if i == j or tj is None or ej != ej:
                continue
            if tj <= ti and ej <= ei and (tj < ti or ej < ei):
                dominated = True
                break
        out.append(not dominated)
    return out


def median_ms(fn: Callable[[], object], *, repeats: int = REPEATS, warmup: int = WARMUP) -> float:
    """Median wall time of ``fn()`` in milliseconds over ``repeats`` calls after ``warmup``."""
    return _medians_round_robin([fn], repeats, warmup)[0]


def _medians_round_robin(
    fns: Sequence[Callable[[], object]], repeats: int, warmup: int
) -> list[float]:
    """Median ms of each of ``fns`` over ``repeats`` rounds of one call each, after
    ``warmup`` such rounds untimed."""
    for _ in range(warmup):
        for fn in fns:
            fn()
    samples: list[list[float]] = [[] for _ in fns]
    for _ in range(max(1, repeats)):
        for k, fn in enumerate(fns):
            t0 = time.perf_counter()
            fn()
            samples[k].append((time.perf_counter() - t0) * 1e3)
    return [float(statistics.median(x)) for x in samples]


@dataclass(frozen=True)
class StudyConfig:
    """How a study runs: ``quick`` shrinks frames, sizes and repeats for CI; ``devices`` are
    the profiles its GPU settings are modelled on; ``on_step`` hears of every finished step
    (its label), for a progress display."""

    quick: bool = False
    seed: int = 2011
    devices: tuple[str, ...] = DEVICES
    on_step: Callable[[str], None] | None = None

    @property
    def repeats(self) -> int:
        return QUICK_REPEATS if self.quick else REPEATS

    @property
    def warmup(self) -> int:
        return 1 if self.quick else WARMUP

    def time(self, fn: Callable[[], object]) -> float:
        """:func:`median_ms` with this configuration's repeats and warm-up."""
        return median_ms(fn, repeats=self.repeats, warmup=self.warmup)

    def time_many(self, fns: Sequence[Callable[[], object]]) -> list[float]:
        """Median ms of each of ``fns``, timed round-robin (one call of each per round).

        Interleaving spreads any change in the machine's load over every setting alike, so the
        ratios between settings hold even when the absolute times drift.
        """
        return _medians_round_robin(fns, self.repeats, self.warmup)

    def tick(self, label: str) -> None:
        """Report one finished step."""
        if self.on_step is not None:
            self.on_step(label)
