"""Calibration of the device cost model against the paper's reflection frame rates.

The paper measured its reflection effect at about 3 FPS on the Motorola Droid, 12 FPS on the
NVIDIA Harmony in debug mode and 60 FPS on the Motorola Xoom
(:data:`andar_py.device.cost.PAPER_FPS`). The model has two numbers no datasheet gives, each
fitted to one figure on the recorded reflection frame of the bench scene
(:func:`andar_py.bench.workloads.bench_trace`, the planner's own pass order):

``tracking.cycles_per_pixel`` (fitted on the Droid)
    The Droid's single 550 MHz core runs AndAR's tracking thread and its render thread, so its
    frame takes one tracking pass plus the CPU side of rendering: the 3 FPS sets the tracking
    cost. It is an algorithm property, so every profile carries the same value.
``driver.debug_factor`` (fitted on the Harmony)
    The Harmony ran NVIDIA's debug driver build, which multiplies the CPU cost of every GL call,
    upload and swap; the 12 FPS sets that factor.

The Xoom's 60 FPS is a vsync cap and is not fitted: it checks the Tegra 2 rates.

The bench scene draws no contact shadow: the paper's application drew none, and fitting a
frame with an extra draw would charge its driver cost to the debug factor.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from .._io import brief
from ..device.cost import PAPER_FPS, CalibrationReport, calibration_report, fit_parameter
from ..device.trace import FrameTrace
from ..errors import ProfileError
from ..profiles import load_profile
from .workloads import Workbench, bench_trace

__all__ = [
    "CALIBRATION_EFFECT",
    "FITS",
    "Fit",
    "FittedValue",
    "calibration_traces",
    "check_calibration",
    "fit_calibration",
]

#: The effect the paper's figures measure.
CALIBRATION_EFFECT = "reflection"


@dataclass(frozen=True)
class Fit:
    """One fitted number: profile ``device``'s ``key`` ("section.field") searched in [lo, hi]."""

    device: str
    key: str
    lo: float
    hi: float


#: The fitted numbers, each to its device's paper figure.
FITS: tuple[Fit, ...] = (
    Fit("droid", "tracking.cycles_per_pixel", 0.0, 1e5),  # cycles per camera pixel
    Fit("harmony", "driver.debug_factor", 1.0, 1e4),  # unitless multiplier of CPU-side costs
)


@dataclass(frozen=True)
class FittedValue:
    """A fresh fit beside the value the profile file holds.

    Attributes
    ----------
    key : str
        ``"device.section.field"``, e.g. ``"harmony.driver.debug_factor"``.
    fitted : float
        The value that makes the model hit the paper's figure on the recorded frame.
    profile : float
        The value in the profile file.
    fitted_to : str
        The figure, as the profile file names it.
    """

    key: str
    fitted: float
    profile: float
    fitted_to: str

    def to_json(self) -> dict[str, Any]:
        """JSON-ready dict (``fitted``, ``profile``, ``fitted_to``)."""
        return {"fitted": self.fitted, "profile": self.profile, "fitted_to": self.fitted_to}


def calibration_traces(
    devices: Sequence[str] | None = None, *, bench: Workbench | None = None
) -> dict[str, FrameTrace]:
    """The recorded reflection frame of every device in ``devices`` (default: every device with
    a paper figure, :data:`~andar_py.device.cost.PAPER_FPS`).

    Raises
    ------
    ProfileError
        A device without a paper figure.
    """
    names = tuple(PAPER_FPS) if devices is None else tuple(devices)
    for name in names:
        if not isinstance(name, str) or name not in PAPER_FPS:
            raise ProfileError(
                f"no paper figure for device {brief(name)}; known: {sorted(PAPER_FPS)}",
                value=name,
            )
    if bench is None:
        with Workbench() as own:
            return calibration_traces(names, bench=own)
    return {d: bench_trace(CALIBRATION_EFFECT, d, bench=bench) for d in names}


def check_calibration(
    devices: Sequence[str] | None = None, *, bench: Workbench | None = None
) -> CalibrationReport:
    """The model on the recorded reflection frames against the paper's figures.

    Model FPS, paper FPS and residual per device with the profiles' current values
    (:func:`andar_py.device.cost.calibration_report`).
    """
    return calibration_report(calibration_traces(devices, bench=bench))


def fit_calibration(
    traces: Mapping[str, FrameTrace] | None = None, *, bench: Workbench | None = None
) -> dict[str, FittedValue]:
    """A fresh fit of every number in :data:`FITS`, beside the profile files' values.

    Parameters
    ----------
    traces : mapping device → FrameTrace, optional
        Recorded reflection frames; the devices :data:`FITS` needs that are missing are
        recorded (:func:`calibration_traces`).
    bench : Workbench, optional
        Renderers to record with.

    Returns
    -------
    dict
        ``"device.section.field"`` → :class:`FittedValue`, in :data:`FITS` order.

    Raises
    ------
    ProfileError
        A fit has no solution in its range (the model cannot reach the figure).
    """
    have = dict(traces or {})
    missing = [f.device for f in FITS if f.device not in have]
    if missing:
        have.update(calibration_traces(missing, bench=bench))
    fitted: dict[str, FittedValue] = {}
    for fit in FITS:
        p = load_profile(fit.device)
        section, name = fit.key.split(".")
        value = fit_parameter(
            have[fit.device], p, fit.key, PAPER_FPS[fit.device], lo=fit.lo, hi=fit.hi
        )
        fitted[f"{fit.device}.{fit.key}"] = FittedValue(
            f"{fit.device}.{fit.key}",
            value,
            float(getattr(getattr(p, section), name)),
            p.calibrated[fit.key].fitted_to,
        )
    return fitted
