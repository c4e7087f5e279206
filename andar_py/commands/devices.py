"""``andar devices [NAME] [--json]``: list the device profiles, or show one in full."""

from __future__ import annotations

import argparse
from typing import Any

HELP = "list device profiles, or show one (limits, extensions, formats, rates, sources)"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "name",
        nargs="?",
        metavar="NAME",
        help="profile name or YAML path to show (default: list all)",
    )


def _summary(p: Any) -> dict[str, Any]:
    return {
        "name": p.name,
        "display_name": p.display_name,
        "gpu": p.gpu_name,
        "renderer": p.renderer.value,
        "screen": list(p.display.size),
        "refresh_hz": p.display.refresh_hz,
        "fragment_highp": p.fragment_highp,
        "depth_texture": p.depth_texture,
        "depth_bits": p.depth_bits,
        "npot_repeat": p.npot.repeat,
        "npot_mipmap": p.npot.mipmap,
        "max_texture_size": p.limits["MAX_TEXTURE_SIZE"],
        "calibrated": {k: c.value for k, c in p.calibrated.items()},
    }


def _show(p: Any) -> str:
    d = p.to_dict()
    src = p.sources
    lines = [f"{p.name}: {p.display_name}", f"  gpu: {p.gpu_name} ({p.renderer.value})"]
    lines.append("  limits:")
    for k, v in d["limits"].items():
        lines.append(f"    {k:<34} {v:>6}   [{src.get('limits.' + k, '?')}]")
    lines.append(f"  extensions ({len(d['extensions'])}):")
    for e in d["extensions"]:
        lines.append(f"    {e:<40} [{src.get('extensions.' + e, '?')}]")
    lines.append(
        f"  precision: fragment highp {p.fragment_highp}, vertex highp {p.vertex_highp}, "
        f"fragment mediump {p.fragment_mediump_bits} bits"
    )
    lines.append(
        f"  depth: {p.depth_bits} bits (renderbuffers {d['depth_renderbuffer_bits']}), "
        f"stencil {p.stencil_bits}, depth textures {p.depth_texture}"
    )
    for k, v in d["formats"].items():
        lines.append(f"  formats.{k}: {v}")
    lines.append(f"  npot: repeat {p.npot.repeat}, mipmap {p.npot.mipmap}")
    for section in ("gpu", "cpu", "display", "driver", "tracking"):
        for k, v in d[section].items():
            key = f"{section}.{k}"
            lines.append(f"  {key:<32} {v!s:>8}   [{src.get(key, '?')}]")
    if p.calibrated:
        lines.append("  calibrated:")
        for k, c in p.calibrated.items():
            lines.append(f"    {k} = {c.value:g}  (fitted to {c.fitted_to})")
    if p.citations:
        lines.append("  sources:")
        for tag, text in p.citations.items():
            lines.append(f"    [{tag}] {text}")
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    from .._output import emit_json
    from ..profiles import load_profile, profile_names

    if args.name:
        p = load_profile(args.name)
        if args.json:
            emit_json(p.to_dict())
        else:
            print(_show(p))
        return 0
    profiles = [load_profile(n) for n in profile_names()]
    if args.json:
        emit_json({"devices": [_summary(p) for p in profiles]})
        return 0
    print(
        f"{'name':<12} {'gpu':<30} {'renderer':<11} {'screen':>9} {'highp':>5} "
        f"{'depth tex':>9} {'z bits':>6}"
    )
    for p in profiles:
        w, h = p.display.size
        print(
            f"{p.name:<12} {p.gpu_name[:30]:<30} {p.renderer.value:<11} {f'{w}x{h}':>9} "
            f"{'yes' if p.fragment_highp else 'no':>5} {'yes' if p.depth_texture else 'no':>9} "
            f"{p.depth_bits:>6}"
        )
    return 0
