"""``andar demo``: the bundled scenes on the bundled Hiro frame → PNGs and a summary.

Renders a reflective sphere, a refractive sphere, and both beside a diffuse cube on the
synthetic Hiro frame (:func:`andar_py.bench.synth.default_frame`), writes
``<scene>.png``, ``<scene>.yaml`` (the scene, ready for ``andar render``), ``frame.png`` and
``summary.json`` / ``summary.txt`` (passes and modelled FPS per device) into ``--out``
(default ``andar_out/``), and prints the paths. The folder is checked before anything is
rendered and replaced atomically, and only if it is new, empty or an unchanged previous
``andar demo`` output (:func:`andar_py._io.check_output_dir`). Needs nothing but the
installed package. Then, e.g.::

    andar render andar_out/mixed.yaml --frame andar_out/frame.png --device droid --out droid.png
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

HELP = "render the bundled reflective/refractive scenes on the bundled Hiro frame"

DEFAULT_OUT = "andar_out"
OUTPUT_KIND = "demo"  # recorded in the output folder's signed marker


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--device", default="xoom", help="device profile to render under (xoom)")
    parser.add_argument("--mode", default="emulate", choices=("emulate", "strict"))
    parser.add_argument("--out", default=DEFAULT_OUT, metavar="DIR", help="output folder")


def run(args: argparse.Namespace) -> int:
    import yaml

    from .._io import atomic_dir, check_output_dir, write_png_atomic, write_text_atomic
    from .._output import emit_json
    from ..bench.synth import default_camera, default_frame
    from ..profiles import load_profile
    from ..render import Renderer
    from ..scene.bundled import BUNDLED_SCENES, bundled_scene
    from .render import cost_summary, track_and_render

    # every input first, before the seconds of synthesizing and rendering
    out_dir = Path(args.out)
    check_output_dir(out_dir, kind=OUTPUT_KIND)
    profile = load_profile(args.device)
    synth = default_frame()
    frame = synth.image.copy()
    h, w = frame.shape[:2]
    camera = default_camera()
    summary: dict[str, dict] = {}
    with (
        Renderer(profile, (w, h), args.mode) as renderer,
        atomic_dir(out_dir, kind=OUTPUT_KIND) as tmp,
    ):
        write_png_atomic(tmp / "frame.png", frame)
        for name in BUNDLED_SCENES:
            out, tracking = track_and_render(
                bundled_scene(name), frame, camera=camera, renderer=renderer
            )
            write_png_atomic(tmp / f"{name}.png", out.image)
            write_text_atomic(
                tmp / f"{name}.yaml",
                yaml.safe_dump(BUNDLED_SCENES[name], sort_keys=False, default_flow_style=None),
            )
            summary[name] = {
                "png": f"{name}.png",
                "passes": out.passes,
                "markers": [m.name for m in tracking.markers],
                "fragments": int(out.stats["fragments"]),
                "cost": cost_summary(out.trace),
            }
        write_text_atomic(tmp / "summary.json", json.dumps(summary, indent=2) + "\n")
        lines = [f"andar demo on {args.device} ({args.mode}), frame {w}x{h}"]
        for name, s in summary.items():
            fps = ", ".join(f"{d} {c['fps']:.1f} FPS" for d, c in s["cost"].items())
            lines.append(f"{name}: {' > '.join(s['passes'])}")
            lines.append(f"    modelled: {fps}")
        write_text_atomic(tmp / "summary.txt", "\n".join(lines) + "\n")
    paths = [out_dir / "frame.png", *(out_dir / f"{n}.png" for n in summary)]
    paths += [out_dir / f"{n}.yaml" for n in summary]
    paths += [out_dir / "summary.json", out_dir / "summary.txt"]
    if args.json:
        emit_json({"out": str(out_dir), "files": [str(p) for p in paths], "scenes": summary})
    else:
        print("\n".join(lines[1:]))
        for p in paths:
            print(p)
    return 0
