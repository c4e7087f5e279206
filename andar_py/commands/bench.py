"""``andar bench devices|tradeoffs``: modelled frame costs per device, or the accuracy studies.

``andar bench devices`` costs one frame of each effect (background only, diffuse, reflection,
refraction) on each device with :func:`andar_py.device.estimate`, prints model FPS and ms with
the breakdown, the paper's figure beside the reflection rows, and what drawing every FBO pass
before the screen saves (``order="paper"`` versus ``"fbo_first"``). The traces are real renders
when the renderer provides ``andar_py.bench.bench_trace``, else the hand-built traces of
:mod:`andar_py.device.workloads`; each row says which (``trace``).

``--json``::

    {"devices": [{"device", "effect", "fps_model", "ms", "fps_paper" (or null),
                  "breakdown": {...}, ...}], "calibration": {...}}

``andar bench tradeoffs`` runs ``andar_py.studies.run_tradeoffs(args)``.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from ..errors import ConfigError

HELP = "benchmarks: 'devices' (modelled FPS per device and effect) or 'tradeoffs' (studies)"

DEFAULT_DEVICES = ("droid", "harmony", "xoom")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("what", choices=("devices", "tradeoffs"), help="which benchmark")
    parser.add_argument("--out", metavar="DIR", default=None, help="also write results here")
    parser.add_argument("--quick", action="store_true", help="fewer samples (tradeoffs)")
    parser.add_argument(
        "--device",
        action="append",
        default=None,
        metavar="NAME",
        help="device profile (repeatable; 'all' for every profile; default droid, harmony, xoom)",
    )
    parser.add_argument(
        "--fit",
        action="store_true",
        help="also re-fit the calibrated profile numbers to the paper and print them",
    )
    parser.add_argument(
        "--hand-built",
        action="store_true",
        help="cost the hand-built traces even when the renderer can provide real ones",
    )


def bench_devices(
    devices: list[str] | tuple[str, ...] = DEFAULT_DEVICES, *, prefer_render: bool = True
) -> dict[str, Any]:
    """The ``andar bench devices --json`` object (see the module docstring)."""
    from ..device.cost import PAPER_FPS, calibration_report, estimate
    from ..device.workloads import EFFECTS, bench_trace
    from ..profiles import load_profile

    rows = []
    reflection: dict[str, Any] = {}
    for name in devices:
        p = load_profile(name)
        for effect in EFFECTS:
            trace = bench_trace(effect, p, order="fbo_first", prefer_render=prefer_render)
            paper_order = bench_trace(effect, p, order="paper", prefer_render=prefer_render)
            cost = estimate(trace, p)
            cost_paper = estimate(paper_order, p)
            if effect == "reflection" and p.name in PAPER_FPS:
                reflection[p.name] = trace
            rows.append(
                {
                    "device": p.name,
                    "effect": effect,
                    "fps_model": round(cost.fps, 3),
                    "ms": round(cost.ms, 3),
                    "fps_paper": PAPER_FPS.get(p.name) if effect == "reflection" else None,
                    "breakdown": {k: round(v, 3) for k, v in cost.breakdown.items()},
                    "gpu_ms": round(cost.gpu_ms, 3),
                    "cpu_ms": round(cost.cpu_ms, 3),
                    "vsync_capped": cost.vsync_capped,
                    "tracking_ms": round(cost.tracking_ms, 3),
                    "tracking_fps": round(cost.tracking_fps, 3),
                    "fps_paper_order": round(cost_paper.fps, 3),
                    "ms_paper_order": round(cost_paper.ms, 3),
                    "reorder_saves_ms": round(cost_paper.ms - cost.ms, 3) + 0.0,
                    "reorder_saves_gpu_ms": round(cost_paper.gpu_ms - cost.gpu_ms, 3) + 0.0,
                    "switches_after_screen_paper_order": cost_paper.counts["switches_after_screen"],
                    "trace": str(trace.meta.get("source", "render")),
                }
            )
    out: dict[str, Any] = {"devices": rows}
    if reflection:
        out["calibration"] = calibration_report(reflection).to_json()
    return out


def _table(result: dict[str, Any]) -> str:
    lines = [
        f"{'device':<9} {'effect':<11} {'fps':>7} {'ms':>8} {'paper':>6} {'gpu ms':>7} "
        f"{'cpu ms':>7} {'track Hz':>8} {'reorder saves':>14}  top terms"
    ]
    for r in result["devices"]:
        top = sorted(((k, v) for k, v in r["breakdown"].items() if v > 0), key=lambda kv: -kv[1])[
            :3
        ]
        paper = f"{r['fps_paper']:.0f}" if r["fps_paper"] is not None else "-"
        saves = f"{r['reorder_saves_ms']:.2f} ms"
        if r["reorder_saves_gpu_ms"] != r["reorder_saves_ms"]:
            saves += f" ({r['reorder_saves_gpu_ms']:.2f} gpu)"
        lines.append(
            f"{r['device']:<9} {r['effect']:<11} {r['fps_model']:7.2f} {r['ms']:8.2f} "
            f"{paper:>6} {r['gpu_ms']:7.2f} {r['cpu_ms']:7.2f} {r['tracking_fps']:8.2f} "
            f"{saves:>14}  " + ", ".join(f"{k} {v:.1f}" for k, v in top)
        )
    cal = result.get("calibration")
    if cal:
        lines.append("")
        lines.append(f"calibration (reflection, tolerance ±{cal['tolerance']:.0%}):")
        for row in cal["rows"]:
            lines.append(
                f"  {row['device']:<8} model {row['fps_model']:6.2f} FPS, paper "
                f"{row['fps_paper']:4.0f}, residual {row['residual']:+.1%}"
                f"{'' if row['within'] else '  OUTSIDE'}  fitted: "
                f"{', '.join(row['calibrated']) or '-'}"
            )
    sources = sorted({r["trace"] for r in result["devices"]})
    lines.append(f"traces: {', '.join(sources)}")
    for key, row in result.get("fit", {}).items():
        lines.append(
            f"fit {key}: {row['fitted']:.4g} (profile file: {row['profile']:.4g}; "
            f"fitted to {row['fitted_to']})"
        )
    return "\n".join(lines)


def _fit() -> dict[str, Any]:
    """The calibrated numbers re-fitted on the hand-built reflection traces, beside the files'."""
    from ..device.workloads import fit_calibration
    from ..profiles import load_profile

    out = {}
    for key, value in fit_calibration().items():
        device, section, name = key.split(".")
        p = load_profile(device)
        out[key] = {
            "fitted": value,
            "profile": float(getattr(getattr(p, section), name)),
            "fitted_to": p.calibrated[f"{section}.{name}"].fitted_to,
        }
    return out


def run(args: argparse.Namespace) -> int:
    from .._output import emit_json

    if args.what == "tradeoffs":
        return _tradeoffs(args)
    from ..profiles import profile_names

    devices = args.device or list(DEFAULT_DEVICES)
    if "all" in devices:
        devices = profile_names()
    result = bench_devices(devices, prefer_render=not args.hand_built)
    if args.fit:
        result["fit"] = _fit()
    if args.out:
        from .._io import write_json_atomic, write_text_atomic

        out = Path(args.out)
        out.mkdir(parents=True, exist_ok=True)
        write_json_atomic(out / "bench_devices.json", result)
        write_text_atomic(out / "bench_devices.txt", _table(result) + "\n")
    if args.json:
        emit_json(result)
    else:
        print(_table(result))
    return 0


def _tradeoffs(args: argparse.Namespace) -> int:
    try:
        from ..studies import run_tradeoffs  # type: ignore[attr-defined]
    except ImportError as exc:
        raise ConfigError(
            f"'andar bench tradeoffs' needs the andar_py.studies package ({exc})"
        ) from exc
    return int(run_tradeoffs(args) or 0)
