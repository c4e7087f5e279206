"""``andar bench devices|tradeoffs``: modelled frame costs per device, or the accuracy studies.

``andar bench devices`` renders every bench effect (the background alone, then one sphere per
material the planner knows) under each device's profile, costs the recorded frame with
:func:`andar_py.device.estimate` (:func:`andar_py.bench.price_effects`) and prints model FPS and
ms with the largest terms, the paper's figure beside the reflection rows, what drawing every FBO
pass before the screen saves, and the calibration against the paper. ``--fit`` re-fits the two
calibrated profile numbers; ``--shadows`` prices the frames with contact shadows. ``--json``::

    {"devices": [{"device", "effect", "shadows", "order", "fps_model", "ms", "fps_paper"
                  (or null), "breakdown": {...}, ...}], "calibration": {...}, "fit"?: {...}}

``andar bench tradeoffs`` runs the accuracy-versus-time studies
(:func:`andar_py.studies.run_tradeoffs`) and writes their report folder (``--out``, default
``tradeoffs/``): ``tradeoffs.md``, ``.json``, ``.png`` and ``.svg``, swapped in as one set. A
progress bar goes to stderr when it is a terminal (never with ``--json``); ``--json`` prints
``{"studies": [{"name", "knob", "settings": [{"value", "error", "error_unit", "ms",
"ms_model"}]}]}``.

Every argument is checked before the work starts: an unknown device, a flag of the other
benchmark, an ``--out`` that cannot or must not be replaced. A failing renderer, shader
validator or glslang ends the command with its error (exit 2), never with other numbers.
SIGTERM, SIGHUP and Ctrl-C unwind it as they do every command (:mod:`andar_py.cli`), so no
temporary folder is left behind.
"""

from __future__ import annotations

import argparse
import sys
from typing import Any

from ..errors import ConfigError, printable_path

HELP = "benchmarks: 'devices' (modelled FPS per device and effect) or 'tradeoffs' (studies)"

DEFAULT_DEVICES = ("droid", "harmony", "xoom")
DEFAULT_TRADEOFFS_OUT = "tradeoffs"  # folder, replaced whole
DEVICES_KIND = "bench-devices"  # the kind of andar output folder --out holds
#: Flags that belong to one of the two benchmarks only (refused on the other, not ignored).
ONLY_FOR = {"quick": "tradeoffs", "study": "tradeoffs", "fit": "devices", "shadows": "devices"}


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("what", choices=("devices", "tradeoffs"), help="which benchmark")
    parser.add_argument(
        "--out",
        metavar="DIR",
        default=None,
        help="write the report folder here, replaced whole (tradeoffs default: tradeoffs/)",
    )
    parser.add_argument(
        "--device",
        action="append",
        default=None,
        metavar="NAME",
        help="device profile (repeatable; 'all' for every profile; default droid, harmony, xoom)",
    )
    parser.add_argument("--quick", action="store_true", help="tradeoffs: fewer samples")
    parser.add_argument(
        "--study",
        action="append",
        default=None,
        metavar="NAME",
        help="tradeoffs: run only this study (repeatable; default all)",
    )
    parser.add_argument(
        "--fit",
        action="store_true",
        help="devices: also re-fit the calibrated profile numbers to the paper and print them",
    )
    parser.add_argument(
        "--shadows",
        action="store_true",
        help="devices: price the frames with contact shadows (the paper drew none)",
    )


def _devices(args: argparse.Namespace) -> list[str]:
    """The profiles named by ``--device`` (loaded, so an unknown name fails now)."""
    from ..profiles import load_profile, profile_names

    names = args.device or list(DEFAULT_DEVICES)
    if "all" in names:
        names = profile_names()
    return list(dict.fromkeys(load_profile(n).name for n in names))


def _check_flags(args: argparse.Namespace) -> None:
    for flag, owner in ONLY_FOR.items():
        if owner != args.what and getattr(args, flag):
            raise ConfigError(f"--{flag} applies to 'andar bench {owner}' only", key=f"--{flag}")


def run(args: argparse.Namespace) -> int:
    _check_flags(args)
    devices = _devices(args)
    if args.what == "tradeoffs":
        return _tradeoffs(args, devices)
    return _bench_devices(args, devices)


# ---------------------------------------------------------------------------------- devices


def bench_devices(
    devices: list[str] | tuple[str, ...] = DEFAULT_DEVICES,
    *,
    shadows: bool = False,
    fit: bool = False,
) -> dict[str, Any]:
    """The ``andar bench devices --json`` object (see the module docstring)."""
    from ..bench import Workbench, check_calibration, fit_calibration, price_effects
    from ..device.cost import PAPER_FPS

    with Workbench() as bench:
        rows = price_effects(devices, shadows=shadows, bench=bench)
        out: dict[str, Any] = {"devices": [r.to_json() for r in rows]}
        paper_devices = [d for d in devices if d in PAPER_FPS]
        if paper_devices:
            out["calibration"] = check_calibration(paper_devices, bench=bench).to_json()
        if fit:
            out["fit"] = {k: v.to_json() for k, v in fit_calibration(bench=bench).items()}
    return out


def _table(result: dict[str, Any]) -> str:
    lines = [
        f"{'device':<11} {'effect':<11} {'order':<9} {'fps':>7} {'ms':>8} {'paper':>6} "
        f"{'gpu ms':>7} {'cpu ms':>7} {'track Hz':>8} {'reorder saves':>14}  top terms"
    ]
    if any(r["shadows"] for r in result["devices"]):
        lines.insert(0, "frames with a contact shadow under every object (--shadows)")
    for r in result["devices"]:
        top = sorted(((k, v) for k, v in r["breakdown"].items() if v > 0), key=lambda kv: -kv[1])
        paper = f"{r['fps_paper']:.0f}" if r["fps_paper"] is not None else "-"
        saves = f"{r['reorder_saves_ms']:.2f} ms"
        if r["reorder_saves_gpu_ms"] != r["reorder_saves_ms"]:
            saves += f" ({r['reorder_saves_gpu_ms']:.2f} gpu)"
        lines.append(
            f"{r['device']:<11} {r['effect']:<11} {r['order']:<9} {r['fps_model']:7.2f} "
            f"{r['ms']:8.2f} {paper:>6} {r['gpu_ms']:7.2f} {r['cpu_ms']:7.2f} "
            f"{r['tracking_fps']:8.2f} {saves:>14}  "
            + ", ".join(f"{k} {v:.1f}" for k, v in top[:3])
        )
    cal = result.get("calibration")
    if cal:
        lines.append("")
        lines.append(
            f"calibration (reflection without shadows, tolerance ±{cal['tolerance']:.0%}):"
        )
        for row in cal["rows"]:
            lines.append(
                f"  {row['device']:<8} model {row['fps_model']:6.2f} FPS, paper "
                f"{row['fps_paper']:4.0f}, residual {row['residual']:+.1%}"
                f"{'' if row['within'] else '  OUTSIDE'}  fitted: "
                f"{', '.join(row['calibrated']) or '-'}"
            )
    for key, row in result.get("fit", {}).items():
        lines.append(
            f"fit {key}: {row['fitted']:.4g} (profile file: {row['profile']:.4g}; "
            f"fitted to {row['fitted_to']})"
        )
    return "\n".join(lines)


def _bench_devices(args: argparse.Namespace, devices: list[str]) -> int:
    import json

    from .._io import check_output_dir, write_folder
    from .._output import emit_json

    if args.out is not None:
        check_output_dir(args.out, kind=DEVICES_KIND)
    result = bench_devices(devices, shadows=args.shadows, fit=args.fit)
    table = _table(result)
    if args.out is not None:
        files = {
            "bench_devices.json": (json.dumps(result, indent=2) + "\n").encode("utf-8"),
            "bench_devices.txt": (table + "\n").encode("utf-8"),
        }
        write_folder(args.out, files, kind=DEVICES_KIND)
    if args.json:
        emit_json(result)
    else:
        print(table)
    return 0


# ---------------------------------------------------------------------------------- tradeoffs


def _tradeoffs(args: argparse.Namespace, devices: list[str]) -> int:
    try:
        from ..studies import STUDY_NAMES, check_output_folder, run_tradeoffs, study_steps
    except ImportError as exc:
        raise ConfigError(
            f"'andar bench tradeoffs' needs the andar_py.studies package ({exc})"
        ) from exc
    from .._output import emit_json

    out = DEFAULT_TRADEOFFS_OUT if args.out is None else args.out
    names = args.study or list(STUDY_NAMES)
    check_output_folder(out)  # before minutes of work
    bar = _Progress(study_steps(names, quick=args.quick), enabled=not args.json)
    try:
        run = run_tradeoffs(out, quick=args.quick, studies=names, devices=devices, on_step=bar)
    finally:
        bar.close()
    if args.json:
        emit_json(run.to_json())
        return 0
    for name, row in run.defaults_on_front().items():
        flags = ", ".join(f"{k}: {'on' if v else 'OFF'}" for k, v in row.items() if v is not None)
        print(f"{name:10s} default on the Pareto front: {flags or 'n/a'}")
    print("wrote " + ", ".join(printable_path(p) for p in run.files))
    sys.stdout.flush()
    return 0


class _Progress:
    """A tqdm bar on stderr, advanced by each finished study step (off when stderr is not a
    terminal, or when asked)."""

    def __init__(self, total: int, *, enabled: bool) -> None:
        from tqdm import tqdm

        self._bar = tqdm(
            total=total,
            file=sys.stderr,
            disable=not (enabled and sys.stderr.isatty()),
            desc="tradeoffs",
            unit="step",
            dynamic_ncols=True,
        )

    def __call__(self, label: str) -> None:
        self._bar.set_postfix_str(label[:40], refresh=False)
        self._bar.update(1)

    def close(self) -> None:
        self._bar.close()
