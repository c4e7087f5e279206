"""``andar validate``: check shaders against GLSL ES 1.00, the device profiles, and a real driver.

With no PATHS, every program × variant of ``glsl_es/programs.yaml`` is linked and checked
on each chosen profile; a variant whose ``requires`` lists an extension the profile lacks
is reported as not applicable (it does not fail). With PATHS, each ``.vert`` / ``.frag``
file (or every shader in a given folder) is checked alone, except that ``x.vert`` and
``x.frag`` given together are linked and checked as one program.

Three sources give a verdict (:mod:`andar_py.glsl.verdicts` says which checks each owns):
glslang, the project's own rules, and — where an OpenGL ES driver is available, or with
``--driver`` — the driver itself, whose compile / link verdict and log are shown beside the
validator's, with every disagreement flagged. ``--no-driver`` leaves it out.

Exit status: 0 all pass, 1 any fails (a driver disagreement alone does not fail), 2 usage
or I/O error, or ``--driver`` without a driver.
"""

from __future__ import annotations

import argparse
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .._io import is_dir, is_file
from ..errors import ConfigError, ShaderError

HELP = "validate shaders against GLSL ES 1.00, device profiles and a real GLES driver"

ALL_DEVICES = "all"
SOURCES_LEGEND = (
    "verdict sources: glslang (grammar, types, built-ins, Appendix A loops/indexing), project "
    "rules (preprocessor, cross-stage linkage, device limits), driver (the language only: "
    "neither Appendix A nor device limits)"
)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "paths",
        nargs="*",
        metavar="PATHS",
        help="shader files or folders (default: every program x variant of glsl_es/programs.yaml)",
    )
    parser.add_argument(
        "--device",
        default=ALL_DEVICES,
        metavar="NAME|all",
        help="device profile name, or 'all' (default: all)",
    )
    parser.add_argument(
        "--define",
        action="append",
        default=[],
        metavar="K=V",
        help="extra #define injected after #version (repeatable)",
    )
    group = parser.add_mutually_exclusive_group()
    group.add_argument(
        "--driver",
        dest="driver",
        action="store_const",
        const=True,
        default=None,
        help="also compile and link in the real OpenGL ES driver (default: when one is available)",
    )
    group.add_argument(
        "--no-driver",
        dest="driver",
        action="store_const",
        const=False,
        help="validator verdicts only",
    )


@dataclass(frozen=True)
class _Unit:
    """One program (or lone stage) on one profile."""

    vertex: Any
    fragment: Any
    profile: Any
    program: str | None = None
    missing: tuple[str, ...] = ()  # extensions the variant needs and the profile lacks


def _parse_defines(items: list[str]) -> dict[str, str]:
    out: dict[str, str] = {}
    for item in items:
        name, sep, value = item.partition("=")
        if not name:
            raise ConfigError(f"--define {item!r}: expected NAME=VALUE", key="--define", value=item)
        out[name.strip()] = value.strip() if sep else "1"
    return out


def _devices(name: str) -> list[Any]:
    from ..profiles import load_profile, profile_names

    names = profile_names() if name == ALL_DEVICES else [name]
    return [load_profile(n) for n in names]


def _display(path: str) -> str:
    rel = os.path.relpath(path)
    return path if rel.startswith("..") else rel


def _shader_files(paths: list[str]) -> list[Path]:
    files: list[Path] = []
    for raw in paths:
        p = Path(raw)
        if is_dir(p):
            found = sorted([*p.glob("*.vert"), *p.glob("*.frag")])
            if not found:
                raise ShaderError(f"folder {raw!r} holds no .vert or .frag shaders", path=raw)
            files.extend(found)
        elif is_file(p):
            files.append(p)
        else:
            raise ShaderError(f"shader {raw!r} does not exist", path=raw)
    return files


def _units_for_paths(
    files: list[Path], profiles: list[Any], defines: dict[str, str]
) -> list[_Unit]:
    """One unit per file and profile; a ``x.vert`` given with ``x.frag`` is linked with it."""
    from ..glsl.source import load_source

    by_stem: dict[Path, dict[str, Path]] = {}
    for f in files:
        by_stem.setdefault(f.with_suffix(""), {})[f.suffix] = f
    groups: list[tuple[Path, ...]] = []
    for f in files:
        pair = by_stem[f.with_suffix("")]
        group: tuple[Path, ...] = (
            (pair[".vert"], pair[".frag"]) if ".vert" in pair and ".frag" in pair else (f,)
        )
        if group not in groups:
            groups.append(group)
    units = []
    for profile in profiles:
        for group in groups:
            srcs = [load_source(p, defines, profile=profile.name) for p in group]
            vertex = next((s for s in srcs if s.stage == "vertex"), None)
            fragment = next((s for s in srcs if s.stage == "fragment"), None)
            units.append(_Unit(vertex, fragment, profile))
    return units


def _units_for_manifest(profiles: list[Any], extra: dict[str, str]) -> list[_Unit]:
    from ..glsl.source import load_manifest, load_source

    manifest = load_manifest()
    units = []
    for profile in profiles:
        for program, entry in manifest["programs"].items():
            for variant in entry["variants"]:
                defines = {**variant["defines"], **extra}
                missing = tuple(r for r in variant["requires"] if r not in profile.extensions)
                vs = load_source(entry["vertex"], defines, profile=profile.name)
                fs = load_source(entry["fragment"], defines, profile=profile.name)
                units.append(_Unit(vs, fs, profile, program, missing))
    return units


def _not_applicable(src: Any, unit: _Unit) -> Any:
    from ..glsl.report import Diagnostic, Severity, ValidationReport

    note = Diagnostic(
        str(src.path),
        0,
        Severity.INFO.value,
        "not_applicable",
        f"variant requires {', '.join(unit.missing)}, which {unit.profile.name!r} does not have",
    )
    return ValidationReport(
        file=str(src.path),
        stage=src.stage,
        device=unit.profile.name,
        defines=src.defines_dict,
        ok=True,
        diagnostics=(note,),
        uniform_vectors=0,
        varying_vectors=0,
        attributes=0,
        samplers=0,
        cycles_per_fragment=None,
        applicable=False,
        program=unit.program,
    )


def _use_driver(choice: bool | None) -> tuple[bool, dict[str, Any]]:
    """Whether to ask the driver, and what to say about it (``--json``'s ``driver`` object)."""
    from ..glsl.driver import driver_status, get_driver

    if choice is False:
        return False, {"available": None, "used": False, "reason": "--no-driver"}
    if choice is True:
        info = get_driver().info  # DriverUnavailable (a ShaderError) -> exit 2 with its message
        return True, {"available": True, "used": True, "name": info.describe()}
    available, what = driver_status()
    if available:
        return True, {"available": True, "used": True, "name": what}
    return False, {"available": False, "used": False, "reason": what}


def _human(result: Any) -> str:
    defines = " ".join(f"{k}={v}" for k, v in result.defines.items())
    status = "n/a " if not result.applicable else ("ok  " if result.ok else "FAIL")
    head = f"{status} {result.device:<12} {_display(result.file)}"
    if defines:
        head += f" [{defines}]"
    if result.program:
        head += f" (program {result.program})"
    if result.applicable:
        head += (
            f": uniforms {result.uniform_vectors}, varyings {result.varying_vectors}, "
            f"samplers {result.samplers}"
        )
        if result.stage == "vertex":
            head += f", attributes {result.attributes}"
            if result.cycles_per_vertex is not None:
                head += f", ~{result.cycles_per_vertex:g} cycles/vertex"
        elif result.cycles_per_fragment is not None:
            head += f", ~{result.cycles_per_fragment:g} cycles/fragment"
    lines = [head]
    for d in result.diagnostics:
        lines.append(f"    {_display(d.file)}:{d.line}: {d.severity} {d.rule}: {d.message}")
    return "\n".join(lines)


def _driver_lines(report: Any) -> list[str]:
    from ..glsl.verdicts import by_source

    verdict = report.driver
    if verdict is None:
        return []
    said = {
        "pass": "compiles" + (" and links" if verdict.linked else ""),
        "compile_fail": "does not compile",
        "link_fail": "compiles but does not link",
    }[verdict.outcome]
    sources = ", ".join(f"{k} {v}" for k, v in by_source(report).items())
    lines = [f"    driver ({verdict.driver}): {said}", f"    verdicts: {sources}"]
    for stage in (verdict.vertex, verdict.fragment):
        if stage is not None and stage.log:
            lines += [f"      {stage.stage}: {ln}" for ln in stage.log.splitlines()[:6]]
    if verdict.link_log:
        lines += [f"      link: {ln}" for ln in verdict.link_log.splitlines()[:6]]
    lines += [f"    DISAGREEMENT {d.format()}" for d in report.disagreements]
    return lines


def _program_json(unit: _Unit, report: Any) -> dict[str, Any]:
    from ..glsl.verdicts import by_source

    first = unit.vertex or unit.fragment
    return {
        "program": unit.program,
        "device": unit.profile.name,
        "defines": first.defines_dict,
        "vertex": str(unit.vertex.path) if unit.vertex is not None else None,
        "fragment": str(unit.fragment.path) if unit.fragment is not None else None,
        "ok": report.ok,
        "outcome": report.outcome,
        "verdicts": by_source(report),
        "driver": report.driver.to_json() if report.driver is not None else None,
        "disagreements": [d.to_json() for d in report.disagreements],
    }


def run(args: argparse.Namespace) -> int:
    from .._output import emit_json
    from ..glsl.validate import stage_result, validate_programs

    defines = _parse_defines(args.define)
    profiles = _devices(args.device)
    if args.paths:
        units = _units_for_paths(_shader_files(args.paths), profiles, defines)
    else:
        units = _units_for_manifest(profiles, defines)
    driver, driver_json = _use_driver(args.driver)
    applicable = [u for u in units if not u.missing]
    reports = dict(
        zip(
            [id(u) for u in applicable],
            validate_programs(
                [(u.vertex, u.fragment, u.profile) for u in applicable], driver=driver
            ),
        )
    )
    results: list[Any] = []
    programs: list[dict[str, Any]] = []
    lines: list[str] = []
    for unit in units:
        stages = [s for s in (unit.vertex, unit.fragment) if s is not None]
        if unit.missing:
            stage_reports = [_not_applicable(s, unit) for s in stages]
            lines += [_human(r) for r in stage_reports]
            results += stage_reports
            continue
        report = reports[id(unit)]
        stage_reports = [stage_result(report, s, program=unit.program) for s in stages]
        results += stage_reports
        programs.append(_program_json(unit, report))
        lines += [_human(r) for r in stage_reports] + _driver_lines(report)
    failed = sum(1 for r in results if not r.ok)
    if args.json:
        driver_json["owns"] = SOURCES_LEGEND
        emit_json(
            {"results": [r.to_json() for r in results], "programs": programs, "driver": driver_json}
        )
    else:
        print("\n".join(lines))
        na = sum(1 for r in results if not r.applicable)
        disagree = sum(len(p["disagreements"]) for p in programs)
        where = driver_json.get("name") or f"not used ({driver_json['reason']})"
        print(SOURCES_LEGEND)
        print(
            f"{len(results)} results: {len(results) - failed - na} passed, {failed} failed, "
            f"{na} not applicable; driver: {where}, {disagree} disagreement(s)"
        )
    return 1 if failed else 0
