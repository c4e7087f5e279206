"""``andar bundle``: write the asset bundle an Android app needs for one device.

::

    andar bundle --device droid --out assets/andar [--scene scene.yaml]
                 [--camera camera_para.dat] [--marker hiro=patt.hiro:80 ...] [--json]

Exit status 0 on success; 2 (one line on stderr, via the ``andar`` dispatcher) when a shader
fails validation on the device or an input is bad — the folder given to ``--out`` is then left
as it was. See :mod:`android_bridge.bundle` for the layout.
"""

from __future__ import annotations

import argparse

from .bundle import build_bundle

__all__ = ["HELP", "add_arguments", "run"]

HELP = "write a device's Android asset bundle: validated shaders, profile, camera, patterns"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add ``andar bundle``'s options (``--json`` is added by the dispatcher)."""
    parser.add_argument("--device", required=True, help="device profile name or YAML file")
    parser.add_argument("--out", required=True, metavar="DIR", help="bundle folder (replaced)")
    parser.add_argument("--scene", metavar="SCENE.yaml", help="scene to ship with its meshes")
    parser.add_argument(
        "--camera", metavar="FILE", help="camera_para.dat / .yaml / .json (default: AndAR's)"
    )
    parser.add_argument(
        "--marker",
        action="append",
        default=[],
        metavar="NAME=PATT[:SIZE]",
        help="a marker pattern and its printed size in mm (default 80); repeatable",
    )


def run(args: argparse.Namespace) -> int:
    """Build the bundle; print a summary (or the report as JSON with ``--json``)."""
    report = build_bundle(
        args.out,
        args.device,
        scene=args.scene,
        camera=args.camera,
        markers=args.marker,
    )
    if getattr(args, "json", False):
        from andar_py._output import emit_json

        emit_json(report.to_json())
    else:
        print(
            f"bundle for {report.device!r} written to {str(report.path)!r}: "
            f"{report.programs} programs, {report.variants} shader variants "
            f"({report.skipped} not applicable), {len(report.files)} files, "
            f"markers {', '.join(report.markers)}"
        )
    return 0
